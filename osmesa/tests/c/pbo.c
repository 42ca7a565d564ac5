/* Pixel buffer objects (GL 2.1, ARB_pixel_buffer_object): glReadPixels, glGetTexImage,
 * glGetPolygonStipple and glGetPixelMap into a pack buffer; glTexImage2D, glTexSubImage2D,
 * glDrawPixels, glBitmap, glPolygonStipple and glPixelMap from an unpack buffer; each at an
 * offset and under row length, alignment and skip state; the bindings and their queries; the
 * errors (out of range, misaligned offsets, mapped buffers); and glPushClientAttrib.
 *
 * The pointer arguments are offsets while a buffer is bound: the library must never
 * dereference them (an offset such as 4 is not a readable address, so a library that did would
 * crash here).
 *
 * usage: pbo OUT_DIR */
#include "common.h"

#define W 64
#define H 64
#define OFFSET(n) ((void *)(size_t)(n))

static GLint integer(GLenum pname)
{
    GLint v = -1;
    glGetIntegerv(pname, &v);
    return v;
}

/* A sum over bytes that also weighs their positions, so that a byte in the wrong place shows. */
static unsigned long checksum(const unsigned char *p, size_t n)
{
    unsigned long s = 0;
    size_t i;
    for (i = 0; i < n; i++)
        s = s * 31 + p[i];
    return s;
}

/* The whole store of the buffer bound to `target`, read with glMapBuffer: its size (and its
 * checksum when `sum`, for contents that must be exact) as a value line, and a copy in `out`
 * (at least `n` bytes). */
static void mapped_contents(const char *key, GLenum target, unsigned char *out, size_t n,
                            int sum)
{
    GLint size = -1;
    const unsigned char *p = glMapBuffer(target, GL_READ_ONLY);
    glGetBufferParameteriv(target, GL_BUFFER_SIZE, &size);
    if (p && size >= 0 && (size_t)size <= n) {
        memcpy(out, p, (size_t)size);
        value(key, "size %d checksum %lu", size, sum ? checksum(p, (size_t)size) : 0);
    } else {
        value(key, "unmapped %d", p != NULL);
    }
    value("unmap", "%s %d", key, glUnmapBuffer(target));
    check_error(key);
}

/* Two rectangles and a smooth-shaded triangle: something to read back with every byte
 * position mattering. */
