/* groom.c — the groom texture (GROM) and the fur layout's scale for GSHP (bake/groom.h).
 *
 * Per triangle of the fur UV layout: the texel centres it covers (bounding box, three edge
 * functions, a centre on an edge belongs to the triangle), the barycentric point there, the
 * interpolated frame and source, the lean vector written as RG8. Then the gutters are grown
 * from their covered neighbours. Everything is a pure function of the mesh and desc.
 */
#include "bake/groom.h"
#include "bake/image.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "bake_internal.h"
#include "geom.h"
#include "seams.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

const char *bake_groom_source_name(bake_groom_source s)
{
    static const char *const names[] = {"none", "comb", "comb-map", "attribute"};
    return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "unknown";
}

static int in_range(double x, double lo, double hi) { return isfinite(x) && x >= lo && x <= hi; }

bake_result bake_groom_check(const bake_groom_desc *d, double L, bake_error *err)
{
    if (!d)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "groom: no desc");
    if (d->has_comb) {
        double n = sqrt(d->comb[0] * d->comb[0] + d->comb[1] * d->comb[1] + d->comb[2] * d->comb[2]);
        if (!(n > 0) || !isfinite(n))
            return bake__error_set(err, BAKE_ERR_ARGUMENT, "--comb %g,%g,%g: the direction needs a finite, "
                                  "non-zero length", d->comb[0], d->comb[1], d->comb[2]);
    }
    if (d->has_comb && d->comb_map)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--comb and --comb-map: give one of them");
    if (d->has_lean && !d->has_comb && !d->comb_map)
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "--lean %g without --comb or --comb-map: a lean needs a direction", d->lean_deg);
    if (d->has_lean && !in_range(d->lean_deg, 0, BAKE_GROOM_MAX_LEAN))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--lean %g: degrees from the normal, 0..%g", d->lean_deg,
                              BAKE_GROOM_MAX_LEAN);
    if (d->comb_map && (d->comb_map_w == 0 || d->comb_map_h == 0))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--comb-map: the image has no size");
    if (!in_range(d->clump_size, 0, INFINITY))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--clump-size %g: world units, >= 0", d->clump_size);
    if (!in_range(d->clump, 0, 1))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--clump %g: 0..1", d->clump);
    if (!in_range(d->curl, 0, BAKE_GROOM_MAX_CURL))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--curl %g: turns per hair length, 0..%g", d->curl,
                              BAKE_GROOM_MAX_CURL);
    if (!in_range(d->curl_radius, 0, L))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "--curl-radius %g: world units, 0..the hair length %g",
                              d->curl_radius, L);
    return BAKE_OK;
}

void bake_groom_free(bake_groom *g)
{
    if (!g)
        return;
    bake_free(g->texels);
    bake_free(g);
}

typedef struct ratio_w {
    double ratio, weight;
} ratio_w;

static int by_ratio(const void *a, const void *b)
{
    double x = ((const ratio_w *)a)->ratio, y = ((const ratio_w *)b)->ratio;
    return x < y ? -1 : x > y;
}

