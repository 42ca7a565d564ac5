/* Every buffer format and type OSMesaMakeCurrent takes, each with the default layout,
 * OSMESA_ROW_LENGTH larger than the width, and OSMESA_Y_UP = 0; the caller's buffer is dumped
 * byte for byte after glFinish, with guard bytes around it that nothing may touch. Then a
 * resize by a second MakeCurrent, MakeCurrent's refusals, and the release by
 * MakeCurrent(NULL, NULL, 0, 0, 0).
 *
 * For each buffer NAME the program writes NAME.raw (the whole allocation: the image rows, the
 * row padding and the guard) and a line "buffer_NAME type bpp width height stride total" so
 * that the test knows which bytes are pixels.
 *
 * usage: formats OUT_DIR */
#include "common.h"

#define W 13
#define H 7
#define GUARD 64
#define FILL 0xA5

struct format {
    const char *name;
    GLenum format, type;
    int bpp;
};

static const struct format FORMATS[] = {
    {"rgba_ubyte", OSMESA_RGBA, GL_UNSIGNED_BYTE, 4},
    {"bgra_ubyte", OSMESA_BGRA, GL_UNSIGNED_BYTE, 4},
    {"argb_ubyte", OSMESA_ARGB, GL_UNSIGNED_BYTE, 4},
    {"rgb_ubyte", OSMESA_RGB, GL_UNSIGNED_BYTE, 3},
    {"bgr_ubyte", OSMESA_BGR, GL_UNSIGNED_BYTE, 3},
    {"rgba_ushort", OSMESA_RGBA, GL_UNSIGNED_SHORT, 8},
    {"bgra_ushort", OSMESA_BGRA, GL_UNSIGNED_SHORT, 8},
    {"argb_ushort", OSMESA_ARGB, GL_UNSIGNED_SHORT, 8},
    {"rgb_ushort", OSMESA_RGB, GL_UNSIGNED_SHORT, 6},
    {"rgba_float", OSMESA_RGBA, GL_FLOAT, 16},
    {"bgra_float", OSMESA_BGRA, GL_FLOAT, 16},
    {"argb_float", OSMESA_ARGB, GL_FLOAT, 16},
    {"rgb_float", OSMESA_RGB, GL_FLOAT, 12},
    {"rgb_565", OSMESA_RGB_565, GL_UNSIGNED_SHORT_5_6_5, 2},
};

static void dump(const char *name, const unsigned char *buf, size_t n)
{
    char path[4096];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s.raw", g_out_dir, name);
    f = fopen(path, "wb");
    if (!f)
        die("cannot write %s", path);
    fwrite(buf, 1, n, f);
    fclose(f);
}

/* An asymmetric picture of exactly representable colours, so that a swapped channel, a flipped
 * row order or a shifted row shows: a dark grey clear, a red left third, a green bottom row,
 * a blue pixel at the top left, a white pixel at the bottom right, and a flat-coloured
 * triangle (alpha 0.6) drawn through the rasterizer. */
