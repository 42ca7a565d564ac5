/* Multisample renderbuffers (ARB_framebuffer_object): the sample counts a request gets, the
 * completeness and state queries, per-sample coverage, depth and stencil seen through a
 * resolving glBlitFramebuffer, GL_MULTISAMPLE and GL_SAMPLE_COVERAGE, and the errors of
 * reading from or blitting into a multisample framebuffer. llvmpipe uses the standard 4x
 * sample positions, so the resolved images are comparable pixel for pixel.
 *
 * usage: msaa OUT_DIR */
#include "common.h"

#define W 32
#define H 32

static GLuint g_ms_fbo, g_ms_color, g_ms_ds, g_resolve_fbo, g_resolve_color;

static GLuint renderbuffer(GLsizei samples, GLenum format)
{
    GLuint rb;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, W, H);
    return rb;
}

/* The sample count each request gets, and the error of one beyond GL_MAX_SAMPLES. */
static void sample_counts(void)
{
    GLint max = -1, got = -1;
    GLsizei s;
    GLuint rb;
    glGetIntegerv(GL_MAX_SAMPLES, &max);
    value("max_samples", "%d", max);
    for (s = 0; s <= max; s++) {
        rb = renderbuffer(s, GL_RGBA8);
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
        value("rgba8_samples_for", "%d %d", s, got);
        glDeleteRenderbuffers(1, &rb);
    }
    rb = renderbuffer(4, GL_DEPTH24_STENCIL8);
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    value("depth24_stencil8_samples_for", "4 %d", got);
    glDeleteRenderbuffers(1, &rb);
    rb = renderbuffer(max + 1, GL_RGBA8);
    check_error("samples_beyond_max");
    glDeleteRenderbuffers(1, &rb);
    check_error("sample_counts");
}

/* A 4x colour and a 1x depth image: FRAMEBUFFER_INCOMPLETE_MULTISAMPLE. */
static void completeness(void)
{
    GLuint fbo, c = renderbuffer(4, GL_RGBA8), d = renderbuffer(0, GL_DEPTH_COMPONENT24);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, d);
    value("mixed_samples_status", "0x%04x", glCheckFramebufferStatus(GL_FRAMEBUFFER));
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &c);
    glDeleteRenderbuffers(1, &d);
    check_error("completeness");
}

static void make_targets(void)
{
    GLint v = -1;
    g_ms_color = renderbuffer(4, GL_RGBA8);
    g_ms_ds = renderbuffer(4, GL_DEPTH24_STENCIL8);
    glGenFramebuffers(1, &g_ms_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g_ms_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g_ms_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              g_ms_ds);
    value("ms_status", "0x%04x", glCheckFramebufferStatus(GL_FRAMEBUFFER));
    glGetIntegerv(GL_SAMPLES, &v);
    value("ms_samples", "%d", v);
    glGetIntegerv(GL_SAMPLE_BUFFERS, &v);
    value("ms_sample_buffers", "%d", v);

    g_resolve_color = renderbuffer(0, GL_RGBA8);
    glGenFramebuffers(1, &g_resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g_resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              g_resolve_color);
    value("resolve_status", "0x%04x", glCheckFramebufferStatus(GL_FRAMEBUFFER));
    glGetIntegerv(GL_SAMPLES, &v);
    value("resolve_samples", "%d", v);
    glGetIntegerv(GL_SAMPLE_BUFFERS, &v);
    value("resolve_sample_buffers", "%d", v);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glGetIntegerv(GL_SAMPLE_BUFFERS, &v);
    value("default_sample_buffers", "%d", v);
    check_error("make_targets");
}

/* Binds the multisample framebuffer, pixel-space projection, clears to black. */
static void begin_ms(void)
{
    glBindFramebuffer(GL_FRAMEBUFFER, g_ms_fbo);
    glViewport(0, 0, W, H);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W, 0, H, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glClearColor(0, 0, 0, 1);
    glClearDepth(1);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

/* Resolves the multisample framebuffer into the single-sample one and saves it. */
static void resolve_and_save(const char *name)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g_resolve_fbo);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error(name);
    glBindFramebuffer(GL_FRAMEBUFFER, g_resolve_fbo);
    save_frame(name, W, H);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

