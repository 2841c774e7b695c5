/* charts.c — the layout's charts: which triangles are laid out together.
 *
 * 1. Mesh UV charts (when a UV set is given). A triangle's UVs are usable when
 *    they are finite and have area, and so does the triangle in 3D. UV islands
 *    are the triangles joined across welded edges (two faces) whose UVs agree
 *    at both ends. Inside each island, charts grow breadth-first from the
 *    lowest unassigned triangle: a neighbour across such an edge joins when
 *    its UV winding is the seed's and its UV triangle does not overlap any
 *    triangle already in the chart (a uniform grid over the island's UV box
 *    finds the candidates, so a chart costs O(its size)). Mirrored halves that
 *    share a UV region so split into two charts (their windings differ), and a
 *    region used twice with the same winding is cut where it would overlap.
 *    A chart whose own stretch varies too much for uniform texel density
 *    (per-triangle density beyond LAY_UV_MAX_DEV of its mean, or a spread over
 *    LAY_UV_MAX_CV) gives its triangles back to step 2.
 * 2. Surface charts for every triangle still without one. Phase one grows
 *    breadth-first over consistently oriented welded edges while a face's
 *    normal stays within LAY_CONE_DEG of the chart's running (area-weighted)
 *    mean normal and of the seed's (the running mean alone drifts along a
 *    tube: phase one would then sweep far more faces than phase two keeps,
 *    and every chart would cost that again). Phase two projects the candidates onto the plane of the final
 *    mean normal and grows again from the seed, accepting a face only when it
 *    is still within the cone of that normal (so it cannot flip) and does not
 *    overlap the faces accepted before it; the rest go back for later charts.
 *    A chart is edge-connected, so it is one island in the validator's sense.
 *    A chart that fills less than LAY_COMPACT_MIN of its tightest box (a ring
 *    or a C: the faces within the cone round the top of a torus) is taken
 *    back and grown again from its seed within half its reach (centroid
 *    distance), up to LAY_RING_RETRIES times: packed, its hole would count as
 *    full (Duck 66 -> 69%, bunny 67 -> 69%, truck 66 -> 74%, a 1M UV torus
 *    49 -> 63%, for 1.3x the charts).
 *    Faces without area (3D-degenerate) join any neighbouring chart unchecked
 *    (their UV triangle has no interior, it cannot overlap) and become charts of
 *    their own only when nothing else is left.
 *
 * Everything runs in triangle order on one thread: the result is determined by
 * the input alone. The corner coordinates each chart is checked in are left in
 * c->loc (mesh UVs or the projection); flatten.c normalises them.
 */
#include "layout_internal.h"

#include <math.h>
#include <string.h>

/* --- helpers ------------------------------------------------------------ */

/* The other half-edge of h's edge when it has exactly two faces, else LAY_NONE. */
uint32_t lay_mate(const lay_ctx *c, uint32_t h)
{
    uint32_t e = c->edges->he_edge[h];
    if (e == BAKE_NO_EDGE || bake__edge_faces(c->edges, e) != 2)
        return LAY_NONE;
    const uint32_t *he = &c->edges->he[c->edges->first[e]];
    return he[0] == h ? he[1] : he[0];
}

static uint32_t wid(const lay_ctx *c, uint32_t t, uint32_t k)
{
    return c->weld->remap[c->mesh->indices[3 * (size_t)t + k]];
}

/* Whether h and its mate h2 run the shared edge in opposite directions
 * (consistently oriented faces). */
static int opposite(const lay_ctx *c, uint32_t h, uint32_t h2)
{
    return wid(c, h2 / 3, h2 % 3) == wid(c, h / 3, (h % 3 + 1) % 3);
}

/* 1 when the UVs of h's two ends equal those of its mate's at the same welded vertices. */
static int same_uv_edge(const lay_ctx *c, uint32_t h, uint32_t h2)
{
    const uint32_t *I = c->mesh->indices;
    const float *U = c->uv;
    uint32_t t = h / 3, k = h % 3, t2 = h2 / 3, k2 = h2 % 3;
    uint32_t a0 = I[3 * (size_t)t + k], a1 = I[3 * (size_t)t + (k + 1) % 3];
    uint32_t b0 = I[3 * (size_t)t2 + k2], b1 = I[3 * (size_t)t2 + (k2 + 1) % 3];
    if (!opposite(c, h, h2)) { /* same direction: b0 pairs a0 */
        uint32_t x = b0;
        b0 = b1;
        b1 = x;
    }
    /* now b1 is at a0's welded vertex and b0 at a1's */
    return U[2 * (size_t)a0] == U[2 * (size_t)b1] && U[2 * (size_t)a0 + 1] == U[2 * (size_t)b1 + 1] &&
           U[2 * (size_t)a1] == U[2 * (size_t)b0] && U[2 * (size_t)a1 + 1] == U[2 * (size_t)b0 + 1];
}

