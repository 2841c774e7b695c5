/* test_fur_uv.c — the fur UV layout the bake makes (issue 9), end to end through furbake:
 * meshes whose UVs cannot carry fur (Duck, Duck_draco: overlapping; CesiumMilkTruck,
 * bunny: none) bake under the default --fur-uv auto; `furbake validate` of each asset is
 * clean; the layout is measured from the asset's own chunks (inside [0,1], packing
 * efficiency, one texel density); the baked colour matches the source texture read
 * through the mesh's UVs as imported; tangents follow the fur layout; the fins do not
 * change; a passing mesh is left as it is; repacking is deterministic; --fur-uv mesh
 * refuses, repack re-lays; a damaged asset is refused by validate.
 * Expected values come from the formulas here (areas, bilinear samples, tangent frames),
 * not from the library: the asset's bytes are read with the formats reader only. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "bake/bake.h"
#include "bake/image.h"
#include "fur/fur.h"
#include "testdata.h"
#include "cli_run.h"
#include "testutil.h"

static const char *furbake_exe;
static const char *work;
static const char *data;

#define GUTTER 4.0        /* the default --gutter, texels at 2048 */
#define MIN_EFFICIENCY 0.60

static int run(const char *args) { return test_cli_run(furbake_exe, work, args); }

static char *last_stderr(void) { return test_cli_stderr(work); }

static cJSON *load_json(const char *name) { return test_load_json(work, name); }

static const cJSON *at(const cJSON *j, const char *a, const char *b, const char *c)
{
    j = cJSON_GetObjectItemCaseSensitive(j, a);
    if (b)
        j = cJSON_GetObjectItemCaseSensitive(j, b);
    if (c)
        j = cJSON_GetObjectItemCaseSensitive(j, c);
    assert_non_null(j);
    return j;
}

static double num(const cJSON *j, const char *a, const char *b, const char *c)
{
    const cJSON *x = at(j, a, b, c);
    assert_true(cJSON_IsNumber(x));
    return x->valuedouble;
}

static int files_equal(const char *a, const char *b)
{
    size_t na, nb;
    uint8_t *da = test_slurp(a, &na), *db = test_slurp(b, &nb);
    int eq = na == nb && memcmp(da, db, na) == 0;
    free(da);
    free(db);
    return eq;
}

/* The meshes whose own UVs fail the fur checks, and the check they fail. */
static const struct {
    const char *name, *path, *reason;
} meshes[] = {
    {"duck", "gltf/Duck/Duck.glb", "uv.overlap"},
    {"duck_draco", "gltf/Duck/Duck_draco.glb", "uv.overlap"},
    {"truck", "gltf/CesiumMilkTruck/CesiumMilkTruck.gltf", "uv.missing"}, /* some primitives have none */
    {"bunny", "mesh/bunny.obj", "uv.missing"},
};
#define NMESH (sizeof meshes / sizeof meshes[0])
/* Texels as drawn (uncompressed): these tests read HAIR and BASE level 0 directly. */
#define BAKE_OPTS "--hair-size 1024 --base-size 1024 --hair-format rg8 --base-format rgba8 -q"

static void asset_path(const char *name, char *out, size_t n) { snprintf(out, n, "%s/%s.fur", work, name); }

/* Bakes meshes[i] under the default --fur-uv auto (once per run). */
static void bake_mesh_i(size_t i)
{
    static int done[NMESH];
    if (done[i])
        return;
    char args[4096], out[1024];
    asset_path(meshes[i].name, out, sizeof out);
    snprintf(args, sizeof args, "bake '%s/%s' -o '%s' " BAKE_OPTS " --json %s/%s-bake.json", data, meshes[i].path, out,
             work, meshes[i].name);
    int rc = run(args);
    if (rc != 0) {
        char *e = last_stderr();
        fprintf(stderr, "%s", e);
        free(e);
    }
    assert_int_equal(rc, 0);
    done[i] = 1;
}

