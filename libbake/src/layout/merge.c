/* merge.c — fewer charts (every chart border is a fur seam): after charts.c, a
 * chart joins a neighbouring surface chart when the union still flattens within
 * the bound the surface charts are grown with.
 *
 * Hosts are the surface charts, largest first (then by index). A host takes, one
 * after the other, the charts across its border that are no larger than it and
 * have not been hosts themselves (then the charts across theirs, as it grows): a
 * guest's triangles are projected onto the host's plane, and the guest joins
 * when every one of its faces with area
 *  - has its normal within LAY_CONE_DEG of the host's plane normal (so the
 *    density of the projection varies as little as in a grown chart),
 *  - keeps its winding there (cannot flip), and
 *  - does not overlap the host's faces or the guest's others (overlap_grid.c),
 * and the union still fills at least LAY_MERGE_FILL of its tightest box (of 16
 * directions, as charts.c measures rings), or as much as the host did alone.
 * A guest of one face that fails the cone may instead be unfolded about its one
 * edge on the host's border (hinge(): nearly isometric, at any fold angle: a
 * low-poly mesh's lone faces and a scan's spikes), when that does not overlap.
 * Otherwise the guest keeps its own coordinates. Small guests (a scan's noisy
 * faces) may lean further (LAY_MERGE_SMALL_CONE_DEG); a host takes larger ones
 * only up to LAY_MERGE_SHARE of the surface (layout_internal.h).
 * Then the ears: a face with two edges on another surface chart's border goes
 * to that chart when it passes the same tests (LAY_EAR_PASSES sweeps); the
 * chart it leaves stays connected (the face had one edge inside it). Guests are mesh UV charts too:
 * those of a scan or a box projection, cut into slivers wherever the mapping
 * turns, join the surface around them. A host meets each neighbour once, so the
 * whole step costs O(triangles x neighbours per chart). Deterministic.
 */
#include "layout_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DIRS 16

/* The union's extents in DIRS directions (u along the direction, v across) and its area. */
typedef struct extents {
    double u0[DIRS], u1[DIRS], v0[DIRS], v1[DIRS];
    double area;
} extents;

/* The directions' cosines and sines. */
typedef struct dirs {
    double c[DIRS], s[DIRS];
} dirs;

static void extents_init(extents *e)
{
    for (int d = 0; d < DIRS; d++) {
        e->u0[d] = e->v0[d] = INFINITY;
        e->u1[d] = e->v1[d] = -INFINITY;
    }
    e->area = 0;
}

static void extents_add(const dirs *r, extents *e, const double *p)
{
    e->area += 0.5 * fabs(bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]));
    for (int d = 0; d < DIRS; d++)
        for (int k = 0; k < 3; k++) {
            double u = p[2 * k] * r->c[d] + p[2 * k + 1] * r->s[d];
            double v = -p[2 * k] * r->s[d] + p[2 * k + 1] * r->c[d];
            e->u0[d] = u < e->u0[d] ? u : e->u0[d];
            e->u1[d] = u > e->u1[d] ? u : e->u1[d];
            e->v0[d] = v < e->v0[d] ? v : e->v0[d];
            e->v1[d] = v > e->v1[d] ? v : e->v1[d];
        }
}

static double extents_fill(const extents *e)
{
    double best = INFINITY;
    for (int d = 0; d < DIRS; d++) {
        double a = (e->u1[d] - e->u0[d]) * (e->v1[d] - e->v0[d]);
        best = a < best ? a : best;
    }
    return best > 0 && isfinite(best) ? e->area / best : 1;
}

typedef struct host_key {
    uint32_t count, id;
} host_key;

static int cmp_host(const void *a, const void *b)
{
    const host_key *p = a, *q = b;
    if (p->count != q->count)
        return p->count > q->count ? -1 : 1;
    return (p->id > q->id) - (p->id < q->id);
}

enum { OPEN = 0, HOST = 1, GONE = 2 };

typedef struct merge_ctx {
    lay_ctx *c;
    uint32_t *start, *mem;  /* the charts' triangles as charts.c left them */
    uint32_t *count;        /* triangles per chart now */
    uint8_t *state;
    uint32_t *tried;        /* host id + 1 that met the chart last */
    uint32_t *queue;
    double *save;           /* a guest's own coordinates while it is tried */
    dirs dir;
    size_t save_cap;
    lay_grid g;
} merge_ctx;

