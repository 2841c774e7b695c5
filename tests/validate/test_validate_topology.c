/* test_validate_topology.c — the topology checks on the position-welded mesh. */
#include "meshgen.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

static void test_cube_closed(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_cube(b, 0, 0, 0, 1, -1, 1.0f / 128, 0);
    bake_mesh *m = mb_mesh(b, 1);
    bake_validate_desc d;
    memset(&d, 0, sizeof d);
    d.texture_size = 1024;
    bake_report *r = validate_or_die(m, &d);
    /* 24 split vertices weld to the 8 corners; 12 triangles, 18 edges */
    assert_int_equal(r->vertex_count, 24);
    assert_int_equal(r->welded_vertices, 8);
    assert_int_equal(r->edges, 18);
    assert_int_equal(r->boundary_edges, 0);
    assert_int_equal(r->nonmanifold_edges, 0);
    assert_int_equal(r->nonmanifold_vertices, 0);
    assert_int_equal(r->components, 1);
    assert_null(bake_report_finding(r, BAKE_CHECK_TOPO_BOUNDARY));
    /* each face is its own UV island; neighbouring atlas cells are 2 margins apart */
    assert_int_equal(r->island_count, 6);
    assert_true(fabs(r->min_gutter_texels - 1024.0 * 2 / 128) < 1e-3);
    assert_int_equal(r->overlap_pairs, 0);
    assert_int_equal(r->flipped, 0);
    assert_int_equal(problem_count(r), 0);
    assert_false(r->failed);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_cube_hole(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_cube(b, 0, 0, 0, 1, 4, 1.0f / 64, 0);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->boundary_edges, 4);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_TOPO_BOUNDARY);
    assert_non_null(f);
    assert_int_equal(f->count, 4);
    assert_int_equal(f->severity, BAKE_SEVERITY_INFO);
    assert_int_equal(f->example_count, 4);
    for (uint32_t i = 0; i < 4; i++) {
        assert_true(f->examples[i].triangle >= 0 && f->examples[i].triangle < 10);
        assert_true(f->examples[i].value == 1);
    }
    assert_int_equal(r->nonmanifold_edges, 0);
    assert_int_equal(r->nonmanifold_vertices, 0);
    assert_int_equal(r->components, 1);
    assert_int_equal(r->edges, 18 - 1); /* the missing face's diagonal */
    assert_int_equal(r->island_count, 5);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

static void test_two_cubes(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_cube(b, 0, 0, 0, 1, -1, 1.0f / 64, 0);
    uint32_t second = b->nt;
    mb_cube(b, 5, 0, 0, 1, -1, 1.0f / 64, 0);
    /* second cube's UVs in the other half so that they do not overlap */
    for (uint32_t v = 24; v < b->nv; v++)
        b->uv[2 * v + 1] = 0.5f * b->uv[2 * v + 1] + 0.5f;
    for (uint32_t v = 0; v < 24; v++)
        b->uv[2 * v + 1] = 0.5f * b->uv[2 * v + 1];
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->components, 2);
    assert_int_equal(r->welded_vertices, 16);
    assert_int_equal(r->boundary_edges, 0);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_TOPO_COMPONENTS);
    assert_non_null(f);
    assert_int_equal(f->count, 2);
    assert_int_equal(f->example_count, 2);
    assert_int_equal(f->examples[0].triangle, 0);
    assert_int_equal(f->examples[1].triangle, second);
    assert_true(f->examples[0].value == 12 && f->examples[1].value == 12);
    assert_int_equal(r->island_count, 12);
    assert_int_equal(r->overlap_pairs, 0);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* Three triangles on one edge (a "book"): one non-manifold edge; its end
 * vertices are not counted again as non-manifold vertices. */
