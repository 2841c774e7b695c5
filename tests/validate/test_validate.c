/* test_validate.c — bake_validate() on generated meshes with known UV defects.
 * Every expected number is derived from the construction, not from a run. */
#include "meshgen.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#define PI_D 3.14159265358979323846

static bake_validate_desc desc0(void)
{
    bake_validate_desc d;
    memset(&d, 0, sizeof d);
    return d;
}

/* --- primitives: clean meshes ------------------------------------------ */

static void check_outward(const bake_mesh *m, int sphere)
{
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *i = &m->indices[3 * t];
        const float *a = &m->positions[3 * i[0]], *b = &m->positions[3 * i[1]],
                    *c = &m->positions[3 * i[2]];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double sn[3] = {0, 0, 0}, cen[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int a2 = 0; a2 < 3; a2++) {
                sn[a2] += m->normals[3 * i[k] + a2];
                cen[a2] += m->positions[3 * i[k] + a2] / 3.0;
            }
        double dn = n[0] * sn[0] + n[1] * sn[1] + n[2] * sn[2];
        if (!(dn > 0))
            fail_msg("triangle %u: front face against its vertex normals", t);
        if (sphere) {
            double dc = n[0] * cen[0] + n[1] * cen[1] + n[2] * cen[2];
            if (!(dc > 0))
                fail_msg("triangle %u faces inwards", t);
        }
    }
}

static void test_sphere_clean(void **state)
{
    (void)state;
    bake_primitive_desc pd = {BAKE_PRIM_SPHERE, 32, 16, 1.0f, 0};
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_primitive_generate(&pd, &m, &err), BAKE_OK);
    check_outward(m, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(problem_count(r), 0);
    assert_false(r->failed);
    assert_int_equal(r->triangle_count, 2 * 32 * 15);
    assert_int_equal(r->island_count, 1);
    assert_int_equal(r->components, 1);
    assert_int_equal(r->boundary_edges, 0);
    assert_int_equal(r->nonmanifold_edges, 0);
    assert_int_equal(r->nonmanifold_vertices, 0);
    /* welded: 15 rings of 32 + 2 poles; Euler (V - E + F = 2) gives the edges */
    assert_int_equal(r->welded_vertices, 15 * 32 + 2);
    assert_int_equal(r->edges, r->welded_vertices + r->triangle_count - 2);
    assert_int_equal(r->overlap_pairs, 0);
    assert_int_equal(r->flipped, 0);
    assert_int_equal(r->degenerate_uv + r->degenerate_3d, 0);
    assert_int_equal(r->outside_triangles, 0);
    /* the pole rows leave one half-cell triangle gap per segment: 1/R in all */
    assert_true(fabs(r->coverage - (1.0 - 1.0 / 16)) < 1e-6);
    assert_true(fabs(r->uv_area - (1.0 - 1.0 / 16)) < 1e-6);
    assert_true(isinf(r->min_gutter_texels));
    assert_true(r->world_area < 4 * PI_D && r->world_area > 0.95 * 4 * PI_D);
    assert_true(r->stretch.min > 0 && r->stretch.max >= r->stretch.p95 &&
                r->stretch.p95 >= r->stretch.p50 && r->stretch.p50 >= r->stretch.p05 &&
                r->stretch.p05 >= r->stretch.min);
    for (uint32_t t = 0; t < r->triangle_count; t++) {
        assert_int_equal(r->triangle_flags[t], 0);
        assert_int_equal(r->triangle_island[t], 0);
    }
    bake_report_free(r);
    bake_mesh_free(m);
}

static void test_torus_clean(void **state)
{
    (void)state;
    bake_primitive_desc pd = {BAKE_PRIM_TORUS, 48, 24, 1.0f, 0.25f};
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_primitive_generate(&pd, &m, &err), BAKE_OK);
    check_outward(m, 0);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(problem_count(r), 0);
    assert_int_equal(r->island_count, 1);
    assert_int_equal(r->components, 1);
    assert_int_equal(r->boundary_edges, 0);
    assert_int_equal(r->welded_vertices, 48 * 24);
    assert_int_equal(r->edges, 3 * 48 * 24); /* genus 1: V - E + F = 0 */
    assert_int_equal(r->overlap_pairs, 0);
    assert_int_equal(r->flipped, 0);
    assert_true(fabs(r->coverage - 1.0) < 1e-9);
    /* area of a torus 4 pi^2 R r; the polyhedron is a little smaller */
    double area = 4 * PI_D * PI_D * 0.25;
    assert_true(r->world_area < area && r->world_area > 0.98 * area);
    bake_report_free(r);
    bake_mesh_free(m);
}

/* --- outside [0,1] ----------------------------------------------------- */

static void test_outside_fixable(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 4, 4, 0, 0, 0, 1, 1, 2.0f, -1.0f, 1, 1); /* UVs [2,3] x [-1,0] */
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->island_count, 1);
    assert_int_equal(r->outside_islands, 1);
    assert_int_equal(r->fixable_islands, 1);
    assert_int_equal(r->outside_triangles, 32);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_FIXABLE);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    assert_int_equal(f->count, 1);
    assert_int_equal(f->example_count, 1);
    assert_int_equal(f->examples[0].shift_u, -2);
    assert_int_equal(f->examples[0].shift_v, 1);
    assert_int_equal(f->examples[0].island, 0);
    assert_int_equal(r->islands[0].shift_u, -2);
    assert_int_equal(r->islands[0].shift_v, 1);
    assert_true(r->islands[0].fixable && r->islands[0].outside);
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_UNFIXABLE));
    assert_false(r->failed);
    for (uint32_t t = 0; t < 32; t++)
        assert_int_equal(r->triangle_flags[t], BAKE_TRI_OUTSIDE | BAKE_TRI_OUTSIDE_FIXABLE);
    assert_true(r->coverage == 0);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_outside_unfixable(void **state)
{
    (void)state;
    mb *b = mb_new();
    /* island 0 inside; island 1 straddles u = 1: columns at u 0.8 .. 1.2 */
    mb_grid(b, 2, 2, 0, 0, 0, 1, 1, 0.0f, 0.0f, 0.5f, 0.5f);
    mb_grid(b, 4, 2, 5, 0, 0, 1, 1, 0.8f, 0.5f, 0.4f, 0.25f);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->island_count, 2);
    assert_int_equal(r->outside_islands, 1);
    assert_int_equal(r->fixable_islands, 0);
    /* the last two columns reach beyond 1 + tolerance: 2 columns x 2 rows x 2 */
    assert_int_equal(r->outside_triangles, 8);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_UNFIXABLE);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(f->count, 1);
    assert_int_equal(f->examples[0].island, 1);
    assert_true(fabs(f->examples[0].value - 0.2) < 1e-6);
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_FIXABLE));
    assert_true(r->failed);
    assert_false(r->islands[0].outside);
    assert_true(r->islands[1].outside && !r->islands[1].fixable);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* --- overlap ----------------------------------------------------------- */

