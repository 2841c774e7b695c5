/* fur_read.c — the .fur reader: every byte checked before a pointer is handed out.
 *
 * Order of checks (each failure has its own code, FORMAT.md "Reader errors"):
 * magic, header checksum, version, header fields, table bounds and checksum,
 * table entries, chunk checksums, then the layouts of the chunks this version
 * knows (sizes from PARM's counts, every index range, the vertex records and
 * bounds (fur_vertex.c), texture level tables, META (fur_json.c)).
 * All arithmetic on sizes from the file is done in uint64 with overflow checks.
 */
#define _DEFAULT_SOURCE
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_json.h"
#include "fur_vertex.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

struct fur_asset {
    const uint8_t *bytes;
    uint64_t size;
    void *owned;     /* free on close, or NULL */
    uint16_t minor;
    uint32_t chunk_count;
    fur_chunk_info *chunks;
    fur_view view;
    /* fur_open_file(_into): the file is read into fill (= bytes) as the checks go. */
    int fd;
    uint8_t *fill;
    fur_clip *clips;       /* ANIM, laid out by the reader */
    fur_channel *channels;
    fur_fin *fins;         /* 2.3, an empty FINS: the fins the reader derived */
    float *normals, *tangents; /* 2.3, compact VNRM / VTAN: unpacked by the reader */
};

void (*fur_test_hook_after_size)(int fd, const char *path);

/* Reads [off, off + len) of the file into the buffer when the asset is read
 * from a file descriptor (a no-op otherwise); 0 on success, -1 on a read error,
 * 1 when the file ends early: it shrank after its size was taken. */
static int fill_range(const fur_asset *a, uint64_t off, uint64_t len)
{
    if (a->fd < 0)
        return 0;
    while (len) {
        ssize_t k = pread(a->fd, a->fill + off, len > (1u << 30) ? (1u << 30) : (size_t)len, (off_t)off);
        if (k < 0 && errno == EINTR)
            continue;
        if (k == 0)
            return 1;
        if (k < 0)
            return -1;
        off += (uint64_t)k;
        len -= (uint64_t)k;
    }
    return 0;
}

static fur_result read_error(int rc, const char *name, const char *what, fur_error *err)
{
    if (rc > 0)
        return fur_set_error(err, FUR_ERR_TRUNCATED, "%s: truncated while being read%s%s (the file shrank)", name,
                             what ? ": " : "", what ? what : "");
    return fur_set_error(err, FUR_ERR_IO, "%s: read failed%s%s: %s", name, what ? ": " : "", what ? what : "",
                         strerror(errno));
}

static const char *const result_names[FUR_RESULT_COUNT_] = {
    "ok", "io", "truncated", "magic", "version", "header", "table", "checksum",
    "required", "missing", "layout", "nomem", "argument",
};

const char *fur_result_name(fur_result r)
{
    return (unsigned)r < FUR_RESULT_COUNT_ ? result_names[r] : "unknown";
}

fur_result fur_set_error(fur_error *err, fur_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

const char *fur_fourcc_str(uint32_t type, char buf[5])
{
    for (int i = 0; i < 4; i++) {
        unsigned char c = (unsigned char)(type >> (8 * i));
        buf[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
    }
    buf[4] = 0;
    return buf;
}

/* The chunks this version knows: their flags and fixed element size (0: variable). */
typedef struct known_chunk {
    uint32_t type;
    int required;
} known_chunk;

static const known_chunk known[] = {
    {FUR_CHUNK_PARM, 1}, {FUR_CHUNK_VPOS, 1}, {FUR_CHUNK_VNRM, 1}, {FUR_CHUNK_VTAN, 1},
    {FUR_CHUNK_VUVF, 1}, {FUR_CHUNK_VUVM, 0}, {FUR_CHUNK_TIDX, 1}, {FUR_CHUNK_WELD, 1},
    {FUR_CHUNK_EDGE, 1}, {FUR_CHUNK_FINS, 1}, {FUR_CHUNK_HAIR, 1}, {FUR_CHUNK_BASE, 1},
    {FUR_CHUNK_META, 0}, {FUR_CHUNK_VJNT, 0}, {FUR_CHUNK_VWGT, 0}, {FUR_CHUNK_SKIN, 0},
    {FUR_CHUNK_ANIM, 0}, {FUR_CHUNK_GROM, 0}, {FUR_CHUNK_GSHP, 0},
};
#define KNOWN_COUNT (sizeof known / sizeof known[0])

static int known_index(uint32_t type)
{
    for (size_t i = 0; i < KNOWN_COUNT; i++)
        if (known[i].type == type)
            return (int)i;
    return -1;
}

static int is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

/* Checks a texture chunk and fills t with pointers into it. */
static fur_result check_texture(const char *name, const char *tag, const uint8_t *d, uint64_t size,
                                uint32_t want_format, uint32_t alt_format, fur_texture *t, fur_error *err)
{
    if (size < 32)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %llu bytes, shorter than its 32-byte header",
                             name, tag, (unsigned long long)size);
    uint32_t w = fur_rd32(d), h = fur_rd32(d + 4), levels = fur_rd32(d + 8), format = fur_rd32(d + 12);
    if (!is_pow2(w) || !is_pow2(h) || w > FUR_MAX_TEXTURE_SIDE || h > FUR_MAX_TEXTURE_SIDE)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: size %ux%u is not a power of two up to %u",
                             name, tag, w, h, FUR_MAX_TEXTURE_SIDE);
    /* alt_format (0: none): the block-compressed format 2.3 allows in the chunk */
    if (format != want_format && (alt_format == 0 || format != alt_format)) {
        if (alt_format)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: format %u, expected %u or %u", name, tag,
                                 format, want_format, alt_format);
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: format %u, expected %u", name, tag,
                             format, want_format);
    }
    uint32_t max_levels = 1;
    for (uint32_t s = w > h ? w : h; s > 1; s >>= 1)
        max_levels++;
    if (levels < 1 || levels > max_levels)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %u mip levels, expected 1..%u", name,
                             tag, levels, max_levels);
    for (int i = 16; i < 32; i++)
        if (d[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: reserved header bytes not zero",
                                 name, tag);
    if (size < 32 + 16ull * levels)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: level table past the chunk's end",
                             name, tag);
    t->width = w;
    t->height = h;
    t->levels = levels;
    t->format = format;
    uint32_t lw = w, lh = h;
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t off = fur_rd64(d + 32 + 16 * l), sz = fur_rd64(d + 40 + 16 * l);
        uint64_t want = fur_texture_level_bytes(format, lw, lh);
        if (sz != want)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: level %u holds %llu bytes, %ux%u needs %llu",
                                 name, tag, l, (unsigned long long)sz, lw, lh, (unsigned long long)want);
        if (off % 16 || off < 32 + 16ull * levels || off > size || sz > size - off)
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk %s: level %u at offset %llu is misaligned or past the chunk's end",
                                 name, tag, l, (unsigned long long)off);
        t->level_data[l] = d + off;
        t->level_size[l] = sz;
        lw = lw > 1 ? lw / 2 : 1;
        lh = lh > 1 ? lh / 2 : 1;
    }
    return FUR_OK;
}