static double tri_area3(const float *a, const float *b, const float *c)
{
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = b[k] - a[k];
        e2[k] = c[k] - a[k];
    }
    double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2], z = e1[0] * e2[1] - e1[1] * e2[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

static double tri_area2(const float *a, const float *b, const float *c)
{
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
}

/* Every mesh bakes under auto, repacked for the reason its UVs fail; `furbake validate` of
 * the asset passes: no overlap, inside [0,1], gutters of at least G texels, one texel
 * density; from VUVF itself: every UV inside [0,1], efficiency = the UV triangles' area. */
static void test_layouts_validate_clean(void **state)
{
    (void)state;
    int low = 0;
    for (size_t i = 0; i < NMESH; i++) {
        bake_mesh_i(i);
        char name[256], out[1024], args[4096];
        snprintf(name, sizeof name, "%s-bake.json", meshes[i].name);
        cJSON *b = load_json(name);
        assert_true(cJSON_IsTrue(at(b, "fur_uv", "repacked", NULL)));
        assert_string_equal(at(b, "fur_uv", "mode", NULL)->valuestring, "auto");
        assert_string_equal(at(b, "fur_uv", "reason", NULL)->valuestring, meshes[i].reason);
        const double eff_json = num(b, "fur_uv", "efficiency", NULL);
        const int charts = (int)num(b, "fur_uv", "charts", NULL);
        cJSON_Delete(b);

        asset_path(meshes[i].name, out, sizeof out);
        snprintf(args, sizeof args, "validate '%s' --json %s/%s-val.json -q", out, work, meshes[i].name);
        assert_int_equal(run(args), 0);
        snprintf(name, sizeof name, "%s-val.json", meshes[i].name);
        cJSON *v = load_json(name);
        assert_string_equal(at(v, "result", NULL, NULL)->valuestring, "pass");
        assert_int_equal((int)num(v, "stats", "overlap", "pairs"), 0);
        assert_int_equal((int)num(v, "stats", "outside", "triangles"), 0);
        const cJSON *g = at(v, "stats", "coverage", "min_gutter_texels");
        const double gutter = cJSON_IsNumber(g) ? g->valuedouble : INFINITY; /* null: one chart */
        const double cv_val = num(v, "stats", "texel_density", "cv");
        cJSON_Delete(v);

        /* From the asset's bytes: UVs inside [0,1]; the charts' area; texel density per
         * triangle, sqrt(uv area / world area), area-weighted CV. */
        fur_asset *a = NULL;
        assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
        const fur_view *fv = fur_asset_view(a);
        const uint32_t V = fv->params->vertex_count, T = fv->params->triangle_count;
        for (uint32_t k = 0; k < 2 * V; k++)
            assert_true(fv->fur_uv[k] >= 0.0f && fv->fur_uv[k] <= 1.0f);
        double uv_sum = 0, w_sum = 0, d_sum = 0, d2_sum = 0;
        for (uint32_t t = 0; t < T; t++) {
            const uint32_t *ix = &fv->triangles[3 * t];
            double au = fabs(tri_area2(&fv->fur_uv[2 * ix[0]], &fv->fur_uv[2 * ix[1]], &fv->fur_uv[2 * ix[2]]));
            double aw = tri_area3(&fv->positions[3 * ix[0]], &fv->positions[3 * ix[1]], &fv->positions[3 * ix[2]]);
            uv_sum += au;
            if (aw > 0 && au > 0) {
                double dens = sqrt(au / aw);
                w_sum += aw;
                d_sum += aw * dens;
                d2_sum += aw * dens * dens;
            }
        }
        const double mean = d_sum / w_sum, cv = sqrt(fmax(0, d2_sum / w_sum - mean * mean)) / mean;
        fur_close(a);
        print_message("%-10s %s: %d charts, packing efficiency %.1f%% (the asset's UV area %.1f%%), "
                      "gutter %.2f texels, texel density cv %.4f (validate %.4f)\n",
                      meshes[i].name, meshes[i].reason, charts, 100 * eff_json, 100 * uv_sum, gutter, cv, cv_val);
        assert_true(fabs(uv_sum - eff_json) < 1e-3);
        assert_true(gutter >= GUTTER);
        assert_true(cv < 0.05);
        assert_true(cv_val < 0.05);
        low |= uv_sum < MIN_EFFICIENCY;
    }
    /* The engine's packing goal, checked once every mesh has printed its figure. */
    assert_false(low);
}

/* Bilinear, REPEAT, in linear light; (u, v) with v = 0 at the image's first row (glTF). */
static double lin(uint8_t c)
{
    double x = c / 255.0;
    return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}

static double to_srgb255(double c)
{
    c = c < 0 ? 0 : c > 1 ? 1 : c;
    return 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1 / 2.4) - 0.055);
}

static void bilinear(const uint8_t *rgba, uint32_t w, uint32_t h, int repeat, double u, double v, double out[3])
{
    double x = u * w - 0.5, y = v * h - 0.5, fx = floor(x), fy = floor(y);
    double ax = x - fx, ay = y - fy;
    out[0] = out[1] = out[2] = 0;
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            long xi = (long)fx + i, yi = (long)fy + j;
            if (repeat) {
                xi %= (long)w;
                yi %= (long)h;
                if (xi < 0) xi += w;
                if (yi < 0) yi += h;
            } else {
                xi = xi < 0 ? 0 : xi >= (long)w ? (long)w - 1 : xi;
                yi = yi < 0 ? 0 : yi >= (long)h ? (long)h - 1 : yi;
            }
            const uint8_t *p = &rgba[4 * ((size_t)yi * w + (size_t)xi)];
            double wt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            for (int k = 0; k < 3; k++)
                out[k] += wt * lin(p[k]);
        }
}

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* Uniform random barycentric coordinates over a triangle. */
static void random_bary(double bc[3])
{
    double b1 = rnd(), b2 = rnd();
    if (b1 + b2 > 1) {
        b1 = 1 - b1;
        b2 = 1 - b2;
    }
    bc[0] = 1 - b1 - b2;
    bc[1] = b1;
    bc[2] = b2;
}

/* The fur UV at barycentric bc of the asset's triangle t. */
static void fur_uv_at(const fur_view *fv, uint32_t t, const double bc[3], double *u, double *v)
{
    *u = *v = 0;
    for (int k = 0; k < 3; k++) {
        *u += bc[k] * fv->fur_uv[2 * fv->triangles[3 * t + k]];
        *v += bc[k] * fv->fur_uv[2 * fv->triangles[3 * t + k] + 1];
    }
}