static void scene(void)
{
    glClearColor(0.2f, 0.4f, 0.6f, 0.8f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    glScissor(5, 7, 20, 11);
    glClearColor(1, 0, 0.5f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    glBegin(GL_TRIANGLES);
    glColor4f(1, 1, 0, 1);
    glVertex2f(-0.2f, -0.9f);
    glColor4f(0, 1, 1, 1);
    glVertex2f(0.95f, -0.5f);
    glColor4f(1, 0, 1, 1);
    glVertex2f(0.3f, 0.9f);
    glEnd();
}

/* glReadPixels into a pack buffer at an offset, rows of 70 pixels aligned to 8, 3 rows and 2
 * pixels skipped, as GL_RGB: the PBO contents and the same read into client memory. */
static void pack_paths(void)
{
    GLuint buf;
    const int rowlen = 70, skip_rows = 3, skip_pixels = 2, off = 16;
    const int row = (rowlen * 3 + 7) / 8 * 8;
    const size_t size = off + (size_t)row * (H + skip_rows) + 40;
    unsigned char *fill = malloc(size), *pbo = malloc(size), *client = malloc(size);
    unsigned char *img = malloc(W * H * 4);
    int x, y;
    if (!fill || !pbo || !client || !img)
        die("out of memory");
    memset(fill, 0xA5, size);
    scene();
    glGenBuffers(1, &buf);
    value("pack_binding_before", "%d", integer(GL_PIXEL_PACK_BUFFER_BINDING));
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buf);
    value("pack_binding_is_buffer", "%d", integer(GL_PIXEL_PACK_BUFFER_BINDING) == (GLint)buf);
    glBufferData(GL_PIXEL_PACK_BUFFER, (GLsizeiptr)size, fill, GL_STREAM_READ);
    glPixelStorei(GL_PACK_ALIGNMENT, 8);
    glPixelStorei(GL_PACK_ROW_LENGTH, rowlen);
    glPixelStorei(GL_PACK_SKIP_ROWS, skip_rows);
    glPixelStorei(GL_PACK_SKIP_PIXELS, skip_pixels);
    glReadPixels(0, 0, W, H, GL_RGB, GL_UNSIGNED_BYTE, OFFSET(off));
    check_error("read_pixels_to_pbo");
    /* The triangle's edges may round differently: the pixels are compared as an image. */
    mapped_contents("pack_rgb", GL_PIXEL_PACK_BUFFER, pbo, size, 0);
    /* The same read into client memory writes the same bytes. */
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    memcpy(client, fill, size);
    glReadPixels(0, 0, W, H, GL_RGB, GL_UNSIGNED_BYTE, client + off);
    check_error("read_pixels_to_client");
    value("pack_matches_client", "%d", memcmp(pbo, client, size) == 0);
    /* Only the addressed bytes are written. */
    {
        size_t k, kept = 0, addressed = 0;
        for (k = 0; k < size; k++) {
            int in_image = 0;
            if (k >= (size_t)off + (size_t)row * skip_rows) {
                size_t r = (k - off) / row, c = (k - off) % row;
                in_image = r < (size_t)(H + skip_rows) && c >= 3 * (size_t)skip_pixels &&
                           c < 3 * (size_t)(skip_pixels + W);
            }
            if (in_image)
                addressed++;
            else
                kept += pbo[k] == 0xA5;
        }
        value("pack_bytes", "addressed %zu kept %zu of %zu", addressed, kept, size - addressed);
    }
    /* The packed pixels back into an image. */
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            const unsigned char *p = pbo + off + (size_t)row * (y + skip_rows) +
                                     3 * (size_t)(x + skip_pixels);
            unsigned char *q = img + 4 * ((size_t)y * W + x);
            q[0] = p[0], q[1] = p[1], q[2] = p[2], q[3] = 255;
        }
    write_pam_rows("pack_rgb", W, H, img, W * 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glPixelStorei(GL_PACK_SKIP_ROWS, 0);
    glPixelStorei(GL_PACK_SKIP_PIXELS, 0);

    /* Floats at an offset that is a multiple of 4, then the errors. */
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buf);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(10, 10, 2, 2, GL_RGBA, GL_FLOAT, OFFSET(8));
    check_error("read_pixels_float_offset_8");
    glReadPixels(10, 10, 2, 2, GL_RGBA, GL_FLOAT, OFFSET(6));
    check_error("read_pixels_float_offset_6");
    glReadPixels(10, 10, 2, 2, GL_RGB, GL_UNSIGNED_SHORT_5_6_5, OFFSET(3));
    check_error("read_pixels_565_offset_3");
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(size - 100));
    check_error("read_pixels_past_end");
    glMapBuffer(GL_PIXEL_PACK_BUFFER, GL_READ_WRITE);
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(0));
    check_error("read_pixels_mapped");
    glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
    mapped_contents("pack_after_errors", GL_PIXEL_PACK_BUFFER, pbo, size, 0);
    {
        const float *f = (const float *)(pbo + 8);
        value("float_pixel", "%.6f %.6f %.6f %.6f", f[0], f[1], f[2], f[3]);
    }
    glDeleteBuffers(1, &buf);
    value("pack_binding_after_delete", "%d", integer(GL_PIXEL_PACK_BUFFER_BINDING));
    free(fill);
    free(pbo);
    free(client);
    free(img);
}

/* An 8x8 RGBA texture from an unpack buffer (at offset 12, rows of 10 texels, 1 row and 3
 * texels skipped), a 2x2 sub-image from it too, drawn over the whole frame (texel edges on pixel
 * edges, so nearest filtering is exact); then glGetTexImage into a pack buffer. */