/* A fuzzing build ignores checksum mismatches so mutated inputs reach the layout
 * checks behind them (the fuzzer cannot forge XXH64); never in a real build. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define CHECKSUM_BAD(computed, stored) ((void)(computed), (void)(stored), 0)
#else
#define CHECKSUM_BAD(computed, stored) ((computed) != (stored))
#endif

/* Checksums and index scans in one pass over each chunk, 64 KiB at a time:
 * the scan reads the block while the hash has just brought it into cache, so
 * checking the indices costs next to nothing beyond the hash. Large files
 * split their chunks over two threads (greedy by size). */
typedef struct scan_counts {
    uint64_t V, T, W, E; /* from PARM, when its checksum and size were right */
    int valid;
} scan_counts;

typedef struct chunk_check {
    int io_error;  /* reading from the file failed (-1) or found it shorter (1) */
    int checksum_ok;
    int scanned;   /* the scan ran over the whole chunk */
    int scan_ok;   /* ... and found every index in range, every vertex record right */
    float lo[3], hi[3]; /* VPOS: the positions' min and max */
} chunk_check;

enum { SCAN_NONE = 0, SCAN_TIDX, SCAN_WELD, SCAN_EDGE, SCAN_FINS, SCAN_VPOS, SCAN_VNRM, SCAN_VTAN, SCAN_VUVF };