/* Whether the asset's HAIR level 0 has a hair at fur UV (u, v) (nearest texel). */
static int hair_at(const fur_view *fv, double u, double v)
{
    const uint32_t S = fv->hair.width, x = (uint32_t)(u * S), y = (uint32_t)(v * S);
    return fv->hair.level_data[0][2 * ((size_t)(y < S ? y : S - 1) * S + (x < S ? x : S - 1))] > 0;
}

/* Texel centres of a size x size raster inside some triangle of the fur layout. */
static uint8_t *coverage(const fur_view *fv, uint32_t size)
{
    uint8_t *cov = calloc((size_t)size * size, 1);
    for (uint32_t t = 0; t < fv->params->triangle_count; t++) {
        double px[3], py[3];
        for (int k = 0; k < 3; k++) {
            px[k] = fv->fur_uv[2 * fv->triangles[3 * t + k]] * size;
            py[k] = fv->fur_uv[2 * fv->triangles[3 * t + k] + 1] * size;
        }
        double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
        if (!(fabs(area) > 0))
            continue;
        long x0 = (long)floor(fmin(px[0], fmin(px[1], px[2]))), x1 = (long)ceil(fmax(px[0], fmax(px[1], px[2])));
        long y0 = (long)floor(fmin(py[0], fmin(py[1], py[2]))), y1 = (long)ceil(fmax(py[0], fmax(py[1], py[2])));
        for (long y = y0 < 0 ? 0 : y0; y <= y1 && y < (long)size; y++)
            for (long x = x0 < 0 ? 0 : x0; x <= x1 && x < (long)size; x++) {
                double cx = x + 0.5, cy = y + 0.5;
                double w0 = ((px[1] - cx) * (py[2] - cy) - (px[2] - cx) * (py[1] - cy)) / area;
                double w1 = ((px[2] - cx) * (py[0] - cy) - (px[0] - cx) * (py[2] - cy)) / area;
                if (w0 >= 0 && w1 >= 0 && 1 - w0 - w1 >= 0)
                    cov[(size_t)y * size + (size_t)x] = 1;
            }
    }
    return cov;
}

/* Whether every texel centre within r texels of (x, y) (texel units) is covered: the point
 * is away from its chart's border (charts are G >= 4 texels apart, the gaps uncovered). */
static int interior(const uint8_t *cov, uint32_t size, double x, double y, double r)
{
    for (long j = (long)floor(y - r); j <= (long)ceil(y + r); j++)
        for (long i = (long)floor(x - r); i <= (long)ceil(x + r); i++) {
            double dx = i + 0.5 - x, dy = j + 0.5 - y;
            if (dx * dx + dy * dy > r * r)
                continue;
            if (i < 0 || j < 0 || i >= (long)size || j >= (long)size || !cov[(size_t)j * size + (size_t)i])
                return 0;
        }
    return 1;
}

/* The baked colour against the source: random surface points (a triangle by area, uniform
 * barycentrics) away from fur-UV chart borders; the source texture through the mesh's own
 * UVs as imported, the asset's BASE level 0 through VUVF, both bilinear; sRGB bytes. The
 * Duck's own texture is smooth almost everywhere; the third case paints it with value noise
 * (--color IMG, read through the mesh's UVs), where a layout off by half a texel shows.
 * CesiumMilkTruck's body and wheels are textured, its glass and window trim have no
 * TEXCOORD_0 (NaN as imported): those points must be their material's factor, also when
 * --color IMG paints every triangle through the mesh's UVs (an image without UVs there). */
