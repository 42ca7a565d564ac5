/* The engine-API cases of tests/extremes.rs on Mesa's llvmpipe (a manual check, not a test).
 *
 * Renders the same points with the same GL state as the Rust tests (fixed function and the
 * tutorial's pointlight_pixel / spotlight_pixel shaders; then the depth-range, wrap-mode,
 * mipmap and 1x1 texture cases) into a 64x64 RGBA8 + D24S8
 * framebuffer object of a GL compatibility context on EGL's surfaceless platform, and
 * prints one line per point: `case|path|x,y|r g b a`. llvmpipe_lighting.py compiles and
 * runs it and compares the lines with Tessera's (TESSERA_EXTREMES_DUMP=1 makes the Rust
 * tests print the same lines).
 *
 *   cc -O1 -o /tmp/llvmpipe_lighting tests/extremes/llvmpipe_lighting.c -lEGL -lOpenGL
 *   EGL_PLATFORM=surfaceless /tmp/llvmpipe_lighting shaders/tutorial
 */
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 64

struct point {
    int x, y;
    double z;
    double n[3];
};

/* tests/extremes.rs: POINTS and SPOT_POINTS. */
static const struct point POINTS[9] = {
    {5, 7, -0.3, {0, 0, 1}},     {20, 40, 0.1, {0, 0, 1}},
    {33, 33, 0.0, {0, 0, 1}},    {50, 12, 0.4, {0, 0, 1}},
    {60, 58, -0.6, {0, 0, 1}},   {41, 22, -0.2, {0.3, -0.2, 0.93}},
    {12, 52, -0.1, {-0.5, 0.1, 0.86}}, {28, 9, 0.3, {0, 0.6, 0.8}},
    {45, 45, -0.4, {0, 0, -1}},
};
static const struct point SPOT_POINTS[9] = {
    {40, 32, 0.0, {0, 0, 1}},   {50, 31, 0.0, {0, 0, 1}},  {60, 32, -0.02, {0, 0, 1}},
    {63, 33, 0.01, {0, 0, 1}},  {45, 36, 0.0, {0.2, 0, 0.98}}, {34, 32, -0.1, {0, 0, 1}},
    {32, 32, 0.0, {0, 0, 1}},   {10, 32, 0.0, {0, 0, 1}},  {20, 30, -0.3, {0, 0, 1}},
};

struct light {
    float ambient[4], diffuse[4], specular[4], position[4], spot_direction[3];
    float spot_exponent, spot_cutoff, attenuation[3];
};

static const struct light LIGHT = {
    {0.2f, 0.15f, 0.1f, 1}, {1, 0.9f, 0.8f, 1}, {0.9f, 0.9f, 1, 1}, {0.2f, 0.3f, 0.8f, 1},
    {0, 0, -1}, 0, 180, {1, 0, 0},
};

static float centre(int i) { return (float)((i + 0.5) / W * 2.0 - 1.0); }

static char *slurp(const char *dir, const char *name) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, f) != (size_t)n) exit(1);
    s[n] = 0;
    fclose(f);
    return s;
}

static GLuint compile_link(const char *vs, const char *fs) {
    GLuint p = glCreateProgram();
    const GLenum types[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
    const char *src[2] = {vs, fs};
    for (int i = 0; i < 2; i++) {
        GLuint s = glCreateShader(types[i]);
        glShaderSource(s, 1, &src[i], NULL);
        glCompileShader(s);
        GLint ok = 0;
        glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[4096];
            glGetShaderInfoLog(s, sizeof log, NULL, log);
            fprintf(stderr, "%s\n%s\n", src[i], log);
            exit(1);
        }
        glAttachShader(p, s);
    }
    glLinkProgram(p);
    return p;
}

static void print_px(const char *what, int x, int y) {
    unsigned char c[4];
    glReadPixels(x, y, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, c);
    printf("%s|Shader|%d,%d|%d %d %d %d\n", what, x, y, c[0], c[1], c[2], c[3]);
}

