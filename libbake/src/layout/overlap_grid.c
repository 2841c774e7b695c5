/* overlap_grid.c — the layout's overlap test: whether a triangle's interior meets
 * any triangle already in a chart, in the chart's local coordinates (lay_ctx.loc),
 * through a uniform grid over the chart's box (so a chart of n triangles costs
 * O(n) tests). charts.c grows charts with it, merge.c merges them with it; a
 * mark taken before a tentative batch of inserts lets a failed batch be undone.
 */
#include "layout_internal.h"

#include <math.h>
#include <string.h>

/* --- exact-enough triangle overlap -------------------------------------- */

/* Whether some edge of triangle a (orientation sa) has all of b on or beyond it. */
static int edge_separates(const double *a, double sa, const double *b)
{
    for (int k = 0; k < 3; k++) {
        const double *p = &a[2 * k], *q = &a[2 * ((k + 1) % 3)];
        int out = 1;
        for (int j = 0; j < 3 && out; j++) {
            double o = bake__orient2(p[0], p[1], q[0], q[1], b[2 * j], b[2 * j + 1]);
            out = sa > 0 ? o <= 0 : o >= 0;
        }
        if (out)
            return 1;
    }
    return 0;
}

/* 1 when the interiors of triangles a and b (6 doubles each) intersect:
 * no edge line of either has the other on its closed outer side (separating
 * axes, as the validator's uv.overlap). Touching is not overlapping. */
static int tri_overlap(const double *a, const double *b)
{
    const double sa = bake__orient2(a[0], a[1], a[2], a[3], a[4], a[5]);
    const double sb = bake__orient2(b[0], b[1], b[2], b[3], b[4], b[5]);
    if (sa == 0 || sb == 0)
        return 0;
    return !edge_separates(a, sa, b) && !edge_separates(b, sb, a);
}

/* --- the overlap grid --------------------------------------------------- */

/* A triangle covering more cells than this is kept in a list every query scans
 * (bounded work for a few huge triangles among many small ones). */
#define GRID_BIG_CELLS 64

int lay_grow_buf(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 1;
    size_t n = *cap ? *cap : 64;
    while (n < need)
        n += n / 2 + 16;
    void *q = bake__realloc(*p, bake__mul_size(n, elem));
    if (!q)
        return 0;
    *p = q;
    *cap = n;
    return 1;
}

/* Sets the grid over box [x0,x1] x [y0,y1] for about n triangles of mean box
 * side tri (cells are at least that: where triangles are stacked many deep, as
 * in a region mapped many times over, a cell holds one chart's few). */
int lay_grid_setup(lay_grid *g, double x0, double y0, double x1, double y1, uint32_t n, double tri)
{
    double w = x1 - x0, h = y1 - y0;
    double area = w * h;
    double cell = area > 0 ? sqrt(area / (double)(n ? n : 1)) : (w > h ? w : h) / (n ? n : 1);
    if (tri > cell && isfinite(tri))
        cell = tri;
    if (!(cell > 0) || !isfinite(cell))
        cell = 1;
    double fx = ceil(w / cell), fy = ceil(h / cell);
    const double maxc = 2.0 * n + 16;
    if (fx < 1)
        fx = 1;
    if (fy < 1)
        fy = 1;
    while (fx * fy > maxc) { /* thin boxes: keep the cell count bounded */
        cell *= 1.5;
        fx = ceil(w / cell);
        fy = ceil(h / cell);
        fx = fx < 1 ? 1 : fx;
        fy = fy < 1 ? 1 : fy;
    }
    g->x0 = x0;
    g->y0 = y0;
    g->inv = 1 / cell;
    g->gx = (uint32_t)fx;
    g->gy = (uint32_t)fy;
    size_t cells = (size_t)g->gx * g->gy;
    if (cells > g->head_cap) {
        bake_free(g->head);
        g->head = bake__malloc(bake__mul_size(cells, sizeof *g->head));
        if (!g->head) {
            g->head_cap = 0;
            return 0;
        }
        g->head_cap = cells;
        for (size_t i = 0; i < cells; i++)
            g->head[i] = -1;
    } else {
        /* heads beyond the previous use were never set */
    }
    g->ncount = g->ucount = g->bcount = 0;
    return 1;
}