#define NOISE 128
static void test_colour_matches_source(void **state)
{
    (void)state;
    char noise[1024];
    snprintf(noise, sizeof noise, "%s/noise.png", work);
    {
        uint8_t *px = malloc(NOISE * NOISE * 4);
        for (int k = 0; k < NOISE * NOISE; k++) {
            for (int c = 0; c < 3; c++)
                px[4 * k + c] = (uint8_t)(rnd() * 256);
            px[4 * k + 3] = 255;
        }
        assert_int_equal(bake_image_write_png(noise, NOISE, NOISE, px, NULL), BAKE_OK);
        free(px);
    }
    const struct { size_t mesh; int noise; } cases[] = {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {2, 1}};
    for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
        const size_t i = cases[ci].mesh;
        char src[1200], out[1024], label[256];
        snprintf(src, sizeof src, "%s/%s", data, meshes[i].path);
        if (cases[ci].noise) {
            char args[4096];
            snprintf(out, sizeof out, "%s/%s-noise.fur", work, meshes[i].name);
            snprintf(args, sizeof args, "bake '%s' -o '%s' " BAKE_OPTS " --color '%s'", src, out, noise);
            assert_int_equal(run(args), 0);
            snprintf(label, sizeof label, "%s, painted with noise", meshes[i].name);
        } else {
            bake_mesh_i(i);
            asset_path(meshes[i].name, out, sizeof out);
            snprintf(label, sizeof label, "%s", meshes[i].name);
        }
        uint32_t nw = 0, nh = 0;
        uint8_t *nrgba = NULL;
        if (cases[ci].noise)
            assert_int_equal(bake_image_load(noise, &nw, &nh, &nrgba, NULL), BAKE_OK);
        bake_mesh *m = NULL;
        bake_error err = {0};
        assert_int_equal(bake_import(src, NULL, &m, &err), BAKE_OK);
        fur_asset *a = NULL;
        assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
        const fur_view *fv = fur_asset_view(a);
        /* The bake keeps the triangles in their order (vertices may split, triangles do not move). */
        assert_int_equal(fv->params->triangle_count, m->triangle_count);
        const uint32_t T = m->triangle_count, S = fv->base.width;
        uint8_t *cov = coverage(fv, S);
        double *cum = malloc(sizeof(double) * T);
        double total = 0;
        for (uint32_t t = 0; t < T; t++) {
            const uint32_t *ix = &m->indices[3 * t];
            total += tri_area3(&m->positions[3 * ix[0]], &m->positions[3 * ix[1]], &m->positions[3 * ix[2]]);
            cum[t] = total;
        }
        /* textured points (the source image through the material's UVs) and flat ones
         * (a material without an image, or a primitive without those UVs: its factor) */
        double err_sum = 0, worst = 0, flat_sum = 0, flat_worst = 0;
        size_t n = 0, nflat = 0, tried = 0;
        const size_t want_flat = i == 2 ? 300 : 0; /* the truck's glass and trim */
        for (; tried < 40000 && (n < 3000 || nflat < want_flat); tried++) {
            double r = rnd() * total;
            uint32_t lo = 0, hi = T - 1;
            while (lo < hi) {
                uint32_t mid = (lo + hi) / 2;
                if (cum[mid] < r) lo = mid + 1; else hi = mid;
            }
            const uint32_t t = lo;
            double bc[3];
            random_bary(bc);
            double fu, fvv, mu = 0, mv = 0;
            fur_uv_at(fv, t, bc, &fu, &fvv);
            if (!interior(cov, S, fu * S, fvv * S, 3.0))
                continue;
            const bake_primitive *p = &m->primitives[m->triangle_primitive[t]];
            const bake_material *mat = &m->materials[p->material];
            const bake_image *im = mat->base_color_image >= 0 ? &m->images[mat->base_color_image] : NULL;
            const uint32_t set = cases[ci].noise ? 0 : mat->base_color_uv; /* --color: the mesh's UVs */
            int textured = (cases[ci].noise || (im && im->rgba)) && set < m->uv_set_count;
            for (int k = 0; textured && k < 3; k++) {
                const float *c = &m->uv[set][2 * m->indices[3 * t + k]];
                textured = isfinite(c[0]) && isfinite(c[1]);
                mu += bc[k] * c[0];
                mv += bc[k] * c[1];
            }
            if (textured ? n >= 3000 : nflat >= 300)
                continue; /* enough of this kind, the loop goes on for the other */
            double want[3] = {1, 1, 1}, got[3];
            if (textured && cases[ci].noise)
                bilinear(nrgba, nw, nh, 1, mu, mv, want);
            else if (textured)
                bilinear(im->rgba, im->width, im->height, 1, mu, mv, want);
            bilinear(fv->base.level_data[0], S, S, 0, fu, fvv, got);
            for (int k = 0; k < 3; k++) {
                double e = fabs(to_srgb255(want[k] * mat->base_color[k]) - to_srgb255(got[k]));
                if (textured) {
                    err_sum += e;
                    worst = fmax(worst, e);
                } else {
                    flat_sum += e;
                    flat_worst = fmax(flat_worst, e);
                }
            }
            if (textured)
                n++;
            else
                nflat++;
        }
        const double mean = err_sum / (3.0 * (double)n);
        print_message("%s: %zu points away from chart borders (of %zu tried), mean colour error %.3f/255, worst %.1f\n",
                      label, n, tried, mean, worst);
        bake_free(nrgba);
        assert_true(n >= 1000);
        assert_true(mean < 3.0);
        if (nflat) { /* the truck's glass and window trim: their material factors */
            const double fmean = flat_sum / (3.0 * (double)nflat);
            print_message("%s: %zu points on primitives without texture UVs, mean error against their "
                          "material factor %.3f/255, worst %.1f\n",
                          label, nflat, fmean, flat_worst);
            assert_true(fmean < 3.0);
        }
        assert_true(nflat >= want_flat);
        free(cum);
        free(cov);
        fur_close(a);
        bake_mesh_free(m);
    }
}

/* Tangents follow the fur layout: per triangle, VTAN (mean of its corners, in the
 * triangle's plane) against dP/du of VPOS over VUVF. Within a chart the frame is smooth,
 * so the mean angle is small; the mesh's own UVs (mirrored, rotated against the new
 * charts) would give tangents at any angle. */
