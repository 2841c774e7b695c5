/* test_validate_bounds.c — the validation's work stays bounded whatever the
 * UVs: stacked islands (tiled and voxel exports map every face to one UV
 * square), slivers side by side and nested islands. Each mesh is generated
 * here; the expected numbers come from the construction. The bound itself is
 * docs/validate-report.md's: at most 64 per border edge + 2^21 pairs of border
 * edges of different islands are looked at, so a count of close pairs above
 * that can only come from a search that did not stop. */
#include "meshgen.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

static uint64_t pair_budget(uint64_t border_edges) { return 64 * border_edges + (1ull << 21); }

/* uv.gutter of a mesh whose islands touch each other (stacked or side by
 * side): the smallest gutter is exactly 0; the search stops early and says so;
 * its count of close pairs is a lower bound within the budget. */
static void expect_touching(const bake_report *r, uint32_t islands, uint64_t border_edges);

/* Validates b's mesh (then frees it and b) and expects what expect_touching says. */
static void validate_touching(mb *b, uint32_t islands, uint64_t border_edges)
{
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    expect_touching(r, islands, border_edges);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void expect_touching(const bake_report *r, uint32_t islands, uint64_t border_edges)
{
    assert_int_equal(r->island_count, islands);
    assert_true(r->min_gutter_texels == 0);
    assert_true(r->gutter_islands[0] >= 0 && r->gutter_islands[0] < r->gutter_islands[1] &&
                r->gutter_islands[1] < (int64_t)islands);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_GUTTER);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    if (!strstr(f->message, "stopped after"))
        fail_msg("the gutter search did not stop early: %s", f->message);
    assert_true(f->count >= 1);
    assert_true(f->count <= pair_budget(border_edges));
    assert_true(f->example_count >= 1 && f->examples[0].value == 0);
}

/* 1,000 disconnected triangles sharing one UV triangle: every pair of the
 * 3,000 border edges of different islands touches (4.5 million pairs, each
 * measured in up to ~7,000 shared grid cells before the bound). */
static void test_stacked_triangles(void **state)
{
    (void)state;
    const uint32_t n = 1000;
    mb *b = mb_new();
    for (uint32_t i = 0; i < n; i++) {
        float x = 3.0f * (float)i;
        uint32_t v0 = mb_vertex(b, x, 0, 0, 0.1f, 0.1f);
        uint32_t v1 = mb_vertex(b, x + 1, 0, 0, 0.9f, 0.1f);
        uint32_t v2 = mb_vertex(b, x, 1, 0, 0.1f, 0.9f);
        mb_tri(b, v0, v1, v2);
    }
    validate_touching(b, n, 3 * n);
}

/* 1,000 quads each mapped to all of [0,1]^2: 4,000 border edges on the four
 * sides of the square, 1,000 on top of each other. */
static void test_stacked_quads(void **state)
{
    (void)state;
    const uint32_t n = 1000;
    mb *b = mb_new();
    for (uint32_t i = 0; i < n; i++)
        mb_grid(b, 1, 1, 3.0f * (float)i, 0, 0, 1, 1, 0, 0, 1, 1);
    validate_touching(b, n, 4 * n);
}

/* 5,000 full-height slivers side by side across [0,1]: sliver i spans
 * u in [i/n, (i+1)/n], so neighbours share a side (gutter 0); each cell of
 * the search grid holds dozens of slivers' long edges. */
static void test_side_by_side_slivers(void **state)
{
    (void)state;
    const uint32_t n = 5000;
    mb *b = mb_new();
    for (uint32_t i = 0; i < n; i++) {
        float x = 3.0f * (float)i, u0 = (float)i / (float)n, u1 = (float)(i + 1) / (float)n;
        uint32_t v0 = mb_vertex(b, x, 0, 0, u0, 0);
        uint32_t v1 = mb_vertex(b, x + 1, 0, 0, u1, 0);
        uint32_t v2 = mb_vertex(b, x, 1, 0, u0, 1);
        mb_tri(b, v0, v1, v2);
    }
    validate_touching(b, n, 3 * n);
}

