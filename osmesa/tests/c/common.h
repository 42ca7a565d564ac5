/* Shared by the test programs of osmesa/tests (and the benchmarks of osmesa/benches): context
 * set-up, the tutorial's shader helpers, and the two kinds of output the Rust tests compare.
 *
 * Every program is built once against Mesa's headers and libOSMesa.so, then run twice as the
 * same binary (Mesa's library, then ours through LD_LIBRARY_PATH), so both runs feed the
 * library exactly the same calls. A program writes into the directory named by argv[1]:
 *   - images, NAME.pam: PAM (P7) RGB_ALPHA, 8 bits, top row first;
 *   - values.txt: one fact per line, "key value...", compared line by line with Mesa's
 *     (some keys are allowed to differ; the Rust test says which and why).
 * It exits non-zero only when it cannot go on (no context, unwritable output); a wrong GL
 * result is a value for the test to compare, not a reason to stop.
 *
 * GL 1.2-2.1 functions are called directly (GL_GLEXT_PROTOTYPES): libOSMesa exports every gl*
 * name, and linked clients such as gfsview bind them that way. */
#ifndef OSMESA_TEST_COMMON_H
#define OSMESA_TEST_COMMON_H

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *g_out_dir = ".";
static FILE *g_values;

/* Prints to stderr and exits 2: the run produced nothing to compare. */
static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "fatal: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    exit(2);
}

/* Writes the path of the libOSMesa this process loaded to library.txt, so that the test can
 * check that each run used the library it meant (LD_LIBRARY_PATH did its work). */
static void record_library(void)
{
    char line[4608], path[4096];
    FILE *maps = fopen("/proc/self/maps", "r"), *out;
    snprintf(path, sizeof path, "%s/library.txt", g_out_dir);
    out = fopen(path, "w");
    if (!out)
        die("cannot write %s", path);
    while (maps && fgets(line, sizeof line, maps)) {
        char *slash = strchr(line, '/');
        if (slash && strstr(slash, "libOSMesa")) {
            fputs(slash, out);
            break;
        }
    }
    if (maps)
        fclose(maps);
    fclose(out);
}

/* argv[1] is the output directory; values.txt is opened there. */
static void start(int argc, char **argv)
{
    char path[4096];
    if (argc < 2)
        die("usage: %s OUT_DIR [ARGS...]", argv[0]);
    g_out_dir = argv[1];
    record_library();
    snprintf(path, sizeof path, "%s/values.txt", g_out_dir);
    g_values = fopen(path, "w");
    if (!g_values)
        die("cannot write %s", path);
}

/* One line of values.txt. */
static void value(const char *key, const char *fmt, ...)
{
    va_list ap;
    fprintf(g_values, "%s ", key);
    va_start(ap, fmt);
    vfprintf(g_values, fmt, ap);
    va_end(ap);
    fputc('\n', g_values);
    fflush(g_values);
}

/* Records glGetError after a step: "error STEP 0x0500". Mesa and we must agree on GL's error
 * model, so these lines are compared like any other. Drains the error flags. */
static void check_error(const char *step)
{
    GLenum e;
    int n = 0;
    while ((e = glGetError()) != GL_NO_ERROR && n < 8) {
        value("error", "%s 0x%04x", step, e);
        n++;
    }
    if (n == 0)
        value("error", "%s none", step);
}

/* Writes rows (bottom row first, as GL stores them, `stride` bytes apart) as NAME.pam, top row
 * first. */
static void write_pam_rows(const char *name, int w, int h, const unsigned char *bottom_up,
                           size_t stride)
{
    char path[4096];
    FILE *f;
    int y;
    snprintf(path, sizeof path, "%s/%s.pam", g_out_dir, name);
    f = fopen(path, "wb");
    if (!f)
        die("cannot write %s", path);
    fprintf(f, "P7\nWIDTH %d\nHEIGHT %d\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n", w, h);
    for (y = h - 1; y >= 0; y--)
        fwrite(bottom_up + (size_t)y * stride, 1, (size_t)w * 4, f);
    fclose(f);
}

