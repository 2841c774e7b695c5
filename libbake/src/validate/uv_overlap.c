/* uv_overlap.c — uv.overlap (exact) and uv.coverage.
 *
 * Broad phase: a uniform grid over the layout's bounding box, cells about
 * the mean triangle bounding box, each triangle listed in every cell its box's
 * interior reaches (counting sort into flat arrays). A pair is examined only
 * in the cell that holds the lower-left corner of the two boxes'
 * intersection, so each pair is seen once; boxes that merely touch are
 * skipped (their triangles cannot share area).
 *
 * Narrow phase, in double precision:
 *  1. Separating axis test on the six edge lines (Ericson, Real-Time
 *     Collision Detection, 5.2.1 / 4.4): the pair is disjoint when one
 *     triangle lies entirely on the closed outer side of an edge line of the
 *     other. The orientation signs are exact for float input (see
 *     bake__orient2), so triangles that share an edge or a vertex and lie side by
 *     side are "touching", never "overlapping", without any epsilon.
 *  2. Pairs that survive have interiors that intersect; their intersection
 *     polygon is A clipped by B's three edge half-planes (Sutherland and
 *     Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974) and its area
 *     is the shoelace sum. An area at most BV_OVERLAP_REL of the smaller
 *     triangle's is round-off of the clip and is not counted.
 * Degenerate UV triangles have no interior and take no part.
 *
 * Stacked UVs (many triangles on the same UV triangle) make quadratic cells:
 * pairs of triangles with bit-identical UV points get the narrow phase's answer
 * from a memo (see pair_memo), and a broad phase that will exceed the pair
 * budget is known by a cheap first pass, so its pairs are not kept for the
 * coverage (which cannot use a truncated list). Both give the same numbers.
 *
 * Coverage: the area of the union of the UV triangles inside [0,1]^2. Triangles
 * that overlap nothing add their area inside the square (clipped the same
 * way); each cluster of overlapping triangles adds the exact area of its union
 * (a slab sweep, see coverage_exact below), however deeply they stack. Only
 * when the pair budget ran out or a cluster's sweep would exceed its work
 * budget does it fall back to inclusion-exclusion to the second order (a lower
 * bound, Bonferroni, clamped at 0), and the finding says so.
 */
#include "validate_internal.h"

/* uv.low_coverage: a warning below this fraction of [0,1]^2 */
#define BV_LOW_COVERAGE 0.01

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BV_OVERLAP_REL 1e-6
#define CLIP_MAX 16

typedef struct pt {
    double x, y;
} pt;

static void load_tri(const bv_ctx *c, uint32_t t, pt v[3])
{
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    for (int k = 0; k < 3; k++) {
        v[k].x = c->uv[2 * (size_t)i[k]];
        v[k].y = c->uv[2 * (size_t)i[k] + 1];
    }
}

static double orient(pt a, pt b, pt d) { return bake__orient2(a.x, a.y, b.x, b.y, d.x, d.y); }

/* 1 when an edge line of a has all of b on its closed outer side. */
static int separates(const pt a[3], const pt b[3])
{
    for (int k = 0; k < 3; k++) {
        pt p = a[k], q = a[(k + 1) % 3];
        double s = orient(p, q, a[(k + 2) % 3]);
        if (s == 0)
            return 1; /* a has no interior */
        int inside = 0;
        for (int j = 0; j < 3 && !inside; j++) {
            double o = orient(p, q, b[j]);
            inside = s > 0 ? o > 0 : o < 0;
        }
        if (!inside)
            return 1;
    }
    return 0;
}

/* Keeps the part of poly on the left of p->q (orient >= 0). */
static int clip_edge(const pt *in, int n, pt *out, pt p, pt q)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        pt a = in[i], b = in[(i + 1) % n];
        double da = orient(p, q, a), db = orient(p, q, b);
        if (da >= 0)
            out[m++] = a;
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            out[m++] = (pt){a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        }
    }
    return m;
}

static double poly_area(const pt *v, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        pt a = v[i], b = v[(i + 1) % n];
        s += a.x * b.y - b.x * a.y;
    }
    return 0.5 * s;
}

/* Clips poly (n vertices, in buf) by the convex CCW polygon clip[0..m); the
 * result is in buf, its vertex count returned. tmp is scratch. */
static int clip_convex(pt *buf, int n, pt *tmp, const pt *clip, int m)
{
    pt *in = buf, *out = tmp;
    for (int k = 0; k < m && n > 0; k++) {
        n = clip_edge(in, n, out, clip[k], clip[(k + 1) % m]);
        pt *t = in;
        in = out;
        out = t;
    }
    if (in != buf)
        for (int i = 0; i < n; i++)
            buf[i] = in[i];
    return n;
}

static const pt unit_square[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

static int inside_unit(const pt *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!(v[i].x >= 0 && v[i].x <= 1 && v[i].y >= 0 && v[i].y <= 1))
            return 0;
    return 1;
}

