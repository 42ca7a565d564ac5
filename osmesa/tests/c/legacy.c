/* The legacy GL that batch renderers linked against libOSMesa use (gfsview-batch, wb_command,
 * gl2ps exports; osmesa-symbols notes): display lists, feedback mode, glPolygonMode,
 * glPolygonOffset, glLineStipple, glPushAttrib/glPopAttrib, glRasterPos with glDrawPixels and
 * glBitmap, glRectf, 1D and 3D textures, fog, clip planes and the stencil test. One image per
 * area, and the feedback buffer's tokens and coordinates as values.
 *
 * usage: legacy OUT_DIR */
#include "common.h"

#define W 64
#define H 64

static void ortho(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W, 0, H, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

static void frame(const char *name)
{
    glFinish();
    check_error(name);
    save_frame(name, W, H);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

static void display_lists(void)
{
    GLuint base = glGenLists(3);
    GLubyte order[3] = {2, 0, 1};
    value("gen_lists_nonzero", "%d", base != 0);
    glNewList(base, GL_COMPILE);
    glColor3f(1, 0, 0);
    glRectf(4, 4, 20, 20);
    glEndList();
    glNewList(base + 1, GL_COMPILE);
    glColor3f(0, 1, 0);
    glTranslatef(20, 0, 0);
    glRectf(4, 24, 20, 40);
    glEndList();
    /* COMPILE_AND_EXECUTE draws now and records. */
    glNewList(base + 2, GL_COMPILE_AND_EXECUTE);
    glColor3f(0, 0, 1);
    glRectf(44, 44, 60, 60);
    glEndList();
    value("is_list", "%d %d", glIsList(base + 1), glIsList(base + 7));
    check_error("display lists compiled");
    frame("list_compile_and_execute");
    glPushMatrix();
    glCallList(base);
    glCallList(base + 1);
    glPopMatrix();
    glListBase(base);
    glCallLists(3, GL_UNSIGNED_BYTE, order);
    glLoadIdentity();
    frame("list_call");
    glDeleteLists(base, 3);
    value("is_list_after_delete", "%d", glIsList(base));
}

static void feedback(void)
{
    GLfloat fb[64];
    GLint n, i;
    char line[1024] = "";
    glFeedbackBuffer(64, GL_2D, fb);
    glRenderMode(GL_FEEDBACK);
    glBegin(GL_TRIANGLES);
    glVertex2f(10, 10);
    glVertex2f(30, 10);
    glVertex2f(10, 30);
    glEnd();
    glPassThrough(7);
    glBegin(GL_LINES);
    glVertex2f(40, 40);
    glVertex2f(50, 45);
    glEnd();
    n = glRenderMode(GL_RENDER);
    value("feedback_values", "%d", n);
    for (i = 0; i < n && i < 64; i++) {
        char v[32];
        snprintf(v, sizeof v, "%g ", fb[i]);
        strncat(line, v, sizeof line - strlen(line) - 1);
    }
    value("feedback_tokens", "%s", line);
    check_error("feedback");
}

static void polygon_modes(void)
{
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glColor3f(1, 1, 0);
    glRectf(8, 8, 56, 56);
    glPolygonMode(GL_FRONT_AND_BACK, GL_POINT);
    glPointSize(3);
    glColor3f(0, 1, 1);
    glRectf(20, 20, 44, 44);
    glPointSize(1);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    /* Polygon offset: a co-planar red quad pushed behind a green one wins nowhere. */
    glEnable(GL_DEPTH_TEST);
    glColor3f(0, 0.5f, 0);
    glRectf(26, 26, 38, 38);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1, 1);
    glColor3f(1, 0, 0);
    glRectf(24, 24, 40, 40);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_LINE_STIPPLE);
    glLineStipple(2, 0x0F0F);
    glColor3f(1, 1, 1);
    glBegin(GL_LINES);
    glVertex2f(2, 60.5f);
    glVertex2f(62, 60.5f);
    glEnd();
    glDisable(GL_LINE_STIPPLE);
    frame("polygon_mode_offset_stipple");
}

static void attrib_stack(void)
{
    GLfloat c[4] = {0, 0, 0, 0};
    GLboolean depth;
    glColor3f(0.2f, 0.4f, 0.6f);
    glPushAttrib(GL_CURRENT_BIT | GL_ENABLE_BIT);
    glColor3f(1, 0, 0);
    glEnable(GL_DEPTH_TEST);
    glPopAttrib();
    glGetFloatv(GL_CURRENT_COLOR, c);
    depth = glIsEnabled(GL_DEPTH_TEST);
    value("pop_attrib_restores", "color %.3f %.3f %.3f depth_test %d", c[0], c[1], c[2], depth);
    check_error("attribute stack");
}

