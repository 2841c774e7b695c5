/* pack.c — places the normalised charts (flatten.c) in [0,1]^2 at one global
 * scale, at least the gutter apart, and writes the corner UVs.
 *
 * The packing grid has P cells across the square (P = texture_size, at most
 * PACK_BITMAP_CELLS for the bitmap packer and PACK_MAX_CELLS for the skyline;
 * a cell is then texture_size / P texels) and the gutter is d = ceil(G / cell)
 * cells.
 *
 * At a trial scale s every chart is rasterised conservatively from its outline
 * (flatten.c's lay_outline: the extremes of a union of triangles lie on its
 * border): for each column its lowest and highest cell within LAY_RASTER_EPS
 * of the chart, and the same for each row; everything between counts as the
 * chart's. Charts are placed one after the other, largest box first:
 *  - up to PACK_BITMAP_CHARTS charts, first fit in an occupancy bitmap (lowest
 *    row, then leftmost column; holes between charts are filled), in the
 *    quarter turn whose top ends lowest, the chart's cells dilated by d in x
 *    and y (each row's span widened by d and merged with the d rows either
 *    side) tested against the cells taken so far. Rows whose longest free run is
 *    shorter than the chart's span there are skipped whole; a failed test skips
 *    past the highest taken cell it met;
 *  - beyond that (many small charts), Tetris fashion on a skyline (per column,
 *    one past the highest cell taken; everything below counts as full), at
 *    the skyline's steps, in two turns.
 * Either way two charts never take cells less than d + 1 apart in x or in y,
 * so no point of one is nearer than d cells (>= G texels) to a point of the
 * other; the border is kept the same way (the dilated cells stay inside the
 * grid). Exact, not approximate: the rasteriser misses no cell a chart touches,
 * and LAY_RASTER_EPS is far above the float rounding of the UVs written.
 *
 * The scale: the largest that fits is bracketed between what fits and what
 * cannot (all area packed without loss, s = 1 / sqrt(world area)), two trial
 * scales at a time (one per thread, bake__run2), to PACK_SCALE_TOL. Each trial
 * depends on its scale alone, so the result is deterministic.
 */
#include "layout_internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PACK_MAX_CELLS 4096u
/* The bitmap packer's grid: its search grows faster than the grid's area, and
 * Duck, bunny, the truck and the scan-like bench mesh pack within about 1% as
 * well at 512 as at 1024 (3-7x faster; at 1024 within 1% of 2048). */
#define PACK_BITMAP_CELLS 512u
#define PACK_SCALE_TOL 0.004
/* The skyline (many small charts) gains less from a finer scale than it costs. */
#define PACK_SCALE_TOL_SKYLINE 0.015
#define PACK_ROUNDS 10
/* How close (in cells) a triangle must come to a cell to take it: far above the
 * float rounding of the UVs written (1e-7 of the square, 4e-4 cells at 4096). */
#define LAY_RASTER_EPS 0.01
/* The chart's local origin sits this far inside its first cell. */
#define PACK_MARGIN 0.02
/* Up to this many charts the bitmap packer (holes filled) runs, beyond it the skyline. */
#define PACK_BITMAP_CHARTS 4096u

typedef struct chart_raster {
    int32_t wr, hr;   /* cells taken: columns [0,wr), rows [0,hr) */
    uint32_t prof;    /* offset of its profiles in trial.prof: colmin, colmax (wr each),
                         rowmin, rowmax (hr each) */
} chart_raster;

typedef struct trial {
    double s;          /* UV units per world unit */
    int fits;
    int nomem;
    chart_raster *cr;  /* chart_count */
    int32_t *prof;
    size_t prof_count, prof_cap;
    int32_t *place;    /* 3 per chart: x, y (cells of its raster's origin), turned */
    int32_t used;      /* rows used (with the top gutter) */
} trial;

typedef struct pack_ctx {
    lay_ctx *c;
    uint32_t P;        /* cells across */
    int32_t d;         /* gutter in cells */
    uint32_t *sorted;  /* charts in packing order */
    trial tr[2];
} pack_ctx;

static int32_t cell_floor(double v) { return (int32_t)floor(v); }