static double loc_area2(const lay_ctx *c, uint32_t t)
{
    const double *p = &c->loc[6 * (size_t)t];
    return bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]);
}

static bake_result add_chart(lay_ctx *c, uint32_t from_uv, uint32_t *id)
{
    if (c->chart_count == c->chart_cap) {
        size_t cap = c->chart_cap;
        if (!lay_grow_buf((void **)&c->charts, &cap, (size_t)c->chart_count + 1, sizeof *c->charts))
            return BAKE_ERR_NOMEM;
        c->chart_cap = (uint32_t)(cap > UINT32_MAX ? UINT32_MAX : cap);
    }
    lay_chart *ch = &c->charts[c->chart_count];
    memset(ch, 0, sizeof *ch);
    ch->from_uv = from_uv;
    *id = c->chart_count++;
    return BAKE_OK;
}

/* --- the flood fill every chart grows by -------------------------------- */

/* Whether the triangle t2 across half-edge h (its mate h2) joins; when it does,
 * the callback has marked it (so it is not offered again). */
typedef int (*take_fn)(lay_ctx *c, void *ctx, uint32_t h, uint32_t h2, uint32_t t2);

/* Breadth-first from queue[0..qn) across two-face edges: each neighbour that
 * take() accepts is appended. Returns the new length. */
static uint32_t flood(lay_ctx *c, uint32_t *queue, uint32_t qn, take_fn take, void *ctx)
{
    for (uint32_t qi = 0; qi < qn; qi++) {
        const uint32_t t = queue[qi];
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t h = 3 * t + k, h2 = lay_mate(c, h);
            if (h2 != LAY_NONE && take(c, ctx, h, h2, h2 / 3))
                queue[qn++] = h2 / 3;
        }
    }
    return qn;
}

/* --- 1. mesh UV charts -------------------------------------------------- */

/* A mesh UV chart's neighbour joins across a UV-continuous edge when it has
 * usable UVs wound as the seed's and overlaps nothing in the chart. */
typedef struct uv_grow {
    lay_grid *g;
    uint32_t id;
    int sign;
} uv_grow;

static int take_uv(lay_ctx *c, void *ctx, uint32_t h, uint32_t h2, uint32_t t2)
{
    uv_grow *u = ctx;
    if (c->tri_chart[t2] != LAY_NONE || !c->uv_ok[t2] || !same_uv_edge(c, h, h2))
        return 0;
    if ((loc_area2(c, t2) > 0 ? 1 : -1) != u->sign || lay_grid_hit(u->g, t2))
        return 0;
    c->tri_chart[t2] = u->id;
    lay_grid_insert(u->g, t2);
    return 1;
}