/* |poly ∩ [0,1]^2|; poly in buf (destroyed). */
static double area_in_unit(pt *buf, int n, pt *tmp)
{
    if (!inside_unit(buf, n))
        n = clip_convex(buf, n, tmp, unit_square, 4);
    return fabs(poly_area(buf, n));
}

static float min3f(float a, float b, float c)
{
    float m = a < b ? a : b;
    return m < c ? m : c;
}

static float max3f(float a, float b, float c)
{
    float m = a > b ? a : b;
    return m > c ? m : c;
}

typedef struct grid {
    double x0, y0, sx, sy;
    int64_t gx, gy;
} grid;

static int64_t cell_of(double v, double v0, double s, int64_t g)
{
    double f = (v - v0) * s;
    int64_t i = f > 0 ? (int64_t)f : 0;
    return i < g ? i : g - 1;
}

/* The last cell a box [lo, hi] needs: only cells its interior reaches, since
 * boxes that merely touch are never a pair; hi exactly on a cell border does
 * not reach into the next cell. (Distinct floats stay distinct through
 * (v - v0) * s, so a pair's max(lo) still lands at or below each hi cell.) */
static int64_t cell_hi(double hi, int64_t lo_cell, double v0, double s, int64_t g)
{
    double f = (hi - v0) * s;
    int64_t i = f > 0 ? (int64_t)f : 0;
    if ((double)i == f && i > lo_cell)
        i--;
    return i < g ? i : g - 1;
}

/* --- coverage where triangles overlap: the exact area of their union ----------
 *
 * Overlapping pairs join triangles into clusters (union-find). A cluster's
 * union inside [0,1]^2 is integrated over vertical slabs between every x where
 * the cross-section can change shape: the triangles' vertices, the crossings
 * of their edges with each other (for the overlapping pairs) and with y = 0
 * and y = 1, and the square's sides. Inside a slab every interval end is a
 * linear function of x and none cross, so the union's length is linear and the
 * midpoint rule is exact. A cluster whose sweep would exceed the work budget
 * falls back to inclusion-exclusion (a lower bound when three or more stack). */

typedef struct ov_pair {
    uint32_t a, b;   /* indices into ids */
    double in_unit;  /* their intersection's area inside [0,1]^2 */
} ov_pair;

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct ival {
    double lo, hi;
} ival;

static int cmp_ival(const void *a, const void *b)
{
    const ival *x = a, *y = b;
    return x->lo < y->lo ? -1 : x->lo > y->lo;
}

/* x where segments pq and rs cross (strictly inside both), or NAN. */
static double cross_x(pt p, pt q, pt r, pt s)
{
    double dx = q.x - p.x, dy = q.y - p.y, ex = s.x - r.x, ey = s.y - r.y;
    double den = dx * ey - dy * ex;
    if (den == 0)
        return NAN;
    double t = ((r.x - p.x) * ey - (r.y - p.y) * ex) / den;
    double u = ((r.x - p.x) * dy - (r.y - p.y) * dx) / den;
    if (!(t > 0 && t < 1 && u > 0 && u < 1))
        return NAN;
    return p.x + t * dx;
}

/* The triangle's y-extent at x (x strictly inside its x-extent); 0 if none. */
static int y_range(const pt v[3], double x, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int k = 0; k < 3; k++) {
        pt p = v[k], q = v[(k + 1) % 3];
        if (p.x == q.x || x < (p.x < q.x ? p.x : q.x) || x > (p.x > q.x ? p.x : q.x))
            continue;
        double y = p.y + (x - p.x) * (q.y - p.y) / (q.x - p.x);
        a = y < a ? y : a;
        b = y > b ? y : b;
    }
    *lo = a;
    *hi = b;
    return a < b;
}

/* The slabs the sweep integrates over: the gaps between the sorted xs[0..k)
 * inside [0,1]. */
static uint64_t count_slabs(const double *xs, size_t k)
{
    uint64_t slabs = 0;
    for (size_t i = 0; i + 1 < k; i++) {
        double x0 = xs[i] < 0 ? 0 : xs[i], x1 = xs[i + 1] > 1 ? 1 : xs[i + 1];
        slabs += x1 > x0;
    }
    return slabs;
}

#define UNION_WORK_BUDGET (64ull << 20)

/* The union's area inside [0,1]^2 of the cluster's members (indices into ids),
 * or -1 when the sweep would exceed the budget or memory runs out. */
