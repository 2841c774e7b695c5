/* fur_table.c — the header and the chunk table: magic, header checksum, version, header
 * fields, table bounds and checksum, table entries and the zero padding between chunks; then
 * the checksum pass (fur_scan.c) and the layouts (fur_layout.c) over the chunks it found. */
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_read_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The chunks this version knows and whether each is required. */
const fur__known_chunk fur__known[FUR__KNOWN_COUNT] = {
    {FUR_CHUNK_PARM, 1}, {FUR_CHUNK_VPOS, 1}, {FUR_CHUNK_VNRM, 1}, {FUR_CHUNK_VTAN, 1},
    {FUR_CHUNK_VUVF, 1}, {FUR_CHUNK_VUVM, 0}, {FUR_CHUNK_TIDX, 1}, {FUR_CHUNK_WELD, 1},
    {FUR_CHUNK_EDGE, 1}, {FUR_CHUNK_FINS, 1}, {FUR_CHUNK_HAIR, 1}, {FUR_CHUNK_BASE, 1},
    {FUR_CHUNK_META, 0}, {FUR_CHUNK_VJNT, 0}, {FUR_CHUNK_VWGT, 0}, {FUR_CHUNK_SKIN, 0},
    {FUR_CHUNK_ANIM, 0}, {FUR_CHUNK_GROM, 0}, {FUR_CHUNK_GSHP, 0},
};
_Static_assert(sizeof fur__known / sizeof fur__known[0] == FUR__KNOWN_COUNT, "FUR__KNOWN_COUNT");

int fur__known_index(uint32_t type)
{
    for (size_t i = 0; i < FUR__KNOWN_COUNT; i++)
        if (fur__known[i].type == type)
            return (int)i;
    return -1;
}

static const uint8_t magic[8] = {0x89, 'F', 'U', 'R', '\r', '\n', 0x1a, '\n'};

