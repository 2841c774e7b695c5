/* hairmap.c — the hair-height texture: defaults, auto size, placement, raster.
 *
 * The rules (what bake/hairmap.h promises) in the order they run:
 *   1. Defaults for zero fields (bake_hair_defaults).
 *   2. Auto size: the smallest power of two in 64..4096 at which the hair
 *      radius spans >= 1.5 texels on at least half of the surface (world-area
 *      weighted median of the per-triangle texel density).
 *   3. Placement per triangle by world area: floor(density * area) hairs plus
 *      one more with probability frac(density * area), each root uniform in the
 *      triangle (sqrt-barycentric sampling, Osada et al. 2002, "Shape
 *      Distributions", eq. 1), thinned by the density map, its length scaled by
 *      the variation and the length map (read through the maps' UV set where
 *      it is given; a triangle without finite UVs there gets scale 1). With an
 *      undercoat, a second pass places its population the same way (denser,
 *      shorter, streams of its own) into the same texels.
 *   4. Raster: the world disc of radius r around the root, pulled back into UV
 *      through the triangle's UV->surface Jacobian (an ellipse in UV), keeping
 *      the taller hair per texel (bake__hair_texel_key).
 *   5. Mips (hair_mips.c).
 * Every random draw comes from the triangle's own counter-based stream (rng.h),
 * and the per-texel "keep the larger key" is commutative, so the bytes depend
 * on the inputs and the seed only, not on processing order. A large raster runs
 * on two threads, each placing every hair and drawing its half of the rows,
 * then the mips of its half.
 */
#include "bake/hairmap.h"

#include <float.h>
#include <pthread.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core.h"
#include "geom.h"
#include "hair_internal.h"
#include "rng.h"

#define PI 3.14159265358979323846

/* Auto size: the radius should span this many texels at the median density. */
#define AUTO_TEXELS_PER_RADIUS 1.5
#define AUTO_MIN_LOG2 6  /* 64 */
#define AUTO_MAX_LOG2 12 /* 4096 */
#define MAX_SIZE 16384u  /* FORMAT.md: textures are 1..16384 wide */
/* A guard against a density typed in the wrong units: beyond this the bake
 * would run for minutes and the texture could not show the hairs anyway. */
#define MAX_HAIRS BAKE_HAIR_MAX_HAIRS

void bake_hair_defaults(const bake_mesh *mesh, bake_hair_desc *desc)
{
    if (!desc)
        return;
    if (desc->length == 0 && mesh && mesh->positions && mesh->vertex_count > 0)
        desc->length = 0.02 * bake__mesh_diagonal(mesh);
    if (desc->radius == 0)
        desc->radius = desc->length / 20;
    if (desc->density == 0 && desc->radius > 0)
        desc->density = 0.33 / (PI * desc->radius * desc->radius);
}

static int is_pow2(uint32_t x)
{
    return x && !(x & (x - 1));
}

static uint32_t log2u(uint32_t x)
{
    uint32_t l = 0;
    while (x >>= 1)
        l++;
    return l;
}

static void corner(const bake_mesh *m, const float *uv, uint32_t i, double p[3], double t[2])
{
    const float *q = &m->positions[3 * (size_t)i];
    p[0] = q[0];
    p[1] = q[1];
    p[2] = q[2];
    t[0] = uv[2 * (size_t)i];
    t[1] = uv[2 * (size_t)i + 1];
}

/* World area of triangle (p0, p1, p2) and its edge vectors. */
static double tri_world(const double p0[3], const double p1[3], const double p2[3], double e1[3],
                        double e2[3])
{
    for (int k = 0; k < 3; k++) {
        e1[k] = p1[k] - p0[k];
        e2[k] = p2[k] - p0[k];
    }
    double cx = e1[1] * e2[2] - e1[2] * e2[1];
    double cy = e1[2] * e2[0] - e1[0] * e2[2];
    double cz = e1[0] * e2[1] - e1[1] * e2[0];
    return 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
}

/* Rule 2. For each candidate size 2^l the radius spans
 * size * sqrt(uv_area / world_area) * radius texels on a triangle; a triangle
 * is "resolved" from the smallest such 2^l on, and we take the smallest 2^l
 * by which triangles holding half the world area are resolved. Weighting by
 * world area makes the choice independent of how finely the mesh is cut.
 * Triangles without UV area are never resolved (they count towards 4096). */
