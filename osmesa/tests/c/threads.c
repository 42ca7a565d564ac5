/* Eight threads, each with its own context and buffer, drawing eight different tutorial scenes
 * at the same time (released together by a barrier, several frames each); then the same eight
 * one after another on the main thread. Each thread's image must be identical to its
 * sequential one, and OSMesaGetCurrentContext must give each thread its own handle.
 *
 * usage: threads OUT_DIR SHADER_DIR */
#include <pthread.h>

#include "common.h"
#include "tutorial.h"

#define THREADS 8
#define W 64
#define H 64
#define FRAMES 3

static const char *g_shader_dir;
static pthread_barrier_t g_barrier;

struct job {
    int index;
    const struct tut_scene *scene;
    unsigned char *buffer;
    int current_is_own, built, error;
};

/* Creates the context, draws FRAMES frames (the last one kept in the buffer), destroys it. */
static void render(struct job *j, int wait)
{
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    struct tut_prepared p;
    int f;
    if (!ctx || !OSMesaMakeCurrent(ctx, j->buffer, GL_UNSIGNED_BYTE, W, H)) {
        j->built = -1;
        if (wait)
            pthread_barrier_wait(&g_barrier);
        return;
    }
    j->current_is_own = OSMesaGetCurrentContext() == ctx;
    j->built = tut_prepare(j->scene, g_shader_dir, W, H, 40, 24, &p);
    if (wait)
        pthread_barrier_wait(&g_barrier);
    for (f = 0; f < FRAMES && j->built; f++) {
        tut_draw(&p, (float)(100 + f));
        glFinish();
    }
    j->current_is_own &= OSMesaGetCurrentContext() == ctx;
    j->error = (int)glGetError();
    if (j->built)
        tut_release(&p);
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(ctx);
}

static void *thread_main(void *arg)
{
    render(arg, 1);
    return NULL;
}

int main(int argc, char **argv)
{
    struct job parallel[THREADS], sequential[THREADS];
    pthread_t threads[THREADS];
    int i;
    start(argc, argv);
    if (argc < 3)
        die("usage: %s OUT_DIR SHADER_DIR", argv[0]);
    g_shader_dir = argv[2];
    /* Scenes 1, 3, ... 15: a mix of vertex-lit, pixel-lit and textured ones, with `time`. */
    for (i = 0; i < THREADS; i++) {
        const struct tut_scene *s = &TUT_SCENES[(2 * i + 3) % 16];
        memset(&parallel[i], 0, sizeof parallel[i]);
        parallel[i].index = i;
        parallel[i].scene = s;
        parallel[i].buffer = calloc(W * H, 4);
        sequential[i] = parallel[i];
        sequential[i].buffer = calloc(W * H, 4);
        if (!parallel[i].buffer || !sequential[i].buffer)
            die("out of memory");
    }
    pthread_barrier_init(&g_barrier, NULL, THREADS);
    for (i = 0; i < THREADS; i++)
        if (pthread_create(&threads[i], NULL, thread_main, &parallel[i]))
            die("pthread_create failed");
    for (i = 0; i < THREADS; i++)
        pthread_join(threads[i], NULL);
    pthread_barrier_destroy(&g_barrier);
    value("main_thread_has_no_current_context", "%d", OSMesaGetCurrentContext() == NULL);
    for (i = 0; i < THREADS; i++)
        render(&sequential[i], 0);
    for (i = 0; i < THREADS; i++) {
        char key[64], name[64];
        snprintf(key, sizeof key, "thread_%d", i);
        value(key, "%s built %d %d current_is_own %d error 0x%04x %d identical %d",
              parallel[i].scene->name, parallel[i].built, sequential[i].built,
              parallel[i].current_is_own, parallel[i].error, sequential[i].error,
              memcmp(parallel[i].buffer, sequential[i].buffer, W * H * 4) == 0);
        snprintf(name, sizeof name, "thread_%s", parallel[i].scene->name);
        write_pam_rows(name, W, H, parallel[i].buffer, W * 4);
        free(parallel[i].buffer);
        free(sequential[i].buffer);
    }
    return 0;
}
