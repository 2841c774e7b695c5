/* fur_inspect.c — a lenient look at a .fur file for tools, beside the strict open. */
#define _DEFAULT_SOURCE
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_read_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The whole file into an aligned buffer, as it is now (it may have changed size since it was
 * first looked at); *d (capacity cap) grows when needed. 0, or -1 with errno set. */
static int read_all(int fd, uint8_t **d, uint64_t *cap, uint64_t *n)
{
    *n = 0;
    for (;;) {
        if (*n == *cap) {
            uint64_t c = *cap ? *cap * 2 : 1u << 16;
            uint8_t *nd = fur_buffer_alloc(c);
            if (!nd) {
                errno = ENOMEM;
                return -1;
            }
            if (*n)
                memcpy(nd, *d, (size_t)*n);
            free(*d);
            *d = nd;
            *cap = c;
        }
        uint64_t want = *cap - *n;
        ssize_t k = pread(fd, *d + *n, want > (1u << 30) ? (1u << 30) : (size_t)want, (off_t)*n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            return -1;
        if (k == 0)
            return 0;
        *n += (uint64_t)k;
    }
}

fur_result fur_inspect_file(const char *path, fur_inspection *out, fur_error *err)
{
    return fur_inspect_file_asset(path, out, NULL, err);
}

fur_result fur_inspect_file_asset(const char *path, fur_inspection *out, fur_asset **asset, fur_error *err)
{
    memset(out, 0, sizeof *out);
    if (asset)
        *asset = NULL;
    /* Read, never mapped (a file truncated meanwhile is just shorter); only a
     * regular file, opened without blocking (a FIFO would block open()). */
    int fd;
    uint64_t fsize;
    fur_result opened = fur_open_input(path, &fd, &fsize, err);
    if (opened != FUR_OK)
        return opened;
    /* One buffer of the file's size, filled once by the checked read (each block hashed and
     * scanned while in cache, on two threads for large files): a whole asset costs one read,
     * and every chunk's checksum is then known to match. Only a broken one is read again, as
     * it is, for the lenient look below and the verdict on those bytes. Opened lean: what the
     * file stores compact or leaves to be derived is checked a block at a time, never held. */
    uint64_t cap = fsize, n = cap;
    uint8_t *d = fur_buffer_alloc(cap);
    if (!d) {
        close(fd);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory for %llu bytes", path, (unsigned long long)cap);
    }
    fur_asset *a = NULL;
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    /* every chunk is hashed below from the buffer (checksums are not trusted there): read all of it */
    out->verdict = fur_open_fd_into(fd, path, n, d, &a, &out->verdict_error);
#else
    out->verdict = fur_open_fd_lean(fd, path, n, d, &a, &out->verdict_error);
#endif
    int whole = out->verdict == FUR_OK;
    if (whole && asset) {
        a->owned = d; /* the asset's bytes: the lenient look below reads them while it is open */
        *asset = a;
    } else {
        fur_close(a);
    }
    if (!whole) {
        int rc = read_all(fd, &d, &cap, &n);
        if (rc != 0) {
            int e = errno;
            free(d);
            close(fd);
            return fur_set_error(err, e == ENOMEM ? FUR_ERR_NOMEM : FUR_ERR_IO, "%s: read failed: %s", path,
                                 strerror(e));
        }
        memset(&out->verdict_error, 0, sizeof out->verdict_error);
        out->verdict = fur_open_memory(d, (size_t)n, FUR_OPEN_NO_COPY, path, &a, &out->verdict_error);
        fur_close(a);
    }
    close(fd);
    out->actual_size = n;
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    whole = 0; /* the reader ignores checksums there: hash each chunk below */
#endif

    static const uint8_t magic[8] = {0x89, 'F', 'U', 'R', '\r', '\n', 0x1a, '\n'};
    if (n >= FUR_HEADER_SIZE && memcmp(d, magic, 8) == 0) {
        out->header_read = 1;
        out->major = fur_rd16(d + 8);
        out->minor = fur_rd16(d + 10);
        out->file_size = fur_rd64(d + 24);
        uint32_t count = fur_rd32(d + 16);
        uint64_t table = fur_rd64(d + 32);
        if (count > FUR_MAX_CHUNKS)
            count = FUR_MAX_CHUNKS;
        if (table >= FUR_HEADER_SIZE && table <= n) {
            uint64_t fit = (n - table) / FUR_TABLE_ENTRY_SIZE;
            if (count > fit)
                count = (uint32_t)fit;
        } else {
            count = 0;
        }
        out->chunks = calloc(count ? count : 1, sizeof *out->chunks);
        out->chunk_status = calloc(count ? count : 1, sizeof *out->chunk_status);
        if (!out->chunks || !out->chunk_status) {
            if (asset && *asset) {
                fur_close(*asset); /* frees d */
                *asset = NULL;
            } else {
                free(d);
            }
            fur_inspection_free(out);
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
        }
        out->chunk_count = count;
        for (uint32_t i = 0; i < count; i++) {
            const uint8_t *e = d + table + (uint64_t)i * FUR_TABLE_ENTRY_SIZE;
            fur_chunk_info *c = &out->chunks[i];
            fur_read_table_entry(e, c);
            if (c->offset > n || c->size > n - c->offset) {
                out->chunk_status[i] = FUR_CHUNK_OUT_OF_BOUNDS;
                continue;
            }
            /* A whole asset's chunks were each hashed by the checked read and matched. */
            out->chunk_status[i] = whole || fur_checksum(d + c->offset, (size_t)c->size) == c->checksum
                                       ? FUR_CHUNK_OK : FUR_CHUNK_BAD_CHECKSUM;
            if (c->type == FUR_CHUNK_PARM && c->size == sizeof(fur_params)) {
                memcpy(&out->params, d + c->offset, sizeof out->params);
                out->has_params = 1;
            }
            if (c->type == FUR_CHUNK_META && !out->meta && (out->meta = malloc((size_t)c->size + 1))) {
                memcpy(out->meta, d + c->offset, (size_t)c->size);
                out->meta[c->size] = 0;
            }
        }
    }
    if (!(asset && *asset))
        free(d);
    return FUR_OK;
}

void fur_inspection_free(fur_inspection *in)
{
    free(in->chunks);
    free(in->chunk_status);
    free(in->meta);
    memset(in, 0, sizeof *in);
}
