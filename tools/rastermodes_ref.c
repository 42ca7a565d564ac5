/* Reference images for engine/tests/rasterization_modes.rs: the scenes of that test drawn
 * by Mesa's llvmpipe through libOSMesa.so.8, 64x64 RGBA8, written as binary PAM files
 * (bottom row first, as glReadPixels returns them). Regenerate with
 *   tools/rastermodes_ref.sh
 * which builds this file against libosmesa6 and writes tests/reference/llvmpipe/rastermodes/.
 * Every scene: identity matrices, black clear, white drawing colour; coordinates below are
 * window pixels, converted to NDC as x / 32 - 1. */
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 64
static unsigned char buf[W * W * 4];

static float ndc(float v) { return v / 32.0f - 1.0f; }
static void vtx(float x, float y) { glVertex2f(ndc(x), ndc(y)); }

static void reset(void) {
    glDisable(GL_BLEND);
    glDisable(GL_LINE_SMOOTH);
    glDisable(GL_POINT_SMOOTH);
    glLineWidth(1.0f);
    glPointSize(1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glColor3f(1, 1, 1);
}

static void save(const char *dir, const char *name) {
    char path[512];
    glFinish();
    snprintf(path, sizeof path, "%s/%s.pam", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) { perror(path); exit(1); }
    fprintf(f, "P7\nWIDTH %d\nHEIGHT %d\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n", W, W);
    /* OSMesa's buffer has row 0 at the bottom (OSMESA_Y_UP). */
    fwrite(buf, 1, sizeof buf, f);
    fclose(f);
}

/* Aliased wide lines at slopes the diamond rule leaves to the implementation. */
static void wide_lines(void) {
    static const float l[][5] = {
        {3.0f, 4.5f, 10.5f, 44.5f, 30.5f},
        {2.0f, 10.3f, 4.2f, 25.7f, 50.1f},
        {5.0f, 30.2f, 60.1f, 60.6f, 40.3f},
        {1.0f, 2.7f, 58.2f, 22.1f, 40.9f},
    };
    for (unsigned i = 0; i < sizeof l / sizeof l[0]; i++) {
        glLineWidth(l[i][0]);
        glBegin(GL_LINES);
        vtx(l[i][1], l[i][2]);
        vtx(l[i][3], l[i][4]);
        glEnd();
    }
}

/* Antialiased lines blended SRC_ALPHA, ONE_MINUS_SRC_ALPHA. */
static void smooth_lines(void) {
    static const float l[][5] = {
        {1.0f, 4.5f, 10.5f, 44.5f, 30.5f},
        {1.5f, 10.3f, 4.2f, 25.7f, 50.1f},
        {3.0f, 30.2f, 60.1f, 60.6f, 40.3f},
        {2.0f, 40.5f, 4.0f, 60.5f, 20.0f},
    };
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_LINE_SMOOTH);
    for (unsigned i = 0; i < sizeof l / sizeof l[0]; i++) {
        glLineWidth(l[i][0]);
        glBegin(GL_LINES);
        vtx(l[i][1], l[i][2]);
        vtx(l[i][3], l[i][4]);
        glEnd();
    }
}

/* Antialiased points of several sizes. */
static void smooth_points(void) {
    static const float p[][3] = {
        {1.5f, 8.3f, 8.6f}, {3.0f, 20.5f, 10.5f}, {5.5f, 40.2f, 12.7f},
        {8.0f, 12.0f, 40.0f}, {12.3f, 44.4f, 44.1f},
    };
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_POINT_SMOOTH);
    for (unsigned i = 0; i < sizeof p / sizeof p[0]; i++) {
        glPointSize(p[i][0]);
        glBegin(GL_POINTS);
        vtx(p[i][1], p[i][2]);
        glEnd();
    }
}

/* A rotated quad and a triangle as outlines, one quad edge unflagged. */
static void polygon_lines(void) {
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glBegin(GL_QUADS);
    vtx(32.3f, 4.1f);
    glEdgeFlag(GL_FALSE);
    vtx(58.7f, 30.2f);
    glEdgeFlag(GL_TRUE);
    vtx(33.1f, 57.9f);
    vtx(6.2f, 31.4f);
    glEnd();
    glBegin(GL_TRIANGLES);
    vtx(20.2f, 20.7f);
    vtx(44.9f, 24.3f);
    vtx(30.6f, 44.8f);
    glEnd();
}

int main(int argc, char **argv) {
    if (argc != 2) { fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]); return 2; }
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, W, W)) {
        fprintf(stderr, "OSMesa context failed\n");
        return 1;
    }
    fprintf(stderr, "GL_RENDERER %s, GL_VERSION %s\n", glGetString(GL_RENDERER), glGetString(GL_VERSION));
    glViewport(0, 0, W, W);
    reset(); wide_lines(); save(argv[1], "wide_lines");
    reset(); smooth_lines(); save(argv[1], "smooth_lines");
    reset(); smooth_points(); save(argv[1], "smooth_points");
    reset(); polygon_lines(); save(argv[1], "polygon_lines");
    OSMesaDestroyContext(ctx);
    return 0;
}
