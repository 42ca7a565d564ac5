/* The cost of 4x multisampling: the same frame (a lit, depth-tested mesh of 2 x 64 x 64
 * triangles filling most of the target, cleared first) drawn into a single-sample RGBA8 +
 * DEPTH24_STENCIL8 framebuffer object and into a 4x one followed by the resolving blit, at
 * SIZE x SIZE. Prints "single_ms", "msaa_ms" (median of the frames after a warm-up) and
 * their ratio. Run it against either library:
 *
 *     cc -O2 -std=c99 -D_POSIX_C_SOURCE=200809L osmesa/benches/c/msaa.c -o /tmp/msaa_bench \
 *        -lOSMesa -lm
 *     /tmp/msaa_bench [SIZE] [FRAMES]                           # Mesa's llvmpipe
 *     LD_LIBRARY_PATH=target/release /tmp/msaa_bench [SIZE] [FRAMES]   # ours
 */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"

#define GRID 64

static GLuint framebuffer(int samples, int size)
{
    GLuint fbo, rb[2];
    glGenRenderbuffers(2, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, size, size);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, size, size);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        fprintf(stderr, "framebuffer with %d samples incomplete\n", samples);
        exit(2);
    }
    return fbo;
}

/* A wavy height field over [-1, 1]^2 as triangle strips, lit per vertex. */
static void mesh(void)
{
    int i, j;
    for (j = 0; j < GRID; j++) {
        glBegin(GL_TRIANGLE_STRIP);
        for (i = 0; i <= GRID; i++) {
            int k;
            for (k = 0; k < 2; k++) {
                float x = -1.0f + 2.0f * (float)i / GRID, y = -1.0f + 2.0f * (float)(j + k) / GRID;
                float z = 0.1f * sinf(6.0f * x) * cosf(5.0f * y);
                glNormal3f(-0.6f * cosf(6.0f * x) * cosf(5.0f * y),
                           0.5f * sinf(6.0f * x) * sinf(5.0f * y), 1.0f);
                glVertex3f(x, y, z);
            }
        }
        glEnd();
    }
}

static double frame(GLuint fbo, GLuint resolve, int size)
{
    double t0 = now();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    mesh();
    if (resolve) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve);
        glBlitFramebuffer(0, 0, size, size, 0, 0, size, size, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glFinish();
    return now() - t0;
}

int main(int argc, char **argv)
{
    int size = argc > 1 ? atoi(argv[1]) : 512, frames = argc > 2 ? atoi(argv[2]) : 10, f;
    unsigned char *buffer = calloc((size_t)size * size, 4);
    double *single = malloc(sizeof(double) * (size_t)frames);
    double *msaa = malloc(sizeof(double) * (size_t)frames);
    GLfloat light[4] = {0.3f, 0.5f, 1.0f, 0.0f};
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    GLuint fbo1, fbo4, resolve;
    GLint samples = -1;
    if (!ctx || !buffer || !single || !msaa || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, size, size))
        return 2;
    fbo1 = framebuffer(0, size);
    resolve = framebuffer(0, size);
    fbo4 = framebuffer(4, size);
    glGetIntegerv(GL_SAMPLES, &samples);
    glViewport(0, 0, size, size);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.6, 0.6, -0.6, 0.6, 1.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -2.2f);
    glRotatef(-35.0f, 1.0f, 0.0f, 0.0f);
    glRotatef(20.0f, 0.0f, 0.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    glLightfv(GL_LIGHT0, GL_POSITION, light);
    glClearColor(0.1f, 0.1f, 0.2f, 1.0f);
    frame(fbo1, 0, size);
    frame(fbo4, resolve, size);
    for (f = 0; f < frames; f++) {
        single[f] = frame(fbo1, 0, size);
        msaa[f] = frame(fbo4, resolve, size);
    }
    printf("size %d frames %d samples %d\n", size, frames, samples);
    printf("single_ms %.2f\n", 1e3 * median(single, frames));
    printf("msaa_ms %.2f\n", 1e3 * median(msaa, frames));
    printf("ratio %.2f\n", median(msaa, frames) / median(single, frames));
    OSMesaDestroyContext(ctx);
    return 0;
}