static void texture_paths(void)
{
    GLuint bufs[2], tex;
    /* The image's span from offset 12 is 364 bytes: 4 to spare, so offset 16 passes the end. */
    unsigned char data[12 + 4 * 10 * 9 + 4], got[256 + 8];
    int i, j;
    memset(data, 0, sizeof data);
    for (j = 0; j < 8; j++)
        for (i = 0; i < 8; i++) {
            unsigned char *t = data + 12 + 4 * (10 * (j + 1) + i + 3);
            t[0] = (unsigned char)(30 * i + 10);
            t[1] = (unsigned char)(30 * j + 5);
            t[2] = (unsigned char)((i ^ j) * 35);
            t[3] = 255;
        }
    glGenBuffers(2, bufs);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, bufs[0]);
    value("unpack_binding_is_buffer", "%d",
          integer(GL_PIXEL_UNPACK_BUFFER_BINDING) == (GLint)bufs[0]);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, sizeof data, data, GL_STATIC_DRAW);
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 10);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 1);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 3);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(12));
    check_error("tex_image_from_pbo");
    /* Texels (2..4, 5..7) from the rows at the start of the image (skips still apply). */
    glTexSubImage2D(GL_TEXTURE_2D, 0, 2, 5, 2, 2, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(0));
    check_error("tex_sub_image_from_pbo");
    /* Errors: past the end, misaligned shorts, mapped. */
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 8, 8, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(16));
    check_error("tex_sub_image_past_end");
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_SHORT, OFFSET(1));
    check_error("tex_sub_image_misaligned");
    glMapBuffer(GL_PIXEL_UNPACK_BUFFER, GL_WRITE_ONLY);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(12));
    check_error("tex_image_mapped");
    glUnmapBuffer(GL_PIXEL_UNPACK_BUFFER);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);

    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0);
    glVertex2f(-1, -1);
    glTexCoord2f(1, 0);
    glVertex2f(1, -1);
    glTexCoord2f(1, 1);
    glVertex2f(1, 1);
    glTexCoord2f(0, 1);
    glVertex2f(-1, 1);
    glEnd();
    glDisable(GL_TEXTURE_2D);
    check_error("textured_quad");
    save_frame("tex_from_pbo", W, H);

    /* glGetTexImage into a pack buffer at offset 4; then one that does not fit. */
    glBindBuffer(GL_PIXEL_PACK_BUFFER, bufs[1]);
    glBufferData(GL_PIXEL_PACK_BUFFER, sizeof got, NULL, GL_STREAM_READ);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(4));
    check_error("get_tex_image_to_pbo");
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, OFFSET(12));
    check_error("get_tex_image_past_end");
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, OFFSET(0));
    check_error("get_tex_image_float_too_big");
    mapped_contents("get_tex_image", GL_PIXEL_PACK_BUFFER, got, sizeof got, 1);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glDeleteBuffers(2, bufs);
    glDeleteTextures(1, &tex);
}

/* glDrawPixels of a 6x5 RGB image (alignment 2: rows of 18 bytes) and glBitmap of a 9x4
 * bitmap, both from one unpack buffer; a polygon stipple from it; pixel maps through both
 * kinds of buffer. */