static uint32_t auto_size(const bake_mesh *m, const float *uv, double radius)
{
    double weight[AUTO_MAX_LOG2 + 2] = {0};
    double total = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *ix = &m->indices[3 * (size_t)t];
        double p0[3], p1[3], p2[3], t0[2], t1[2], t2[2], e1[3], e2[3];
        corner(m, uv, ix[0], p0, t0);
        corner(m, uv, ix[1], p1, t1);
        corner(m, uv, ix[2], p2, t2);
        double wa = tri_world(p0, p1, p2, e1, e2);
        if (!(wa > 0) || !isfinite(wa))
            continue;
        double ua = 0.5 * fabs((t1[0] - t0[0]) * (t2[1] - t0[1]) - (t2[0] - t0[0]) * (t1[1] - t0[1]));
        /* size needed on this triangle: size * sqrt(ua / wa) * radius >= 1.5 */
        double need = ua > 0 ? AUTO_TEXELS_PER_RADIUS / (radius * sqrt(ua / wa)) : INFINITY;
        uint32_t l = AUTO_MIN_LOG2;
        while (l <= AUTO_MAX_LOG2 && (double)(1u << l) < need)
            l++;
        weight[l] += wa; /* l = AUTO_MAX_LOG2 + 1: not resolved even at 4096 */
        total += wa;
    }
    double acc = 0;
    for (uint32_t l = AUTO_MIN_LOG2; l <= AUTO_MAX_LOG2; l++) {
        acc += weight[l];
        if (acc >= 0.5 * total)
            return 1u << l;
    }
    return 1u << AUTO_MAX_LOG2;
}

/* R channel of an RGBA8 grey map at (u, v), bilinear between texel centres,
 * clamped at the border, 0..1. Row 0 is v = 0, as bake_image_load returns an
 * image for glTF-convention UVs (v down, image rows top to bottom). */
static double sample_map(const uint8_t *img, uint32_t w, uint32_t h, double u, double v)
{
    double x = u * w - 0.5, y = v * h - 0.5;
    x = x < 0 ? 0 : (x > w - 1 ? w - 1 : x);
    y = y < 0 ? 0 : (y > h - 1 ? h - 1 : y);
    uint32_t x0 = (uint32_t)x, y0 = (uint32_t)y;
    uint32_t x1 = x0 + 1 < w ? x0 + 1 : x0, y1 = y0 + 1 < h ? y0 + 1 : y0;
    double fx = x - x0, fy = y - y0;
    double a = img[4 * ((size_t)y0 * w + x0)], b = img[4 * ((size_t)y0 * w + x1)];
    double c = img[4 * ((size_t)y1 * w + x0)], d = img[4 * ((size_t)y1 * w + x1)];
    return ((a + (b - a) * fx) * (1 - fy) + (c + (d - c) * fx) * fy) / 255.0;
}

/* One triangle's hair footprint in texel space: a texel offset d (texels)
 * from the root lies at world distance r * sqrt(d^T Q d) in the triangle's
 * plane, Q = [qa qb; qb qc]; (ex, ey) bound the ellipse d^T Q d <= 1. */
typedef struct footprint {
    double qa, qb, qc;
    double ex, ey;
    int ellipse; /* 0: degenerate numerics, draw the root texel only */
} footprint;

/* The UV->world Jacobian is J = E D^-1 (E = world edges, D = UV edges as
 * columns), so world distance^2 of a UV offset is d^T M d with
 * M = D^-T (E^T E) D^-1; in texels and radii Q = M / (size^2 r^2).
 * Returns 0 when the UV triangle is degenerate (it owns no texture). */
