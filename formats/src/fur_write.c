/* fur_write.c — the .fur writer: streamed into an atomic output file (fur_outfile.c).
 *
 * Chunks go to the temporary file as they come (no copy of the asset in memory:
 * the output file stages them in blocks, see fur_outfile.c), checksummed on the
 * way in slices; the header and table are written last into room reserved at the
 * start. The file is renamed over the target only when whole (fur.h, "Output files").
 */
#define _POSIX_C_SOURCE 200809L
#include "fur/fur.h"
#include "fur_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Room reserved for the table: a writer takes at most this many chunks. */
#define FUR_WRITER_MAX_CHUNKS 64u
/* fur_writer_append checksums and writes a chunk's bytes this many at a time. */
#define FUR_WRITER_SLICE (256u * 1024)

struct fur_writer {
    fur_outfile *file; /* the atomic output file (fur_outfile.c) */
    const char *path;
    uint64_t pos;      /* where the next byte goes */
    uint64_t written;  /* the end of the bytes written so far */
    uint32_t count;
    fur_chunk_info chunks[FUR_WRITER_MAX_CHUNKS];
    int chunk_open;
    fur_hasher hash;
};

static fur_result write_at(fur_writer *w, const void *data, uint64_t size, uint64_t at, fur_error *err)
{
    if (size && at + size > w->written)
        w->written = at + size;
    return fur_outfile_pwrite(w->file, data, size, at, err);
}

fur_result fur_writer_create(const char *path, fur_writer **out, fur_error *err)
{
    if (!path || !*path || !out)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_writer_create: bad arguments");
    *out = NULL;
    fur_writer *w = calloc(1, sizeof *w);
    if (!w)
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", path);
    fur_result r = fur_outfile_open(path, &w->file, err);
    if (r != FUR_OK) {
        free(w);
        return r;
    }
    w->path = fur_outfile_path(w->file);
    w->pos = fur_align64(FUR_HEADER_SIZE + (uint64_t)FUR_WRITER_MAX_CHUNKS * FUR_TABLE_ENTRY_SIZE);
    *out = w;
    return FUR_OK;
}

static void close_chunk(fur_writer *w)
{
    if (!w->chunk_open)
        return;
    fur_chunk_info *c = &w->chunks[w->count - 1];
    c->checksum = fur_hasher_digest(&w->hash);
    w->pos = fur_align64(c->offset + c->size);
    w->chunk_open = 0;
}

fur_result fur_writer_begin_chunk(fur_writer *w, uint32_t type, uint32_t flags, fur_error *err)
{
    if (!w)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_writer_begin_chunk: no writer");
    close_chunk(w);
    char tag[5];
    if (w->count == FUR_WRITER_MAX_CHUNKS)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "%s: more than %u chunks", w->path, FUR_WRITER_MAX_CHUNKS);
    for (uint32_t i = 0; i < w->count; i++)
        if (w->chunks[i].type == type)
            return fur_set_error(err, FUR_ERR_ARGUMENT, "%s: chunk %s added twice", w->path,
                                 fur_fourcc_str(type, tag));
    if (flags & ~(uint32_t)FUR_CHUNK_REQUIRED)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "%s: chunk %s: unknown flags", w->path,
                             fur_fourcc_str(type, tag));
    fur_chunk_info *c = &w->chunks[w->count++];
    memset(c, 0, sizeof *c);
    c->type = type;
    c->flags = flags;
    c->offset = w->pos;
    fur_hasher_reset(&w->hash);
    w->chunk_open = 1;
    return FUR_OK;
}

fur_result fur_writer_append(fur_writer *w, const void *data, uint64_t size, fur_error *err)
{
    if (!w || !w->chunk_open || (!data && size))
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_writer_append: no chunk begun");
    fur_chunk_info *c = &w->chunks[w->count - 1];
    /* in slices that stay in the cache from the checksum to the file's copy */
    const uint8_t *p = data;
    while (size) {
        const uint64_t n = size < FUR_WRITER_SLICE ? size : FUR_WRITER_SLICE;
        fur_hasher_update(&w->hash, p, (size_t)n);
        fur_result r = write_at(w, p, n, c->offset + c->size, err);
        if (r != FUR_OK)
            return r;
        c->size += n;
        p += n;
        size -= n;
    }
    return FUR_OK;
}

fur_result fur_writer_add(fur_writer *w, uint32_t type, uint32_t flags, const void *data, uint64_t size,
                          fur_error *err)
{
    fur_result r = fur_writer_begin_chunk(w, type, flags, err);
    return r != FUR_OK ? r : fur_writer_append(w, data, size, err);
}

void fur_writer_abort(fur_writer *w)
{
    if (!w)
        return;
    fur_outfile_abort(w->file);
    free(w);
}