/* Two quads 0.5 x 0.5, the second shifted by 0.25 in u: the intersection is
 * 0.25 x 0.5 = 0.125. With both split along the (0,0)-(1,1) diagonal, three
 * of the four triangle pairs overlap (the pair above A's diagonal and below
 * B's does not: y >= x and y <= x - 0.25 never meet). */
static void test_overlap_known_area(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 1, 1, 0, 0, 0, 1, 1, 0.125f, 0.125f, 0.5f, 0.5f);
    mb_grid(b, 1, 1, 3, 0, 0, 1, 1, 0.375f, 0.125f, 0.5f, 0.5f);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->island_count, 2);
    assert_int_equal(r->overlap_pairs, 3);
    assert_int_equal(r->overlap_triangles, 4);
    assert_true(fabs(r->overlap_area - 0.125) < 1e-9);
    assert_true(fabs(r->uv_area - 0.5) < 1e-9);
    assert_true(fabs(r->overlap_percent - 25.0) < 1e-7);
    /* union: 0.25 + 0.25 - 0.125 */
    assert_true(fabs(r->coverage - 0.375) < 1e-9);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_OVERLAP);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR); /* 25% > 0.1% */
    assert_int_equal(f->count, 3);
    assert_int_equal(f->example_count, 3);
    double sum = 0;
    for (uint32_t i = 0; i < f->example_count; i++) {
        assert_true(f->examples[i].triangle < 2 && f->examples[i].other >= 2);
        sum += f->examples[i].value;
    }
    assert_true(fabs(sum - 0.125) < 1e-9);
    for (uint32_t t = 0; t < 4; t++)
        assert_true(r->triangle_flags[t] & BAKE_TRI_OVERLAP);
    assert_true(r->failed);
    /* the borders cross: no gutter */
    assert_true(r->min_gutter_texels == 0);
    bake_report_free(r);

    /* at or below the threshold: a warning */
    bake_validate_desc d = desc0();
    d.overlap_threshold = 25.0;
    r = validate_or_die(m, &d);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_OVERLAP), BAKE_SEVERITY_WARNING);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* Touching is not overlapping: quads sharing an edge (one island, and two
 * islands that meet edge to edge) and corner to corner. */
static void test_overlap_touching(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 3, 3, 0, 0, 0, 1, 1, 0.0f, 0.0f, 0.5f, 0.5f);
    mb_grid(b, 1, 1, 3, 0, 0, 1, 1, 0.5f, 0.0f, 0.25f, 0.5f);  /* edge to edge */
    mb_grid(b, 1, 1, 6, 0, 0, 1, 1, 0.5f, 0.5f, 0.25f, 0.25f); /* corner to corner */
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->island_count, 3);
    assert_int_equal(r->overlap_pairs, 0);
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_OVERLAP));
    assert_true(fabs(r->coverage - (0.25 + 0.125 + 0.0625)) < 1e-9);
    assert_true(r->min_gutter_texels == 0);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_GUTTER), BAKE_SEVERITY_WARNING);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* A brute-force O(n^2) reference for the broad phase: every pair, separating
 * axes on doubles and an independent clip (here: of b by a), compared with
 * the grid's pair count and area on scattered random triangles. */
static double tri_orient(const double *p, const double *q, const double *r)
{
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

static double ref_overlap(const double a[6], const double b[6])
{
    /* clip polygon b (as a list) by the three half-planes of a (made CCW) */
    double A[6];
    memcpy(A, a, sizeof A);
    if (tri_orient(&A[0], &A[2], &A[4]) < 0) {
        double t0 = A[2], t1 = A[3];
        A[2] = A[4];
        A[3] = A[5];
        A[4] = t0;
        A[5] = t1;
    }
    double poly[32][2], out[32][2];
    int n = 3;
    for (int i = 0; i < 3; i++) {
        poly[i][0] = b[2 * i];
        poly[i][1] = b[2 * i + 1];
    }
    for (int e = 0; e < 3 && n; e++) {
        const double *p = &A[2 * e], *q = &A[2 * ((e + 1) % 3)];
        int k = 0;
        for (int i = 0; i < n; i++) {
            const double *s = poly[i], *t = poly[(i + 1) % n];
            double ds = tri_orient(p, q, s), dt = tri_orient(p, q, t);
            if (ds >= 0) {
                out[k][0] = s[0];
                out[k][1] = s[1];
                k++;
            }
            if ((ds >= 0) != (dt >= 0)) {
                double f = ds / (ds - dt);
                out[k][0] = s[0] + f * (t[0] - s[0]);
                out[k][1] = s[1] + f * (t[1] - s[1]);
                k++;
            }
        }
        memcpy(poly, out, sizeof(double) * 2 * (size_t)k);
        n = k;
    }
    double area = 0;
    for (int i = 0; i < n; i++)
        area += poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1];
    return fabs(0.5 * area);
}