static int make_footprint(const double e1[3], const double e2[3], const double t0[2],
                          const double t1[2], const double t2[2], double size, double radius,
                          footprint *f)
{
    double d1u = t1[0] - t0[0], d1v = t1[1] - t0[1];
    double d2u = t2[0] - t0[0], d2v = t2[1] - t0[1];
    double det = d1u * d2v - d2u * d1v;
    if (det == 0 || !isfinite(det))
        return 0;
    /* D^-1 = [i00 i01; i10 i11] */
    double i00 = d2v / det, i01 = -d2u / det, i10 = -d1v / det, i11 = d1u / det;
    double g11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    double g12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    double g22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    /* M = D^-T G D^-1, column c of D^-1 = (i0c, i1c) */
    double m00 = i00 * (g11 * i00 + g12 * i10) + i10 * (g12 * i00 + g22 * i10);
    double m01 = i00 * (g11 * i01 + g12 * i11) + i10 * (g12 * i01 + g22 * i11);
    double m11 = i01 * (g11 * i01 + g12 * i11) + i11 * (g12 * i01 + g22 * i11);
    double s = 1.0 / (size * size * radius * radius);
    f->qa = m00 * s;
    f->qb = m01 * s;
    f->qc = m11 * s;
    f->ex = f->ey = 0;
    double dq = f->qa * f->qc - f->qb * f->qb;
    f->ellipse = f->qa > 0 && dq > 0 && isfinite(dq);
    if (f->ellipse) {
        /* extents of d^T Q d <= 1 are sqrt of Q^-1's diagonal */
        f->ex = sqrt(f->qc / dq);
        f->ey = sqrt(f->qa / dq);
        f->ellipse = isfinite(f->ex) && isfinite(f->ey);
    }
    return 1;
}

static inline void plot(uint8_t *tex, uint32_t size, uint32_t x, uint32_t y, uint8_t r, double q2)
{
    uint8_t *t = tex + 2 * ((size_t)y * size + x);
    if (t[0] > r)
        return; /* a taller hair is there: whatever g, this key is smaller */
    double q = q2 > 0 ? sqrt(q2) * 255.0 : 0.0;
    uint8_t g = q >= 255.0 ? 255 : (uint8_t)(q + 0.5);
    uint32_t k = ((uint32_t)r << 8) | (255u - g);
    if (k > bake__hair_texel_key(t)) {
        t[0] = r;
        t[1] = g;
    }
}

static inline int32_t clampi(double v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : (int32_t)v);
}

/* Draws one hair rooted at texel-space (cx, cy): every texel whose centre lies
 * inside the ellipse, clamped to the texture, row spans solved exactly; plus
 * the root's own texel always, so a hair thinner than a texel still shows.
 * Only rows [rows[0], rows[1]) are written (a thread's share of the texture). */
static void draw_hair(uint8_t *tex, uint32_t size, double cx, double cy, const footprint *f,
                      uint8_t r, const int32_t rows[2])
{
    const int32_t last = (int32_t)size - 1;
    if (f->ellipse) {
        int32_t y0 = clampi(ceil(cy - f->ey - 0.5), rows[0], rows[1]);
        int32_t y1 = clampi(floor(cy + f->ey - 0.5), rows[0] - 1, rows[1] - 1);
        for (int32_t y = y0; y <= y1; y++) {
            double dy = y + 0.5 - cy;
            /* qa dx^2 + 2 qb dy dx + qc dy^2 - 1 <= 0 */
            double disc = f->qb * f->qb * dy * dy - f->qa * (f->qc * dy * dy - 1);
            if (disc < 0)
                continue;
            double sd = sqrt(disc);
            double xa = cx + (-f->qb * dy - sd) / f->qa, xb = cx + (-f->qb * dy + sd) / f->qa;
            int32_t x0 = clampi(ceil(xa - 0.5), 0, last + 1);
            int32_t x1 = clampi(floor(xb - 0.5), -1, last);
            for (int32_t x = x0; x <= x1; x++) {
                double dx = x + 0.5 - cx;
                plot(tex, size, (uint32_t)x, (uint32_t)y, r,
                     f->qa * dx * dx + 2 * f->qb * dx * dy + f->qc * dy * dy);
            }
        }
    }
    uint32_t rx = (uint32_t)cx, ry = (uint32_t)cy;
    if ((int32_t)ry < rows[0] || (int32_t)ry >= rows[1])
        return;
    double dx = rx + 0.5 - cx, dy = ry + 0.5 - cy;
    plot(tex, size, rx, ry, r,
         f->ellipse ? f->qa * dx * dx + 2 * f->qb * dx * dy + f->qc * dy * dy : 0.0);
}

static int map_ok(const uint8_t *img, uint32_t w, uint32_t h)
{
    return !img || (w > 0 && h > 0 && bake__mul_size(bake__mul_size(w, h), 4) != SIZE_MAX);
}