/* glReadPixels of the whole w x h color buffer as RGBA bytes, written as NAME.pam. */
static void save_frame(const char *name, int w, int h)
{
    unsigned char *px = malloc((size_t)w * h * 4);
    if (!px)
        die("out of memory");
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px);
    write_pam_rows(name, w, h, px, (size_t)w * 4);
    free(px);
}

/* The RGBA bytes of one pixel (x, y from the bottom left), as a value line. */
static void value_pixel(const char *key, int x, int y)
{
    unsigned char p[4] = {0, 0, 0, 0};
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, y, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, p);
    value(key, "%d %d %d %d", p[0], p[1], p[2], p[3]);
}

/* An RGBA/GL_UNSIGNED_BYTE context (24-bit depth, 8-bit stencil) made current on a buffer of
 * its own, with the viewport set to it. */
static OSMesaContext make_context(int w, int h, unsigned char **buffer)
{
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!ctx)
        die("OSMesaCreateContextExt failed");
    *buffer = calloc((size_t)w * h, 4);
    if (!*buffer)
        die("out of memory");
    if (!OSMesaMakeCurrent(ctx, *buffer, GL_UNSIGNED_BYTE, w, h))
        die("OSMesaMakeCurrent failed");
    glViewport(0, 0, w, h);
    return ctx;
}

/* The whole file at `path`, NUL-terminated (the tutorial's textFileRead). */
static char *text_file_read(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *s;
    long n;
    if (!f)
        die("cannot read %s", path);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    s = malloc((size_t)n + 1);
    if (!s || fread(s, 1, (size_t)n, f) != (size_t)n)
        die("cannot read %s", path);
    s[n] = 0;
    fclose(f);
    return s;
}

/* The whole file dir/name (the path is built per call, so that threads can read at once). */
static char *text_file_read_in(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return text_file_read(path);
}

/* The tutorial's printShaderInfoLog, returning whether a log was printed; the log itself goes
 * to stdout (its wording is the implementation's own, so it is not compared). */
static int print_shader_info_log(GLuint obj)
{
    int infologLength = 0, charsWritten = 0;
    char *infoLog;
    glGetShaderiv(obj, GL_INFO_LOG_LENGTH, &infologLength);
    if (infologLength > 1) {
        infoLog = malloc((size_t)infologLength);
        glGetShaderInfoLog(obj, infologLength, &charsWritten, infoLog);
        printf("%s\n", infoLog);
        free(infoLog);
        return charsWritten == infologLength - 1 ? 1 : -1;
    }
    return 0;
}

/* The tutorial's printProgramInfoLog. */
static int print_program_info_log(GLuint obj)
{
    int infologLength = 0, charsWritten = 0;
    char *infoLog;
    glGetProgramiv(obj, GL_INFO_LOG_LENGTH, &infologLength);
    if (infologLength > 1) {
        infoLog = malloc((size_t)infologLength);
        glGetProgramInfoLog(obj, infologLength, &charsWritten, infoLog);
        printf("%s\n", infoLog);
        free(infoLog);
        return charsWritten == infologLength - 1 ? 1 : -1;
    }
    return 0;
}

/* Compiles and links a program from two sources; on failure records the statuses and returns
 * 0. `tag` names it in values.txt. */
static GLuint build_program(const char *tag, const char *vs, const char *fs)
{
    GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER), p;
    GLint cv = 0, cf = 0, lk = 0;
    glShaderSource(v, 1, &vs, NULL);
    glShaderSource(f, 1, &fs, NULL);
    glCompileShader(v);
    glCompileShader(f);
    glGetShaderiv(v, GL_COMPILE_STATUS, &cv);
    glGetShaderiv(f, GL_COMPILE_STATUS, &cf);
    p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &lk);
    if (!cv || !cf || !lk) {
        print_shader_info_log(v);
        print_shader_info_log(f);
        print_program_info_log(p);
        value("build_failed", "%s %d %d %d", tag, cv, cf, lk);
        return 0;
    }
    /* Flagged only: they go with the program. */
    glDeleteShader(v);
    glDeleteShader(f);
    return p;
}

#endif
