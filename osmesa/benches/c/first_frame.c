/* First-frame time of a tutorial program: from OSMesaCreateContextExt through MakeCurrent,
 * compiling and linking the scene's shaders, uploading the torus and textures, the first draw
 * and glFinish, in a process that has drawn nothing before (the runner starts one per scene,
 * with Mesa's on-disk shader cache disabled, so both libraries compile cold). The program's
 * own work comes first, untimed: reading the shader files and computing the torus and the
 * texture images (about 8 ms for the rings texture alone), the same for both libraries.
 *
 * usage: first_frame OUT_DIR SHADER_DIR SCENE W H
 * prints: first_frame_ms SCENE MS */
#include "../../tests/c/common.h"
#include "../../tests/c/tutorial.h"
#include "bench.h"

int main(int argc, char **argv)
{
    const struct tut_scene *s = NULL;
    struct tut_prepared p;
    struct tut_data d;
    OSMesaContext ctx;
    unsigned char *buffer;
    double t0;
    int i, w, h;
    start(argc, argv);
    if (argc < 6)
        die("usage: %s OUT_DIR SHADER_DIR SCENE W H", argv[0]);
    for (i = 0; i < 16; i++)
        if (strcmp(argv[3], TUT_SCENES[i].name) == 0)
            s = &TUT_SCENES[i];
    w = atoi(argv[4]);
    h = atoi(argv[5]);
    if (!s || w < 1 || h < 1)
        die("unknown scene %s or bad size", argv[3]);
    buffer = malloc((size_t)w * h * 4);
    if (!buffer)
        die("out of memory");
    tut_load(s, argv[2], 125, 80, &d);
    t0 = now();
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, w, h))
        die("no context");
    if (!tut_upload(s, &d, w, h, &p))
        die("%s did not build", s->name);
    tut_draw(&p, 0);
    glFinish();
    printf("first_frame_ms %s %.3f\n", s->name, (now() - t0) * 1e3);
    OSMesaDestroyContext(ctx);
    tut_free(&d);
    free(buffer);
    return 0;
}
