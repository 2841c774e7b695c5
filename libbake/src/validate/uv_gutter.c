/* uv_gutter.c — uv.gutter: the smallest distance between the borders of two
 * different UV islands, in texels at desc->texture_size.
 *
 * An island's border is its UV edges (edges of the position + UV weld, see
 * uv_islands.c) with one triangle. Every pair of border edges of different
 * islands closer than the search radius is measured exactly (segment to
 * segment distance, 0 when they touch or cross). The search is bounded:
 * radius = max(BV_GUTTER_RADIUS texels, 2 * desc->min_gutter_texels), tried
 * from max(4, 2 * min_gutter_texels) texels up by factors of 4 until a pair
 * turns up. Border edges are listed in a uniform grid (cells at least the
 * radius) with their boxes grown by half the radius, so two edges within the
 * radius share a cell; a pair is measured once, in the cell of its grown
 * boxes' overlap corner. The work is bounded whatever the UVs: a cell's
 * edges of one island are stepped over as a run, the grid coarsens while the
 * edges would fill more than BV_GUTTER_ENTRIES cell entries, and the search
 * stops after BV_GUTTER_PAIRS pairs of edges of different islands (plus 64 per
 * border edge), which only stacked or crowded islands reach: then the
 * smallest distance measured is an upper bound, the count of close pairs a
 * lower one, and the finding a warning that says so (stacked islands are
 * uv.overlap's errors anyway). When no two islands come within the radius, min_gutter_texels is
 * INFINITY (as with one island) and the message says so: gutters wider than
 * the radius are never a bleeding problem. The layout is not wrapped: islands
 * in different tiles are as far apart as their coordinates say.
 */
#include "validate_internal.h"

#include <stdio.h>
#include <string.h>

#define BV_GUTTER_RADIUS 32.0
/* Bounds on the work, whatever the UVs (stacked islands, slivers side by
 * side): the grid's cell entries (beyond 16 per border edge) and the pairs
 * of border edges of different islands looked at (beyond 64 per border edge),
 * summed over the passes. Measured meshes stay far below both. */
#define BV_GUTTER_ENTRIES (1u << 22)
#define BV_GUTTER_PAIRS (1ull << 21)

typedef struct seg {
    float x0, y0, x1, y1;
    uint32_t island, tri;
} seg;

static double pt_seg2(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double ex = ax + t * dx - px, ey = ay + t * dy - py;
    return ex * ex + ey * ey;
}

/* Squared distance between segments a and b; (mx, my) gets the endpoint that
 * realises it (the crossing's neighbourhood when they cross), for the example. */
static double seg_dist2(const seg *a, const seg *b, double *mx, double *my)
{
    double o1 = bake__orient2(a->x0, a->y0, a->x1, a->y1, b->x0, b->y0);
    double o2 = bake__orient2(a->x0, a->y0, a->x1, a->y1, b->x1, b->y1);
    double o3 = bake__orient2(b->x0, b->y0, b->x1, b->y1, a->x0, a->y0);
    double o4 = bake__orient2(b->x0, b->y0, b->x1, b->y1, a->x1, a->y1);
    if (((o1 < 0 && o2 > 0) || (o1 > 0 && o2 < 0)) && ((o3 < 0 && o4 > 0) || (o3 > 0 && o4 < 0))) {
        *mx = 0.25 * ((double)a->x0 + a->x1 + b->x0 + b->x1);
        *my = 0.25 * ((double)a->y0 + a->y1 + b->y0 + b->y1);
        return 0;
    }
    double d[4] = {pt_seg2(a->x0, a->y0, b->x0, b->y0, b->x1, b->y1),
                   pt_seg2(a->x1, a->y1, b->x0, b->y0, b->x1, b->y1),
                   pt_seg2(b->x0, b->y0, a->x0, a->y0, a->x1, a->y1),
                   pt_seg2(b->x1, b->y1, a->x0, a->y0, a->x1, a->y1)};
    int k = 0;
    for (int i = 1; i < 4; i++)
        k = d[i] < d[k] ? i : k;
    *mx = k == 0 ? a->x0 : k == 1 ? a->x1 : k == 2 ? b->x0 : b->x1;
    *my = k == 0 ? a->y0 : k == 1 ? a->y1 : k == 2 ? b->y0 : b->y1;
    return d[k];
}

static int64_t cell_of(double v, double v0, double s, int64_t g)
{
    double f = (v - v0) * s;
    int64_t i = f > 0 ? (int64_t)f : 0;
    return i < g ? i : g - 1;
}

/* One search with radius R (UV units): every pair of border edges of
 * different islands within R is measured, until the work budget runs out.
 * Returns 0 or BAKE_ERR_NOMEM. */
