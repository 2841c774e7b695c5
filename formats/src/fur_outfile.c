/* fur_outfile.c — the one atomic output file of every furbake tool and library.
 *
 * A file is written whole beside its target and renamed over it, so the target
 * holds the old bytes or all the new ones, never a part (fur.h, "Output files").
 *
 * Unnamed: the bytes go to an O_TMPFILE file in the target's folder, which has
 * no name at all until commit, so whatever ends the process (SIGKILL too) it
 * leaves nothing behind. At commit, after fsync, with every catchable signal
 * blocked, it is linked as ".NAME.tmp-XXXXXX" (locked, see below) and renamed
 * over the target; a kill in that short window leaves the named link, which
 * the next write removes.
 *
 * Named (where the folder's filesystem has no O_TMPFILE, or the file cannot be
 * linked later, or FURBAKE_OUTFILE_NAMED is set, which the tests use): the
 * bytes go to ".NAME.tmp-XXXXXX" from mkstemp, held under flock(LOCK_EX) for
 * its whole life.
 *
 * Staging: what fur_outfile_write and _pwrite hand over in order (each write at or a
 * little after the end so far, the gap zeros: the .fur writer's chunks, a PNG, a JSON text)
 * is gathered in memory. The first 4 KiB stay there until commit, so that a header written
 * last (the .fur writer's) patches memory instead of the file; past them the bytes go out
 * in blocks of 4 MiB through the block writer (fur_blocks.c: on a thread of its own, around
 * the page cache where the filesystem takes it), the first 4 KiB at commit through the
 * cache. Any other write (backwards past the first 4 KiB, far ahead) or fur_outfile_stream
 * ends staging: what is held goes to the file and the rest is written as it comes. The
 * bytes are the same either way, and the file is fsynced at commit before it is named.
 *
 * Stale temporary files: every open removes the ".NAME.tmp-*" beside its target
 * (older furbakes named them ".NAME.tmp-PID-XXXXXX") that nobody holds a lock
 * on. A live one is always locked by its writer, however long it is paused and
 * in whichever PID namespace it runs, so it is never taken for stale: no PID or
 * age guesses. A lock dies with its process, so a killed writer's file is stale.
 */
#define _GNU_SOURCE
#include "fur/fur.h"
#include "fur_internal.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct fur_outfile {
    char *path;     /* the target */
    char *tmp;      /* the named temporary file (named mode, or once linked) */
    int dirfd;      /* the target's folder */
    int fd;
    int named;      /* 1: mkstemp file under flock; 0: unnamed O_TMPFILE */
    int failed;     /* a write failed: commit refuses */
    FILE *stream;   /* fur_outfile_stream(), or NULL */
    uint64_t pos;   /* where fur_outfile_write writes next */
    /* Staging (above): the bytes [0, end) are in the file, in head (below FUR_STAGE_HEAD)
     * or in stage (from stage_at); staged = 0 once it has ended. */
    int staged;
    uint64_t end;      /* the end of the bytes written so far */
    fur_blocks *blocks; /* the block writer, once the head is full (NULL: none yet) */
    uint8_t *stage;    /* its buffer being filled, for the bytes from stage_at; or NULL */
    uint64_t stage_at; /* a multiple of FUR_BLOCK_SIZE past the head */
    uint8_t head[4096];
};

#define FUR_STAGE_HEAD 4096u     /* held until commit */
#define FUR_STAGE_GAP (1u << 20) /* a write further ahead ends staging */

static const char *base_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* The folder part of path ("." when none, "/" for the root). */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return strdup(".");
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = 0;
    }
    return d;
}

/* Six name characters (mkstemp's alphabet) from the clock, the pid, the object's address
 * and the try: a name taken is tried again (O_EXCL, linkat's EEXIST), so no state is kept. */
