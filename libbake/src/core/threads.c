/* threads.c — bake__run2(): a job in two parts, the second on its own thread. */
#include "core.h"

#include <pthread.h>

typedef struct part_thread {
    bake__part_fn fn;
    void *ctx;
} part_thread;

static void *part_thread_main(void *p)
{
    const part_thread *t = p;
    t->fn(t->ctx, 1);
    return NULL;
}

void bake__run2(bake__part_fn fn, void *ctx, int threads)
{
    part_thread t = {fn, ctx};
    pthread_t th;
    int started = threads > 1 && pthread_create(&th, NULL, part_thread_main, &t) == 0;
    fn(ctx, 0);
    if (started)
        pthread_join(th, NULL);
    else
        fn(ctx, 1);
}