static void reset(void) {
    glUseProgram(0);
    glDisable(GL_LIGHTING);
    glDisable(GL_NORMALIZE);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDepthRange(0, 1);
    glDisable(GL_DEPTH_TEST);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

static void column_quad(int x0, int x1, float z) {
    float l = (float)x0 / W * 2 - 1, r = (float)x1 / W * 2 - 1;
    glBegin(GL_QUADS);
    glVertex3f(l, -1, z);
    glVertex3f(r, -1, z);
    glVertex3f(r, 1, z);
    glVertex3f(l, 1, z);
    glEnd();
}

static void textured_window(void) {
    const float c[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    glBegin(GL_QUADS);
    for (int i = 0; i < 4; i++) {
        glTexCoord2f(c[i][0], c[i][1]);
        glVertex2f(c[i][0] * 2 - 1, c[i][1] * 2 - 1);
    }
    glEnd();
}

static const char *PASS_VS =
    "varying vec2 tc;\n"
    "void main() { gl_Position = gl_Vertex; tc = gl_MultiTexCoord0.xy; }";
static const char *SAMPLE_AT_FS =
    "uniform sampler2D tex;\nuniform vec2 st;\n"
    "void main() { gl_FragColor = texture2D(tex, st); }";
static const char *BIAS_FS =
    "uniform sampler2D tex;\nuniform float bias;\nvarying vec2 tc;\n"
    "void main() { gl_FragColor = texture2D(tex, tc, bias); }";
static const float BORDER[4] = {0.2f, 0.4f, 0.6f, 0.8f};
static const GLenum WRAPS[5] = {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_BORDER,
                                GL_MIRRORED_REPEAT};
static const char *WRAP_NAMES[5] = {"REPEAT", "CLAMP", "CLAMP_TO_EDGE", "CLAMP_TO_BORDER",
                                    "MIRRORED_REPEAT"};

static void solid_level(int level, int w, int h, const unsigned char c[4]) {
    unsigned char *b = malloc(w * h * 4);
    for (int i = 0; i < w * h; i++) memcpy(b + 4 * i, c, 4);
    glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, b);
    free(b);
}

/* tests/extremes.rs: depth_range_edges. */
static void depth_cases(void) {
    const double ranges[4][2] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
    const float zs[4] = {-1, -0.5f, 0.5f, 1};
    const char *zn[4] = {"-1", "-0.5", "0.5", "1"};
    GLuint p = compile_link("void main() { gl_Position = gl_Vertex; }",
                            "void main() {\n"
                            "gl_FragColor = vec4(gl_FragCoord.z, gl_DepthRange.diff * 0.5 + 0.5,"
                            " 0.0, 1.0);\n}");
    for (int r = 0; r < 4; r++) {
        reset();
        glUseProgram(p);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_ALWAYS);
        glDepthRange(ranges[r][0], ranges[r][1]);
        for (int i = 0; i < 4; i++) column_quad(i * 16, i * 16 + 16, zs[i]);
        for (int i = 0; i < 4; i++) {
            char what[128];
            snprintf(what, sizeof what, "glDepthRange(%g, %g): z = %s", ranges[r][0],
                     ranges[r][1], zn[i]);
            print_px(what, i * 16 + 8, 30);
        }
    }
}

/* tests/extremes.rs: wrap_modes_at_huge_coordinates. */
static void wrap_cases(void) {
    const unsigned char texels[24] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255,
                                      255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255};
    const float ss[4] = {1e10f, -1e10f, 1e30f, -1e30f};
    const char *sn[4] = {"1e10", "-1e10", "1e30", "-1e30"};
    reset();
    GLuint p = compile_link(PASS_VS, SAMPLE_AT_FS);
    glUseProgram(p);
    GLuint tex;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 3, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels);
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    GLint st = glGetUniformLocation(p, "st");
    for (int w = 0; w < 5; w++) {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, WRAPS[w]);
        for (int lin = 0; lin < 2; lin++) {
            GLint f = lin ? GL_LINEAR : GL_NEAREST;
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
            for (int i = 0; i < 4; i++) {
                glUniform2f(st, ss[i], 0.25f);
                textured_window();
                char what[128];
                snprintf(what, sizeof what, "%s, linear %s, s = %s", WRAP_NAMES[w],
                         lin ? "true" : "false", sn[i]);
                print_px(what, 32, 32);
            }
        }
    }
}