static int scan_kind(uint32_t type, uint64_t size, const scan_counts *n)
{
    if (!n->valid)
        return SCAN_NONE;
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
static int scan_block(int kind, const uint8_t *p, uint64_t bytes, const scan_counts *n, chunk_check *out)
{
    const float *fl = (const float *)(const void *)p;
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

static void check_chunk(const fur_asset *a, const fur_chunk_info *c, const scan_counts *n, chunk_check *out)
{
    const uint8_t *d = a->bytes;
    const int kind = scan_kind(c->type, c->size, n);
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
    /* 48 KiB: a multiple of every record size the scan reads (4, 8, 12, 16), and small enough
     * that a block just read stays in cache for the hash and the scan. */
    const uint64_t block = 48u << 10;
    for (uint64_t o = 0; o < c->size; o += block) {
        uint64_t len = c->size - o < block ? c->size - o : block;
        int rc = fill_range(a, c->offset + o, len);
        if (rc != 0) {
            out->io_error = rc;
            return;
        }
        fur_hasher_update(&h, d + c->offset + o, (size_t)len);
        if (kind != SCAN_NONE)
            ok &= scan_block(kind, d + c->offset + o, len, n, out);
    }
    out->checksum_ok = !CHECKSUM_BAD(fur_hasher_digest(&h), c->checksum);
    out->scanned = kind != SCAN_NONE;
    out->scan_ok = ok;
}

typedef struct check_job {
    const fur_asset *a;
    const fur_chunk_info *chunks;
    const uint32_t *order; /* chunk indices of this job */
    uint32_t count;
    const scan_counts *n;
    chunk_check *results;
} check_job;

static void *run_job(void *arg)
{
    const check_job *j = arg;
    for (uint32_t i = 0; i < j->count; i++)
        check_chunk(j->a, &j->chunks[j->order[i]], j->n, &j->results[j->order[i]]);
    return NULL;
}

/* Files at least this big check their chunks on two threads. */
#define FUR_PARALLEL_BYTES (8u << 20)

static void check_all_chunks(const fur_asset *d, uint64_t file_size, const fur_chunk_info *chunks,
                             uint32_t count, const scan_counts *n, chunk_check *results, uint32_t *order)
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

/* --- 2.1: VJNT, VWGT, SKIN, ANIM (FORMAT.md) -------------------------------- */

static int unit_quat(const float *q)
{
    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return fabs(l - 1.0) <= 0.01;
}

static int all_finite(const float *f, uint64_t n)
{
    for (uint64_t i = 0; i < n; i++)
        if (!isfinite(f[i]))
            return 0;
    return 1;
}

static uint32_t rd32(const uint8_t *p)
{
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}

/* One pass over ANIM: checks everything; with clips/channels set it also fills them. */
static fur_result walk_anim(const char *name, const uint8_t *d, uint64_t size, uint32_t J, uint32_t *clip_count,
                            uint64_t *channel_total, fur_clip *clips, fur_channel *channels, fur_error *err)
{
    if (size < 16 || rd32(d + 4) || rd32(d + 8) || rd32(d + 12))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: header is not 16 bytes with reserved zero", name);
    const uint32_t nclips = rd32(d);
    /* every clip takes at least 16 + 32 bytes: a count the bytes cannot hold is refused here */
    if (nclips == 0 || nclips > (size - 16) / 48)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: %u clips do not fit in %llu bytes", name, nclips,
                             (unsigned long long)size);
    uint64_t o = 16, ch_total = 0;
    for (uint32_t ci = 0; ci < nclips; ci++) {
        if (size - o < 16)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: header past the end", name, ci);
        const uint32_t name_size = rd32(d + o), nch = rd32(d + o + 4), reserved = rd32(d + o + 12);
        float duration;
        memcpy(&duration, d + o + 8, 4);
        if (reserved || name_size > FUR_MAX_CLIP_NAME || nch == 0 || !isfinite(duration) || duration < 0)
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk ANIM: clip %u: bad header (name %u bytes, %u channels, duration %g)", name,
                                 ci, name_size, nch, (double)duration);
        o += 16;
        const uint64_t padded = ((uint64_t)name_size + 3) & ~(uint64_t)3;
        if (size - o < padded)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name past the end", name, ci);
        int name_ok = memchr(d + o, 0, name_size) == NULL;
        for (uint64_t k = 0; name_ok && k < name_size;) {
            size_t n = fur_utf8_len(d + o + k, name_size - k);
            name_ok = n != 0;
            k += n;
        }
        if (!name_ok)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name is not UTF-8 without NUL", name, ci);
        for (uint64_t k = name_size; k < padded; k++)
            if (d[o + k])
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name padding is not zero", name, ci);
        if (clips) {
            clips[ci].name = (const char *)(d + o);
            clips[ci].name_size = name_size;
            clips[ci].duration = duration;
            clips[ci].channel_count = nch;
            clips[ci].channels = channels + ch_total;
        }
        o += padded;
        if (nch > (size - o) / 32)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: %u channels do not fit", name, ci, nch);
        for (uint32_t k = 0; k < nch; k++) {
            if (size - o < 16)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u channel %u: past the end", name, ci, k);
            const uint32_t joint = rd32(d + o), path = rd32(d + o + 4), interp = rd32(d + o + 8),
                           keys = rd32(d + o + 12);
            o += 16;
            if (joint >= J || path < FUR_ANIM_TRANSLATION || path > FUR_ANIM_SCALE || interp > FUR_INTERP_CUBICSPLINE ||
                keys == 0)
                return fur_set_error(err, FUR_ERR_LAYOUT,
                                     "%s: chunk ANIM: clip %u channel %u: joint %u of %u, path %u, interpolation %u, "
                                     "%u keys",
                                     name, ci, k, joint, J, path, interp, keys);
            const uint64_t comps = path == FUR_ANIM_ROTATION ? 4 : 3;
            const uint64_t nvals = (uint64_t)keys * comps * (interp == FUR_INTERP_CUBICSPLINE ? 3 : 1);
            const uint64_t need = 4 * ((uint64_t)keys + nvals); /* keys < 2^32: no overflow */
            if (size - o < need)
                return fur_set_error(err, FUR_ERR_LAYOUT,
                                     "%s: chunk ANIM: clip %u channel %u: %u keys need %llu bytes, %llu are left", name,
                                     ci, k, keys, (unsigned long long)need, (unsigned long long)(size - o));
            const float *times = (const float *)(const void *)(d + o);
            const float *values = times + keys;
            for (uint32_t t = 0; t < keys; t++)
                if (!isfinite(times[t]) || (t == 0 && times[0] < 0) || (t > 0 && !(times[t] > times[t - 1])) ||
                    times[t] > duration)
                    return fur_set_error(err, FUR_ERR_LAYOUT,
                                         "%s: chunk ANIM: clip %u channel %u: key time %u (%g) is not finite, "
                                         "negative, not increasing or past the duration",
                                         name, ci, k, t, (double)times[t]);
            if (!all_finite(values, nvals))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u channel %u: a value is not finite",
                                     name, ci, k);
            if (path == FUR_ANIM_ROTATION) {
                const uint64_t step = interp == FUR_INTERP_CUBICSPLINE ? 12 : 4, first = interp == FUR_INTERP_CUBICSPLINE ? 4 : 0;
                for (uint32_t t = 0; t < keys; t++)
                    if (!unit_quat(values + t * step + first))
                        return fur_set_error(err, FUR_ERR_LAYOUT,
                                             "%s: chunk ANIM: clip %u channel %u: rotation key %u is not a unit quaternion",
                                             name, ci, k, t);
            }
            if (channels) {
                fur_channel *c = &channels[ch_total];
                c->joint = joint;
                c->path = path;
                c->interpolation = interp;
                c->key_count = keys;
                c->times = times;
                c->values = values;
            }
            ch_total++;
            o += need;
        }
    }
    if (o != size)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: %llu bytes, the clips take %llu", name,
                             (unsigned long long)size, (unsigned long long)o);
    *clip_count = nclips;
    *channel_total = ch_total;
    return FUR_OK;
}