/* 1,500 nested squares about (0.5, 0.5), half sides 0.45 - k * 1e-5: no two
 * borders touch, the smallest gap is between neighbours (about 0.02 texels at
 * 2048), and hundreds of borders share each cell of the search. A search
 * that stops early reports the smallest gap it measured: never below the true
 * one, which the construction gives exactly. */
static void test_nested_squares(void **state)
{
    (void)state;
    const uint32_t n = 1500;
    mb *b = mb_new();
    double true_min = INFINITY;
    float prev = 0;
    for (uint32_t k = 0; k < n; k++) {
        float h = (float)(0.45 - 1e-5 * (double)k);
        float lo = 0.5f - h, hi = 0.5f + h;
        mb_grid(b, 1, 1, 3.0f * (float)k, 0, 0, 1, 1, lo, lo, hi - lo, hi - lo);
        if (k > 0) {
            /* the borders are at lo and hi: the gaps on both sides, in floats as stored */
            float plo = 0.5f - prev, phi = 0.5f + prev;
            true_min = fmin(true_min, fmin((double)lo - plo, (double)phi - hi));
        }
        prev = h;
    }
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->island_count, n);
    assert_true(true_min > 0);
    assert_true(r->min_gutter_texels >= true_min * 2048 * (1 - 1e-6));
    assert_true(r->min_gutter_texels < 4);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_GUTTER);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    if (!strstr(f->message, "stopped after") || !strstr(f->message, "at most"))
        fail_msg("the gutter search did not stop early: %s", f->message);
    assert_true(f->count <= pair_budget(4 * (uint64_t)n));
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* uv.overlap on stacked UVs, the answer by construction: a copies of the UV
 * triangle T = (1/4,1/4) (3/4,1/4) (1/4,3/4) and c copies of the square's other
 * half U = (3/4,1/4) (3/4,3/4) (1/4,3/4), each copy its own island, their
 * corners in all six orders (both windings) in turn. Every two copies of one
 * triangle overlap over the whole triangle (1/8); T and U only touch along the
 * diagonal. So a(a-1)/2 + c(c-1)/2 pairs, every triangle in one, an area of 1/8
 * per pair, and the union is the square [1/4,3/4]^2. (Enough copies that the
 * cells are crowded: the check then answers pairs of identical triangles from
 * its memo.) */
static void test_stacked_overlap_count(void **state)
{
    (void)state;
    const uint32_t a = 300, c = 201;
    static const float tri[2][3][2] = {{{0.25f, 0.25f}, {0.75f, 0.25f}, {0.25f, 0.75f}},
                                       {{0.75f, 0.25f}, {0.75f, 0.75f}, {0.25f, 0.75f}}};
    static const int order[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    mb *b = mb_new();
    for (uint32_t i = 0; i < a + c; i++) {
        const float(*t)[2] = tri[i < a ? 0 : 1];
        const int *o = order[i % 6];
        float x = 3.0f * (float)i;
        uint32_t v[3];
        for (int k = 0; k < 3; k++)
            v[k] = mb_vertex(b, x + (float)(k == 1), (float)(k == 2), 0, t[o[k]][0], t[o[k]][1]);
        mb_tri(b, v[0], v[1], v[2]);
    }
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    uint64_t pairs = (uint64_t)a * (a - 1) / 2 + (uint64_t)c * (c - 1) / 2;
    assert_int_equal(r->overlap_pairs, pairs);
    assert_int_equal(r->overlap_triangles, a + c);
    assert_true(fabs(r->overlap_area - 0.125 * (double)pairs) < 1e-9 * (double)pairs);
    assert_true(fabs(r->coverage - 0.25) < 1e-9);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_OVERLAP);
    assert_non_null(f);
    assert_int_equal(f->count, pairs);
    assert_true(f->example_count >= 1 && fabs(f->examples[0].value - 0.125) < 1e-12);
    if (strstr(f->message, "lower bound"))
        fail_msg("the pair search stopped early: %s", f->message);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stacked_triangles),
        cmocka_unit_test(test_stacked_quads),
        cmocka_unit_test(test_side_by_side_slivers),
        cmocka_unit_test(test_nested_squares),
        cmocka_unit_test(test_stacked_overlap_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