static float lcg(uint32_t *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    return (float)(*seed >> 8) / 16777216.0f;
}

static void test_overlap_matches_brute_force(void **state)
{
    (void)state;
    mb *b = mb_new();
    uint32_t seed = 12345;
#define RND() lcg(&seed)
    const int N = 400;
    for (int t = 0; t < N; t++) {
        float cx = RND() * 1.2f - 0.1f, cy = RND() * 1.2f - 0.1f, s = 0.01f + 0.08f * RND();
        uint32_t v0 = mb_vertex(b, (float)t, 0, 0, cx + s * (RND() - 0.5f), cy + s * (RND() - 0.5f));
        uint32_t v1 = mb_vertex(b, (float)t + 1, 0, 0, cx + s * (RND() - 0.5f), cy + s * (RND() - 0.5f));
        uint32_t v2 = mb_vertex(b, (float)t, 1, 0, cx + s * (RND() - 0.5f), cy + s * (RND() - 0.5f));
        mb_tri(b, v0, v1, v2);
    }
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    uint64_t pairs = 0;
    double area = 0;
    for (int i = 0; i < N; i++)
        for (int j = i + 1; j < N; j++) {
            double A[6], B[6];
            for (int k = 0; k < 3; k++) {
                A[2 * k] = b->uv[2 * b->idx[3 * i + k]];
                A[2 * k + 1] = b->uv[2 * b->idx[3 * i + k] + 1];
                B[2 * k] = b->uv[2 * b->idx[3 * j + k]];
                B[2 * k + 1] = b->uv[2 * b->idx[3 * j + k] + 1];
            }
            double ai = fabs(0.5 * tri_orient(&A[0], &A[2], &A[4]));
            double aj = fabs(0.5 * tri_orient(&B[0], &B[2], &B[4]));
            if (ai < 1e-7 || aj < 1e-7) /* no random slivers near the degenerate rule */
                fail_msg("random triangle %d or %d too thin for this test", i, j);
            double x = ref_overlap(A, B);
            if (x > 1e-6 * (ai < aj ? ai : aj)) {
                pairs++;
                area += x;
            }
        }
    assert_true(pairs > 20); /* the scatter is dense enough to mean something */
    assert_int_equal(r->overlap_pairs, pairs);
    assert_true(fabs(r->overlap_area - area) < 1e-9);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
#undef RND
}

/* Coverage is the union's area however deeply triangles stack: three (and a
 * hundred) copies of one half-square triangle cover 50%, and a dense random
 * scatter agrees with a point-sampled reference. */