static double cluster_union(const bv_ctx *c, const uint32_t *ids, const uint32_t *mem, uint32_t nm,
                            const ov_pair *pairs, const uint32_t *pair_ix, uint32_t np, uint64_t *work)
{
    size_t nx = 2 + 9 * (size_t)nm + 9 * (size_t)np;
    double *xs = bake__malloc(bake__mul_size(nx, sizeof *xs));
    pt *tri = bake__malloc(bake__mul_size(nm, sizeof(pt) * 3));
    ival *iv = bake__malloc(bake__mul_size(nm, sizeof *iv));
    double result = -1;
    if (!xs || !tri || !iv)
        goto out;
    size_t k = 0;
    xs[k++] = 0;
    xs[k++] = 1;
    for (uint32_t i = 0; i < nm; i++) {
        pt *v = &tri[3 * (size_t)i];
        load_tri(c, ids[mem[i]], v);
        for (int e = 0; e < 3; e++) {
            pt p = v[e], q = v[(e + 1) % 3];
            xs[k++] = p.x;
            for (int side = 0; side < 2; side++) {
                double y = side;
                if ((p.y - y) * (q.y - y) < 0)
                    xs[k++] = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
            }
        }
    }
    /* The sweep costs nm per slab, and the slabs are at least those between
     * the x above (the pairs' crossings only add more): a cluster over the
     * budget by these alone is known before the crossings are sought. */
    qsort(xs, k, sizeof *xs, cmp_double);
    if (*work + count_slabs(xs, k) * nm > UNION_WORK_BUDGET) {
        *work = UNION_WORK_BUDGET + 1;
        goto out;
    }
    for (uint32_t i = 0; i < np; i++) {
        pt P[3], Q[3];
        load_tri(c, ids[pairs[pair_ix[i]].a], P);
        load_tri(c, ids[pairs[pair_ix[i]].b], Q);
        for (int e = 0; e < 3; e++)
            for (int f = 0; f < 3; f++) {
                double x = cross_x(P[e], P[(e + 1) % 3], Q[f], Q[(f + 1) % 3]);
                if (x == x)
                    xs[k++] = x;
            }
    }
    qsort(xs, k, sizeof *xs, cmp_double);
    /* The sweep costs nm per slab: a cluster over the budget is known before
     * sweeping it (the slab by slab check gave the same answer, at the cost of
     * the whole budget spent for nothing). Once over, every later cluster with
     * a slab is over too. */
    uint64_t slabs = count_slabs(xs, k);
    if (slabs && *work + slabs * nm > UNION_WORK_BUDGET) {
        *work = UNION_WORK_BUDGET + 1;
        goto out;
    }
    *work += slabs * nm;
    double area = 0;
    for (size_t i = 0; i + 1 < k; i++) {
        double x0 = xs[i] < 0 ? 0 : xs[i], x1 = xs[i + 1] > 1 ? 1 : xs[i + 1];
        if (!(x1 > x0))
            continue;
        double xm = 0.5 * (x0 + x1);
        uint32_t n = 0;
        for (uint32_t t = 0; t < nm; t++) {
            double lo, hi;
            if (!y_range(&tri[3 * (size_t)t], xm, &lo, &hi))
                continue;
            lo = lo < 0 ? 0 : lo;
            hi = hi > 1 ? 1 : hi;
            if (hi > lo)
                iv[n++] = (ival){lo, hi};
        }
        qsort(iv, n, sizeof *iv, cmp_ival);
        double len = 0, cur_lo = 0, cur_hi = -1;
        for (uint32_t t = 0; t < n; t++) {
            if (iv[t].lo > cur_hi) {
                if (cur_hi > cur_lo)
                    len += cur_hi - cur_lo;
                cur_lo = iv[t].lo;
                cur_hi = iv[t].hi;
            } else if (iv[t].hi > cur_hi) {
                cur_hi = iv[t].hi;
            }
        }
        if (cur_hi > cur_lo)
            len += cur_hi - cur_lo;
        area += (x1 - x0) * len;
    }
    result = area;
out:
    bake_free(xs);
    bake_free(tri);
    bake_free(iv);
    return result;
}

/* Coverage of [0,1]^2: triangles that overlap nothing add their area inside;
 * each cluster of overlapping ones adds its union's (exact, or the
 * inclusion-exclusion bound when over budget). *exact = 0 when some cluster
 * fell back. Returns -1 when memory ran out. */