static fur_result check_skin(fur_asset *a, const char *name, const fur_chunk_info *vj, const fur_chunk_info *vw,
                             const fur_chunk_info *sk, const fur_chunk_info *an, uint64_t V, fur_error *err)
{
    if (!vj && !vw && !sk && !an)
        return FUR_OK;
    if (!vj || !vw || !sk)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunks VJNT, VWGT and SKIN come together (and ANIM only with them)",
                             name);
    const uint8_t *s = a->bytes + sk->offset;
    if (sk->size < 16 || rd32(s + 4) || rd32(s + 8) || rd32(s + 12))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: header is not 16 bytes with reserved zero", name);
    const uint32_t J = rd32(s);
    if (J == 0 || J > FUR_MAX_JOINTS || sk->size != 16 + (uint64_t)J * sizeof(fur_joint))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: %llu bytes for %u joints (1..%u, 176 bytes each)",
                             name, (unsigned long long)sk->size, J, FUR_MAX_JOINTS);
    const fur_joint *joints = (const fur_joint *)(const void *)(s + 16);
    for (uint32_t j = 0; j < J; j++) {
        const fur_joint *jt = &joints[j];
        if (jt->parent < FUR_NO_PARENT || (jt->parent >= 0 && (uint32_t)jt->parent >= j))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: joint %u: parent %d does not come before it",
                                 name, j, jt->parent);
        if (jt->reserved || !all_finite(jt->translation, 3 + 4 + 3 + 16 + 16) || !unit_quat(jt->rotation))
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk SKIN: joint %u: reserved not zero, a value not finite or the rotation not "
                                 "a unit quaternion",
                                 name, j);
    }
    const uint16_t *vjs = (const uint16_t *)(const void *)(a->bytes + vj->offset);
    const float *vws = (const float *)(const void *)(a->bytes + vw->offset);
    for (uint64_t v = 0; v < V; v++) {
        double sum = 0;
        for (int k = 0; k < 4; k++) {
            const float w = vws[4 * v + k];
            if (vjs[4 * v + k] >= J)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VJNT: vertex %llu: joint %u of %u", name,
                                     (unsigned long long)v, vjs[4 * v + k], J);
            if (!(w >= 0.0f && w <= 1.0f))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VWGT: vertex %llu: weight %g is not in [0,1]",
                                     name, (unsigned long long)v, (double)w);
            sum += w;
        }
        if (fabs(sum - 1.0) > 1e-3)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VWGT: vertex %llu: weights sum to %g, not 1", name,
                                 (unsigned long long)v, sum);
    }
    fur_view *view = &a->view;
    if (an) {
        const uint8_t *d = a->bytes + an->offset;
        uint32_t nclips = 0;
        uint64_t nch = 0;
        fur_result r = walk_anim(name, d, an->size, J, &nclips, &nch, NULL, NULL, err);
        if (r != FUR_OK)
            return r;
        /* both counts are bounded by the chunk's bytes (checked above) */
        a->clips = calloc(nclips, sizeof *a->clips);
        a->channels = calloc(nch, sizeof *a->channels);
        if (!a->clips || !a->channels)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name);
        r = walk_anim(name, d, an->size, J, &nclips, &nch, a->clips, a->channels, err);
        if (r != FUR_OK)
            return r;
        view->clip_count = nclips;
        view->clips = a->clips;
    }
    view->vertex_joints = vjs;
    view->vertex_weights = vws;
    view->joint_count = J;
    view->joints = joints;
    return FUR_OK;
}

/* 2.2: GROM and GSHP come together (FORMAT.md "Chunks added in version 2.2: the groom"): GROM an
 * RG8 texture of HAIR's level-0 size (or, 2.3, 1x1) with one level, GSHP 64 bytes with every field in range. */
static fur_result check_groom(fur_asset *a, const char *name, const fur_chunk_info *gr, const fur_chunk_info *gs,
                              fur_error *err)
{
    if (!gr && !gs)
        return FUR_OK;
    if (!gr || !gs)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s without %s: GROM and GSHP come together", name,
                             gr ? "GROM" : "GSHP", gr ? "GSHP" : "GROM");
    fur_view *v = &a->view;
    fur_texture t;
    memset(&t, 0, sizeof t);
    fur_result r = check_texture(name, "GROM", a->bytes + gr->offset, gr->size, FUR_TEXTURE_RG8, 0, &t, err);
    if (r != FUR_OK)
        return r;
    /* 2.3: a groom the same everywhere may be one texel */
    const int full = t.width == v->hair.width && t.height == v->hair.height;
    if (!(full || (t.width == 1 && t.height == 1)) || t.levels != 1)
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk GROM: %ux%u with %u levels, expected HAIR's level-0 size %ux%u (or 1x1) "
                             "and 1 level",
                             name, t.width, t.height, t.levels, v->hair.width, v->hair.height);
    if (gs->size != sizeof(fur_shape))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: %llu bytes, expected %zu", name,
                             (unsigned long long)gs->size, sizeof(fur_shape));
    const fur_shape *s = (const fur_shape *)(const void *)(a->bytes + gs->offset);
    const float L = v->params->hair_length;
    const struct { const char *field; float x, lo, hi; } f[] = {
        {"clump_size", s->clump_size, 0.0f, INFINITY}, {"clump", s->clump, 0.0f, 1.0f},
        {"curl", s->curl, 0.0f, 16.0f}, {"curl_radius", s->curl_radius, 0.0f, L},
        {"undercoat_density", s->undercoat_density, 0.0f, INFINITY},
        {"undercoat_length", s->undercoat_length, 0.0f, 1.0f},
        {"uv_per_world", s->uv_per_world, 0.0f, INFINITY},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        if (!isfinite(f[i].x) || f[i].x < f[i].lo || f[i].x > f[i].hi)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: %s %g is not finite in %g..%g", name,
                                 f[i].field, (double)f[i].x, (double)f[i].lo, (double)f[i].hi);
    if (!(s->uv_per_world > 0.0f))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: uv_per_world %g is not > 0", name,
                             (double)s->uv_per_world);
    if ((s->undercoat_density > 0.0f) != (s->undercoat_length > 0.0f))
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk GSHP: undercoat_density %g and undercoat_length %g: both 0 or both > 0",
                             name, (double)s->undercoat_density, (double)s->undercoat_length);
    if (s->flags)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: unknown flags 0x%x", name, s->flags);
    for (size_t i = 0; i < sizeof s->reserved; i++)
        if (s->reserved[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: reserved byte %zu is not zero", name,
                                 32 + i);
    v->groom = t;
    v->shape = s;
    return FUR_OK;
}

