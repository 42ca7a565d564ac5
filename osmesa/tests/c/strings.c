/* The GL strings and OSMesaGetProcAddress: every GL 1.1 name (Wine's opengl32 needs all 336)
 * and every exported name resolve, a non-GL name does not, and a function reached through the
 * returned pointer works.
 *
 * usage: strings OUT_DIR SYMBOLS_DIR   (SYMBOLS_DIR: osmesa/symbols, with gl11-entry-points.txt
 *                                        and exports.txt) */
#include "common.h"

#define W 8
#define H 8

/* Looks up every name in the file (one per line): the count found, and each missing name. */
static void lookup_all(const char *key, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[256];
    int total = 0, found = 0;
    if (!f)
        die("cannot read %s", path);
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = 0;
        if (!line[0])
            continue;
        total++;
        if (OSMesaGetProcAddress(line))
            found++;
        else
            value("missing", "%s %s", key, line);
    }
    fclose(f);
    value(key, "%d of %d", found, total);
}

/* A looked-up function as type T (through void (*)(void), the cast C allows between
 * function pointer types). */
#define PROC(T, name) ((T)(void (*)(void))OSMesaGetProcAddress(name))

typedef void (*clear_color_fn)(GLclampf, GLclampf, GLclampf, GLclampf);
typedef void (*clear_fn)(GLbitfield);
typedef const GLubyte *(*get_string_fn)(GLenum);

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    const char *s;
    char path[4096];
    start(argc, argv);
    if (argc < 3)
        die("usage: %s OUT_DIR SYMBOLS_DIR", argv[0]);
    ctx = make_context(W, H, &buffer);
    s = (const char *)glGetString(GL_VERSION);
    value("gl_version", "%s", s ? s : "(null)");
    s = (const char *)glGetString(GL_SHADING_LANGUAGE_VERSION);
    value("gl_shading_language_version", "%s", s ? s : "(null)");
    s = (const char *)glGetString(GL_VENDOR);
    value("gl_vendor", "%s", s ? s : "(null)");
    s = (const char *)glGetString(GL_RENDERER);
    value("gl_renderer", "%s", s ? s : "(null)");
    s = (const char *)glGetString(GL_EXTENSIONS);
    value("gl_extensions", "%s", s ? s : "(null)");
    check_error("glGetString");
    value("gl_get_string_unknown_is_null", "%d", glGetString(0x1234) == NULL);
    check_error("glGetString(0x1234)");

    snprintf(path, sizeof path, "%s/gl11-entry-points.txt", argv[2]);
    lookup_all("gl11_found", path);
    snprintf(path, sizeof path, "%s/exports.txt", argv[2]);
    lookup_all("exports_found", path);
    value("non_gl_name_is_null", "%d", OSMesaGetProcAddress("notAGLFunction") == NULL);
    value("empty_name_is_null", "%d", OSMesaGetProcAddress("") == NULL);

    /* Through the pointers alone, as GLFW and PyOpenGL's extension loader call GL. */
    {
        clear_color_fn cc = PROC(clear_color_fn, "glClearColor");
        clear_fn cl = PROC(clear_fn, "glClear");
        get_string_fn gs = PROC(get_string_fn, "glGetString");
        value("pointers_found", "%d", cc && cl && gs);
        if (cc && cl && gs) {
            cc(0, 1, 0, 1);
            cl(GL_COLOR_BUFFER_BIT);
            glFinish();
            value_pixel("pixel_after_clear_through_pointers", 2, 2);
            value("get_string_through_pointer_agrees", "%d",
                  gs(GL_VERSION) == glGetString(GL_VERSION));
        }
        value("proc_address_of_glClear_is_glClear", "%d",
              OSMesaGetProcAddress("glClear") == (OSMESAproc)glClear);
    }
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