/* A white triangle with edges of several slopes on black. */
static void edges(void)
{
    begin_ms();
    glColor3f(1, 1, 1);
    glBegin(GL_TRIANGLES);
    glVertex2f(2.3f, 1.7f);
    glVertex2f(29.6f, 6.2f);
    glVertex2f(11.1f, 30.4f);
    glEnd();
    resolve_and_save("edges");
}

/* The depth and stencil a resolving blit gives along row `y`, into a single-sample
 * DEPTH24_STENCIL8 framebuffer (which sample, or what combination, is the implementation's
 * choice; ours and Mesa's take sample 0). */
static void depth_stencil_resolve(const char *tag, int y)
{
    char line[W * 12], *at;
    int x;
    GLuint fbo, c = renderbuffer(0, GL_RGBA8), ds = renderbuffer(0, GL_DEPTH24_STENCIL8);
    GLfloat z[W];
    GLubyte st[W];
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, ds);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                      GL_NEAREST);
    check_error(tag);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, y, W, 1, GL_DEPTH_COMPONENT, GL_FLOAT, z);
    glReadPixels(0, y, W, 1, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, st);
    for (x = 0, at = line; x < W; x++)
        at += sprintf(at, " %.5f", z[x]);
    value(tag, "depth%s", line);
    for (x = 0, at = line; x < W; x++)
        at += sprintf(at, " %d", st[x]);
    value(tag, "stencil%s", line);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &c);
    glDeleteRenderbuffers(1, &ds);
    check_error("depth_stencil_read");
    glBindFramebuffer(GL_FRAMEBUFFER, g_ms_fbo);
}

/* Two intersecting quads, red rising in depth along x and green falling: per-sample depth makes
 * the pixels the intersection crosses mixtures of both. */
static void intersection(void)
{
    begin_ms();
    glEnable(GL_DEPTH_TEST);
    glBegin(GL_QUADS);
    glColor3f(1, 0, 0);
    glVertex3f(0, 0, 0.9f);
    glVertex3f(W, 0, -0.9f);
    glVertex3f(W, H, -0.9f);
    glVertex3f(0, H, 0.9f);
    glColor3f(0, 1, 0);
    glVertex3f(0, 0, -0.5f);
    glVertex3f(W, 0, 0.5f);
    glVertex3f(W, H, 0.7f);
    glVertex3f(0, H, -0.7f);
    glEnd();
    glDisable(GL_DEPTH_TEST);
    resolve_and_save("intersection");
    depth_stencil_resolve("intersection_resolved", 10);
}

/* A triangle writes stencil 1 per sample (colour masked off); a full-window blue quad drawn
 * where stencil is 1 inherits the triangle's edge coverage. */