/* Marks segment q (cell coordinates: x0 y0 x1 y1) in the profiles: for each
 * column it reaches (with LAY_RASTER_EPS), the rows its part in that column
 * reaches (cmin/cmax, ncol columns, rows clamped to nrow). */
static void raster_seg(const double *q, int32_t *cmin, int32_t *cmax, int32_t ncol, int32_t nrow)
{
    const double px = q[0], py = q[1], qx = q[2], qy = q[3];
    const double x0 = px < qx ? px : qx, x1 = px < qx ? qx : px;
    int32_t i0 = cell_floor(x0 - LAY_RASTER_EPS), i1 = cell_floor(x1 + LAY_RASTER_EPS);
    i0 = i0 < 0 ? 0 : i0;
    i1 = i1 >= ncol ? ncol - 1 : i1;
    const double m = px != qx ? (qy - py) / (qx - px) : 0;
    for (int32_t i = i0; i <= i1; i++) {
        double a = x0 > i - LAY_RASTER_EPS ? x0 : i - LAY_RASTER_EPS;
        double b = x1 < i + 1 + LAY_RASTER_EPS ? x1 : i + 1 + LAY_RASTER_EPS;
        double ya, yb;
        if (px == qx) {
            ya = py;
            yb = qy;
        } else {
            ya = py + (a - px) * m;
            yb = py + (b - px) * m;
        }
        double lo = ya < yb ? ya : yb, hi = ya < yb ? yb : ya;
        int32_t r0 = cell_floor(lo - LAY_RASTER_EPS), r1 = cell_floor(hi + LAY_RASTER_EPS);
        r0 = r0 < 0 ? 0 : r0;
        r1 = r1 >= nrow ? nrow - 1 : r1;
        if (r0 < cmin[i])
            cmin[i] = r0;
        if (r1 > cmax[i])
            cmax[i] = r1;
    }
}

/* Rasterises every chart at t->s. */
static int raster_all(pack_ctx *pc, trial *t)
{
    lay_ctx *c = pc->c;
    const double k = t->s * pc->P;
    t->prof_count = 0;
    for (uint32_t i = 0; i < c->chart_count; i++) {
        const lay_chart *ch = &c->charts[i];
        double w = PACK_MARGIN + ch->w * k, h = PACK_MARGIN + ch->h * k;
        if (!(w < (double)pc->P + 1) || !(h < (double)pc->P + 1))
            return 0; /* larger than the square: cannot fit */
        chart_raster *r = &t->cr[i];
        r->wr = cell_floor(w + LAY_RASTER_EPS) + 1;
        r->hr = cell_floor(h + LAY_RASTER_EPS) + 1;
        size_t need = t->prof_count + 2 * (size_t)r->wr + 2 * (size_t)r->hr;
        if (need > t->prof_cap) {
            size_t cap = need + need / 2 + 1024;
            int32_t *p = bake__realloc(t->prof, bake__mul_size(cap, sizeof *p));
            if (!p) {
                t->nomem = 1;
                return 0;
            }
            t->prof = p;
            t->prof_cap = cap;
        }
        r->prof = (uint32_t)t->prof_count;
        int32_t *cmin = &t->prof[t->prof_count], *cmax = cmin + r->wr;
        int32_t *rmin = cmax + r->wr, *rmax = rmin + r->hr;
        t->prof_count = need;
        for (int32_t j = 0; j < r->wr; j++) {
            cmin[j] = INT32_MAX;
            cmax[j] = INT32_MIN;
        }
        for (int32_t j = 0; j < r->hr; j++) {
            rmin[j] = INT32_MAX;
            rmax[j] = INT32_MIN;
        }
        for (uint32_t m = c->seg_first[i]; m < c->seg_first[i + 1]; m++) {
            const double *p = &c->seg[4 * (size_t)m];
            double q[4] = {PACK_MARGIN + p[0] * k, PACK_MARGIN + p[1] * k, PACK_MARGIN + p[2] * k,
                           PACK_MARGIN + p[3] * k};
            double qt[4] = {q[1], q[0], q[3], q[2]}; /* rows as columns: each row's column range */
            raster_seg(q, cmin, cmax, r->wr, r->hr);
            raster_seg(qt, rmin, rmax, r->hr, r->wr);
        }
    }
    return 1;
}

