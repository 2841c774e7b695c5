/* fur_scan.c — the checksum pass: every chunk's XXH64, and the index and vertex chunks' records
 * scanned in the same pass. */
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_read_internal.h"
#include "fur_vertex.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* Checksums and index scans in one pass over each chunk, 64 KiB at a time:
 * the scan reads the block while the hash has just brought it into cache, so
 * checking the indices costs next to nothing beyond the hash. Large files
 * split their chunks over two threads (greedy by size). */

enum {
    SCAN_NONE = 0, SCAN_TIDX, SCAN_WELD, SCAN_EDGE, SCAN_FINS, SCAN_VPOS, SCAN_VNRM, SCAN_VTAN, SCAN_VUVF,
    SCAN_VNRM16, SCAN_VTAN16 /* a lean open's compact VNRM / VTAN (2.3), unpacked a few at a time */
};

static int scan_kind(uint32_t type, uint64_t size, const fur__scan_counts *n, int lean)
{
    if (!n->valid)
        return SCAN_NONE;
    if (lean && type == FUR_CHUNK_VNRM && size == 4 * n->V) return SCAN_VNRM16;
    if (lean && type == FUR_CHUNK_VTAN && size == 8 * n->V) return SCAN_VTAN16;
    if (type == FUR_CHUNK_TIDX && size == 12 * n->T) return SCAN_TIDX;
    if (type == FUR_CHUNK_WELD && size == 4 * n->V) return SCAN_WELD;
    if (type == FUR_CHUNK_EDGE && size == 16 * n->E) return SCAN_EDGE;
    if (type == FUR_CHUNK_FINS && size % 16 == 0) return SCAN_FINS;
    if (type == FUR_CHUNK_VPOS && size == 12 * n->V) return SCAN_VPOS;
    if (type == FUR_CHUNK_VNRM && size == 12 * n->V) return SCAN_VNRM;
    if (type == FUR_CHUNK_VTAN && size == 16 * n->V) return SCAN_VTAN;
    if (type == FUR_CHUNK_VUVF && size == 8 * n->V) return SCAN_VUVF;
    return SCAN_NONE;
}

/* 1 when every index in the block is in range and every vertex record is what
 * FORMAT.md promises (branch-free accumulation; fur_vertex.c for the vertex chunks). */
static int scan_block(int kind, const uint8_t *p, uint64_t bytes, const fur__scan_counts *n, fur__chunk_check *out)
{
    const float *fl = (const float *)(const void *)p;
    if (kind == SCAN_VNRM16 || kind == SCAN_VTAN16) {
        const int16_t *in = (const int16_t *)(const void *)p;
        const uint64_t per = kind == SCAN_VNRM16 ? 4 : 8, count = bytes / per;
        float f[4 * 1024];
        int ok = 1;
        for (uint64_t b = 0; b < count; b += 1024) {
            const uint64_t k = count - b < 1024 ? count - b : 1024;
            uint64_t at;
            if (kind == SCAN_VNRM16) {
                fur_vnrm_unpack(in + 2 * b, k, f);
                ok &= fur_vnrm_block(f, k);
            } else {
                ok &= fur_vtan_unpack(in + 4 * b, k, f, &at) == NULL && fur_vtan_block(f, k);
            }
        }
        return ok;
    }
    switch (kind) {
    case SCAN_VPOS: return fur_vpos_block(fl, bytes / 12, out->lo, out->hi);
    case SCAN_VNRM: return fur_vnrm_block(fl, bytes / 12);
    case SCAN_VTAN: return fur_vtan_block(fl, bytes / 16);
    case SCAN_VUVF: return fur_finite_block(fl, bytes / 4);
    default: break;
    }
    uint32_t bad = 0;
    if (kind == SCAN_TIDX || kind == SCAN_WELD) {
        const uint32_t *x = (const uint32_t *)(const void *)p;
        const uint64_t limit = kind == SCAN_TIDX ? n->V : n->W;
        uint32_t maxi = 0;
        for (uint64_t i = 0; i < bytes / 4; i++)
            maxi = x[i] > maxi ? x[i] : maxi;
        bad = maxi >= limit;
    } else if (kind == SCAN_EDGE) {
        const fur_edge *e = (const fur_edge *)(const void *)p;
        for (uint64_t i = 0; i < bytes / 16; i++)
            bad |= (e[i].v0 >= e[i].v1) | (e[i].v1 >= n->W) | (e[i].f0 >= n->T) |
                   ((e[i].f1 >= n->T) & (e[i].f1 != FUR_NO_FACE));
    } else if (kind == SCAN_FINS) {
        const fur_fin *f = (const fur_fin *)(const void *)p;
        for (uint64_t i = 0; i < bytes / 16; i++)
            bad |= (f[i].edge >= n->E) | (f[i].va >= n->V) | (f[i].vb >= n->V) | ((f[i].flags & ~3u) != 0);
    }
    return !bad;
}

/* A lean open (fur_read_internal.h) reads what only the scan needs (the vertex chunks scanned,
 * the texels behind a texture's level table) through a block of scratch, never into the asset's
 * buffer; a chunk the scan finds at fault is then read in whole, for the layout checks to name the
 * element. The prefix of a texture the layout checks read: its header and largest level table. */
#define LEAN_TEXTURE_HEAD (32u + 16u * FUR_MAX_LEVELS)