static bake_result check(const bake_mesh *mesh, const bake_hair_desc *d, bake_error *err)
{
    const char *src = mesh->source ? mesh->source : "mesh";
    if (d->uv_set >= mesh->uv_set_count || d->uv_set >= BAKE_MAX_UV_SETS || !mesh->uv[d->uv_set])
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: no UV set %u (mesh has %u)",
                              src, d->uv_set, mesh->uv_set_count);
    if (d->size && (!is_pow2(d->size) || d->size > MAX_SIZE))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: size %u is not a power of two in 1..%u", src, d->size,
                              MAX_SIZE);
    if (!(d->length > 0) || !isfinite(d->length) || !(d->radius > 0) || !isfinite(d->radius) ||
        !(d->density > 0) || !isfinite(d->density))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: length %g, radius %g, density %g must be positive "
                              "(a mesh without extent has no default)",
                              src, d->length, d->radius, d->density);
    if (!(d->length_variation >= 0 && d->length_variation <= 1) || !(d->taper >= 0 && d->taper <= 1))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: length_variation %g and taper %g must lie in 0..1", src,
                              d->length_variation, d->taper);
    const double ud = d->undercoat_density, ul = d->undercoat_length;
    if (!((ud == 0 && ul == 0) || (ud >= 1 && ud <= 16 && ul > 0 && ul <= 1)))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: undercoat %g,%g: the density scale 1..16 and the length scale "
                              "in (0, 1], or both 0 for none", src, ud, ul);
    if (!map_ok(d->length_map, d->length_map_w, d->length_map_h) ||
        !map_ok(d->density_map, d->density_map_w, d->density_map_h))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: a length or density map has "
                              "no size", src);
    for (size_t i = 0; i < 3 * (size_t)mesh->triangle_count; i++)
        if (mesh->indices[i] >= mesh->vertex_count)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: triangle %zu: vertex index %u out of range (%u vertices)", src,
                                  i / 3, mesh->indices[i], mesh->vertex_count);
    return BAKE_OK;
}

/* The ellipse's area in texels (1 for the root texel alone), at most the texture. */
static double footprint_texels(const footprint *f, double size)
{
    double t = 1;
    if (f->ellipse) {
        double dq = f->qa * f->qc - f->qb * f->qb;
        t += PI / sqrt(dq);
    }
    double all = size * size;
    return t < all && t == t ? t : all;
}

