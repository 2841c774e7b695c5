/* seams.c — the hair map continued over the cuts of a fur UV layout (seams.h).
 *
 * Texel space: texel (x, y) covers [x, x + 1) x [y, y + 1) of uv * size, its centre at
 * (x + 0.5, y + 0.5). A point p near border edge AB of triangle t (third corner C) has edge
 * coordinates s = (p - A).e / |e|^2 along e = B - A and h = (p - A).n / |e|^2 across it, n
 * the perpendicular of e pointing away from C. The neighbour across the edge, unfolded about
 * it, puts the same surface point at A' + s e' + h n' in its own chart (e' = B' - A', n' its
 * perpendicular pointing towards the neighbour's third corner C'), whatever the two charts'
 * rotation, scale or mirroring. The value there is read at the nearest texel.
 */
#include "seams.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>

#include "geom.h"
#include "hair_internal.h"

/* The work goes tile by tile (TILE x TILE texels), each tile against the border sides whose
 * band box reaches it, in the edges' order, its gutter claims in the tile's own scratch, its
 * changes into a copy of its own texels: level 0 itself stays as the raster left it (what every
 * read wants) until the changed tiles are copied back. A tile's coverage is made (from the
 * triangles binned to it) when a side first reads it, by whichever thread, and published
 * once. The tiles are handed out to two threads: a tile writes only its own parts and reads
 * only level 0 and coverage, so the bytes do not depend on who ran it. A small bake's
 * borders reach a fraction of the map; nothing scans or clears the whole of it. */
#define TILE_LOG 5
#define TILE (1u << TILE_LOG)
#define TILE_TEXELS (TILE * TILE)
_Static_assert(TILE <= 64, "a tile row of coverage is one 64-bit word");

typedef struct seam_tile {
    _Atomic(uint64_t *) covered; /* TILE rows of bits: the centre lies in some triangle (NULL: not yet) */
    uint8_t *out;                /* TILE^2 RG8: the tile's level 0 with its changes (NULL: unchanged) */
} seam_tile;

/* One side of a border edge, in texel space: t's edge from A along e (n across it, away from
 * t's third corner), the neighbour's from A2 along e2 (n2 towards its third corner), and the
 * box of texels within the band. */
typedef struct seam_side {
    double A[2], e[2], n[2], A2[2], e2[2], n2[2], l2, len;
    int64_t x0, x1, y0, y1;
} seam_side;

/* One tile's gutter claims: best the distance to the nearest claiming edge (where src), src
 * 1 + the texel that claim reads, 0 none. */
typedef struct seam_claims {
    float best[TILE_TEXELS];
    uint32_t src[TILE_TEXELS];
} seam_claims;

typedef struct seam_ctx {
    const bake_mesh *m;
    const float *uv;
    const uint8_t *skip;
    uint32_t size, tiles_x; /* tiles_x: tiles per row (and column) */
    double band;
    uint8_t *tex;           /* level 0 as the raster left it, until the copy back */
    seam_tile *tiles;
    const uint32_t *bin_first, *bin_tri; /* the triangles whose covered texels may lie in a tile */
    const seam_side *sides;
    const uint32_t *side_first, *side_list; /* the sides whose box reaches a tile, in order */
    const uint32_t *work;   /* the tiles with sides */
    size_t work_count;
    atomic_size_t next;     /* the next of work to hand out */
} seam_ctx;

/* One thread's part: its scratch, carved from chunks of CHUNK bytes, and a tile's claims. */
typedef struct seam_worker {
    seam_ctx *c;
    uint8_t **chunks;
    size_t chunk_count, chunk_used;
    int nomem;
    seam_claims claims;
} seam_worker;

#define CHUNK ((size_t)1 << 20)

/* bytes (a multiple of 8, at most CHUNK) of zeroed scratch; NULL (and nomem) when out of memory. */
static void *take(seam_worker *w, size_t bytes)
{
    if (!w->chunk_count || w->chunk_used + bytes > CHUNK) {
        uint8_t **grown = bake_realloc(w->chunks, (w->chunk_count + 1) * sizeof *grown);
        uint8_t *fresh = grown ? bake_calloc(CHUNK, 1) : NULL;
        if (grown)
            w->chunks = grown;
        if (!fresh) {
            w->nomem = 1;
            return NULL;
        }
        w->chunks[w->chunk_count++] = fresh;
        w->chunk_used = 0;
    }
    void *p = w->chunks[w->chunk_count - 1] + w->chunk_used;
    w->chunk_used += bytes;
    return p;
}

static void tpt(const seam_ctx *c, uint32_t v, double p[2])
{
    p[0] = (double)c->uv[2 * (size_t)v] * c->size;
    p[1] = (double)c->uv[2 * (size_t)v + 1] * c->size;
}

static seam_tile *tile_at(const seam_ctx *c, size_t x, size_t y)
{
    return &c->tiles[(y >> TILE_LOG) * c->tiles_x + (x >> TILE_LOG)];
}

static size_t in_tile(size_t x, size_t y)
{
    return ((y & (TILE - 1)) << TILE_LOG) | (x & (TILE - 1));
}

/* Triangle t's texel-space corners and the range of texel centres its box holds; 0 where
 * it covers none (skipped, non-finite UVs, no UV area). */
static int tri_box(const seam_ctx *c, uint32_t t, double x[3], double y[3], double *sg, int64_t box[4])
{
    const uint32_t *ix = &c->m->indices[3 * (size_t)t];
    if ((c->skip && c->skip[t]) || !bake_corner_uvs_finite(c->uv, ix))
        return 0;
    const uint32_t size = c->size;
    for (int i = 0; i < 3; i++) {
        x[i] = (double)c->uv[2 * (size_t)ix[i]] * size;
        y[i] = (double)c->uv[2 * (size_t)ix[i] + 1] * size;
    }
    double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0 || !isfinite(area))
        return 0;
    *sg = area > 0 ? 1 : -1;
    double lx = fmin(x[0], fmin(x[1], x[2])), hx = fmax(x[0], fmax(x[1], x[2]));
    double ly = fmin(y[0], fmin(y[1], y[2])), hy = fmax(y[0], fmax(y[1], y[2]));
    box[0] = (int64_t)fmax(0, floor(lx - 0.5));
    box[1] = (int64_t)fmin(size - 1.0, ceil(hx - 0.5));
    box[2] = (int64_t)fmax(0, floor(ly - 0.5));
    box[3] = (int64_t)fmin(size - 1.0, ceil(hy - 0.5));
    return box[0] <= box[1] && box[2] <= box[3];
}

