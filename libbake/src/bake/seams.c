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
        uint8_t **grown = bake__realloc(w->chunks, (w->chunk_count + 1) * sizeof *grown);
        uint8_t *fresh = grown ? bake__calloc(CHUNK, 1) : NULL;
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
    if ((c->skip && c->skip[t]) || !bake__corner_uvs_finite(c->uv, ix))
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

/* Items 0..count-1 into the tiles their boxes of texels overlap, in order (counted, then
 * filled): tile k's items are list[first[k] .. first[k + 1]). box gives item i's box
 * (x0, x1, y0, y1), 0 where it has none. 0 when out of memory. */
typedef int (*seam_box_fn)(const seam_ctx *c, const void *items, uint32_t i, int64_t box[4]);

static int bin_boxes(const seam_ctx *c, const void *items, uint32_t count, seam_box_fn box, uint32_t **first_out,
                     uint32_t **list_out)
{
    const size_t nt = (size_t)c->tiles_x * c->tiles_x;
    uint32_t *first = bake__calloc(nt + 1, sizeof *first), *list = NULL;
    if (!first)
        return 0;
    uint64_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t i = 0; i < count; i++) {
            int64_t b[4];
            if (!box(c, items, i, b))
                continue;
            for (int64_t ty = b[2] >> TILE_LOG; ty <= b[3] >> TILE_LOG; ty++)
                for (int64_t tx = b[0] >> TILE_LOG; tx <= b[1] >> TILE_LOG; tx++) {
                    const size_t k = (size_t)ty * c->tiles_x + (size_t)tx;
                    if (pass == 0)
                        first[k + 1]++;
                    else
                        list[first[k]++] = i;
                }
        }
        if (pass == 0) {
            for (size_t k = 0; k < nt; k++)
                total += first[k + 1];
            if (total > UINT32_MAX || !(list = bake__malloc((size_t)(total ? total : 1) * sizeof *list))) {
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

static int triangle_box(const seam_ctx *c, const void *items, uint32_t t, int64_t box[4])
{
    (void)items;
    double x[3], y[3], sg;
    return tri_box(c, t, x, y, &sg, box);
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

/* The tile's level 0 at (x, y) takes s where s is the taller hair (bake__hair_texel_key). */
static inline void merge_at(seam_worker *w, size_t x, size_t y, const uint8_t *s)
{
    seam_tile *tl = tile_at(w->c, x, y);
    const uint8_t *cur = tl->out ? tl->out + 2 * in_tile(x, y) : orig_at(w->c, x, y);
    if (bake__hair_texel_key(s) <= bake__hair_texel_key(cur))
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

static int side_box(const seam_ctx *c, const void *items, uint32_t j, int64_t box[4])
{
    (void)c;
    const seam_side *sd = &((const seam_side *)items)[j];
    box[0] = sd->x0, box[1] = sd->x1, box[2] = sd->y0, box[3] = sd->y1;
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
            bake__hair_mip_down_rect(level[l - 1], c->size >> (l - 1), level[l], X0 >> l, ((X1 - 1) >> l) + 1, Y0 >> l,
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

bake_result bake__seams_hair(const bake_mesh *m, const float *uv, const bake__weld *weld, const bake__edges *edges,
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
    seam_worker *w = bake__calloc(2, sizeof *w);
    c.tiles = bake__calloc(nt, sizeof *c.tiles);
    int ok = c.tiles && w && bin_boxes(&c, NULL, c.m->triangle_count, triangle_box, &bin_first, &bin_tri);
    c.bin_first = bin_first;
    c.bin_tri = bin_tri;
    for (uint32_t e = 0; ok && e < edges->edge_count; e++) {
        if (bake__edge_faces(edges, e) != 2)
            continue; /* a border of the surface, or a non-manifold edge: no one neighbour */
        const uint32_t ha = edges->he[edges->first[e]], hb = edges->he[edges->first[e] + 1];
        if (skip && (skip[ha / 3] || skip[hb / 3]))
            continue;
        uint32_t a0, a1, ac, b0, b1, bc;
        bake__seam_he_corners(m, ha, &a0, &a1, &ac);
        bake__seam_he_corners(m, hb, &b0, &b1, &bc);
        if (weld->remap[b0] != weld->remap[a0]) { /* the usual, opposite direction */
            uint32_t tmp = b0;
            b0 = b1;
            b1 = tmp;
        }
        if (weld->remap[b0] != weld->remap[a0] || weld->remap[b1] != weld->remap[a1])
            continue;
        if (!bake__corner_uvs_finite(uv, &m->indices[3 * (size_t)(ha / 3)]) ||
            !bake__corner_uvs_finite(uv, &m->indices[3 * (size_t)(hb / 3)]))
            continue;
        if (bake__seam_same_uv(uv, a0, b0) && bake__seam_same_uv(uv, a1, b1))
            continue; /* inside a chart */
        if (nsides + 2 > cap) {
            cap = cap ? 2 * cap : 256;
            seam_side *grown = cap < UINT32_MAX / 2 ? bake__realloc(sides, (size_t)cap * sizeof *sides) : NULL;
            if (!grown) {
                ok = 0;
                break;
            }
            sides = grown;
        }
        nsides += (uint32_t)side_make(&c, a0, a1, ac, b0, b1, bc, &sides[nsides]);
        nsides += (uint32_t)side_make(&c, b0, b1, bc, a0, a1, ac, &sides[nsides]);
    }
    ok = ok && bin_boxes(&c, sides, nsides, side_box, &side_first, &side_list) &&
         (work = bake__malloc(nt * sizeof *work));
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
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: hair map seams: out of memory for %ux%u",
                              m->source ? m->source : "mesh", size, size);
    if (gutter_texels)
        *gutter_texels = ng;
    if (inner_texels)
        *inner_texels = ni;
    return BAKE_OK;
}