fur_result fur_writer_commit(fur_writer *w, fur_error *err)
{
    if (!w)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_writer_commit: no writer");
    close_chunk(w);
    uint64_t end = FUR_HEADER_SIZE + (uint64_t)w->count * FUR_TABLE_ENTRY_SIZE;
    if (w->count)
        end = w->chunks[w->count - 1].offset + w->chunks[w->count - 1].size;
    const uint64_t file_size = fur_align64(end);

    uint8_t table[FUR_WRITER_MAX_CHUNKS * FUR_TABLE_ENTRY_SIZE];
    for (uint32_t i = 0; i < w->count; i++) {
        uint8_t *e = table + i * FUR_TABLE_ENTRY_SIZE;
        fur_wr32(e, w->chunks[i].type);
        fur_wr32(e + 4, w->chunks[i].flags);
        fur_wr64(e + 8, w->chunks[i].offset);
        fur_wr64(e + 16, w->chunks[i].size);
        fur_wr64(e + 24, w->chunks[i].checksum);
    }
    const size_t table_size = (size_t)w->count * FUR_TABLE_ENTRY_SIZE;
    uint8_t header[FUR_HEADER_SIZE] = {0x89, 'F', 'U', 'R', '\r', '\n', 0x1a, '\n'};
    fur_wr16(header + 8, FUR_VERSION_MAJOR);
    fur_wr16(header + 10, FUR_VERSION_MINOR);
    fur_wr32(header + 12, FUR_HEADER_SIZE);
    fur_wr32(header + 16, w->count);
    fur_wr64(header + 24, file_size);
    fur_wr64(header + 32, FUR_HEADER_SIZE);
    fur_wr64(header + 40, fur_checksum(table, table_size));
    fur_wr64(header + 56, fur_checksum(header, 56));

    /* The padding after the last chunk, zeros (between chunks and in the reserved table room
     * the output file wrote zeros already: it fills what a write skips); then the table and
     * the header, which land in the first block the output file holds until its commit. */
    static const uint8_t zeros[64];
    fur_result r = FUR_OK;
    while (r == FUR_OK && w->written < file_size) {
        const uint64_t n = file_size - w->written < sizeof zeros ? file_size - w->written : sizeof zeros;
        r = write_at(w, zeros, n, w->written, err);
    }
    if (r == FUR_OK)
        r = write_at(w, table, table_size, FUR_HEADER_SIZE, err);
    if (r == FUR_OK)
        r = write_at(w, header, sizeof header, 0, err);
    if (r == FUR_OK)
        r = fur_outfile_commit(w->file, err);
    else
        fur_outfile_abort(w->file);
    free(w);
    return r;
}

/* The texture chunk's header and level table (FORMAT.md "Textures") into head
 * (at least 32 + 16 * levels + 16 bytes, or NULL); returns its size, a multiple of 16.
 * level_offset[l] / level_size[l] (may be NULL) get each level's place in the chunk. */
static uint64_t texture_header(uint32_t width, uint32_t height, uint32_t levels, uint32_t format,
                               uint8_t *head, uint64_t *level_size)
{
    const uint64_t head_size = (32 + 16ull * levels + 15) & ~(uint64_t)15;
    if (head) {
        memset(head, 0, (size_t)head_size);
        fur_wr32(head, width);
        fur_wr32(head + 4, height);
        fur_wr32(head + 8, levels);
        fur_wr32(head + 12, format);
    }
    uint64_t pos = head_size;
    uint32_t w = width, h = height;
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t size = fur_texture_level_bytes(format, w, h);
        if (head) {
            fur_wr64(head + 32 + 16 * l, pos);
            fur_wr64(head + 40 + 16 * l, size);
        }
        if (level_size)
            level_size[l] = size;
        pos = (pos + size + 15) & ~(uint64_t)15;
        w = w > 1 ? w / 2 : 1;
        h = h > 1 ? h / 2 : 1;
    }
    return head_size;
}

uint64_t fur_texture_encode(uint32_t width, uint32_t height, uint32_t levels, uint32_t format,
                            const uint8_t *const *level_data, uint8_t *out)
{
    uint64_t level_size[FUR_MAX_LEVELS];
    if (levels > FUR_MAX_LEVELS)
        return 0;
    uint64_t pos = texture_header(width, height, levels, format, out, level_size);
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t padded = (pos + level_size[l] + 15) & ~(uint64_t)15;
        if (out) {
            memcpy(out + pos, level_data[l], (size_t)level_size[l]);
            memset(out + pos + level_size[l], 0, (size_t)(padded - pos - level_size[l]));
        }
        pos = padded;
    }
    return pos;
}

fur_result fur_writer_add_texture(fur_writer *w, uint32_t type, uint32_t flags, uint32_t width,
                                  uint32_t height, uint32_t levels, uint32_t format,
                                  const uint8_t *const *level_data, fur_error *err)
{
    static const uint8_t zeros[16];
    if (!w || !level_data || levels == 0 || levels > FUR_MAX_LEVELS ||
        fur_texture_level_bytes(format, 1, 1) == 0)
        return fur_set_error(err, FUR_ERR_ARGUMENT, "fur_writer_add_texture: bad arguments");
    uint8_t head[32 + 16 * FUR_MAX_LEVELS + 16];
    uint64_t level_size[FUR_MAX_LEVELS];
    uint64_t head_size = texture_header(width, height, levels, format, head, level_size);
    fur_result r = fur_writer_begin_chunk(w, type, flags, err);
    if (r == FUR_OK)
        r = fur_writer_append(w, head, head_size, err);
    for (uint32_t l = 0; r == FUR_OK && l < levels; l++) {
        r = fur_writer_append(w, level_data[l], level_size[l], err);
        if (r == FUR_OK && level_size[l] % 16)
            r = fur_writer_append(w, zeros, 16 - level_size[l] % 16, err);
    }
    return r;
}
