/* test_layout_merge.c — fewer charts (libbake/src/layout/merge.c) on meshes made
 * here whose least chart count, or whose density, is known by construction, each
 * layout checked as test_layout checks them (layout_check.h); and the 3D triangle
 * measure the layout shares with validation (geom.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geom.h"
#include "layout_check.h"

/* --- the 3D triangle measure validation shares (geom.h) --------------------- */

/* Twice the area by hand, the degenerate rule at its threshold (height 1e-6 of the
 * longest edge), and corners that are not finite: no area, degenerate. */
static void test_tri3_measure(void **state)
{
    (void)state;
    const float o[3] = {1, 2, 3}, x[3] = {4, 2, 3}, y[3] = {1, 6, 3};
    bake__tri3 m = bake__tri3_measure(o, x, y);
    assert_true(fabs(m.twice - 12.0) < 1e-12); /* legs 3 and 4 */
    assert_false(m.degenerate);
    assert_true(m.e1[0] == 3 && m.e2[1] == 4);
    /* a sliver of height h over a base of 1: degenerate below h = 1e-6 */
    const float b0[3] = {0, 0, 0}, b1[3] = {1, 0, 0}, hi[3] = {0.5f, 4e-6f, 0}, lo[3] = {0.5f, 2.5e-7f, 0};
    assert_false(bake__tri3_measure(b0, b1, hi).degenerate);
    assert_true(bake__tri3_measure(b0, b1, lo).degenerate);
    const float inf[3] = {INFINITY, 0, 0}, nan[3] = {0, NAN, 0};
    m = bake__tri3_measure(o, x, inf);
    assert_true(m.twice == 0 && m.degenerate);
    m = bake__tri3_measure(nan, x, y);
    assert_true(m.twice == 0 && m.degenerate);
}

/* --- merging: fewer charts on noisy surfaces -------------------------------- */

/* Deterministic noise in [-1, 1] (splitmix64 of k). */
static double noise1(uint64_t k)
{
    uint64_t z = k * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / (double)(1ull << 52) - 1;
}

/* A cube of side 2, n x n quads per face, no UVs: every face's own grid (the exact
 * weld joins the edges: their coordinates come from the same integers). Cube:
 * the faces' inner points move along the face's normal by noise of amp edge
 * lengths, so the face normals scatter as a scan's do, while the faces stay 90
 * degrees apart, beyond any chart's cone: six charts is the least by
 * construction. Sphere (a spherified cube of radius 1): every point moves
 * radially by that noise, the same for a point every face shares (its noise
 * is keyed by its integer grid coordinates). */
static bake_mesh *noisy_cube(int n, double amp, int sphere)
{
    const uint32_t per = (uint32_t)((n + 1) * (n + 1));
    bake_mesh *m = new_mesh(6 * per, (uint32_t)(12 * n * n), 0);
    uint32_t t = 0;
    for (int f = 0; f < 6; f++) {
        const int a = f / 2, u = (a + 1) % 3, w = (a + 2) % 3;
        const double s = f % 2 ? -1 : 1;
        for (int j = 0; j <= n; j++)
            for (int i = 0; i <= n; i++) {
                uint32_t v = (uint32_t)f * per + (uint32_t)(j * (n + 1) + i);
                int g[3];
                g[a] = s > 0 ? n : 0, g[u] = i, g[w] = j;
                double z = noise1((uint64_t)((g[0] * (n + 1) + g[1]) * (n + 1) + g[2]));
                float *p = &m->positions[3 * v];
                if (sphere) {
                    double q[3] = {-1 + 2.0 * g[0] / n, -1 + 2.0 * g[1] / n, -1 + 2.0 * g[2] / n};
                    double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
                    double r = (1 + amp * (1.5707963267948966 / n) * z) / l;
                    for (int k = 0; k < 3; k++)
                        p[k] = (float)(q[k] * r);
                } else {
                    int inner = i > 0 && i < n && j > 0 && j < n;
                    p[a] = (float)(s * (1 + (inner ? amp * (2.0 / n) * z : 0)));
                    p[u] = -1 + 2.0f * (float)i / (float)n;
                    p[w] = -1 + 2.0f * (float)j / (float)n;
                }
            }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                uint32_t q = (uint32_t)f * per + (uint32_t)(j * (n + 1) + i), b = q + 1, c = q + (uint32_t)n + 1,
                         d = c + 1;
                uint32_t *I = &m->indices[3 * t];
                if (s > 0) /* (u, w, a) is right-handed: counter-clockwise in (u, w) faces out */
                    I[0] = q, I[1] = b, I[2] = d, I[3] = q, I[4] = d, I[5] = c;
                else
                    I[0] = q, I[1] = d, I[2] = b, I[3] = q, I[4] = c, I[5] = d;
                t += 2;
            }
    }
    return m;
}

