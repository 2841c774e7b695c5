/* test_groom.c — the groom in the bake (bake/groom.h, FORMAT.md "GROM", "GSHP"): GROM texels
 * decoded back to world through the asset's own VTAN/VNRM and compared with the comb's formula;
 * the poles of a vertically combed sphere stand straight; a comb map turns hairs where it is
 * painted and only there; the undercoat adds its hairs as configured and under the plan's
 * limits; GSHP holds the options and the layout's scale; same seed, same bytes. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bake/bake.h"
#include "fur/fur.h"
#include "testutil.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static char work[1024];

static const char *path_in(const char *name) { return test_path_in(work, name); }

static bake_mesh *sphere(uint32_t segments)
{
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = segments};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    return m;
}

static bake_desc base_desc(uint32_t size)
{
    bake_desc d = {0};
    d.hair.size = size;
    d.hair.seed = 7;
    d.hair.taper = 1;
    d.hair.length_variation = 0.5;
    return d;
}

static fur_asset *bake_open(bake_mesh *m, const bake_desc *d, const char *name, bake_stats *st)
{
    bake_error err = {0};
    if (bake_asset(m, d, path_in(name), NULL, st, &err) != BAKE_OK)
        fail_msg("%s: %s", name, err.message);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(path_in(name), &a, &ferr) != FUR_OK)
        fail_msg("%s: %s", name, ferr.message);
    return a;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void normalise(double a[3])
{
    double n = sqrt(dot3(a, a));
    for (int k = 0; k < 3; k++)
        a[k] /= n;
}

/* The surface at texel centre (x, y) of the asset's fur layout: the triangle containing it
 * (searched in VUVF), the interpolated frame, and the world vector of the decoded GROM texel. */
typedef struct surf {
    uint32_t tri;
    double b[3], P[3], N[3], T[3], B[3];
    double g[2], L[3];   /* the texel's lean vector, in the frame and in world */
} surf;

static int surface_at(const fur_view *v, uint32_t x, uint32_t y, surf *s)
{
    const uint32_t W = v->groom.width;
    const double u = (x + 0.5) / W, w = (y + 0.5) / v->groom.height;
    for (uint32_t t = 0; t < v->params->triangle_count; t++) {
        const uint32_t *ix = &v->triangles[3 * t];
        const float *a = &v->fur_uv[2 * ix[0]], *b = &v->fur_uv[2 * ix[1]], *c = &v->fur_uv[2 * ix[2]];
        double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if (area == 0)
            continue;
        double b0 = ((b[0] - u) * (c[1] - w) - (b[1] - w) * (c[0] - u)) / area;
        double b1 = ((c[0] - u) * (a[1] - w) - (c[1] - w) * (a[0] - u)) / area;
        double b2 = 1 - b0 - b1;
        if (b0 < 1e-6 || b1 < 1e-6 || b2 < 1e-6)
            continue; /* strictly inside: no texel on an edge between two triangles */
        s->tri = t;
        s->b[0] = b0, s->b[1] = b1, s->b[2] = b2;
        double wsum = 0;
        for (int k = 0; k < 3; k++)
            s->P[k] = s->N[k] = s->T[k] = 0;
        for (int i = 0; i < 3; i++) {
            for (int k = 0; k < 3; k++) {
                s->P[k] += s->b[i] * v->positions[3 * ix[i] + k];
                s->N[k] += s->b[i] * v->normals[3 * ix[i] + k];
                s->T[k] += s->b[i] * v->tangents[4 * ix[i] + k];
            }
            wsum += v->tangents[4 * ix[i] + 3];
        }
        normalise(s->N);
        double tn = dot3(s->T, s->N);
        for (int k = 0; k < 3; k++)
            s->T[k] -= tn * s->N[k];
        normalise(s->T);
        /* B = w cross(N, T) (FORMAT.md "VTAN") */
        double sign = wsum < 0 ? -1 : 1;
        s->B[0] = sign * (s->N[1] * s->T[2] - s->N[2] * s->T[1]);
        s->B[1] = sign * (s->N[2] * s->T[0] - s->N[0] * s->T[2]);
        s->B[2] = sign * (s->N[0] * s->T[1] - s->N[1] * s->T[0]);
        const uint8_t *q = v->groom.level_data[0] + 2 * ((size_t)y * W + x);
        s->g[0] = (q[0] - 128.0) / 127.0;
        s->g[1] = (q[1] - 128.0) / 127.0;
        for (int k = 0; k < 3; k++)
            s->L[k] = s->g[0] * s->T[k] + s->g[1] * s->B[k];
        return 1;
    }
    return 0;
}