/* Each triangle into the tiles its box of texel centres overlaps (counted, then filled). */
static int bin_triangles(seam_ctx *c, uint32_t **first_out, uint32_t **tri_out)
{
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    uint32_t *first = bake_calloc(nt + 1, sizeof *first), *tri = NULL;
    if (!first)
        return 0;
    uint64_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t t = 0; t < c->m->triangle_count; t++) {
            double x[3], y[3], sg;
            int64_t b[4];
            if (!tri_box(c, t, x, y, &sg, b))
                continue;
            for (int64_t ty = b[2] >> TILE_LOG; ty <= b[3] >> TILE_LOG; ty++)
                for (int64_t tx = b[0] >> TILE_LOG; tx <= b[1] >> TILE_LOG; tx++) {
                    const size_t k = (size_t)ty * c->tiles_x + (size_t)tx;
                    if (pass == 0)
                        first[k + 1]++;
                    else
                        tri[first[k]++] = t;
                }
        }
        if (pass == 0) {
            for (size_t k = 0; k < nt; k++)
                total += first[k + 1];
            if (total > UINT32_MAX || !(tri = bake_malloc((size_t)(total ? total : 1) * sizeof *tri))) {
                bake_free(first);
                return 0;
            }
            for (size_t k = 0; k < nt; k++)
                first[k + 1] += first[k];
        } else { /* first[k] now the end of k's list: shift back to starts */
            for (size_t k = nt; k > 0; k--)
                first[k] = first[k - 1];
            first[0] = 0;
        }
    }
    *first_out = first;
    *tri_out = tri;
    return 1;
}

/* Tile k's coverage from the triangles binned to it: 0 when out of memory. */
static __attribute__((noinline)) const uint64_t *cover_tile(seam_worker *w, seam_tile *tl, size_t k)
{
    const seam_ctx *c = w->c;
    uint64_t *cov = take(w, TILE * sizeof *cov);
    if (!cov)
        return NULL;
    const int64_t tx0 = (int64_t)((k % c->tiles_x) << TILE_LOG), ty0 = (int64_t)((k / c->tiles_x) << TILE_LOG);
    for (uint32_t j = c->bin_first[k]; j < c->bin_first[k + 1]; j++) {
        double X[3], Y[3], sg;
        int64_t b[4];
        if (!tri_box(c, c->bin_tri[j], X, Y, &sg, b))
            continue;
        const int64_t x0 = b[0] > tx0 ? b[0] : tx0, x1 = b[1] < tx0 + TILE - 1 ? b[1] : tx0 + TILE - 1;
        const int64_t y0 = b[2] > ty0 ? b[2] : ty0, y1 = b[3] < ty0 + TILE - 1 ? b[3] : ty0 + TILE - 1;
        for (int64_t py = y0; py <= y1; py++)
            for (int64_t px = x0; px <= x1; px++) {
                double cx = px + 0.5, cy = py + 0.5;
                int in = 1;
                for (int i = 0; i < 3 && in; i++) {
                    int n = (i + 1) % 3;
                    double f = sg * ((X[n] - X[i]) * (cy - Y[i]) - (Y[n] - Y[i]) * (cx - X[i]));
                    in = f >= 0;
                }
                if (in)
                    cov[py - ty0] |= (uint64_t)1 << (px - tx0);
            }
    }
    uint64_t *none = NULL; /* the first made is kept (another thread's is the same) */
    if (!atomic_compare_exchange_strong_explicit(&tl->covered, &none, cov, memory_order_acq_rel,
                                                 memory_order_acquire))
        return none;
    return cov;
}

/* Texel (x, y) tested against tile k's triangles one by one: where its tile's coverage could
 * not be made (out of memory; the bake fails then). */
static __attribute__((noinline)) int covered_slow(const seam_ctx *c, size_t k, size_t x, size_t y)
{
    const double cx = (double)x + 0.5, cy = (double)y + 0.5;
    for (uint32_t j = c->bin_first[k]; j < c->bin_first[k + 1]; j++) {
        double X[3], Y[3], sg;
        int64_t b[4];
        if (!tri_box(c, c->bin_tri[j], X, Y, &sg, b) || (int64_t)x < b[0] || (int64_t)x > b[1] ||
            (int64_t)y < b[2] || (int64_t)y > b[3])
            continue;
        int in = 1;
        for (int i = 0; i < 3 && in; i++) {
            int n = (i + 1) % 3;
            double f = sg * ((X[n] - X[i]) * (cy - Y[i]) - (Y[n] - Y[i]) * (cx - X[i]));
            in = f >= 0;
        }
        if (in)
            return 1;
    }
    return 0;
}

/* Whether texel (x, y)'s centre lies in some triangle (a centre on an edge counts). */
static inline int covered_at(seam_worker *w, size_t x, size_t y)
{
    const seam_ctx *c = w->c;
    const size_t k = (y >> TILE_LOG) * c->tiles_x + (x >> TILE_LOG);
    seam_tile *tl = &c->tiles[k];
    const uint64_t *cov = atomic_load_explicit(&tl->covered, memory_order_acquire);
    if (!cov && !(cov = cover_tile(w, tl, k)))
        return covered_slow(c, k, x, y);
    return (int)(cov[y & (TILE - 1)] >> (x & (TILE - 1))) & 1;
}

/* Level 0 at (x, y) as the raster left it. */
static const uint8_t *orig_at(const seam_ctx *c, size_t x, size_t y)
{
    return c->tex + 2 * (y * c->size + x);
}

/* Tile (x, y)'s copy of its level-0 texels, before its first change: 0 when out of memory. */
static __attribute__((noinline)) int save_tile(seam_worker *wk, seam_tile *tl, size_t x, size_t y)
{
    const seam_ctx *c = wk->c;
    uint8_t *o = take(wk, 2 * TILE_TEXELS);
    if (!o)
        return 0;
    const size_t X0 = x & ~(size_t)(TILE - 1), Y0 = y & ~(size_t)(TILE - 1);
    const size_t w = c->size - X0 < TILE ? c->size - X0 : TILE, h = c->size - Y0 < TILE ? c->size - Y0 : TILE;
    for (size_t r = 0; r < h; r++)
        memcpy(o + 2 * (r << TILE_LOG), c->tex + 2 * ((Y0 + r) * c->size + X0), 2 * w);
    tl->out = o;
    return 1;
}

/* The tile's level 0 at (x, y) takes s where s is the taller hair (bake_hair_texel_key). */
static inline void merge_at(seam_worker *w, size_t x, size_t y, const uint8_t *s)
{
    seam_tile *tl = tile_at(w->c, x, y);
    const uint8_t *cur = tl->out ? tl->out + 2 * in_tile(x, y) : orig_at(w->c, x, y);
    if (bake_hair_texel_key(s) <= bake_hair_texel_key(cur))
        return;
    if (!tl->out && !save_tile(w, tl, x, y))
        return;
    uint8_t *dst = tl->out + 2 * in_tile(x, y);
    dst[0] = s[0];
    dst[1] = s[1];
}