static void sub3(const float *a, const float *b, double o[3])
{
    for (int k = 0; k < 3; k++)
        o[k] = (double)a[k] - (double)b[k];
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(double a[3])
{
    double n = sqrt(dot3(a, a));
    if (n > 0)
        for (int k = 0; k < 3; k++)
            a[k] /= n;
    return n;
}

/* sqrt(uv_area / world_area) of triangle t and its world area; 0 when it has none. */
static double tri_ratio(const bake_mesh *m, const float *uv, uint32_t t, double *wa_out)
{
    const uint32_t *ix = &m->indices[3 * (size_t)t];
    *wa_out = 0;
    if (!bake__corner_uvs_finite(uv, ix))
        return 0;
    double e1[3], e2[3], c[3];
    sub3(&m->positions[3 * (size_t)ix[1]], &m->positions[3 * (size_t)ix[0]], e1);
    sub3(&m->positions[3 * (size_t)ix[2]], &m->positions[3 * (size_t)ix[0]], e2);
    cross3(e1, e2, c);
    double wa = 0.5 * sqrt(dot3(c, c));
    const float *a = &uv[2 * (size_t)ix[0]], *b = &uv[2 * (size_t)ix[1]], *d = &uv[2 * (size_t)ix[2]];
    double ua = 0.5 * fabs(bake__orient2(a[0], a[1], b[0], b[1], d[0], d[1]));
    double q = sqrt(ua / wa);
    if (!(wa > 0) || !isfinite(wa) || !(q > 0) || !isfinite(q))
        return 0;
    *wa_out = wa;
    return q;
}

/* The area-weighted median of sqrt(uv_area / world_area) (the smallest ratio whose triangles
 * and the smaller ones hold half the area); 1 for a mesh without any; NAN out of memory. Exact
 * (to a rounding of exp(log q)) without sorting every triangle: a histogram over log(ratio) finds the bin that holds the
 * median, and only that bin's triangles are sorted. */
#define MEDIAN_BINS 4096
static double uv_per_world(const bake_mesh *m, const float *uv)
{
    const uint32_t T = m->triangle_count;
    ratio_w *all = bake__malloc(bake__mul_size(T ? T : 1, sizeof *all));
    double *bins = bake__calloc(MEDIAN_BINS, sizeof *bins);
    if (!all || !bins) {
        bake_free(all);
        bake_free(bins);
        return NAN;
    }
    double lo = INFINITY, hi = -INFINITY, total = 0;
    for (uint32_t t = 0; t < T; t++) {
        double q = tri_ratio(m, uv, t, &all[t].weight);
        all[t].ratio = q > 0 ? log(q) : NAN; /* log(q) for now; q again below */
        if (q > 0) {
            lo = all[t].ratio < lo ? all[t].ratio : lo;
            hi = all[t].ratio > hi ? all[t].ratio : hi;
            total += all[t].weight;
        }
    }
    double med = 1.0;
    if (total > 0) {
        const double scale = hi > lo ? (MEDIAN_BINS - 1) / (hi - lo) : 0;
        for (uint32_t t = 0; t < T; t++)
            if (all[t].ratio == all[t].ratio)
                bins[(uint32_t)((all[t].ratio - lo) * scale)] += all[t].weight;
        double below = 0;
        uint32_t bin = 0;
        for (; bin < MEDIAN_BINS - 1 && below + bins[bin] < 0.5 * total; bin++)
            below += bins[bin];
        /* the median bin's triangles, sorted, packed at the front of all */
        uint32_t n = 0;
        for (uint32_t t = 0; t < T; t++)
            if (all[t].ratio == all[t].ratio && (uint32_t)((all[t].ratio - lo) * scale) == bin)
                all[n++] = (ratio_w){exp(all[t].ratio), all[t].weight};
        qsort(all, n, sizeof *all, by_ratio);
        double acc = below;
        med = n ? all[n - 1].ratio : 1.0;
        for (uint32_t i = 0; i < n; i++) {
            acc += all[i].weight;
            if (acc >= 0.5 * total) {
                med = all[i].ratio;
                break;
            }
        }
    }
    bake_free(all);
    bake_free(bins);
    return med;
}

/* The lean towards direction p (in the tangent plane, not normalised) of a source whose
 * direction made angle alpha with the normal's line (sin_alpha = |p| / |d|), theta the full
 * lean: fades to straight over the last BAKE_GROOM_FADE_DEG degrees. */
#define SIN_FADE 0.17364817766693033 /* sin(BAKE_GROOM_FADE_DEG) */
static void lean_towards(const double p[3], double sin_alpha, double theta, double sin_theta, double L[3])
{
    L[0] = L[1] = L[2] = 0;
    double n = sqrt(dot3(p, p));
    if (!(n > 1e-12) || !(theta > 0))
        return;
    double s;
    if (sin_alpha >= SIN_FADE) {
        s = sin_theta; /* past the fade */
    } else {
        double x = asin(sin_alpha) / DEG / BAKE_GROOM_FADE_DEG;
        x = x < 0 ? 0 : x > 1 ? 1 : x;
        s = sin(theta * x * x * (3 - 2 * x));
    }
    for (int k = 0; k < 3; k++)
        L[k] = s * p[k] / n;
}

/* Bilinear R and G of an RGBA8 image at (u, v) (row 0 = v 0), clamped at the border. */
static void sample_rg(const uint8_t *img, uint32_t w, uint32_t h, double u, double v, double out[2])
{
    double x = u * w - 0.5, y = v * h - 0.5;
    x = x < 0 ? 0 : (x > w - 1 ? w - 1 : x);
    y = y < 0 ? 0 : (y > h - 1 ? h - 1 : y);
    uint32_t x0 = (uint32_t)x, y0 = (uint32_t)y;
    uint32_t x1 = x0 + 1 < w ? x0 + 1 : x0, y1 = y0 + 1 < h ? y0 + 1 : y0;
    double fx = x - x0, fy = y - y0;
    for (int c = 0; c < 2; c++) {
        double a = img[4 * ((size_t)y0 * w + x0) + c], b = img[4 * ((size_t)y0 * w + x1) + c];
        double q = img[4 * ((size_t)y1 * w + x0) + c], d = img[4 * ((size_t)y1 * w + x1) + c];
        out[c] = (a + (b - a) * fx) * (1 - fy) + (q + (d - q) * fx) * fy;
    }
}

typedef struct groom_ctx {
    const bake_mesh *m;
    const bake_groom_desc *d;
    bake_groom_source source;
    double theta;       /* comb, comb map: the full lean in radians */
    double sin_theta;
    double comb[3];     /* unit */
    const float *muv;   /* the comb map's UV set */
} groom_ctx;

/* The comb map's direction on triangle ix: world vectors of a unit step in map u and v
 * (the Jacobian E D^-1); 0 when the map UVs are not finite or degenerate there. */
static int map_jacobian(const groom_ctx *c, const uint32_t *ix, double ju[3], double jv[3])
{
    const float *uv = c->muv;
    if (!bake__corner_uvs_finite(uv, ix))
        return 0;
    double e1[3], e2[3];
    sub3(&c->m->positions[3 * (size_t)ix[1]], &c->m->positions[3 * (size_t)ix[0]], e1);
    sub3(&c->m->positions[3 * (size_t)ix[2]], &c->m->positions[3 * (size_t)ix[0]], e2);
    double d1u = uv[2 * (size_t)ix[1]] - uv[2 * (size_t)ix[0]], d1v = uv[2 * (size_t)ix[1] + 1] - uv[2 * (size_t)ix[0] + 1];
    double d2u = uv[2 * (size_t)ix[2]] - uv[2 * (size_t)ix[0]], d2v = uv[2 * (size_t)ix[2] + 1] - uv[2 * (size_t)ix[0] + 1];
    double det = d1u * d2v - d2u * d1v;
    if (det == 0 || !isfinite(det))
        return 0;
    /* [ju jv] = [e1 e2] D^-1, D = [d1 d2] as columns */
    for (int k = 0; k < 3; k++) {
        ju[k] = (e1[k] * d2v - e2[k] * d1v) / det;
        jv[k] = (-e1[k] * d2u + e2[k] * d1u) / det;
    }
    return 1;
}

/* The texel's lean vector L (world, tangent plane at N) at barycentrics b on triangle ix. */
static void texel_lean(const groom_ctx *c, const uint32_t *ix, const double b[3], const double N[3],
                       int have_j, const double ju[3], const double jv[3], double L[3])
{
    L[0] = L[1] = L[2] = 0;
    if (c->source == BAKE_GROOM_COMB) {
        double dn = dot3(c->comb, N), p[3];
        for (int k = 0; k < 3; k++)
            p[k] = c->comb[k] - dn * N[k];
        lean_towards(p, sqrt(dot3(p, p)), c->theta, c->sin_theta, L);
    } else if (c->source == BAKE_GROOM_ATTRIBUTE) {
        double v[3] = {0, 0, 0}, p[3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++)
                v[k] += b[i] * c->m->comb[3 * (size_t)ix[i] + k];
        double s = sqrt(dot3(v, v));
        if (!(s > 1e-6) || !isfinite(s))
            return;
        double dn = dot3(v, N);
        for (int k = 0; k < 3; k++)
            p[k] = v[k] - dn * N[k];
        double theta = asin(s > 1 ? 1 : s);
        if (theta > BAKE_GROOM_MAX_LEAN * DEG)
            theta = BAKE_GROOM_MAX_LEAN * DEG;
        lean_towards(p, sqrt(dot3(p, p)) / s, theta, sin(theta), L);
    } else if (c->source == BAKE_GROOM_COMB_MAP && have_j) {
        const float *uv = c->muv;
        double u = 0, v = 0, rg[2];
        for (int i = 0; i < 3; i++) {
            u += b[i] * uv[2 * (size_t)ix[i]];
            v += b[i] * uv[2 * (size_t)ix[i] + 1];
        }
        sample_rg(c->d->comb_map, c->d->comb_map_w, c->d->comb_map_h, u, v, rg);
        double mx = (rg[0] - 128.0) / 127.0, my = (rg[1] - 128.0) / 127.0;
        double s = sqrt(mx * mx + my * my);
        if (!(s > 0.5 / 127.0))
            return; /* (128, 128) within half a step: no lean */
        double p[3];
        for (int k = 0; k < 3; k++)
            p[k] = mx * ju[k] - my * jv[k]; /* green up the image: towards -v */
        double dn = dot3(p, N);
        for (int k = 0; k < 3; k++)
            p[k] -= dn * N[k];
        double theta = (s > 1 ? 1 : s) * c->theta;
        lean_towards(p, 1.0, theta, sin(theta), L);
    }
}

static uint8_t quantise(double g)
{
    double q = 128.0 + 127.0 * g;
    q = q < 1 ? 1 : q > 255 ? 255 : q;
    return (uint8_t)floor(q + 0.5);
}

/* One triangle's covered texel centres. */
static void raster(const groom_ctx *c, const float *uv, uint32_t t, uint32_t size, uint32_t row0, uint32_t row1,
                   uint8_t *tex, uint8_t *mask, uint64_t *leaning)
{
    const bake_mesh *m = c->m;
    const uint32_t *ix = &m->indices[3 * (size_t)t];
    if (!bake__corner_uvs_finite(uv, ix))
        return;
    double x[3], y[3];
    for (int i = 0; i < 3; i++) {
        x[i] = (double)uv[2 * (size_t)ix[i]] * size;
        y[i] = (double)uv[2 * (size_t)ix[i] + 1] * size;
    }
    double area = bake__orient2(x[0], y[0], x[1], y[1], x[2], y[2]);
    if (area == 0 || !isfinite(area))
        return;
    double lo_x = fmin(x[0], fmin(x[1], x[2])), hi_x = fmax(x[0], fmax(x[1], x[2]));
    double lo_y = fmin(y[0], fmin(y[1], y[2])), hi_y = fmax(y[0], fmax(y[1], y[2]));
    if (hi_x < 0.5 || hi_y < row0 + 0.5 || lo_x > size - 0.5 || lo_y > row1 - 0.5)
        return;
    int64_t x0 = (int64_t)ceil(lo_x - 0.5), x1 = (int64_t)floor(hi_x - 0.5);
    int64_t y0 = (int64_t)ceil(lo_y - 0.5), y1 = (int64_t)floor(hi_y - 0.5);
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < (int64_t)row0 ? (int64_t)row0 : y0;
    x1 = x1 > (int64_t)size - 1 ? (int64_t)size - 1 : x1;
    y1 = y1 > (int64_t)row1 - 1 ? (int64_t)row1 - 1 : y1;
    if (x0 > x1 || y0 > y1)
        return;
    double ju[3] = {0, 0, 0}, jv[3] = {0, 0, 0};
    const int have_j = c->source == BAKE_GROOM_COMB_MAP && map_jacobian(c, ix, ju, jv);
    const float *Nv[3], *Tv[3];
    for (int i = 0; i < 3; i++) {
        Nv[i] = &m->normals[3 * (size_t)ix[i]];
        Tv[i] = &m->tangents[4 * (size_t)ix[i]];
    }
    const double wsum = (double)Tv[0][3] + Tv[1][3] + Tv[2][3];
    const double w = wsum < 0 ? -1.0 : 1.0;
    for (int64_t py = y0; py <= y1; py++)
        for (int64_t px = x0; px <= x1; px++) {
            double cx = px + 0.5, cy = py + 0.5;
            double b[3] = {bake__orient2(x[1], y[1], x[2], y[2], cx, cy) / area,
                           bake__orient2(x[2], y[2], x[0], y[0], cx, cy) / area, 0};
            b[2] = 1 - b[0] - b[1];
            if (b[0] < 0 || b[1] < 0 || b[2] < 0)
                continue;
            double N[3] = {0, 0, 0}, T[3] = {0, 0, 0};
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++) {
                    N[k] += b[i] * Nv[i][k];
                    T[k] += b[i] * Tv[i][k];
                }
            if (!(norm3(N) > 0))
                continue;
            double tn = dot3(T, N);
            for (int k = 0; k < 3; k++)
                T[k] -= tn * N[k];
            if (!(norm3(T) > 0))
                continue;
            double B[3];
            cross3(N, T, B);
            for (int k = 0; k < 3; k++)
                B[k] *= w;
            double L[3];
            texel_lean(c, ix, b, N, have_j, ju, jv, L);
            double gx = dot3(L, T), gy = dot3(L, B);
            double gl = sqrt(gx * gx + gy * gy), cap = sin(BAKE_GROOM_MAX_LEAN * DEG);
            if (gl > cap) {
                gx *= cap / gl;
                gy *= cap / gl;
            }
            uint8_t *o = tex + 2 * ((size_t)py * size + (size_t)px);
            o[0] = quantise(gx);
            o[1] = quantise(gy);
            size_t i = (size_t)py * size + (size_t)px;
            if (!mask[i] && (o[0] != 128 || o[1] != 128))
                (*leaning)++;
            mask[i] = 1;
        }
}