static bake_result uv_charts(lay_ctx *c, uint32_t *queue, uint32_t *tmp, lay_grid *g)
{
    const uint32_t T = c->T;
    const uint32_t *I = c->mesh->indices;
    for (uint32_t t = 0; t < T; t++)
        if (c->uv_ok[t])
            for (int k = 0; k < 3; k++) {
                const float *u = &c->uv[2 * (size_t)I[3 * (size_t)t + k]];
                c->loc[6 * (size_t)t + 2 * k] = u[0];
                c->loc[6 * (size_t)t + 2 * k + 1] = u[1];
            }
    /* islands: union-find over UV-continuous edges (parent in queue, reused) */
    uint32_t *parent = queue;
    for (uint32_t t = 0; t < T; t++)
        parent[t] = t;
    for (uint32_t h = 0; h < 3 * T; h++) {
        uint32_t t = h / 3;
        if (!c->uv_ok[t])
            continue;
        uint32_t h2 = lay_mate(c, h);
        if (h2 == LAY_NONE || h2 < h || !c->uv_ok[h2 / 3] || !same_uv_edge(c, h, h2))
            continue;
        bake__uf_union(parent, t, h2 / 3);
    }
    /* members of each island, by root (the lowest triangle): counting sort into tmp */
    uint32_t *start = bake__calloc((size_t)T + 1, sizeof *start);
    if (!start)
        return BAKE_ERR_NOMEM;
    for (uint32_t t = 0; t < T; t++)
        if (c->uv_ok[t])
            start[bake__uf_find(parent, t) + 1]++;
    for (uint32_t t = 0; t < T; t++)
        start[t + 1] += start[t];
    uint32_t *fill = bake__malloc(bake__mul_size(T ? T : 1, sizeof *fill));
    if (!fill) {
        bake_free(start);
        return BAKE_ERR_NOMEM;
    }
    memcpy(fill, start, (size_t)T * sizeof *fill);
    for (uint32_t t = 0; t < T; t++)
        if (c->uv_ok[t])
            tmp[fill[bake__uf_find(parent, t)]++] = t;
    bake_free(fill);

    bake_result res = BAKE_OK;
    for (uint32_t root = 0; root < T && res == BAKE_OK; root++) {
        uint32_t b = start[root], n = start[root + 1] - b;
        if (!n)
            continue;
        const uint32_t *mem = &tmp[b];
        double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, side = 0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = &c->loc[6 * (size_t)mem[i]];
            side += lay_tri_side(p);
            for (int k = 0; k < 3; k++) {
                x0 = p[2 * k] < x0 ? p[2 * k] : x0;
                x1 = p[2 * k] > x1 ? p[2 * k] : x1;
                y0 = p[2 * k + 1] < y0 ? p[2 * k + 1] : y0;
                y1 = p[2 * k + 1] > y1 ? p[2 * k + 1] : y1;
            }
        }
        if (!lay_grid_setup(g, x0, y0, x1, y1, n, side / n)) {
            res = BAKE_ERR_NOMEM;
            break;
        }
        for (uint32_t i = 0; i < n && res == BAKE_OK; i++) {
            uint32_t seed = mem[i];
            if (c->tri_chart[seed] != LAY_NONE || !c->uv_ok[seed])
                continue;
            uint32_t id;
            if ((res = add_chart(c, 1, &id)) != BAKE_OK)
                break;
            const int sign = loc_area2(c, seed) > 0 ? 1 : -1;
            uint32_t qn = 0;
            /* the queue's array is the union-find's: the islands are listed in tmp
             * already, so parent is no longer needed */
            queue[qn++] = seed;
            c->tri_chart[seed] = id;
            lay_grid_insert(g, seed);
            uv_grow ug = {g, id, sign};
            qn = flood(c, queue, qn, take_uv, &ug);
            lay_grid_clear(g);
            if (g->nomem) {
                res = BAKE_ERR_NOMEM;
                break;
            }
            /* density spread inside the chart */
            double wa = 0, ua = 0;
            for (uint32_t q = 0; q < qn; q++) {
                wa += c->world_area[queue[q]];
                ua += 0.5 * fabs(loc_area2(c, queue[q]));
            }
            double mean = sqrt(ua / wa), maxdev = 0, var = 0;
            for (uint32_t q = 0; q < qn; q++) {
                uint32_t t = queue[q];
                double r = sqrt(0.5 * fabs(loc_area2(c, t)) / c->world_area[t]) / mean - 1;
                maxdev = fabs(r) > maxdev ? fabs(r) : maxdev;
                var += r * r;
            }
            double cv = sqrt(var / qn);
            if (!(maxdev <= LAY_UV_MAX_DEV) || !(cv <= LAY_UV_MAX_CV)) {
                /* back to the surface: never a UV chart again */
                for (uint32_t q = 0; q < qn; q++) {
                    c->tri_chart[queue[q]] = LAY_NONE;
                    c->uv_ok[queue[q]] = 0;
                }
                c->chart_count--;
                continue;
            }
            c->charts[id].world_area = wa;
        }
    }
    bake_free(start);
    return res;
}

/* --- 2. surface charts -------------------------------------------------- */

void lay_tri_normal(const lay_ctx *c, uint32_t t, double n[3])
{
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    const float *P = c->mesh->positions;
    const float *a = &P[3 * (size_t)i[0]], *b = &P[3 * (size_t)i[1]], *d = &P[3 * (size_t)i[2]];
    double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double e2[3] = {(double)d[0] - a[0], (double)d[1] - a[1], (double)d[2] - a[2]};
    n[0] = 0.5 * (e1[1] * e2[2] - e1[2] * e2[1]);
    n[1] = 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]);
    n[2] = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
}