/* The per-triangle texel density sqrt(uv area / world area) of a layout: its CV
 * (standard deviation / mean over the laid-out triangles with area), computed
 * here from the corner UVs and the positions alone. */
static double density_cv(const bake_mesh *m, const bake__layout *L)
{
    double sum = 0, sum2 = 0;
    uint32_t n = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        if (L->triangle_chart[t] == UINT32_MAX)
            continue;
        const float *u = &L->corner_uv[6 * t];
        double ua = 0.5 * fabs(((double)u[2] - u[0]) * ((double)u[5] - u[1]) -
                               ((double)u[3] - u[1]) * ((double)u[4] - u[0]));
        const float *p[3];
        for (int k = 0; k < 3; k++)
            p[k] = &m->positions[3 * m->indices[3 * t + k]];
        double e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)p[1][k] - p[0][k];
            e2[k] = (double)p[2][k] - p[0][k];
        }
        double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2], z = e1[0] * e2[1] - e1[1] * e2[0];
        double wa = 0.5 * sqrt(x * x + y * y + z * z);
        if (!(wa > 0))
            continue;
        double d = sqrt(ua / wa);
        sum += d;
        sum2 += d * d;
        n++;
    }
    double mean = sum / n, var = sum2 / n - mean * mean;
    return sqrt(var > 0 ? var : 0) / mean;
}

/* A noisy cube (3,072 triangles, normals scattered by 0.3 edge lengths of
 * noise): the faces' noisy triangles that no chart's cone takes must join the
 * face around them instead of becoming charts of their own: at most twice the
 * six by construction (before merging: 52), each chart one island, without
 * overlap, at the gutter, and the density as uniform as a grown chart's. */
static void test_merge_noisy_cube(void **state)
{
    (void)state;
    bake_mesh *m = noisy_cube(16, 0.3, 0);
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 0, &L);
    printf("noisy cube: %u charts, efficiency %.1f%%\n", L.chart_count, 100 * L.efficiency);
    assert_true(L.chart_count >= 6);
    assert_true(L.chart_count <= 12);
    assert_true(density_cv(m, &L) <= 0.05);
    check_layout(m, &L, "noisy cube");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A torus (radii 2 and 1, 96 x 32 quads, 6,144 triangles, no UVs) whose points
 * move along the tube's normal by noise of 0.15 edge lengths, scan-like: half
 * the charts the cones alone cut (273 before merging), a density CV of at most
 * 5%, packed as the shared data are (a ring's charts pack to about 64%). */
static void test_merge_noisy_torus(void **state)
{
    (void)state;
    const uint32_t nu = 96, nv = 32;
    bake_mesh *m = new_mesh(nu * nv, 2 * nu * nv, 0);
    const double pi2 = 6.283185307179586, edge = pi2 / nv;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t v = j * nu + i;
            double a = pi2 * i / nu, b = pi2 * j / nv, r = 1 + 0.15 * edge * noise1(v);
            m->positions[3 * v] = (float)((2 + r * cos(b)) * cos(a));
            m->positions[3 * v + 1] = (float)((2 + r * cos(b)) * sin(a));
            m->positions[3 * v + 2] = (float)(r * sin(b));
        }
    uint32_t t = 0;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t q = j * nu + i, b = j * nu + (i + 1) % nu, c = ((j + 1) % nv) * nu + i,
                     d = ((j + 1) % nv) * nu + (i + 1) % nu;
            uint32_t *I = &m->indices[3 * t];
            I[0] = q, I[1] = b, I[2] = d, I[3] = q, I[4] = d, I[5] = c;
            t += 2;
        }
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 0, &L);
    double cv = density_cv(m, &L);
    printf("noisy torus: %u charts, efficiency %.1f%%, density cv %.2f%%\n", L.chart_count, 100 * L.efficiency,
           100 * cv);
    assert_true(L.chart_count <= 140);
    assert_true(cv <= 0.05);
    assert_true(L.efficiency >= 0.6);
    check_layout(m, &L, "noisy torus");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A flat 4 x 4 grid (no UVs) with one face folded down 90 degrees on a border
 * edge, a flap: no plane takes both within a cone, but the flap unfolds about its
 * edge without distortion, so the layout is one chart (two before hinging),
 * one island, and every face keeps the same density exactly. */
