/* The tutorial scene of shaders/tutorial/scene.json, drawn as a GLUT program of the tutorial
 * would draw it, for C programs on OSMesa: the torus, light 0 set with the view matrix loaded,
 * the material, the two procedural textures and the uniforms. The tests (threads, tutorial
 * setup) and the benchmarks (osmesa/benches/c) share it, so both draw the same frames as the
 * Rust harness (benches/src/mesa) does.
 *
 * Needs common.h first. The numbers are scene.json's; its "vertices"/"triangles" text is the
 * mesh definition followed here. */
#ifndef OSMESA_TEST_TUTORIAL_H
#define OSMESA_TEST_TUTORIAL_H

#include <math.h>

enum tut_light { TUT_DIRECTIONAL, TUT_POINT, TUT_SPOT };

/* One of the 16 shader pairs on the torus. */
struct tut_scene {
    const char *name;
    enum tut_light light;
    int samplers;
};

/* The 16 tutorial scenes (scene.json "shaders", without the fill-rate quad). */
static const struct tut_scene TUT_SCENES[16] = {
    {"hello", TUT_DIRECTIONAL, 0},         {"color", TUT_DIRECTIONAL, 0},
    {"flatten", TUT_DIRECTIONAL, 0},       {"wave", TUT_DIRECTIONAL, 0},
    {"toon1", TUT_DIRECTIONAL, 0},         {"toon2", TUT_DIRECTIONAL, 0},
    {"toon3", TUT_DIRECTIONAL, 0},         {"dirlight1", TUT_DIRECTIONAL, 0},
    {"dirlight2", TUT_DIRECTIONAL, 0},     {"dirlight_pixel", TUT_DIRECTIONAL, 0},
    {"pointlight_pixel", TUT_POINT, 0},    {"spotlight_pixel", TUT_SPOT, 0},
    {"texture_simple", TUT_DIRECTIONAL, 1}, {"texture_modulate", TUT_DIRECTIONAL, 1},
    {"multitex_add", TUT_DIRECTIONAL, 2},  {"multitex_glow", TUT_DIRECTIONAL, 2},
};

/* A scene uploaded to the current context. */
struct tut_prepared {
    GLuint program, vbo, ibo, textures[2];
    GLint time_location;
    GLsizei index_count;
};

/* Floats per vertex in the VBO: position 3, normal 3, texcoord 2, color 4. */
#define TUT_STRIDE 12

/* The torus R = 1, r = 0.5 on an nu x nv grid (2 nu nv triangles): vertices into *vertices,
 * uint32 indices into *indices; returns the index count. */
static GLsizei tut_torus(int nu, int nv, float **vertices, GLuint **indices)
{
    const double R = 1.0, r = 0.5, pi = 3.14159265358979323846;
    size_t nvert = (size_t)(nu + 1) * (nv + 1), k = 0;
    float *v = malloc(nvert * TUT_STRIDE * sizeof(float));
    GLuint *ix = malloc((size_t)nu * nv * 6 * sizeof(GLuint));
    int i, j;
    if (!v || !ix)
        die("out of memory");
    for (i = 0; i <= nu; i++)
        for (j = 0; j <= nv; j++) {
            double th = 2 * pi * i / nu, ph = 2 * pi * j / nv;
            double n[3] = {cos(ph) * cos(th), cos(ph) * sin(th), sin(ph)};
            float *o = v + ((size_t)i * (nv + 1) + j) * TUT_STRIDE;
            o[0] = (float)((R + r * cos(ph)) * cos(th));
            o[1] = (float)((R + r * cos(ph)) * sin(th));
            o[2] = (float)(r * sin(ph));
            o[3] = (float)n[0];
            o[4] = (float)n[1];
            o[5] = (float)n[2];
            o[6] = (float)((double)i / nu);
            o[7] = (float)((double)j / nv);
            o[8] = (float)(0.5 + 0.5 * n[0]);
            o[9] = (float)(0.5 + 0.5 * n[1]);
            o[10] = (float)(0.5 + 0.5 * n[2]);
            o[11] = 1.0f;
        }
    for (i = 0; i < nu; i++)
        for (j = 0; j < nv; j++) {
            GLuint a = (GLuint)(i * (nv + 1) + j), b = (GLuint)((i + 1) * (nv + 1) + j);
            GLuint c = b + 1, d = a + 1;
            ix[k++] = a, ix[k++] = b, ix[k++] = c;
            ix[k++] = a, ix[k++] = c, ix[k++] = d;
        }
    *vertices = v;
    *indices = ix;
    return (GLsizei)k;
}