/* Queues the charts across chart a's (original) border for host b. */
static void push_neighbours(merge_ctx *m, uint32_t a, uint32_t b, uint32_t *qn)
{
    lay_ctx *c = m->c;
    for (uint32_t i = m->start[a]; i < m->start[a + 1]; i++)
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t h2 = lay_mate(c, 3 * m->mem[i] + k);
            if (h2 == LAY_NONE)
                continue;
            uint32_t o = c->tri_chart[h2 / 3];
            if (o == LAY_NONE || o == b || m->state[o] != OPEN || m->tried[o] == b + 1)
                continue;
            m->tried[o] = b + 1;
            m->queue[(*qn)++] = o;
        }
}

/* A single face t with one edge on host b's border, unfolded about that edge into
 * the host's plane: the edge's ends take the host's coordinates there, the third
 * corner keeps its distance from the edge's line (world units) and its place along
 * the edge (scaled as the host's flattening scaled the edge), on the side away
 * from the host's face. Isometric but for that scaling, whatever the fold angle.
 * 1 when placed (c->loc[t] set, wound counter-clockwise). */
static int hinge(lay_ctx *c, uint32_t t, uint32_t b)
{
    uint32_t hk = 3, h2 = LAY_NONE, n = 0;
    for (uint32_t k = 0; k < 3; k++) {
        uint32_t x = lay_mate(c, 3 * t + k);
        if (x != LAY_NONE && c->tri_chart[x / 3] == b) {
            hk = k;
            h2 = x;
            n++;
        }
    }
    if (n != 1)
        return 0;
    const uint32_t *I = c->mesh->indices, *R = c->weld->remap;
    const uint32_t t2 = h2 / 3, k1 = (hk + 1) % 3, k2 = (hk + 2) % 3;
    uint32_t j0 = h2 % 3, j1 = (j0 + 1) % 3;
    if (R[I[3 * (size_t)t2 + j0]] != R[I[3 * (size_t)t + hk]]) {
        uint32_t x = j0;
        j0 = j1;
        j1 = x;
    }
    if (R[I[3 * (size_t)t2 + j0]] != R[I[3 * (size_t)t + hk]] || R[I[3 * (size_t)t2 + j1]] != R[I[3 * (size_t)t + k1]])
        return 0;
    const double *q = &c->loc[6 * (size_t)t2];
    const double ax2 = q[2 * j0], ay2 = q[2 * j0 + 1], bx2 = q[2 * j1], by2 = q[2 * j1 + 1];
    const float *P = c->mesh->positions;
    const float *A = &P[3 * (size_t)I[3 * (size_t)t + hk]], *B = &P[3 * (size_t)I[3 * (size_t)t + k1]],
                *X = &P[3 * (size_t)I[3 * (size_t)t + k2]];
    double ab[3], ax[3];
    for (int k = 0; k < 3; k++) {
        ab[k] = (double)B[k] - A[k];
        ax[k] = (double)X[k] - A[k];
    }
    const double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    const double cx = ab[1] * ax[2] - ab[2] * ax[1], cy = ab[2] * ax[0] - ab[0] * ax[2],
                 cz = ab[0] * ax[1] - ab[1] * ax[0];
    const double ex = bx2 - ax2, ey = by2 - ay2, l = sqrt(ex * ex + ey * ey);
    if (!(l2 > 0) || !(l > 0))
        return 0;
    const double s = (ax[0] * ab[0] + ax[1] * ab[1] + ax[2] * ab[2]) / l2, hgt = sqrt(cx * cx + cy * cy + cz * cz) / sqrt(l2);
    double *p = &c->loc[6 * (size_t)t];
    p[2 * hk] = ax2, p[2 * hk + 1] = ay2;
    p[2 * k1] = bx2, p[2 * k1 + 1] = by2;
    /* left of A -> B (the host's face, wound the other way along the edge, lies right) */
    p[2 * k2] = ax2 + s * ex - hgt * ey / l;
    p[2 * k2 + 1] = ay2 + s * ey + hgt * ex / l;
    return bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]) > 0;
}