/* tests/extremes.rs: npot_mipmaps_under_huge_lod_bias. */
static void mipmap_cases(void) {
    const unsigned char colours[3][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}};
    const float biases[6] = {-1e30f, 0, 4.7f, 5, 6.5f, 1e30f};
    const char *bn[6] = {"-1e30", "0e0", "4.7e0", "5e0", "6.5e0", "1e30"};
    reset();
    GLuint p = compile_link(PASS_VS, BIAS_FS);
    glUseProgram(p);
    GLint bias = glGetUniformLocation(p, "bias");
    GLuint tex;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    solid_level(0, 5, 3, colours[0]);
    solid_level(1, 2, 1, colours[1]);
    solid_level(2, 1, 1, colours[2]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    char what[128];
    for (int i = 0; i < 6; i++) {
        glUniform1f(bias, biases[i]);
        textured_window();
        snprintf(what, sizeof what, "5x3 mipmaps, bias %s", bn[i]);
        print_px(what, 31, 40);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (int i = 0; i < 2; i++) {
        glUniform1f(bias, i ? -1e30f : 1e30f);
        textured_window();
        snprintf(what, sizeof what, "5x3 mipmaps, LINEAR_MIPMAP_LINEAR, bias %s",
                 i ? "-1e30" : "1e30");
        print_px(what, 31, 40);
    }
    const unsigned char g[4] = {10, 200, 30, 255};
    solid_level(0, 5, 3, g);
    glGenerateMipmap(GL_TEXTURE_2D);
    glUniform1f(bias, 1e30f);
    textured_window();
    print_px("generated levels", 31, 40);
}

/* tests/extremes.rs: one_by_one_texture_with_mipmaps. */
static void one_by_one_cases(void) {
    const unsigned char texel[4] = {64, 128, 192, 255};
    const float st[4][2] = {{0.5f, 0.5f}, {1e10f, -1e10f}, {-1e10f, 0.5f}, {1e30f, 1e30f}};
    const char *stn[4] = {"(5e-1, 5e-1)", "(1e10, -1e10)", "(-1e10, 5e-1)", "(1e30, 1e30)"};
    reset();
    GLuint p = compile_link(PASS_VS, SAMPLE_AT_FS);
    glUseProgram(p);
    GLint loc = glGetUniformLocation(p, "st");
    GLuint tex;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    solid_level(0, 1, 1, texel);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, BORDER);
    for (int lin = 0; lin < 2; lin++) {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        lin ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, lin ? GL_LINEAR : GL_NEAREST);
        for (int w = 0; w < 5; w++) {
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, WRAPS[w]);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, WRAPS[w]);
            for (int i = 0; i < 4; i++) {
                glUniform2f(loc, st[i][0], st[i][1]);
                textured_window();
                char what[128];
                snprintf(what, sizeof what, "1x1, %s, linear %s, %s", WRAP_NAMES[w],
                         lin ? "true" : "false", stn[i]);
                print_px(what, 20, 44);
            }
        }
    }
}

static GLuint program(const char *dir, const char *base) {
    char name[256];
    GLuint p = glCreateProgram();
    const GLenum types[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
    const char *ext[2] = {"vert", "frag"};
    for (int i = 0; i < 2; i++) {
        snprintf(name, sizeof name, "%s.%s", base, ext[i]);
        char *src = slurp(dir, name);
        GLuint s = glCreateShader(types[i]);
        glShaderSource(s, 1, (const char **)&src, NULL);
        glCompileShader(s);
        GLint ok = 0;
        glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[4096];
            glGetShaderInfoLog(s, sizeof log, NULL, log);
            fprintf(stderr, "%s: %s\n", name, log);
            exit(1);
        }
        glAttachShader(p, s);
        free(src);
    }
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        fprintf(stderr, "%s: link failed\n", base);
        exit(1);
    }
    return p;
}

enum setup { PLAIN, NORMALIZE, SCALE_Z0, SCALE_Z0_NORMALIZE };

