/* fur_read.c — the .fur reader's entry points: every byte checked before a pointer is handed out.
 *
 * Order of checks (each failure has its own code, FORMAT.md "Reader errors"):
 * magic, header checksum, version, header fields, table bounds and checksum,
 * table entries (fur_table.c), chunk checksums (fur_scan.c), then the layouts of the
 * chunks this version knows (fur_layout.c: sizes from PARM's counts, every index range,
 * the vertex records and bounds (fur_vertex.c), texture level tables, the skin and clips
 * (fur_skin.c), META (fur_json.c)).
 * All arithmetic on sizes from the file is done in uint64 with overflow checks.
 * This file: opening from memory, a path or a descriptor (the file read into memory as the
 * checks go), and the asset's accessors.
 */
#define _DEFAULT_SOURCE
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_read_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

void (*fur_test_hook_after_size)(int fd, const char *path);

/* fur_read_internal.h */
int fur__fill_range(const fur_asset *a, uint64_t off, uint64_t len)
{
    return a->fd < 0 ? 0 : fur__read_at(a->fd, a->fill + off, off, len);
}

int fur__read_at(int fd, uint8_t *dst, uint64_t off, uint64_t len)
{
    while (len) {
        ssize_t k = pread(fd, dst, len > (1u << 30) ? (1u << 30) : (size_t)len, (off_t)off);
        if (k < 0 && errno == EINTR)
            continue;
        if (k == 0)
            return 1;
        if (k < 0)
            return -1;
        dst += k;
        off += (uint64_t)k;
        len -= (uint64_t)k;
    }
    return 0;
}

fur_result fur__read_error(int rc, const char *name, const char *what, fur_error *err)
{
    if (rc > 0)
        return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated while being read%s%s (the file shrank)", name,
                             what ? ": " : "", what ? what : "");
    return fur_set_error(err, FUR_ERR_IO, "%s: read failed%s%s: %s", name, what ? ": " : "", what ? what : "",
                         strerror(errno));
}


static fur_result finish(fur_asset *a, const char *name, fur_asset **out, fur_error *err)
{
    fur_result r = fur__parse(a, name ? name : "(memory)", err);
    if (r != FUR_OK) {
        fur_close(a);
        return r;
    }
    *out = a;
    return FUR_OK;
}

fur_result fur_open_memory(const void *data, size_t size, unsigned flags, const char *name,
                           fur_asset **out, fur_error *err)
{
    if (!out || (!data && size))
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_open_memory: bad arguments");
    *out = NULL;
    fur_asset *a = calloc(1, sizeof *a);
    if (!a)
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name ? name : "(memory)");
    a->fd = -1;
    /* Pointers into the block must be aligned as the format promises: copy when it is not. */
    if ((flags & FUR_OPEN_NO_COPY) && ((uintptr_t)data % FUR_CHUNK_ALIGN) == 0) {
        a->bytes = data;
    } else {
        a->owned = fur_buffer_alloc(size);
        if (!a->owned) {
            free(a);
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name ? name : "(memory)");
        }
        if (size)
            memcpy(a->owned, data, size);
        a->bytes = a->owned;
    }
    a->size = size;
    return finish(a, name, out, err);
}

/* Reading a file into fresh memory costs a page fault per 4 KiB page, and on virtual machines
 * those faults can cost more than the copy and the checks together (a 120 MB asset: over a
 * second of faults, 50 ms on 2 MiB pages). Buffers of at least 4 MiB are 2 MiB aligned and
 * asked to be backed by transparent huge pages; where there are none, nothing changes. */
#define HUGE_PAGE (2u << 20)
void *fur_buffer_alloc(uint64_t size)
{
    if (size >= SIZE_MAX - HUGE_PAGE)
        return NULL;
    if (size < 2 * HUGE_PAGE)
        return aligned_alloc(FUR_CHUNK_ALIGN, fur_align64(size ? size : 1));
    const size_t n = ((size_t)size + HUGE_PAGE - 1) & ~(size_t)(HUGE_PAGE - 1);
    void *p = aligned_alloc(HUGE_PAGE, n);
#ifdef MADV_HUGEPAGE
    if (p)
        (void)madvise(p, n, MADV_HUGEPAGE); /* advice only: without THP the pages are 4 KiB */
#endif
    return p;
}

/* Opens path for reading: a regular file, its size taken once (then the test hook). */
static fur_result open_regular(const char *path, int *fd_out, uint64_t *size, fur_error *err)
{
    fur_result r = fur_open_input(path, fd_out, size, err);
    if (r != FUR_OK)
        return r;
    int fd = *fd_out;
    if (fur_test_hook_after_size)
        fur_test_hook_after_size(fd, path);
    return FUR_OK;
}