static void test_nonmanifold_edge(void **state)
{
    (void)state;
    mb *b = mb_new();
    static const float wing[3][3] = {{0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    for (int k = 0; k < 3; k++) {
        float u0 = 0.3f * (float)k;
        uint32_t a = mb_vertex(b, 0, 0, 0, u0, 0);
        uint32_t c = mb_vertex(b, 1, 0, 0, u0 + 0.25f, 0);
        uint32_t w = mb_vertex(b, wing[k][0], wing[k][1], wing[k][2], u0, 0.25f);
        mb_tri(b, a, c, w);
    }
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->nonmanifold_edges, 1);
    assert_int_equal(r->nonmanifold_vertices, 0);
    assert_int_equal(r->boundary_edges, 6);
    assert_int_equal(r->edges, 7);
    assert_int_equal(r->components, 1);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_TOPO_NONMANIFOLD_EDGE);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    assert_int_equal(f->count, 1);
    assert_true(f->examples[0].value == 3);
    assert_int_equal(f->examples[0].triangle, 0);
    assert_int_equal(r->island_count, 3); /* UV-separate triangles */
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* Two fans of two triangles each meeting in one vertex: a bowtie. */
static void test_bowtie_vertex(void **state)
{
    (void)state;
    mb *b = mb_new();
    uint32_t o = mb_vertex(b, 0, 0, 0, 0.5f, 0.5f);
    uint32_t p1 = mb_vertex(b, 1, 0, 0, 0.9f, 0.5f), p2 = mb_vertex(b, 1, 1, 0, 0.9f, 0.9f),
             p3 = mb_vertex(b, 0, 1, 0, 0.5f, 0.9f);
    uint32_t q1 = mb_vertex(b, -1, 0, 0, 0.1f, 0.5f), q2 = mb_vertex(b, -1, -1, 0, 0.1f, 0.1f),
             q3 = mb_vertex(b, 0, -1, 0, 0.5f, 0.1f);
    mb_tri(b, o, p1, p2);
    mb_tri(b, o, p2, p3);
    mb_tri(b, o, q1, q2);
    mb_tri(b, o, q2, q3);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    assert_int_equal(r->nonmanifold_vertices, 1);
    assert_int_equal(r->nonmanifold_edges, 0);
    assert_int_equal(r->boundary_edges, 8);
    assert_int_equal(r->components, 1);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_WARNING);
    assert_int_equal(f->count, 1);
    assert_int_equal(f->example_count, 1);
    assert_int_equal(f->examples[0].other, o);
    assert_true(f->examples[0].value == 2); /* two fans */
    /* one UV island: the fans share the UV vertex o */
    assert_int_equal(r->island_count, 1);
    bake_report_free(r);

    /* the same split across a UV seam (o duplicated with the same position
     * but another UV) is still one welded vertex with two fans */
    b->idx[3 * 2] = mb_vertex(b, 0, 0, 0, 0.45f, 0.45f);
    b->idx[3 * 3] = b->idx[3 * 2];
    bake_mesh_free(m);
    m = mb_mesh(b, 1);
    r = validate_or_die(m, NULL);
    assert_int_equal(r->nonmanifold_vertices, 1);
    assert_int_equal(r->island_count, 2);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* Positions that differ by 1e-6 between faces: an exact weld sees six
 * separate faces, an epsilon weld one closed cube. */
static void test_weld_epsilon(void **state)
{
    (void)state;
    mb *b = mb_new();
    mb_cube(b, 0, 0, 0, 1, -1, 1.0f / 64, 1e-6f);
    bake_mesh *m = mb_mesh(b, 1);
    bake_report *r = validate_or_die(m, NULL);
    /* face 0 has no jitter; faces 1..5 each their own: every face apart
     * (face 0's corners differ from all the others' in x) */
    assert_int_equal(r->components, 6);
    assert_int_equal(r->boundary_edges, 24);
    assert_int_equal(r->welded_vertices, 24);
    bake_report_free(r);
    bake_validate_desc d;
    memset(&d, 0, sizeof d);
    d.weld_epsilon = 1e-4;
    r = validate_or_die(m, &d);
    assert_int_equal(r->components, 1);
    assert_int_equal(r->boundary_edges, 0);
    assert_int_equal(r->welded_vertices, 8);
    assert_int_equal(r->edges, 18);
    bake_report_free(r);
    bake_mesh_free(m);
    free(b);
}

/* A closed grid-sphere-like surface from the primitives at several sizes:
 * Euler characteristic from the report (V - E + F) is 2 for the sphere and 0
 * for the torus. */
static void test_euler(void **state)
{
    (void)state;
    for (int kind = 0; kind < BAKE_PRIM_KIND_COUNT_; kind++)
        for (uint32_t s = 3; s <= 40; s += 37) {
            bake_primitive_desc pd = {(bake_primitive_kind)kind, s, 0, 1.0f, 0};
            if (s == 3) /* the smallest of each */
                pd.rings = kind == BAKE_PRIM_SPHERE ? 2 : 3;
            bake_mesh *m = NULL;
            assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
            bake_report *r = validate_or_die(m, NULL);
            int64_t chi = (int64_t)r->welded_vertices - (int64_t)r->edges + r->triangle_count;
            assert_int_equal(chi, kind == BAKE_PRIM_SPHERE ? 2 : 0);
            assert_int_equal(r->boundary_edges, 0);
            assert_int_equal(r->nonmanifold_vertices, 0);
            assert_int_equal(r->nonmanifold_edges, 0);
            bake_report_free(r);
            bake_mesh_free(m);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cube_closed),     cmocka_unit_test(test_cube_hole),
        cmocka_unit_test(test_two_cubes),       cmocka_unit_test(test_nonmanifold_edge),
        cmocka_unit_test(test_bowtie_vertex),   cmocka_unit_test(test_weld_epsilon),
        cmocka_unit_test(test_euler),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
