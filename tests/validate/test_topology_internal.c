/* test_topology_internal.c — the weld and edge layer (libbake/src/core/topology.h)
 * that validation and the later bake stages (fins) share. */
#include "topology.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

static void test_weld_exact(void **state)
{
    (void)state;
    /* -0 and +0 weld; NaNs with the same bits weld; 1 and nextafter(1) do not */
    const float p[] = {0, 0, 0, -0.0f, 0, -0.0f, 1, 2, 3, 1, 2, 3, nextafterf(1, 2), 2, 3, NAN, 0, 0, NAN, 0, 0};
    bake__weld w;
    assert_int_equal(bake__weld_positions(p, 7, 0, &w), BAKE_OK);
    assert_int_equal(w.welded_count, 4);
    const uint32_t want[7] = {0, 0, 1, 1, 2, 3, 3};
    assert_memory_equal(w.remap, want, sizeof want);
    assert_int_equal(w.first[0], 0);
    assert_int_equal(w.first[1], 2);
    assert_int_equal(w.first[3], 5);
    bake__weld_free(&w);

    /* position + UV: same position, other UV stays apart */
    const float uv[] = {0, 0, 0, 0, 0.5f, 0, 0.5f, 0.25f, 0, 0, 0, 0, 0, 0};
    assert_int_equal(bake__weld_exact(7, p, 3, uv, 2, &w), BAKE_OK);
    assert_int_equal(w.welded_count, 5);
    assert_int_equal(w.remap[1], 0);
    assert_true(w.remap[3] != w.remap[2]);
    bake__weld_free(&w);
}

static void test_weld_epsilon(void **state)
{
    (void)state;
    /* a chain 0, 0.6, 1.2 with epsilon 1: 0.6 joins 0; 1.2 is 1.2 from 0's
     * first vertex, so it starts its own (the weld is not transitive) */
    const float p[] = {0, 0, 0, 0.6f, 0, 0, 1.2f, 0, 0, -0.9f, 0.3f, 0, INFINITY, 0, 0, 5, 5, 5};
    bake__weld w;
    assert_int_equal(bake__weld_positions(p, 6, 1.0, &w), BAKE_OK);
    const uint32_t want[6] = {0, 0, 1, 0, 2, 3};
    assert_memory_equal(w.remap, want, sizeof want);
    assert_int_equal(w.welded_count, 4);
    bake__weld_free(&w);
}

/* A quad (0 1 2)(0 2 3) plus a triangle hanging on edge 1-2 from behind. */
static void test_edges_and_fans(void **state)
{
    (void)state;
    const float p[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0.5f, 1};
    const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 2, 1, 4};
    bake__weld w;
    bake__edges e;
    assert_int_equal(bake__weld_positions(p, 5, 0, &w), BAKE_OK);
    assert_int_equal(bake__edges_build(idx, 3, &w, NULL, &e), BAKE_OK);
    assert_int_equal(e.edge_count, 7);
    /* sorted by (lo, hi): 01 02 03 12 14 23 24 */
    const uint32_t verts[14] = {0, 1, 0, 2, 0, 3, 1, 2, 1, 4, 2, 3, 2, 4};
    assert_memory_equal(e.verts, verts, sizeof verts);
    const uint32_t faces[7] = {1, 2, 1, 2, 1, 1, 1};
    for (uint32_t k = 0; k < 7; k++)
        assert_int_equal(bake__edge_faces(&e, k), faces[k]);
    /* edge 1-2 (index 3): half-edges 1 (tri 0, corner 1 -> 2) and 6 (tri 2, 2 -> 1), in order */
    assert_int_equal(e.he[e.first[3]], 1);
    assert_int_equal(e.he[e.first[3] + 1], 6);
    for (uint32_t h = 0; h < 9; h++) {
        uint32_t k = e.he_edge[h];
        uint32_t a = w.remap[idx[h]], b = w.remap[idx[h / 3 * 3 + (h % 3 + 1) % 3]];
        assert_int_equal(e.verts[2 * k], a < b ? a : b);
        assert_int_equal(e.verts[2 * k + 1], a < b ? b : a);
    }
    uint32_t fans[5];
    assert_int_equal(bake__vertex_fans(idx, &w, &e, fans), BAKE_OK);
    const uint32_t want_fans[5] = {1, 1, 1, 1, 1};
    assert_memory_equal(fans, want_fans, sizeof fans);
    uint32_t comp[3], n = 0;
    assert_int_equal(bake__components(idx, 3, &w, NULL, comp, &n), BAKE_OK);
    assert_int_equal(n, 1);
    bake__edges_free(&e);

    /* skipping the middle triangle splits nothing (0 1 2 and 2 1 4 share an
     * edge) but removes its edges */
    const uint8_t skip[3] = {0, 1, 0};
    assert_int_equal(bake__edges_build(idx, 3, &w, skip, &e), BAKE_OK);
    assert_int_equal(e.edge_count, 5);
    assert_int_equal(e.he_edge[3], BAKE_NO_EDGE);
    assert_int_equal(bake__components(idx, 3, &w, skip, comp, &n), BAKE_OK);
    assert_int_equal(n, 1);
    assert_int_equal(comp[1], UINT32_MAX);
    bake__edges_free(&e);
    bake__weld_free(&w);
}