static int in_tri(const float *a, const float *b, const float *c, double x, double y)
{
    double d1 = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    double d2 = (c[0] - b[0]) * (y - b[1]) - (c[1] - b[1]) * (x - b[0]);
    double d3 = (a[0] - c[0]) * (y - c[1]) - (a[1] - c[1]) * (x - c[0]);
    return (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
}

static void test_coverage_deep_stacks(void **state)
{
    (void)state;
    const int copies[] = {3, 4, 100};
    for (int k = 0; k < 3; k++) {
        mb *b = mb_new();
        for (int i = 0; i < copies[k]; i++) {
            uint32_t v0 = mb_vertex(b, 0, 0, (float)i, 0, 0), v1 = mb_vertex(b, 1, 0, (float)i, 1, 0),
                     v2 = mb_vertex(b, 0, 1, (float)i, 0, 1);
            mb_tri(b, v0, v1, v2);
        }
        bake_mesh *m = mb_mesh(b, 1);
        bake_report *r = validate_or_die(m, NULL);
        if (!(fabs(r->coverage - 0.5) < 1e-9))
            fail_msg("%d copies: coverage %.12g, expected 0.5", copies[k], r->coverage);
        bake_report_free(r);
        bake_mesh_free(m);
        free(b);
    }
    /* three shifted copies of a square: union 0.5 x 0.7 */
    mb *b = mb_new();
    for (int i = 0; i < 3; i++)
        mb_grid(b, 1, 1, 2.0f * (float)i, 0, 0, 1, 1, 0.25f, 0.1f + 0.1f * (float)i, 0.5f, 0.5f);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    if (!(fabs(r->coverage - 0.35) < 1e-7)) /* the corners are floats */
        fail_msg("shifted squares: coverage %.12g, expected 0.35", r->coverage);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);

    /* a dense scatter, stacked many deep, partly outside the square */
    b = mb_new();
    uint32_t seed = 777;
    const int N = 150;
    for (int t = 0; t < N; t++) {
        float cx = lcg(&seed) * 0.8f + 0.1f, cy = lcg(&seed) * 0.8f + 0.1f, sz = 0.1f + 0.3f * lcg(&seed);
        uint32_t v0 = mb_vertex(b, (float)t, 0, 0, cx + sz * (lcg(&seed) - 0.5f), cy + sz * (lcg(&seed) - 0.5f));
        uint32_t v1 = mb_vertex(b, (float)t + 1, 0, 0, cx + sz * (lcg(&seed) - 0.5f), cy + sz * (lcg(&seed) - 0.5f));
        uint32_t v2 = mb_vertex(b, (float)t, 1, 0, cx + sz * (lcg(&seed) - 0.5f), cy + sz * (lcg(&seed) - 0.5f));
        mb_tri(b, v0, v1, v2);
    }
    m = mb_mesh(b, 1);
    r = validate_or_die(m, NULL);
    const int S = 1000;
    uint64_t hit = 0;
    for (int y = 0; y < S; y++)
        for (int x = 0; x < S; x++) {
            double px = (x + 0.5) / S, py = (y + 0.5) / S;
            for (int t = 0; t < N; t++) {
                const uint32_t *ix = &b->idx[3 * t];
                if (in_tri(&b->uv[2 * ix[0]], &b->uv[2 * ix[1]], &b->uv[2 * ix[2]], px, py)) {
                    hit++;
                    break;
                }
            }
        }
    double ref = (double)hit / ((double)S * S);
    if (!(fabs(r->coverage - ref) < 3e-3))
        fail_msg("scatter: coverage %.6f, point-sampled %.6f", r->coverage, ref);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* Nothing that cannot carry a single hair passes: every triangle without 3D
 * area, every one without UV area, or each lacking one of the two. */
static void test_no_hair_area(void **state)
{
    (void)state;
    for (int kind = 0; kind < 4; kind++) {
        mb *b = mb_new();
        for (int i = 0; i < 4; i++) {
            float z = (float)i;
            uint32_t v0, v1, v2;
            int flat3d = kind == 0 || (kind == 2 && i % 2 == 0), flatuv = kind == 1 || (kind == 2 && i % 2 == 1);
            if (kind == 3)
                flat3d = flatuv = 0;
            v0 = mb_vertex(b, 0, 0, z, 0.1f * (float)i, 0);
            v1 = mb_vertex(b, 1, 0, z, 0.1f * (float)i + 0.05f, flatuv ? 0.0f : 0.05f);
            v2 = mb_vertex(b, flat3d ? 2.0f : 0.0f, flat3d ? 0.0f : 1.0f, z, 0.1f * (float)i + 0.1f, 0);
            mb_tri(b, v0, v1, v2);
        }
        bake_mesh *m = mb_mesh(b, 1);
        bake_report *r = validate_or_die(m, NULL);
        const bake_finding *f = bake_report_finding(r, BAKE_CHECK_NO_HAIR_AREA);
        if (kind < 3) {
            if (!f)
                fail_msg("kind %d: no mesh.no_hair_area", kind);
            assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
            assert_true(r->failed);
        } else {
            assert_null(f);
        }
        bake_report_free(r);
        bake_mesh_free(m);
        free(b);
    }
    assert_string_equal(bake_check_code(BAKE_CHECK_NO_HAIR_AREA), "mesh.no_hair_area");
}

/* --- flipped, degenerate ----------------------------------------------- */

static mb *flipped_mesh(void)
{
    mb *b = mb_new();
    mb_grid(b, 4, 4, 0, 0, 0, 1, 1, 0.0f, 0.0f, 0.5f, 0.5f); /* 32 triangles, positive */
    /* a 2 x 1 strip mirrored in u: 4 triangles wound the other way */
    uint32_t first = mb_grid(b, 2, 1, 3, 0, 0, 1, 1, 0.0f, 0.0f, 1, 1);
    for (uint32_t v = first; v < b->nv; v++)
        b->uv[2 * v] = 0.9f - 0.25f * b->uv[2 * v];
    for (uint32_t v = first; v < b->nv; v++)
        b->uv[2 * v + 1] = 0.6f + 0.25f * b->uv[2 * v + 1];
    return b;
}

static void test_flipped(void **state)
{
    (void)state;
    mb *b = flipped_mesh();
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->flipped, 4);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_FLIPPED);
    assert_non_null(f);
    assert_int_equal(f->count, 4);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    for (uint32_t t = 0; t < r->triangle_count; t++)
        assert_int_equal(!!(r->triangle_flags[t] & BAKE_TRI_FLIPPED), t >= 32);
    assert_int_equal(r->overlap_pairs, 0);
    bake_report_free(r);

    /* mirror everything: the dominant winding flips with it, and the same 4
     * triangles stay the odd ones out */
    for (uint32_t v = 0; v < b->nv; v++)
        m->uv[0][2 * v] = 1.0f - m->uv[0][2 * v];
    r = validate_or_die(m, NULL);
    assert_int_equal(r->flipped, 4);
    for (uint32_t t = 0; t < r->triangle_count; t++)
        assert_int_equal(!!(r->triangle_flags[t] & BAKE_TRI_FLIPPED), t >= 32);
    bake_report_free(r);
    bake_mesh_free(m);

    /* one consistently mirrored layout (v flipped, as glTF's v-down does): none */
    mb *g = mb_new();
    mb_grid(g, 3, 3, 0, 0, 0, 1, 1, 0.0f, 1.0f, 1.0f, -1.0f);
    m = mb_mesh(g, 1);
    r = validate_or_die(m, NULL);
    assert_int_equal(r->flipped, 0);
    assert_int_equal(problem_count(r), 0);
    bake_report_free(r);
    bake_mesh_free(m);
    free(g);
    free(b);
}