/* RG8 quantisation: half a step per component, so |error| <= sqrt(2) / 254; the rest of the
 * budget covers the float VNRM/VTAN the asset stores against the bake's doubles. */
#define QUANT_TOL (1.5 / 127.0)

/* --comb 0,-1,0 --lean 60 on a sphere: away from the poles each hair leans 60 degrees toward
 * the projection of (0,-1,0) onto the tangent plane; at the poles (the projection vanishes)
 * it stands straight, and within 10 degrees of them it fades. */
static void test_comb_formula(void **state)
{
    (void)state;
    bake_mesh *m = sphere(48);
    bake_desc d = base_desc(256);
    d.groom.has_comb = 1;
    d.groom.comb[1] = -1;
    d.groom.has_lean = 1;
    d.groom.lean_deg = 60;
    bake_stats st;
    fur_asset *a = bake_open(m, &d, "comb.fur", &st);
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->groom.width, v->hair.width);
    assert_int_equal(v->groom.levels, 1);
    assert_int_equal(st.groom_source, BAKE_GROOM_COMB);
    const double comb[3] = {0, -1, 0};
    size_t full = 0, fade = 0;
    double worst = 0, min_alpha = 90, g_at_min = 1;
    for (uint32_t y = 0; y < v->groom.height; y += 1)
        for (uint32_t x = (y * 7) % 5; x < v->groom.width; x += 5) {
            surf s;
            if (!surface_at(v, x, y, &s))
                continue; /* no triangle holds the centre (near the poles' UV fans: grown gutter) */
            double dn = dot3(comb, s.N), p[3];
            for (int k = 0; k < 3; k++)
                p[k] = comb[k] - dn * s.N[k];
            double sin_alpha = sqrt(dot3(p, p)); /* |comb| = 1 */
            double alpha = asin(sin_alpha > 1 ? 1 : sin_alpha) / DEG;
            /* bake/groom.h: lean 60 deg * smoothstep(alpha / 10 deg) toward the projection */
            double xf = alpha / 10 > 1 ? 1 : alpha / 10, lean = 60 * DEG * xf * xf * (3 - 2 * xf);
            double e = 0;
            for (int k = 0; k < 3; k++) {
                double want = sin(lean) * p[k] / sin_alpha;
                e += (s.L[k] - want) * (s.L[k] - want);
            }
            e = sqrt(e);
            worst = e > worst ? e : worst;
            if (e > QUANT_TOL)
                fail_msg("texel (%u, %u), alpha %.2f deg: lean (%g %g %g), |error| %g > %g", x, y, alpha, s.L[0],
                         s.L[1], s.L[2], e, QUANT_TOL);
            if (alpha < min_alpha) {
                min_alpha = alpha;
                g_at_min = sqrt(s.g[0] * s.g[0] + s.g[1] * s.g[1]);
            }
            *(alpha >= 10 ? &full : &fade) += 1;
        }
    printf("comb: %zu texels at the full lean, %zu fading (worst |error| %.4f, tolerance %.4f); nearest the "
           "poles alpha %.2f deg, |g| %.4f\n", full, fade, worst, QUANT_TOL, min_alpha, g_at_min);
    assert_true(full > 1000 && fade > 50);
    /* the poles, where the projection vanishes: straight */
    assert_true(min_alpha < 1.5);
    assert_true(g_at_min <= sin(60 * DEG * 0.15 * 0.15 * (3 - 0.3)) + QUANT_TOL);
    fur_close(a);
    bake_mesh_free(m);
}

/* A flow map painted in one UV rectangle of the mesh's UVs (R 255: along +u at full strength):
 * hairs there lean --lean degrees along the surface's +u direction (from the triangle's own
 * positions and mesh UVs), everywhere else they stand straight. In the mesh's own UVs, and under
 * a fur layout of the bake's own (--fur-uv repack: charts turned and moved, the map still read
 * through the mesh's UVs, VUVM, and its direction carried onto the new charts). */