static void random_suffix(const fur_outfile *o, int tries, char out[7])
{
    static const char abc[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t x = (uint64_t)ts.tv_nsec * 0x9E3779B97F4A7C15ull ^ (uint64_t)ts.tv_sec ^
                 ((uint64_t)getpid() << 32) ^ (uint64_t)(uintptr_t)o * 0xBF58476D1CE4E5B9ull ^ (uint64_t)tries;
    for (int i = 0; i < 6; i++) {
        x ^= x >> 29;
        x *= 0x94D049BB133111EBull;
        out[i] = abc[(x >> 40) % (sizeof abc - 1)];
    }
    out[6] = 0;
}

/* Removes the ".BASE.tmp-*" in dirfd that are regular files nobody holds a lock on. */
static void remove_stale(int dirfd, const char *base)
{
    size_t plen = strlen(base) + 6;
    char *prefix = malloc(plen + 1);
    int dfd = openat(dirfd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (!prefix || !d) {
        free(prefix);
        if (dfd >= 0)
            close(dfd);
        return;
    }
    snprintf(prefix, plen + 1, ".%s.tmp-", base);
    struct dirent *e;
    while ((e = readdir(d))) {
        if (strncmp(e->d_name, prefix, plen) != 0)
            continue;
        /* O_NONBLOCK: a FIFO of that name must not block us; O_NOFOLLOW: no links */
        int fd = openat(dirfd, e->d_name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
        if (fd < 0)
            continue;
        struct stat st, now;
        if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && flock(fd, LOCK_EX | LOCK_NB) == 0 &&
            fstatat(dirfd, e->d_name, &now, AT_SYMLINK_NOFOLLOW) == 0 && now.st_dev == st.st_dev &&
            now.st_ino == st.st_ino)
            unlinkat(dirfd, e->d_name, 0); /* still the file we locked: nobody's */
        close(fd);
    }
    closedir(d);
    free(prefix);
}

/* The temporary name ".BASE.tmp-XXXXXX" (suffix given) in o->tmp, folder-relative. */
static int set_tmp_name(fur_outfile *o, const char suffix[7])
{
    const char *base = base_of(o->path);
    size_t n = strlen(base) + 16;
    free(o->tmp);
    o->tmp = malloc(n);
    if (!o->tmp)
        return -1;
    snprintf(o->tmp, n, ".%s.tmp-%s", base, suffix);
    return 0;
}

static int use_named(void)
{
    const char *e = getenv("FURBAKE_OUTFILE_NAMED");
    return e && *e && strcmp(e, "0") != 0;
}

/* An unnamed file that can be linked later: O_TMPFILE, and /proc/self/fd for linkat. */
static int open_unnamed(fur_outfile *o)
{
    if (use_named())
        return -1;
    int fd = openat(o->dirfd, ".", O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0)
        return -1; /* EOPNOTSUPP, EISDIR (kernels without it), EINVAL: the named way */
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
    struct stat a, b;
    if (fstat(fd, &a) != 0 || stat(proc, &b) != 0 || a.st_ino != b.st_ino || flock(fd, LOCK_EX) != 0) {
        close(fd);
        return -1;
    }
    o->fd = fd;
    o->named = 0;
    return 0;
}

/* A named file under flock, made again should a stale-file sweep take it before the lock. */
static int open_named(fur_outfile *o)
{
    for (int tries = 0; tries < 100; tries++) {
        char suffix[7];
        random_suffix(o, tries, suffix);
        if (set_tmp_name(o, suffix))
            return -1;
        int fd = openat(o->dirfd, o->tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) {
            if (errno == EEXIST)
                continue;
            return -1;
        }
        struct stat a, b;
        if (flock(fd, LOCK_EX) != 0) {
            int e = errno;
            close(fd);
            unlinkat(o->dirfd, o->tmp, 0);
            errno = e;
            return -1;
        }
        if (fstat(fd, &a) == 0 && fstatat(o->dirfd, o->tmp, &b, AT_SYMLINK_NOFOLLOW) == 0 &&
            a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            o->fd = fd;
            o->named = 1;
            return 0;
        }
        close(fd); /* another writer's sweep removed it between create and lock */
    }
    errno = EEXIST;
    return -1;
}

fur_result fur_outfile_open(const char *path, fur_outfile **out, fur_error *err)
{
    if (!path || !*path || !out)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_outfile_open: bad arguments");
    *out = NULL;
    fur_outfile *o = calloc(1, sizeof *o);
    char *dir = dir_of(path);
    if (!o || !dir || !(o->path = strdup(path))) {
        free(o);
        free(dir);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
    }
    o->fd = -1;
    o->staged = 1;
    o->stage_at = FUR_STAGE_HEAD;
    o->dirfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    free(dir);
    if (o->dirfd < 0) {
        fur_result r = fur_set_error(err, FUR_ERR_IO, "%s: cannot open its folder: %s", path, strerror(errno));
        fur_outfile_abort(o);
        return r;
    }
    remove_stale(o->dirfd, base_of(path));
    if (open_unnamed(o) != 0 && open_named(o) != 0) {
        fur_result r = fur_set_error(err, FUR_ERR_IO, "%s: cannot create a temporary file beside it: %s", path,
                                     strerror(errno));
        fur_outfile_abort(o);
        return r;
    }
    *out = o;
    return FUR_OK;
}

int fur_outfile_fd(const fur_outfile *o) { return o ? o->fd : -1; }

const char *fur_outfile_path(const fur_outfile *o) { return o ? o->path : NULL; }

static fur_result write_failed(fur_outfile *o, int e, fur_error *err)
{
    o->failed = 1;
    return fur_set_error(err, FUR_ERR_IO, "%s: write failed: %s", o->path, e ? strerror(e) : "no space");
}

/* size bytes at at, every byte or an error. */
static fur_result write_span(fur_outfile *o, const uint8_t *p, uint64_t size, uint64_t at, fur_error *err)
{
    while (size) {
        size_t n = size > (1u << 30) ? (1u << 30) : (size_t)size;
        ssize_t k = pwrite(o->fd, p, n, (off_t)at);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return write_failed(o, k < 0 ? errno : 0, err);
        p += k;
        at += (uint64_t)k;
        size -= (uint64_t)k;
    }
    return FUR_OK;
}

/* Ends staging: the stage's bytes to the block writer, which finishes, then the head. */
static fur_result unstage(fur_outfile *o, fur_error *err)
{
    if (!o->staged)
        return FUR_OK;
    o->staged = 0;
    int e = 0;
    if (o->stage && o->end > o->stage_at)
        e = fur_blocks_put(o->blocks, o->end - o->stage_at, o->stage_at);
    o->stage = NULL;
    const int closed = fur_blocks_close(o->blocks);
    o->blocks = NULL;
    e = e ? e : closed;
    if (e)
        return write_failed(o, e, err);
    return write_span(o, o->head, o->end < FUR_STAGE_HEAD ? o->end : FUR_STAGE_HEAD, 0, err);
}

/* Appends size bytes at o->end (data NULL: zeros) to the head, then to the stage, handing
 * each full block to the block writer; without memory for one, ends staging and writes them. */
static fur_result stage_append(fur_outfile *o, const uint8_t *data, uint64_t size, fur_error *err)
{
    while (size) {
        uint8_t *dst;
        uint64_t room;
        if (o->end < FUR_STAGE_HEAD) {
            dst = o->head + o->end;
            room = FUR_STAGE_HEAD - o->end;
        } else {
            if (!o->blocks && !(o->blocks = fur_blocks_open(o->fd))) {
                /* no memory for it: the rest unstaged (zeros: a hole reads as zeros) */
                fur_result r = unstage(o, err);
                if (r == FUR_OK && data)
                    r = write_span(o, data, size, o->end, err);
                o->end += size;
                return r;
            }
            if (!o->stage)
                o->stage = fur_blocks_next(o->blocks);
            dst = o->stage + (o->end - o->stage_at);
            room = o->stage_at + FUR_BLOCK_SIZE - o->end;
        }
        const uint64_t n = size < room ? size : room;
        if (data) {
            memcpy(dst, data, (size_t)n);
            data += n;
        } else {
            memset(dst, 0, (size_t)n);
        }
        o->end += n;
        size -= n;
        if (o->stage && o->end == o->stage_at + FUR_BLOCK_SIZE) {
            int e = fur_blocks_put(o->blocks, FUR_BLOCK_SIZE, o->stage_at);
            o->stage = NULL;
            o->stage_at += FUR_BLOCK_SIZE;
            if (e)
                return write_failed(o, e, err);
        }
    }
    return FUR_OK;
}

fur_result fur_outfile_pwrite(fur_outfile *o, const void *data, uint64_t size, uint64_t at, fur_error *err)
{
    if (!o || (!data && size))
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_outfile_pwrite: bad arguments");
    if (o->failed)
        return fur_set_error(err, FUR_ERR_IO, "%s: an earlier write failed", o->path);
    if (!size)
        return FUR_OK;
    const uint8_t *p = data;
    if (o->staged) {
        if (at >= o->end && at - o->end <= FUR_STAGE_GAP) {
            fur_result r = stage_append(o, NULL, at - o->end, err);
            if (r == FUR_OK && o->staged)
                return stage_append(o, p, size, err);
            if (r != FUR_OK)
                return r;
        } else if (at + size <= o->end && at + size <= FUR_STAGE_HEAD) {
            memcpy(o->head + at, p, (size_t)size); /* the held head patched */
            return FUR_OK;
        } else {
            fur_result r = unstage(o, err);
            if (r != FUR_OK)
                return r;
        }
    }
    if (at + size > o->end)
        o->end = at + size;
    return write_span(o, p, size, at, err);
}

fur_result fur_outfile_write(fur_outfile *o, const void *data, size_t size, fur_error *err)
{
    if (!o || (!data && size))
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_outfile_write: bad arguments");
    fur_result r = fur_outfile_pwrite(o, data, size, o->pos, err);
    if (r == FUR_OK)
        o->pos += size;
    return r;
}

FILE *fur_outfile_stream(fur_outfile *o)
{
    if (!o)
        return NULL;
    if (!o->stream) {
        if (unstage(o, NULL) != FUR_OK)
            return NULL;
        int fd = dup(o->fd);
        o->stream = fd >= 0 ? fdopen(fd, "w") : NULL;
        if (!o->stream && fd >= 0)
            close(fd);
        /* the stream writes from the descriptor's position: after what the calls above wrote */
        if (o->stream && lseek(fd, (off_t)o->pos, SEEK_SET) < 0) {
            fclose(o->stream);
            o->stream = NULL;
        }
    }
    return o->stream;
}

/* Names the unnamed file o->tmp: linkat through the descriptor, else through /proc. */
static int link_unnamed(fur_outfile *o)
{
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", o->fd);
    for (int tries = 0; tries < 100; tries++) {
        char suffix[7];
        random_suffix(o, tries, suffix);
        if (set_tmp_name(o, suffix))
            return -1;
        if (linkat(o->fd, "", o->dirfd, o->tmp, AT_EMPTY_PATH) == 0)
            return 0;
        if (errno == EEXIST)
            continue;
        /* AT_EMPTY_PATH needs CAP_DAC_READ_SEARCH on most kernels */
        if (linkat(AT_FDCWD, proc, o->dirfd, o->tmp, AT_SYMLINK_FOLLOW) == 0)
            return 0;
        if (errno != EEXIST)
            return -1;
    }
    errno = EEXIST;
    return -1;
}

fur_result fur_outfile_commit(fur_outfile *o, fur_error *err)
{
    if (!o)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_outfile_commit: no file");
    fur_result r = FUR_OK;
    if (o->stream) {
        int bad = ferror(o->stream);
        bad = fclose(o->stream) != 0 || bad;
        o->stream = NULL;
        if (bad)
            r = write_failed(o, errno, err);
    }
    if (r == FUR_OK && o->failed)
        r = fur_set_error(err, FUR_ERR_IO, "%s: an earlier write failed", o->path);
    if (r == FUR_OK)
        r = unstage(o, err);
    if (r == FUR_OK && fsync(o->fd) != 0)
        r = fur_set_error(err, FUR_ERR_IO, "%s: fsync failed: %s", o->path, strerror(errno));
    if (r == FUR_OK && o->named) {
        /* mkstemp's 0600 would make the target private: the mode O_TMPFILE gives, 0666 less umask */
        mode_t mask = umask(0);
        umask(mask);
        if (fchmod(o->fd, 0666 & ~mask) != 0)
            r = fur_set_error(err, FUR_ERR_IO, "%s: cannot set its mode: %s", o->path, strerror(errno));
    }
    if (r != FUR_OK) {
        fur_outfile_abort(o);
        return r;
    }
    /* From here to the rename a signal would leave a named file: every catchable one waits. */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    if (!o->named && link_unnamed(o) != 0)
        r = fur_set_error(err, FUR_ERR_IO, "%s: cannot name the finished file: %s", o->path, strerror(errno));
    else if (renameat(o->dirfd, o->tmp, o->dirfd, base_of(o->path)) != 0) {
        r = fur_set_error(err, FUR_ERR_IO, "%s: cannot rename the finished file into place: %s", o->path,
                          strerror(errno));
        unlinkat(o->dirfd, o->tmp, 0);
    }
    free(o->tmp);
    o->tmp = NULL; /* renamed or removed: abort must not unlink that name */
    int closed = close(o->fd);
    o->fd = -1;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (r == FUR_OK && closed != 0)
        r = fur_set_error(err, FUR_ERR_IO, "%s: close failed: %s", o->path, strerror(errno));
    fur_outfile_abort(o);
    return r;
}

void fur_outfile_abort(fur_outfile *o)
{
    if (!o)
        return;
    if (o->stream)
        fclose(o->stream);
    if (o->named && o->tmp && o->fd >= 0)
        unlinkat(o->dirfd, o->tmp, 0); /* before the close drops our lock */
    fur_blocks_close(o->blocks); /* waits for its thread */
    if (o->fd >= 0)
        close(o->fd);
    if (o->dirfd >= 0)
        close(o->dirfd);
    free(o->tmp);
    free(o->path);
    free(o);
}

fur_result fur_outfile_write_all(const char *path, const void *data, size_t size, fur_error *err)
{
    fur_outfile *o;
    fur_result r = fur_outfile_open(path, &o, err);
    if (r == FUR_OK)
        r = fur_outfile_write(o, data, size, err);
    if (r == FUR_OK)
        return fur_outfile_commit(o, err);
    fur_outfile_abort(o);
    return r;
}