/* PARM's own fields (FORMAT.md "PARM"): counts, hair parameters, bounds, flags, reserved. */
static fur_result check_params(const char *name, const fur_params *p, fur_error *err)
{
    const uint64_t V = p->vertex_count, T = p->triangle_count, W = p->welded_count,
                   E = p->edge_count, F = p->fin_count;
    if (V < 3 || T < 1 || W < 1 || W > V || F > E || p->fin_segments < 1 ||
        p->fin_segments > FUR_MAX_FIN_SEGMENTS)
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk PARM: inconsistent counts (vertices %llu, triangles %llu, welded %llu, "
                             "edges %llu, fins %llu, fin segments %u)",
                             name, (unsigned long long)V, (unsigned long long)T, (unsigned long long)W,
                             (unsigned long long)E, (unsigned long long)F, p->fin_segments);
    /* FORMAT.md "PARM": hair_length, hair_radius and density positive, length_variation and
     * taper in 0..1, every one finite. */
    static const struct { size_t at; const char *field; int fraction; } hair[] = {
        {offsetof(fur_params, hair_length), "hair_length", 0},
        {offsetof(fur_params, hair_radius), "hair_radius", 0},
        {offsetof(fur_params, density), "density", 0},
        {offsetof(fur_params, length_variation), "length_variation", 1},
        {offsetof(fur_params, taper), "taper", 1},
    };
    for (size_t i = 0; i < sizeof hair / sizeof hair[0]; i++) {
        float x;
        memcpy(&x, (const uint8_t *)p + hair[i].at, sizeof x);
        if (hair[i].fraction ? !(x >= 0.0f && x <= 1.0f) : !(x > 0.0f && isfinite(x)))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: %s %g is not %s", name, hair[i].field,
                                 (double)x, hair[i].fraction ? "in 0..1" : "positive and finite");
    }
    for (int i = 0; i < 3; i++)
        if (!isfinite(p->bounds_min[i]) || !isfinite(p->bounds_max[i]) || p->bounds_min[i] > p->bounds_max[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: bounds are not finite or inverted", name);
    if (p->flags & ~(uint32_t)FUR_PARAMS_NONMANIFOLD_FINS)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: unknown flags 0x%x", name, p->flags);
    for (size_t i = 0; i < sizeof p->reserved; i++)
        if (p->reserved[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: reserved byte %zu is not zero", name,
                                 76 + i);
    return FUR_OK;
}

/* VPOS, VNRM, VTAN and VUVF against FORMAT.md, and PARM's bounds against VPOS: the
 * positions' exact min and max (the bake takes them from the same f32 values). A chunk
 * the checksum pass scanned and found right (*_ok) is not walked again. */
static fur_result check_vertices(const char *name, const fur_view *v, uint64_t V, const chunk_check *pos_check,
                                 int pos_ok, int nrm_ok, int tan_ok, int uvf_ok, fur_error *err)
{
    const struct { uint32_t type; const float *d; int ok; } chunk[] = {
        {FUR_CHUNK_VPOS, v->positions, pos_ok}, {FUR_CHUNK_VNRM, v->normals, nrm_ok},
        {FUR_CHUNK_VTAN, v->tangents, tan_ok},  {FUR_CHUNK_VUVF, v->fur_uv, uvf_ok},
    };
    char tag[5];
    for (size_t i = 0; i < sizeof chunk / sizeof chunk[0]; i++) {
        uint64_t at = 0;
        const char *why = chunk[i].ok ? NULL : fur_vertex_fault(chunk[i].type, chunk[i].d, V, &at);
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: vertex %llu: %s", name,
                                 fur_fourcc_str(chunk[i].type, tag), (unsigned long long)at, why);
    }
    float lo[3], hi[3];
    if (pos_ok) {
        memcpy(lo, pos_check->lo, sizeof lo);
        memcpy(hi, pos_check->hi, sizeof hi);
    } else {
        for (int k = 0; k < 3; k++) {
            lo[k] = INFINITY;
            hi[k] = -INFINITY;
        }
        fur_vpos_block(v->positions, V, lo, hi);
    }
    const float *bmin = v->params->bounds_min, *bmax = v->params->bounds_max;
    for (int k = 0; k < 3; k++)
        if (bmin[k] != lo[k] || bmax[k] != hi[k])
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk PARM: bounds (%g %g %g) .. (%g %g %g) are not VPOS's min and max "
                                 "(%g %g %g) .. (%g %g %g)",
                                 name, (double)bmin[0], (double)bmin[1], (double)bmin[2], (double)bmax[0],
                                 (double)bmax[1], (double)bmax[2], (double)lo[0], (double)lo[1], (double)lo[2],
                                 (double)hi[0], (double)hi[1], (double)hi[2]);
    return FUR_OK;
}

