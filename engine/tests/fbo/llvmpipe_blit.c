/* Blits through Mesa's libOSMesa (llvmpipe), for engine/tests/fbo.rs: an 8x8 RGBA8
 * renderbuffer holding the test's pattern is blitted into a cleared 16x16 one for each
 * case; each case prints the 16x16 destination, bottom row first, as hex bytes on one
 * line. */
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>

static const int cases[][9] = {
#include "blit_cases.h"
};

int main(void) {
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    static unsigned char surface[16 * 16 * 4];
    if (!ctx || !OSMesaMakeCurrent(ctx, surface, GL_UNSIGNED_BYTE, 16, 16)) {
        fprintf(stderr, "no OSMesa context\n");
        return 1;
    }
    GLuint rb[2], fb[2];
    glGenRenderbuffers(2, rb);
    glGenFramebuffers(2, fb);
    for (int i = 0; i < 2; i++) {
        int size = i == 0 ? 8 : 16;
        glBindRenderbuffer(GL_RENDERBUFFER, rb[i]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, size, size);
        glBindFramebuffer(GL_FRAMEBUFFER, fb[i]);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[i]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            fprintf(stderr, "incomplete framebuffer\n");
            return 1;
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fb[0]);
    glEnable(GL_SCISSOR_TEST);
    for (int y = 0; y < 8; y++)
        for (int x = 0; x < 8; x++) {
            glScissor(x, y, 1, 1);
            glClearColor(x * 30 / 255.0f, y * 30 / 255.0f, (x + y) * 10 / 255.0f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
        }
    glDisable(GL_SCISSOR_TEST);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const int *k = cases[c];
        glBindFramebuffer(GL_FRAMEBUFFER, fb[1]);
        glClearColor(0, 0, 0, 0);
        glClear(GL_COLOR_BUFFER_BIT);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fb[0]);
        glBlitFramebuffer(k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], GL_COLOR_BUFFER_BIT,
                          k[8] ? GL_LINEAR : GL_NEAREST);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fb[1]);
        unsigned char out[16 * 16 * 4];
        glReadPixels(0, 0, 16, 16, GL_RGBA, GL_UNSIGNED_BYTE, out);
        for (int i = 0; i < 16 * 16 * 4; i++)
            printf("%02x", out[i]);
        printf("\n");
    }
    if (glGetError() != GL_NO_ERROR) {
        fprintf(stderr, "GL error\n");
        return 1;
    }
    OSMesaDestroyContext(ctx);
    return 0;
}