static void draw_paths(void)
{
    GLuint bufs[2];
    unsigned char data[512], stip[200];
    float map[4] = {0.0f, 0.25f, 0.75f, 1.0f}, back[8];
    GLushort smap[4] = {3, 2, 1, 0};
    int i, j;
    memset(data, 0, sizeof data);
    for (j = 0; j < 5; j++)
        for (i = 0; i < 6; i++) {
            unsigned char *p = data + 2 + 18 * j + 3 * i;
            p[0] = (unsigned char)(40 * i + 15);
            p[1] = (unsigned char)(50 * j + 20);
            p[2] = (unsigned char)(200 - 30 * i);
        }
    /* The bitmap at 100: rows of 2 bytes (alignment 2), MSB first. */
    for (j = 0; j < 4; j++) {
        data[100 + 2 * j] = (unsigned char)(0xA5 >> j);
        data[101 + 2 * j] = (unsigned char)(j & 1 ? 0x80 : 0x00);
    }
    /* The stipple at 200: 32 rows of 4 bytes. */
    for (j = 0; j < 32; j++)
        for (i = 0; i < 4; i++)
            data[200 + 4 * j + i] = (unsigned char)(j & 2 ? 0xCC : 0x33);
    /* The float map at 360, the ushort map at 378. */
    memcpy(data + 360, map, sizeof map);
    memcpy(data + 378, smap, sizeof smap);
    glGenBuffers(2, bufs);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, bufs[0]);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, sizeof data, data, GL_STATIC_DRAW);

    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
    glWindowPos2i(4, 6);
    glDrawPixels(6, 5, GL_RGB, GL_UNSIGNED_BYTE, OFFSET(2));
    check_error("draw_pixels_from_pbo");
    glPixelZoom(3, 2);
    glWindowPos2i(20, 6);
    glDrawPixels(6, 5, GL_RGB, GL_UNSIGNED_BYTE, OFFSET(2));
    glPixelZoom(1, 1);
    check_error("draw_pixels_zoomed_from_pbo");
    glDrawPixels(6, 5, GL_RGB, GL_UNSIGNED_SHORT, OFFSET(3));
    check_error("draw_pixels_misaligned");
    glDrawPixels(6, 30, GL_RGB, GL_UNSIGNED_BYTE, OFFSET(2));
    check_error("draw_pixels_past_end");
    glColor4f(1, 1, 1, 1);
    glWindowPos2i(8, 30);
    glBitmap(9, 4, 0, 0, 12, 0, OFFSET(100));
    glBitmap(9, 4, 0, 0, 12, 0, OFFSET(100));
    check_error("bitmap_from_pbo");
    {
        GLfloat rp[4];
        glGetFloatv(GL_CURRENT_RASTER_POSITION, rp);
        value("raster_after_bitmaps", "%.1f %.1f", rp[0], rp[1]);
    }
    glBitmap(9, 400, 0, 0, 0, 0, OFFSET(100));
    check_error("bitmap_past_end");
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);

    glPolygonStipple(OFFSET(200));
    check_error("polygon_stipple_from_pbo");
    glPolygonStipple(OFFSET(400));
    check_error("polygon_stipple_past_end");
    glEnable(GL_POLYGON_STIPPLE);
    glColor4f(0, 1, 0, 1);
    glRectf(-0.2f, 0.2f, 0.9f, 0.9f);
    glDisable(GL_POLYGON_STIPPLE);
    check_error("stippled_rect");
    save_frame("draw_pixels_bitmap_stipple", W, H);

    glPixelMapfv(GL_PIXEL_MAP_I_TO_R, 4, OFFSET(360));
    check_error("pixel_map_fv_from_pbo");
    glPixelMapusv(GL_PIXEL_MAP_S_TO_S, 4, OFFSET(378));
    check_error("pixel_map_usv_from_pbo");
    glPixelMapfv(GL_PIXEL_MAP_I_TO_G, 4, OFFSET(362));
    check_error("pixel_map_fv_misaligned");
    glPixelMapfv(GL_PIXEL_MAP_I_TO_G, 256, OFFSET(0));
    check_error("pixel_map_fv_past_end");
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glGetPixelMapfv(GL_PIXEL_MAP_I_TO_R, back);
    value("map_i_to_r", "%.3f %.3f %.3f %.3f", back[0], back[1], back[2], back[3]);

    /* Back out through a pack buffer: the stipple at 3, the maps at 148 and 156. Not through
     * glGetPixelMapuiv, whose values differ whatever the destination, which is not what this
     * test is about: Mesa 22.3 truncates colour maps (ours rounds) and writes the float bits of
     * GL_PIXEL_MAP_S_TO_S. */
    glBindBuffer(GL_PIXEL_PACK_BUFFER, bufs[1]);
    glBufferData(GL_PIXEL_PACK_BUFFER, sizeof stip, NULL, GL_STREAM_READ);
    glGetPolygonStipple(OFFSET(3));
    check_error("get_polygon_stipple_to_pbo");
    glGetPixelMapusv(GL_PIXEL_MAP_S_TO_S, OFFSET(148));
    check_error("get_pixel_map_usv_to_pbo");
    glGetPixelMapfv(GL_PIXEL_MAP_I_TO_R, OFFSET(156));
    check_error("get_pixel_map_fv_to_pbo");
    glGetPixelMapfv(GL_PIXEL_MAP_I_TO_R, OFFSET(134));
    check_error("get_pixel_map_fv_misaligned");
    glGetPixelMapfv(GL_PIXEL_MAP_I_TO_R, OFFSET(196));
    check_error("get_pixel_map_fv_past_end");
    glGetPolygonStipple(OFFSET(100));
    check_error("get_polygon_stipple_past_end");
    mapped_contents("stipple_and_maps", GL_PIXEL_PACK_BUFFER, stip, sizeof stip, 1);
    value("stipple_round_trip", "%d", memcmp(stip + 3, data + 200, 128) == 0);
    {
        GLushort us[4];
        float f[4];
        memcpy(us, stip + 148, sizeof us);
        memcpy(f, stip + 156, sizeof f);
        value("map_s_to_s_usv", "%u %u %u %u", us[0], us[1], us[2], us[3]);
        value("map_i_to_r_fv", "%.3f %.3f %.3f %.3f", f[0], f[1], f[2], f[3]);
    }
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glDeleteBuffers(2, bufs);
}

/* glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT) and the bindings. */
static void client_attrib(void)
{
    GLuint bufs[2];
    glGenBuffers(2, bufs);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, bufs[0]);
    glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, bufs[1]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPopClientAttrib();
    value("after_pop", "unpack_is_first %d pack %d alignment %d",
          integer(GL_PIXEL_UNPACK_BUFFER_BINDING) == (GLint)bufs[0],
          integer(GL_PIXEL_PACK_BUFFER_BINDING), integer(GL_UNPACK_ALIGNMENT));
    check_error("client_attrib");
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glDeleteBuffers(2, bufs);
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glDisable(GL_DITHER);
    pack_paths();
    texture_paths();
    draw_paths();
    client_attrib();
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