static void check_comb_map(int repack)
{
    const uint32_t MW = 64;
    uint8_t *map = malloc(MW * MW * 4);
    for (uint32_t y = 0; y < MW; y++)
        for (uint32_t x = 0; x < MW; x++) {
            uint8_t *p = map + 4 * (y * MW + x);
            int inside = x >= 16 && x < 32 && y >= 24 && y < 40; /* u 0.25..0.5, v 0.375..0.625 */
            p[0] = inside ? 255 : 128;
            p[1] = 128;
            p[2] = 0;
            p[3] = 255;
        }
    bake_mesh *m = sphere(48);
    bake_desc d = base_desc(256);
    d.groom.comb_map = map;
    d.groom.comb_map_w = d.groom.comb_map_h = MW;
    d.groom.has_lean = 1;
    d.groom.lean_deg = 40;
    d.fur_uv = repack ? BAKE_FUR_UV_REPACK : BAKE_FUR_UV_AUTO;
    fur_asset *a = bake_open(m, &d, repack ? "combmap-repack.fur" : "combmap.fur", NULL);
    const fur_view *v = fur_asset_view(a);
    const float *muv = v->mesh_uv ? v->mesh_uv : v->fur_uv;
    assert_true(!repack || v->mesh_uv);
    size_t in = 0, out = 0;
    for (uint32_t y = 0; y < v->groom.height; y += 2)
        for (uint32_t x = 0; x < v->groom.width; x += 2) {
            surf s;
            if (!surface_at(v, x, y, &s))
                continue;
            const uint32_t *tx = &v->triangles[3 * s.tri];
            double u = 0, w = 0;
            for (int i = 0; i < 3; i++) {
                u += s.b[i] * muv[2 * tx[i]];
                w += s.b[i] * muv[2 * tx[i] + 1];
            }
            const double margin = 1.5 / MW; /* bilinear blending reaches one map texel past the paint */
            int inside = u > 0.25 + margin && u < 0.5 - margin && w > 0.375 + margin && w < 0.625 - margin;
            int outside = u < 0.25 - margin || u > 0.5 + margin || w < 0.375 - margin || w > 0.625 + margin;
            if (outside) {
                if (s.g[0] != 0 || s.g[1] != 0)
                    fail_msg("texel (%u, %u) outside the painted region leans (%g, %g)", x, y, s.g[0], s.g[1]);
                out++;
            } else if (inside) {
                /* +u on the surface: dP/du of the triangle (E D^-1), projected onto the tangent plane */
                const uint32_t *ix = &v->triangles[3 * s.tri];
                const float *P0 = &v->positions[3 * ix[0]], *P1 = &v->positions[3 * ix[1]],
                            *P2 = &v->positions[3 * ix[2]];
                const float *t0 = &muv[2 * ix[0]], *t1 = &muv[2 * ix[1]], *t2 = &muv[2 * ix[2]];
                double d1u = t1[0] - t0[0], d1v = t1[1] - t0[1], d2u = t2[0] - t0[0], d2v = t2[1] - t0[1];
                double det = d1u * d2v - d2u * d1v, du[3];
                for (int k = 0; k < 3; k++)
                    du[k] = ((P1[k] - P0[k]) * d2v - (P2[k] - P0[k]) * d1v) / det;
                double dn = dot3(du, s.N);
                for (int k = 0; k < 3; k++)
                    du[k] -= dn * s.N[k];
                normalise(du);
                double e = 0;
                for (int k = 0; k < 3; k++)
                    e += (s.L[k] - sin(40 * DEG) * du[k]) * (s.L[k] - sin(40 * DEG) * du[k]);
                if (sqrt(e) > QUANT_TOL)
                    fail_msg("texel (%u, %u) in the painted region: lean (%g %g %g), want sin 40 along +u "
                             "(%g %g %g)", x, y, s.L[0], s.L[1], s.L[2], du[0], du[1], du[2]);
                in++;
            }
        }
    printf("comb map%s: %zu texels inside lean along +u, %zu outside stand straight\n",
           repack ? " under a layout of the bake's own" : "", in, out);
    assert_true(in > 200 && out > 2000);
    fur_close(a);
    bake_mesh_free(m);
    free(map);
}

static void test_comb_map_region(void **state)
{
    (void)state;
    check_comb_map(0);
    check_comb_map(1);
}

/* Reference: the world-area-weighted median of sqrt(uv area / world area) (FORMAT.md GSHP). */
static int by_first(const void *a, const void *b)
{
    double x = ((const double *)a)[0], y = ((const double *)b)[0];
    return x < y ? -1 : x > y;
}