static double coverage_exact(const bv_ctx *c, const uint32_t *ids, uint32_t m, const double *inside_of,
                             const ov_pair *pairs, uint64_t np, int *exact)
{
    *exact = 1;
    uint32_t *parent = bake__malloc(bake__mul_size(m ? m : 1, sizeof *parent));
    uint32_t *count = bake__calloc(m ? m : 1, sizeof *count);
    uint32_t *pcount = bake__calloc(m ? m : 1, sizeof *pcount);
    if (!parent || !count || !pcount || np > UINT32_MAX) {
        bake_free(parent);
        bake_free(count);
        bake_free(pcount);
        return -1;
    }
    for (uint32_t j = 0; j < m; j++)
        parent[j] = j;
    for (uint64_t i = 0; i < np; i++) {
        uint32_t a = uf_find(parent, pairs[i].a), b = uf_find(parent, pairs[i].b);
        if (a != b)
            parent[a < b ? b : a] = a < b ? a : b;
    }
    double cov = 0;
    for (uint32_t j = 0; j < m; j++) {
        uint32_t r = uf_find(parent, j);
        parent[j] = r;
        count[r]++;
        if (r == j && c->r->triangle_flags[ids[j]] & BAKE_TRI_OVERLAP)
            continue;
        if (!(c->r->triangle_flags[ids[j]] & BAKE_TRI_OVERLAP))
            cov += inside_of[j];
    }
    for (uint64_t i = 0; i < np; i++)
        pcount[parent[pairs[i].a]]++;
    /* members and pairs of each cluster, grouped by root (counting sort) */
    uint32_t *mstart = bake__malloc(bake__mul_size((size_t)m + 1, sizeof *mstart));
    uint32_t *pstart = bake__malloc(bake__mul_size((size_t)m + 1, sizeof *pstart));
    uint32_t *mem = bake__malloc(bake__mul_size(m ? m : 1, sizeof *mem));
    uint32_t *pix = bake__malloc(bake__mul_size(np ? (size_t)np : 1, sizeof *pix));
    double result = -1;
    if (!mstart || !pstart || !mem || !pix)
        goto out;
    mstart[0] = pstart[0] = 0;
    for (uint32_t j = 0; j < m; j++) {
        mstart[j + 1] = mstart[j] + count[j];
        pstart[j + 1] = pstart[j] + pcount[j];
    }
    memset(count, 0, (size_t)m * sizeof *count);
    memset(pcount, 0, (size_t)m * sizeof *pcount);
    for (uint32_t j = 0; j < m; j++)
        mem[mstart[parent[j]] + count[parent[j]]++] = j;
    for (uint64_t i = 0; i < np; i++) {
        uint32_t r = parent[pairs[i].a];
        pix[pstart[r] + pcount[r]++] = (uint32_t)i;
    }
    uint64_t work = 0;
    for (uint32_t r = 0; r < m; r++) {
        uint32_t nm = mstart[r + 1] - mstart[r], npr = pstart[r + 1] - pstart[r];
        if (!npr)
            continue;
        double u = cluster_union(c, ids, mem + mstart[r], nm, pairs, pix + pstart[r], npr, &work);
        if (u < 0) {
            *exact = 0;
            u = 0;
            for (uint32_t i = 0; i < nm; i++)
                u += inside_of[mem[mstart[r] + i]];
            for (uint32_t i = 0; i < npr; i++)
                u -= pairs[pix[pstart[r] + i]].in_unit;
            u = u < 0 ? 0 : u;
        }
        cov += u;
    }
    result = cov;
out:
    bake_free(parent);
    bake_free(count);
    bake_free(pcount);
    bake_free(mstart);
    bake_free(pstart);
    bake_free(mem);
    bake_free(pix);
    return result;
}

/* --- stacked UVs: pairs of identical UV triangles, their narrow phase once --------
 *
 * Where many triangles lie on the same UV triangle (instanced or mirrored parts
 * sharing one chart), the broad phase hands the narrow phase the same pair of
 * triangles over and over. Triangles whose three UV points are bit for bit the
 * same (in any order) form a group; a pair inside one group is the canonical
 * triangle's points in the two vertex orders (and the second's winding), so the
 * narrow phase's answer (separated or not, the intersection area and its part
 * inside [0,1]^2) is a function of (group, order of the first, order of the
 * second, the second's winding), kept in a small direct-mapped memo. The same
 * inputs give the same doubles: the counts, areas and flags are those of the
 * pair by pair test, only cheaper. */

#define BV_NO_GROUP UINT32_MAX
#define MEMO_BITS 12

typedef struct tri_key {
    uint32_t bits[6]; /* the three points' (u, v) bits, sorted */
    uint32_t j;
} tri_key;

static int cmp_tri_key(const void *a, const void *b)
{
    const tri_key *x = a, *y = b;
    int d = memcmp(x->bits, y->bits, sizeof x->bits);
    return d ? d : (x->j > y->j) - (x->j < y->j);
}

/* The points of triangle t as bits: key's sorted points, and in order[k] the rank
 * of vertex k among them. */
static void tri_key_of(const bv_ctx *c, uint32_t t, uint32_t bits[6], uint8_t *order)
{
    uint64_t p[3];
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    for (int k = 0; k < 3; k++) {
        uint32_t u, v;
        memcpy(&u, &c->uv[2 * (size_t)i[k]], 4);
        memcpy(&v, &c->uv[2 * (size_t)i[k] + 1], 4);
        p[k] = (uint64_t)u << 32 | v;
    }
    int r[3];
    for (int k = 0; k < 3; k++)
        r[k] = (p[(k + 1) % 3] < p[k]) + (p[(k + 2) % 3] < p[k]) + (k > 0 && p[0] == p[k]) +
               (k > 1 && p[1] == p[k]);
    for (int k = 0; k < 3; k++) {
        bits[2 * r[k]] = (uint32_t)(p[k] >> 32);
        bits[2 * r[k] + 1] = (uint32_t)p[k];
    }
    *order = (uint8_t)(r[0] * 9 + r[1] * 3 + r[2]);
}

/* group[j] and order[j] for the m triangles ids[]: group BV_NO_GROUP for a
 * triangle that no other shares. Returns 0 when memory ran out. */