/* Tries guest a on host b (plane axes e1, e2, normal n; its extents *ext): 1 when it joined. */
static int try_guest(merge_ctx *m, uint32_t a, uint32_t b, const double e1[3], const double e2[3],
                     const double n[3], extents *ext, double host_fill)
{
    lay_ctx *c = m->c;
    const uint32_t first = m->start[a], na = m->start[a + 1] - first;
    const double cone = na <= LAY_MERGE_SMALL ? LAY_MERGE_SMALL_CONE_DEG : LAY_CONE_DEG;
    const double cosc = cos(cone * 3.14159265358979323846 / 180);
    if (!lay_grow_buf((void **)&m->save, &m->save_cap, 6 * (size_t)na, sizeof *m->save)) {
        m->g.nomem = 1;
        return 0;
    }
    for (uint32_t i = 0; i < na; i++)
        memcpy(&m->save[6 * (size_t)i], &c->loc[6 * (size_t)m->mem[first + i]], 6 * sizeof *m->save);
    lay_grid_mark mark = lay_grid_mark_now(&m->g);
    extents e = *ext;
    int ok = 1;
    for (uint32_t i = 0; i < na && ok; i++) {
        uint32_t t = m->mem[first + i];
        lay_project(c, t, e1, e2);
        const double *p = &c->loc[6 * (size_t)t];
        if (!c->degenerate[t]) {
            double tn[3];
            lay_tri_normal(c, t, tn);
            double dot = (tn[0] * n[0] + tn[1] * n[1] + tn[2] * n[2]) / c->world_area[t];
            if (!(dot >= cosc) || !(bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]) > 0) || lay_grid_hit(&m->g, t)) {
                /* a single face that projects badly may still unfold about its edge */
                if (na != 1 || !hinge(c, t, b) || lay_grid_hit(&m->g, t)) {
                    ok = 0;
                    break;
                }
            }
            lay_grid_insert(&m->g, t);
        }
        extents_add(&m->dir, &e, p);
    }
    double fill = ok ? extents_fill(&e) : 0;
    const double need = host_fill < LAY_MERGE_FILL ? host_fill : LAY_MERGE_FILL;
    if (!ok || m->g.nomem || !(fill >= need)) {
        lay_grid_rollback(&m->g, mark);
        for (uint32_t i = 0; i < na; i++)
            memcpy(&c->loc[6 * (size_t)m->mem[first + i]], &m->save[6 * (size_t)i], 6 * sizeof *m->save);
        return 0;
    }
    *ext = e;
    for (uint32_t i = 0; i < na; i++)
        c->tri_chart[m->mem[first + i]] = b;
    c->charts[b].world_area += c->charts[a].world_area;
    m->count[b] += m->count[a];
    m->count[a] = 0;
    m->state[a] = GONE;
    return 1;
}

/* Host b takes what it can. */
static void host(merge_ctx *m, uint32_t b)
{
    lay_ctx *c = m->c;
    m->state[b] = HOST;
    const uint32_t first = m->start[b], nb = m->start[b + 1] - first;
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, side = 0;
    extents ext;
    extents_init(&ext);
    for (uint32_t i = 0; i < nb; i++) {
        const double *p = &c->loc[6 * (size_t)m->mem[first + i]];
        side += lay_tri_side(p);
        extents_add(&m->dir, &ext, p);
        for (int k = 0; k < 3; k++) {
            x0 = p[2 * k] < x0 ? p[2 * k] : x0;
            x1 = p[2 * k] > x1 ? p[2 * k] : x1;
            y0 = p[2 * k + 1] < y0 ? p[2 * k + 1] : y0;
            y1 = p[2 * k + 1] > y1 ? p[2 * k + 1] : y1;
        }
    }
    uint32_t qn = 0;
    push_neighbours(m, b, b, &qn);
    if (!qn)
        return;
    /* the grid's box is the host's: guests beyond it fall in its rim cells (still exact) */
    if (!lay_grid_setup(&m->g, x0, y0, x1, y1, 2 * nb, side / nb)) {
        m->g.nomem = 1;
        return;
    }
    for (uint32_t i = 0; i < nb; i++)
        if (!c->degenerate[m->mem[first + i]])
            lay_grid_insert(&m->g, m->mem[first + i]);
    const double host_fill = extents_fill(&ext);
    double e1[3], e2[3];
    const double *n = c->charts[b].n;
    lay_plane_basis(n, e1, e2);
    for (uint32_t qi = 0; qi < qn && !m->g.nomem; qi++) {
        uint32_t a = m->queue[qi];
        if (m->state[a] != OPEN || m->count[a] > m->count[b])
            continue;
        /* a host stops growing at a share of the surface (many mid-sized charts pack
         * tighter than a few large ones), except for the small charts round it */
        if (m->count[a] > LAY_MERGE_TINY &&
            c->charts[b].world_area + c->charts[a].world_area > LAY_MERGE_SHARE * c->total_world)
            continue;
        if (try_guest(m, a, b, e1, e2, n, &ext, host_fill))
            push_neighbours(m, a, b, &qn);
    }
    lay_grid_clear(&m->g);
}