static void test_degenerate(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 2, 2, 0, 0, 0, 1, 1, 0.0f, 0.0f, 0.5f, 0.5f); /* 8 clean triangles */
    /* UV-degenerate, fine in 3D: collinear UVs, and all three UVs equal */
    uint32_t a = mb_vertex(b, 5, 0, 0, 0.6f, 0.6f), c = mb_vertex(b, 6, 0, 0, 0.7f, 0.7f),
             d = mb_vertex(b, 5, 1, 0, 0.8f, 0.8f);
    mb_tri(b, a, c, d);
    a = mb_vertex(b, 7, 0, 0, 0.9f, 0.1f);
    c = mb_vertex(b, 8, 0, 0, 0.9f, 0.1f);
    d = mb_vertex(b, 7, 1, 0, 0.9f, 0.1f);
    mb_tri(b, a, c, d);
    /* 3D-degenerate, fine in UV: collinear points, and a zero-length edge */
    a = mb_vertex(b, 10, 0, 0, 0.6f, 0.0f);
    c = mb_vertex(b, 11, 1, 1, 0.7f, 0.0f);
    d = mb_vertex(b, 12, 2, 2, 0.6f, 0.1f);
    mb_tri(b, a, c, d);
    a = mb_vertex(b, 13, 0, 0, 0.8f, 0.0f);
    c = mb_vertex(b, 13, 0, 0, 0.9f, 0.0f);
    d = mb_vertex(b, 14, 0, 0, 0.8f, 0.1f);
    mb_tri(b, a, c, d);
    /* a thin but honest sliver (height 1e-3 of its base) in both: not degenerate */
    a = mb_vertex(b, 20, 0, 0, 0.0f, 0.9f);
    c = mb_vertex(b, 21, 0, 0, 0.5f, 0.9f);
    d = mb_vertex(b, 20.5f, 1e-3f, 0, 0.25f, 0.9005f);
    mb_tri(b, a, c, d);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->degenerate_uv, 2);
    assert_int_equal(r->degenerate_3d, 2);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_DEGENERATE), BAKE_SEVERITY_WARNING);
    assert_int_equal(finding_severity(r, BAKE_CHECK_MESH_DEGENERATE), BAKE_SEVERITY_WARNING);
    assert_int_equal(bake_report_finding(r, BAKE_CHECK_UV_DEGENERATE)->count, 2);
    assert_int_equal(bake_report_finding(r, BAKE_CHECK_MESH_DEGENERATE)->count, 2);
    static const uint8_t want[13] = {0, 0, 0, 0, 0, 0, 0, 0, BAKE_TRI_DEGENERATE_UV,
                                     BAKE_TRI_DEGENERATE_UV, BAKE_TRI_DEGENERATE_3D,
                                     BAKE_TRI_DEGENERATE_3D, 0};
    for (uint32_t t = 0; t < 13; t++)
        assert_int_equal(r->triangle_flags[t] & (BAKE_TRI_DEGENERATE_UV | BAKE_TRI_DEGENERATE_3D),
                         want[t]);
    /* degenerate triangles have no stretch */
    for (uint32_t t = 8; t < 12; t++)
        assert_true(r->triangle_stretch[t] == 0);
    assert_int_equal(r->overlap_pairs, 0);
    assert_int_equal(r->flipped, 0);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* --- stretch, texel density, gutter ----------------------------------- */

static void test_stretch_known(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 1, 1, 0, 0, 0, 2, 2, 0.25f, 0.25f, 0.5f, 0.5f); /* world 4, UV 0.25 */
    bake_mesh *m = mb_mesh(b, 1);
    bake_validate_desc d = desc0();
    d.texture_size = 1024;
    bake_report *r = validate_or_die(m, &d);
    assert_true(r->triangle_stretch[0] == 16.0f && r->triangle_stretch[1] == 16.0f);
    assert_true(r->stretch.min == 16 && r->stretch.max == 16 && r->stretch.p50 == 16 &&
                r->stretch.p05 == 16 && r->stretch.p95 == 16 && r->stretch.mean == 16);
    assert_true(r->stretch.cv == 0);
    /* 1024 * sqrt(0.25 / 4) = 256 texels per world unit */
    assert_true(fabs(r->texel_density.p50 - 256) < 1e-9);
    assert_true(fabs(r->world_area - 4) < 1e-12 && fabs(r->uv_area - 0.25) < 1e-12);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_STRETCH), BAKE_SEVERITY_INFO);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* 20 separate triangles with stretch 1..20 in a scrambled order: the
 * percentiles interpolate between ranks (position p * (n - 1)). */
static void test_stretch_percentiles(void **state)
{
    (void)state;
    mb *b = mb_new();
    for (int i = 0; i < 20; i++) {
        int k = (7 * i) % 20 + 1; /* 7 is coprime to 20: a permutation of 1..20 */
        float L = 0.1f * sqrtf((float)k);
        float u = 0.125f * (float)(i % 8), v = 0.125f * (float)(i / 8);
        uint32_t a = mb_vertex(b, 3.0f * (float)i, 0, 0, u, v);
        uint32_t c = mb_vertex(b, 3.0f * (float)i + L, 0, 0, u + 0.1f, v);
        uint32_t d = mb_vertex(b, 3.0f * (float)i, L, 0, u, v + 0.1f);
        mb_tri(b, a, c, d);
    }
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    const double tol = 1e-4;
    assert_true(fabs(r->stretch.min - 1) < tol);
    assert_true(fabs(r->stretch.max - 20) < 20 * tol);
    assert_true(fabs(r->stretch.p50 - 10.5) < 10 * tol);
    assert_true(fabs(r->stretch.p05 - 1.95) < tol * 2);
    assert_true(fabs(r->stretch.p95 - 19.05) < 20 * tol);
    assert_true(fabs(r->stretch.mean - 10.5) < 10 * tol);
    assert_true(fabs(r->stretch.cv - sqrt(399.0 / 12.0) / 10.5) < 1e-3);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_STRETCH);
    assert_non_null(f);
    assert_int_equal(f->count, 20);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_gutter_known(void **state)
{
    (void)state;
    mb *b = mb_new();
    /* 8 texels at 1024 = 0.0078125, exact in float */
    mb_grid(b, 2, 2, 0, 0, 0, 1, 1, 0.25f, 0.25f, 0.25f, 0.25f);
    mb_grid(b, 2, 2, 5, 0, 0, 1, 1, 0.5078125f, 0.25f, 0.25f, 0.25f);
    bake_mesh *m = mb_mesh(b, 1);
    bake_validate_desc d = desc0();
    d.texture_size = 1024;
    bake_report *r = validate_or_die(m, &d);
    assert_int_equal(r->island_count, 2);
    assert_true(fabs(r->min_gutter_texels - 8.0) < 1e-6);
    assert_int_equal(r->gutter_islands[0], 0);
    assert_int_equal(r->gutter_islands[1], 1);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_GUTTER), BAKE_SEVERITY_INFO);
    assert_int_equal(problem_count(r), 0);
    bake_report_free(r);

    /* asking for 10 texels: a warning; the border edges closer than that are
     * A's right side (2 edges) and B's left side (2 edges), all 8 apart, plus
     * the corner neighbours: A's top/bottom end edges to B's left edges and
     * B's top/bottom end edges to A's right edges (also 8 apart, end to end),
     * and A's top end edge to B's top end edge (and bottom to bottom) */
    d.min_gutter_texels = 10;
    r = validate_or_die(m, &d);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_GUTTER);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    /* right side of A: 2 edges; left of B: 2 edges -> 4 pairs; A's top-right
     * edge with B's top-left edge and B's left-top edge, etc.: counted by brute
     * force over the 8 + 8 border edges below */
    {
        /* border edges of a 2x2 grid of side 0.25 at (x0, 0.25) */
        double E[2][8][4];
        for (int g = 0; g < 2; g++) {
            double x0 = g ? 0.5078125 : 0.25, y0 = 0.25, s = 0.125;
            int k = 0;
            for (int i = 0; i < 2; i++) {
                double e0[4] = {x0 + i * s, y0, x0 + (i + 1) * s, y0};
                double e1[4] = {x0 + i * s, y0 + 2 * s, x0 + (i + 1) * s, y0 + 2 * s};
                double e2[4] = {x0, y0 + i * s, x0, y0 + (i + 1) * s};
                double e3[4] = {x0 + 2 * s, y0 + i * s, x0 + 2 * s, y0 + (i + 1) * s};
                memcpy(E[g][k++], e0, sizeof e0);
                memcpy(E[g][k++], e1, sizeof e1);
                memcpy(E[g][k++], e2, sizeof e2);
                memcpy(E[g][k++], e3, sizeof e3);
            }
        }
        int close = 0;
        for (int i = 0; i < 8; i++)
            for (int j = 0; j < 8; j++) {
                /* axis-aligned segments: distance between their boxes */
                const double *p = E[0][i], *q = E[1][j];
                double dx = fmax(0, fmax(fmin(q[0], q[2]) - fmax(p[0], p[2]),
                                         fmin(p[0], p[2]) - fmax(q[0], q[2])));
                double dy = fmax(0, fmax(fmin(q[1], q[3]) - fmax(p[1], p[3]),
                                         fmin(p[1], p[3]) - fmax(q[1], q[3])));
                close += sqrt(dx * dx + dy * dy) * 1024 < 10;
            }
        assert_int_equal(f->count, close);
    }
    assert_true(fabs(f->examples[0].value - 8.0) < 1e-6);
    assert_false(r->failed);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* --- data: missing UVs, NaN, indices ----------------------------------- */