static double ref_uv_per_world(const fur_view *v)
{
    const uint32_t T = v->params->triangle_count;
    double *r = calloc(2 * (size_t)T, sizeof *r), total = 0;
    uint32_t n = 0;
    for (uint32_t t = 0; t < T; t++) {
        const uint32_t *ix = &v->triangles[3 * t];
        double e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = v->positions[3 * ix[1] + k] - v->positions[3 * ix[0] + k];
            e2[k] = v->positions[3 * ix[2] + k] - v->positions[3 * ix[0] + k];
        }
        double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
        double wa = 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
        const float *a = &v->fur_uv[2 * ix[0]], *b = &v->fur_uv[2 * ix[1]], *c = &v->fur_uv[2 * ix[2]];
        double ua = 0.5 * fabs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        if (wa > 0 && ua > 0) {
            r[2 * n] = sqrt(ua / wa);
            r[2 * n + 1] = wa;
            total += wa;
            n++;
        }
    }
    qsort(r, n, 2 * sizeof *r, by_first);
    double acc = 0, med = 0;
    for (uint32_t i = 0; i < n; i++) {
        acc += r[2 * i + 1];
        if (acc >= total / 2) {
            med = r[2 * i];
            break;
        }
    }
    free(r);
    return med;
}

/* GSHP holds the shape options; the same seed gives byte-identical assets, another seed not. */
static void test_shape_and_determinism(void **state)
{
    (void)state;
    for (int run = 0; run < 3; run++) {
        bake_mesh *m = sphere(32);
        bake_desc d = base_desc(128);
        d.hair.length = 0.2;
        d.hair.seed = run == 2 ? 8 : 7;
        d.hair.undercoat_density = 2;
        d.hair.undercoat_length = 0.4;
        d.groom.has_comb = 1;
        d.groom.comb[0] = 1;
        d.groom.clump_size = 0.05;
        d.groom.clump = 0.7;
        d.groom.curl = 3;
        d.groom.curl_radius = 0.01;
        char name[32];
        snprintf(name, sizeof name, "shape%d.fur", run);
        fur_asset *a = bake_open(m, &d, name, NULL);
        const fur_shape *g = fur_asset_view(a)->shape;
        assert_non_null(g);
        assert_true(g->clump_size == 0.05f && g->clump == 0.7f && g->curl == 3.0f && g->curl_radius == 0.01f);
        assert_true(g->undercoat_density == 2.0f && g->undercoat_length == 0.4f);
        assert_int_equal(g->flags, 0);
        double want = ref_uv_per_world(fur_asset_view(a));
        assert_true(fabs(g->uv_per_world - want) <= 1e-5 * want);
        fur_close(a);
        bake_mesh_free(m);
    }
    size_t n0, n1, n2;
    uint8_t *a = test_slurp(path_in("shape0.fur"), &n0), *b = test_slurp(path_in("shape1.fur"), &n1);
    uint8_t *c = test_slurp(path_in("shape2.fur"), &n2);
    assert_int_equal(n0, n1);
    assert_memory_equal(a, b, n0);
    assert_true(n0 != n2 || memcmp(a, c, n0) != 0);
    free(a);
    free(b);
    free(c);
}

/* The undercoat: density scale D adds D times the coat's hairs (a Bernoulli count per
 * triangle: within 4 sigma of D times the coat's), drawn into the same texture where the coat's
 * taller hairs still win (no texel lower than without it), each of its own at most its
 * length scale tall. */
