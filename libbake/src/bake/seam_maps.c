/* seam_maps.c — the groom and the base colour continued over the cuts of a fur UV layout
 * (bake__seams_groom, bake__seams_color in seams.h); seams.c does the same for the hair map.
 *
 * Texel space as in seams.c: texel (x, y) covers [x, x + 1) x [y, y + 1) of uv * size. Each
 * empty gutter texel near a cut takes the texel at the same surface point in the chart across
 * it, found by unfolding the neighbour face about the shared edge.
 */
#include "seams.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geom.h"

typedef struct maps_ctx {
    const float *uv;
    uint32_t size;
    double band;
    const uint8_t *covered; /* size^2: the texture's own drawn texels (1), 0 elsewhere */
} maps_ctx;

static void tpt(const maps_ctx *c, uint32_t v, double p[2])
{
    p[0] = (double)c->uv[2 * (size_t)v] * c->size;
    p[1] = (double)c->uv[2 * (size_t)v + 1] * c->size;
}

/* --- The groom and the base colour over the cuts (bake__seams_groom, bake__seams_color) ---------- */

/* Border edge e as two sides: corners (from, to, third) of each face, the second face's from and to
 * on the first's welded vertices; 0 when e is no cut of the layout (seams.h). */
static int cut_of(const bake_mesh *m, const bake__seam_cuts *cu, uint32_t e, uint32_t *ha_out, uint32_t *hb_out,
                  uint32_t a[3], uint32_t b[3])
{
    const bake__edges *edges = cu->edges;
    if (bake__edge_faces(edges, e) != 2)
        return 0;
    const uint32_t ha = edges->he[edges->first[e]], hb = edges->he[edges->first[e] + 1];
    if (cu->skip && (cu->skip[ha / 3] || cu->skip[hb / 3]))
        return 0;
    bake__seam_he_corners(m, ha, &a[0], &a[1], &a[2]);
    bake__seam_he_corners(m, hb, &b[0], &b[1], &b[2]);
    const uint32_t *remap = cu->weld->remap;
    if (remap[b[0]] != remap[a[0]]) {
        uint32_t tmp = b[0];
        b[0] = b[1];
        b[1] = tmp;
    }
    if (remap[b[0]] != remap[a[0]] || remap[b[1]] != remap[a[1]])
        return 0;
    if (!bake__corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)(ha / 3)]) ||
        !bake__corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)(hb / 3)]))
        return 0;
    if (bake__seam_same_uv(cu->uv, a[0], b[0]) && bake__seam_same_uv(cu->uv, a[1], b[1]))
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

static int unfold_make(const maps_ctx *c, const uint32_t a[3], const uint32_t b[3], unfold *u)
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
static int weights_in(const maps_ctx *c, const bake_mesh *m, uint32_t t, const double p[2], double w[3])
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
static uint32_t walk_to(const bake_mesh *m, const bake__seam_cuts *cu, const maps_ctx *c, uint32_t t,
                        const double p[2], double w[3])
{
    const bake__edges *edges = cu->edges;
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
        if (e == BAKE_NO_EDGE || bake__edge_faces(edges, e) != 2)
            return UINT32_MAX;
        const uint32_t h2 = edges->he[edges->first[e]] == h ? edges->he[edges->first[e] + 1] : edges->he[edges->first[e]];
        const uint32_t t2 = h2 / 3;
        if ((cu->skip && cu->skip[t2]) || !bake__corner_uvs_finite(cu->uv, &m->indices[3 * (size_t)t2]))
            return UINT32_MAX;
        uint32_t f, to, third, f2, to2, third2;
        bake__seam_he_corners(m, h, &f, &to, &third);
        bake__seam_he_corners(m, h2, &f2, &to2, &third2);
        if (cu->weld->remap[f2] != cu->weld->remap[f]) {
            uint32_t tmp = f2;
            f2 = to2;
            to2 = tmp;
        }
        if (!bake__seam_same_uv(cu->uv, f, f2) || !bake__seam_same_uv(cu->uv, to, to2))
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
static void claim_side(const maps_ctx *c, const unfold *u, uint32_t tag, float *best, uint32_t *who)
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
    maps_ctx c;      /* c.covered: the texture's own drawn texels (1), 0 elsewhere */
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
static bake_result claims_make(const bake_mesh *m, const bake__seam_cuts *cu, uint32_t size, const uint8_t *drawn,
                               const char *what, claims *k, bake_error *err)
{
    memset(k, 0, sizeof *k);
    const size_t texels = (size_t)size * size;
    k->best = bake__malloc(texels * sizeof *k->best);
    k->who = bake__calloc(texels, sizeof *k->who);
    if (!k->best || !k->who) {
        claims_free(k);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: %s seams: out of memory for %ux%u",
                              m->source ? m->source : "mesh", what, size, size);
    }
    k->c = (maps_ctx){cu->uv, size, cu->band, drawn};
    uint32_t cap = 0;
    for (uint32_t e = 0; e < cu->edges->edge_count; e++) {
        uint32_t ha, hb, a[3], b[3];
        if (!cut_of(m, cu, e, &ha, &hb, a, b))
            continue;
        if (k->nsides + 2 > cap) {
            cap = cap ? 2 * cap : 1024;
            cut_side *g = bake__realloc(k->sides, (size_t)cap * sizeof *g);
            if (!g) {
                claims_free(k);
                return bake__error_set(err, BAKE_ERR_NOMEM, "%s: %s seams: out of memory",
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
static uint32_t claim_get(const bake_mesh *m, const bake__seam_cuts *cu, const claims *k, size_t i, uint32_t a[3],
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

bake_result bake__seams_color(const bake_mesh *m, const bake__seam_cuts *cu, uint32_t size, float *lin,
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

/* The groom's claims over texels [part's half) (bake__run2): each writes its own texel only, from
 * texels no claim writes, so the halves do not meet. */
typedef struct groom_job {
    const bake_mesh *m;
    const bake__seam_cuts *cu;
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
    for (size_t i = bake__part_begin(texels, part), end = bake__part_end(texels, part); i < end; i++) {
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

bake_result bake__seams_groom(const bake_mesh *m, const bake__seam_cuts *cu, uint32_t size, uint8_t *tex,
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
    bake__run2(groom_part, &job, size >= 256 ? 2 : 1);
    for (size_t i = 0; i < texels; i++)
        if (k.who[i])
            mask[i] = 1; /* continued: a source for the dilation, once no claim reads any more */
    claims_free(&k);
    return BAKE_OK;
}