static void test_uv_missing(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 3, 3, 0, 0, 0, 1, 1, 0, 0, 1, 1);
    bake_mesh *m = mb_mesh(b, 0);
    bake_report *r = validate_or_die(m, NULL);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_MISSING);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_true(r->failed);
    assert_int_equal(r->island_count, 0);
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_COVERAGE));
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_STRETCH));
    for (uint32_t t = 0; t < r->triangle_count; t++)
        assert_int_equal(r->triangle_island[t], UINT32_MAX);
    assert_true(isnan(r->stretch.p50));
    /* topology still ran: a 3x3 grid has 12 border edges */
    assert_int_equal(r->components, 1);
    assert_int_equal(r->boundary_edges, 12);
    bake_report_free(r);
    bake_mesh_free(m);

    /* a set beyond the mesh's count */
    m = mb_mesh(b, 1);
    bake_validate_desc d = desc0();
    d.uv_set = 1;
    r = validate_or_die(m, &d);
    assert_non_null(bake_report_finding(r, BAKE_CHECK_UV_MISSING));
    assert_int_equal(r->uv_set, 1);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_nonfinite_normal(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 3, 3, 0, 0, 0, 1, 1, 0, 0, 1, 1);
    const uint32_t bad = 5; /* an inner vertex of the 4x4 vertex grid */
    b->nrm[3 * bad + 1] = NAN;
    bake_mesh *m = mb_mesh(b, 1);
    uint32_t users = 0; /* counted independently from the indices */
    for (uint32_t t = 0; t < b->nt; t++)
        users += b->idx[3 * t] == bad || b->idx[3 * t + 1] == bad || b->idx[3 * t + 2] == bad;
    assert_int_equal(users, 6);
    bake_report *r = validate_or_die(m, NULL);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_NONFINITE);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(f->count, 1);
    assert_int_equal(r->nonfinite_values, 1);
    assert_int_equal(r->nonfinite_triangles, users);
    assert_int_equal(f->examples[0].other, bad);
    assert_true(isnan(f->examples[0].value));
    uint32_t flagged = 0;
    for (uint32_t t = 0; t < r->triangle_count; t++)
        flagged += (r->triangle_flags[t] & BAKE_TRI_NONFINITE) != 0;
    assert_int_equal(flagged, users);
    /* a bad normal does not take the triangles out of the geometric checks */
    assert_int_equal(r->island_count, 1);
    assert_int_equal(r->boundary_edges, 12);
    assert_true(fabs(r->coverage - 1) < 1e-9);
    assert_true(r->failed);
    bake_report_free(r);

    /* Inf in a position: those triangles leave the geometry: a hole */
    m->normals[3 * bad + 1] = 0;
    m->positions[3 * bad] = INFINITY;
    r = validate_or_die(m, NULL);
    assert_int_equal(r->nonfinite_values, 1);
    assert_int_equal(r->nonfinite_triangles, users);
    /* the six triangles around (1, 1) go: the hole's rim is that vertex's link,
     * of which (0,0)-(1,0) and (0,0)-(0,1) were outer border edges (now with
     * no triangle at all): 12 - 2 + 4 */
    assert_int_equal(r->boundary_edges, 14);
    for (uint32_t t = 0; t < r->triangle_count; t++)
        if (r->triangle_flags[t] & BAKE_TRI_NONFINITE)
            assert_int_equal(r->triangle_island[t], UINT32_MAX);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* A non-finite UV of the chosen set is "no UV" (the glTF importer writes NaN where a
 * primitive lacks the set): its triangles are uv.missing (an error, counting them),
 * not mesh.nonfinite, and stay out of the UV checks. Other UV sets are not this
 * validation's: NaN there is no finding. */