static void test_tangents_follow_layout(void **state)
{
    (void)state;
    bake_mesh_i(0);
    char out[1024];
    asset_path(meshes[0].name, out, sizeof out);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
    const fur_view *fv = fur_asset_view(a);
    double sum = 0;
    size_t n = 0;
    for (uint32_t t = 0; t < fv->params->triangle_count; t++) {
        const uint32_t *ix = &fv->triangles[3 * t];
        const float *p0 = &fv->positions[3 * ix[0]], *p1 = &fv->positions[3 * ix[1]], *p2 = &fv->positions[3 * ix[2]];
        const float *u0 = &fv->fur_uv[2 * ix[0]], *u1 = &fv->fur_uv[2 * ix[1]], *u2 = &fv->fur_uv[2 * ix[2]];
        double e1[3], e2[3], du1 = u1[0] - u0[0], dv1 = u1[1] - u0[1], du2 = u2[0] - u0[0], dv2 = u2[1] - u0[1];
        double det = du1 * dv2 - du2 * dv1;
        if (!(fabs(det) > 1e-12))
            continue;
        double tu[3], tv[3], nrm[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = p1[k] - p0[k];
            e2[k] = p2[k] - p0[k];
            tu[k] = (dv2 * e1[k] - dv1 * e2[k]) / det;
            tv[k] = 0;
            for (int c = 0; c < 3; c++)
                tv[k] += fv->tangents[4 * ix[c] + k] / 3.0;
        }
        nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
        nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
        nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double nn = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
        if (!(nn > 0))
            continue;
        double dn = (tv[0] * nrm[0] + tv[1] * nrm[1] + tv[2] * nrm[2]) / nn;
        for (int k = 0; k < 3; k++)
            tv[k] -= dn * nrm[k];
        double a1 = sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]);
        double a2 = sqrt(tv[0] * tv[0] + tv[1] * tv[1] + tv[2] * tv[2]);
        if (!(a1 > 0 && a2 > 0))
            continue;
        double c = (tu[0] * tv[0] + tu[1] * tv[1] + tu[2] * tv[2]) / (a1 * a2);
        sum += acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180.0 / 3.14159265358979323846;
        n++;
    }
    fur_close(a);
    print_message("duck: tangents against the fur layout's dP/du: mean %.2f deg over %zu triangles\n", sum / n, n);
    assert_true(n > 4000);
    assert_true(sum / n < 10.0);
}

/* Fins follow the welded topology, which a layout does not change: the Duck baked in its
 * own (overlapping) UVs with --force has the same EDGE records and as many fins. */
static void test_fins_unchanged(void **state)
{
    (void)state;
    bake_mesh_i(0);
    char args[4096], out[1024], forced[1024];
    asset_path(meshes[0].name, out, sizeof out);
    snprintf(forced, sizeof forced, "%s/duck-forced.fur", work);
    snprintf(args, sizeof args, "bake '%s/%s' -o '%s' " BAKE_OPTS " --fur-uv mesh --force", data, meshes[0].path,
             forced);
    assert_int_equal(run(args), 0);
    fur_asset *a = NULL, *b = NULL;
    assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
    assert_int_equal(fur_open_file(forced, &b, NULL), FUR_OK);
    const fur_view *va = fur_asset_view(a), *vb = fur_asset_view(b);
    assert_int_equal(va->params->welded_count, vb->params->welded_count);
    assert_int_equal(va->params->edge_count, vb->params->edge_count);
    assert_int_equal(va->params->fin_count, vb->params->fin_count);
    assert_memory_equal(va->edges, vb->edges, sizeof(fur_edge) * va->params->edge_count);
    /* each fin joins the same two welded vertices */
    for (uint32_t f = 0; f < va->params->fin_count; f++) {
        assert_int_equal(va->fins[f].edge, vb->fins[f].edge);
        assert_int_equal(va->weld[va->fins[f].va], vb->weld[vb->fins[f].va]);
        assert_int_equal(va->weld[va->fins[f].vb], vb->weld[vb->fins[f].vb]);
    }
    /* the mesh's own UVs are kept (VUVM) beside the new layout */
    assert_non_null(va->mesh_uv);
    assert_null(vb->mesh_uv);
    fur_close(a);
    fur_close(b);
}

/* The same input twice: byte-identical assets, the repacked ones too. */
static void test_deterministic(void **state)
{
    (void)state;
    for (size_t i = 0; i < NMESH; i += 3) { /* Duck, bunny */
        bake_mesh_i(i);
        char args[4096], out[1024], again[1024];
        asset_path(meshes[i].name, out, sizeof out);
        snprintf(again, sizeof again, "%s/%s-again.fur", work, meshes[i].name);
        snprintf(args, sizeof args, "bake '%s/%s' -o '%s' " BAKE_OPTS " --json %s/again.json", data, meshes[i].path,
                 again, work);
        assert_int_equal(run(args), 0);
        assert_true(files_equal(out, again));
    }
}

/* A mesh whose UVs pass is left exactly as it is under auto: the same bytes as
 * --fur-uv mesh. --fur-uv repack re-lays it: a new layout that validates clean, the
 * mesh's UVs kept as VUVM. */