static void run(const char *dir, const char *what, const struct light *l, float shininess,
                const struct point *pts, int zero_normal, enum setup setup) {
    const char *paths[3] = {"Fixed", "PointPixel", "SpotPixel"};
    for (int path = 0; path < 3; path++) {
        glUseProgram(0);
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glDisable(GL_NORMALIZE);
        glClearColor(0, 0, 0, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glMatrixMode(GL_MODELVIEW);
        glLightfv(GL_LIGHT0, GL_AMBIENT, l->ambient);
        glLightfv(GL_LIGHT0, GL_DIFFUSE, l->diffuse);
        glLightfv(GL_LIGHT0, GL_SPECULAR, l->specular);
        glLightfv(GL_LIGHT0, GL_POSITION, l->position);
        glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, l->spot_direction);
        glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, l->spot_exponent);
        glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, l->spot_cutoff);
        glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, l->attenuation[0]);
        glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, l->attenuation[1]);
        glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, l->attenuation[2]);
        const float ma[4] = {0.3f, 0.2f, 0.1f, 1}, md[4] = {0.8f, 0.6f, 0.4f, 1},
                    ms[4] = {0.5f, 0.4f, 0.3f, 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, ma);
        glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, md);
        glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, ms);
        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, shininess);
        glEnable(GL_LIGHTING);
        glEnable(GL_LIGHT0);
        if (path == 1) glUseProgram(program(dir, "pointlight_pixel"));
        if (path == 2) glUseProgram(program(dir, "spotlight_pixel"));
        if (setup == SCALE_Z0 || setup == SCALE_Z0_NORMALIZE) glScalef(1, 1, 0);
        if (setup == NORMALIZE || setup == SCALE_Z0_NORMALIZE) glEnable(GL_NORMALIZE);
        glBegin(GL_POINTS);
        for (int i = 0; i < 9; i++) {
            const struct point *p = &pts[i];
            if (zero_normal)
                glNormal3f(0, 0, 0);
            else
                glNormal3f(p->n[0], p->n[1], p->n[2]);
            glVertex3f(centre(p->x), centre(p->y), (float)p->z);
        }
        glEnd();
        for (int i = 0; i < 9; i++) {
            unsigned char c[4];
            glReadPixels(pts[i].x, pts[i].y, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, c);
            printf("%s|%s|%d,%d|%d %d %d %d\n", what, paths[path], pts[i].x, pts[i].y, c[0],
                   c[1], c[2], c[3]);
        }
        GLenum e = glGetError();
        if (e) fprintf(stderr, "%s, %s: GL error 0x%x\n", what, paths[path], e);
    }
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "shaders/tutorial";
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (!eglInitialize(dpy, NULL, NULL)) {
        fprintf(stderr, "eglInitialize failed\n");
        return 1;
    }
    eglBindAPI(EGL_OPENGL_API);
    const EGLint cfg_attr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    eglChooseConfig(dpy, cfg_attr, &cfg, 1, &n);
    EGLContext ctx = eglCreateContext(dpy, n ? cfg : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, NULL);
    if (!ctx || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        fprintf(stderr, "no GL context\n");
        return 1;
    }
    fprintf(stderr, "%s\n", (const char *)glGetString(GL_RENDERER));
    GLuint fb, rb[2];
    glGenFramebuffers(1, &fb);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glGenRenderbuffers(2, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, W);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, W, W);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              rb[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        fprintf(stderr, "incomplete framebuffer\n");
        return 1;
    }
    glViewport(0, 0, W, W);

    run(dir, "shininess 0", &LIGHT, 0, POINTS, 0, PLAIN);
    run(dir, "shininess 128", &LIGHT, 128, POINTS, 0, PLAIN);
    for (int c = 0; c < 2; c++) {
        struct light l = LIGHT;
        l.position[0] = 0, l.position[1] = 0, l.position[2] = 0.05f, l.position[3] = 1;
        l.spot_direction[0] = 1, l.spot_direction[1] = 0, l.spot_direction[2] = 0;
        l.spot_exponent = 128;
        l.spot_cutoff = c ? 180 : 90;
        run(dir, c ? "spot exponent 128, cutoff 180" : "spot exponent 128, cutoff 90", &l,
            20, SPOT_POINTS, 0, PLAIN);
    }
    {
        struct light l = LIGHT;
        l.attenuation[0] = l.attenuation[1] = l.attenuation[2] = 0;
        l.ambient[0] = 0.2f, l.ambient[1] = 0, l.ambient[2] = 0.1f;
        run(dir, "attenuation 0 0 0", &l, 20, POINTS, 0, PLAIN);
    }
    for (int spot = 0; spot < 2; spot++) {
        struct light l = LIGHT;
        l.position[0] = centre(33), l.position[1] = centre(33), l.position[2] = 0;
        l.position[3] = 1;
        l.attenuation[0] = 0.5f, l.attenuation[1] = 0.2f, l.attenuation[2] = 0.1f;
        l.spot_cutoff = spot ? 60 : 180;
        l.spot_exponent = spot ? 2 : 0;
        run(dir, spot ? "light at the vertex, spot true" : "light at the vertex, spot false",
            &l, 20, POINTS, 0, PLAIN);
    }
    run(dir, "zero normal, GL_NORMALIZE false", &LIGHT, 20, POINTS, 1, PLAIN);
    run(dir, "zero normal, GL_NORMALIZE true", &LIGHT, 20, POINTS, 1, NORMALIZE);
    run(dir, "glScale(1, 1, 0), GL_NORMALIZE false", &LIGHT, 20, POINTS, 0, SCALE_Z0);
    run(dir, "glScale(1, 1, 0), GL_NORMALIZE true", &LIGHT, 20, POINTS, 0,
        SCALE_Z0_NORMALIZE);
    depth_cases();
    wrap_cases();
    mipmap_cases();
    one_by_one_cases();
    return 0;
}
