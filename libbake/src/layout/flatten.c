/* flatten.c — from the charts' corner coordinates (mesh UVs or the plane
 * projection charts.c left in c->loc) to charts ready to pack:
 *
 *  1. a chart wound clockwise is mirrored (x -> -x), so every chart is wound
 *     counter-clockwise like the surface (no flipped triangles in the layout);
 *  2. it is scaled by sqrt(world area / local area): local units become world
 *     units and every chart has the same texel density at one global scale;
 *  3. it is rotated to its minimum-area bounding box: the box of a convex
 *     polygon has a side on one of its edges (Freeman and Shapira, CACM 18(7),
 *     1975), so every edge direction of the convex hull (Andrew's monotone
 *     chain) is tried, then turned upright-or-flat so that w >= h, and moved
 *     so that its box is [0,w] x [0,h].
 * Charts are independent: two threads split them (bake__run2) with the same result.
 */
#include "layout_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void lay_plane_basis(const double n[3], double e1[3], double e2[3])
{
    /* e1 = the unit vector orthogonal to n in the plane of n and the axis n is
     * least aligned with; e2 = n x e1 (so (e1, e2, n) is right-handed and a
     * counter-clockwise face seen from n stays counter-clockwise) */
    double ax = fabs(n[0]), ay = fabs(n[1]), az = fabs(n[2]);
    double a[3] = {0, 0, 0};
    if (ax <= ay && ax <= az)
        a[0] = 1;
    else if (ay <= az)
        a[1] = 1;
    else
        a[2] = 1;
    double d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    e1[0] = a[0] - d * n[0];
    e1[1] = a[1] - d * n[1];
    e1[2] = a[2] - d * n[2];
    double l = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    e1[0] /= l;
    e1[1] /= l;
    e1[2] /= l;
    e2[0] = n[1] * e1[2] - n[2] * e1[1];
    e2[1] = n[2] * e1[0] - n[0] * e1[2];
    e2[2] = n[0] * e1[1] - n[1] * e1[0];
}

typedef struct pt2 {
    double x, y;
} pt2;

static int cmp_pt(const void *a, const void *b)
{
    const pt2 *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->y > q->y) - (p->y < q->y);
}

/* Andrew's monotone chain over p[0..n) (sorted here); the hull, counter-clockwise
 * without collinear points, into h; returns its size. h needs n + 1 slots. */
static uint32_t hull(pt2 *p, uint32_t n, pt2 *h)
{
    qsort(p, n, sizeof *p, cmp_pt);
    uint32_t k = 0;
    for (uint32_t i = 0; i < n; i++) {
        while (k >= 2 && bake__orient2(h[k - 2].x, h[k - 2].y, h[k - 1].x, h[k - 1].y, p[i].x, p[i].y) <= 0)
            k--;
        h[k++] = p[i];
    }
    for (uint32_t i = n - 1, lo = k + 1; i-- > 0;) {
        while (k >= lo && bake__orient2(h[k - 2].x, h[k - 2].y, h[k - 1].x, h[k - 1].y, p[i].x, p[i].y) <= 0)
            k--;
        h[k++] = p[i];
    }
    return k > 1 ? k - 1 : k;
}

/* Edges tried at most (hulls of huge round charts): evenly spaced among them. */
#define HULL_EDGES_MAX 256

typedef struct norm_job {
    lay_ctx *c;
    uint32_t max_count;
    int nomem[2];
} norm_job;

static void normalise_chart(lay_ctx *c, lay_chart *ch, pt2 *pts, pt2 *hl)
{
    const uint32_t *tri = &c->order[ch->first];
    double ua = 0;
    for (uint32_t i = 0; i < ch->count; i++) {
        const double *p = &c->loc[6 * (size_t)tri[i]];
        ua += 0.5 * bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]);
    }
    const double mirror = ua < 0 ? -1 : 1;
    ua = fabs(ua);
    const double k = ua > 0 && ch->world_area > 0 ? sqrt(ch->world_area / ua) : 1;
    uint32_t n = 0;
    for (uint32_t i = 0; i < ch->count; i++) {
        double *p = &c->loc[6 * (size_t)tri[i]];
        for (int j = 0; j < 3; j++) {
            p[2 * j] *= mirror * k;
            p[2 * j + 1] *= k;
            pts[n++] = (pt2){p[2 * j], p[2 * j + 1]};
        }
    }
    ch->uv_area = ua * k * k;
    uint32_t hn = hull(pts, n, hl);
    /* best edge direction (dx, dy): the box in the frame (d, perp d) */
    double bdx = 1, bdy = 0, best = INFINITY;
    uint32_t step = hn > HULL_EDGES_MAX ? hn / HULL_EDGES_MAX : 1;
    for (uint32_t e = 0; e < hn && hn >= 2; e += step) {
        pt2 a = hl[e], b = hl[(e + 1) % hn];
        double dx = b.x - a.x, dy = b.y - a.y, l = sqrt(dx * dx + dy * dy);
        if (!(l > 0))
            continue;
        dx /= l;
        dy /= l;
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        for (uint32_t i = 0; i < hn; i++) {
            double u = hl[i].x * dx + hl[i].y * dy, v = -hl[i].x * dy + hl[i].y * dx;
            x0 = u < x0 ? u : x0;
            x1 = u > x1 ? u : x1;
            y0 = v < y0 ? v : y0;
            y1 = v > y1 ? v : y1;
        }
        double area = (x1 - x0) * (y1 - y0);
        if (area < best) {
            best = area;
            bdx = dx;
            bdy = dy;
        }
    }
    /* rotate (a rotation keeps the winding), then lay it flat: w >= h */
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (uint32_t i = 0; i < ch->count; i++) {
        double *p = &c->loc[6 * (size_t)tri[i]];
        for (int j = 0; j < 3; j++) {
            double u = p[2 * j] * bdx + p[2 * j + 1] * bdy, v = -p[2 * j] * bdy + p[2 * j + 1] * bdx;
            p[2 * j] = u;
            p[2 * j + 1] = v;
            x0 = u < x0 ? u : x0;
            x1 = u > x1 ? u : x1;
            y0 = v < y0 ? v : y0;
            y1 = v > y1 ? v : y1;
        }
    }
    const int turn = (y1 - y0) > (x1 - x0);
    for (uint32_t i = 0; i < ch->count; i++) {
        double *p = &c->loc[6 * (size_t)tri[i]];
        for (int j = 0; j < 3; j++) {
            double u = p[2 * j] - x0, v = p[2 * j + 1] - y0;
            if (turn) { /* (u, v) -> (h - v, u): a quarter turn counter-clockwise */
                p[2 * j] = (y1 - y0) - v;
                p[2 * j + 1] = u;
            } else {
                p[2 * j] = u;
                p[2 * j + 1] = v;
            }
        }
    }
    ch->w = turn ? y1 - y0 : x1 - x0;
    ch->h = turn ? x1 - x0 : y1 - y0;
}