static void pixels_and_bitmaps(void)
{
    GLubyte img[8 * 8 * 4], bits[8] = {0xFF, 0x81, 0x81, 0x99, 0x99, 0x81, 0x81, 0xFF};
    int i;
    for (i = 0; i < 64; i++) {
        img[i * 4] = (GLubyte)(i * 4);
        img[i * 4 + 1] = (GLubyte)(255 - i * 4);
        img[i * 4 + 2] = 128;
        img[i * 4 + 3] = 255;
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glRasterPos2i(4, 4);
    glDrawPixels(8, 8, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glPixelZoom(2, 2);
    glRasterPos2i(20, 4);
    glDrawPixels(8, 8, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glPixelZoom(1, 1);
    glColor3f(1, 0.5f, 0);
    glRasterPos2i(40, 40);
    glBitmap(8, 8, 0, 0, 10, 0, bits);
    glBitmap(8, 8, 0, 0, 10, 0, bits);
    {
        GLint pos[4] = {0, 0, 0, 0};
        glGetIntegerv(GL_CURRENT_RASTER_POSITION, pos);
        value("raster_position_after_bitmaps", "%d %d", pos[0], pos[1]);
    }
    glRasterPos2i(4, 30);
    glCopyPixels(4, 4, 8, 8, GL_COLOR);
    frame("draw_pixels_bitmap_copy");
}

static void textures_1d_3d(void)
{
    GLubyte ramp[16 * 4], vol[4 * 4 * 4 * 4];
    GLuint t[2];
    int i;
    for (i = 0; i < 16; i++) {
        ramp[i * 4] = (GLubyte)(i * 16);
        ramp[i * 4 + 1] = 64;
        ramp[i * 4 + 2] = (GLubyte)(255 - i * 16);
        ramp[i * 4 + 3] = 255;
    }
    for (i = 0; i < 64; i++) {
        vol[i * 4] = (GLubyte)((i & 3) * 80);
        vol[i * 4 + 1] = (GLubyte)(((i >> 2) & 3) * 80);
        vol[i * 4 + 2] = (GLubyte)((i >> 4) * 80);
        vol[i * 4 + 3] = 255;
    }
    glGenTextures(2, t);
    glBindTexture(GL_TEXTURE_1D, t[0]);
    glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, ramp);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glEnable(GL_TEXTURE_1D);
    glColor3f(1, 1, 1);
    glBegin(GL_QUADS);
    /* Texel edges on pixel edges (4 pixels a texel), so nearest filtering is unambiguous. */
    glTexCoord1f(0);
    glVertex2f(0, 4);
    glTexCoord1f(1);
    glVertex2f(64, 4);
    glTexCoord1f(1);
    glVertex2f(64, 28);
    glTexCoord1f(0);
    glVertex2f(0, 28);
    glEnd();
    glDisable(GL_TEXTURE_1D);
    glBindTexture(GL_TEXTURE_3D, t[1]);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA, 4, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, vol);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glEnable(GL_TEXTURE_3D);
    glBegin(GL_QUADS);
    glTexCoord3f(0, 0, 0.6f);
    glVertex2f(4, 34);
    glTexCoord3f(1, 0, 0.6f);
    glVertex2f(60, 34);
    glTexCoord3f(1, 1, 0.6f);
    glVertex2f(60, 58);
    glTexCoord3f(0, 1, 0.6f);
    glVertex2f(4, 58);
    glEnd();
    glDisable(GL_TEXTURE_3D);
    glDeleteTextures(2, t);
    frame("textures_1d_3d");
}

static void fog_clip_stencil(void)
{
    const GLfloat fog_color[4] = {0.5f, 0.5f, 0.5f, 1};
    const GLdouble plane[4] = {1, 0, 0, -32}; /* keeps x >= 32 */
    glEnable(GL_FOG);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glFogf(GL_FOG_START, 0);
    glFogf(GL_FOG_END, 1);
    glFogfv(GL_FOG_COLOR, fog_color);
    glColor3f(1, 0, 0);
    glBegin(GL_QUADS);
    glVertex3f(2, 2, 0.0f);
    glVertex3f(30, 2, 0.0f);
    glVertex3f(30, 30, -0.9f);
    glVertex3f(2, 30, -0.9f);
    glEnd();
    glDisable(GL_FOG);
    glClipPlane(GL_CLIP_PLANE0, plane);
    glEnable(GL_CLIP_PLANE0);
    glColor3f(0, 1, 0);
    glRectf(20, 2, 62, 30);
    glDisable(GL_CLIP_PLANE0);
    /* Stencil: mark a square, then draw blue only outside it. */
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glColorMask(0, 0, 0, 0);
    glRectf(20, 40, 44, 60);
    glColorMask(1, 1, 1, 1);
    glStencilFunc(GL_NOTEQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glColor3f(0, 0, 1);
    glRectf(10, 36, 54, 62);
    glDisable(GL_STENCIL_TEST);
    frame("fog_clip_stencil");
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glDisable(GL_DITHER);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    ortho();
    display_lists();
    feedback();
    polygon_modes();
    attrib_stack();
    pixels_and_bitmaps();
    textures_1d_3d();
    fog_clip_stencil();
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