void lay_project(lay_ctx *c, uint32_t t, const double e1[3], const double e2[3])
{
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    const float *P = c->mesh->positions;
    for (int k = 0; k < 3; k++) {
        const float *p = &P[3 * (size_t)i[k]];
        c->loc[6 * (size_t)t + 2 * k] = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
        c->loc[6 * (size_t)t + 2 * k + 1] = e2[0] * p[0] + e2[1] * p[1] + e2[2] * p[2];
    }
}

static int in_pool(const lay_ctx *c, uint32_t t)
{
    return c->tri_chart[t] == LAY_NONE && !lay_skipped(c, t);
}

static void centroid(const lay_ctx *c, uint32_t t, double m[3])
{
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    const float *P = c->mesh->positions;
    for (int k = 0; k < 3; k++)
        m[k] = ((double)P[3 * (size_t)i[0] + k] + P[3 * (size_t)i[1] + k] + P[3 * (size_t)i[2] + k]) / 3;
}

/* How much of its tightest box (of 16 directions) the projected triangles
 * list[0..n) fill: a ring or a C of faces fills little of any box; a strip in
 * any direction fills most of one. */
static double fill_of(const lay_ctx *c, const uint32_t *list, uint32_t n)
{
    double best = INFINITY, pa = 0;
    for (uint32_t q = 0; q < n; q++)
        pa += 0.5 * fabs(loc_area2(c, list[q]));
    for (int dir = 0; dir < 16; dir++) {
        const double ang = dir * 3.14159265358979323846 / 32, cx = cos(ang), sy = sin(ang);
        double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
        for (uint32_t q = 0; q < n; q++) {
            const double *p = &c->loc[6 * (size_t)list[q]];
            for (int k = 0; k < 3; k++) {
                double u = p[2 * k] * cx + p[2 * k + 1] * sy, v = -p[2 * k] * sy + p[2 * k + 1] * cx;
                u0 = u < u0 ? u : u0;
                u1 = u > u1 ? u : u1;
                v0 = v < v0 ? v : v0;
                v1 = v > v1 ? v : v1;
            }
        }
        double area = (u1 - u0) * (v1 - v0);
        best = area < best ? area : best;
    }
    return best > 0 ? pa / best : 1;
}

/* What a surface chart's two floods share (see surface_chart). */
typedef struct surf_grow {
    const double *c0;  /* the seed's centroid */
    double r2max;      /* the reach (squared centroid distance) */
    double cosc;       /* the cone's cosine */
    double N[3];       /* phase one: the running area-weighted normal */
    double n0[3];      /* the seed's unit normal */
    uint32_t *mark, cand, taken;
    double far2;       /* the largest squared centroid distance taken */
    lay_grid *g;       /* phase two: the overlap grid, the plane's normal, the chart */
    const double *nz;
    uint32_t id;
    double wa;         /* phase two: the chart's world area */
} surf_grow;

static double centroid_d2(const lay_ctx *c, uint32_t t, const double *c0)
{
    double ct[3];
    centroid(c, t, ct);
    return (ct[0] - c0[0]) * (ct[0] - c0[0]) + (ct[1] - c0[1]) * (ct[1] - c0[1]) + (ct[2] - c0[2]) * (ct[2] - c0[2]);
}

/* Phase one: a pool face across a consistently oriented edge, within reach and
 * within the cones of the running mean normal and the seed's. */
static int take_candidate(lay_ctx *c, void *ctx, uint32_t h, uint32_t h2, uint32_t t2)
{
    surf_grow *s = ctx;
    if (s->mark[t2] == s->cand || !in_pool(c, t2) || !opposite(c, h, h2))
        return 0;
    double d2 = centroid_d2(c, t2, s->c0);
    if (d2 > s->r2max)
        return 0;
    if (!c->degenerate[t2]) {
        double n[3], *N = s->N;
        const double *n0 = s->n0;
        lay_tri_normal(c, t2, n);
        double ln = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        double dot = (n[0] * N[0] + n[1] * N[1] + n[2] * N[2]) / (ln * c->world_area[t2]);
        double dot0 = (n[0] * n0[0] + n[1] * n0[1] + n[2] * n0[2]) / c->world_area[t2];
        if (!(dot >= s->cosc) || !(dot0 >= s->cosc))
            return 0;
        N[0] += n[0];
        N[1] += n[1];
        N[2] += n[2];
    }
    s->mark[t2] = s->cand;
    s->far2 = d2 > s->far2 ? d2 : s->far2;
    return 1;
}

