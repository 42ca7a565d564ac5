/* References for engine/tests/pixels.rs from Mesa's llvmpipe through libOSMesa.so.8.
 * draw|copy: glDrawPixels and glCopyPixels with fractional zoom factors and raster
 * positions; prints the 32x32 RGBA8 result (bottom row first) as hex, one row a line.
 * read: glReadPixels of two known pixels in every colour format and type; prints
 * "format type hex" lines.
 * unpack: glDrawPixels of two pixels of a fixed byte (or float) pattern in every colour
 * format and type, read back as RGBA bytes; prints "format type hex" lines.
 * accum: a sequence of glAccum operations on a 4x1 strip; prints the strip's RGBA bytes
 * after each glAccum(GL_RETURN), one line each. */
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
    OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 16, NULL);
    if (!c || !OSMesaMakeCurrent(c, buf, GL_UNSIGNED_BYTE, W, H)) return 1;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    image(px);
    if (argc > 1 && strcmp(argv[1], "accum") == 0) {
        static const unsigned char a[16] = {51, 0, 255, 255, 10, 20, 30, 40,
                                            200, 100, 50, 25, 255, 255, 255, 255};
        static const unsigned char b[16] = {153, 0, 0, 255, 250, 240, 230, 220,
                                            1, 2, 3, 4, 128, 64, 32, 16};
        unsigned char out[16];
        glClearAccum(0.1f, -0.2f, 0.3f, 0.4f);
        glClear(GL_ACCUM_BUFFER_BIT);
        glAccum(GL_RETURN, 1.0f);
        glReadPixels(0, 0, 4, 1, GL_RGBA, GL_UNSIGNED_BYTE, out);
        for (int k = 0; k < 16; k++) printf("%02x", out[k]);
        printf("\n");
        glWindowPos2i(0, 0);
        glDrawPixels(4, 1, GL_RGBA, GL_UNSIGNED_BYTE, a);
        glAccum(GL_LOAD, 0.5f);
        glDrawPixels(4, 1, GL_RGBA, GL_UNSIGNED_BYTE, b);
        glAccum(GL_ACCUM, 0.5f);
        glAccum(GL_RETURN, 1.0f);
        glReadPixels(0, 0, 4, 1, GL_RGBA, GL_UNSIGNED_BYTE, out);
        for (int k = 0; k < 16; k++) printf("%02x", out[k]);
        printf("\n");
        glAccum(GL_ADD, -0.25f);
        glAccum(GL_MULT, 0.75f);
        glAccum(GL_RETURN, 1.5f);
        glReadPixels(0, 0, 4, 1, GL_RGBA, GL_UNSIGNED_BYTE, out);
        for (int k = 0; k < 16; k++) printf("%02x", out[k]);
        printf("\n");
        glAccum(GL_ACCUM, -0.3f);
        glAccum(GL_RETURN, 2.0f);
        glReadPixels(0, 0, 4, 1, GL_RGBA, GL_UNSIGNED_BYTE, out);
        for (int k = 0; k < 16; k++) printf("%02x", out[k]);
        printf("\n");
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "unpack") == 0) {
        static const GLenum formats[] = {GL_RED, GL_GREEN, GL_BLUE, GL_ALPHA, GL_RGB, GL_BGR,
                                         GL_RGBA, GL_BGRA, GL_LUMINANCE, GL_LUMINANCE_ALPHA};
        static const GLenum types[] = {GL_UNSIGNED_BYTE, GL_BYTE, GL_UNSIGNED_SHORT, GL_SHORT,
                                       GL_UNSIGNED_INT, GL_INT, GL_FLOAT,
                                       GL_UNSIGNED_BYTE_3_3_2, GL_UNSIGNED_BYTE_2_3_3_REV,
                                       GL_UNSIGNED_SHORT_5_6_5, GL_UNSIGNED_SHORT_5_6_5_REV,
                                       GL_UNSIGNED_SHORT_4_4_4_4, GL_UNSIGNED_SHORT_4_4_4_4_REV,
                                       GL_UNSIGNED_SHORT_5_5_5_1, GL_UNSIGNED_SHORT_1_5_5_5_REV,
                                       GL_UNSIGNED_INT_8_8_8_8, GL_UNSIGNED_INT_8_8_8_8_REV,
                                       GL_UNSIGNED_INT_10_10_10_2, GL_UNSIGNED_INT_2_10_10_10_REV};
        unsigned char bytes[64];
        float floats[16];
        for (int k = 0; k < 64; k++) bytes[k] = (unsigned char)(k * 37 + 11);
        for (int k = 0; k < 16; k++) floats[k] = 0.07f * k;
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        for (unsigned f = 0; f < sizeof formats / sizeof *formats; f++)
            for (unsigned t = 0; t < sizeof types / sizeof *types; t++) {
                unsigned char out[8];
                glClear(GL_COLOR_BUFFER_BIT);
                while (glGetError() != GL_NO_ERROR) {}
                glWindowPos2i(0, 0);
                glDrawPixels(2, 1, formats[f], types[t],
                             types[t] == GL_FLOAT ? (const void *)floats : (const void *)bytes);
                if (glGetError() != GL_NO_ERROR) continue;
                glReadPixels(0, 0, 2, 1, GL_RGBA, GL_UNSIGNED_BYTE, out);
                printf("%x %x ", formats[f], types[t]);
                for (int k = 0; k < 8; k++) printf("%02x", out[k]);
                printf("\n");
            }
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "read") == 0) {
        static const unsigned char two[8] = {255, 128, 0, 64, 0, 51, 204, 255};
        static const GLenum formats[] = {GL_RED, GL_GREEN, GL_BLUE, GL_ALPHA, GL_RGB, GL_BGR,
                                         GL_RGBA, GL_BGRA, GL_LUMINANCE, GL_LUMINANCE_ALPHA};
        static const GLenum types[] = {GL_UNSIGNED_BYTE, GL_BYTE, GL_UNSIGNED_SHORT, GL_SHORT,
                                       GL_UNSIGNED_INT, GL_INT, GL_FLOAT,
                                       GL_UNSIGNED_BYTE_3_3_2, GL_UNSIGNED_BYTE_2_3_3_REV,
                                       GL_UNSIGNED_SHORT_5_6_5, GL_UNSIGNED_SHORT_5_6_5_REV,
                                       GL_UNSIGNED_SHORT_4_4_4_4, GL_UNSIGNED_SHORT_4_4_4_4_REV,
                                       GL_UNSIGNED_SHORT_5_5_5_1, GL_UNSIGNED_SHORT_1_5_5_5_REV,
                                       GL_UNSIGNED_INT_8_8_8_8, GL_UNSIGNED_INT_8_8_8_8_REV,
                                       GL_UNSIGNED_INT_10_10_10_2, GL_UNSIGNED_INT_2_10_10_10_REV};
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glWindowPos2i(0, 0);
        glDrawPixels(2, 1, GL_RGBA, GL_UNSIGNED_BYTE, two);
        for (unsigned f = 0; f < sizeof formats / sizeof *formats; f++)
            for (unsigned t = 0; t < sizeof types / sizeof *types; t++) {
                unsigned char out[64];
                memset(out, 0, sizeof out);
                while (glGetError() != GL_NO_ERROR) {}
                glReadPixels(0, 0, 2, 1, formats[f], types[t], out);
                if (glGetError() != GL_NO_ERROR) continue;
                int n = 0;
                for (int k = 63; k >= 0; k--) if (out[k]) { n = k + 1; break; }
                printf("%x %x ", formats[f], types[t]);
                for (int k = 0; k < 32; k++) printf("%02x", out[k]);
                printf("\n");
                (void)n;
            }
        return 0;
    }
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