/* Places one chart (profile lo/hi over n columns) on the skyline: the column x of
 * its dilated profile's left edge with the lowest top; returns that top (the
 * chart's highest row + 1), or INT32_MAX when it does not fit across. */
static int32_t best_spot(const pack_ctx *pc, const int32_t *sky, const int32_t *steps, int32_t nsteps,
                         const int32_t *botd, int32_t nd, int32_t topmax, int32_t *bx, int32_t *by)
{
    int32_t best = INT32_MAX;
    const int32_t P = (int32_t)pc->P;
    /* candidates: the chart's left edge on a step of the skyline (right-aligned
     * candidates as well cost twice as much and gained nothing on the bench) */
    for (int32_t k = 0; k < nsteps; k++) {
        int32_t x = steps[k];
        if (x + nd > P)
            continue;
        int32_t y = 0;
        int32_t limit = best == INT32_MAX ? INT32_MAX : best - topmax; /* y must stay below */
        int i = 0;
        for (; i < nd; i++) {
            int32_t v = sky[x + i] - botd[i];
            if (v > y) {
                y = v;
                if (y >= limit)
                    break;
            }
        }
        if (i < nd)
            continue;
        if (y + topmax < best) {
            best = y + topmax;
            *bx = x;
            *by = y;
        }
    }
    return best;
}

static int cmp_size(const void *a, const void *b, void *ctx);

static void pack_skyline(pack_ctx *pc, trial *t)
{
    lay_ctx *c = pc->c;
    const int32_t P = (int32_t)pc->P, d = pc->d;
    int32_t *sky = bake__calloc(2 * (size_t)P + 2, sizeof *sky), *steps = sky + P;
    int32_t maxn = 0;
    for (uint32_t i = 0; i < c->chart_count; i++) {
        int32_t n = t->cr[i].wr > t->cr[i].hr ? t->cr[i].wr : t->cr[i].hr;
        maxn = n > maxn ? n : maxn;
    }
    int32_t *botd = bake__malloc(bake__mul_size((size_t)maxn + 2 * (size_t)d + 1, sizeof *botd));
    if (!sky || !botd) {
        t->nomem = 1;
        bake_free(sky);
        bake_free(botd);
        return;
    }
    int32_t used = 0;
    int ok = 1;
    for (uint32_t oi = 0; oi < c->chart_count && ok; oi++) {
        uint32_t ci = pc->sorted[oi];
        const chart_raster *r = &t->cr[ci];
        int32_t bestv = INT32_MAX, bx = 0, by = 0, bturn = 0;
        /* the skyline's steps: 0, every x where it changes height, and P */
        int32_t nsteps = 0;
        steps[nsteps++] = 0;
        for (int32_t x = 1; x < P; x++)
            if (sky[x] != sky[x - 1])
                steps[nsteps++] = x;
        steps[nsteps++] = P;
        for (int turn = 0; turn < 2; turn++) {
            /* turned a quarter counter-clockwise, (x, y) -> (hr - y, x): column j of the
             * turned chart is row hr - 1 - j of the chart */
            int32_t n = turn ? r->hr : r->wr;
            const int32_t *lo = &t->prof[r->prof + (turn ? 2 * (uint32_t)r->wr : 0)];
            const int32_t *hi = lo + n;
            int32_t topmax = INT32_MIN;
            for (int32_t j = 0; j < n; j++) {
                int32_t v = hi[turn ? n - 1 - j : j];
                topmax = v > topmax ? v : topmax;
            }
            /* dilated bottom: column i of the dilated profile covers columns i - 2d .. i */
            const int32_t nd = n + 2 * d;
            for (int32_t i = 0; i < nd; i++) {
                int32_t m = INT32_MAX;
                for (int32_t j = i - 2 * d; j <= i; j++)
                    if (j >= 0 && j < n) {
                        int32_t v = lo[turn ? n - 1 - j : j];
                        m = v < m ? v : m;
                    }
                botd[i] = m == INT32_MAX ? INT32_MAX / 2 : m - d;
            }
            int32_t x, y;
            int32_t v = best_spot(pc, sky, steps, nsteps, botd, nd, topmax + 1, &x, &y);
            if (v < bestv) {
                bestv = v;
                bx = x;
                by = y;
                bturn = turn;
            }
        }
        if (bestv == INT32_MAX || bestv + d > P) {
            ok = 0;
            break;
        }
        /* raise the skyline over the chart's own columns */
        int32_t n = bturn ? r->hr : r->wr;
        const int32_t *hi = &t->prof[r->prof + (bturn ? 2 * (uint32_t)r->wr : 0)] + n;
        for (int32_t j = 0; j < n; j++) {
            int32_t v = hi[bturn ? n - 1 - j : j];
            if (v == INT32_MIN)
                continue;
            int32_t top = by + v + 1;
            if (top > sky[bx + d + j])
                sky[bx + d + j] = top;
        }
        t->place[3 * ci] = bx + d;
        t->place[3 * ci + 1] = by;
        t->place[3 * ci + 2] = bturn;
        used = bestv > used ? bestv : used;
    }
    bake_free(sky);
    bake_free(botd);
    t->used = used + d;
    t->fits = ok && t->used <= P;
}