/* Gutter texel (x, y) claimed at distance d by the texel q reads: the nearest claim wins, of
 * equal ones the earlier. */
static void claim(seam_claims *cl, size_t x, size_t y, double d, size_t q)
{
    const size_t i = in_tile(x, y);
    if (!cl->src[i] || d < cl->best[i]) { /* ties: the earlier edge */
        cl->best[i] = (float)d;
        cl->src[i] = (uint32_t)q + 1;
    }
}

/* One side of a border edge: t's edge a-b (third corner ct) against the neighbour's
 * a2-b2 (third corner c2), the same surface edge; 0 where it has no UV extent. */
static int side_make(const seam_ctx *c, uint32_t a, uint32_t b, uint32_t ct, uint32_t a2, uint32_t b2, uint32_t c2,
                     seam_side *sd)
{
    double A[2], B[2], C[2], A2[2], B2[2], C2[2];
    tpt(c, a, A);
    tpt(c, b, B);
    tpt(c, ct, C);
    tpt(c, a2, A2);
    tpt(c, b2, B2);
    tpt(c, c2, C2);
    const double e[2] = {B[0] - A[0], B[1] - A[1]}, e2[2] = {B2[0] - A2[0], B2[1] - A2[1]};
    const double l2 = e[0] * e[0] + e[1] * e[1];
    double n[2] = {-e[1], e[0]}, n2[2] = {-e2[1], e2[0]};
    const double ct_side = n[0] * (C[0] - A[0]) + n[1] * (C[1] - A[1]);
    const double c2_side = n2[0] * (C2[0] - A2[0]) + n2[1] * (C2[1] - A2[1]);
    if (!(l2 > 1e-12) || !isfinite(l2) || ct_side == 0 || c2_side == 0 || !isfinite(ct_side + c2_side))
        return 0; /* no UV extent: nothing to continue */
    if (ct_side > 0) {
        n[0] = -n[0];
        n[1] = -n[1];
    }
    if (c2_side < 0) {
        n2[0] = -n2[0];
        n2[1] = -n2[1];
    }
    const double S = c->size, w = c->band;
    *sd = (seam_side){{A[0], A[1]}, {e[0], e[1]}, {n[0], n[1]}, {A2[0], A2[1]}, {e2[0], e2[1]}, {n2[0], n2[1]},
                      l2, sqrt(l2), 0, 0, 0, 0};
    sd->x0 = (int64_t)fmax(0, floor(fmin(A[0], B[0]) - w));
    sd->x1 = (int64_t)fmin(S - 1, ceil(fmax(A[0], B[0]) + w));
    sd->y0 = (int64_t)fmax(0, floor(fmin(A[1], B[1]) - w));
    sd->y1 = (int64_t)fmin(S - 1, ceil(fmax(A[1], B[1]) + w));
    return sd->x0 <= sd->x1 && sd->y0 <= sd->y1;
}

/* The x interval [*lo, *hi] where the row y = cy meets the capsule of radius r around the segment
 * from A along e (l2 = |e|^2, len = |e|): the hull of the row's intervals in the disks at both
 * ends and in the band along it (the capsule is convex). 0 where the row misses it. */
static int capsule_row(const double A[2], const double e[2], double l2, double len, double r, double cy, double *lo,
                       double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int end = 0; end < 2; end++) { /* the disks */
        const double ox = A[0] + end * e[0], dy = cy - (A[1] + end * e[1]);
        if (fabs(dy) <= r) {
            const double hw = sqrt(r * r - dy * dy);
            a = fmin(a, ox - hw);
            b = fmax(b, ox + hw);
        }
    }
    /* the band: 0 <= ((x - Ax) ex + dy ey) / l2 <= 1 and |(x - Ax) ey - dy ex| / len <= r */
    const double dy = cy - A[1];
    double sa = -INFINITY, sb = INFINITY, pa = -INFINITY, pb = INFINITY;
    if (e[0] != 0) {
        const double u = A[0] - dy * e[1] / e[0], v = A[0] + (l2 - dy * e[1]) / e[0];
        sa = fmin(u, v);
        sb = fmax(u, v);
    } else if (!(dy * e[1] >= 0 && dy * e[1] <= l2))
        sa = INFINITY;
    if (e[1] != 0) {
        const double u = A[0] + (dy * e[0] - r * len) / e[1], v = A[0] + (dy * e[0] + r * len) / e[1];
        pa = fmin(u, v);
        pb = fmax(u, v);
    } else if (!(fabs(dy * e[0]) <= r * len))
        pa = INFINITY;
    const double ba = fmax(sa, pa), bb = fmin(sb, pb);
    if (ba <= bb) {
        a = fmin(a, ba);
        b = fmax(b, bb);
    }
    *lo = a;
    *hi = b;
    return a <= b && isfinite(a) && isfinite(b);
}

/* Side sd over texels [x0, x1] x [y0, y1] (inside one tile): a gutter texel on its far side
 * within the band is claimed, a covered one on its near side takes the neighbour's gutter. */
static void side_run(seam_worker *wk, const seam_side *sd, int64_t x0, int64_t x1, int64_t y0, int64_t y1)
{
    const seam_ctx *c = wk->c;
    seam_claims *cl = &wk->claims;
    const double S = c->size, w = c->band, w2 = w * w * (1 + 1e-9), w2in = w * w * (1 - 1e-9), l2 = sd->l2,
                 len = sd->len;
    const double *A = sd->A, *e = sd->e, *n = sd->n, *A2 = sd->A2, *e2 = sd->e2, *n2 = sd->n2;
    /* a row's texels past the band are skipped: its capsule interval, a texel wider each side
     * (the test below decides the rest) */
    const double reach = w * (1 + 1e-6) + 1e-6;
    for (int64_t py = y0; py <= y1; py++) {
        double lo, hi;
        if (!capsule_row(A, e, l2, len, reach, py + 0.5, &lo, &hi))
            continue;
        const double fx0 = fmax(floor(lo) - 1, (double)x0), fx1 = fmin(ceil(hi) + 1, (double)x1);
        if (!(fx0 <= fx1))
            continue;
        const int64_t rx0 = (int64_t)fx0, rx1 = (int64_t)fx1;
        for (int64_t px = rx0; px <= rx1; px++) {
            const double dx = px + 0.5 - A[0], dy = py + 0.5 - A[1];
            const double s = (dx * e[0] + dy * e[1]) / l2, h = (dx * n[0] + dy * n[1]) / l2;
            const double sc = s < 0 ? 0 : s > 1 ? 1 : s;
            const double ex = dx - sc * e[0], ey = dy - sc * e[1], d2 = ex * ex + ey * ey;
            if (d2 > w2) /* surely past the band (w2 a little over w^2): hypot's d would be too */
                continue;
            /* d = hypot(ex, ey) is surely within the band where d2 is a little under w^2 */
            const double d = d2 < w2in ? -1 : hypot(ex, ey);
            if (!(d <= w))
                continue;
            const double qx = A2[0] + s * e2[0] + h * n2[0], qy = A2[1] + s * e2[1] + h * n2[1];
            if (!(qx >= 0 && qx < S && qy >= 0 && qy < S))
                continue;
            const size_t ix = (size_t)px, iy = (size_t)py, jx = (size_t)qx, jy = (size_t)qy;
            const int cov = covered_at(wk, ix, iy);
            if (!cov && h >= 0)
                claim(cl, ix, iy, d < 0 ? hypot(ex, ey) : d, jy * c->size + jx);
            else if (cov && h < 0 && -h * len <= w && !covered_at(wk, jx, jy))
                merge_at(wk, ix, iy, orig_at(c, jx, jy)); /* the neighbour's hairs over the cut */
        }
    }
}