static void test_passing_mesh_and_modes(void **state)
{
    (void)state;
    char args[4096], a1[1024], a2[1024], a3[1024];
    snprintf(a1, sizeof a1, "%s/sphere-auto.fur", work);
    snprintf(a2, sizeof a2, "%s/sphere-mesh.fur", work);
    snprintf(a3, sizeof a3, "%s/sphere-repack.fur", work);
    snprintf(args, sizeof args, "bake builtin:sphere:32 -o %s --hair-size 256 --json %s/sphere-auto.json", a1, work);
    assert_int_equal(run(args), 0);
    char *e = last_stderr();
    assert_null(strstr(e, "laid out anew")); /* nothing said when nothing was done */
    free(e);
    cJSON *j = load_json("sphere-auto.json");
    assert_true(cJSON_IsFalse(at(j, "fur_uv", "repacked", NULL)));
    cJSON_Delete(j);
    snprintf(args, sizeof args, "bake builtin:sphere:32 -o %s --hair-size 256 -q --fur-uv mesh", a2);
    assert_int_equal(run(args), 0);
    assert_true(files_equal(a1, a2));

    snprintf(args, sizeof args, "bake builtin:sphere:32 -o %s --hair-size 256 --fur-uv repack --json %s/sphere-rp.json",
             a3, work);
    assert_int_equal(run(args), 0);
    e = last_stderr();
    assert_non_null(strstr(e, "--fur-uv repack"));
    free(e);
    j = load_json("sphere-rp.json");
    assert_true(cJSON_IsTrue(at(j, "fur_uv", "repacked", NULL)));
    assert_string_equal(at(j, "fur_uv", "reason", NULL)->valuestring, "requested");
    cJSON_Delete(j);
    assert_false(files_equal(a1, a3));
    snprintf(args, sizeof args, "validate %s -q", a3);
    assert_int_equal(run(args), 0);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(a3, &a, NULL), FUR_OK);
    assert_non_null(fur_asset_view(a)->mesh_uv);
    fur_close(a);
    /* --uv 1 of the asset: the sphere's own UVs, which pass too */
    snprintf(args, sizeof args, "validate %s -q --uv 1", a3);
    assert_int_equal(run(args), 0);

    /* Bad values: usage errors. */
    assert_int_equal(run("bake builtin:sphere -o x.fur --fur-uv sometimes"), 2);
    assert_int_equal(run("bake builtin:sphere -o x.fur --gutter 0"), 2);
    assert_int_equal(run("bake builtin:sphere -o x.fur --gutter -1"), 2);
}

/* --fur-uv mesh refuses the Duck (exit 1, nothing written) and says how to bake it; the
 * stderr of an auto bake says why it laid the fur out anew, in one line. */
static void test_mesh_mode_refuses(void **state)
{
    (void)state;
    char args[4096], out[1024];
    snprintf(out, sizeof out, "%s/duck-refused.fur", work);
    snprintf(args, sizeof args, "bake '%s/%s' -o '%s' --hair-size 256 --fur-uv mesh", data, meshes[0].path, out);
    assert_int_equal(run(args), 1);
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);
    char *e = last_stderr();
    assert_non_null(strstr(e, "uv.overlap"));
    assert_non_null(strstr(e, "--fur-uv auto"));
    free(e);
    snprintf(args, sizeof args, "bake '%s/%s' -o '%s' --hair-size 256", data, meshes[0].path, out);
    assert_int_equal(run(args), 0);
    e = last_stderr();
    const char *line = strstr(e, "the mesh's UVs fail uv.overlap: the fur is laid out anew:");
    assert_non_null(line);
    assert_non_null(strstr(line, "charts, packing efficiency"));
    free(e);
}

/* Bakes meshes[mesh] with a --length-map of size x size pixels, black in columns below
 * white_from and white from there, into WORK/name.fur; hands back the source as imported
 * and the opened asset. */
static void bake_with_length_map(size_t mesh, const char *name, int size, int white_from, bake_mesh **m,
                                 fur_asset **a)
{
    char map[1024], out[1024], args[4096], src[1200];
    snprintf(map, sizeof map, "%s/%s.png", work, name);
    uint8_t *px = malloc((size_t)size * size * 4);
    assert_non_null(px);
    for (int k = 0; k < size * size; k++) {
        const uint8_t g = (k % size) < white_from ? 0 : 255;
        px[4 * k] = px[4 * k + 1] = px[4 * k + 2] = g;
        px[4 * k + 3] = 255;
    }
    assert_int_equal(bake_image_write_png(map, (uint32_t)size, (uint32_t)size, px, NULL), BAKE_OK);
    free(px);
    snprintf(src, sizeof src, "%s/%s", data, meshes[mesh].path);
    asset_path(name, out, sizeof out);
    snprintf(args, sizeof args, "bake '%s' -o '%s' --hair-size 1024 --base-size 64 --hair-format rg8 -q --length-map '%s'", src, out,
             map);
    assert_int_equal(run(args), 0);
    assert_int_equal(bake_import(src, NULL, m, NULL), BAKE_OK);
    assert_int_equal(fur_open_file(out, a, NULL), FUR_OK);
}

/* --length-map under a layout the bake made: painted over the mesh's UVs, read through them.
 * The map is black (no hair) where the mesh's u < 0.5, white elsewhere; at random surface
 * points the asset's HAIR level 0 (through VUVF) has hair on the white side only. */