/* Phase two: a candidate across a consistently oriented edge, within the cone
 * of the final plane, wound as the surface there and overlapping nothing taken. */
static int take_accepted(lay_ctx *c, void *ctx, uint32_t h, uint32_t h2, uint32_t t2)
{
    surf_grow *s = ctx;
    if (s->mark[t2] != s->cand || !opposite(c, h, h2))
        return 0;
    if (!c->degenerate[t2]) {
        double n[3];
        const double *nz = s->nz;
        lay_tri_normal(c, t2, n);
        double dot = (n[0] * nz[0] + n[1] * nz[1] + n[2] * nz[2]) / c->world_area[t2];
        if (!(dot >= s->cosc) || !(loc_area2(c, t2) > 0) || lay_grid_hit(s->g, t2))
            return 0;
        lay_grid_insert(s->g, t2);
    }
    s->mark[t2] = s->taken;
    c->tri_chart[t2] = s->id;
    s->wa += c->world_area[t2];
    double d2 = centroid_d2(c, t2, s->c0);
    s->far2 = d2 > s->far2 ? d2 : s->far2;
    /* the accepted list grows behind the read position; phase one's entries it
     * overwrites were all marked (cand or taken) already */
    return 1;
}

/* Grows one surface chart from seed (see the top), its faces' centroids within
 * sqrt(r2max) of the seed's. *compact gets how much of its tightest box (of 16
 * directions) it fills (a ring or a C of faces, which packs as badly as its
 * whole box, fills little), *far2 the largest
 * squared distance of a face's centroid from the seed's, *count its faces
 * (queue[0..count)). With may_retry, candidates that already fill too little
 * make no chart (*count 0): the caller tries again within a smaller reach. */
static bake_result surface_chart(lay_ctx *c, uint32_t seed, uint32_t *queue, uint32_t *mark,
                                 uint32_t stamp, lay_grid *g, double r2max, int may_retry,
                                 double *compact, double *far2, uint32_t *count)
{
    const double cosc = cos(LAY_CONE_DEG * 3.14159265358979323846 / 180);
    double N[3], n0[3], c0[3];
    lay_tri_normal(c, seed, N);
    centroid(c, seed, c0);
    *far2 = 0;
    const double l0 = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int k = 0; k < 3; k++)
        n0[k] = l0 > 0 ? N[k] / l0 : 0;
    /* phase one: candidates within the cone of the running mean normal */
    uint32_t qn = 0;
    queue[qn++] = seed;
    mark[seed] = stamp;
    surf_grow sg = {.c0 = c0, .r2max = r2max, .cosc = cosc, .mark = mark, .cand = stamp};
    memcpy(sg.N, N, sizeof N);
    memcpy(sg.n0, n0, sizeof n0);
    qn = flood(c, queue, qn, take_candidate, &sg);
    memcpy(N, sg.N, sizeof N);
    const double far1 = sg.far2;
    double ln = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    double nz[3] = {0, 0, 1};
    if (ln > 0 && isfinite(ln)) {
        nz[0] = N[0] / ln;
        nz[1] = N[1] / ln;
        nz[2] = N[2] / ln;
    }
    double e1[3], e2[3];
    lay_plane_basis(nz, e1, e2);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, side = 0;
    for (uint32_t q = 0; q < qn; q++) {
        uint32_t t = queue[q];
        lay_project(c, t, e1, e2);
        const double *p = &c->loc[6 * (size_t)t];
        side += lay_tri_side(p);
        for (int k = 0; k < 3; k++) {
            x0 = p[2 * k] < x0 ? p[2 * k] : x0;
            x1 = p[2 * k] > x1 ? p[2 * k] : x1;
            y0 = p[2 * k + 1] < y0 ? p[2 * k + 1] : y0;
            y1 = p[2 * k + 1] > y1 ? p[2 * k + 1] : y1;
        }
    }
    *count = 0;
    if (may_retry && far1 > 0 && (*compact = fill_of(c, queue, qn)) < LAY_COMPACT_MIN) {
        *far2 = far1; /* a ring already: no phase two */
        return BAKE_OK;
    }
    if (!lay_grid_setup(g, x0, y0, x1, y1, qn, side / qn))
        return BAKE_ERR_NOMEM;
    uint32_t id;
    bake_result res = add_chart(c, 0, &id);
    if (res != BAKE_OK)
        return res;
    memcpy(c->charts[id].n, nz, sizeof nz);
    /* phase two: from the seed again, in the final plane, without overlap */
    const uint32_t taken = stamp + 1;
    uint32_t an = 0;
    queue[an++] = seed;
    mark[seed] = taken;
    c->tri_chart[seed] = id;
    if (!c->degenerate[seed])
        lay_grid_insert(g, seed);
    /* queue[0..an) are accepted; phase one's list beyond is no longer needed */
    sg.g = g;
    sg.nz = nz;
    sg.taken = taken;
    sg.id = id;
    sg.wa = c->world_area[seed];
    sg.far2 = 0;
    an = flood(c, queue, an, take_accepted, &sg);
    const double wa = sg.wa;
    *far2 = sg.far2;
    lay_grid_clear(g);
    c->charts[id].world_area = wa;
    *compact = fill_of(c, queue, an);
    *count = an;
    return g->nomem ? BAKE_ERR_NOMEM : BAKE_OK;
}