bake_result bake_hair_plan_make(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_plan *plan,
                                bake_error *err)
{
    if (!mesh || !desc || !plan)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_hair_plan_make: mesh, desc or plan is NULL");
    memset(plan, 0, sizeof *plan);
    bake_hair_desc d = *desc;
    const int default_length = d.length == 0, default_radius = d.radius == 0, default_density = d.density == 0;
    bake_hair_defaults(mesh, &d);
    /* A default derived from a mesh without extent (it collapses to a point):
     * the content is at fault (exit 1), as validation's mesh.no_hair_area
     * says of it, not the parameters. */
    if ((default_length && !(d.length > 0)) || (default_radius && !(d.radius > 0)) ||
        (default_density && !(d.density > 0)))
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: hair map: the mesh has no extent (it collapses to a point): no "
                              "default hair length, radius or density can be derived from it",
                              mesh->source ? mesh->source : "mesh");
    bake_result r = check(mesh, &d, err);
    if (r != BAKE_OK)
        return r;
    const char *src = mesh->source ? mesh->source : "mesh";
    const float *uv = mesh->uv[d.uv_set];
    const uint32_t size = d.size ? d.size : auto_size(mesh, uv, d.radius);
    /* How the radius and density came about, for the messages. */
    char why[160];
    if (default_density)
        snprintf(why, sizeof why, "the default density %g (0.33 / (pi radius^2) for radius %g%s)", d.density,
                 d.radius, default_radius ? (default_length ? ", the default length / 20" : ", the length / 20") : "");
    else
        snprintf(why, sizeof why, "density %g", d.density);
    double area = 0;
    for (uint32_t t = 0; t < mesh->triangle_count; t++) {
        const uint32_t *ix = &mesh->indices[3 * (size_t)t];
        double p0[3], p1[3], p2[3], t0[2], t1[2], t2[2], e1[3], e2[3];
        corner(mesh, uv, ix[0], p0, t0);
        corner(mesh, uv, ix[1], p1, t1);
        corner(mesh, uv, ix[2], p2, t2);
        double wa = tri_world(p0, p1, p2, e1, e2);
        if (wa > 0 && isfinite(wa))
            area += wa;
    }
    if (!(area > 0)) /* the mesh's fault, not the parameters' */
        return bake__error_set(err, BAKE_ERR_DATA, "%s: hair map: no triangle has surface area: no hair can stand",
                              src);
    const double populations = 1 + d.undercoat_density; /* the undercoat's hairs count too */
    double hairs = d.density * area * populations;
    if (!(hairs <= (double)MAX_HAIRS))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: %s places %.3g hairs on %.3g units^2, more than %llu: give a "
                              "lower --density%s",
                              src, why, hairs, area, (unsigned long long)MAX_HAIRS,
                              default_density ? " (or a larger --hair-radius or --length)" : "");
    if (!(hairs >= 1))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: %s places %.3g hairs on %.3g units^2 of surface: no hair at all "
                              "(give a higher --density%s)",
                              src, why, hairs, area, default_density ? ", a smaller --hair-radius or --length" : "");
    /* The asset stores them as f32 (FORMAT.md "PARM": positive, finite): 1e-50 would be 0 there. */
    const float fl = (float)d.length, fr = (float)d.radius, fd = (float)d.density;
    if (!(fl > 0) || !isfinite(fl) || !(fr > 0) || !isfinite(fr) || !(fd > 0) || !isfinite(fd))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: length %g, radius %g, %s: each must lie within the range of the "
                              "asset's 32-bit floats, %g..%g",
                              src, d.length, d.radius, why, 1.4e-45, (double)FLT_MAX);
    /* The texels the raster would touch: each hair's footprint on its triangle. */
    double texels = 0;
    for (uint32_t t = 0; t < mesh->triangle_count; t++) {
        const uint32_t *ix = &mesh->indices[3 * (size_t)t];
        double p0[3], p1[3], p2[3], t0[2], t1[2], t2[2], e1[3], e2[3];
        corner(mesh, uv, ix[0], p0, t0);
        corner(mesh, uv, ix[1], p1, t1);
        corner(mesh, uv, ix[2], p2, t2);
        double wa = tri_world(p0, p1, p2, e1, e2);
        if (!(wa > 0) || !isfinite(wa))
            continue;
        footprint f;
        if (!make_footprint(e1, e2, t0, t1, t2, size, d.radius, &f))
            continue;
        texels += d.density * populations * wa * footprint_texels(&f, size);
    }
    if (!(texels <= (double)BAKE_HAIR_MAX_TEXELS))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: hair radius %g%s: %.3g hairs would draw %.3g texels of a %ux%u "
                              "texture (%.3g per hair), more than %llu: give a smaller --hair-radius or --density",
                              src, d.radius, default_radius ? " (the length / 20)" : "", hairs, texels, size, size,
                              texels / hairs, (unsigned long long)BAKE_HAIR_MAX_TEXELS);
    plan->desc = d;
    plan->size = size;
    plan->area = area;
    plan->expected_hairs = hairs;
    plan->expected_texels = texels;
    return BAKE_OK;
}

void bake_hair_map_free(bake_hair_map *map)
{
    if (!map)
        return;
    for (uint32_t i = 0; i < BAKE_HAIR_MAX_LEVELS; i++)
        bake_free(map->level[i]);
    bake_free(map);
}

/* Rules 3 and 4 over all triangles, drawing rows [rows[0], rows[1]) of level 0 only (every
 * hair is placed, and counted, whichever rows it reaches). */