static void test_maps_follow_mesh_uv(void **state)
{
    (void)state;
    bake_mesh *m = NULL;
    fur_asset *a = NULL;
    bake_with_length_map(0, "duck-map", 64, 32, &m, &a);
    const fur_view *fv = fur_asset_view(a);
    size_t n[2] = {0, 0}, hair[2] = {0, 0};
    for (int it = 0; it < 40000; it++) {
        const uint32_t t = (uint32_t)(rnd() * m->triangle_count) % m->triangle_count;
        double bc[3], fu, fvv, mu = 0;
        random_bary(bc);
        for (int k = 0; k < 3; k++)
            mu += bc[k] * m->uv[0][2 * m->indices[3 * t + k]];
        fur_uv_at(fv, t, bc, &fu, &fvv);
        mu -= floor(mu);
        if (mu > 0.4 && mu < 0.6)
            continue; /* hair footprints reach a little past the map's edge */
        const int side = mu >= 0.5;
        n[side]++;
        hair[side] += hair_at(fv, fu, fvv);
    }
    fur_close(a);
    bake_mesh_free(m);
    const double f0 = (double)hair[0] / n[0], f1 = (double)hair[1] / n[1];
    print_message("--length-map black for mesh u < 0.5: hair at %.4f of %zu points there, %.4f of %zu elsewhere\n",
                  f0, n[0], f1, n[1]);
    assert_true(n[0] > 1000 && n[1] > 1000);
    assert_true(f0 < 0.01);
    assert_true(f1 > 0.1);
}

/* CesiumMilkTruck under a black --length-map: the map is read through the mesh's UVs, so
 * the body and wheels get no hair; the glass and window trim have no TEXCOORD_0 (NaN as
 * imported) and keep scale 1 there, never a map read at NaN. */
static void test_maps_without_mesh_uv(void **state)
{
    (void)state;
    bake_mesh *m = NULL;
    fur_asset *a = NULL;
    bake_with_length_map(2, "truck-map", 16, 16, &m, &a);
    const fur_view *fv = fur_asset_view(a);
    assert_int_equal(fv->params->triangle_count, m->triangle_count);
    size_t n[2] = {0, 0}, hair[2] = {0, 0}; /* [1]: no mesh UVs */
    for (int it = 0; it < 200000 && (n[0] < 5000 || n[1] < 5000); it++) {
        const uint32_t t = (uint32_t)(rnd() * m->triangle_count) % m->triangle_count;
        const uint32_t *ix = &m->indices[3 * t];
        const int no_uv = isnan(m->uv[0][2 * ix[0]]) || isnan(m->uv[0][2 * ix[1]]) || isnan(m->uv[0][2 * ix[2]]);
        double bc[3], fu, fvv;
        random_bary(bc);
        fur_uv_at(fv, t, bc, &fu, &fvv);
        n[no_uv]++;
        hair[no_uv] += hair_at(fv, fu, fvv);
    }
    fur_close(a);
    bake_mesh_free(m);
    const double f0 = (double)hair[0] / n[0], f1 = (double)hair[1] / n[1];
    print_message("truck, black --length-map: hair at %.4f of %zu points on textured primitives, %.4f of %zu on "
                  "primitives without TEXCOORD_0\n",
                  f0, n[0], f1, n[1]);
    assert_true(n[0] >= 5000 && n[1] >= 5000);
    assert_true(f0 < 0.01);
    assert_true(f1 > 0.1);
}