/* Each side into the tiles its box overlaps, in order (counted, then filled). */
static int bin_sides(const seam_ctx *c, const seam_side *sides, uint32_t count, uint32_t **first_out,
                     uint32_t **list_out)
{
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    uint32_t *first = bake_calloc(nt + 1, sizeof *first), *list = NULL;
    if (!first)
        return 0;
    uint64_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t j = 0; j < count; j++) {
            const seam_side *sd = &sides[j];
            for (int64_t ty = sd->y0 >> TILE_LOG; ty <= sd->y1 >> TILE_LOG; ty++)
                for (int64_t tx = sd->x0 >> TILE_LOG; tx <= sd->x1 >> TILE_LOG; tx++) {
                    const size_t k = (size_t)ty * c->tiles_x + (size_t)tx;
                    if (pass == 0)
                        first[k + 1]++;
                    else
                        list[first[k]++] = j;
                }
        }
        if (pass == 0) {
            for (size_t k = 0; k < nt; k++)
                total += first[k + 1];
            if (total > UINT32_MAX || !(list = bake_malloc((size_t)(total ? total : 1) * sizeof *list))) {
                bake_free(first);
                return 0;
            }
            for (size_t k = 0; k < nt; k++)
                first[k + 1] += first[k];
        } else { /* first[k] now the end of k's list: shift back to starts */
            for (size_t k = nt; k > 0; k--)
                first[k] = first[k - 1];
            first[0] = 0;
        }
    }
    *first_out = first;
    *list_out = list;
    return 1;
}

/* Tile k against its sides, then its gutter claims applied (each reads level 0 as the raster
 * left it). */
static void run_tile(seam_worker *w, size_t k)
{
    const seam_ctx *c = w->c;
    const seam_side *sides = c->sides;
    const uint32_t *first = c->side_first, *list = c->side_list;
    seam_claims *cl = &w->claims;
    const int64_t X0 = (int64_t)((k % c->tiles_x) << TILE_LOG), Y0 = (int64_t)((k / c->tiles_x) << TILE_LOG);
    int claims = 0;
    for (uint32_t j = first[k]; j < first[k + 1]; j++) {
        const seam_side *sd = &sides[list[j]];
        const int64_t x0 = sd->x0 > X0 ? sd->x0 : X0, x1 = sd->x1 < X0 + TILE - 1 ? sd->x1 : X0 + TILE - 1;
        const int64_t y0 = sd->y0 > Y0 ? sd->y0 : Y0, y1 = sd->y1 < Y0 + TILE - 1 ? sd->y1 : Y0 + TILE - 1;
        if (!claims) {
            memset(cl->src, 0, sizeof cl->src);
            claims = 1;
        }
        side_run(w, sd, x0, x1, y0, y1);
    }
    if (!claims)
        return;
    for (size_t i = 0; i < TILE_TEXELS; i++)
        if (cl->src[i]) {
            const size_t q = cl->src[i] - 1;
            merge_at(w, (size_t)X0 + (i & (TILE - 1)), (size_t)Y0 + (i >> TILE_LOG),
                     orig_at(c, q % c->size, q / c->size));
        }
}

/* The texels that changed, counted (before the copy back). */
static void count_changes(seam_worker *w, uint64_t *ng, uint64_t *ni)
{
    const seam_ctx *c = w->c;
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    for (size_t k = 0; k < nt; k++) {
        const seam_tile *tl = &c->tiles[k];
        if (!tl->out)
            continue;
        const size_t X0 = (k % c->tiles_x) << TILE_LOG, Y0 = (k / c->tiles_x) << TILE_LOG;
        for (size_t y = Y0; y < Y0 + TILE && y < c->size; y++)
            for (size_t x = X0; x < X0 + TILE && x < c->size; x++) {
                const uint8_t *t = tl->out + 2 * in_tile(x, y), *o = c->tex + 2 * (y * c->size + x);
                if (t[0] != o[0] || t[1] != o[1]) {
                    if (covered_at(w, x, y))
                        (*ni)++;
                    else
                        (*ng)++;
                }
            }
    }
}

/* The coarser levels again over the changed tiles only (their parents, level by level). */
/* The changed tiles into level 0. */
static void copy_back(const seam_ctx *c)
{
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    for (size_t k = 0; k < nt; k++) {
        const seam_tile *tl = &c->tiles[k];
        if (!tl->out)
            continue;
        const size_t X0 = (k % c->tiles_x) << TILE_LOG, Y0 = (k / c->tiles_x) << TILE_LOG;
        const size_t w = c->size - X0 < TILE ? c->size - X0 : TILE, h = c->size - Y0 < TILE ? c->size - Y0 : TILE;
        for (size_t r = 0; r < h; r++)
            memcpy(c->tex + 2 * ((Y0 + r) * c->size + X0), tl->out + 2 * (r << TILE_LOG), 2 * w);
    }
}

static void remip(const seam_ctx *c, uint8_t *const level[], uint32_t levels)
{
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    for (uint32_t l = 1; l < levels; l++)
        for (size_t k = 0; k < nt; k++) {
            if (!c->tiles[k].out)
                continue;
            const uint32_t X0 = (uint32_t)((k % c->tiles_x) << TILE_LOG), Y0 = (uint32_t)((k / c->tiles_x) << TILE_LOG);
            const uint32_t X1 = X0 + TILE < c->size ? X0 + TILE : c->size;
            const uint32_t Y1 = Y0 + TILE < c->size ? Y0 + TILE : c->size;
            bake_hair_mip_down_rect(level[l - 1], c->size >> (l - 1), level[l], X0 >> l, ((X1 - 1) >> l) + 1, Y0 >> l,
                                    ((Y1 - 1) >> l) + 1);
        }
}

