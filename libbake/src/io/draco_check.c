/* draco_check.c — the counts a Draco stream declares, checked against its size
 * before Draco decodes it. Draco reserves memory from the connectivity header's
 * counts (faces, vertices, symbols) before it reads the data they describe, so a
 * 100-byte file could make it reserve gigabytes. The header is read here in C
 * from the bitstream layout (Draco 1.5, bitstream versions 1.0 to 2.2):
 *
 *   "DRACO", major u8, minor u8, encoder type u8 (0 point cloud, 1 mesh),
 *   method u8 (0 sequential, 1 edgebreaker), flags u16 (0x8000: metadata);
 *   metadata when flagged (below); then the connectivity header:
 *   sequential:  faces, points (u32 each before 2.2, varints from 2.2);
 *   edgebreaker: traversal type u8; [new vertices (before 2.2)]; encoded
 *                vertices; faces; attribute data u8; symbols; split symbols
 *                (u32 each before 2.0, varints from 2.0).
 *   metadata: varint attribute-metadata count, each a varint id and a metadata;
 *   then the file's metadata. A metadata: varint entry count, each a name (u8
 *   length + bytes) and a value (varint size >= 1 + bytes); varint sub-metadata
 *   count, each a name and a metadata.
 *
 * The bound: Draco's best coding (a valence-coded regular grid whose positions
 * are predicted exactly) spends about a tenth of a bit per face; every count is
 * allowed DRACO_COUNTS_PER_BYTE per byte of the stream (1/32 bit per face),
 * well above any real file, so memory stays proportional to the file's size.
 * What cannot be read here (an unknown version or method, a truncated header)
 * is left to Draco, which refuses it before it reserves anything. */
#include "draco_check.h"
#include "core.h"

#include <string.h>

#define DRACO_COUNTS_PER_BYTE 256u

typedef struct rd {
    const uint8_t *p;
    size_t n, at;
} rd;

static int rd_u8(rd *r, uint32_t *v)
{
    if (r->at >= r->n)
        return 0;
    *v = r->p[r->at++];
    return 1;
}

static int rd_u32(rd *r, uint32_t *v)
{
    if (r->n - r->at < 4)
        return 0;
    const uint8_t *b = r->p + r->at;
    *v = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
    r->at += 4;
    return 1;
}

/* Draco's DecodeVarint for uint32 as Draco 1.5 reads it: up to 6 bytes (its depth limit,
 * sizeof + 1), 7 bits each, the value kept modulo 2^32 (its shifts drop the high bits). */
static int rd_varint(rd *r, uint32_t *v)
{
    uint64_t x = 0;
    for (int k = 0; k < 6; k++) {
        uint32_t b;
        if (!rd_u8(r, &b))
            return 0;
        x |= (uint64_t)(b & 0x7f) << (7 * k);
        if (!(b & 0x80)) {
            *v = (uint32_t)x;
            return 1;
        }
    }
    return 0;
}

static int rd_skip(rd *r, size_t k)
{
    if (r->n - r->at < k)
        return 0;
    r->at += k;
    return 1;
}

static int rd_name(rd *r)
{
    uint32_t len;
    return rd_u8(r, &len) && rd_skip(r, len);
}

/* One metadata and its sub-metadata, depth first, without recursion: the
 * stack holds each open level's sub-metadata still to read (each begins with
 * its name). A level takes at least two bytes, which bounds the depth. */
static int skip_metadata(rd *r)
{
    const size_t max_depth = (r->n - r->at) / 2 + 2;
    uint32_t *stack = bake__malloc(bake__mul_size(max_depth, sizeof *stack));
    if (!stack)
        return -1;
    size_t depth = 0;
    int ok = 1;
    for (int first = 1;; first = 0) {
        if (!first) {
            while (depth > 0 && stack[depth - 1] == 0)
                depth--;
            if (depth == 0)
                break;
            stack[depth - 1]--;
            if (!rd_name(r)) {
                ok = 0;
                break;
            }
        }
        uint32_t entries, subs;
        if (!rd_varint(r, &entries)) {
            ok = 0;
            break;
        }
        for (uint32_t e = 0; ok && e < entries; e++) {
            uint32_t size;
            ok = rd_name(r) && rd_varint(r, &size) && size > 0 && rd_skip(r, size);
        }
        if (!ok || !rd_varint(r, &subs) || subs > r->n - r->at || depth == max_depth) {
            ok = 0;
            break;
        }
        stack[depth++] = subs;
    }
    bake_free(stack);
    return ok;
}

static int rd_count(rd *r, int varint, uint32_t *v) { return varint ? rd_varint(r, v) : rd_u32(r, v); }

bake_result bake__draco_check_counts(const char *name, const void *data, size_t size, bake_error *err)
{
    rd r = {data, size, 0};
    uint32_t major, minor, type, method, f0, f1;
    if (size < 11 || memcmp(data, "DRACO", 5) != 0)
        return BAKE_OK; /* Draco says what it is not */
    r.at = 5;
    rd_u8(&r, &major);
    rd_u8(&r, &minor);
    rd_u8(&r, &type);
    rd_u8(&r, &method);
    rd_u8(&r, &f0);
    rd_u8(&r, &f1);
    const uint32_t version = major << 8 | minor, flags = f0 | f1 << 8;
    if (version < 0x0100 || version > 0x0202 || type != 1 || method > 1)
        return BAKE_OK; /* a point cloud, or a version or method Draco refuses */
    if (flags & 0x8000) {
        uint32_t atts = 0, id;
        int ok = rd_varint(&r, &atts) && atts <= r.n - r.at;
        for (uint32_t a = 0; ok == 1 && a < atts; a++)
            ok = rd_varint(&r, &id) ? skip_metadata(&r) : 0;
        if (ok == 1)
            ok = skip_metadata(&r);
        if (ok < 0)
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        if (!ok)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: Draco metadata is cut short or malformed", name);
    }
    const uint64_t most = (uint64_t)DRACO_COUNTS_PER_BYTE * size;
    const char *what[5] = {NULL};
    uint32_t count[5] = {0};
    int n = 0, ok;
    if (method == 0) {
        const int vi = version >= 0x0202;
        what[0] = "faces", what[1] = "points";
        ok = rd_count(&r, vi, &count[0]) && rd_count(&r, vi, &count[1]);
        n = 2;
    } else {
        const int vi = version >= 0x0200;
        uint32_t traversal;
        ok = rd_u8(&r, &traversal);
        if (ok && version < 0x0202) {
            what[n] = "new vertices";
            ok = rd_count(&r, vi, &count[n++]);
        }
        uint32_t attribute_data;
        what[n] = "vertices", what[n + 1] = "faces", what[n + 2] = "symbols", what[n + 3] = "split symbols";
        ok = ok && rd_count(&r, vi, &count[n]) && rd_count(&r, vi, &count[n + 1]) && rd_u8(&r, &attribute_data) &&
             rd_count(&r, vi, &count[n + 2]) && rd_count(&r, vi, &count[n + 3]);
        n += 4;
    }
    /* Every count read is checked, also when a later one cannot be read: Draco may reserve
     * from the first before it fails on the next (a header cut short leaves the rest 0). */
    (void)ok;
    for (int k = 0; k < n; k++)
        if (count[k] > most)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: the Draco connectivity header declares %u %s in a %zu-byte stream "
                                  "(at most %u per byte): a damaged or hostile file",
                                  name, count[k], what[k], size, DRACO_COUNTS_PER_BYTE);
    return BAKE_OK;
}