/* --- the bitmap packer ---------------------------------------------------- */

/* Row j of the chart's raster turned by turn quarters counter-clockwise: the
 * cells [*lo, *hi] (lo > hi: none). A turn maps the cell grid onto itself, so
 * the turned raster is the raster of the turned chart. */
static void chart_row(const trial *t, const chart_raster *r, int turn, int32_t j, int32_t *lo,
                      int32_t *hi)
{
    const int32_t *cmin = &t->prof[r->prof], *cmax = cmin + r->wr, *rmin = cmax + r->wr,
                  *rmax = rmin + r->hr;
    int32_t a, b;
    switch (turn) {
    case 0: /* as rasterised */
        a = rmin[j];
        b = rmax[j];
        break;
    case 1: /* (x, y) -> (hr - y, x): row j is column j, mirrored */
        a = cmax[j] == INT32_MIN ? INT32_MAX : r->hr - 1 - cmax[j];
        b = cmax[j] == INT32_MIN ? INT32_MIN : r->hr - 1 - cmin[j];
        break;
    case 2: /* (x, y) -> (wr - x, hr - y): row j is row hr - 1 - j, mirrored */
        j = r->hr - 1 - j;
        a = rmax[j] == INT32_MIN ? INT32_MAX : r->wr - 1 - rmax[j];
        b = rmax[j] == INT32_MIN ? INT32_MIN : r->wr - 1 - rmin[j];
        break;
    default: /* (x, y) -> (y, wr - x): row j is column wr - 1 - j */
        j = r->wr - 1 - j;
        a = cmin[j];
        b = cmax[j];
        break;
    }
    *lo = a;
    *hi = b;
}

/* The highest set bit of row in [a, b], or -1. */
static int32_t last_set(const uint64_t *row, int32_t a, int32_t b)
{
    int32_t wa = a >> 6, wb = b >> 6;
    for (int32_t w = wb; w >= wa; w--) {
        uint64_t m = row[w];
        if (w == wb && (b & 63) != 63)
            m &= (UINT64_C(2) << (b & 63)) - 1;
        if (w == wa)
            m &= ~((UINT64_C(1) << (a & 63)) - 1);
        if (m)
            return (w << 6) + 63 - __builtin_clzll(m);
    }
    return -1;
}

/* The longest run of clear bits among the first P of row. */
static int32_t longest_free(const uint64_t *row, int32_t words, int32_t P)
{
    int32_t best = 0, run = 0;
    for (int32_t w = 0; w < words; w++) {
        uint64_t m = row[w];
        int32_t bits = P - 64 * w < 64 ? P - 64 * w : 64;
        if (m == 0) {
            run += bits;
        } else {
            for (int32_t b = 0; b < bits; b++) {
                if (m >> b & 1) {
                    best = run > best ? run : best;
                    run = 0;
                } else {
                    run++;
                }
            }
        }
    }
    return run > best ? run : best;
}

/* First fit (lowest row, then leftmost column) of the dilated rows dlo/dhi
 * (nd rows, wd columns) in occ, searching rows below ylimit; 1 when found. */