static void free_worker(seam_worker *w)
{
    for (size_t k = 0; k < w->chunk_count; k++)
        bake_free(w->chunks[k]);
    bake_free(w->chunks);
}

/* The current pass's tiles, one at a time, until none is left. */
static void *work_pass(void *arg)
{
    seam_worker *w = arg;
    seam_ctx *c = w->c;
    for (;;) {
        const size_t j = atomic_fetch_add(&c->next, 1);
        if (j >= c->work_count)
            return NULL;
        run_tile(w, c->work[j]);
    }
}

/* The tiles work[0..count): on this thread and, when there are enough of them, one more. */
static void run_pass(seam_ctx *c, seam_worker w[2], const uint32_t *work, size_t count)
{
    c->work = work;
    c->work_count = count;
    atomic_store(&c->next, 0);
    pthread_t t;
    const int two = count >= 16 && pthread_create(&t, NULL, work_pass, &w[1]) == 0;
    work_pass(&w[0]);
    if (two)
        pthread_join(t, NULL);
}

/* The corners of half-edge h = 3t + k: from k, to k + 1, and the third. */
static void he_corners(const bake_mesh *m, uint32_t h, uint32_t *from, uint32_t *to, uint32_t *third)
{
    const uint32_t *ix = &m->indices[3 * (size_t)(h / 3)];
    *from = ix[h % 3];
    *to = ix[(h + 1) % 3];
    *third = ix[(h + 2) % 3];
}

static int same_uv(const float *uv, uint32_t a, uint32_t b)
{
    return uv[2 * (size_t)a] == uv[2 * (size_t)b] && uv[2 * (size_t)a + 1] == uv[2 * (size_t)b + 1];
}

bake_result bake_seams_hair(const bake_mesh *m, const float *uv, const bake_weld *weld, const bake_edges *edges,
                            const uint8_t *skip, uint8_t *const level[], uint32_t levels, uint32_t size,
                            double band, uint64_t *gutter_texels, uint64_t *inner_texels, bake_error *err)
{
    if (gutter_texels)
        *gutter_texels = 0;
    if (inner_texels)
        *inner_texels = 0;
    if (!uv || size == 0 || !(band > 0) || edges->triangle_count != m->triangle_count)
        return BAKE_OK;
    seam_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.uv = uv;
    c.skip = skip;
    c.size = size;
    c.tiles_x = (size + TILE - 1) / TILE;
    c.band = band;
    c.tex = level[0];
    const size_t nt = (size_t)c.tiles_x * c.tiles_x;
    uint32_t *bin_first = NULL, *bin_tri = NULL, *side_first = NULL, *side_list = NULL, nsides = 0, cap = 0;
    uint32_t *work = NULL;
    size_t nwork = 0;
    seam_side *sides = NULL;
    seam_worker *w = bake_calloc(2, sizeof *w);
    c.tiles = bake_calloc(nt, sizeof *c.tiles);
    int ok = c.tiles && w && bin_triangles(&c, &bin_first, &bin_tri);
    c.bin_first = bin_first;
    c.bin_tri = bin_tri;
    for (uint32_t e = 0; ok && e < edges->edge_count; e++) {
        if (bake_edge_faces(edges, e) != 2)
            continue; /* a border of the surface, or a non-manifold edge: no one neighbour */
        const uint32_t ha = edges->he[edges->first[e]], hb = edges->he[edges->first[e] + 1];
        if (skip && (skip[ha / 3] || skip[hb / 3]))
            continue;
        uint32_t a0, a1, ac, b0, b1, bc;
        he_corners(m, ha, &a0, &a1, &ac);
        he_corners(m, hb, &b0, &b1, &bc);
        if (weld->remap[b0] != weld->remap[a0]) { /* the usual, opposite direction */
            uint32_t tmp = b0;
            b0 = b1;
            b1 = tmp;
        }
        if (weld->remap[b0] != weld->remap[a0] || weld->remap[b1] != weld->remap[a1])
            continue;
        if (!bake_corner_uvs_finite(uv, &m->indices[3 * (size_t)(ha / 3)]) ||
            !bake_corner_uvs_finite(uv, &m->indices[3 * (size_t)(hb / 3)]))
            continue;
        if (same_uv(uv, a0, b0) && same_uv(uv, a1, b1))
            continue; /* inside a chart */
        if (nsides + 2 > cap) {
            cap = cap ? 2 * cap : 256;
            seam_side *grown = cap < UINT32_MAX / 2 ? bake_realloc(sides, (size_t)cap * sizeof *sides) : NULL;
            if (!grown) {
                ok = 0;
                break;
            }
            sides = grown;
        }
        nsides += (uint32_t)side_make(&c, a0, a1, ac, b0, b1, bc, &sides[nsides]);
        nsides += (uint32_t)side_make(&c, b0, b1, bc, a0, a1, ac, &sides[nsides]);
    }
    ok = ok && bin_sides(&c, sides, nsides, &side_first, &side_list) && (work = bake_malloc(nt * sizeof *work));
    c.sides = sides;
    c.side_first = side_first;
    c.side_list = side_list;
    if (ok) {
        w[0].c = w[1].c = &c;
        for (size_t k = 0; k < nt; k++)
            if (side_first[k + 1] > side_first[k])
                work[nwork++] = (uint32_t)k;
        run_pass(&c, w, work, nwork);
    }
    const int nomem = !ok || w[0].nomem || w[1].nomem;
    uint64_t ng = 0, ni = 0;
    if (!nomem && (gutter_texels || inner_texels))
        count_changes(&w[0], &ng, &ni);
    if (!nomem) {
        copy_back(&c);
        remip(&c, level, levels);
    }
    if (w) {
        free_worker(&w[0]);
        free_worker(&w[1]);
    }
    bake_free(w);
    bake_free(c.tiles);
    bake_free(bin_first);
    bake_free(bin_tri);
    bake_free(side_first);
    bake_free(side_list);
    bake_free(sides);
    bake_free(work);
    if (nomem)
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: hair map seams: out of memory for %ux%u",
                              m->source ? m->source : "mesh", size, size);
    if (gutter_texels)
        *gutter_texels = ng;
    if (inner_texels)
        *inner_texels = ni;
    return BAKE_OK;
}

/* --- The groom and the base colour over the cuts (bake_seams_groom, bake_seams_color) ---------- */

/* Border edge e as two sides: corners (from, to, third) of each face, the second face's from and to
 * on the first's welded vertices; 0 when e is no cut of the layout (seams.h). */