static void normalise_part(void *ctx, uint32_t part)
{
    norm_job *j = ctx;
    lay_ctx *c = j->c;
    pt2 *pts = bake__malloc(bake__mul_size(3 * (size_t)j->max_count + 1, sizeof *pts));
    pt2 *hl = bake__malloc(bake__mul_size(3 * (size_t)j->max_count + 2, sizeof *hl));
    if (!pts || !hl) {
        j->nomem[part] = 1;
    } else {
        /* split by triangles, not charts, so one huge chart does not leave a thread idle */
        size_t half = c->laid_count / 2, at = 0;
        for (uint32_t i = 0; i < c->chart_count; i++) {
            int mine = (at < half) == (part == 0);
            at += c->charts[i].count;
            if (mine)
                normalise_chart(c, &c->charts[i], pts, hl);
        }
    }
    bake_free(pts);
    bake_free(hl);
}

bake_result lay_normalise(lay_ctx *c)
{
    norm_job j = {c, 0, {0, 0}};
    for (uint32_t i = 0; i < c->chart_count; i++)
        j.max_count = c->charts[i].count > j.max_count ? c->charts[i].count : j.max_count;
    bake__run2(normalise_part, &j, c->laid_count >= 4096 ? 2 : 1);
    return j.nomem[0] || j.nomem[1] ? BAKE_ERR_NOMEM : BAKE_OK;
}

/* Whether half-edge h (in chart ch) has its neighbour across in the same chart
 * with the same two corner points. */
static int inner_edge(const lay_ctx *c, uint32_t h)
{
    uint32_t e = c->edges->he_edge[h];
    if (e == BAKE_NO_EDGE || bake__edge_faces(c->edges, e) != 2)
        return 0;
    const uint32_t *he = &c->edges->he[c->edges->first[e]];
    uint32_t h2 = he[0] == h ? he[1] : he[0], t = h / 3, t2 = h2 / 3;
    if (c->tri_chart[t2] != c->tri_chart[t])
        return 0;
    const double *p = &c->loc[6 * (size_t)t], *q = &c->loc[6 * (size_t)t2];
    uint32_t a = h % 3, b = (a + 1) % 3, a2 = h2 % 3, b2 = (a2 + 1) % 3;
    int same = p[2 * a] == q[2 * a2] && p[2 * a + 1] == q[2 * a2 + 1] && p[2 * b] == q[2 * b2] &&
               p[2 * b + 1] == q[2 * b2 + 1];
    int swapped = p[2 * a] == q[2 * b2] && p[2 * a + 1] == q[2 * b2 + 1] && p[2 * b] == q[2 * a2] &&
                  p[2 * b + 1] == q[2 * a2 + 1];
    return same || swapped;
}

bake_result lay_outline(lay_ctx *c)
{
    const uint32_t C = c->chart_count;
    c->seg_first = bake__malloc(bake__mul_size((size_t)C + 1, sizeof *c->seg_first));
    if (!c->seg_first)
        return BAKE_ERR_NOMEM;
    size_t n = 0;
    for (uint32_t i = 0; i < C; i++) {
        c->seg_first[i] = (uint32_t)n;
        const lay_chart *ch = &c->charts[i];
        for (uint32_t m = 0; m < ch->count; m++) {
            uint32_t t = c->order[ch->first + m];
            for (uint32_t k = 0; k < 3; k++)
                n += !inner_edge(c, 3 * t + k);
        }
    }
    c->seg_first[C] = (uint32_t)n;
    c->seg = bake__alloc_large(n ? n : 1, 4 * sizeof *c->seg);
    if (!c->seg)
        return BAKE_ERR_NOMEM;
    n = 0;
    for (uint32_t i = 0; i < C; i++) {
        const lay_chart *ch = &c->charts[i];
        for (uint32_t m = 0; m < ch->count; m++) {
            uint32_t t = c->order[ch->first + m];
            const double *p = &c->loc[6 * (size_t)t];
            for (uint32_t k = 0; k < 3; k++)
                if (!inner_edge(c, 3 * t + k)) {
                    uint32_t k1 = (k + 1) % 3;
                    double *s = &c->seg[4 * n++];
                    s[0] = p[2 * k];
                    s[1] = p[2 * k + 1];
                    s[2] = p[2 * k1];
                    s[3] = p[2 * k1 + 1];
                }
        }
    }
    return BAKE_OK;
}