static int tri_groups(const bv_ctx *c, const uint32_t *ids, uint32_t m, uint32_t *group, uint8_t *order)
{
    tri_key *key = bake__malloc(bake__mul_size(m, sizeof *key));
    if (!key)
        return 0;
    for (uint32_t j = 0; j < m; j++) {
        tri_key_of(c, ids[j], key[j].bits, &order[j]);
        key[j].j = j;
    }
    qsort(key, m, sizeof *key, cmp_tri_key);
    uint32_t ng = 0;
    for (uint32_t i = 0; i < m;) {
        uint32_t e = i + 1;
        while (e < m && memcmp(key[e].bits, key[i].bits, sizeof key[i].bits) == 0)
            e++;
        for (uint32_t q = i; q < e; q++)
            group[key[q].j] = e - i > 1 ? ng : BV_NO_GROUP;
        ng += e - i > 1;
        i = e;
    }
    bake_free(key);
    return 1;
}

typedef struct pair_memo {
    uint32_t group_a, group_b;
    uint8_t order_a, order_b, flip_b, state; /* 0 empty, 1 separated, 2 not: ai, in_unit */
    double ai, in_unit;
} pair_memo;

static pair_memo *memo_slot(pair_memo *memo, uint32_t ga, uint32_t gb, uint8_t oa, uint8_t ob, uint8_t fb,
                            int *hit)
{
    uint64_t h = (((uint64_t)ga << 32 | gb) * 27 + oa) * 54 + (uint64_t)ob * 2 + fb;
    pair_memo *e = &memo[(h * 0x9E3779B97F4A7C15ull) >> (64 - MEMO_BITS)];
    *hit = e->state && e->group_a == ga && e->group_b == gb && e->order_a == oa && e->order_b == ob &&
           e->flip_b == fb;
    return e;
}

/* 1 when the broad phase hands the narrow phase more than budget pairs (boxes
 * whose interiors meet, each in the cell of its intersection's lower-left
 * corner: the loop of bv_overlap without the narrow phase). The pairs found are
 * then a lower bound that the coverage cannot use, so they need not be kept. */
static int over_budget(const grid *g, const uint32_t *start, const uint32_t *items, size_t ncells,
                       const float *box, uint64_t budget, uint64_t most)
{
    if (most <= budget) /* every pair of each cell: an upper bound, often enough */
        return 0;
    uint64_t tests = 0;
    for (size_t cell = 0; cell < ncells; cell++) {
        const uint32_t *L = items + start[cell];
        uint32_t n = start[cell + 1] - start[cell];
        int64_t cx = (int64_t)(cell % (size_t)g->gx), cy = (int64_t)(cell / (size_t)g->gx);
        for (uint32_t a = 0; a + 1 < n; a++) {
            const float *A = &box[4 * (size_t)L[a]];
            for (uint32_t b = a + 1; b < n; b++) {
                const float *B = &box[4 * (size_t)L[b]];
                if (!(A[0] < B[2] && B[0] < A[2] && A[1] < B[3] && B[1] < A[3]))
                    continue;
                float mx = A[0] > B[0] ? A[0] : B[0], my = A[1] > B[1] ? A[1] : B[1];
                if (cell_of(mx, g->x0, g->sx, g->gx) != cx || cell_of(my, g->y0, g->sy, g->gy) != cy)
                    continue;
                if (++tests > budget)
                    return 1;
            }
        }
    }
    return 0;
}

