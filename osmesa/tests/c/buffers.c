/* What OSMesa tells about its buffers: OSMesaGetDepthBuffer (size, bytes per value, and the
 * values, bottom row first), OSMesaGetColorBuffer (the caller's own buffer), OSMesaGetIntegerv,
 * and the contexts OSMesaCreateContext, ...Ext and ...Attribs make or refuse.
 *
 * usage: buffers OUT_DIR */
#include "common.h"

#define W 20
#define H 10

static void integers(const char *key)
{
    GLint v[8];
    int i;
    const GLint names[8] = {OSMESA_WIDTH,     OSMESA_HEIGHT,     OSMESA_FORMAT,
                            OSMESA_TYPE,      OSMESA_ROW_LENGTH, OSMESA_Y_UP,
                            OSMESA_MAX_WIDTH, OSMESA_MAX_HEIGHT};
    for (i = 0; i < 8; i++) {
        v[i] = -12345;
        OSMesaGetIntegerv(names[i], &v[i]);
    }
    value(key, "width %d height %d format 0x%04x type 0x%04x row_length %d y_up %d", v[0], v[1],
          v[2], v[3], v[4], v[5]);
    /* The limits are the implementation's; GL 2.1 asks for at least 2048 (MAX_VIEWPORT_DIMS is
     * at least the largest renderbuffer, and Mesa's and ours are both far above that). */
    value("max_size_at_least_4096", "%d %d", v[6] >= 4096, v[7] >= 4096);
}

static void depth_values(OSMesaContext ctx)
{
    GLint w = -1, h = -1, bpv = -1;
    void *depth = NULL;
    GLboolean ok = OSMesaGetDepthBuffer(ctx, &w, &h, &bpv, &depth);
    value("depth_buffer", "ok %d width %d height %d bytes_per_value %d pointer %d", ok, w, h, bpv,
          depth != NULL);
    if (ok && depth && bpv == 4 && w == W && h == H) {
        const GLuint *z = depth;
        /* Bottom-up: row 0 is the bottom. The cleared value, the near quad's and the far
         * quad's; 24-bit depth as an unsigned integer in 32 bits. */
        value("depth_cleared_bottom_left", "%u", z[0]);
        value("depth_near_quad", "%u", z[2 * W + 3]);
        value("depth_far_quad", "%u", z[7 * W + 15]);
        value("depth_top_right", "%u", z[(H - 1) * W + (W - 1)]);
    }
}

static void depth_scene(void)
{
    glViewport(0, 0, W, H);
    glEnable(GL_DEPTH_TEST);
    glClearDepth(0.75);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W, 0, H, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    /* z = 0.5 in eye space is window depth 0.25 (glOrtho maps -z); z = -0.2 is 0.6. */
    glBegin(GL_QUADS);
    glVertex3f(0, 0, 0.5f);
    glVertex3f(8, 0, 0.5f);
    glVertex3f(8, 5, 0.5f);
    glVertex3f(0, 5, 0.5f);
    glVertex3f(12, 5, -0.2f);
    glVertex3f(18, 5, -0.2f);
    glVertex3f(18, 9, -0.2f);
    glVertex3f(12, 9, -0.2f);
    glEnd();
    glFinish();
}