static int cut_of(const bake_mesh *m, const bake_seam_cuts *cu, uint32_t e, uint32_t *ha_out, uint32_t *hb_out,
                  uint32_t a[3], uint32_t b[3])
{
    const bake_edges *edges = cu->edges;
    if (bake_edge_faces(edges, e) != 2)
        return 0;
    const uint32_t ha = edges->he[edges->first[e]], hb = edges->he[edges->first[e] + 1];
    if (cu->skip && (cu->skip[ha / 3] || cu->skip[hb / 3]))
        return 0;
    he_corners(m, ha, &a[0], &a[1], &a[2]);
    he_corners(m, hb, &b[0], &b[1], &b[2]);
    const uint32_t *remap = cu->weld->remap;
    if (remap[b[0]] != remap[a[0]]) {
        uint32_t tmp = b[0];
        b[0] = b[1];
        b[1] = tmp;
    }
    if (remap[b[0]] != remap[a[0]] || remap[b[1]] != remap[a[1]])
        return 0;
    if (!bake_corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)(ha / 3)]) ||
        !bake_corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)(hb / 3)]))
        return 0;
    if (same_uv(cu->uv, a[0], b[0]) && same_uv(cu->uv, a[1], b[1]))
        return 0;
    *ha_out = ha;
    *hb_out = hb;
    return 1;
}

/* One side's unfolding (the header's s, h): its edge A + s e, across it h n, the neighbour's point
 * A2 + s e2 + h n2. 0 when either side has no UV extent. */
typedef struct unfold {
    double A[2], e[2], n[2], A2[2], e2[2], n2[2], l2;
} unfold;

static int unfold_make(const seam_ctx *c, const uint32_t a[3], const uint32_t b[3], unfold *u)
{
    double B[2], C[2], B2[2], C2[2];
    tpt(c, a[0], u->A);
    tpt(c, a[1], B);
    tpt(c, a[2], C);
    tpt(c, b[0], u->A2);
    tpt(c, b[1], B2);
    tpt(c, b[2], C2);
    for (int k = 0; k < 2; k++) {
        u->e[k] = B[k] - u->A[k];
        u->e2[k] = B2[k] - u->A2[k];
    }
    u->l2 = u->e[0] * u->e[0] + u->e[1] * u->e[1];
    u->n[0] = -u->e[1], u->n[1] = u->e[0], u->n2[0] = -u->e2[1], u->n2[1] = u->e2[0];
    const double ct_side = u->n[0] * (C[0] - u->A[0]) + u->n[1] * (C[1] - u->A[1]);
    const double c2_side = u->n2[0] * (C2[0] - u->A2[0]) + u->n2[1] * (C2[1] - u->A2[1]);
    if (!(u->l2 > 1e-12) || !isfinite(u->l2) || ct_side == 0 || c2_side == 0 || !isfinite(ct_side + c2_side))
        return 0;
    if (ct_side > 0)
        u->n[0] = -u->n[0], u->n[1] = -u->n[1];
    if (c2_side < 0)
        u->n2[0] = -u->n2[0], u->n2[1] = -u->n2[1];
    return 1;
}

/* Texel centre (px, py) against side u: its s (unclamped), h, squared distance to the edge segment. */
static void unfold_at(const unfold *u, double px, double py, double *s, double *h, double *d2)
{
    const double dx = px - u->A[0], dy = py - u->A[1];
    *s = (dx * u->e[0] + dy * u->e[1]) / u->l2;
    *h = (dx * u->n[0] + dy * u->n[1]) / u->l2;
    const double sc = *s < 0 ? 0 : *s > 1 ? 1 : *s, ex = dx - sc * u->e[0], ey = dy - sc * u->e[1];
    *d2 = ex * ex + ey * ey;
}

/* Texel-space point p in triangle t's UVs: its weights w; 0 where t has no UV area. */
static int weights_in(const seam_ctx *c, const bake_mesh *m, uint32_t t, const double p[2], double w[3])
{
    double P[3][2];
    for (int i = 0; i < 3; i++)
        tpt(c, m->indices[3 * (size_t)t + i], P[i]);
    const double area = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (P[1][1] - P[0][1]);
    if (area == 0 || !isfinite(area))
        return 0;
    w[1] = ((p[0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (p[1] - P[0][1])) / area;
    w[2] = ((P[1][0] - P[0][0]) * (p[1] - P[0][1]) - (p[0] - P[0][0]) * (P[1][1] - P[0][1])) / area;
    w[0] = 1 - w[1] - w[2];
    return 1;
}

/* The triangle of t's chart that holds texel-space point p (its weights in w), walking from t
 * across the edges inside the chart (both faces with the same UVs on the edge) towards p, at
 * most SEAM_WALK steps; UINT32_MAX where the walk would cross a cut or the surface's border. */
#define SEAM_WALK 32
static uint32_t walk_to(const bake_mesh *m, const bake_seam_cuts *cu, const seam_ctx *c, uint32_t t,
                        const double p[2], double w[3])
{
    const bake_edges *edges = cu->edges;
    uint32_t prev = UINT32_MAX;
    for (int step = 0; step < SEAM_WALK; step++) {
        if (!weights_in(c, m, t, p, w))
            return UINT32_MAX;
        int k = 0;
        for (int i = 1; i < 3; i++)
            k = w[i] < w[k] ? i : k;
        if (w[k] >= -1e-9)
            return t;
        /* out across the edge facing corner k: half-edge from corner k + 1 to k + 2 */
        const uint32_t h = 3 * t + (uint32_t)(k + 1) % 3, e = edges->he_edge[h];
        if (e == BAKE_NO_EDGE || bake_edge_faces(edges, e) != 2)
            return UINT32_MAX;
        const uint32_t h2 = edges->he[edges->first[e]] == h ? edges->he[edges->first[e] + 1] : edges->he[edges->first[e]];
        const uint32_t t2 = h2 / 3;
        if ((cu->skip && cu->skip[t2]) || !bake_corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)t2]))
            return UINT32_MAX;
        uint32_t f, to, third, f2, to2, third2;
        he_corners(m, h, &f, &to, &third);
        he_corners(m, h2, &f2, &to2, &third2);
        if (cu->weld->remap[f2] != cu->weld->remap[f]) {
            uint32_t tmp = f2;
            f2 = to2;
            to2 = tmp;
        }
        if (!same_uv(cu->uv, f, f2) || !same_uv(cu->uv, to, to2))
            return UINT32_MAX; /* a cut: another chart */
        if (t2 == prev)
            return UINT32_MAX; /* back where it came from: p is on neither (rounding at an edge) */
        prev = t;
        t = t2;
    }
    return UINT32_MAX;
}