/* The raster in two bands of rows, one per thread: each band takes every triangle in index order,
 * so a texel two triangles share gets the later one's value however the work is split. */
typedef struct raster_job {
    const groom_ctx *c;
    const float *uv;
    uint32_t size;
    uint8_t *tex, *mask;
    uint64_t leaning[2];
} raster_job;

static void raster_part(void *ctx, uint32_t part)
{
    raster_job *j = ctx;
    const uint32_t row0 = (uint32_t)bake__part_begin(j->size, part), row1 = (uint32_t)bake__part_end(j->size, part);
    for (uint32_t t = 0; t < j->c->m->triangle_count; t++)
        raster(j->c, j->uv, t, j->size, row0, row1, j->tex, j->mask, &j->leaning[part]);
}

/* Gutters: BAKE_GROOM_DILATE rings, each texel the mean of its 8 neighbours filled before. */
static void dilate(uint8_t *tex, uint8_t *mask, uint32_t size)
{
    for (uint8_t pass = 1; pass <= BAKE_GROOM_DILATE; pass++) {
        for (uint32_t y = 0; y < size; y++)
            for (uint32_t x = 0; x < size; x++) {
                size_t i = (size_t)y * size + x;
                if (mask[i])
                    continue;
                unsigned sr = 0, sg = 0, n = 0;
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int64_t nx = (int64_t)x + dx, ny = (int64_t)y + dy;
                        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= size || ny >= size)
                            continue;
                        size_t j = (size_t)ny * size + (size_t)nx;
                        if (mask[j] && mask[j] <= pass) {
                            sr += tex[2 * j];
                            sg += tex[2 * j + 1];
                            n++;
                        }
                    }
                if (n) {
                    tex[2 * i] = (uint8_t)((sr + n / 2) / n);
                    tex[2 * i + 1] = (uint8_t)((sg + n / 2) / n);
                    mask[i] = (uint8_t)(pass + 1);
                }
            }
    }
}