static void test_undercoat(void **state)
{
    (void)state;
    bake_stats plain, under;
    bake_mesh *m = sphere(32);
    bake_desc d = base_desc(512);
    d.hair.length = 0.1;
    d.hair.radius = 0.004;
    d.hair.density = 4000;
    fur_asset *a = bake_open(m, &d, "coat.fur", &plain);
    bake_mesh_free(m);
    m = sphere(32);
    d.hair.undercoat_density = 1;
    d.hair.undercoat_length = 0.4;
    fur_asset *b = bake_open(m, &d, "undercoat.fur", &under);
    bake_mesh_free(m);
    const double extra = (double)under.hairs - (double)plain.hairs;
    printf("undercoat: %llu hairs without, %llu with (x1 density)\n", (unsigned long long)plain.hairs,
           (unsigned long long)under.hairs);
    assert_true(fabs(extra - (double)plain.hairs) < 4 * sqrt((double)plain.hairs));
    const fur_view *va = fur_asset_view(a), *vb = fur_asset_view(b);
    assert_int_equal(va->hair.width, vb->hair.width);
    const uint8_t *ha = va->hair.level_data[0], *hb = vb->hair.level_data[0];
    size_t texels = (size_t)va->hair.width * va->hair.height, gained = 0;
    for (size_t i = 0; i < texels; i++) {
        assert_true(hb[2 * i] >= ha[2 * i]); /* taller wins: the coat stays */
        if (hb[2 * i] != ha[2 * i]) {
            assert_true(hb[2 * i] <= (int)(0.4 * 255 + 0.5)); /* an undercoat hair */
            gained++;
        }
    }
    assert_true(gained > texels / 50);
    fur_close(a);
    fur_close(b);
    /* both populations count toward the plan's 2^28 hairs */
    m = sphere(32);
    bake_hair_desc h = {.size = 512, .length = 0.1, .radius = 0.004, .seed = 1};
    bake_hair_plan plan;
    bake_error err = {0};
    h.density = 0.8 * (double)BAKE_HAIR_MAX_HAIRS / (4 * PI); /* the coat alone fits (sphere area < 4 pi) */
    assert_int_equal(bake_hair_plan_make(m, &h, &plan, &err), BAKE_OK);
    h.undercoat_density = 2;
    h.undercoat_length = 0.5;
    assert_int_equal(bake_hair_plan_make(m, &h, &plan, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "hairs"));
    /* and the scales' ranges */
    h.density = 100;
    const double bad[][2] = {{0.5, 0.5}, {17, 0.5}, {2, 0}, {0, 0.5}, {2, 1.5}, {NAN, 0.5}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        h.undercoat_density = bad[i][0];
        h.undercoat_length = bad[i][1];
        assert_int_equal(bake_hair_plan_make(m, &h, &plan, &err), BAKE_ERR_ARGUMENT);
        assert_non_null(strstr(err.message, "undercoat"));
    }
    bake_mesh_free(m);
}

/* Groom ranges, refused before any work with the option named. */
static void test_groom_refusals(void **state)
{
    (void)state;
    bake_desc d;
    bake_error err;
#define REFUSE(stmt, what)                                                                   \
    do {                                                                                     \
        bake_mesh *m = sphere(16);                                                           \
        d = base_desc(64);                                                                   \
        d.hair.length = 0.1;                                                                 \
        stmt;                                                                                \
        memset(&err, 0, sizeof err);                                                         \
        assert_int_equal(bake_asset(m, &d, path_in("refused.fur"), NULL, NULL, &err), BAKE_ERR_ARGUMENT); \
        if (!strstr(err.message, what))                                                      \
            fail_msg("'%s' does not name '%s'", err.message, what);                          \
        bake_mesh_free(m);                                                                   \
    } while (0)
    REFUSE((d.groom.has_lean = 1, d.groom.lean_deg = 30), "--lean 30 without --comb or --comb-map");
    REFUSE((d.groom.has_comb = 1, d.groom.comb[2] = 1, d.groom.has_lean = 1, d.groom.lean_deg = 86), "--lean 86");
    REFUSE((d.groom.has_comb = 1, d.groom.comb[2] = 1, d.groom.has_lean = 1, d.groom.lean_deg = -1), "--lean -1");
    REFUSE(d.groom.has_comb = 1, "--comb 0,0,0");
    REFUSE((d.groom.has_comb = 1, d.groom.comb[0] = NAN), "--comb nan");
    REFUSE(d.groom.clump = 1.5, "--clump 1.5");
    REFUSE(d.groom.clump_size = -1, "--clump-size -1");
    REFUSE(d.groom.curl = 17, "--curl 17");
    REFUSE(d.groom.curl_radius = 0.2, "--curl-radius 0.2"); /* longer than the hair (0.1) */
#undef REFUSE
    assert_null(fopen(path_in("refused.fur"), "rb"));
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "groom-work");
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_comb_formula),   cmocka_unit_test(test_comb_map_region),
        cmocka_unit_test(test_shape_and_determinism), cmocka_unit_test(test_undercoat),
        cmocka_unit_test(test_groom_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