/* Checks and copies the file into buffer as it goes (a->fd, a->fill set). */
static fur_result read_checked(fur_asset *a, const char *path, fur_asset **out, fur_error *err)
{
    /* The header and the largest table there can be; the rest is read as it is checked. */
    uint64_t head = FUR_HEADER_SIZE + (uint64_t)FUR_MAX_CHUNKS * FUR_TABLE_ENTRY_SIZE;
    int rc = fur__fill_range(a, 0, head < a->size ? head : a->size);
    if (rc != 0) {
        fur_result r = fur__read_error(rc, path, NULL, err);
        fur_close(a);
        return r;
    }
    fur_result r = finish(a, path, out, err);
    if (r == FUR_OK) {
        close(a->fd);
        a->fd = -1;
    }
    return r;
}

/* No mapping: a file that is truncated while (or after) it is opened would
 * raise SIGBUS on a mapped page; read into memory, it is reported as truncated
 * and the asset's bytes stay valid whatever happens to the file. */
fur_result fur_open_file(const char *path, fur_asset **out, fur_error *err)
{
    if (!path || !out)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_open_file: bad arguments");
    *out = NULL;
    int fd;
    uint64_t size;
    fur_result r = open_regular(path, &fd, &size, err);
    if (r != FUR_OK)
        return r;
    fur_asset *a = calloc(1, sizeof *a);
    void *buf = fur_buffer_alloc(size);
    if (!a || !buf) {
        free(a);
        free(buf);
        close(fd);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory for %llu bytes", path,
                             (unsigned long long)size);
    }
    a->fd = fd;
    a->fill = buf;
    a->bytes = buf;
    a->owned = buf;
    a->size = size;
    return read_checked(a, path, out, err);
}

fur_result fur_open_file_into(const char *path, void *buffer, size_t capacity, fur_asset **out,
                              fur_error *err)
{
    if (!path || !out || !buffer || (uintptr_t)buffer % FUR_CHUNK_ALIGN)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_open_file_into: bad arguments (buffer must be 64-byte aligned)");
    *out = NULL;
    int fd;
    uint64_t size;
    fur_result r = open_regular(path, &fd, &size, err);
    if (r != FUR_OK)
        return r;
    if (size > capacity) {
        close(fd);
        return fur_set_error(err, FUR_ERR_ARGUMENT, "%s: %llu bytes do not fit the %zu-byte buffer", path,
                             (unsigned long long)size, capacity);
    }
    fur_asset *a = calloc(1, sizeof *a);
    if (!a) {
        close(fd);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
    }
    a->fd = fd;
    a->fill = buffer;
    a->bytes = buffer;
    a->size = size;
    return read_checked(a, path, out, err);
}

static fur_result open_fd(int fd, const char *path, uint64_t size, void *buffer, int lean, fur_asset **out,
                          fur_error *err)
{
    if (!path || !out || !buffer || (uintptr_t)buffer % FUR_CHUNK_ALIGN || fd < 0)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_open_fd_into: bad arguments");
    *out = NULL;
    fur_asset *a = calloc(1, sizeof *a);
    if (!a)
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
    int own = fcntl(fd, F_DUPFD_CLOEXEC, 0); /* the asset closes its own */
    if (own < 0) {
        free(a);
        return fur_set_error(err, FUR_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    }
    a->fd = own;
    a->fill = buffer;
    a->bytes = buffer;
    a->size = size;
    a->lean = lean;
    return read_checked(a, path, out, err);
}

fur_result fur_open_fd_into(int fd, const char *path, uint64_t size, void *buffer, fur_asset **out,
                            fur_error *err)
{
    return open_fd(fd, path, size, buffer, 0, out, err);
}

fur_result fur_open_fd_lean(int fd, const char *path, uint64_t size, void *buffer, fur_asset **out,
                            fur_error *err)
{
    return open_fd(fd, path, size, buffer, 1, out, err);
}

void fur_close(fur_asset *a)
{
    if (!a)
        return;
    if (a->fd >= 0)
        close(a->fd);
    free(a->owned);
    free(a->chunks);
    free(a->clips);
    free(a->channels);
    free(a->fins);
    free(a->normals);
    free(a->tangents);
    free(a);
}

const fur_view *fur_asset_view(const fur_asset *a) { return a ? &a->view : NULL; }
uint32_t fur_asset_chunk_count(const fur_asset *a) { return a ? a->chunk_count : 0; }
const fur_chunk_info *fur_asset_chunk(const fur_asset *a, uint32_t i)
{
    return a && i < a->chunk_count ? &a->chunks[i] : NULL;
}
uint16_t fur_asset_minor_version(const fur_asset *a) { return a ? a->minor : 0; }
const uint8_t *fur_asset_bytes(const fur_asset *a, uint64_t *size)
{
    if (size)
        *size = a ? a->size : 0;
    return a ? a->bytes : NULL;
}