/* fur_read_internal.h */
fur_result fur__parse(fur_asset *a, const char *name, fur_error *err)
{
    const uint8_t *d = a->bytes;
    const uint64_t n = a->size;
    if (n < 8 || memcmp(d, magic, 8) != 0) {
        if (n < 8 && memcmp(d, magic, (size_t)n) == 0)
            return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated: %llu bytes, no room for a header",
                                 name, (unsigned long long)n);
        return fur_set_error(err, FUR_ERR_MAGIC, "%s: not a .fur asset (bad magic)", name);
    }
    if (n < FUR_HEADER_SIZE)
        return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated: %llu bytes, the header needs 64", name,
                             (unsigned long long)n);
    if (CHECKSUM_BAD(fur_checksum(d, 56), fur_rd64(d + 56)))
        return fur_set_error(err, FUR_ERR_HEADER, "%s: header checksum mismatch", name);
    uint16_t major = fur_rd16(d + 8);
    a->minor = fur_rd16(d + 10);
    if (major != FUR_VERSION_MAJOR)
        return fur_set_error(err, FUR_ERR_VERSION, "%s: format version %u.%u; this reader knows %u.x", name,
                             major, a->minor, FUR_VERSION_MAJOR);
    uint32_t header_size = fur_rd32(d + 12), count = fur_rd32(d + 16), flags = fur_rd32(d + 20);
    uint64_t file_size = fur_rd64(d + 24), table_offset = fur_rd64(d + 32), reserved = fur_rd64(d + 48);
    if (header_size != FUR_HEADER_SIZE || flags != 0 || reserved != 0 || table_offset != FUR_HEADER_SIZE ||
        count > FUR_MAX_CHUNKS)
        return fur_set_error(err, FUR_ERR_HEADER, "%s: bad header fields (header size %u, flags %u, table at %llu, %u chunks)",
                             name, header_size, flags, (unsigned long long)table_offset, count);
    if (file_size > n)
        return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated: %llu bytes of %llu", name,
                             (unsigned long long)n, (unsigned long long)file_size);
    if (file_size < n)
        return fur_set_error(err, FUR_ERR_HEADER, "%s: %llu trailing bytes after the asset's end", name,
                             (unsigned long long)(n - file_size));
    const uint64_t table_end = table_offset + (uint64_t)count * FUR_TABLE_ENTRY_SIZE;
    if (table_end > n)
        return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated: the chunk table ends past the file", name);
    if (CHECKSUM_BAD(fur_checksum(d + table_offset, (size_t)(table_end - table_offset)), fur_rd64(d + 40)))
        return fur_set_error(err, FUR_ERR_TABLE, "%s: chunk table checksum mismatch", name);

    a->chunk_count = count;
    a->chunks = calloc(count ? count : 1, sizeof *a->chunks);
    if (!a->chunks)
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name);
    const fur_chunk_info *by_known[FUR__KNOWN_COUNT] = {0};
    uint64_t end = table_end;
    char tag[5];
    for (uint32_t i = 0; i < count; i++) {
        const uint8_t *e = d + table_offset + (uint64_t)i * FUR_TABLE_ENTRY_SIZE;
        fur_chunk_info *c = &a->chunks[i];
        fur_read_table_entry(e, c);
        fur_fourcc_str(c->type, tag);
        if (c->offset % FUR_CHUNK_ALIGN || c->offset < end || c->offset > file_size ||
            c->size > file_size - c->offset)
            return fur_set_error(err, FUR_ERR_TABLE,
                                 "%s: chunk %u (%s): offset %llu size %llu misaligned, overlapping or past the end",
                                 name, i, tag, (unsigned long long)c->offset, (unsigned long long)c->size);
        if (c->flags & ~(uint32_t)FUR_CHUNK_REQUIRED)
            return fur_set_error(err, FUR_ERR_TABLE, "%s: chunk %u (%s): unknown flags 0x%x", name, i, tag, c->flags);
        end = c->offset + c->size;
        int k = fur__known_index(c->type);
        c->known = k >= 0;
        if (k >= 0) {
            if (by_known[k])
                return fur_set_error(err, FUR_ERR_TABLE, "%s: chunk %s appears twice", name, tag);
            by_known[k] = c;
        } else {
            for (uint32_t j = 0; j < i; j++)
                if (a->chunks[j].type == c->type)
                    return fur_set_error(err, FUR_ERR_TABLE, "%s: chunk %s appears twice", name, tag);
            if (c->flags & FUR_CHUNK_REQUIRED)
                return fur_set_error(err, FUR_ERR_REQUIRED,
                                     "%s: chunk %s is required but unknown to this reader (version %u.%u)", name,
                                     tag, FUR_VERSION_MAJOR, FUR_VERSION_MINOR);
        }
    }
    if (fur_align64(end) != file_size)
        return fur_set_error(err, FUR_ERR_TABLE, "%s: the last chunk ends at %llu, the file at %llu", name,
                             (unsigned long long)end, (unsigned long long)file_size);
    /* Bytes between the table and the chunks are zero, so no byte of the file escapes a check. */
    uint64_t gap = table_end;
    for (uint32_t i = 0; i <= count; i++) {
        uint64_t next = i < count ? a->chunks[i].offset : file_size;
        int rc = fur__fill_range(a, gap, next - gap);
        if (rc != 0)
            return fur__read_error(rc, name, NULL, err);
        for (uint64_t b = gap; b < next; b++)
            if (d[b])
                return fur_set_error(err, FUR_ERR_TABLE, "%s: padding byte at %llu is not zero", name,
                                     (unsigned long long)b);
        if (i < count)
            gap = a->chunks[i].offset + a->chunks[i].size;
    }
    /* PARM's counts, once its own bytes are proven, let the pass scan the index chunks. */
    fur__scan_counts sc = {0};
    const fur_chunk_info *pc = by_known[fur__known_index(FUR_CHUNK_PARM)];
    int prc = pc ? fur__fill_range(a, pc->offset, pc->size) : 0;
    if (prc != 0)
        return fur__read_error(prc, name, "chunk PARM", err);
    if (pc && pc->size == sizeof(fur_params) &&
        !CHECKSUM_BAD(fur_checksum(d + pc->offset, (size_t)pc->size), pc->checksum)) {
        const fur_params *p = (const fur_params *)(const void *)(d + pc->offset);
        sc = (fur__scan_counts){p->vertex_count, p->triangle_count, p->welded_count, p->edge_count, 1};
    }
    fur__chunk_check *checks = calloc(count ? count : 1, sizeof *checks);
    uint32_t *order = calloc(count ? count : 1, sizeof *order);
    if (!checks || !order) {
        free(checks);
        free(order);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name);
    }
    fur__check_all_chunks(a, file_size, a->chunks, count, &sc, checks, order);
    free(order);
    for (uint32_t i = 0; i < count; i++)
        if (checks[i].io_error) {
            char what[16];
            snprintf(what, sizeof what, "chunk %s", fur_fourcc_str(a->chunks[i].type, tag));
            int rc = checks[i].io_error;
            free(checks);
            return fur__read_error(rc, name, what, err);
        }
    for (uint32_t i = 0; i < count; i++)
        if (!checks[i].checksum_ok) {
            free(checks);
            return fur_set_error(err, FUR_ERR_CHECKSUM, "%s: chunk %s: checksum mismatch (corrupted data)",
                                 name, fur_fourcc_str(a->chunks[i].type, tag));
        }
    const fur__chunk_check *by_known_check[FUR__KNOWN_COUNT] = {0};
    for (size_t k = 0; k < FUR__KNOWN_COUNT; k++)
        if (by_known[k])
            by_known_check[k] = &checks[by_known[k] - a->chunks];
    fur_result r = fur__check_layouts(a, name, by_known, by_known_check, err);
    free(checks);
    return r;
}
