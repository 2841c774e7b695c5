/* fur_blocks.c — the output file's block writer (fur_internal.h): large blocks written on a
 * thread of their own, around the page cache.
 *
 * Two buffers: the caller fills one while the thread writes the other, so the disk works
 * while the caller checksums and copies the next block. The descriptor gets O_DIRECT where
 * the filesystem takes it: for a file of 100 MB the kernel's page-cache copy costs several
 * times what the disk does, and the fsync at commit then has only the metadata left. A
 * direct write refused (EINVAL: alignment or the filesystem) or cut short drops O_DIRECT and
 * goes on through the cache; a block whose size is no multiple of FUR_BLOCK_ALIGN (the last
 * one) is written directly up to its last whole FUR_BLOCK_ALIGN bytes and the rest through
 * the cache. Without a thread (pthread_create failed) each block is written when handed over.
 * The thread blocks every signal: a handler of the application never runs on it.
 */
#define _GNU_SOURCE
#include "fur_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

struct fur_blocks {
    int fd;
    int direct;   /* the descriptor has O_DIRECT (only the writing side changes it) */
    int error;    /* the first failure's errno (ENOSPC for a write of nothing), 0 */
    uint8_t *buf[2];
    uint64_t n[2], at[2];
    int full[2];  /* handed over, not written yet */
    int fill;     /* the buffer fur_blocks_next gives */
    int quit, threaded;
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
};

static int drop_direct(fur_blocks *b)
{
    if (!b->direct)
        return 0;
    int fl = fcntl(b->fd, F_GETFL);
    if (fl < 0 || fcntl(b->fd, F_SETFL, fl & ~O_DIRECT) != 0)
        return errno;
    b->direct = 0;
    return 0;
}

/* size bytes of p at at: 0 or the errno. */
static int write_all_at(fur_blocks *b, const uint8_t *p, uint64_t size, uint64_t at)
{
    while (size) {
        size_t n = size > (1u << 30) ? (1u << 30) : (size_t)size;
        if (b->direct && n % FUR_BLOCK_ALIGN) {
            if (n > FUR_BLOCK_ALIGN)
                n &= ~(size_t)(FUR_BLOCK_ALIGN - 1); /* the whole part directly */
            else {
                int e = drop_direct(b);
                if (e)
                    return e;
            }
        }
        ssize_t k = pwrite(b->fd, p, n, (off_t)at);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0 && errno == EINVAL && b->direct) {
            int e = drop_direct(b);
            if (e)
                return e;
            continue;
        }
        if (k <= 0)
            return k < 0 ? errno : ENOSPC;
        p += k;
        at += (uint64_t)k;
        size -= (uint64_t)k;
        if (b->direct && (size_t)k % FUR_BLOCK_ALIGN) {
            int e = drop_direct(b);
            if (e)
                return e;
        }
    }
    return 0;
}

static void write_block(fur_blocks *b, int i)
{
    int e = b->error ? 0 : write_all_at(b, b->buf[i], b->n[i], b->at[i]);
    if (e && !b->error)
        b->error = e;
}

static void *writer_main(void *arg)
{
    fur_blocks *b = arg;
    int w = 0;
    pthread_mutex_lock(&b->mu);
    for (;;) {
        while (!b->full[w] && !b->quit)
            pthread_cond_wait(&b->cv, &b->mu);
        if (!b->full[w])
            break; /* quit, and nothing left */
        pthread_mutex_unlock(&b->mu);
        write_block(b, w); /* b->error: read and set on this side only until the join */
        pthread_mutex_lock(&b->mu);
        b->full[w] = 0;
        pthread_cond_broadcast(&b->cv);
        w ^= 1;
    }
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

fur_blocks *fur_blocks_open(int fd)
{
    fur_blocks *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    b->fd = fd;
    b->buf[0] = aligned_alloc(FUR_BLOCK_ALIGN, FUR_BLOCK_SIZE);
    b->buf[1] = aligned_alloc(FUR_BLOCK_ALIGN, FUR_BLOCK_SIZE);
    if (!b->buf[0] || !b->buf[1] || pthread_mutex_init(&b->mu, NULL) != 0) {
        free(b->buf[0]);
        free(b->buf[1]);
        free(b);
        return NULL;
    }
    if (pthread_cond_init(&b->cv, NULL) != 0) {
        pthread_mutex_destroy(&b->mu);
        free(b->buf[0]);
        free(b->buf[1]);
        free(b);
        return NULL;
    }
    int fl = fcntl(fd, F_GETFL);
    b->direct = fl >= 0 && fcntl(fd, F_SETFL, fl | O_DIRECT) == 0;
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    b->threaded = pthread_create(&b->thread, NULL, writer_main, b) == 0;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return b;
}

uint8_t *fur_blocks_next(fur_blocks *b)
{
    pthread_mutex_lock(&b->mu);
    while (b->full[b->fill])
        pthread_cond_wait(&b->cv, &b->mu);
    pthread_mutex_unlock(&b->mu);
    return b->buf[b->fill];
}

int fur_blocks_put(fur_blocks *b, uint64_t n, uint64_t at)
{
    const int i = b->fill;
    b->fill ^= 1;
    if (!b->threaded) {
        b->n[i] = n;
        b->at[i] = at;
        write_block(b, i);
        return b->error;
    }
    pthread_mutex_lock(&b->mu);
    b->n[i] = n;
    b->at[i] = at;
    b->full[i] = 1;
    pthread_cond_broadcast(&b->cv);
    pthread_mutex_unlock(&b->mu);
    return 0; /* a failure shows at fur_blocks_close */
}

int fur_blocks_close(fur_blocks *b)
{
    if (!b)
        return 0;
    if (b->threaded) {
        pthread_mutex_lock(&b->mu);
        b->quit = 1;
        pthread_cond_broadcast(&b->cv);
        pthread_mutex_unlock(&b->mu);
        pthread_join(b->thread, NULL);
    }
    int e = b->error;
    int d = drop_direct(b);
    if (!e)
        e = d;
    pthread_cond_destroy(&b->cv);
    pthread_mutex_destroy(&b->mu);
    free(b->buf[0]);
    free(b->buf[1]);
    free(b);
    return e;
}