/* The claims of the gutter texels (not drawn) on the far side of a cut, within band
 * texels of it and at most a texel past its ends: who[i] = tag, the cut side's 1 + index (edges
 * in order, the first face's side first), the nearest edge (then the lower tag) deciding,
 * whether or not its read succeeds (claim_get): a texel nearer another chart's border is that
 * chart's. */
static void claim_side(const seam_ctx *c, const unfold *u, uint32_t tag, float *best, uint32_t *who)
{
    const double S = c->size, w = c->band, w2 = w * w;
    const double ax = u->A[0], ay = u->A[1], bx = ax + u->e[0], by = ay + u->e[1];
    int64_t x0 = (int64_t)fmax(0, floor(fmin(ax, bx) - w)), x1 = (int64_t)fmin(S - 1, ceil(fmax(ax, bx) + w));
    int64_t y0 = (int64_t)fmax(0, floor(fmin(ay, by) - w)), y1 = (int64_t)fmin(S - 1, ceil(fmax(ay, by) + w));
    for (int64_t py = y0; py <= y1; py++)
        for (int64_t px = x0; px <= x1; px++) {
            const size_t i = (size_t)py * c->size + (size_t)px;
            if (c->covered[i])
                continue;
            double s, h, d2;
            unfold_at(u, px + 0.5, py + 0.5, &s, &h, &d2);
            const double past = s < 0 ? -s : s > 1 ? s - 1 : 0; /* beyond the edge's ends */
            if (!(d2 <= w2) || !(h >= 0) || !(past * past * u->l2 <= 1) || (who[i] && !(d2 < best[i])))
                continue;
            best[i] = (float)d2; /* the nearest decides, whether or not its read succeeds (claim_get) */
            who[i] = tag;
        }
}

/* One side of a cut as its claims read it: the near face's corners, the far face, the unfolding. */
typedef struct cut_side {
    uint32_t near[3], far;
    unfold u;
} cut_side;

typedef struct claims {
    seam_ctx c;      /* c.covered: the texture's own drawn texels (1), 0 elsewhere */
    float *best;   /* squared distance to the claiming edge, where who */
    uint32_t *who; /* 1 + index into sides, 0 none */
    cut_side *sides;
    uint32_t nsides;
} claims;

static void claims_free(claims *k)
{
    bake_free(k->best);
    bake_free(k->who);
    bake_free(k->sides);
}

/* drawn (size^2): 1 where the texture's raster drew, 0 elsewhere (the gutter). */
static bake_result claims_make(const bake_mesh *m, const bake_seam_cuts *cu, uint32_t size, const uint8_t *drawn,
                               const char *what, claims *k, bake_error *err)
{
    memset(k, 0, sizeof *k);
    const size_t texels = (size_t)size * size;
    k->best = bake_malloc(texels * sizeof *k->best);
    k->who = bake_calloc(texels, sizeof *k->who);
    if (!k->best || !k->who) {
        claims_free(k);
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: %s seams: out of memory for %ux%u",
                              m->source ? m->source : "mesh", what, size, size);
    }
    k->c = (seam_ctx){cu->uv, size, cu->band, drawn, NULL, NULL, NULL, NULL};
    uint32_t cap = 0;
    for (uint32_t e = 0; e < cu->edges->edge_count; e++) {
        uint32_t ha, hb, a[3], b[3];
        if (!cut_of(m, cu, e, &ha, &hb, a, b))
            continue;
        if (k->nsides + 2 > cap) {
            cap = cap ? 2 * cap : 1024;
            cut_side *g = bake_realloc(k->sides, (size_t)cap * sizeof *g);
            if (!g) {
                claims_free(k);
                return bake_error_set(err, BAKE_ERR_NOMEM, "%s: %s seams: out of memory",
                                      m->source ? m->source : "mesh", what);
            }
            k->sides = g;
        }
        for (int o = 0; o < 2; o++) {
            cut_side *cs = &k->sides[k->nsides];
            memcpy(cs->near, o ? b : a, sizeof cs->near);
            cs->far = o ? ha / 3 : hb / 3;
            if (unfold_make(&k->c, o ? b : a, o ? a : b, &cs->u)) {
                k->nsides++; /* in edge order, side 0 first: the ties' order */
                claim_side(&k->c, &cs->u, k->nsides, k->best, k->who);
            }
        }
    }
    return BAKE_OK;
}

/* Claim who at texel i: the near face's corners a (from, to, third), the near edge's parameter sc
 * (clamped) at the texel, the texel j it reads and the far chart's triangle holding j's centre
 * (returned, its weights there in wq); UINT32_MAX where no texel around the point qualifies. */
static uint32_t claim_get(const bake_mesh *m, const bake_seam_cuts *cu, const claims *k, size_t i, uint32_t a[3],
                          double *sc, size_t *j, double wq[3])
{
    const cut_side *cs = &k->sides[k->who[i] - 1];
    const unfold *u = &cs->u;
    memcpy(a, cs->near, sizeof cs->near);
    const uint32_t size = k->c.size;
    double s, h, d2;
    unfold_at(u, (double)(i % size) + 0.5, (double)(i / size) + 0.5, &s, &h, &d2);
    *sc = s < 0 ? 0 : s > 1 ? 1 : s;
    const double qx = u->A2[0] + s * u->e2[0] + h * u->n2[0], qy = u->A2[1] + s * u->e2[1] + h * u->n2[1];
    /* the texel holding q, else the nearest other of the four around q, whose centre lies in the
     * far chart (reached from the far face without crossing a cut) and was drawn */
    const double fx = floor(qx - 0.5), fy = floor(qy - 0.5);
    double cand[4][3];
    for (int n = 0; n < 4; n++) {
        cand[n][0] = fx + (n & 1) + 0.5;
        cand[n][1] = fy + (n >> 1) + 0.5;
        cand[n][2] = (cand[n][0] - qx) * (cand[n][0] - qx) + (cand[n][1] - qy) * (cand[n][1] - qy);
    }
    for (int n = 0; n < 4; n++) {
        int best = n;
        for (int o = n + 1; o < 4; o++)
            best = cand[o][2] < cand[best][2] ? o : best;
        double tmp[3];
        memcpy(tmp, cand[n], sizeof tmp);
        memcpy(cand[n], cand[best], sizeof tmp);
        memcpy(cand[best], tmp, sizeof tmp);
        if (!(cand[n][0] > 0 && cand[n][0] < size && cand[n][1] > 0 && cand[n][1] < size))
            continue;
        *j = (size_t)cand[n][1] * size + (size_t)cand[n][0];
        if (!k->c.covered[*j])
            continue;
        const uint32_t t = walk_to(m, cu, &k->c, cs->far, cand[n], wq);
        if (t != UINT32_MAX)
            return t;
    }
    return UINT32_MAX;
}

