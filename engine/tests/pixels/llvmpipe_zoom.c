/* Reference images for engine/tests/pixels.rs: glDrawPixels and glCopyPixels with
 * fractional zoom factors and raster positions, drawn by Mesa's llvmpipe through
 * libOSMesa.so.8. Prints the 32x32 RGBA8 result (bottom row first) as hex, one row a line.
 * Usage: llvmpipe_zoom draw|copy */
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdio.h>
#include <string.h>

#define W 32
#define H 32

static void image(unsigned char *px) {
    /* 5x4 pixels, every one distinct: (40 i + 20, 50 j + 30, 7 i + 11 j, 255). */
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 5; i++) {
            unsigned char *p = px + 4 * (j * 5 + i);
            p[0] = 40 * i + 20;
            p[1] = 50 * j + 30;
            p[2] = 7 * i + 11 * j;
            p[3] = 255;
        }
}

int main(int argc, char **argv) {
    static unsigned char buf[W * H * 4];
    unsigned char px[5 * 4 * 4];
    OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!c || !OSMesaMakeCurrent(c, buf, GL_UNSIGNED_BYTE, W, H)) return 1;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    image(px);
    if (argc > 1 && strcmp(argv[1], "copy") == 0) {
        glWindowPos2f(2, 2);
        glDrawPixels(5, 4, GL_RGBA, GL_UNSIGNED_BYTE, px);
        glWindowPos2f(20.5f, 3.25f);
        glPixelZoom(1.5f, 2.25f);
        glCopyPixels(2, 2, 5, 4, GL_COLOR);
    } else {
        glWindowPos2f(3.3f, 20.6f);
        glPixelZoom(1.5f, -1.25f);
        glDrawPixels(5, 4, GL_RGBA, GL_UNSIGNED_BYTE, px);
        glWindowPos2f(12.7f, 2.2f);
        glPixelZoom(2.5f, 1.75f);
        glDrawPixels(5, 4, GL_RGBA, GL_UNSIGNED_BYTE, px);
    }
    glFinish();
    for (int y = 0; y < H; y++) {
        for (int x = 0; x < W * 4; x++) printf("%02x", buf[(y * W) * 4 + x]);
        printf("\n");
    }
    return 0;
}