bake_result bv_overlap(bv_ctx *c, double *coverage_seconds)
{
    bake_report *r = c->r;
    *coverage_seconds = 0;
    if (!c->uv)
        return BAKE_OK;
    /* the triangles that take part and their UV boxes */
    uint32_t m = 0;
    for (uint32_t t = 0; t < c->T; t++)
        m += !c->skip_uv[t] && !(r->triangle_flags[t] & BAKE_TRI_DEGENERATE_UV);
    uint32_t *ids = bake__malloc(bake__mul_size(m ? m : 1, sizeof *ids));
    float *box = bake__malloc(bake__mul_size(m ? m : 1, 4 * sizeof *box));
    if (!ids || !box) {
        bake_free(ids);
        bake_free(box);
        return BAKE_ERR_NOMEM;
    }
    double X0 = INFINITY, Y0 = INFINITY, X1 = -INFINITY, Y1 = -INFINITY, mw = 0, mh = 0;
    {
        uint32_t j = 0;
        const uint32_t *idx = c->mesh->indices;
        for (uint32_t t = 0; t < c->T; t++) {
            if (c->skip_uv[t] || (r->triangle_flags[t] & BAKE_TRI_DEGENERATE_UV))
                continue;
            const float *a = &c->uv[2 * (size_t)idx[3 * (size_t)t]];
            const float *b = &c->uv[2 * (size_t)idx[3 * (size_t)t + 1]];
            const float *d = &c->uv[2 * (size_t)idx[3 * (size_t)t + 2]];
            float *B = &box[4 * (size_t)j];
            /* (the values are finite: plain compares, not fminf's NaN rules) */
            B[0] = min3f(a[0], b[0], d[0]);
            B[1] = min3f(a[1], b[1], d[1]);
            B[2] = max3f(a[0], b[0], d[0]);
            B[3] = max3f(a[1], b[1], d[1]);
            X0 = B[0] < X0 ? B[0] : X0;
            Y0 = B[1] < Y0 ? B[1] : Y0;
            X1 = B[2] > X1 ? B[2] : X1;
            Y1 = B[3] > Y1 ? B[3] : Y1;
            mw += (double)B[2] - B[0];
            mh += (double)B[3] - B[1];
            ids[j++] = t;
        }
    }
    uint64_t pairs = 0, tests = 0;
    double area = 0, cover_overlap = 0;
    ov_pair *plist = NULL; /* the overlapping pairs, for the coverage's union */
    size_t plist_cap = 0;
    int plist_lost = 0;
    int truncated = 0;
    uint32_t *start = NULL, *items = NULL;
    bv_examples *ex = &c->note[BAKE_CHECK_UV_OVERLAP].ex;
    pt buf[CLIP_MAX], tmp[CLIP_MAX];
    uint32_t *group = NULL;
    uint8_t *order = NULL;
    pair_memo *memo = NULL;
    if (m >= 2) {
        /* grid: cells about the mean box; at most ~2 cells per triangle, and
         * coarser while boxes would make too many entries (huge triangles) */
        mw /= m;
        mh /= m;
        double W = X1 - X0, H = Y1 - Y0;
        double fx = W / (mw > 0 ? mw : W), fy = H / (mh > 0 ? mh : H);
        fx = fx < 1 ? 1 : fx > 65536 ? 65536 : fx;
        fy = fy < 1 ? 1 : fy > 65536 ? 65536 : fy;
        double maxcells = 2.0 * m + 64;
        if (fx * fy > maxcells) {
            double f = sqrt(fx * fy / maxcells);
            fx = fx / f < 1 ? 1 : fx / f;
            fy = fy / f < 1 ? 1 : fy / f;
        }
        grid g = {X0, Y0, 0, 0, (int64_t)ceil(fx), (int64_t)ceil(fy)};
        /* count the entries per cell; coarser while boxes would make too many */
        start = bake__malloc(bake__mul_size((size_t)(g.gx * g.gy) + 1, sizeof *start));
        if (!start) {
            bake_free(ids);
            bake_free(box);
            return BAKE_ERR_NOMEM;
        }
        uint64_t entries;
        size_t ncells;
        for (;;) {
            g.sx = W > 0 ? (double)g.gx / W : 0;
            g.sy = H > 0 ? (double)g.gy / H : 0;
            ncells = (size_t)(g.gx * g.gy);
            memset(start, 0, (ncells + 1) * sizeof *start);
            entries = 0;
            for (uint32_t j = 0; j < m; j++) {
                const float *B = &box[4 * (size_t)j];
                int64_t cx0 = cell_of(B[0], g.x0, g.sx, g.gx), cy0 = cell_of(B[1], g.y0, g.sy, g.gy);
                int64_t cx1 = cell_hi(B[2], cx0, g.x0, g.sx, g.gx), cy1 = cell_hi(B[3], cy0, g.y0, g.sy, g.gy);
                entries += (uint64_t)(cx1 - cx0 + 1) * (uint64_t)(cy1 - cy0 + 1);
                for (int64_t y = cy0; y <= cy1; y++)
                    for (int64_t x = cx0; x <= cx1; x++)
                        start[(size_t)(y * g.gx + x) + 1]++;
            }
            if (entries <= 8ull * m + 4096 || (g.gx == 1 && g.gy == 1))
                break;
            g.gx = (g.gx + 1) / 2;
            g.gy = (g.gy + 1) / 2;
        }
        items = entries <= UINT32_MAX ? bake__malloc(bake__mul_size((size_t)entries, sizeof *items)) : NULL;
        if (!items) {
            bake_free(ids);
            bake_free(box);
            bake_free(start);
            return BAKE_ERR_NOMEM;
        }
        for (size_t k = 0; k < ncells; k++)
            start[k + 1] += start[k];
        for (uint32_t j = 0; j < m; j++) {
            const float *B = &box[4 * (size_t)j];
            int64_t cx0 = cell_of(B[0], g.x0, g.sx, g.gx), cy0 = cell_of(B[1], g.y0, g.sy, g.gy);
            int64_t cx1 = cell_hi(B[2], cx0, g.x0, g.sx, g.gx), cy1 = cell_hi(B[3], cy0, g.y0, g.sy, g.gy);
            for (int64_t y = cy0; y <= cy1; y++)
                for (int64_t x = cx0; x <= cx1; x++)
                    items[start[(size_t)(y * g.gx + x)]++] = j;
        }
        /* start[k] is now the end of cell k; shift back to the starts */
        for (size_t k = ncells; k > 0; k--)
            start[k] = start[k - 1];
        start[0] = 0;
        const uint64_t budget = 64ull * m + (1ull << 22);
        /* the pairs of each cell, up to where it matters: the memo pays for its
         * sort only where cells are crowded (stacked UVs); where they are not,
         * every triangle is a group of its own. Only the speed depends on it. */
        const uint64_t crowded = 128ull * m, most_cap = budget > crowded ? budget : crowded;
        uint64_t most = 0;
        for (size_t cell = 0; cell < ncells && most <= most_cap; cell++) {
            uint64_t n = start[cell + 1] - start[cell];
            most += n * (n - 1) / 2 * (n > 1);
        }
        group = bake__malloc(bake__mul_size(m, sizeof *group));
        order = bake__malloc(m);
        memo = bake__calloc((size_t)1 << MEMO_BITS, sizeof *memo);
        if (group && most <= crowded)
            for (uint32_t j = 0; j < m; j++)
                group[j] = BV_NO_GROUP;
        if (!group || !order || !memo || (most > crowded && !tri_groups(c, ids, m, group, order))) {
            bake_free(ids);
            bake_free(box);
            bake_free(start);
            bake_free(items);
            bake_free(group);
            bake_free(order);
            bake_free(memo);
            return BAKE_ERR_NOMEM;
        }
        /* (on stacked UVs the pairs found before the budget ran out would take
         * 16 bytes each, a gigabyte for a million triangles, for nothing) */
        plist_lost = over_budget(&g, start, items, ncells, box, budget, most);
        const double progress_every = ncells / 16.0 + 1;
        double next_progress = progress_every;
        for (size_t cell = 0; cell < ncells && !truncated; cell++) {
            if ((double)cell >= next_progress) {
                bv_progress(c, "uv.overlap", 0.3 + 0.45 * (double)cell / (double)ncells);
                next_progress += progress_every;
            }
            const uint32_t *L = items + start[cell];
            uint32_t n = start[cell + 1] - start[cell];
            int64_t cx = (int64_t)(cell % (size_t)g.gx), cy = (int64_t)(cell / (size_t)g.gx);
            for (uint32_t a = 0; a + 1 < n && !truncated; a++) {
                const float *A = &box[4 * (size_t)L[a]];
                for (uint32_t b = a + 1; b < n; b++) {
                    const float *B = &box[4 * (size_t)L[b]];
                    if (!(A[0] < B[2] && B[0] < A[2] && A[1] < B[3] && B[1] < A[3]))
                        continue;
                    float mx = A[0] > B[0] ? A[0] : B[0], my = A[1] > B[1] ? A[1] : B[1];
                    if (cell_of(mx, g.x0, g.sx, g.gx) != cx || cell_of(my, g.y0, g.sy, g.gy) != cy)
                        continue;
                    if (++tests > budget) {
                        truncated = 1;
                        break;
                    }
                    uint32_t ti = ids[L[a]], tj = ids[L[b]];
                    pair_memo *mo = NULL;
                    int hit = 0, k = 0;
                    double ai, in_unit = 0;
                    if (group[L[a]] != BV_NO_GROUP && group[L[b]] != BV_NO_GROUP)
                        mo = memo_slot(memo, group[L[a]], group[L[b]], order[L[a]], order[L[b]],
                                       c->uv_area[tj] < 0, &hit);
                    if (hit && ex->count >= ex->cap) {
                        if (mo->state == 1)
                            continue;
                        ai = mo->ai;
                        in_unit = mo->in_unit;
                    } else {
                        pt P[3], Q[3];
                        load_tri(c, ti, P);
                        load_tri(c, tj, Q);
                        int sep = separates(P, Q) || separates(Q, P);
                        if (mo)
                            *mo = (pair_memo){group[L[a]], group[L[b]], order[L[a]], order[L[b]],
                                              c->uv_area[tj] < 0, 1, 0, 0};
                        if (sep)
                            continue;
                        /* clip P by Q (Q's edges counter-clockwise) */
                        pt qc[3] = {Q[0], Q[1], Q[2]};
                        if (c->uv_area[tj] < 0) {
                            qc[1] = Q[2];
                            qc[2] = Q[1];
                        }
                        memcpy(buf, P, sizeof P);
                        k = clip_convex(buf, 3, tmp, qc, 3);
                        ai = fabs(poly_area(buf, k));
                        if (mo) {
                            pt cp[CLIP_MAX], ctmp[CLIP_MAX];
                            memcpy(cp, buf, (size_t)k * sizeof *cp);
                            in_unit = area_in_unit(cp, k, ctmp);
                            mo->state = 2;
                            mo->ai = ai;
                            mo->in_unit = in_unit;
                        }
                    }
                    double amin = fabs(c->uv_area[ti]) < fabs(c->uv_area[tj]) ? fabs(c->uv_area[ti])
                                                                              : fabs(c->uv_area[tj]);
                    if (!(ai > BV_OVERLAP_REL * amin))
                        continue;
                    pairs++;
                    area += ai;
                    r->triangle_flags[ti] |= BAKE_TRI_OVERLAP;
                    r->triangle_flags[tj] |= BAKE_TRI_OVERLAP;
                    if (ex->count < ex->cap) {
                        bake_example e = bv_example();
                        e.triangle = ti < tj ? ti : tj;
                        e.other = ti < tj ? tj : ti;
                        e.island = r->triangle_island[e.triangle];
                        e.value = ai;
                        double sx = 0, sy = 0;
                        for (int q = 0; q < k; q++) {
                            sx += buf[q].x;
                            sy += buf[q].y;
                        }
                        e.u = sx / k;
                        e.v = sy / k;
                        bv_add_example(ex, &e);
                    }
                    if (!mo)
                        in_unit = area_in_unit(buf, k, tmp);
                    cover_overlap += in_unit;
                    if (!plist_lost && pairs > plist_cap) {
                        size_t cap = plist_cap ? 2 * plist_cap : 256;
                        ov_pair *np = bake__realloc(plist, bake__mul_size(cap, sizeof *np));
                        if (np) {
                            plist = np;
                            plist_cap = cap;
                        } else {
                            plist_lost = 1;
                        }
                    }
                    if (!plist_lost)
                        plist[pairs - 1] = (ov_pair){L[a], L[b], in_unit};
                }
            }
        }
    }
    bake_free(group);
    bake_free(order);
    bake_free(memo);
    uint64_t tris = 0;
    for (uint32_t j = 0; j < m; j++)
        tris += (r->triangle_flags[ids[j]] & BAKE_TRI_OVERLAP) != 0;
    r->overlap_pairs = pairs;
    r->overlap_triangles = tris;
    r->overlap_area = area;
    r->overlap_percent = r->uv_area > 0 ? 100.0 * area / r->uv_area : 0;
    if (pairs) {
        int above = r->overlap_percent > c->d.overlap_threshold;
        bv_note_set(c, BAKE_CHECK_UV_OVERLAP, pairs, above ? BAKE_SEVERITY_ERROR : BAKE_SEVERITY_WARNING,
                    "%llu pairs of UV triangles overlap (%llu triangles), intersection area %.6g = "
                    "%.4g%% of the layout's UV area (%s the %.4g%% threshold)%s",
                    (unsigned long long)pairs, (unsigned long long)tris, area, r->overlap_percent,
                    above ? "above" : "at or below", c->d.overlap_threshold,
                    truncated ? "; stopped after the pair budget: a lower bound" : "");
    }
    /* coverage */
    double t0 = bv_now();
    double inside = 0;
    double *inside_of = pairs ? bake__malloc(bake__mul_size(m ? m : 1, sizeof *inside_of)) : NULL;
    for (uint32_t j = 0; j < m; j++) {
        const float *B = &box[4 * (size_t)j];
        double a = fabs(c->uv_area[ids[j]]);
        if (!(B[0] >= 0 && B[1] >= 0 && B[2] <= 1 && B[3] <= 1)) {
            a = 0;
            if (!(B[2] <= 0 || B[3] <= 0 || B[0] >= 1 || B[1] >= 1)) {
                load_tri(c, ids[j], buf);
                a = area_in_unit(buf, 3, tmp);
            }
        }
        inside += a;
        if (inside_of)
            inside_of[j] = a;
    }
    double cov = inside - cover_overlap;
    int exact = !pairs, bounded = 0;
    if (pairs && inside_of && !plist_lost && !truncated) {
        double u = coverage_exact(c, ids, m, inside_of, plist, pairs, &exact);
        if (u >= 0)
            cov = u;
        else
            exact = 0;
    }
    bounded = !exact;
    r->coverage = cov < 0 ? 0 : cov > 1 ? 1 : cov;
    bv_note_set(c, BAKE_CHECK_UV_COVERAGE, m, BAKE_SEVERITY_INFO,
                "the UV triangles cover %.4g%% of [0,1]^2 (overlap counted once%s)",
                100 * r->coverage, bounded ? "; a lower bound: the overlap was too large to resolve exactly" : "");
    /* Texels carry the hairs: a layout that leaves nearly all of the texture
     * empty (a long thin chart scaled to fit, UVs in one corner) gets few
     * texels on the surface and few hairs. A bounded coverage is only a lower
     * bound, so it says nothing here. */
    const double ts = c->d.texture_size;
    if (!bounded && r->coverage > 0 && r->coverage < BV_LOW_COVERAGE)
        bv_note_set(c, BAKE_CHECK_UV_LOW_COVERAGE, 1, BAKE_SEVERITY_WARNING,
                    "the UV triangles cover only %.3g%% of [0,1]^2 (under %g%%): about %.0f texels of "
                    "the %ux%u texture carry the surface, so the hair map holds few hairs (scale "
                    "the UVs up, or cut a long thin chart)",
                    100 * r->coverage, 100 * BV_LOW_COVERAGE, r->coverage * ts * ts,
                    c->d.texture_size, c->d.texture_size);
    bake_free(inside_of);
    bake_free(plist);
    *coverage_seconds = bv_now() - t0;
    bake_free(ids);
    bake_free(box);
    bake_free(start);
    bake_free(items);
    return BAKE_OK;
}