/* scene.json "textures": unit 0 the checkerboard, unit 1 the radial rings, 256 x 256 RGBA8. */
static void tut_texture_image(int unit, unsigned char *rgba)
{
    const double pi = 3.14159265358979323846;
    int x, y;
    for (y = 0; y < 256; y++)
        for (x = 0; x < 256; x++) {
            unsigned char *t = rgba + ((size_t)y * 256 + x) * 4;
            if (unit == 0) {
                int odd = ((x >> 5) + (y >> 5)) & 1;
                t[0] = odd ? 40 : 235;
                t[1] = odd ? 80 : 225;
                t[2] = odd ? 160 : 200;
            } else {
                double d = hypot(x + 0.5 - 128, y + 0.5 - 128);
                double rr = 0.5 + 0.5 * cos(2 * pi * d / 32), fall = 1 - d / 181.02;
                double f[3] = {rr * fall, 0.8 * rr * fall + 0.1, 0.2 * rr};
                int c;
                for (c = 0; c < 3; c++) {
                    double g = f[c] < 0 ? 0 : f[c] > 1 ? 1 : f[c];
                    t[c] = (unsigned char)floor(g * 255 + 0.5);
                }
            }
            t[3] = 255;
        }
}

static void tut_light4(GLenum pname, float a, float b, float c, float d)
{
    const GLfloat v[4] = {a, b, c, d};
    glLightfv(GL_LIGHT0, pname, v);
}

static void tut_material4(GLenum pname, float a, float b, float c, float d)
{
    const GLfloat v[4] = {a, b, c, d};
    glMaterialfv(GL_FRONT_AND_BACK, pname, v);
}

/* The fixed state of scene.json for a w x h framebuffer: the matrices (gluPerspective(45, w/h,
 * 1, 100), gluLookAt(0,0,4, 0,0,0, 0,1,0) built by hand, then the model rotation), light 0 of
 * the given kind specified with the view matrix loaded, light model, material, and the
 * current color. */
static void tut_state(enum tut_light light, int w, int h)
{
    const double pi = 3.14159265358979323846;
    double f = 1.0 / tan(45.0 * pi / 360.0), n = 1.0, fa = 100.0, aspect = (double)w / h;
    GLdouble proj[16] = {0};
    GLfloat lm[4] = {0.2f, 0.2f, 0.2f, 1.0f};
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_LIGHTING);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glClearColor(1, 1, 1, 1);
    glClearDepth(1.0);
    glViewport(0, 0, w, h);
    proj[0] = f / aspect;
    proj[5] = f;
    proj[10] = (fa + n) / (n - fa);
    proj[11] = -1;
    proj[14] = 2 * fa * n / (n - fa);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMultMatrixd(proj);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    /* The eye looks down -z from (0,0,4) with +y up: gluLookAt's rotation is the identity. */
    glTranslated(0, 0, -4);
    switch (light) {
    case TUT_DIRECTIONAL:
        tut_light4(GL_POSITION, 0.577350259f, 0.577350259f, 0.577350259f, 0);
        break;
    case TUT_POINT:
        tut_light4(GL_POSITION, 2, 2, 3, 1);
        break;
    case TUT_SPOT: {
        const GLfloat dir[3] = {0, -1, -3};
        tut_light4(GL_POSITION, 0, 1, 3, 1);
        glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);
        glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 30);
        glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 8);
        break;
    }
    }
    tut_light4(GL_AMBIENT, 0.3f, 0.3f, 0.3f, 1);
    tut_light4(GL_DIFFUSE, 1, 1, 1, 1);
    tut_light4(GL_SPECULAR, 1, 1, 1, 1);
    glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 1.0f);
    glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 0.1f);
    glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 0.02f);
    glRotatef(-55, 1, 0, 0);
    glRotatef(20, 0, 0, 1);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lm);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, 0);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, 0);
    tut_material4(GL_AMBIENT, 0.3f, 0.2f, 0.1f, 1);
    tut_material4(GL_DIFFUSE, 0.9f, 0.6f, 0.3f, 1);
    tut_material4(GL_SPECULAR, 0.8f, 0.8f, 0.8f, 1);
    tut_material4(GL_EMISSION, 0, 0, 0, 1);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
    glColor4f(1, 1, 1, 1);
}

/* What a scene's program reads from disk and computes before it makes a GL call: the shader
 * sources, the torus and the texture images. */
