/* fur_inspect.c — a lenient look at a .fur file for tools, beside the strict open. */
#define _POSIX_C_SOURCE 200809L
#include "fur/fur.h"
#include "fur_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

fur_result fur_inspect_file(const char *path, fur_inspection *out, fur_error *err)
{
    memset(out, 0, sizeof *out);
    /* Read, never mapped (a file truncated meanwhile is just shorter); only a
     * regular file, opened without blocking (a FIFO would block open()). */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return fur_set_error(err, FUR_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        int dir = S_ISDIR(st.st_mode);
        close(fd);
        return fur_set_error(err, FUR_ERR_IO, "%s: %s", path, dir ? "is a directory" : "not a regular file");
    }
    FILE *f = fdopen(fd, "rb");
    if (!f) {
        close(fd);
        return fur_set_error(err, FUR_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    }
    uint8_t *d = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n == cap) {
            cap = cap ? cap * 2 : 1 << 16;
            uint8_t *nd = realloc(d, cap);
            if (!nd) {
                free(d);
                fclose(f);
                return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
            }
            d = nd;
        }
        size_t k = fread(d + n, 1, cap - n, f);
        n += k;
        if (k == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(d);
        return fur_set_error(err, FUR_ERR_IO, "%s: read failed", path);
    }
    out->actual_size = n;
    fur_asset *a = NULL;
    out->verdict = fur_open_memory(d, n, 0, path, &a, &out->verdict_error);
    fur_close(a);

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
            free(d);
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
            out->chunk_status[i] = fur_checksum(d + c->offset, (size_t)c->size) == c->checksum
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