/* Whether t has at least two edges whose neighbour across is in chart b. */
static int ear_of(const lay_ctx *c, uint32_t t, uint32_t b)
{
    int n = 0;
    for (uint32_t k = 0; k < 3; k++) {
        uint32_t h2 = lay_mate(c, 3 * t + k);
        n += h2 != LAY_NONE && c->tri_chart[h2 / 3] == b;
    }
    return n >= 2;
}

/* Chart b takes the triangles of other charts that stick into it (an ear: two of
 * its edges on b's border) when they pass the guests' tests one by one. */
static void take_ears(merge_ctx *m, uint32_t b, uint32_t *stamp)
{
    lay_ctx *c = m->c;
    const double cosc = cos(LAY_CONE_DEG * 3.14159265358979323846 / 180);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, side = 0;
    uint32_t nb = 0;
    for (uint32_t i = m->start[b]; i < m->start[b + 1]; i++) {
        uint32_t t = m->mem[i];
        if (c->tri_chart[t] != b)
            continue;
        const double *p = &c->loc[6 * (size_t)t];
        side += lay_tri_side(p);
        nb++;
        for (int k = 0; k < 3; k++) {
            x0 = p[2 * k] < x0 ? p[2 * k] : x0;
            x1 = p[2 * k] > x1 ? p[2 * k] : x1;
            y0 = p[2 * k + 1] < y0 ? p[2 * k + 1] : y0;
            y1 = p[2 * k + 1] > y1 ? p[2 * k + 1] : y1;
        }
    }
    if (!nb)
        return;
    int grid_ready = 0;
    double e1[3], e2[3];
    const double *n = c->charts[b].n;
    lay_plane_basis(n, e1, e2);
    for (uint32_t i = m->start[b]; i < m->start[b + 1] && !m->g.nomem; i++) {
        uint32_t t = m->mem[i];
        if (c->tri_chart[t] != b)
            continue;
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t h2 = lay_mate(c, 3 * t + k);
            if (h2 == LAY_NONE)
                continue;
            uint32_t t2 = h2 / 3, a = c->tri_chart[t2];
            if (a == LAY_NONE || a == b || c->degenerate[t2] || stamp[t2] == b + 1 || !ear_of(c, t2, b))
                continue;
            stamp[t2] = b + 1;
            if (!grid_ready) {
                if (!lay_grid_setup(&m->g, x0, y0, x1, y1, 2 * nb, side / nb)) {
                    m->g.nomem = 1;
                    return;
                }
                for (uint32_t j = m->start[b]; j < m->start[b + 1]; j++)
                    if (c->tri_chart[m->mem[j]] == b && !c->degenerate[m->mem[j]])
                        lay_grid_insert(&m->g, m->mem[j]);
                grid_ready = 1;
            }
            double save[6], tn[3];
            memcpy(save, &c->loc[6 * (size_t)t2], sizeof save);
            lay_project(c, t2, e1, e2);
            lay_tri_normal(c, t2, tn);
            const double *p = &c->loc[6 * (size_t)t2];
            double dot = (tn[0] * n[0] + tn[1] * n[1] + tn[2] * n[2]) / c->world_area[t2];
            if (!(dot >= cosc) || !(bake__orient2(p[0], p[1], p[2], p[3], p[4], p[5]) > 0) ||
                lay_grid_hit(&m->g, t2)) {
                memcpy(&c->loc[6 * (size_t)t2], save, sizeof save);
                continue;
            }
            lay_grid_insert(&m->g, t2);
            c->tri_chart[t2] = b;
            c->charts[a].world_area -= c->world_area[t2];
            c->charts[b].world_area += c->world_area[t2];
            m->count[a]--;
            m->count[b]++;
            if (!m->count[a])
                m->state[a] = GONE;
        }
    }
    if (grid_ready)
        lay_grid_clear(&m->g);
}