/* 2.3: compact VNRM and VTAN (FORMAT.md "Compact vertex chunks") unpacked into arrays the asset
 * owns, which the view then points at; the checks below see the f32 layouts. */
static fur_result unpack_vertices(fur_asset *a, const char *name, uint64_t V, int nrm, int tan, fur_error *err)
{
    fur_view *v = &a->view;
    if (nrm) {
        a->normals = malloc(12 * (V ? V : 1));
        if (!a->normals)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk VNRM: out of memory", name);
        fur_vnrm_unpack((const int16_t *)(const void *)v->normals, V, a->normals);
        v->normals = a->normals;
    }
    if (tan) {
        a->tangents = malloc(16 * (V ? V : 1));
        if (!a->tangents)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk VTAN: out of memory", name);
        uint64_t at = 0;
        const char *why = fur_vtan_unpack((const int16_t *)(const void *)v->tangents, V, a->tangents, &at);
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VTAN: vertex %llu: %s", name,
                                 (unsigned long long)at, why);
        v->tangents = a->tangents;
    }
    return FUR_OK;
}

/* The layouts of the chunks of this version. */
static fur_result check_layouts(fur_asset *a, const char *name, const fur_chunk_info *by_known[],
                                const chunk_check *by_known_check[], fur_error *err)
{
    char tag[5];
    for (size_t k = 0; k < KNOWN_COUNT; k++)
        if (known[k].required && !by_known[k])
            return fur_set_error(err, FUR_ERR_MISSING, "%s: required chunk %s is missing", name,
                                 fur_fourcc_str(known[k].type, tag));
#define DATA(k) (a->bytes + by_known[k]->offset)
#define SIZE(k) (by_known[k]->size)
    /* PARM first: the others' sizes follow from its counts. */
    const int kp = known_index(FUR_CHUNK_PARM);
    if (SIZE(kp) != sizeof(fur_params))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: %llu bytes, expected %zu", name,
                             (unsigned long long)SIZE(kp), sizeof(fur_params));
    const fur_params *p = (const fur_params *)DATA(kp);
    const uint64_t V = p->vertex_count, T = p->triangle_count, W = p->welded_count,
                   E = p->edge_count, F = p->fin_count;
    fur_result pr = check_params(name, p, err);
    if (pr != FUR_OK)
        return pr;

    static const struct { uint32_t type; uint64_t per; char count; } sized[] = {
        {FUR_CHUNK_VPOS, 12, 'V'}, {FUR_CHUNK_VNRM, 12, 'V'}, {FUR_CHUNK_VTAN, 16, 'V'},
        {FUR_CHUNK_VUVF, 8, 'V'},  {FUR_CHUNK_VUVM, 8, 'V'},  {FUR_CHUNK_TIDX, 12, 'T'},
        {FUR_CHUNK_WELD, 4, 'V'},  {FUR_CHUNK_EDGE, 16, 'E'}, {FUR_CHUNK_FINS, 16, 'F'},
        {FUR_CHUNK_VJNT, 8, 'V'},  {FUR_CHUNK_VWGT, 16, 'V'},
    };
    for (size_t i = 0; i < sizeof sized / sizeof sized[0]; i++) {
        int k = known_index(sized[i].type);
        if (!by_known[k])
            continue;
        uint64_t n = sized[i].count == 'V' ? V : sized[i].count == 'T' ? T : sized[i].count == 'E' ? E : F;
        uint64_t want = n * sized[i].per; /* n < 2^32, per <= 16: no overflow */
        if (sized[i].type == FUR_CHUNK_FINS && SIZE(k) == 0 && F == E)
            continue; /* 2.3: every edge's fin, derived below */
        if ((sized[i].type == FUR_CHUNK_VNRM && SIZE(k) == 4 * V) || (sized[i].type == FUR_CHUNK_VTAN && SIZE(k) == 8 * V))
            continue; /* 2.3: compact, unpacked below */
        if (SIZE(k) != want)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %llu bytes, %llu %s need %llu", name,
                                 fur_fourcc_str(sized[i].type, tag), (unsigned long long)SIZE(k),
                                 (unsigned long long)n,
                                 sized[i].count == 'T' ? "triangles" : sized[i].count == 'E' ? "edges"
                                 : sized[i].count == 'F' ? "fins" : "vertices",
                                 (unsigned long long)want);
    }

    fur_view *v = &a->view;
    v->params = p;
    v->positions = (const float *)DATA(known_index(FUR_CHUNK_VPOS));
    v->normals = (const float *)DATA(known_index(FUR_CHUNK_VNRM));
    v->tangents = (const float *)DATA(known_index(FUR_CHUNK_VTAN));
    fur_result ur = unpack_vertices(a, name, V, SIZE(known_index(FUR_CHUNK_VNRM)) == 4 * V,
                                    SIZE(known_index(FUR_CHUNK_VTAN)) == 8 * V, err);
    if (ur != FUR_OK)
        return ur;
    v->fur_uv = (const float *)DATA(known_index(FUR_CHUNK_VUVF));
    int km = known_index(FUR_CHUNK_VUVM);
    v->mesh_uv = by_known[km] ? (const float *)DATA(km) : NULL;
    v->triangles = (const uint32_t *)DATA(known_index(FUR_CHUNK_TIDX));
    v->weld = (const uint32_t *)DATA(known_index(FUR_CHUNK_WELD));
    v->edges = (const fur_edge *)DATA(known_index(FUR_CHUNK_EDGE));
    v->fins = (const fur_fin *)DATA(known_index(FUR_CHUNK_FINS));

    /* Index ranges and vertex records: done in the checksum pass; the loops below run only
     * when that pass could not scan a chunk or found something, to name the element. */