static void stencil(void)
{
    begin_ms();
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glBegin(GL_TRIANGLES);
    glVertex2f(3.2f, 27.9f);
    glVertex2f(28.7f, 2.4f);
    glVertex2f(30.1f, 29.3f);
    glEnd();
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glStencilFunc(GL_EQUAL, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glColor3f(0, 0, 1);
    glRecti(0, 0, W, H);
    glDisable(GL_STENCIL_TEST);
    resolve_and_save("stencil");
    depth_stencil_resolve("stencil_resolved", 16);
}

/* GL_MULTISAMPLE off: the pixel centre decides for every sample. */
static void multisample_off(void)
{
    GLboolean on = GL_FALSE;
    glGetBooleanv(GL_MULTISAMPLE, &on);
    value("multisample_default", "%d", on);
    begin_ms();
    glDisable(GL_MULTISAMPLE);
    glColor3f(1, 1, 0);
    glBegin(GL_TRIANGLES);
    glVertex2f(2.3f, 1.7f);
    glVertex2f(29.6f, 6.2f);
    glVertex2f(11.1f, 30.4f);
    glEnd();
    glEnable(GL_MULTISAMPLE);
    resolve_and_save("multisample_off");
}

/* glSampleCoverage over a full-window quad: the resolved value is the fraction of samples the
 * coverage value selects (which samples is the implementation's choice). */
static void sample_coverage(void)
{
    static const float values[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    char key[64];
    int i, invert;
    for (invert = 0; invert < 2; invert++) {
        for (i = 0; i < 5; i++) {
            begin_ms();
            glEnable(GL_SAMPLE_COVERAGE);
            glSampleCoverage(values[i], invert ? GL_TRUE : GL_FALSE);
            glColor3f(1, 1, 1);
            glRecti(0, 0, W, H);
            glDisable(GL_SAMPLE_COVERAGE);
            glSampleCoverage(1.0f, GL_FALSE);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g_resolve_fbo);
            glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
            glBindFramebuffer(GL_FRAMEBUFFER, g_resolve_fbo);
            snprintf(key, sizeof key, "coverage_%s_%d", invert ? "invert" : "plain",
                     (int)(values[i] * 100));
            value_pixel(key, 5, 5);
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_error("sample_coverage");
}

/* GL_SAMPLE_ALPHA_TO_COVERAGE over a full-window quad of alpha a: a fraction of the samples
 * near a (the pattern, and any dithering, is the implementation's); with
 * GL_SAMPLE_ALPHA_TO_ONE the covered samples keep alpha 1. */
static void alpha_to_coverage(void)
{
    static const float values[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    char key[64];
    int i, one;
    for (one = 0; one < 2; one++) {
        for (i = 0; i < 5; i++) {
            begin_ms();
            glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
            if (one)
                glEnable(GL_SAMPLE_ALPHA_TO_ONE);
            glColor4f(1, 1, 1, values[i]);
            glRecti(0, 0, W, H);
            glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
            glDisable(GL_SAMPLE_ALPHA_TO_ONE);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g_resolve_fbo);
            glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
            glBindFramebuffer(GL_FRAMEBUFFER, g_resolve_fbo);
            snprintf(key, sizeof key, "alpha_to_coverage%s_%d", one ? "_to_one" : "",
                     (int)(values[i] * 100));
            value_pixel(key, 5, 5);
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_error("alpha_to_coverage");
}

/* Reads from and blits into a multisample framebuffer, and resolves that break the rules. */
static void errors(void)
{
    unsigned char px[4 * W * H];
    GLuint tex;
    glBindFramebuffer(GL_FRAMEBUFFER, g_ms_fbo);
    check_error("errors_start");
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    check_error("read_pixels_ms");
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 0, 0, 4, 4, 0);
    check_error("copy_tex_image_ms");
    glDeleteTextures(1, &tex);

    glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g_resolve_fbo);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W / 2, H / 2, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error("resolve_scaled");
    glBlitFramebuffer(0, 0, 8, 8, 4, 4, 12, 12, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error("resolve_moved");
    glBlitFramebuffer(0, 0, 8, 8, 8, 0, 0, 8, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error("resolve_mirrored");
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    check_error("resolve_linear");
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    check_error("resolve_depth_into_colour_only");

    glBindFramebuffer(GL_READ_FRAMEBUFFER, g_resolve_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g_ms_fbo);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error("blit_into_ms");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

/* A resolve straight into the OSMesa surface. */
static void resolve_to_surface(void)
{
    edges();
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g_ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    check_error("resolve_to_surface");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    save_frame("surface", W, H);
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    start(argc, argv);
    OSMesaContext ctx = make_context(W, H, &buffer);
    sample_counts();
    completeness();
    make_targets();
    edges();
    intersection();
    stencil();
    multisample_off();
    sample_coverage();
    alpha_to_coverage();
    errors();
    resolve_to_surface();
    check_error("end");
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