bake_result bake_groom_generate(const bake_mesh *m, uint32_t uv_set, uint32_t size, const bake_groom_desc *d,
                                bake_groom **out, bake_error *err)
{
    return bake__groom_generate_cut(m, uv_set, size, d, NULL, out, err);
}

bake_result bake__groom_generate_cut(const bake_mesh *m, uint32_t uv_set, uint32_t size, const bake_groom_desc *d,
                                    const bake__seam_cuts *cuts, bake_groom **out, bake_error *err)
{
    if (!out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_groom_generate: out is NULL");
    *out = NULL;
    const char *src = m && m->source ? m->source : "mesh";
    if (!m || !d || uv_set >= m->uv_set_count || uv_set >= BAKE_MAX_UV_SETS || !m->uv[uv_set] || !size ||
        size > 16384)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: groom: no UV set %u or size %u", src, uv_set, size);
    if (!m->normals || !m->tangents)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: groom: the mesh needs normals and tangents", src);
    groom_ctx c = {.m = m, .d = d, .source = BAKE_GROOM_NONE};
    const double lean = (d->has_lean ? d->lean_deg : BAKE_GROOM_DEFAULT_LEAN) * DEG;
    if (d->has_comb) {
        c.source = BAKE_GROOM_COMB;
        memcpy(c.comb, d->comb, sizeof c.comb);
        norm3(c.comb);
        c.theta = lean;
        c.sin_theta = sin(lean);
    } else if (d->comb_map) {
        c.source = BAKE_GROOM_COMB_MAP;
        c.theta = lean;
        c.muv = d->has_map_uv_set && d->map_uv_set < m->uv_set_count && d->map_uv_set < BAKE_MAX_UV_SETS &&
                        m->uv[d->map_uv_set] ? m->uv[d->map_uv_set] : m->uv[uv_set];
    } else if (d->use_attribute && m->comb) {
        c.source = BAKE_GROOM_ATTRIBUTE;
    }
    bake_groom *g = bake__calloc(1, sizeof *g);
    const size_t texels = bake__mul_size(size, size);
    uint8_t *mask = g && c.source != BAKE_GROOM_NONE ? bake__calloc(texels, 1) : g ? bake__malloc(1) : NULL;
    if (g)
        g->texels = bake__malloc(bake__mul_size(texels, 2));
    if (!g || !mask || !g->texels) {
        bake_free(mask);
        bake_groom_free(g);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: groom: out of memory for %ux%u", src, size, size);
    }
    memset(g->texels, 128, texels * 2);
    g->size = size;
    g->source = c.source;
    g->lean_deg = c.source == BAKE_GROOM_COMB || c.source == BAKE_GROOM_COMB_MAP ? lean / DEG : 0;
    g->uv_per_world = uv_per_world(m, m->uv[uv_set]);
    if (!(g->uv_per_world > 0)) {
        bake_free(mask);
        bake_groom_free(g);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: groom: out of memory", src);
    }
    if (c.source != BAKE_GROOM_NONE) {
        raster_job job = {.c = &c, .uv = m->uv[uv_set], .size = size, .tex = g->texels, .mask = mask};
        bake__run2(raster_part, &job, m->triangle_count >= 1024 && size >= 256 ? 2 : 1);
        g->leaning_texels = job.leaning[0] + job.leaning[1];
        if (cuts) { /* a layout of the bake's own: the far chart's lean over each cut (seams.h) */
            bake_result r = bake__seams_groom(m, cuts, size, g->texels, mask, err);
            if (r != BAKE_OK) {
                bake_free(mask);
                bake_groom_free(g);
                return r;
            }
        }
        dilate(g->texels, mask, size);
    }
    bake_free(mask);
    *out = g;
    return BAKE_OK;
}

void bake__groom_shape(const bake_groom_desc *g, const bake_hair_desc *hair, double upw, fur_shape *o)
{
    memset(o, 0, sizeof *o);
    o->clump_size = (float)g->clump_size;
    o->clump = (float)g->clump;
    o->curl = (float)g->curl;
    o->curl_radius = (float)g->curl_radius;
    o->undercoat_density = (float)hair->undercoat_density;
    o->undercoat_length = (float)hair->undercoat_length;
    o->uv_per_world = (float)upw;
}

void bake__groom_meta(struct cJSON *bake, const bake_groom_desc *g, const bake_hair_desc *hair,
                     const bake_groom *groom)
{
    cJSON *j = cJSON_AddObjectToObject(bake, "groom");
    cJSON_AddStringToObject(j, "source", bake_groom_source_name(groom->source));
    if (groom->source == BAKE_GROOM_COMB) {
        const double c[3] = {g->comb[0], g->comb[1], g->comb[2]};
        cJSON_AddItemToObject(j, "comb", cJSON_CreateDoubleArray(c, 3));
    }
    if (groom->source == BAKE_GROOM_COMB || groom->source == BAKE_GROOM_COMB_MAP)
        cJSON_AddNumberToObject(j, "lean", groom->lean_deg);
    cJSON_AddNumberToObject(j, "clump_size", g->clump_size);
    cJSON_AddNumberToObject(j, "clump", g->clump);
    cJSON_AddNumberToObject(j, "curl", g->curl);
    cJSON_AddNumberToObject(j, "curl_radius", g->curl_radius);
    const double u[2] = {hair->undercoat_density, hair->undercoat_length};
    cJSON_AddItemToObject(j, "undercoat", cJSON_CreateDoubleArray(u, 2));
    cJSON_AddNumberToObject(j, "uv_per_world", groom->uv_per_world);
}

bake_result bake__groom_write_png(const char *dir, const bake_groom *g, bake_error *err)
{
    const size_t n = bake__mul_size(g->size, g->size);
    uint8_t *img = bake__malloc(bake__mul_size(n, 4));
    if (!img)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", dir);
    for (size_t i = 0; i < n; i++) {
        img[4 * i] = g->texels[2 * i];
        img[4 * i + 1] = g->texels[2 * i + 1];
        img[4 * i + 2] = 128;
        img[4 * i + 3] = 255;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/groom.png", dir);
    bake_result r = bake_image_write_png(path, g->size, g->size, img, err);
    bake_free(img);
    return r;
}