#define SCANNED_OK(t) (by_known_check[known_index(t)] && by_known_check[known_index(t)]->scanned && \
                       by_known_check[known_index(t)]->scan_ok)
    fur_result vr = check_vertices(name, v, V, by_known_check[known_index(FUR_CHUNK_VPOS)],
                                   SCANNED_OK(FUR_CHUNK_VPOS), SCANNED_OK(FUR_CHUNK_VNRM),
                                   SCANNED_OK(FUR_CHUNK_VTAN), SCANNED_OK(FUR_CHUNK_VUVF), err);
    if (vr != FUR_OK)
        return vr;
    if (!SCANNED_OK(FUR_CHUNK_TIDX))
        for (uint64_t i = 0; i < 3 * T; i++)
            if (v->triangles[i] >= V)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk TIDX: triangle %llu: vertex %u of %llu",
                                     name, (unsigned long long)(i / 3), v->triangles[i], (unsigned long long)V);
    if (!SCANNED_OK(FUR_CHUNK_WELD))
        for (uint64_t i = 0; i < V; i++)
            if (v->weld[i] >= W)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk WELD: vertex %llu: welded vertex %u of %llu",
                                     name, (unsigned long long)i, v->weld[i], (unsigned long long)W);
    if (!SCANNED_OK(FUR_CHUNK_EDGE))
        for (uint64_t i = 0; i < E; i++) {
            const fur_edge *e = &v->edges[i];
            if (e->v0 >= e->v1 || e->v1 >= W || e->f0 >= T || (e->f1 >= T && e->f1 != FUR_NO_FACE))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk EDGE: edge %llu (%u-%u, faces %u %u) out of range",
                                     name, (unsigned long long)i, e->v0, e->v1, e->f0, e->f1);
        }
    if (F > 0 && SIZE(known_index(FUR_CHUNK_FINS)) == 0) {
        a->fins = malloc(sizeof *a->fins * F);
        if (!a->fins)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk FINS: out of memory deriving %llu fins", name,
                                 (unsigned long long)F);
        uint64_t at = 0;
        const char *why = fur_fins_derive(v->edges, E, v->triangles, v->weld, a->fins, &at);
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: empty, and edge %llu has no fin: %s", name,
                                 (unsigned long long)at, why);
        v->fins = a->fins;
    }
    if (!SCANNED_OK(FUR_CHUNK_FINS))
        for (uint64_t i = 0; i < F; i++) {
            const fur_fin *f = &v->fins[i];
            if (f->edge >= E || f->va >= V || f->vb >= V || (f->flags & ~3u))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: fin %llu (edge %u, vertices %u %u) out of range",
                                     name, (unsigned long long)i, f->edge, f->va, f->vb);
        }
#undef SCANNED_OK
    /* Edges sorted by (v0, v1), each once (FORMAT.md "EDGE"). */
    for (uint64_t i = 1; i < E; i++) {
        const fur_edge *a0 = &v->edges[i - 1], *a1 = &v->edges[i];
        if (a1->v0 < a0->v0 || (a1->v0 == a0->v0 && a1->v1 <= a0->v1))
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk EDGE: edge %llu (%u-%u) is not after edge %llu (%u-%u): edges must "
                                 "be sorted by (v0, v1), each once",
                                 name, (unsigned long long)i, a1->v0, a1->v1, (unsigned long long)(i - 1), a0->v0,
                                 a0->v1);
    }
    /* Each fin against the chunks its geometry comes from (FORMAT.md "FINS entries"): sorted by
     * edge with each edge at most once, its vertices the edge's ends (va at v0's) and corners of
     * face f0, its flags what EDGE and PARM say. Indices are in range by now. */
    const int nonmanifold_kept = (p->flags & FUR_PARAMS_NONMANIFOLD_FINS) != 0;
    for (uint64_t i = 0; i < F; i++) {
        const fur_fin *f = &v->fins[i];
        const fur_edge *e = &v->edges[f->edge];
        const uint32_t *t = &v->triangles[3 * (uint64_t)e->f0];
        const char *why = NULL;
        if (i > 0 && f->edge <= v->fins[i - 1].edge)
            why = "not after the previous fin's edge (fins are sorted by edge, each edge at most once)";
        else if (v->weld[f->va] != e->v0 || v->weld[f->vb] != e->v1)
            why = "va and vb do not weld to the edge's v0 and v1";
        else if ((t[0] != f->va && t[1] != f->va && t[2] != f->va) ||
                 (t[0] != f->vb && t[1] != f->vb && t[2] != f->vb))
            why = "va and vb are not both corners of the edge's face f0";
        else if ((f->flags & (FUR_FIN_BOUNDARY | FUR_FIN_NONMANIFOLD)) == (FUR_FIN_BOUNDARY | FUR_FIN_NONMANIFOLD))
            why = "flagged both boundary (one face) and non-manifold (more than two)";
        else if (((f->flags & FUR_FIN_BOUNDARY) != 0) != (e->f1 == FUR_NO_FACE))
            why = e->f1 == FUR_NO_FACE ? "the edge has one face but the fin is not flagged boundary"
                                       : "flagged boundary but the edge has two faces";
        else if ((f->flags & FUR_FIN_NONMANIFOLD) && !nonmanifold_kept)
            why = "flagged non-manifold but PARM says fins on non-manifold edges are not kept";
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: fin %llu (edge %u, vertices %u %u): %s", name,
                                 (unsigned long long)i, f->edge, f->va, f->vb, why);
    }
    int kh = known_index(FUR_CHUNK_HAIR), kb = known_index(FUR_CHUNK_BASE);
    fur_result r = check_texture(name, "HAIR", DATA(kh), SIZE(kh), FUR_TEXTURE_RG8, FUR_TEXTURE_RGTC2, &v->hair, err);
    if (r == FUR_OK)
        r = check_texture(name, "BASE", DATA(kb), SIZE(kb), FUR_TEXTURE_RGBA8, FUR_TEXTURE_BC1, &v->base, err);
    if (r != FUR_OK)
        return r;
    r = check_skin(a, name, by_known[known_index(FUR_CHUNK_VJNT)], by_known[known_index(FUR_CHUNK_VWGT)],
                   by_known[known_index(FUR_CHUNK_SKIN)], by_known[known_index(FUR_CHUNK_ANIM)], V, err);
    if (r != FUR_OK)
        return r;
    r = check_groom(a, name, by_known[known_index(FUR_CHUNK_GROM)], by_known[known_index(FUR_CHUNK_GSHP)], err);
    if (r != FUR_OK)
        return r;
    int kt = known_index(FUR_CHUNK_META);
    if (by_known[kt]) {
        if (!fur_meta_valid(DATA(kt), SIZE(kt)))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk META: not a UTF-8 JSON object", name);
        v->meta = (const char *)DATA(kt);
        v->meta_size = SIZE(kt);
    }