struct tut_data {
    char *vs, *fs;
    float *vertices;
    GLuint *indices;
    GLsizei index_count;
    int nu, nv;
    unsigned char *images[2];
};

/* Loads `s` (shaders from shader_dir/NAME.vert, .frag) on an nu x nv torus; no GL call. */
static void tut_load(const struct tut_scene *s, const char *shader_dir, int nu, int nv,
                     struct tut_data *d)
{
    char name[256];
    int unit;
    memset(d, 0, sizeof *d);
    snprintf(name, sizeof name, "%s.vert", s->name);
    d->vs = text_file_read_in(shader_dir, name);
    snprintf(name, sizeof name, "%s.frag", s->name);
    d->fs = text_file_read_in(shader_dir, name);
    d->nu = nu;
    d->nv = nv;
    d->index_count = tut_torus(nu, nv, &d->vertices, &d->indices);
    for (unit = 0; unit < s->samplers; unit++) {
        d->images[unit] = malloc(256 * 256 * 4);
        if (!d->images[unit])
            die("out of memory");
        tut_texture_image(unit, d->images[unit]);
    }
}

static void tut_free(struct tut_data *d)
{
    free(d->vs);
    free(d->fs);
    free(d->vertices);
    free(d->indices);
    free(d->images[0]);
    free(d->images[1]);
    memset(d, 0, sizeof *d);
}

/* Builds and uploads loaded scene `s` to the current context for a w x h frame. Returns 0
 * when the program does not build. */
static int tut_upload(const struct tut_scene *s, const struct tut_data *d, int w, int h,
                      struct tut_prepared *p)
{
    GLint loc;
    int unit, nu = d->nu, nv = d->nv;
    memset(p, 0, sizeof *p);
    p->program = build_program(s->name, d->vs, d->fs);
    if (!p->program)
        return 0;
    tut_state(s->light, w, h);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (unit = 0; unit < s->samplers; unit++) {
        const unsigned char *img = d->images[unit];
        glActiveTexture(GL_TEXTURE0 + unit);
        glGenTextures(1, &p->textures[unit]);
        glBindTexture(GL_TEXTURE_2D, p->textures[unit]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 256, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    glActiveTexture(GL_TEXTURE0);
    p->index_count = d->index_count;
    glGenBuffers(1, &p->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, p->vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 (GLsizeiptr)((size_t)(nu + 1) * (nv + 1) * TUT_STRIDE * sizeof(float)),
                 d->vertices, GL_STATIC_DRAW);
    glGenBuffers(1, &p->ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(p->index_count * sizeof(GLuint)),
                 d->indices, GL_STATIC_DRAW);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, TUT_STRIDE * 4, (const void *)0);
    glNormalPointer(GL_FLOAT, TUT_STRIDE * 4, (const void *)(3 * 4));
    glTexCoordPointer(2, GL_FLOAT, TUT_STRIDE * 4, (const void *)(6 * 4));
    glColorPointer(4, GL_FLOAT, TUT_STRIDE * 4, (const void *)(8 * 4));
    glUseProgram(p->program);
    if ((loc = glGetUniformLocation(p->program, "tex")) >= 0)
        glUniform1i(loc, 0);
    if ((loc = glGetUniformLocation(p->program, "l3d")) >= 0)
        glUniform1i(loc, 1);
    if ((loc = glGetUniformLocation(p->program, "lightDir")) >= 0)
        glUniform3f(loc, 0.577350259f, 0.577350259f, 0.577350259f);
    p->time_location = glGetUniformLocation(p->program, "time");
    return 1;
}

/* tut_load then tut_upload. */
static int tut_prepare(const struct tut_scene *s, const char *shader_dir, int w, int h, int nu,
                       int nv, struct tut_prepared *p)
{
    struct tut_data d;
    int ok;
    tut_load(s, shader_dir, nu, nv, &d);
    ok = tut_upload(s, &d, w, h, p);
    tut_free(&d);
    return ok;
}

/* One frame: time uniform, clear, the torus; the caller finishes it (glFinish). */
static void tut_draw(const struct tut_prepared *p, float time)
{
    if (p->time_location >= 0)
        glUniform1f(p->time_location, time);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, p->index_count, GL_UNSIGNED_INT, (const void *)0);
}

/* Deletes what tut_prepare made. */
static void tut_release(struct tut_prepared *p)
{
    glUseProgram(0);
    glDeleteProgram(p->program);
    glDeleteBuffers(1, &p->vbo);
    glDeleteBuffers(1, &p->ibo);
    glDeleteTextures(2, p->textures);
}

#endif