/* The charts' triangles, by chart (counting sort of c->tri_chart), into m->start, m->mem. */
static void list_members(merge_ctx *m)
{
    lay_ctx *c = m->c;
    const uint32_t C = c->chart_count;
    memset(m->start, 0, ((size_t)C + 1) * sizeof *m->start);
    for (uint32_t t = 0; t < c->T; t++)
        if (c->tri_chart[t] != LAY_NONE)
            m->start[c->tri_chart[t] + 1]++;
    for (uint32_t i = 0; i < C; i++) {
        m->count[i] = m->start[i + 1];
        m->start[i + 1] += m->start[i];
    }
    for (uint32_t i = 0; i < C; i++)
        m->tried[i] = m->start[i]; /* a fill cursor for now */
    for (uint32_t t = 0; t < c->T; t++)
        if (c->tri_chart[t] != LAY_NONE)
            m->mem[m->tried[c->tri_chart[t]]++] = t;
    memset(m->tried, 0, (size_t)C * sizeof *m->tried);
}

bake_result lay_merge(lay_ctx *c)
{
    const uint32_t C = c->chart_count, T = c->T;
    if (C < 2)
        return BAKE_OK;
    merge_ctx m;
    memset(&m, 0, sizeof m);
    for (int d = 0; d < DIRS; d++) {
        m.dir.c[d] = cos(d * 3.14159265358979323846 / (2 * DIRS));
        m.dir.s[d] = sin(d * 3.14159265358979323846 / (2 * DIRS));
    }
    m.c = c;
    m.g.loc = c->loc;
    m.start = bake__calloc((size_t)C + 1, sizeof *m.start);
    m.mem = bake__malloc(bake__mul_size(T ? T : 1, sizeof *m.mem));
    m.count = bake__malloc(bake__mul_size(C, sizeof *m.count));
    m.state = bake__calloc(C, 1);
    m.tried = bake__calloc(C, sizeof *m.tried);
    m.queue = bake__malloc(bake__mul_size(C, sizeof *m.queue));
    host_key *order = bake__malloc(bake__mul_size(C, sizeof *order));
    bake_result res = BAKE_ERR_NOMEM;
    if (!m.start || !m.mem || !m.count || !m.state || !m.tried || !m.queue || !order)
        goto done;
    list_members(&m);
    uint32_t hosts = 0;
    for (uint32_t i = 0; i < C; i++)
        if (!c->charts[i].from_uv)
            order[hosts++] = (host_key){m.count[i], i};
    qsort(order, hosts, sizeof *order, cmp_host);
    for (uint32_t k = 0; k < hosts && !m.g.nomem; k++)
        if (m.state[order[k].id] == OPEN)
            host(&m, order[k].id);
    /* then the ragged borders: ears go to the chart they stick into */
    if (!m.g.nomem) {
        uint32_t *stamp = bake__calloc(T ? T : 1, sizeof *stamp);
        if (!stamp)
            goto done;
        for (int pass = 0; pass < LAY_EAR_PASSES && !m.g.nomem; pass++) {
            list_members(&m);
            for (uint32_t b = 0; b < C && !m.g.nomem; b++)
                if (m.count[b] && !c->charts[b].from_uv)
                    take_ears(&m, b, stamp);
            memset(stamp, 0, (size_t)T * sizeof *stamp);
        }
        bake_free(stamp);
    }
    if (m.g.nomem)
        goto done;
    /* drop the empties: mesh UV charts stay first, in order (new id <= old id) */
    uint32_t *id = m.queue, n = 0, from_uv = 0;
    for (uint32_t i = 0; i < C; i++) {
        id[i] = LAY_NONE;
        if (m.state[i] != GONE && m.count[i]) {
            id[i] = n;
            from_uv += i < c->charts_from_uv_count;
            c->charts[n++] = c->charts[i];
        }
    }
    for (uint32_t t = 0; t < T; t++)
        if (c->tri_chart[t] != LAY_NONE)
            c->tri_chart[t] = id[c->tri_chart[t]];
    c->chart_count = n;
    c->charts_from_uv_count = from_uv;
    res = BAKE_OK;
done:
    lay_grid_free(&m.g);
    bake_free(m.start);
    bake_free(m.mem);
    bake_free(m.count);
    bake_free(m.state);
    bake_free(m.tried);
    bake_free(m.queue);
    bake_free(m.save);
    bake_free(order);
    return res;
}