static void picture(void)
{
    glViewport(0, 0, W, H);
    glDisable(GL_DITHER);
    glEnable(GL_SCISSOR_TEST);
    glClearColor(0.2f, 0.2f, 0.2f, 1);
    glScissor(0, 0, W, H);
    glClear(GL_COLOR_BUFFER_BIT);
    glClearColor(1, 0, 0, 1);
    glScissor(0, 0, W / 3, H);
    glClear(GL_COLOR_BUFFER_BIT);
    glClearColor(0, 1, 0, 0.5f);
    glScissor(0, 0, W, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glClearColor(0, 0, 1, 1);
    glScissor(0, H - 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glClearColor(1, 1, 1, 1);
    glScissor(W - 1, 0, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W, 0, H, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glColor4f(0.4f, 0.6f, 0.8f, 0.6f);
    glBegin(GL_TRIANGLES);
    glVertex2f(5, 2);
    glVertex2f(12, 2);
    glVertex2f(12, 6);
    glEnd();
    glFinish();
}

/* One format with one layout: row_length 0 means the width. */
static void one(const struct format *fm, int row_length, int y_up, const char *variant)
{
    char name[128];
    int rl = row_length ? row_length : W;
    size_t stride = (size_t)rl * fm->bpp, total = stride * H + GUARD;
    unsigned char *buf = malloc(total);
    OSMesaContext ctx = OSMesaCreateContextExt(fm->format, 24, 8, 0, NULL);
    GLboolean ok;
    snprintf(name, sizeof name, "%s%s", fm->name, variant);
    if (!buf)
        die("out of memory");
    memset(buf, FILL, total);
    if (!ctx) {
        value(name, "create failed");
        free(buf);
        return;
    }
    ok = OSMesaMakeCurrent(ctx, buf, fm->type, W, H);
    value(name, "make_current %d", ok);
    if (ok) {
        GLint got = -1;
        if (row_length)
            OSMesaPixelStore(OSMESA_ROW_LENGTH, row_length);
        OSMesaPixelStore(OSMESA_Y_UP, y_up);
        OSMesaGetIntegerv(OSMESA_ROW_LENGTH, &got);
        value(name, "row_length %d", got);
        OSMesaGetIntegerv(OSMESA_Y_UP, &got);
        value(name, "y_up %d", got);
        picture();
        check_error(name);
        {
            char key[160];
            snprintf(key, sizeof key, "buffer_%s", name);
            value(key, "0x%04x %d %d %d %zu %zu", fm->type, fm->bpp, W, H, stride, total);
        }
        dump(name, buf, total);
    }
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    free(buf);
}

/* A second MakeCurrent with another buffer and size resizes the framebuffer; the viewport is
 * left as it was (GL sets it only when a context is first made current). */
static void resize(void)
{
    size_t first_size = 16 * 16 * 4, second_size = 24 * 8 * 4 + GUARD;
    unsigned char *first = malloc(first_size), *second = malloc(second_size), *copy;
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    GLint vp[4] = {-1, -1, -1, -1}, wh[2] = {-1, -1};
    if (!first || !second || !ctx)
        die("resize set-up failed");
    memset(second, FILL, second_size);
    value("resize_first", "%d", OSMesaMakeCurrent(ctx, first, GL_UNSIGNED_BYTE, 16, 16));
    glGetIntegerv(GL_VIEWPORT, vp);
    value("resize_first_viewport", "%d %d %d %d", vp[0], vp[1], vp[2], vp[3]);
    glClearColor(1, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glFinish();
    copy = malloc(first_size);
    if (!copy)
        die("out of memory");
    memcpy(copy, first, first_size);
    value("resize_second", "%d", OSMesaMakeCurrent(ctx, second, GL_UNSIGNED_BYTE, 24, 8));
    glGetIntegerv(GL_VIEWPORT, vp);
    value("resize_second_viewport", "%d %d %d %d", vp[0], vp[1], vp[2], vp[3]);
    OSMesaGetIntegerv(OSMESA_WIDTH, &wh[0]);
    OSMesaGetIntegerv(OSMESA_HEIGHT, &wh[1]);
    value("resize_second_size", "%d %d", wh[0], wh[1]);
    glViewport(0, 0, 24, 8);
    glClearColor(0, 1, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glColor3f(0, 0, 1);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glBegin(GL_QUADS);
    glVertex2f(0, -1);
    glVertex2f(1, -1);
    glVertex2f(1, 1);
    glVertex2f(0, 1);
    glEnd();
    glFinish();
    check_error("resize");
    value("resize_first_buffer_untouched", "%d", memcmp(copy, first, first_size) == 0);
    value("buffer_resized", "0x%04x 4 24 8 96 %zu", GL_UNSIGNED_BYTE, second_size);
    dump("resized", second, second_size);
    /* Back to the first buffer: its old picture is still what the buffer holds. */
    value("resize_back", "%d", OSMesaMakeCurrent(ctx, first, GL_UNSIGNED_BYTE, 16, 16));
    value_pixel("resize_back_pixel", 3, 3);
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    free(first);
    free(second);
    free(copy);
}

/* MakeCurrent refuses what it cannot draw into, and releases with NULL. */
static void refusals_and_release(void)
{
    unsigned char *buf = malloc(64 * 64 * 16);
    OSMesaContext rgba = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    OSMesaContext c565 = OSMesaCreateContextExt(OSMESA_RGB_565, 16, 0, 0, NULL);
    if (!buf || !rgba)
        die("set-up failed");
    value("refuse_565_type_on_rgba", "%d",
          OSMesaMakeCurrent(rgba, buf, GL_UNSIGNED_SHORT_5_6_5, 8, 8));
    value("refuse_bad_type", "%d", OSMesaMakeCurrent(rgba, buf, GL_INT, 8, 8));
    value("refuse_null_buffer", "%d", OSMesaMakeCurrent(rgba, NULL, GL_UNSIGNED_BYTE, 8, 8));
    value("refuse_zero_width", "%d", OSMesaMakeCurrent(rgba, buf, GL_UNSIGNED_BYTE, 0, 8));
    value("refuse_negative_height", "%d", OSMesaMakeCurrent(rgba, buf, GL_UNSIGNED_BYTE, 8, -1));
    value("create_565", "%d", c565 != NULL);
    if (c565)
        value("refuse_ubyte_on_565", "%d", OSMesaMakeCurrent(c565, buf, GL_UNSIGNED_BYTE, 8, 8));
    value("current_after_refusals_is_null", "%d", OSMesaGetCurrentContext() == NULL);
    value("refuse_too_wide", "%d",
          OSMesaMakeCurrent(rgba, buf, GL_UNSIGNED_BYTE, 1 << 20, 1));
    value("make_current", "%d", OSMesaMakeCurrent(rgba, buf, GL_UNSIGNED_BYTE, 8, 8));
    value("current_is_rgba", "%d", OSMesaGetCurrentContext() == rgba);
    value("release", "%d", OSMesaMakeCurrent(NULL, NULL, 0, 0, 0));
    value("current_after_release_is_null", "%d", OSMesaGetCurrentContext() == NULL);
    value("release_again", "%d", OSMesaMakeCurrent(NULL, NULL, 0, 0, 0));
    OSMesaDestroyContext(rgba);
    if (c565)
        OSMesaDestroyContext(c565);
    free(buf);
}

int main(int argc, char **argv)
{
    size_t i;
    start(argc, argv);
    for (i = 0; i < sizeof FORMATS / sizeof FORMATS[0]; i++) {
        one(&FORMATS[i], 0, 1, "");
        one(&FORMATS[i], 17, 1, "_rowlength17");
        one(&FORMATS[i], 0, 0, "_ydown");
    }
    resize();
    refusals_and_release();
    return 0;
}