static int first_fit(const uint64_t *occ, const int32_t *maxfree, int32_t words, int32_t P,
                     const int32_t *dlo, const int32_t *dhi, int32_t nd, int32_t wd, int32_t ylimit,
                     int32_t *bx, int32_t *by)
{
    int32_t hot = 0; /* the row that failed last: the next spot likely fails there too */
    int32_t rhot = 0;
    for (int32_t y = 0; y + nd <= P && y < ylimit; y++) {
        /* a row whose longest free run is shorter than the chart's span there rules y out */
        int short_run = 0;
        for (int32_t k = -1; k < nd && !short_run; k++) {
            int32_t i = k < 0 ? rhot : k;
            if (dlo[i] <= dhi[i] && maxfree[y + i] < dhi[i] - dlo[i] + 1) {
                short_run = 1;
                rhot = i;
            }
        }
        if (short_run)
            continue;
        int32_t x = 0;
        while (x + wd <= P) {
            int32_t next = -1;
            for (int32_t k = -1; k < nd; k++) {
                int32_t i = k < 0 ? hot : k;
                if (dlo[i] > dhi[i] || (k >= 0 && i == hot))
                    continue;
                int32_t b = last_set(&occ[(size_t)(y + i) * words], x + dlo[i], x + dhi[i]);
                if (b >= 0) {
                    next = b - dlo[i] + 1;
                    hot = i;
                    break;
                }
            }
            if (next < 0) {
                *bx = x;
                *by = y;
                return 1;
            }
            x = next;
        }
    }
    return 0;
}

static void pack_bitmap(pack_ctx *pc, trial *t)
{
    lay_ctx *c = pc->c;
    const int32_t P = (int32_t)pc->P, d = pc->d, words = (P + 63) / 64;
    uint64_t *occ = bake__calloc((size_t)P * words, sizeof *occ);
    int32_t *maxfree = bake__malloc(bake__mul_size(P, sizeof *maxfree));
    int32_t maxn = 0;
    for (uint32_t i = 0; i < c->chart_count; i++) {
        int32_t n = t->cr[i].wr > t->cr[i].hr ? t->cr[i].wr : t->cr[i].hr;
        maxn = n > maxn ? n : maxn;
    }
    const size_t nbuf = (size_t)maxn + 2 * (size_t)d + 1;
    int32_t *dlo = bake__malloc(bake__mul_size(4 * nbuf, sizeof *dlo));
    if (!occ || !dlo || !maxfree) {
        t->nomem = 1;
        bake_free(occ);
        bake_free(dlo);
        bake_free(maxfree);
        return;
    }
    for (int32_t y = 0; y < P; y++)
        maxfree[y] = P;
    int32_t *dhi = dlo + nbuf, *blo = dhi + nbuf, *bhi = blo + nbuf;
    int ok = 1;
    for (uint32_t oi = 0; oi < c->chart_count && ok; oi++) {
        uint32_t ci = pc->sorted[oi];
        const chart_raster *r = &t->cr[ci];
        int32_t bestv = INT32_MAX, bx = 0, by = 0, bturn = 0;
        for (int turn = 0; turn < 4; turn++) {
            const int32_t w = turn & 1 ? r->hr : r->wr, h = turn & 1 ? r->wr : r->hr;
            const int32_t nd = h + 2 * d, wd = w + 2 * d;
            if (nd > P || wd > P)
                continue;
            /* dilated row i covers the chart's rows i - 2d .. i, widened by d each side
             * (in the dilated frame, the chart's column j is column j + d) */
            for (int32_t i = 0; i < nd; i++) {
                int32_t lo = INT32_MAX, hi = INT32_MIN;
                for (int32_t j = i - 2 * d; j <= i; j++)
                    if (j >= 0 && j < h) {
                        int32_t a, b;
                        chart_row(t, r, turn, j, &a, &b);
                        if (a <= b) {
                            lo = a < lo ? a : lo;
                            hi = b > hi ? b : hi;
                        }
                    }
                blo[i] = lo;
                bhi[i] = hi == INT32_MIN ? INT32_MIN : hi + 2 * d;
            }
            int32_t x, y;
            /* only a spot whose top is lower than the best so far is of use */
            int32_t ylimit = bestv == INT32_MAX ? P : bestv - nd + 1;
            if (first_fit(occ, maxfree, words, P, blo, bhi, nd, wd, ylimit, &x, &y) && y + nd < bestv) {
                bestv = y + nd;
                bx = x;
                by = y;
                bturn = turn;
                memcpy(dlo, blo, (size_t)nd * sizeof *dlo);
                memcpy(dhi, bhi, (size_t)nd * sizeof *dhi);
            }
        }
        if (bestv == INT32_MAX) {
            ok = 0;
            break;
        }
        /* occupy the chart's own cells (row spans) */
        const int32_t h = bturn & 1 ? r->wr : r->hr;
        for (int32_t j = 0; j < h; j++) {
            int32_t a, b;
            chart_row(t, r, bturn, j, &a, &b);
            uint64_t *row = &occ[(size_t)(by + d + j) * words];
            for (int32_t x = bx + d + a; x <= bx + d + b; x++)
                row[x >> 6] |= UINT64_C(1) << (x & 63);
            maxfree[by + d + j] = longest_free(row, words, P);
        }
        t->place[3 * ci] = bx + d;
        t->place[3 * ci + 1] = by + d;
        t->place[3 * ci + 2] = bturn;
    }
    bake_free(occ);
    bake_free(dlo);
    bake_free(maxfree);
    t->fits = ok;
}