/* A big fan (one vertex in 200 triangles) exercises the long-bucket sort; a
 * collapsed triangle has no edges. */
static void test_big_fan(void **state)
{
    (void)state;
    enum { N = 200 };
    float p[3 * (N + 2)];
    uint32_t idx[3 * (N + 1)];
    p[0] = p[1] = p[2] = 0;
    for (int i = 0; i <= N; i++) {
        double a = 2 * 3.14159265358979 * i / N;
        p[3 * (i + 1)] = (float)cos(a);
        p[3 * (i + 1) + 1] = (float)sin(a);
        p[3 * (i + 1) + 2] = 0;
    }
    for (int i = 0; i < N; i++) {
        idx[3 * i] = 0;
        idx[3 * i + 1] = (uint32_t)(i + 1);
        idx[3 * i + 2] = (uint32_t)(i == N - 1 ? 1 : i + 2); /* closed fan */
    }
    idx[3 * N] = 1; /* collapsed: 1, 1, 2 */
    idx[3 * N + 1] = 1;
    idx[3 * N + 2] = 2;
    bake__weld w;
    bake__edges e;
    assert_int_equal(bake__weld_positions(p, N + 2, 0, &w), BAKE_OK);
    /* vertex N+1 (angle 2 pi) is its own position in float, not welded to 1 */
    assert_int_equal(bake__edges_build(idx, N + 1, &w, NULL, &e), BAKE_OK);
    assert_int_equal(e.edge_count, 2 * N);
    for (uint32_t k = 0; k < e.edge_count; k++) {
        assert_int_equal(bake__edge_faces(&e, k), e.verts[2 * k] == w.remap[0] ? 2 : 1);
        if (k)
            assert_true(e.verts[2 * k - 2] < e.verts[2 * k] ||
                        (e.verts[2 * k - 2] == e.verts[2 * k] && e.verts[2 * k - 1] < e.verts[2 * k + 1]));
    }
    assert_int_equal(e.he_edge[3 * N], BAKE_NO_EDGE);
    uint32_t fans[N + 2];
    assert_int_equal(bake__vertex_fans(idx, &w, &e, fans), BAKE_OK);
    assert_int_equal(fans[w.remap[0]], 1);
    bake__edges_free(&e);
    bake__weld_free(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_weld_exact),
        cmocka_unit_test(test_weld_epsilon),
        cmocka_unit_test(test_edges_and_fans),
        cmocka_unit_test(test_big_fan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
