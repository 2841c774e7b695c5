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
#include <string.h>

#include "geom.h"
#include "hair_internal.h"

typedef struct seam_ctx {
    const float *uv;
    uint32_t size;
    double band;
    const uint8_t *covered; /* size^2: the centre lies in some triangle */
    const uint8_t *orig;    /* level 0 as the raster left it */
    uint8_t *tex;           /* level 0, changed */
    float *best;            /* size^2: distance to the nearest claiming edge (gutter texels; where src) */
    uint32_t *src;          /* size^2: 1 + the texel that claim reads, 0 none (size <= 16384): zeroed
                             * memory, so pages no claim reaches are never written */
} seam_ctx;

static void tpt(const seam_ctx *c, uint32_t v, double p[2])
{
    p[0] = (double)c->uv[2 * (size_t)v] * c->size;
    p[1] = (double)c->uv[2 * (size_t)v + 1] * c->size;
}

static void merge(uint8_t *dst, const uint8_t *s)
{
    if (bake_hair_texel_key(s) > bake_hair_texel_key(dst)) {
        dst[0] = s[0];
        dst[1] = s[1];
    }
}

/* Every triangle's covered texel centres (a centre on an edge counts), into covered. */
static void cover(const bake_mesh *m, const float *uv, const uint8_t *skip, uint32_t size, uint8_t *covered)
{
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *ix = &m->indices[3 * (size_t)t];
        if ((skip && skip[t]) || !bake_corner_uvs_finite(uv, ix))
            continue;
        double x[3], y[3];
        for (int i = 0; i < 3; i++) {
            x[i] = (double)uv[2 * (size_t)ix[i]] * size;
            y[i] = (double)uv[2 * (size_t)ix[i] + 1] * size;
        }
        double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (area == 0 || !isfinite(area))
            continue;
        const double sg = area > 0 ? 1 : -1;
        double lx = fmin(x[0], fmin(x[1], x[2])), hx = fmax(x[0], fmax(x[1], x[2]));
        double ly = fmin(y[0], fmin(y[1], y[2])), hy = fmax(y[0], fmax(y[1], y[2]));
        int64_t x0 = (int64_t)fmax(0, floor(lx - 0.5)), x1 = (int64_t)fmin(size - 1.0, ceil(hx - 0.5));
        int64_t y0 = (int64_t)fmax(0, floor(ly - 0.5)), y1 = (int64_t)fmin(size - 1.0, ceil(hy - 0.5));
        for (int64_t py = y0; py <= y1; py++)
            for (int64_t px = x0; px <= x1; px++) {
                double cx = px + 0.5, cy = py + 0.5;
                int in = 1;
                for (int i = 0; i < 3 && in; i++) {
                    int j = (i + 1) % 3;
                    double f = sg * ((x[j] - x[i]) * (cy - y[i]) - (y[j] - y[i]) * (cx - x[i]));
                    in = f >= 0;
                }
                if (in)
                    covered[(size_t)py * size + (size_t)px] = 1;
            }
    }
}

/* One side of a border edge: t's edge a-b (third corner ct) against the neighbour's
 * a2-b2 (third corner c2), the same surface edge. */
static void side(seam_ctx *c, uint32_t a, uint32_t b, uint32_t ct, uint32_t a2, uint32_t b2, uint32_t c2)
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
        return; /* no UV extent: nothing to continue */
    if (ct_side > 0) {
        n[0] = -n[0];
        n[1] = -n[1];
    }
    if (c2_side < 0) {
        n2[0] = -n2[0];
        n2[1] = -n2[1];
    }
    const double S = c->size, w = c->band, len = sqrt(l2), w2 = w * w * (1 + 1e-9);
    int64_t x0 = (int64_t)fmax(0, floor(fmin(A[0], B[0]) - w)), x1 = (int64_t)fmin(S - 1, ceil(fmax(A[0], B[0]) + w));
    int64_t y0 = (int64_t)fmax(0, floor(fmin(A[1], B[1]) - w)), y1 = (int64_t)fmin(S - 1, ceil(fmax(A[1], B[1]) + w));
    for (int64_t py = y0; py <= y1; py++)
        for (int64_t px = x0; px <= x1; px++) {
            const double dx = px + 0.5 - A[0], dy = py + 0.5 - A[1];
            const double s = (dx * e[0] + dy * e[1]) / l2, h = (dx * n[0] + dy * n[1]) / l2;
            const double sc = s < 0 ? 0 : s > 1 ? 1 : s;
            const double ex = dx - sc * e[0], ey = dy - sc * e[1], d2 = ex * ex + ey * ey;
            if (d2 > w2) /* surely past the band (w2 a little over w^2): hypot's d would be too */
                continue;
            const double d = hypot(ex, ey);
            if (!(d <= w))
                continue;
            const double qx = A2[0] + s * e2[0] + h * n2[0], qy = A2[1] + s * e2[1] + h * n2[1];
            if (!(qx >= 0 && qx < S && qy >= 0 && qy < S))
                continue;
            const size_t i = (size_t)py * c->size + (size_t)px;
            const size_t q = (size_t)qy * c->size + (size_t)qx;
            if (!c->covered[i] && h >= 0) {
                if (!c->src[i] || d < c->best[i]) { /* ties: the earlier edge */
                    c->best[i] = (float)d;
                    c->src[i] = (uint32_t)q + 1;
                }
            } else if (c->covered[i] && h < 0 && -h * len <= w && !c->covered[q]) {
                merge(c->tex + 2 * i, c->orig + 2 * q); /* the neighbour's hairs over the cut */
            }
        }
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
    const size_t texels = (size_t)size * size;
    seam_ctx c = {uv, size, band, NULL, NULL, level[0], NULL, NULL};
    uint8_t *covered = bake_calloc(texels, 1), *orig = bake_malloc(texels * 2);
    float *best = bake_malloc(texels * sizeof *best);
    uint32_t *src = bake_calloc(texels, sizeof *src);
    if (!covered || !orig || !best || !src) {
        bake_free(covered);
        bake_free(orig);
        bake_free(best);
        bake_free(src);
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: hair map seams: out of memory for %ux%u",
                              m->source ? m->source : "mesh", size, size);
    }
    memcpy(orig, level[0], texels * 2);
    cover(m, uv, skip, size, covered);
    c.covered = covered;
    c.orig = orig;
    c.best = best;
    c.src = src;
    for (uint32_t e = 0; e < edges->edge_count; e++) {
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
        side(&c, a0, a1, ac, b0, b1, bc);
        side(&c, b0, b1, bc, a0, a1, ac);
    }
    uint64_t ng = 0, ni = 0;
    for (size_t i = 0; i < texels; i++) {
        if (src[i])
            merge(level[0] + 2 * i, orig + 2 * (size_t)(src[i] - 1));
        if (level[0][2 * i] != orig[2 * i] || level[0][2 * i + 1] != orig[2 * i + 1]) {
            if (covered[i])
                ni++;
            else
                ng++;
        }
    }
    bake_free(covered);
    bake_free(orig);
    bake_free(best);
    bake_free(src);
    for (uint32_t l = 1, s = size; l < levels; l++, s /= 2)
        bake_hair_mip_down(level[l - 1], s, level[l]);
    if (gutter_texels)
        *gutter_texels = ng;
    if (inner_texels)
        *inner_texels = ni;
    return BAKE_OK;
}