static void pack_trial(pack_ctx *pc, trial *t)
{
    t->fits = 0;
    if (!raster_all(pc, t))
        return;
    if (pc->c->chart_count <= PACK_BITMAP_CHARTS)
        pack_bitmap(pc, t);
    else
        pack_skyline(pc, t);
}

static void trial_part(void *ctx, uint32_t part)
{
    pack_ctx *pc = ctx;
    if (pc->tr[part].s > 0)
        pack_trial(pc, &pc->tr[part]);
}

/* Packing order: the larger side first, then the chart index. */
static int cmp_size(const void *a, const void *b, void *ctx)
{
    const lay_chart *ch = ctx;
    uint32_t i = *(const uint32_t *)a, j = *(const uint32_t *)b;
    double si = ch[i].w * ch[i].h, sj = ch[j].w * ch[j].h;
    if (si != sj)
        return si > sj ? -1 : 1;
    if (ch[i].h != ch[j].h)
        return ch[i].h > ch[j].h ? -1 : 1;
    return (i > j) - (i < j);
}

/* qsort has no context argument in C11: a small merge sort with one. */
static void sort_ctx(uint32_t *a, uint32_t *tmp, size_t n, void *ctx)
{
    if (n < 2)
        return;
    size_t h = n / 2;
    sort_ctx(a, tmp, h, ctx);
    sort_ctx(a + h, tmp, n - h, ctx);
    size_t i = 0, j = h, k = 0;
    while (i < h && j < n)
        tmp[k++] = cmp_size(&a[j], &a[i], ctx) < 0 ? a[j++] : a[i++];
    while (i < h)
        tmp[k++] = a[i++];
    while (j < n)
        tmp[k++] = a[j++];
    memcpy(a, tmp, n * sizeof *a);
}

static void trial_free(trial *t)
{
    bake_free(t->cr);
    bake_free(t->prof);
    bake_free(t->place);
}

