/* The Lighthouse3D GLSL tutorial's "OpenGL Setup for GLSL" chapter on OSMesa: no window, no
 * GLUT. An offscreen context draws into a buffer of ours, setShaders() builds the toon shader
 * (with the tutorial's info-log printers), the uniform and attribute chapters set a uniform
 * and an attribute, one frame is drawn and written to a PPM file.
 *
 *   cc -O2 tutorial_setup.c -o tutorial_setup -lOSMesa -lm
 *   ./tutorial_setup ../../shaders/tutorial toon.ppm
 *
 * The same binary runs on Mesa's libOSMesa.so.8 or on Tessera's: see README.md. */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define WIDTH 320
#define HEIGHT 240

static GLuint v, f, p;

/* The tutorial's textFileRead: the whole file, NUL-terminated, or NULL. */
static char *textFileRead(const char *dir, const char *name)
{
    char path[1024];
    FILE *fp;
    char *content = NULL;
    long count;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    fp = fopen(path, "rb");
    if (!fp) {
        fprintf(stderr, "cannot open %s\n", path);
        return NULL;
    }
    fseek(fp, 0, SEEK_END);
    count = ftell(fp);
    rewind(fp);
    content = malloc((size_t)count + 1);
    if (content) {
        count = (long)fread(content, 1, (size_t)count, fp);
        content[count] = '\0';
    }
    fclose(fp);
    return content;
}

/* "Trouble shooting: the InfoLog". */
static void printShaderInfoLog(GLuint obj)
{
    int infologLength = 0, charsWritten = 0;
    glGetShaderiv(obj, GL_INFO_LOG_LENGTH, &infologLength);
    if (infologLength > 1) {
        char *infoLog = malloc((size_t)infologLength);
        glGetShaderInfoLog(obj, infologLength, &charsWritten, infoLog);
        printf("%s\n", infoLog);
        free(infoLog);
    }
}

static void printProgramInfoLog(GLuint obj)
{
    int infologLength = 0, charsWritten = 0;
    glGetProgramiv(obj, GL_INFO_LOG_LENGTH, &infologLength);
    if (infologLength > 1) {
        char *infoLog = malloc((size_t)infologLength);
        glGetProgramInfoLog(obj, infologLength, &charsWritten, infoLog);
        printf("%s\n", infoLog);
        free(infoLog);
    }
}

/* "Creating a Shader", "Creating a Program", in OpenGL 2.0 syntax. */
static int setShaders(const char *dir)
{
    char *vs = textFileRead(dir, "toon3.vert"), *fs = textFileRead(dir, "toon3.frag");
    const char *vv = vs, *ff = fs;
    GLint linked = 0;
    if (!vs || !fs)
        return 0;
    v = glCreateShader(GL_VERTEX_SHADER);
    f = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(v, 1, &vv, NULL);
    glShaderSource(f, 1, &ff, NULL);
    free(vs);
    free(fs);
    glCompileShader(v);
    glCompileShader(f);
    printShaderInfoLog(v);
    printShaderInfoLog(f);
    p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    printProgramInfoLog(p);
    glGetProgramiv(p, GL_LINK_STATUS, &linked);
    glUseProgram(p);
    return linked;
}

/* A torus in immediate mode, standing in for glutSolidTeapot. */
static void torus(float R, float r, int nu, int nv)
{
    const float pi = 3.14159265f;
    int i, j, k;
    for (i = 0; i < nu; i++) {
        glBegin(GL_QUAD_STRIP);
        for (j = 0; j <= nv; j++)
            for (k = 1; k >= 0; k--) {
                float th = 2 * pi * (i + k) / nu, ph = 2 * pi * j / nv;
                glNormal3f(cosf(ph) * cosf(th), cosf(ph) * sinf(th), sinf(ph));
                glVertex3f((R + r * cosf(ph)) * cosf(th), (R + r * cosf(ph)) * sinf(th),
                           r * sinf(ph));
            }
        glEnd();
    }
}

/* Writes the RGBA buffer (bottom row first, OSMesa's default) as a binary PPM, top row first. */
static int writePPM(const char *path, const unsigned char *rgba)
{
    FILE *fp = fopen(path, "wb");
    int x, y;
    if (!fp)
        return 0;
    fprintf(fp, "P6\n%d %d\n255\n", WIDTH, HEIGHT);
    for (y = HEIGHT - 1; y >= 0; y--)
        for (x = 0; x < WIDTH; x++)
            fwrite(rgba + ((size_t)y * WIDTH + x) * 4, 1, 3, fp);
    return fclose(fp) == 0;
}

int main(int argc, char **argv)
{
    const char *shaders = argc > 1 ? argv[1] : "../../shaders/tutorial";
    const char *out = argc > 2 ? argv[2] : "toon.ppm";
    const GLfloat light[4] = {0.577f, 0.577f, 0.577f, 0.0f};
    unsigned char *buffer = malloc(WIDTH * HEIGHT * 4);
    /* RGBA, 24-bit depth, 8-bit stencil, no accumulation buffer, no shared lists. */
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!buffer || !ctx || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, WIDTH, HEIGHT)) {
        fprintf(stderr, "no OSMesa context\n");
        return 1;
    }
    printf("GL_VERSION %s, GL_RENDERER %s\n", (const char *)glGetString(GL_VERSION),
           (const char *)glGetString(GL_RENDERER));

    /* What the tutorial's GLUT main and reshape function do. */
    glViewport(0, 0, WIDTH, HEIGHT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.55, 0.55, -0.41, 0.41, 1, 100);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0, 0, -4);
    glLightfv(GL_LIGHT0, GL_POSITION, light); /* eye space: the modelview is the view */
    glEnable(GL_DEPTH_TEST);
    glClearColor(1, 1, 1, 1);

    if (!setShaders(shaders)) {
        fprintf(stderr, "the toon shader did not link\n");
        return 1;
    }

    /* The render function: one frame, then glFinish so the buffer holds it. */
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glRotatef(-55, 1, 0, 0);
    glRotatef(20, 0, 0, 1);
    torus(1.0f, 0.5f, 64, 32);
    glFinish();
    if (glGetError() != GL_NO_ERROR)
        fprintf(stderr, "a GL error was recorded\n");

    /* "Cleaning up": detach and delete the shaders, then the program. */
    glDetachShader(p, v);
    glDetachShader(p, f);
    glDeleteShader(v);
    glDeleteShader(f);
    glUseProgram(0);
    glDeleteProgram(p);

    if (!writePPM(out, buffer)) {
        fprintf(stderr, "cannot write %s\n", out);
        return 1;
    }
    printf("wrote %s (%dx%d)\n", out, WIDTH, HEIGHT);
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