/* Takes the last chart back: its faces (queue[0..n), as surface_chart left
 * them) return to the pool. */
static void drop_chart(lay_ctx *c, const uint32_t *queue, uint32_t n)
{
    for (uint32_t q = 0; q < n; q++)
        c->tri_chart[queue[q]] = LAY_NONE;
    c->chart_count--;
}

bake_result lay_charts(lay_ctx *c)
{
    const uint32_t T = c->T;
    uint32_t *queue = bake__malloc(bake__mul_size(T ? T : 1, sizeof *queue));
    uint32_t *tmp = bake__malloc(bake__mul_size(T ? T : 1, sizeof *tmp));
    lay_grid g;
    memset(&g, 0, sizeof g);
    g.loc = c->loc;
    bake_result res = BAKE_ERR_NOMEM;
    if (!queue || !tmp)
        goto done;
    for (uint32_t t = 0; t < T; t++)
        c->tri_chart[t] = LAY_NONE;
    if (c->uv && (res = uv_charts(c, queue, tmp, &g)) != BAKE_OK)
        goto done;
    c->charts_from_uv_count = c->chart_count;
    /* tmp becomes the phase marks: 0 is no stamp */
    uint32_t *mark = tmp;
    memset(mark, 0, (size_t)T * sizeof *mark);
    uint32_t stamp = 1;
    res = BAKE_OK;
    for (int pass = 0; pass < 2 && res == BAKE_OK; pass++)
        for (uint32_t t = 0; t < T && res == BAKE_OK; t++) {
            if (!in_pool(c, t) || (pass == 0 && c->degenerate[t]))
                continue;
            if (stamp > UINT32_MAX - 2) {
                memset(mark, 0, (size_t)T * sizeof *mark);
                stamp = 1;
            }
            /* a ring or a C (the faces within the cone round the top of a torus) is
             * grown again within half its reach until it is compact */
            double r2 = INFINITY, far2, compact;
            uint32_t n;
            for (int attempt = 0;; attempt++) {
                const int last = attempt == LAY_RING_RETRIES;
                res = surface_chart(c, t, queue, mark, stamp, &g, r2, !last, &compact, &far2, &n);
                stamp += 2;
                if (res != BAKE_OK || (n && (compact >= LAY_COMPACT_MIN || last || !(far2 > 0))))
                    break;
                if (n)
                    drop_chart(c, queue, n);
                r2 = far2 / 4;
                if (stamp > UINT32_MAX - 2) {
                    memset(mark, 0, (size_t)T * sizeof *mark);
                    stamp = 1;
                }
            }
        }
done:
    lay_grid_free(&g);
    bake_free(queue);
    bake_free(tmp);
    return res;
}

bake_result lay_order(lay_ctx *c)
{
    const uint32_t C = c->chart_count;
    uint32_t *fill = bake__calloc((size_t)C + 1, sizeof *fill);
    if (!fill)
        return BAKE_ERR_NOMEM;
    for (uint32_t t = 0; t < c->T; t++)
        if (c->tri_chart[t] != LAY_NONE)
            fill[c->tri_chart[t] + 1]++;
    for (uint32_t i = 0; i < C; i++) {
        fill[i + 1] += fill[i];
        c->charts[i].first = fill[i];
        c->charts[i].count = fill[i + 1] - fill[i];
    }
    c->laid_count = fill[C];
    for (uint32_t t = 0; t < c->T; t++)
        if (c->tri_chart[t] != LAY_NONE)
            c->order[fill[c->tri_chart[t]]++] = t;
    bake_free(fill);
    return BAKE_OK;
}