static void test_merge_hinged_flap(void **state)
{
    (void)state;
    bake_mesh *g = grid_mesh(4, 4, 0);
    bake_mesh *m = new_mesh(g->vertex_count + 1, g->triangle_count + 1, 0);
    memcpy(m->positions, g->positions, 3 * sizeof(float) * g->vertex_count);
    memcpy(m->indices, g->indices, 3 * sizeof(uint32_t) * g->triangle_count);
    /* the grid's first triangle runs (-1,0) -> (-0.5,0) along y = 0: the flap the other way */
    const uint32_t x = g->vertex_count, a = 0, b = 1;
    m->positions[3 * x] = -0.75f;
    m->positions[3 * x + 1] = 0;
    m->positions[3 * x + 2] = -0.5f;
    uint32_t *I = &m->indices[3 * g->triangle_count];
    I[0] = b, I[1] = a, I[2] = x;
    bake_mesh_free(g);
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 0, &L);
    assert_int_equal(L.chart_count, 1);
    /* uv area / world area one constant: the grid's faces 0.5 x 0.25 / 2, the flap 0.5 x 0.5 / 2 */
    double ratio = NAN;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *u = &L.corner_uv[6 * t];
        double ua = 0.5 * fabs(((double)u[2] - u[0]) * ((double)u[5] - u[1]) - ((double)u[3] - u[1]) * ((double)u[4] - u[0]));
        double wa = t == m->triangle_count - 1 ? 0.125 : 0.0625;
        if (t == 0)
            ratio = ua / wa;
        assert_true(fabs(ua / wa / ratio - 1) < 1e-4);
    }
    check_layout(m, &L, "hinged flap");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A noisy sphere (a spherified cube, 24 x 24 quads per face, 6,912 triangles, no
 * UVs; radial noise of 0.15 edge lengths): packed at least 65% full with a
 * density CV of at most 5%, in few charts. */
static void test_merge_noisy_sphere(void **state)
{
    (void)state;
    bake_mesh *m = noisy_cube(24, 0.15, 1);
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 0, &L);
    double cv = density_cv(m, &L);
    printf("noisy sphere: %u charts, efficiency %.1f%%, density cv %.2f%%\n", L.chart_count, 100 * L.efficiency,
           100 * cv);
    assert_true(L.chart_count <= 60);
    assert_true(cv <= 0.05);
    assert_true(L.efficiency >= 0.65);
    check_layout(m, &L, "noisy sphere");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tri3_measure),
        cmocka_unit_test(test_merge_noisy_cube),
        cmocka_unit_test(test_merge_hinged_flap),
        cmocka_unit_test(test_merge_noisy_torus),
        cmocka_unit_test(test_merge_noisy_sphere),
    };
    return cmocka_run_group_tests_name("layout merging", tests, NULL, NULL);
}