typedef struct gutter_best {
    double d2, u, v;
    uint32_t i, j;
    uint64_t close;
    uint64_t work;   /* pairs of border edges of different islands looked at, all passes */
    uint64_t budget; /* the most work allowed */
    int capped;      /* the budget ran out: d2 is an upper bound, close a lower one */
} gutter_best;

typedef struct gutter_grid {
    double X0, Y0, sx, sy;
    int64_t gx, gy;
} gutter_grid;

/* The cells segment q's box grown by half covers. */
static void seg_cells(const gutter_grid *g, const seg *q, double half, int64_t cc[4])
{
    cc[0] = cell_of(fmin(q->x0, q->x1) - half, g->X0, g->sx, g->gx);
    cc[1] = cell_of(fmax(q->x0, q->x1) + half, g->X0, g->sx, g->gx);
    cc[2] = cell_of(fmin(q->y0, q->y1) - half, g->Y0, g->sy, g->gy);
    cc[3] = cell_of(fmax(q->y0, q->y1) + half, g->Y0, g->sy, g->gy);
}

static uint64_t grid_entries(const gutter_grid *g, const seg *S, uint32_t ns, double half)
{
    uint64_t entries = 0;
    for (uint32_t i = 0; i < ns; i++) {
        int64_t cc[4];
        seg_cells(g, &S[i], half, cc);
        entries += (uint64_t)(cc[1] - cc[0] + 1) * (uint64_t)(cc[3] - cc[2] + 1);
    }
    return entries;
}

static void measure_pair(bv_ctx *c, const seg *S, uint32_t ia, uint32_t ib, double R, double limit,
                         gutter_best *best)
{
    const seg *A = &S[ia], *B = &S[ib];
    double mx, my, d2 = seg_dist2(A, B, &mx, &my);
    if (d2 > R * R)
        return;
    double d = sqrt(d2);
    if (d < limit) {
        best->close++;
        bake_example e = bv_example();
        e.triangle = A->tri;
        e.other = B->tri;
        e.island = A->island;
        e.value = d * c->d.texture_size;
        e.u = mx;
        e.v = my;
        bv_add_example(&c->note[BAKE_CHECK_UV_GUTTER].ex, &e);
    }
    if (d2 < best->d2) {
        best->d2 = d2;
        best->i = ia;
        best->j = ib;
        best->u = mx;
        best->v = my;
    }
}