static void test_nonfinite_uv_is_missing(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 3, 3, 0, 0, 0, 1, 1, 0, 0, 1, 1);
    const uint32_t bad = 5; /* an inner vertex of the 4x4 vertex grid */
    const float u_was = b->uv[2 * bad];
    b->uv[2 * bad] = NAN;
    bake_mesh *m = mb_mesh(b, 1);
    uint32_t users = 0; /* counted from the indices */
    for (uint32_t t = 0; t < b->nt; t++)
        users += b->idx[3 * t] == bad || b->idx[3 * t + 1] == bad || b->idx[3 * t + 2] == bad;
    assert_int_equal(users, 6);
    bake_report *r = validate_or_die(m, NULL);
    assert_null(bake_report_finding(r, BAKE_CHECK_NONFINITE));
    assert_int_equal(r->nonfinite_values, 0);
    assert_int_equal(r->nonfinite_triangles, 0);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_MISSING);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(f->count, users);
    assert_int_equal(r->no_uv_triangles, users);
    assert_non_null(strstr(f->message, "6 triangles have no UVs in set 0"));
    assert_int_equal(f->examples[0].other, bad);
    assert_true(isnan(f->examples[0].value));
    assert_true(r->failed);
    /* out of the UV checks: no island or area for them, the other 12 still checked */
    uint32_t in_island = 0;
    for (uint32_t t = 0; t < r->triangle_count; t++)
        in_island += r->triangle_island[t] != UINT32_MAX;
    assert_int_equal(in_island, b->nt - users);
    assert_int_equal(r->island_count, 1);
    assert_true(fabs(r->uv_area - (double)(b->nt - users) / b->nt) < 1e-6);
    /* topology sees every triangle: a 3x3 grid has 12 border edges */
    assert_int_equal(r->boundary_edges, 12);
    bake_report_free(r);
    bake_mesh_free(m);

    /* NaN in a second UV set only: set 0 validates clean of both findings */
    b->uv[2 * bad] = u_was;
    m = bake_mesh_create("test:two-sets", b->nv, b->nt, BAKE_MESH_NORMALS, 2, 1, 1, 0);
    assert_non_null(m);
    memcpy(m->positions, b->pos, sizeof(float) * 3 * b->nv);
    memcpy(m->normals, b->nrm, sizeof(float) * 3 * b->nv);
    memcpy(m->uv[0], b->uv, sizeof(float) * 2 * b->nv);
    memcpy(m->uv[1], b->uv, sizeof(float) * 2 * b->nv);
    memcpy(m->indices, b->idx, sizeof(uint32_t) * 3 * b->nt);
    m->primitives[0].triangle_count = b->nt;
    m->uv[1][2 * bad + 1] = NAN;
    r = validate_or_die(m, NULL);
    assert_null(bake_report_finding(r, BAKE_CHECK_NONFINITE));
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_MISSING));
    assert_false(r->failed);
    bake_report_free(r);
    /* ... and validating set 1 finds them */
    bake_validate_desc d = desc0();
    d.uv_set = 1;
    r = validate_or_die(m, &d);
    f = bake_report_finding(r, BAKE_CHECK_UV_MISSING);
    assert_non_null(f);
    assert_int_equal(f->count, users);
    assert_non_null(strstr(f->message, "in set 1 (their primitive has no TEXCOORD_1"));
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_index_range(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_grid(b, 3, 3, 0, 0, 0, 1, 1, 0, 0, 1, 1);
    const uint32_t t_bad = 8; /* the middle quad's first triangle */
    b->idx[3 * t_bad + 1] = b->nv + 5;
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_INDEX_RANGE);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(f->count, 1);
    assert_int_equal(f->examples[0].triangle, t_bad);
    assert_int_equal(f->examples[0].other, b->nv + 5);
    assert_int_equal(r->bad_index_triangles, 1);
    assert_int_equal(r->triangle_flags[t_bad], BAKE_TRI_BAD_INDEX);
    assert_int_equal(r->triangle_island[t_bad], UINT32_MAX);
    assert_true(r->triangle_stretch[t_bad] == 0);
    /* excluded from the rest: the hole has 3 more border edges */
    assert_int_equal(r->boundary_edges, 12 + 3);
    if (!(fabs(r->coverage - (1 - 1.0 / 18)) < 1e-7))
        fail_msg("coverage %.12g", r->coverage);
    assert_true(r->failed);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* --- severity override, ignore, examples cap, progress ------------------ */