static bake_result place(const bake_mesh *m, const float *uv, const bake_hair_desc *d,
                         bake_hair_map *map, const int32_t rows[2], bake_error *err)
{
    const uint32_t size = map->size;
    const double fsize = size;
    uint64_t candidates = 0, placed = 0;
    /* the maps' own UV set, when they have one (the mesh's UVs under a layout the bake made) */
    const float *muv = (d->length_map || d->density_map) && d->has_map_uv_set &&
                               d->map_uv_set < m->uv_set_count && d->map_uv_set < BAKE_MAX_UV_SETS
                           ? m->uv[d->map_uv_set] : NULL;
    /* population 0 the coat, 1 the undercoat (its own streams: 2^32 + triangle) */
    const int populations = d->undercoat_density > 0 ? 2 : 1;
    for (uint64_t pt = 0; pt < (uint64_t)populations * m->triangle_count; pt++) {
        const int pop = pt >= m->triangle_count;
        const uint32_t t = (uint32_t)(pop ? pt - m->triangle_count : pt);
        const double pop_density = pop ? d->density * d->undercoat_density : d->density;
        const double pop_length = pop ? d->undercoat_length : 1.0;
        const uint32_t *ix = &m->indices[3 * (size_t)t];
        double p0[3], p1[3], p2[3], t0[2], t1[2], t2[2], e1[3], e2[3];
        corner(m, uv, ix[0], p0, t0);
        corner(m, uv, ix[1], p1, t1);
        corner(m, uv, ix[2], p2, t2);
        double lambda = pop_density * tri_world(p0, p1, p2, e1, e2);
        if (!(lambda > 0))
            continue;
        if (lambda > (double)(MAX_HAIRS - candidates))
            return bake__error_set(err, BAKE_ERR_ARGUMENT,
                                  "%s: hair map: density %g places more than %llu hairs (reached at "
                                  "triangle %u)",
                                  m->source ? m->source : "mesh", d->density,
                                  (unsigned long long)MAX_HAIRS, t);
        /* floor + Bernoulli: the expected count is exactly density * area, with
         * less spread than a Poisson count, and one draw per triangle */
        bake__rng rng = bake__rng_stream(d->seed, pop ? (1ull << 32) + t : t);
        double whole = floor(lambda);
        uint64_t n = (uint64_t)whole + (bake__rng_unit(&rng) < lambda - whole);
        if (n == 0)
            continue;
        candidates += n;
        footprint f;
        if (!make_footprint(e1, e2, t0, t1, t2, fsize, d->radius, &f))
            continue; /* no UV area: nowhere to draw them */
        /* The maps at this triangle: through its map UVs where all are finite;
         * a triangle without them (its primitive had no TEXCOORD_n) gets scale 1. */
        const int maps = (d->length_map || d->density_map) && (!muv || bake__corner_uvs_finite(muv, ix));
        for (uint64_t k = 0; k < n; k++) {
            /* four draws per hair whatever the options, so that switching a
             * map on does not reshuffle the hairs it leaves in place */
            double r1 = sqrt(bake__rng_unit(&rng)), r2 = bake__rng_unit(&rng);
            double ul = bake__rng_unit(&rng), ua = bake__rng_unit(&rng);
            double b1 = r1 * (1 - r2), b2 = r1 * r2, b0 = 1 - b1 - b2;
            double u = b0 * t0[0] + b1 * t1[0] + b2 * t2[0];
            double v = b0 * t0[1] + b1 * t1[1] + b2 * t2[1];
            double mu = u, mv = v;
            if (muv) {
                mu = b0 * muv[2 * (size_t)ix[0]] + b1 * muv[2 * (size_t)ix[1]] + b2 * muv[2 * (size_t)ix[2]];
                mv = b0 * muv[2 * (size_t)ix[0] + 1] + b1 * muv[2 * (size_t)ix[1] + 1] +
                     b2 * muv[2 * (size_t)ix[2] + 1];
            }
            if (maps && d->density_map &&
                !(ua < sample_map(d->density_map, d->density_map_w, d->density_map_h, mu, mv)))
                continue;
            double h = pop_length * (1 - d->length_variation * ul);
            if (maps && d->length_map)
                h *= sample_map(d->length_map, d->length_map_w, d->length_map_h, mu, mv);
            double rf = h * 255.0 + 0.5;
            if (!(rf >= 1))
                continue; /* shorter than half a height step: no hair */
            double cx = u * fsize, cy = v * fsize;
            if (!(cx >= 0 && cx < fsize && cy >= 0 && cy < fsize))
                continue; /* root outside the texture (UVs outside [0,1]) */
            draw_hair(map->level[0], size, cx, cy, &f, rf >= 255 ? 255 : (uint8_t)rf, rows);
            placed++;
        }
    }
    map->hair_count = placed;
    return BAKE_OK;
}

