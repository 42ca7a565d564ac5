/* Frame time of the 16 tutorial scenes through the C ABI: each scene prepared on a fresh
 * context at W x H (the torus of 20,000 triangles, as benches/ draws them through the Rust
 * API), one warm-up frame (the JIT and llvmpipe compile at first draw), then FRAMES timed
 * frames of clear + draw + glFinish. The last frame of each scene is written as NAME.pam so
 * that the runner can check both libraries drew the same picture.
 *
 * usage: scenes OUT_DIR SHADER_DIR W H FRAMES [SCENE...]
 * prints: frame_ms NAME MEDIAN MIN */
#include "../../tests/c/common.h"
#include "../../tests/c/tutorial.h"
#include "bench.h"

static void one(const struct tut_scene *s, const char *shader_dir, int w, int h, int frames)
{
    unsigned char *buffer = malloc((size_t)w * h * 4);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    struct tut_prepared p;
    double t[256], lo;
    int f;
    if (!buffer || !ctx || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, w, h))
        die("no context at %dx%d", w, h);
    if (!tut_prepare(s, shader_dir, w, h, 125, 80, &p)) {
        printf("frame_ms %s failed failed\n", s->name);
        return;
    }
    tut_draw(&p, 0);
    glFinish();
    for (f = 0; f < frames; f++) {
        double t0 = now();
        tut_draw(&p, (float)(f + 1));
        glFinish();
        t[f] = (now() - t0) * 1e3;
    }
    lo = t[0];
    for (f = 1; f < frames; f++)
        lo = t[f] < lo ? t[f] : lo;
    printf("frame_ms %s %.3f %.3f\n", s->name, median(t, frames), lo);
    fflush(stdout);
    write_pam_rows(s->name, w, h, buffer, (size_t)w * 4);
    tut_release(&p);
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    free(buffer);
}

int main(int argc, char **argv)
{
    int w, h, frames, i, k;
    start(argc, argv);
    if (argc < 6)
        die("usage: %s OUT_DIR SHADER_DIR W H FRAMES [SCENE...]", argv[0]);
    w = atoi(argv[3]);
    h = atoi(argv[4]);
    frames = atoi(argv[5]);
    if (w < 1 || h < 1 || frames < 1 || frames > 256)
        die("bad size or frame count");
    for (i = 0; i < 16; i++) {
        int wanted = argc == 6;
        for (k = 6; k < argc; k++)
            wanted |= strcmp(argv[k], TUT_SCENES[i].name) == 0;
        if (wanted)
            one(&TUT_SCENES[i], argv[2], w, h, frames);
    }
    return 0;
}
