/* A client that calls GL only through OSMesaGetProcAddress, as GLFW's OSMesa backend and
 * loaders like glad do: every gl* function the tutorial scene needs is looked up after
 * MakeCurrent and called through the pointer (the macros below redirect common.h's and
 * tutorial.h's calls), then four tutorial scenes are drawn. The binary imports no gl* symbol
 * (the test checks that with nm), so each call goes through a looked-up pointer.
 *
 * usage: proc_loader OUT_DIR SHADER_DIR */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

/* The functions, as an X-macro list: a pointer of each one's own type. */
#define GL_FUNCTIONS(X) \
    X(glActiveTexture) \
    X(glAttachShader) \
    X(glBindBuffer) \
    X(glBindTexture) \
    X(glBufferData) \
    X(glClear) \
    X(glClearColor) \
    X(glClearDepth) \
    X(glColor4f) \
    X(glColorPointer) \
    X(glCompileShader) \
    X(glCreateProgram) \
    X(glCreateShader) \
    X(glCullFace) \
    X(glDeleteBuffers) \
    X(glDeleteProgram) \
    X(glDeleteShader) \
    X(glDeleteTextures) \
    X(glDepthFunc) \
    X(glDisable) \
    X(glDrawElements) \
    X(glEnable) \
    X(glEnableClientState) \
    X(glFinish) \
    X(glFrontFace) \
    X(glGenBuffers) \
    X(glGenTextures) \
    X(glGetError) \
    X(glGetProgramInfoLog) \
    X(glGetProgramiv) \
    X(glGetShaderInfoLog) \
    X(glGetShaderiv) \
    X(glGetUniformLocation) \
    X(glLightModelfv) \
    X(glLightModeli) \
    X(glLightf) \
    X(glLightfv) \
    X(glLinkProgram) \
    X(glLoadIdentity) \
    X(glMaterialf) \
    X(glMaterialfv) \
    X(glMatrixMode) \
    X(glMultMatrixd) \
    X(glNormalPointer) \
    X(glPixelStorei) \
    X(glReadPixels) \
    X(glRotatef) \
    X(glShaderSource) \
    X(glTexCoordPointer) \
    X(glTexImage2D) \
    X(glTexParameteri) \
    X(glTranslated) \
    X(glUniform1f) \
    X(glUniform1i) \
    X(glUniform3f) \
    X(glUseProgram) \
    X(glVertexPointer) \
    X(glViewport) \

#define DECLARE(name) static __typeof__(&name) p_##name;
GL_FUNCTIONS(DECLARE)

#define glActiveTexture p_glActiveTexture
#define glAttachShader p_glAttachShader
#define glBindBuffer p_glBindBuffer
#define glBindTexture p_glBindTexture
#define glBufferData p_glBufferData
#define glClear p_glClear
#define glClearColor p_glClearColor
#define glClearDepth p_glClearDepth
#define glColor4f p_glColor4f
#define glColorPointer p_glColorPointer
#define glCompileShader p_glCompileShader
#define glCreateProgram p_glCreateProgram
#define glCreateShader p_glCreateShader
#define glCullFace p_glCullFace
#define glDeleteBuffers p_glDeleteBuffers
#define glDeleteProgram p_glDeleteProgram
#define glDeleteShader p_glDeleteShader
#define glDeleteTextures p_glDeleteTextures
#define glDepthFunc p_glDepthFunc
#define glDisable p_glDisable
#define glDrawElements p_glDrawElements
#define glEnable p_glEnable
#define glEnableClientState p_glEnableClientState
#define glFinish p_glFinish
#define glFrontFace p_glFrontFace
#define glGenBuffers p_glGenBuffers
#define glGenTextures p_glGenTextures
#define glGetError p_glGetError
#define glGetProgramInfoLog p_glGetProgramInfoLog
#define glGetProgramiv p_glGetProgramiv
#define glGetShaderInfoLog p_glGetShaderInfoLog
#define glGetShaderiv p_glGetShaderiv
#define glGetUniformLocation p_glGetUniformLocation
#define glLightModelfv p_glLightModelfv
#define glLightModeli p_glLightModeli
#define glLightf p_glLightf
#define glLightfv p_glLightfv
#define glLinkProgram p_glLinkProgram
#define glLoadIdentity p_glLoadIdentity
#define glMaterialf p_glMaterialf
#define glMaterialfv p_glMaterialfv
#define glMatrixMode p_glMatrixMode
#define glMultMatrixd p_glMultMatrixd
#define glNormalPointer p_glNormalPointer
#define glPixelStorei p_glPixelStorei
#define glReadPixels p_glReadPixels
#define glRotatef p_glRotatef
#define glShaderSource p_glShaderSource
#define glTexCoordPointer p_glTexCoordPointer
#define glTexImage2D p_glTexImage2D
#define glTexParameteri p_glTexParameteri
#define glTranslated p_glTranslated
#define glUniform1f p_glUniform1f
#define glUniform1i p_glUniform1i
#define glUniform3f p_glUniform3f
#define glUseProgram p_glUseProgram
#define glVertexPointer p_glVertexPointer
#define glViewport p_glViewport

#include "common.h"
#include "tutorial.h"

#define W 128
#define H 128

/* Looks every function up; returns how many were not found (each named in values.txt). */
static int load(void)
{
    int missing = 0;
#define LOAD(name)                                                                          \
    p_##name = (__typeof__(p_##name))(void (*)(void))OSMesaGetProcAddress(#name);           \
    if (!p_##name) {                                                                        \
        value("not_found", "%s", #name);                                                    \
        missing++;                                                                          \
    }
    GL_FUNCTIONS(LOAD)
#undef LOAD
    return missing;
}

int main(int argc, char **argv)
{
    static const char *scenes[] = {"toon3", "dirlight_pixel", "texture_modulate", "multitex_add"};
    unsigned char *buffer = calloc(W * H, 4);
    OSMesaContext ctx;
    size_t i, k;
    int missing;
    start(argc, argv);
    if (argc < 3)
        die("usage: %s OUT_DIR SHADER_DIR", argv[0]);
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!buffer || !ctx || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, W, H))
        die("no context");
    missing = load();
    value("functions_not_found", "%d", missing);
    if (missing)
        return 0;
    for (i = 0; i < sizeof scenes / sizeof scenes[0]; i++)
        for (k = 0; k < 16; k++)
            if (strcmp(TUT_SCENES[k].name, scenes[i]) == 0) {
                struct tut_prepared p;
                if (!tut_prepare(&TUT_SCENES[k], argv[2], W, H, 60, 40, &p))
                    continue;
                tut_draw(&p, 0);
                glFinish();
                check_error(scenes[i]);
                save_frame(scenes[i], W, H);
                tut_release(&p);
            }
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