static void test_override_ignore(void **state)
{
    (void)state;
    mb *b = flipped_mesh();
    bake_mesh *m = mb_mesh(b, 1);
    bake_validate_desc d = desc0();
    d.severity_override_mask = 1u << BAKE_CHECK_UV_FLIPPED;
    d.severity_override[BAKE_CHECK_UV_FLIPPED] = BAKE_SEVERITY_ERROR;
    bake_report *r = validate_or_die(m, &d);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_FLIPPED), BAKE_SEVERITY_ERROR);
    assert_true(r->failed);
    bake_report_free(r);

    /* mask bit set but BAKE_SEVERITY_COUNT_: the default stays */
    d.severity_override[BAKE_CHECK_UV_FLIPPED] = BAKE_SEVERITY_COUNT_;
    r = validate_or_die(m, &d);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_FLIPPED), BAKE_SEVERITY_WARNING);
    assert_false(r->failed);
    bake_report_free(r);

    /* an override without its mask bit does nothing */
    d.severity_override_mask = 0;
    d.severity_override[BAKE_CHECK_UV_FLIPPED] = BAKE_SEVERITY_ERROR;
    r = validate_or_die(m, &d);
    assert_int_equal(finding_severity(r, BAKE_CHECK_UV_FLIPPED), BAKE_SEVERITY_WARNING);
    bake_report_free(r);

    /* ignored: the check runs (numbers stay), the finding goes */
    d = desc0();
    d.ignore_mask = 1u << BAKE_CHECK_UV_FLIPPED;
    r = validate_or_die(m, &d);
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_FLIPPED));
    assert_int_equal(r->flipped, 4);
    assert_int_equal(r->triangle_flags[32] & BAKE_TRI_FLIPPED, BAKE_TRI_FLIPPED);
    bake_report_free(r);

    /* demoting an error to info clears failed; ignoring it too */
    b->idx[0] = b->nv + 1;
    bake_mesh_free(m);
    m = mb_mesh(b, 1);
    d = desc0();
    r = validate_or_die(m, &d);
    assert_true(r->failed);
    bake_report_free(r);
    d.severity_override_mask = 1u << BAKE_CHECK_INDEX_RANGE;
    d.severity_override[BAKE_CHECK_INDEX_RANGE] = BAKE_SEVERITY_INFO;
    r = validate_or_die(m, &d);
    assert_false(r->failed);
    assert_int_equal(finding_severity(r, BAKE_CHECK_INDEX_RANGE), BAKE_SEVERITY_INFO);
    bake_report_free(r);
    d = desc0();
    d.ignore_mask = 1u << BAKE_CHECK_INDEX_RANGE;
    r = validate_or_die(m, &d);
    assert_false(r->failed);
    assert_int_equal(r->bad_index_triangles, 1);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_examples_capped(void **state)
{
    (void)state;
    mb *b = flipped_mesh();
    bake_mesh *m = mb_mesh(b, 1);
    bake_validate_desc d = desc0();
    d.max_examples = 3;
    bake_report *r = validate_or_die(m, &d);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_FLIPPED);
    assert_int_equal(f->count, 4);
    assert_int_equal(f->example_count, 3);
    for (uint32_t i = 0; i < 3; i++) {
        assert_int_equal(f->examples[i].triangle, 32 + i); /* first ones, in order */
        assert_true(f->examples[i].value < 0);
        assert_int_equal(f->examples[i].other, -1);
    }
    for (uint32_t i = 0; i < r->finding_count; i++)
        assert_true(r->findings[i].example_count <= 3);
    /* findings come in check order */
    for (uint32_t i = 1; i < r->finding_count; i++)
        assert_true(r->findings[i - 1].check < r->findings[i].check);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

typedef struct progress_log {
    int calls;
    double last;
    int monotone;
} progress_log;

static void on_progress(void *user, const char *stage, double fraction)
{
    progress_log *p = user;
    assert_non_null(stage);
    if (fraction < p->last || fraction < 0 || fraction > 1)
        p->monotone = 0;
    p->last = fraction;
    p->calls++;
}

static void test_progress_and_determinism(void **state)
{
    (void)state;
    bake_primitive_desc pd = {BAKE_PRIM_TORUS, 64, 32, 1.0f, 0};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    progress_log log = {0, 0, 1};
    bake_validate_desc d = desc0();
    d.progress = on_progress;
    d.progress_user = &log;
    bake_report *r1 = validate_or_die(m, &d);
    assert_true(log.calls >= 5);
    assert_true(log.monotone);
    assert_true(log.last == 1.0);
    bake_report *r2 = validate_or_die(m, NULL);
    assert_memory_equal(r1->triangle_flags, r2->triangle_flags, r1->triangle_count);
    assert_memory_equal(r1->triangle_stretch, r2->triangle_stretch, 4 * r1->triangle_count);
    assert_memory_equal(r1->triangle_island, r2->triangle_island, 4 * r1->triangle_count);
    assert_true(r1->coverage == r2->coverage && r1->stretch.p50 == r2->stretch.p50);
    assert_int_equal(r1->finding_count, r2->finding_count);
    for (int c = 0; c < BAKE_CHECK_COUNT_; c++)
        assert_true(r1->seconds[c] >= 0);
    bake_report_free(r1);
    bake_report_free(r2);
    bake_mesh_free(m);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    bake_report *r = (bake_report *)1;
    bake_error err = {0};
    assert_int_equal(bake_validate(NULL, NULL, &r, &err), BAKE_ERR_ARGUMENT);
    assert_null(r);
    assert_int_equal(err.code, BAKE_ERR_ARGUMENT);
    /* an empty mesh is valid input: nothing to say but zeros */
    bake_mesh *m = bake_mesh_create("empty", 0, 0, 0, 1, 0, 0, 0);
    r = validate_or_die(m, NULL);
    assert_int_equal(problem_count(r), 0);
    assert_int_equal(r->components, 0);
    assert_false(r->failed);
    bake_report_free(r);
    bake_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_clean),
        cmocka_unit_test(test_torus_clean),
        cmocka_unit_test(test_outside_fixable),
        cmocka_unit_test(test_outside_unfixable),
        cmocka_unit_test(test_overlap_known_area),
        cmocka_unit_test(test_overlap_touching),
        cmocka_unit_test(test_coverage_deep_stacks), cmocka_unit_test(test_no_hair_area),
        cmocka_unit_test(test_overlap_matches_brute_force),
        cmocka_unit_test(test_flipped),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_stretch_known),
        cmocka_unit_test(test_stretch_percentiles),
        cmocka_unit_test(test_gutter_known),
        cmocka_unit_test(test_uv_missing),
        cmocka_unit_test(test_nonfinite_normal),
        cmocka_unit_test(test_nonfinite_uv_is_missing),
        cmocka_unit_test(test_index_range),
        cmocka_unit_test(test_override_ignore),
        cmocka_unit_test(test_examples_capped),
        cmocka_unit_test(test_progress_and_determinism),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