bake_result lay_pack(lay_ctx *c, float *corner_uv, double *scale)
{
    pack_ctx pc;
    memset(&pc, 0, sizeof pc);
    pc.c = c;
    const uint32_t cap = c->chart_count <= PACK_BITMAP_CHARTS ? PACK_BITMAP_CELLS : PACK_MAX_CELLS;
    pc.P = c->texture_size < cap ? c->texture_size : cap;
    const double cell_texels = (double)c->texture_size / pc.P;
    pc.d = (int32_t)ceil(c->gutter / cell_texels - 1e-9);
    if (pc.d < 0)
        pc.d = 0;
    const uint32_t C = c->chart_count;
    bake_result res = BAKE_ERR_NOMEM;
    uint32_t *tmp = NULL;
    int32_t *best_place = NULL;
    pc.sorted = bake__malloc(bake__mul_size(C, sizeof *pc.sorted));
    tmp = bake__malloc(bake__mul_size(C, sizeof *tmp));
    best_place = bake__malloc(bake__mul_size(3 * (size_t)C, sizeof *best_place));
    for (int i = 0; i < 2; i++) {
        pc.tr[i].cr = bake__malloc(bake__mul_size(C, sizeof *pc.tr[i].cr));
        pc.tr[i].place = bake__malloc(bake__mul_size(3 * (size_t)C, sizeof *pc.tr[i].place));
    }
    if (!pc.sorted || !tmp || !best_place || !pc.tr[0].cr || !pc.tr[1].cr || !pc.tr[0].place ||
        !pc.tr[1].place)
        goto done;
    /* every chart takes at least a cell and a gutter's worth beside it: more
     * than fit is refused before any trial (a triangle soup of millions) */
    if ((double)C * (1.0 + pc.d) * (1.0 + pc.d) > (double)pc.P * pc.P) {
        res = BAKE_ERR_DATA;
        goto done;
    }
    for (uint32_t i = 0; i < C; i++)
        pc.sorted[i] = i;
    sort_ctx(pc.sorted, tmp, C, c->charts);

    /* bracket: hi cannot fit (no loss at all); lo fits once a trial has */
    double hi = 1 / sqrt(c->total_world), lo = 0, best_s = 0;
    for (int round = 0; round < PACK_ROUNDS; round++) {
        double s1, s2;
        if (lo == 0) {
            s1 = hi * 0.62;
            s2 = hi * 0.82;
        } else {
            if (hi / lo <= 1 + (C <= PACK_BITMAP_CHARTS ? PACK_SCALE_TOL : PACK_SCALE_TOL_SKYLINE))
                break;
            s1 = lo + (hi - lo) / 3;
            s2 = lo + 2 * (hi - lo) / 3;
        }
        pc.tr[0].s = s1;
        pc.tr[1].s = s2;
        bake__run2(trial_part, &pc, c->laid_count >= 2048 ? 2 : 1);
        if (pc.tr[0].nomem || pc.tr[1].nomem)
            goto done;
        int f1 = pc.tr[0].fits, f2 = pc.tr[1].fits;
        if (f2) {
            lo = s2;
            best_s = s2;
            memcpy(best_place, pc.tr[1].place, 3 * (size_t)C * sizeof *best_place);
        } else if (f1) {
            lo = s1;
            hi = s2;
            best_s = s1;
            memcpy(best_place, pc.tr[0].place, 3 * (size_t)C * sizeof *best_place);
        } else {
            hi = s1;
            if (lo == 0 && round == PACK_ROUNDS - 1)
                break;
        }
    }
    if (!(best_s > 0)) {
        res = BAKE_ERR_DATA;
        goto done;
    }
    /* the corner UVs of the best trial's placement (its rasters are redone for
     * the turned charts' heights) */
    {
        trial *t = &pc.tr[0];
        t->s = best_s;
        if (!raster_all(&pc, t)) {
            res = t->nomem ? BAKE_ERR_NOMEM : BAKE_ERR_INTERNAL;
            goto done;
        }
        const double k = best_s * pc.P, inv = 1.0 / pc.P;
        for (uint32_t ci = 0; ci < C; ci++) {
            const lay_chart *ch = &c->charts[ci];
            const int32_t *pl = &best_place[3 * ci];
            const int32_t hr = t->cr[ci].hr, wr = t->cr[ci].wr;
            const uint32_t *tri = &c->order[ch->first];
            for (uint32_t m = 0; m < ch->count; m++) {
                const double *p = &c->loc[6 * (size_t)tri[m]];
                float *o = &corner_uv[6 * (size_t)tri[m]];
                for (int j = 0; j < 3; j++) {
                    double x = PACK_MARGIN + p[2 * j] * k, y = PACK_MARGIN + p[2 * j + 1] * k;
                    double x2 = x;
                    switch (pl[2]) {
                    case 1:
                        x = hr - y;
                        y = x2;
                        break;
                    case 2:
                        x = wr - x;
                        y = hr - y;
                        break;
                    case 3:
                        x = y;
                        y = wr - x2;
                        break;
                    default:
                        break;
                    }
                    o[2 * j] = (float)((pl[0] + x) * inv);
                    o[2 * j + 1] = (float)((pl[1] + y) * inv);
                }
            }
        }
    }
    *scale = best_s;
    res = BAKE_OK;
done:
    bake_free(pc.sorted);
    bake_free(tmp);
    bake_free(best_place);
    trial_free(&pc.tr[0]);
    trial_free(&pc.tr[1]);
    return res;
}