#undef DATA
#undef SIZE
    return FUR_OK;
}


static const uint8_t magic[8] = {0x89, 'F', 'U', 'R', '\r', '\n', 0x1a, '\n'};

/* Parses a's bytes. On failure the caller frees a. */
static fur_result parse(fur_asset *a, const char *name, fur_error *err)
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
    const fur_chunk_info *by_known[KNOWN_COUNT] = {0};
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
        int k = known_index(c->type);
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
        int rc = fill_range(a, gap, next - gap);
        if (rc != 0)
            return read_error(rc, name, NULL, err);
        for (uint64_t b = gap; b < next; b++)
            if (d[b])
                return fur_set_error(err, FUR_ERR_TABLE, "%s: padding byte at %llu is not zero", name,
                                     (unsigned long long)b);
        if (i < count)
            gap = a->chunks[i].offset + a->chunks[i].size;
    }
    /* PARM's counts, once its own bytes are proven, let the pass scan the index chunks. */
    scan_counts sc = {0};
    const fur_chunk_info *pc = by_known[known_index(FUR_CHUNK_PARM)];
    int prc = pc ? fill_range(a, pc->offset, pc->size) : 0;
    if (prc != 0)
        return read_error(prc, name, "chunk PARM", err);
    if (pc && pc->size == sizeof(fur_params) &&
        !CHECKSUM_BAD(fur_checksum(d + pc->offset, (size_t)pc->size), pc->checksum)) {
        const fur_params *p = (const fur_params *)(const void *)(d + pc->offset);
        sc = (scan_counts){p->vertex_count, p->triangle_count, p->welded_count, p->edge_count, 1};
    }
    chunk_check *checks = calloc(count ? count : 1, sizeof *checks);
    uint32_t *order = calloc(count ? count : 1, sizeof *order);
    if (!checks || !order) {
        free(checks);
        free(order);
        return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name);
    }
    check_all_chunks(a, file_size, a->chunks, count, &sc, checks, order);
    free(order);
    for (uint32_t i = 0; i < count; i++)
        if (checks[i].io_error) {
            char what[16];
            snprintf(what, sizeof what, "chunk %s", fur_fourcc_str(a->chunks[i].type, tag));
            int rc = checks[i].io_error;
            free(checks);
            return read_error(rc, name, what, err);
        }
    for (uint32_t i = 0; i < count; i++)
        if (!checks[i].checksum_ok) {
            free(checks);
            return fur_set_error(err, FUR_ERR_CHECKSUM, "%s: chunk %s: checksum mismatch (corrupted data)",
                                 name, fur_fourcc_str(a->chunks[i].type, tag));
        }
    const chunk_check *by_known_check[KNOWN_COUNT] = {0};
    for (size_t k = 0; k < KNOWN_COUNT; k++)
        if (by_known[k])
            by_known_check[k] = &checks[by_known[k] - a->chunks];
    fur_result r = check_layouts(a, name, by_known, by_known_check, err);
    free(checks);
    return r;
}

static fur_result finish(fur_asset *a, const char *name, fur_asset **out, fur_error *err)
{
    fur_result r = parse(a, name ? name : "(memory)", err);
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
    int rc = fill_range(a, 0, head < a->size ? head : a->size);
    if (rc != 0) {
        fur_result r = read_error(rc, path, NULL, err);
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

fur_result fur_open_fd_into(int fd, const char *path, uint64_t size, void *buffer, fur_asset **out,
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
    return read_checked(a, path, out, err);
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