static bake_result gutter_pass(bv_ctx *c, const seg *S, uint32_t ns, double R, double limit,
                               gutter_best *best)
{
    const double half = 0.5 * R;
    double X0 = INFINITY, Y0 = INFINITY, X1 = -INFINITY, Y1 = -INFINITY;
    for (uint32_t i = 0; i < ns; i++) {
        X0 = fmin(X0, fmin(S[i].x0, S[i].x1));
        Y0 = fmin(Y0, fmin(S[i].y0, S[i].y1));
        X1 = fmax(X1, fmax(S[i].x0, S[i].x1));
        Y1 = fmax(Y1, fmax(S[i].y0, S[i].y1));
    }
    X0 -= half;
    Y0 -= half;
    X1 += half;
    Y1 += half;
    /* cells of at least R, at most ~4 per border edge; coarser while the
     * edges' grown boxes would take more than BV_GUTTER_ENTRIES cells in all
     * (long edges across a fine grid: stacked or sliver UVs). Any cell size
     * finds every pair: two edges within R share the cell of their grown
     * boxes' overlap corner. */
    const double W = X1 - X0, H = Y1 - Y0;
    double fx = fmax(1, floor(W / R)), fy = fmax(1, floor(H / R));
    double maxcells = 4.0 * ns + 64;
    if (fx * fy > maxcells) {
        double f = sqrt(fx * fy / maxcells);
        fx = fmax(1, floor(fx / f));
        fy = fmax(1, floor(fy / f));
    }
    const uint64_t max_entries = 16 * (uint64_t)ns + BV_GUTTER_ENTRIES;
    gutter_grid g;
    uint64_t entries;
    for (;;) {
        g.gx = (int64_t)fx;
        g.gy = (int64_t)fy;
        g.X0 = X0;
        g.Y0 = Y0;
        g.sx = (double)g.gx / W;
        g.sy = (double)g.gy / H;
        entries = grid_entries(&g, S, ns, half);
        if (entries <= max_entries || (fx == 1 && fy == 1))
            break;
        fx = fmax(1, floor(fx / 2));
        fy = fmax(1, floor(fy / 2));
    }
    const int64_t gx = g.gx;
    size_t ncells = (size_t)(g.gx * g.gy);
    uint32_t *start = bake__calloc(ncells + 1, sizeof *start);
    if (!start)
        return BAKE_ERR_NOMEM;
    uint32_t *items = entries <= UINT32_MAX
                          ? bake__malloc(bake__mul_size((size_t)entries, sizeof *items))
                          : NULL;
    /* per cell list position: the end of its run of one island's edges */
    uint32_t *run_end = items ? bake__malloc(bake__mul_size((size_t)entries + 1, sizeof *run_end)) : NULL;
    if (!items || !run_end) {
        bake_free(start);
        bake_free(items);
        return BAKE_ERR_NOMEM;
    }
    for (uint32_t i = 0; i < ns; i++) {
        int64_t cc[4];
        seg_cells(&g, &S[i], half, cc);
        for (int64_t y = cc[2]; y <= cc[3]; y++)
            for (int64_t x = cc[0]; x <= cc[1]; x++)
                start[(size_t)(y * gx + x) + 1]++;
    }
    for (size_t k = 0; k < ncells; k++)
        start[k + 1] += start[k];
    for (uint32_t i = 0; i < ns; i++) {
        int64_t cc[4];
        seg_cells(&g, &S[i], half, cc);
        for (int64_t y = cc[2]; y <= cc[3]; y++)
            for (int64_t x = cc[0]; x <= cc[1]; x++)
                items[start[(size_t)(y * gx + x)]++] = i;
    }
    for (size_t k = ncells; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = 0;
    /* The pairs a cell lists are its edges' pairs of different islands: a run
     * of one island's edges is stepped over at once, so a cell costs at most
     * twice its pairs of different islands plus its edges, and the pairs are
     * what the budget counts. */
    for (size_t cell = 0; cell < ncells && !best->capped; cell++) {
        const uint32_t *L = items + start[cell];
        uint32_t *run = run_end + start[cell];
        uint32_t n = start[cell + 1] - start[cell];
        int64_t cx = (int64_t)(cell % (size_t)gx), cy = (int64_t)(cell / (size_t)gx);
        if (n)
            run[n - 1] = n;
        for (uint32_t p = n - 1; n && p-- > 0;)
            run[p] = S[L[p]].island == S[L[p + 1]].island ? run[p + 1] : p + 1;
        for (uint32_t a = 0; a + 1 < n && !best->capped; a++) {
            const seg *A = &S[L[a]];
            double ax0 = fmin(A->x0, A->x1) - half, ax1 = fmax(A->x0, A->x1) + half;
            double ay0 = fmin(A->y0, A->y1) - half, ay1 = fmax(A->y0, A->y1) + half;
            for (uint32_t b = a + 1; b < n;) {
                const seg *B = &S[L[b]];
                if (A->island == B->island) {
                    b = run[b];
                    continue;
                }
                b++;
                if (++best->work > best->budget) {
                    best->capped = 1;
                    break;
                }
                double bx0 = fmin(B->x0, B->x1) - half, bx1 = fmax(B->x0, B->x1) + half;
                double by0 = fmin(B->y0, B->y1) - half, by1 = fmax(B->y0, B->y1) + half;
                if (ax0 > bx1 || bx0 > ax1 || ay0 > by1 || by0 > ay1)
                    continue;
                if (cell_of(fmax(ax0, bx0), g.X0, g.sx, g.gx) != cx ||
                    cell_of(fmax(ay0, by0), g.Y0, g.sy, g.gy) != cy)
                    continue;
                measure_pair(c, S, L[a], (uint32_t)(B - S), R, limit, best);
            }
        }
    }
    bake_free(start);
    bake_free(items);
    bake_free(run_end);
    return BAKE_OK;
}

bake_result bv_gutter(bv_ctx *c)
{
    bake_report *r = c->r;
    r->min_gutter_texels = INFINITY;
    r->gutter_islands[0] = r->gutter_islands[1] = -1;
    if (!c->uv || r->island_count < 2)
        return BAKE_OK;
    const double ts = c->d.texture_size, min_tx = c->d.min_gutter_texels;
    const double radius_tx = BV_GUTTER_RADIUS > 2 * min_tx ? BV_GUTTER_RADIUS : 2 * min_tx;
    bake__edges E;
    bake_result res = bake__edges_build(c->mesh->indices, c->T, &c->uv_weld, c->skip_uv, &E);
    if (res != BAKE_OK)
        return res;
    uint32_t ns = 0;
    for (uint32_t e = 0; e < E.edge_count; e++)
        ns += bake__edge_faces(&E, e) == 1;
    seg *S = bake__malloc(bake__mul_size(ns ? ns : 1, sizeof *S));
    if (!S) {
        bake__edges_free(&E);
        return BAKE_ERR_NOMEM;
    }
    ns = 0;
    for (uint32_t e = 0; e < E.edge_count; e++) {
        if (bake__edge_faces(&E, e) != 1)
            continue;
        uint32_t h = E.he[E.first[e]];
        const float *a = &c->uv[2 * (size_t)c->uv_weld.first[E.verts[2 * (size_t)e]]];
        const float *b = &c->uv[2 * (size_t)c->uv_weld.first[E.verts[2 * (size_t)e + 1]]];
        seg s = {a[0], a[1], b[0], b[1], r->triangle_island[h / 3], h / 3};
        S[ns++] = s;
    }
    bake__edges_free(&E);
    /* The work grows with the square of the radius (every nearby pair of
     * border edges, most of them of one island), so search small first and
     * widen only while nothing turns up: the first pass that finds a pair has
     * found the smallest gap. The first radius covers every pair closer than
     * min_gutter_texels, which the warning counts. */
    gutter_best best = {INFINITY, NAN, NAN, 0, 0, 0, 0, 64 * (uint64_t)ns + BV_GUTTER_PAIRS, 0};
    double rad = 2 * min_tx > 4 ? 2 * min_tx : 4;
    for (;;) {
        if (rad > radius_tx)
            rad = radius_tx;
        res = gutter_pass(c, S, ns, rad / ts, min_tx / ts, &best);
        if (res != BAKE_OK || best.d2 < INFINITY || rad >= radius_tx || best.capped)
            break;
        rad *= 4;
    }
    if (res != BAKE_OK) {
        bake_free(S);
        return res;
    }
    bv_examples *ex = &c->note[BAKE_CHECK_UV_GUTTER].ex;
    if (best.d2 < INFINITY) {
        uint32_t ia = S[best.i].island, ib = S[best.j].island;
        r->min_gutter_texels = sqrt(best.d2) * ts;
        r->gutter_islands[0] = ia < ib ? ia : ib;
        r->gutter_islands[1] = ia < ib ? ib : ia;
        if (best.close == 0) {
            bake_example e = bv_example();
            e.triangle = S[best.i].tri;
            e.other = S[best.j].tri;
            e.island = S[best.i].island;
            e.value = r->min_gutter_texels;
            e.u = best.u;
            e.v = best.v;
            bv_add_example(ex, &e);
        }
    }
    if (best.capped && !(best.d2 < INFINITY))
        bv_note_set(c, BAKE_CHECK_UV_GUTTER, 0, BAKE_SEVERITY_WARNING,
                    "the gutter search stopped after %llu pairs of border edges of different "
                    "islands near each other (stacked or crowded UVs) before it found two within "
                    "%.4g texels at %u",
                    (unsigned long long)best.budget, rad, c->d.texture_size);
    else if (best.capped)
        /* more pairs than the budget lie within the search radius: stacked
         * or sliver UVs; what was measured still bounds the answer */
        bv_note_set(c, BAKE_CHECK_UV_GUTTER, best.close, BAKE_SEVERITY_WARNING,
                    "the gutter search stopped after %llu pairs of border edges of different "
                    "islands within %.4g texels (stacked or crowded UVs): the "
                    "smallest gutter is %s%.4g texels at %u (islands %lld and %lld); at "
                    "least %llu pairs are closer than %.4g texels",
                    (unsigned long long)best.budget, rad, best.d2 > 0 ? "at most " : "",
                    r->min_gutter_texels, c->d.texture_size,
                    (long long)r->gutter_islands[0], (long long)r->gutter_islands[1],
                    (unsigned long long)best.close, min_tx);
    else if (best.close)
        bv_note_set(c, BAKE_CHECK_UV_GUTTER, best.close, BAKE_SEVERITY_WARNING,
                    "the smallest gutter is %.4g texels at %u (islands %lld and %lld); %llu pairs "
                    "of border edges are closer than %.4g texels",
                    r->min_gutter_texels, c->d.texture_size, (long long)r->gutter_islands[0],
                    (long long)r->gutter_islands[1], (unsigned long long)best.close, min_tx);
    else if (best.d2 < INFINITY)
        bv_note_set(c, BAKE_CHECK_UV_GUTTER, 0, BAKE_SEVERITY_INFO,
                    "the smallest gutter is %.4g texels at %u (islands %lld and %lld)",
                    r->min_gutter_texels, c->d.texture_size, (long long)r->gutter_islands[0],
                    (long long)r->gutter_islands[1]);
    else
        bv_note_set(c, BAKE_CHECK_UV_GUTTER, 0, BAKE_SEVERITY_INFO,
                    "no two of the %u islands come within %.4g texels of each other at %u",
                    r->island_count, radius_tx, c->d.texture_size);
    bake_free(S);
    return BAKE_OK;
}
