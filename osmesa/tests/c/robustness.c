/* Random GL call sequences with edge arguments (0, negative, huge sizes, NULL where GL allows
 * it, unknown enums, NaN and infinite floats), from a seeded generator so that a failure
 * reproduces; then a normal draw in the abused context after resetting the state it may have
 * changed, and another in a fresh context, both checked against hand-computed pixels.
 *
 * Only calls GL defines the behaviour of are made: client memory is never smaller than the
 * arguments say (GL does not check client pointers), draws read client arrays only with no
 * buffer bound, and nothing is read back into memory whose size depends on earlier random
 * state. Each call's glGetError goes to errors.txt ("index function error"), so that the test
 * can report where ours and Mesa disagree on GL's error model.
 *
 * usage: robustness OUT_DIR SEED CALLS */
#include <limits.h>
#include <math.h>

#include "common.h"

#define W 32
#define H 32

static unsigned long long g_rng;

/* SplitMix64, as testkit's Rng. */
static unsigned long long next(void)
{
    unsigned long long z = (g_rng += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static int below(int n)
{
    return (int)(next() % (unsigned long long)n);
}

#define PICK(a) ((a)[below((int)(sizeof(a) / sizeof((a)[0])))])

static const GLint INTS[] = {0, 1, -1, 2, 3, 4, 7, 8, 16, 64, 255, 256, 4096, 65535,
                             INT_MAX, INT_MIN, 1 << 20, 1 << 30};
/* Sizes that client memory can back (GL reads or writes up to 64 x 64 RGBA floats). */
static const GLint SMALL[] = {0, 1, -1, 2, 3, 4, 5, 8, 16, 33, 64};
static const GLint NAMES[] = {0, 1, 2, 3, 4, 5, 17, 100, 65535, -1, INT_MAX};
static const GLfloat FLOATS[] = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 1e30f, -1e30f, 1e-30f, 64.0f};
static const GLenum ENUMS[] = {
    0,        0x1234,   0xFFFF,   0xFFFFFFFF, GL_TEXTURE_1D, GL_TEXTURE_2D, GL_TEXTURE_3D,
    GL_TEXTURE_CUBE_MAP, GL_RGBA, GL_RGB,     GL_ALPHA,      GL_LUMINANCE,  GL_DEPTH_COMPONENT,
    GL_UNSIGNED_BYTE, GL_FLOAT, GL_UNSIGNED_SHORT, GL_INT,   GL_BITMAP,     GL_UNSIGNED_SHORT_5_6_5,
    GL_POINTS, GL_LINES, GL_TRIANGLES, GL_QUADS, GL_POLYGON, GL_TRIANGLE_FAN, GL_LINE_LOOP,
    GL_FRONT, GL_BACK, GL_FRONT_AND_BACK, GL_NEAREST, GL_LINEAR, GL_LINEAR_MIPMAP_LINEAR,
    GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE, GL_TEXTURE_MIN_FILTER, GL_TEXTURE_WRAP_S,
    GL_TEXTURE_ENV_MODE, GL_MODULATE, GL_REPLACE, GL_BLEND, GL_DEPTH_TEST, GL_LIGHTING,
    GL_LIGHT0, GL_LIGHT0 + 7, GL_LIGHT0 + 8, GL_POSITION, GL_SPOT_CUTOFF, GL_SHININESS,
    GL_AMBIENT, GL_DIFFUSE, GL_ARRAY_BUFFER, GL_ELEMENT_ARRAY_BUFFER, GL_STATIC_DRAW,
    GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPILE, GL_COMPILE_AND_EXECUTE, GL_MODELVIEW,
    GL_PROJECTION, GL_TEXTURE, GL_SRC_ALPHA, GL_ONE, GL_ZERO, GL_LESS, GL_ALWAYS, GL_NEVER,
    GL_CULL_FACE, GL_FOG, GL_STENCIL_TEST, GL_ALPHA_TEST, GL_SCISSOR_TEST, GL_TEXTURE_GEN_S,
    GL_COLOR_MATERIAL, GL_NORMALIZE, GL_POLYGON_OFFSET_FILL, GL_LINE_STIPPLE, GL_POINT_SMOOTH,
    GL_FILL, GL_LINE, GL_POINT, GL_KEEP, GL_INCR, GL_INVERT, GL_XOR, GL_COLOR_LOGIC_OP,
    GL_MAX_TEXTURE_SIZE, GL_VIEWPORT, GL_CURRENT_COLOR, GL_MODELVIEW_MATRIX, GL_VERSION,
    GL_EXTENSIONS, GL_UNPACK_ALIGNMENT, GL_PACK_ALIGNMENT, GL_TEXTURE0, GL_TEXTURE0 + 7,
    GL_TEXTURE0 + 32, GL_SELECT, GL_FEEDBACK, GL_RENDER, GL_EXP, GL_FOG_MODE, GL_FOG_DENSITY,
    GL_CW, GL_CCW, GL_SMOOTH, GL_FLAT, GL_NICEST, GL_PERSPECTIVE_CORRECTION_HINT,
    GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT};
static const char *SOURCES[] = {
    "void main() { gl_Position = ftransform(); }",
    "void main() { gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0); }",
    "uniform vec4 u[4]; attribute vec4 a; void main() { gl_Position = a + u[1]; }",
    "uniform float f; void main() { gl_FragColor = vec4(f); }",
    "void main( { syntax error",
    "#version 999\nvoid main() {}",
    "",
    "void main() { gl_FragColor = texture2D(s, vec2(0.0)); }",
    "uniform sampler2D s; void main() { gl_FragColor = texture2D(s, gl_TexCoord[0].st); }",
    "void main() { while (true) {} }",
};

static unsigned char *g_in;  /* read by GL: small values, never written */
static unsigned char *g_out; /* written by GL */
#define IN_BYTES (1 << 20)
#define OUT_BYTES (1 << 20)
/* Names the calls reuse: 16, and room for glGen* to write up to 64 more past any of them. */
static GLuint g_objects[16 + 64];
static FILE *g_errors;

static GLint i_(void) { return PICK(INTS); }
static GLint s_(void) { return PICK(SMALL); }
static GLuint n_(void) { return below(3) ? g_objects[below(16)] : (GLuint)PICK(NAMES); }
static GLenum e_(void) { return PICK(ENUMS); }
static GLfloat f_(void)
{
    switch (below(12)) {
    case 0:
        return NAN;
    case 1:
        return INFINITY;
    case 2:
        return -INFINITY;
    default:
        return PICK(FLOATS);
    }
}

/* Client arrays from g_in for a draw: no buffer may be bound, or the pointers would be
 * offsets into a buffer of unknown size. */
static void client_arrays(void)
{
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    if (below(2))
        glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(2 + below(3), GL_FLOAT, below(2) ? 0 : 32, g_in);
    if (below(2)) {
        GLint index = below(3);
        glEnableVertexAttribArray(index);
        glVertexAttribPointer(index, 1 + below(4), GL_FLOAT, 0, 0, g_in);
    }
}

/* One random call; returns its name. */
static const char *call(void)
{
    switch (below(80)) {
    case 0: glEnable(e_()); return "glEnable";
    case 1: glDisable(e_()); return "glDisable";
    case 2: glBegin(e_()); return "glBegin";
    case 3: glEnd(); return "glEnd";
    case 4: glVertex3f(f_(), f_(), f_()); return "glVertex3f";
    case 5: glColor4f(f_(), f_(), f_(), f_()); return "glColor4f";
    case 6: glNormal3f(f_(), f_(), f_()); return "glNormal3f";
    case 7: glTexCoord2f(f_(), f_()); return "glTexCoord2f";
    case 8: glMatrixMode(e_()); return "glMatrixMode";
    case 9: glPushMatrix(); return "glPushMatrix";
    case 10: glPopMatrix(); return "glPopMatrix";
    case 11: glRotatef(f_(), f_(), f_(), f_()); return "glRotatef";
    case 12: glScalef(f_(), f_(), f_()); return "glScalef";
    case 13: glFrustum(f_(), f_(), f_(), f_(), f_(), f_()); return "glFrustum";
    case 14: glViewport(i_(), i_(), i_(), i_()); return "glViewport";
    case 15: glScissor(i_(), i_(), i_(), i_()); return "glScissor";
    case 16: glClear((GLbitfield)(below(2) ? e_() : next())); return "glClear";
    case 17: glClearColor(f_(), f_(), f_(), f_()); return "glClearColor";
    case 18: glLineWidth(f_()); return "glLineWidth";
    case 19: glPointSize(f_()); return "glPointSize";
    case 20: glDepthFunc(e_()); return "glDepthFunc";
    case 21: glBlendFunc(e_(), e_()); return "glBlendFunc";
    case 22: glLightf(e_(), e_(), f_()); return "glLightf";
    case 23: glMaterialf(e_(), e_(), f_()); return "glMaterialf";
    case 24: glPolygonMode(e_(), e_()); return "glPolygonMode";
    case 25: glGenTextures(s_(), below(4) ? (GLuint *)g_out : g_objects + below(8)); return "glGenTextures";
    case 26: glBindTexture(e_(), n_()); return "glBindTexture";
    case 27: glDeleteTextures(s_(), (const GLuint *)g_in); return "glDeleteTextures";
    case 28:
        glTexImage2D(e_(), below(3) ? 0 : i_(), (GLint)e_(), i_(), below(2) ? 1 : i_(), below(2) ? 0 : i_(),
                     e_(), e_(), NULL);
        return "glTexImage2D(NULL)";
    case 29:
        glTexImage2D(GL_TEXTURE_2D, below(3) ? 0 : s_(), GL_RGBA, s_(), s_(), below(4) ? 0 : s_(),
                     e_(), e_(), g_in);
        return "glTexImage2D";
    case 30: glTexSubImage2D(GL_TEXTURE_2D, 0, s_(), s_(), s_(), s_(), e_(), e_(), g_in); return "glTexSubImage2D";
    case 31: glTexParameteri(e_(), e_(), (GLint)e_()); return "glTexParameteri";
    case 32: glTexEnvi(e_(), e_(), (GLint)e_()); return "glTexEnvi";
    case 33: glReadPixels(s_(), s_(), s_(), s_(), e_(), e_(), g_out); return "glReadPixels";
    case 34: glPixelStorei(e_(), below(2) ? PICK(SMALL) : 8); return "glPixelStorei";
    case 35: glGetIntegerv(e_(), (GLint *)g_out); return "glGetIntegerv";
    case 36: glGetFloatv(e_(), (GLfloat *)g_out); return "glGetFloatv";
    case 37: glGetString(e_()); return "glGetString";
    case 38: glGenBuffers(s_(), below(4) ? (GLuint *)g_out : g_objects + 8 + below(8)); return "glGenBuffers";
    case 39: glBindBuffer(e_(), n_()); return "glBindBuffer";
    case 40: {
        static const GLsizeiptr sizes[] = {0, 1, -1, 16, 4096, (GLsizeiptr)1 << 40, -((GLsizeiptr)1 << 40)};
        glBufferData(e_(), PICK(sizes), NULL, e_());
        return "glBufferData(NULL)";
    }
    case 41: {
        static const GLintptr offsets[] = {0, -1, 8, 1 << 30};
        glBufferSubData(e_(), PICK(offsets), s_() * 64, g_in);
        return "glBufferSubData";
    }
    case 42: glMapBuffer(e_(), e_()); return "glMapBuffer";
    case 43: glUnmapBuffer(e_()); return "glUnmapBuffer";
    case 44: glDeleteBuffers(s_(), (const GLuint *)g_in); return "glDeleteBuffers";
    case 45: client_arrays(); glDrawArrays(e_(), below(2) ? 0 : s_(), s_()); return "glDrawArrays";
    case 46:
        client_arrays();
        glDrawElements(e_(), s_(), below(2) ? GL_UNSIGNED_SHORT : e_(), g_in);
        return "glDrawElements";
    case 47: g_objects[below(16)] = glCreateShader(e_()); return "glCreateShader";
    case 48: {
        const char *srcs[2] = {PICK(SOURCES), PICK(SOURCES)};
        const GLint lengths[2] = {below(2) ? -1 : 5, -1};
        glShaderSource(n_(), below(4) - 1, srcs, below(2) ? NULL : lengths);
        return "glShaderSource";
    }
    case 49: glCompileShader(n_()); return "glCompileShader";
    case 50: g_objects[below(16)] = glCreateProgram(); return "glCreateProgram";
    case 51: glAttachShader(n_(), n_()); return "glAttachShader";
    case 52: glLinkProgram(n_()); return "glLinkProgram";
    case 53: glUseProgram(n_()); return "glUseProgram";
    case 54: glUniform4fv(PICK(NAMES), s_(), (const GLfloat *)g_in); return "glUniform4fv";
    case 55: glUniform1i(PICK(NAMES), i_()); return "glUniform1i";
    case 56: glUniformMatrix4fv(PICK(NAMES), s_(), (GLboolean)below(2), (const GLfloat *)g_in); return "glUniformMatrix4fv";
    case 57: glVertexAttrib4f((GLuint)PICK(NAMES), f_(), f_(), f_(), f_()); return "glVertexAttrib4f";
    case 58: glNewList(n_(), e_()); return "glNewList";
    case 59: glEndList(); return "glEndList";
    case 60: glCallList(n_()); return "glCallList";
    case 61: glActiveTexture(e_()); return "glActiveTexture";
    case 62: glGetShaderiv(n_(), e_(), (GLint *)g_out); return "glGetShaderiv";
    case 63: glLightfv(e_(), e_(), (const GLfloat *)g_in); return "glLightfv";
    case 64: glMaterialfv(e_(), e_(), (const GLfloat *)g_in); return "glMaterialfv";
    case 65: glGetLightfv(e_(), e_(), (GLfloat *)g_out); return "glGetLightfv";
    case 66: glFogf(e_(), f_()); return "glFogf";
    case 67: glStencilFunc(e_(), i_(), (GLuint)i_()); return "glStencilFunc";
    case 68: glStencilOp(e_(), e_(), e_()); return "glStencilOp";
    case 69: {
        const GLdouble plane[4] = {f_(), f_(), f_(), f_()};
        glClipPlane(e_(), plane);
        return "glClipPlane";
    }
    case 70: glDepthRange(f_(), f_()); return "glDepthRange";
    case 71: glPolygonOffset(f_(), f_()); return "glPolygonOffset";
    case 72: glColorMask((GLboolean)below(2), (GLboolean)below(2), (GLboolean)below(2), 1); return "glColorMask";
    case 73: glDeleteShader(n_()); return "glDeleteShader";
    case 74: glDeleteProgram(n_()); return "glDeleteProgram";
    case 75: glDetachShader(n_(), n_()); return "glDetachShader";
    case 76: glGetUniformLocation(n_(), below(2) ? "u[1]" : "f"); return "glGetUniformLocation";
    case 77: {
        GLint size = 0;
        GLenum type = 0;
        glGetActiveUniform(n_(), (GLuint)PICK(NAMES), s_(), NULL, &size, &type, (GLchar *)g_out);
        return "glGetActiveUniform";
    }
    case 78:
        glCopyTexSubImage2D(e_(), below(3) ? 0 : s_(), s_(), s_(), s_(), s_(), s_(), s_());
        return "glCopyTexSubImage2D";
    default: {
        GLsizei len = 0;
        glGetProgramInfoLog(n_(), s_(), &len, (GLchar *)g_out);
        return "glGetProgramInfoLog";
    }
    }
}

/* Undoes what the random calls may have changed that a plain draw depends on. */
static void reset(void)
{
    static const GLenum caps[] = {GL_LIGHTING, GL_DEPTH_TEST, GL_BLEND, GL_CULL_FACE, GL_FOG,
                                  GL_STENCIL_TEST, GL_ALPHA_TEST, GL_SCISSOR_TEST,
                                  GL_TEXTURE_1D, GL_TEXTURE_2D, GL_TEXTURE_3D,
                                  GL_TEXTURE_CUBE_MAP, GL_TEXTURE_GEN_S, GL_COLOR_MATERIAL,
                                  GL_COLOR_LOGIC_OP, GL_POLYGON_OFFSET_FILL, GL_LINE_STIPPLE,
                                  GL_POLYGON_STIPPLE};
    static const GLenum modes[] = {GL_TEXTURE, GL_PROJECTION, GL_MODELVIEW};
    size_t i;
    int k;
    glEnd();
    glEndList();
    glRenderMode(GL_RENDER);
    glUseProgram(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glDisableClientState(GL_VERTEX_ARRAY);
    for (k = 0; k < 16; k++)
        glDisableVertexAttribArray((GLuint)k);
    for (k = 0; k < 8; k++) {
        glActiveTexture(GL_TEXTURE0 + (GLenum)k);
        for (i = 0; i < sizeof caps / sizeof caps[0]; i++)
            glDisable(caps[i]);
    }
    glActiveTexture(GL_TEXTURE0);
    for (i = 0; i < sizeof modes / sizeof modes[0]; i++) {
        glMatrixMode(modes[i]);
        glLoadIdentity();
    }
    glViewport(0, 0, W, H);
    glDepthRange(0, 1);
    glColorMask(1, 1, 1, 1);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glShadeModel(GL_SMOOTH);
    while (glGetError() != GL_NO_ERROR)
        ;
}

/* Blue clear, a red quad over the middle half: checked at the centre and a corner. */
static void plain_draw(const char *key)
{
    glClearColor(0, 0, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glColor4f(1, 0, 0, 1);
    glBegin(GL_QUADS);
    glVertex2f(-0.5f, -0.5f);
    glVertex2f(0.5f, -0.5f);
    glVertex2f(0.5f, 0.5f);
    glVertex2f(-0.5f, 0.5f);
    glEnd();
    glFinish();
    {
        char k[64];
        snprintf(k, sizeof k, "%s_centre", key);
        value_pixel(k, W / 2, H / 2);
        snprintf(k, sizeof k, "%s_corner", key);
        value_pixel(k, 1, 1);
        snprintf(k, sizeof k, "%s_error", key);
        value(k, "0x%04x", glGetError());
    }
}

int main(int argc, char **argv)
{
    unsigned char *buffer, *fresh_buffer;
    OSMesaContext ctx, fresh;
    long calls, i;
    char path[4096];
    start(argc, argv);
    if (argc < 4)
        die("usage: %s OUT_DIR SEED CALLS", argv[0]);
    g_rng = strtoull(argv[2], NULL, 10);
    calls = strtol(argv[3], NULL, 10);
    g_in = calloc(IN_BYTES, 1);
    g_out = calloc(OUT_BYTES, 1);
    if (!g_in || !g_out)
        die("out of memory");
    /* Indices and object names in g_in stay below 4, floats are small: 0x3F000000 (0.5) in
     * every fourth word would make them huge, so the input is bytes 0..3. */
    for (i = 0; i < IN_BYTES; i++)
        g_in[i] = (unsigned char)(i % 4 == 0 ? (i / 4) % 4 : 0);
    snprintf(path, sizeof path, "%s/errors.txt", g_out_dir);
    g_errors = fopen(path, "w");
    if (!g_errors)
        die("cannot write %s", path);
    ctx = make_context(W, H, &buffer);
    for (i = 0; i < calls; i++) {
        const char *name = call();
        fprintf(g_errors, "%ld %s 0x%04x\n", i, name, glGetError());
    }
    fclose(g_errors);
    value("calls", "%ld", calls);
    reset();
    plain_draw("abused_context");
    fresh = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    fresh_buffer = calloc(W * H, 4);
    if (!fresh || !fresh_buffer || !OSMesaMakeCurrent(fresh, fresh_buffer, GL_UNSIGNED_BYTE, W, H))
        die("a fresh context after the random calls failed");
    plain_draw("fresh_context");
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(fresh);
    OSMesaDestroyContext(ctx);
    free(buffer);
    free(fresh_buffer);
    return 0;
}