bake_result bake_hair_generate(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map **out,
                               bake_error *err)
{
    if (!out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_hair_generate: out is NULL");
    *out = NULL;
    if (!mesh || !desc)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_hair_generate: mesh or desc is NULL");
    bake_hair_plan plan;
    bake_result r = bake_hair_plan_make(mesh, desc, &plan, err);
    if (r != BAKE_OK)
        return r;
    const bake_hair_desc d = plan.desc;
    const uint32_t size = plan.size;

    bake_hair_map *map = bake__calloc(1, sizeof *map);
    if (!map)
        return bake__error_set(err, BAKE_ERR_NOMEM, "hair map: out of memory");
    map->size = size;
    map->levels = log2u(size) + 1;
    map->hair_length = d.length;
    map->hair_radius = d.radius;
    map->density = d.density;
    for (uint32_t l = 0, s = size; l < map->levels; l++, s /= 2) {
        map->level[l] = bake__calloc(bake__mul_size(s, s), 2);
        if (!map->level[l]) {
            bake_hair_map_free(map);
            return bake__error_set(err, BAKE_ERR_NOMEM, "hair map: out of memory for %ux%u", s, s);
        }
    }
    r = bake__hair_draw(mesh, &plan, map->level, &map->hair_count, err);
    if (r != BAKE_OK) {
        bake_hair_map_free(map);
        return r;
    }
    *out = map;
    return BAKE_OK;
}

/* One thread's rows of the raster (place's). */
typedef struct place_job {
    const bake_mesh *mesh;
    const bake_hair_plan *plan;
    bake_hair_map *map;
    int32_t rows[2];
    bake_error err;
    bake_result r;
} place_job;

/* The mips of one half of the rows (upper: the second), down to the last level two texels
 * high; returns that level + 1, where the whole levels go on. A coarse row depends on the two
 * finer rows above it only, so each half's rows are final once its own raster is done. */
static uint32_t half_mips(const bake_hair_map *map, int upper)
{
    uint32_t l = 1;
    for (uint32_t s = map->size; l < map->levels && s / 2 >= 2; l++, s /= 2) {
        const uint32_t h = s / 2;
        bake__hair_mip_down_rect(map->level[l - 1], s, map->level[l], 0, h, upper ? h / 2 : 0, upper ? h : h / 2);
    }
    return l;
}

static void *place_thread(void *arg)
{
    place_job *j = arg;
    j->r = place(j->mesh, j->mesh->uv[j->plan->desc.uv_set], &j->plan->desc, j->map, j->rows, &j->err);
    if (j->r == BAKE_OK)
        (void)half_mips(j->map, 1);
    return NULL;
}

bake_result bake__hair_draw(const bake_mesh *mesh, const bake_hair_plan *plan, uint8_t *const level[],
                           uint64_t *hair_count, bake_error *err)
{
    bake_hair_map map;
    memset(&map, 0, sizeof map);
    map.size = plan->size;
    map.levels = log2u(plan->size) + 1;
    for (uint32_t l = 0; l < map.levels; l++)
        map.level[l] = level[l];
    /* A large raster in two threads, each its half of the rows: every texel keeps the larger
     * key of the hairs that reach it, so the bytes are the same however the rows are shared. */
    const int32_t all[2] = {0, (int32_t)map.size};
    place_job upper = {mesh, plan, &map, {(int32_t)map.size / 2, (int32_t)map.size}, {0}, BAKE_OK};
    bake_hair_map upper_map = map; /* the other thread's count lands here, not in map */
    upper.map = &upper_map;
    pthread_t t;
    const int split = map.size >= 512 && plan->expected_texels >= 1e5 &&
                      pthread_create(&t, NULL, place_thread, &upper) == 0;
    const int32_t lower[2] = {0, (int32_t)map.size / 2};
    bake_result r = place(mesh, mesh->uv[plan->desc.uv_set], &plan->desc, &map, split ? lower : all, err);
    uint32_t from = 1; /* the first mip level still to make whole */
    if (split && r == BAKE_OK)
        from = half_mips(&map, 0);
    if (split)
        pthread_join(t, NULL); /* the same placement, so the same result and count */
    if (r != BAKE_OK)
        return r;
    for (uint32_t l = from, s = map.size >> (from - 1); l < map.levels; l++, s /= 2)
        bake__hair_mip_down(map.level[l - 1], s, map.level[l]);
    *hair_count = map.hair_count;
    return BAKE_OK;
}
