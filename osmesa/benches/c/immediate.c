/* Immediate-mode call cost: glColor4f, glNormal3f and glVertex3f, one of each per vertex, in
 * glBegin(GL_TRIANGLES)/glEnd batches of 3000 vertices, 1M vertices (3M calls) per round. The
 * triangles lie beyond the far plane, so the rasterizer does no work: what is timed is the
 * calls, and the vertex processing and clipping glEnd triggers.
 *
 * usage: immediate OUT_DIR ROUNDS
 * prints: calls_ns_per_call MEDIAN   (the calls alone, glEnd excluded)
 *         total_ns_per_call MEDIAN   (with glEnd and glFinish) */
#include "../../tests/c/common.h"
#include "bench.h"

#define VERTICES 1000000
#define BATCH 3000

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    int rounds, r, i, b;
    double calls[64], total[64];
    start(argc, argv);
    rounds = argc > 2 ? atoi(argv[2]) : 5;
    if (rounds < 1 || rounds > 64)
        die("ROUNDS must be 1..64");
    ctx = make_context(64, 64, &buffer);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_COLOR_MATERIAL);
    for (r = 0; r < rounds + 1; r++) {
        double t0 = now(), in_calls = 0;
        for (b = 0; b < VERTICES / BATCH; b++) {
            double c0 = now();
            glBegin(GL_TRIANGLES);
            for (i = 0; i < BATCH; i++) {
                float s = (float)(i % 97) * 0.01f;
                glColor4f(s, 0.5f, 1 - s, 1);
                glNormal3f(0, s, 1);
                glVertex3f(s, (float)(i % 3) * 0.1f, -5.0f);
            }
            in_calls += now() - c0;
            glEnd();
        }
        glFinish();
        /* Round 0 is the warm-up. */
        if (r > 0) {
            calls[r - 1] = in_calls * 1e9 / (3.0 * VERTICES);
            total[r - 1] = (now() - t0) * 1e9 / (3.0 * VERTICES);
        }
    }
    printf("calls_ns_per_call %.2f\n", median(calls, rounds));
    printf("total_ns_per_call %.2f\n", median(total, rounds));
    value("gl_error", "0x%04x", glGetError());
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