static int is_texture(uint32_t type)
{
    return type == FUR_CHUNK_HAIR || type == FUR_CHUNK_BASE || type == FUR_CHUNK_GROM;
}

static void check_chunk(const fur_asset *a, const fur_chunk_info *c, const fur__scan_counts *n, uint8_t *scratch,
                        fur__chunk_check *out)
{
    const uint8_t *d = a->bytes;
    const int kind = scan_kind(c->type, c->size, n, a->lean);
    /* streamed: bytes from head on go through scratch (lean, read from the file) */
    const int streamed = a->lean && a->fd >= 0 && scratch && (kind >= SCAN_VPOS || is_texture(c->type));
    const uint64_t head = !streamed ? c->size : is_texture(c->type) && c->size > LEAN_TEXTURE_HEAD
                                                    ? LEAN_TEXTURE_HEAD : is_texture(c->type) ? c->size : 0;
    if (kind == SCAN_NONE && a->fd < 0) {
        out->checksum_ok = !CHECKSUM_BAD(fur_checksum(d + c->offset, (size_t)c->size), c->checksum);
        return;
    }
    fur_hasher h;
    fur_hasher_reset(&h);
    int ok = 1;
    for (int k = 0; k < 3; k++) {
        out->lo[k] = INFINITY;
        out->hi[k] = -INFINITY;
    }
    /* FUR__SCAN_BLOCK: a multiple of every record size the scan reads (4, 8, 12, 16), and small
     * enough that a block just read stays in cache for the hash and the scan. */
    for (uint64_t o = 0; o < c->size;) {
        uint64_t len = c->size - o < FUR__SCAN_BLOCK ? c->size - o : FUR__SCAN_BLOCK;
        const uint8_t *p = d + c->offset + o;
        int rc;
        if (o < head) { /* into the asset's buffer: all of it, or a texture's head */
            len = head - o < len ? head - o : len;
            rc = fur__fill_range(a, c->offset + o, len);
        } else { /* streamed: into scratch only */
            rc = fur__read_at(a->fd, scratch, c->offset + o, len);
            p = scratch;
        }
        if (rc != 0) {
            out->io_error = rc;
            return;
        }
        fur_hasher_update(&h, p, (size_t)len);
        if (kind != SCAN_NONE)
            ok &= scan_block(kind, p, len, n, out);
        o += len;
    }
    out->checksum_ok = !CHECKSUM_BAD(fur_hasher_digest(&h), c->checksum);
    out->scanned = kind != SCAN_NONE;
    out->scan_ok = ok;
    if (streamed && out->checksum_ok && !ok) /* at fault: the layout checks name the element */
        out->io_error = fur__fill_range(a, c->offset, c->size);
}

typedef struct check_job {
    const fur_asset *a;
    const fur_chunk_info *chunks;
    const uint32_t *order; /* chunk indices of this job */
    uint32_t count;
    const fur__scan_counts *n;
    fur__chunk_check *results;
} check_job;

static void *run_job(void *arg)
{
    const check_job *j = arg;
    /* a lean open's scratch block (NULL without memory: every chunk is then read in whole) */
    uint8_t *scratch = j->a->lean ? fur_buffer_alloc(FUR__SCAN_BLOCK) : NULL;
    for (uint32_t i = 0; i < j->count; i++)
        check_chunk(j->a, &j->chunks[j->order[i]], j->n, scratch, &j->results[j->order[i]]);
    free(scratch);
    return NULL;
}

/* Files at least this big check their chunks on two threads. */
#define FUR_PARALLEL_BYTES (8u << 20)

void fur__check_all_chunks(const fur_asset *d, uint64_t file_size, const fur_chunk_info *chunks,
                           uint32_t count, const fur__scan_counts *n, fur__chunk_check *results, uint32_t *order)
{
    /* Biggest first, each to the lighter of two jobs (greedy LPT). */
    for (uint32_t i = 0; i < count; i++)
        order[i] = i;
    for (uint32_t i = 1; i < count; i++) /* insertion sort: chunk counts are small */
        for (uint32_t k = i; k > 0 && chunks[order[k]].size > chunks[order[k - 1]].size; k--) {
            uint32_t t = order[k];
            order[k] = order[k - 1];
            order[k - 1] = t;
        }
    if (file_size < FUR_PARALLEL_BYTES || count < 2) {
        check_job all = {d, chunks, order, count, n, results};
        run_job(&all);
        return;
    }
    /* order[0..a) for job A, order[count-b..count) for job B, built in place. */
    uint32_t *a = order, *b = order + count;
    uint32_t na = 0, nb = 0;
    uint64_t la = 0, lb = 0;
    uint32_t tmp[FUR_MAX_CHUNKS];
    memcpy(tmp, order, count * sizeof *tmp);
    for (uint32_t i = 0; i < count; i++) {
        if (la <= lb) {
            a[na++] = tmp[i];
            la += chunks[tmp[i]].size;
        } else {
            *--b = tmp[i];
            nb++;
            lb += chunks[tmp[i]].size;
        }
    }
    check_job ja = {d, chunks, a, na, n, results}, jb = {d, chunks, b, nb, n, results};
    pthread_t th;
    if (pthread_create(&th, NULL, run_job, &jb) != 0) {
        run_job(&ja);
        run_job(&jb);
        return;
    }
    run_job(&ja);
    pthread_join(th, NULL);
}