bake_result bake_seams_color(const bake_mesh *m, const bake_seam_cuts *cu, uint32_t size, float *lin,
                             uint8_t *covered, bake_error *err)
{
    claims k;
    bake_result r = claims_make(m, cu, size, covered, "base colour", &k, err);
    if (r != BAKE_OK)
        return r;
    const size_t texels = (size_t)size * size;
    for (size_t i = 0; i < texels; i++) {
        if (!k.who[i])
            continue;
        uint32_t a[3];
        double sc, wq[3];
        size_t j;
        if (claim_get(m, cu, &k, i, a, &sc, &j, wq) == UINT32_MAX || covered[i] || covered[j] != 1) { /* the colour's raster drew it, or left q empty */
            k.who[i] = 0;
            continue;
        }
        memcpy(lin + 4 * i, lin + 4 * j, 4 * sizeof *lin);
    }
    for (size_t i = 0; i < texels; i++)
        if (k.who[i])
            covered[i] = 1; /* continued: a source for the rings, once no claim reads any more */
    claims_free(&k);
    return BAKE_OK;
}

/* The unit frame (T, B, N) at weights w of corners v (B = sign N x T, the sign of the corners'
 * handedness sum, as groom.c builds it); 0 where it degenerates. */
static int frame_at(const bake_mesh *m, const uint32_t v[3], const double w[3], double sign, double F[3][3])
{
    double N[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            N[k] += w[i] * m->normals[3 * (size_t)v[i] + k];
            T[k] += w[i] * m->tangents[4 * (size_t)v[i] + k];
        }
    double nn = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    if (!(nn > 0))
        return 0;
    for (int k = 0; k < 3; k++)
        N[k] /= nn;
    const double tn = T[0] * N[0] + T[1] * N[1] + T[2] * N[2];
    for (int k = 0; k < 3; k++)
        T[k] -= tn * N[k];
    double tl = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
    if (!(tl > 0))
        return 0;
    for (int k = 0; k < 3; k++) {
        F[0][k] = T[k] / tl;
        F[2][k] = N[k];
    }
    F[1][0] = sign * (N[1] * F[0][2] - N[2] * F[0][1]);
    F[1][1] = sign * (N[2] * F[0][0] - N[0] * F[0][2]);
    F[1][2] = sign * (N[0] * F[0][1] - N[1] * F[0][0]);
    return isfinite(F[1][0] + F[1][1] + F[1][2]);
}

static double handedness(const bake_mesh *m, const uint32_t v[3])
{
    const double s = (double)m->tangents[4 * (size_t)v[0] + 3] + m->tangents[4 * (size_t)v[1] + 3] +
                     m->tangents[4 * (size_t)v[2] + 3];
    return s < 0 ? -1.0 : 1.0;
}

static uint8_t groom_q(double g)
{
    double q = 128.0 + 127.0 * g;
    q = q < 1 ? 1 : q > 255 ? 255 : q;
    return (uint8_t)floor(q + 0.5);
}

/* The groom's claims over texels [part's half) (bake_run2): each writes its own texel only, from
 * texels no claim writes, so the halves do not meet. */
typedef struct groom_job {
    const bake_mesh *m;
    const bake_seam_cuts *cu;
    claims *k;
    uint8_t *tex;
    const uint8_t *mask;
} groom_job;

static void groom_part(void *ctx, uint32_t part)
{
    groom_job *g = ctx;
    const bake_mesh *m = g->m;
    claims *k = g->k;
    uint8_t *tex = g->tex;
    const size_t texels = (size_t)k->c.size * k->c.size;
    for (size_t i = bake_part_begin(texels, part), end = bake_part_end(texels, part); i < end; i++) {
        if (!k->who[i])
            continue;
        uint32_t a[3], b[3];
        double sc, wq[3];
        size_t j;
        const uint32_t tq = claim_get(m, g->cu, k, i, a, &sc, &j, wq);
        if (tq == UINT32_MAX || g->mask[i] || g->mask[j] != 1) {
            k->who[i] = 0;
            continue;
        }
        if (tex[2 * j] == 128 && tex[2 * j + 1] == 128) { /* straight in any frame */
            tex[2 * i] = tex[2 * i + 1] = 128;
            continue;
        }
        /* the far chart's lean at the texel read, through the frame of the triangle holding its
         * centre there, as a world vector; into the near face's frame at the edge point */
        for (int v = 0; v < 3; v++)
            b[v] = m->indices[3 * (size_t)tq + v];
        const double wa[3] = {1 - sc, sc, 0};
        double Fb[3][3], Fa[3][3];
        if (!frame_at(m, b, wq, handedness(m, b), Fb) || !frame_at(m, a, wa, handedness(m, a), Fa)) {
            k->who[i] = 0;
            continue;
        }
        const double gx = (tex[2 * j] - 128.0) / 127.0, gy = (tex[2 * j + 1] - 128.0) / 127.0;
        double L[3];
        for (int d = 0; d < 3; d++)
            L[d] = gx * Fb[0][d] + gy * Fb[1][d];
        const double ln = L[0] * Fa[2][0] + L[1] * Fa[2][1] + L[2] * Fa[2][2];
        for (int d = 0; d < 3; d++)
            L[d] -= ln * Fa[2][d]; /* onto the near tangent plane, its length kept */
        double ox = L[0] * Fa[0][0] + L[1] * Fa[0][1] + L[2] * Fa[0][2];
        double oy = L[0] * Fa[1][0] + L[1] * Fa[1][1] + L[2] * Fa[1][2];
        const double was = sqrt(gx * gx + gy * gy), now = sqrt(ox * ox + oy * oy);
        if (now > 0) {
            ox *= was / now;
            oy *= was / now;
        }
        tex[2 * i] = groom_q(ox);
        tex[2 * i + 1] = groom_q(oy);
    }
}

bake_result bake_seams_groom(const bake_mesh *m, const bake_seam_cuts *cu, uint32_t size, uint8_t *tex,
                             uint8_t *mask, bake_error *err)
{
    if (!m->normals || !m->tangents)
        return BAKE_OK;
    claims k;
    bake_result r = claims_make(m, cu, size, mask, "groom", &k, err);
    if (r != BAKE_OK)
        return r;
    const size_t texels = (size_t)size * size;
    groom_job job = {m, cu, &k, tex, mask};
    bake_run2(groom_part, &job, size >= 256 ? 2 : 1);
    for (size_t i = 0; i < texels; i++)
        if (k.who[i])
            mask[i] = 1; /* continued: a source for the dilation, once no claim reads any more */
    claims_free(&k);
    return BAKE_OK;
}