/* Two quads stacked in 3D whose UVs are the same square (overlap 100%); nan: one position NaN. */
static bake_mesh *stacked_quads(int nan)
{
    bake_mesh *m = bake_mesh_create("stacked", 8, 4, BAKE_MESH_NORMALS, 1, 1, 0, 0);
    assert_non_null(m);
    for (uint32_t v = 0; v < 8; v++) {
        const float x = (float)((v & 1) ^ ((v >> 1) & 1)), y = (float)((v >> 1) & 1);
        m->positions[3 * v] = x;
        m->positions[3 * v + 1] = y;
        m->positions[3 * v + 2] = (float)(v / 4);
        m->normals[3 * v] = m->normals[3 * v + 1] = 0;
        m->normals[3 * v + 2] = 1;
        m->uv[0][2 * v] = 0.1f + 0.8f * x;
        m->uv[0][2 * v + 1] = 0.1f + 0.8f * y;
    }
    if (nan)
        m->positions[3 * 5] = NAN;
    const uint32_t I[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    memcpy(m->indices, I, sizeof I);
    m->primitives[0].triangle_count = 4;
    return m;
}

/* In the library: auto repacks a mesh whose only errors are its UVs', and refuses one with an
 * error no layout fixes (mesh.nonfinite), as before; the kept report is the new layout's. */
static void test_auto_only_for_uv_errors(void **state)
{
    (void)state;
    char out[1024];
    snprintf(out, sizeof out, "%s/stacked.fur", work);
    bake_desc d = {0};
    d.hair.size = 64;
    d.base_size = 64;
    bake_stats st;
    bake_report *rep = NULL;
    bake_error err = {0};
    bake_mesh *m = stacked_quads(0);
    assert_int_equal(bake_asset(m, &d, out, &rep, &st, &err), BAKE_OK);
    assert_true(st.repacked);
    assert_int_equal(st.layout_reason, BAKE_CHECK_UV_OVERLAP);
    assert_non_null(rep);
    assert_false(rep->failed);
    assert_int_equal(rep->overlap_pairs, 0);
    assert_int_equal(rep->uv_set, 1); /* the new set, after the mesh's own */
    bake_report_free(rep);
    bake_mesh_free(m);
    m = stacked_quads(1);
    assert_int_equal(bake_asset(m, &d, out, &rep, &st, &err), BAKE_ERR_VALIDATION);
    assert_false(st.repacked);
    assert_non_null(bake_report_finding(rep, BAKE_CHECK_NONFINITE));
    bake_report_free(rep);
    bake_mesh_free(m);
}

/* validate of a damaged asset: a clear error naming the file and what is wrong (exit 3);
 * an asset is known by its magic bytes whatever its name; --write-maps draws layout.png. */
static void test_validate_assets(void **state)
{
    (void)state;
    bake_mesh_i(3);
    char out[1024], bad[1024], renamed[1024], args[4096];
    asset_path(meshes[3].name, out, sizeof out);
    size_t n;
    uint8_t *d = test_slurp(out, &n);
    snprintf(renamed, sizeof renamed, "%s/bunny-asset.bin", work);
    FILE *f = fopen(renamed, "wb");
    fwrite(d, 1, n, f);
    fclose(f);
    snprintf(args, sizeof args, "validate %s --json %s/renamed.json --overlay %s/renamed.png --overlay-size 256 -q",
             renamed, work, work);
    assert_int_equal(run(args), 0);
    {
        char png[1024];
        snprintf(png, sizeof png, "%s/renamed.png", work);
        uint32_t w = 0, h = 0;
        uint8_t *rgba = NULL;
        assert_int_equal(bake_image_load(png, &w, &h, &rgba, NULL), BAKE_OK);
        assert_int_equal(w, 256);
        size_t lit = 0;
        for (size_t i = 0; i < (size_t)w * h; i++)
            lit += rgba[4 * i] > 100; /* the charts, grey to orange; the background and grid are dark */
        print_message("overlay of the bunny asset: %.3f of the pixels are charts\n", (double)lit / (w * h));
        assert_true(lit > w * h / 2); /* the layout covers over 60% of the square (less its outlines) */
        bake_free(rgba);
    }
    cJSON *j = load_json("renamed.json");
    assert_string_equal(at(j, "result", NULL, NULL)->valuestring, "pass");
    cJSON_Delete(j);
    /* a flipped byte in the middle (a chunk's bytes): checksum */
    d[n / 2] ^= 0x40;
    snprintf(bad, sizeof bad, "%s/bunny-bad.fur", work);
    f = fopen(bad, "wb");
    fwrite(d, 1, n, f);
    fclose(f);
    snprintf(args, sizeof args, "validate %s", bad);
    assert_int_equal(run(args), 3);
    char *e = last_stderr();
    assert_non_null(strstr(e, "bunny-bad.fur"));
    assert_non_null(strstr(e, "not a readable .fur asset"));
    assert_non_null(strstr(e, "checksum"));
    free(e);
    /* cut short */
    f = fopen(bad, "wb");
    fwrite(d, 1, n / 3, f);
    fclose(f);
    assert_int_equal(run(args), 3);
    e = last_stderr();
    assert_non_null(strstr(e, "truncated"));
    free(e);
    free(d);
    /* --write-maps: the fur layout's overlay beside the maps */
    snprintf(args, sizeof args, "bake '%s/%s' -o %s/maps.fur --hair-size 256 -q --write-maps %s/maps", data,
             meshes[3].path, work, work);
    assert_int_equal(run(args), 0);
    char png[1024];
    snprintf(png, sizeof png, "%s/maps/layout.png", work);
    uint32_t w = 0, h = 0;
    uint8_t *rgba = NULL;
    assert_int_equal(bake_image_load(png, &w, &h, &rgba, NULL), BAKE_OK);
    assert_int_equal(w, 1024);
    size_t magenta = 0;
    for (size_t i = 0; i < (size_t)w * h; i++)
        magenta += rgba[4 * i] > 200 && rgba[4 * i + 1] < 100 && rgba[4 * i + 2] > 180;
    assert_int_equal(magenta, 0); /* no overlap drawn */
    bake_free(rgba);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_fur_uv FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    TESTDATA_REQUIRE(dir);
    data = dir;
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layouts_validate_clean),
        cmocka_unit_test(test_colour_matches_source),
        cmocka_unit_test(test_tangents_follow_layout),
        cmocka_unit_test(test_fins_unchanged),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_passing_mesh_and_modes),
        cmocka_unit_test(test_mesh_mode_refuses),
        cmocka_unit_test(test_auto_only_for_uv_errors),
        cmocka_unit_test(test_maps_follow_mesh_uv),
        cmocka_unit_test(test_maps_without_mesh_uv),
        cmocka_unit_test(test_validate_assets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