static void attribs(void)
{
    const int compat21[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                            OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 2,
                            OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
    const int plain[] = {OSMESA_FORMAT, OSMESA_RGBA, 0};
    const int core[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_CORE_PROFILE, 0};
    const int v30[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                       OSMESA_CONTEXT_MINOR_VERSION, 0, 0};
    const int unknown[] = {OSMESA_FORMAT, OSMESA_RGBA, 0x7777, 1, 0};
    OSMesaContext c;
    c = OSMesaCreateContextAttribs(compat21, NULL);
    value("attribs_compat_2_1", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
    c = OSMesaCreateContextAttribs(plain, NULL);
    value("attribs_format_only", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
    c = OSMesaCreateContextAttribs(core, NULL);
    value("attribs_core_profile", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
    c = OSMesaCreateContextAttribs(v30, NULL);
    value("attribs_version_3_0", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
    c = OSMesaCreateContextAttribs(unknown, NULL);
    value("attribs_unknown_attribute", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
    c = OSMesaCreateContextExt(0x9999, 24, 8, 0, NULL);
    value("ext_unknown_format", "%d", c != NULL);
    if (c)
        OSMesaDestroyContext(c);
}

/* OSMesaColorClamp on a float buffer: GL_FALSE (the default, osmesa.h says) writes the
 * fragment colours unclamped, GL_TRUE clamps them to [0, 1]. */
static void color_clamp(void)
{
    float *buf = calloc(4 * 4, 4 * sizeof(float));
    OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, NULL);
    GLuint p;
    int clamp;
    if (!buf || !c || !OSMesaMakeCurrent(c, buf, GL_FLOAT, 4, 4))
        die("float context failed");
    p = build_program("clamp", "void main() { gl_Position = ftransform(); }",
                      "void main() { gl_FragColor = vec4(2.0, -1.0, 0.25, 1.5); }");
    glUseProgram(p);
    for (clamp = 1; clamp >= 0; clamp--) {
        char key[32];
        OSMesaColorClamp((GLboolean)clamp);
        glBegin(GL_QUADS);
        glVertex2f(-1, -1);
        glVertex2f(1, -1);
        glVertex2f(1, 1);
        glVertex2f(-1, 1);
        glEnd();
        glFinish();
        snprintf(key, sizeof key, "color_clamp_%d", clamp);
        value(key, "%g %g %g %g", buf[0], buf[1], buf[2], buf[3]);
    }
    check_error("OSMesaColorClamp");
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(c);
    free(buf);
}

int main(int argc, char **argv)
{
    unsigned char *buf = calloc(W * H, 4), *buf2 = calloc(W * H, 4);
    OSMesaContext ctx, plain, nodepth, shared;
    GLint w = -1, h = -1, format = -1;
    void *color = NULL;
    start(argc, argv);
    if (!buf || !buf2)
        die("out of memory");

    /* OSMesaCreateContext(f, s) is Ext(f, 24, 8, 0, s): a depth buffer of 24 bits. */
    plain = OSMesaCreateContext(OSMESA_RGBA, NULL);
    value("create_context", "%d", plain != NULL);
    if (!plain)
        die("OSMesaCreateContext failed");
    value("current_before_make_current_is_null", "%d", OSMesaGetCurrentContext() == NULL);
    value("make_current", "%d", OSMesaMakeCurrent(plain, buf, GL_UNSIGNED_BYTE, W, H));
    value("current_is_plain", "%d", OSMesaGetCurrentContext() == plain);
    {
        GLint bits[4] = {-1, -1, -1, -1};
        glGetIntegerv(GL_DEPTH_BITS, &bits[0]);
        glGetIntegerv(GL_STENCIL_BITS, &bits[1]);
        glGetIntegerv(GL_RED_BITS, &bits[2]);
        glGetIntegerv(GL_ALPHA_BITS, &bits[3]);
        value("create_context_bits", "depth %d stencil %d red %d alpha %d", bits[0], bits[1],
              bits[2], bits[3]);
        check_error("glGetIntegerv of the bit depths");
    }
    integers("integers_default");
    depth_scene();
    check_error("depth scene");
    depth_values(plain);
    value_pixel("color_inside_near_quad", 3, 2);

    value("color_buffer_ok", "%d", OSMesaGetColorBuffer(plain, &w, &h, &format, &color));
    value("color_buffer", "width %d height %d format 0x%04x is_callers %d", w, h, format,
          color == buf);
    /* Y_UP and ROW_LENGTH as OSMesaGetIntegerv sees them after OSMesaPixelStore. */
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    OSMesaPixelStore(OSMESA_ROW_LENGTH, W);
    integers("integers_after_pixel_store");
    OSMesaPixelStore(OSMESA_Y_UP, 1);
    OSMesaPixelStore(OSMESA_ROW_LENGTH, 0);

    /* A context without depth: no depth buffer to get. */
    nodepth = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, NULL);
    value("create_no_depth", "%d", nodepth != NULL);
    if (nodepth) {
        GLint bpv = -1;
        void *d = (void *)1;
        value("make_current_no_depth", "%d",
              OSMesaMakeCurrent(nodepth, buf2, GL_UNSIGNED_BYTE, W, H));
        glGetIntegerv(GL_DEPTH_BITS, &bpv);
        value("no_depth_bits", "%d", bpv);
        check_error("glGetIntegerv(GL_DEPTH_BITS)");
        value("no_depth_get_depth_buffer", "%d", OSMesaGetDepthBuffer(nodepth, &w, &h, &bpv, &d));
        value("no_depth_pointer_is_null", "%d", d == NULL);
    }
    /* Shared lists: a texture made in one context is visible in the other. */
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    shared = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, ctx);
    value("create_shared", "%d", shared != NULL);
    if (ctx && shared) {
        GLuint tex = 0;
        OSMesaMakeCurrent(ctx, buf2, GL_UNSIGNED_BYTE, W, H);
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        OSMesaMakeCurrent(shared, buf2, GL_UNSIGNED_BYTE, W, H);
        value("shared_texture_visible", "%d", glIsTexture(tex));
    }
    attribs();
    color_clamp();
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    if (shared)
        OSMesaDestroyContext(shared);
    if (ctx)
        OSMesaDestroyContext(ctx);
    if (nodepth)
        OSMesaDestroyContext(nodepth);
    OSMesaDestroyContext(plain);
    free(buf);
    free(buf2);
    return 0;
}