/* The larger side of a triangle's box. */
double lay_tri_side(const double *p)
{
    double mnx = p[0], mxx = p[0], mny = p[1], mxy = p[1];
    for (int k = 1; k < 3; k++) {
        mnx = p[2 * k] < mnx ? p[2 * k] : mnx;
        mxx = p[2 * k] > mxx ? p[2 * k] : mxx;
        mny = p[2 * k + 1] < mny ? p[2 * k + 1] : mny;
        mxy = p[2 * k + 1] > mxy ? p[2 * k + 1] : mxy;
    }
    return mxx - mnx > mxy - mny ? mxx - mnx : mxy - mny;
}

static void grid_range(const lay_grid *g, const double *t, uint32_t r[4])
{
    double mnx = t[0], mxx = t[0], mny = t[1], mxy = t[1];
    for (int k = 1; k < 3; k++) {
        mnx = t[2 * k] < mnx ? t[2 * k] : mnx;
        mxx = t[2 * k] > mxx ? t[2 * k] : mxx;
        mny = t[2 * k + 1] < mny ? t[2 * k + 1] : mny;
        mxy = t[2 * k + 1] > mxy ? t[2 * k + 1] : mxy;
    }
    double f[4] = {(mnx - g->x0) * g->inv, (mny - g->y0) * g->inv, (mxx - g->x0) * g->inv,
                   (mxy - g->y0) * g->inv};
    uint32_t lim[4] = {g->gx - 1, g->gy - 1, g->gx - 1, g->gy - 1};
    for (int i = 0; i < 4; i++) {
        double v = f[i];
        r[i] = v > 0 ? (v < (double)lim[i] ? (uint32_t)v : lim[i]) : 0;
    }
}

void lay_grid_insert(lay_grid *g, uint32_t t)
{
    const double *p = &g->loc[6 * (size_t)t];
    uint32_t r[4];
    grid_range(g, p, r);
    size_t cells = (size_t)(r[2] - r[0] + 1) * (r[3] - r[1] + 1);
    if (cells > GRID_BIG_CELLS) {
        if (!lay_grow_buf((void **)&g->big, &g->bcap, g->bcount + 1, sizeof *g->big)) {
            g->nomem = 1;
            return;
        }
        g->big[g->bcount++] = t;
        return;
    }
    if (!lay_grow_buf((void **)&g->node, &g->ncap, g->ncount + cells, sizeof *g->node) ||
        !lay_grow_buf((void **)&g->used, &g->ucap, g->ucount + cells, sizeof *g->used)) {
        g->nomem = 1;
        return;
    }
    for (uint32_t y = r[1]; y <= r[3]; y++)
        for (uint32_t x = r[0]; x <= r[2]; x++) {
            uint32_t cell = y * g->gx + x;
            if (g->head[cell] < 0)
                g->used[g->ucount++] = cell;
            g->node[g->ncount] = (lay_grid_node){t, g->head[cell], cell};
            g->head[cell] = (int32_t)g->ncount++;
        }
}

/* 1 when triangle t overlaps a triangle in the grid. */
int lay_grid_hit(const lay_grid *g, uint32_t t)
{
    const double *p = &g->loc[6 * (size_t)t];
    for (size_t i = 0; i < g->bcount; i++)
        if (tri_overlap(p, &g->loc[6 * (size_t)g->big[i]]))
            return 1;
    uint32_t r[4];
    grid_range(g, p, r);
    for (uint32_t y = r[1]; y <= r[3]; y++)
        for (uint32_t x = r[0]; x <= r[2]; x++)
            for (int32_t n = g->head[y * g->gx + x]; n >= 0; n = g->node[n].next)
                if (tri_overlap(p, &g->loc[6 * (size_t)g->node[n].tri]))
                    return 1;
    return 0;
}

void lay_grid_clear(lay_grid *g)
{
    for (size_t i = 0; i < g->ucount; i++)
        g->head[g->used[i]] = -1;
    g->ncount = g->ucount = g->bcount = 0;
}

void lay_grid_free(lay_grid *g)
{
    bake_free(g->head);
    bake_free(g->node);
    bake_free(g->used);
    bake_free(g->big);
}


lay_grid_mark lay_grid_mark_now(const lay_grid *g)
{
    return (lay_grid_mark){g->ncount, g->ucount, g->bcount};
}

void lay_grid_rollback(lay_grid *g, lay_grid_mark m)
{
    /* each insert pushed its node on its cell's list: pop them in reverse */
    for (size_t n = g->ncount; n-- > m.nodes;)
        g->head[g->node[n].cell] = g->node[n].next;
    g->ncount = m.nodes;
    g->ucount = m.used; /* the cells first used since the mark are empty again */
    g->bcount = m.big;
}
