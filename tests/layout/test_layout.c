/* test_layout.c — the fur UV layout (libbake/src/layout/): charts, packing and
 * the vertex split, on meshes made here and on the shared data's Duck (glTF and
 * Draco), CesiumMilkTruck and bunny.obj (no UVs).
 *
 * Every layout is checked twice, by independent means: by the validator on the
 * mesh after bake__layout_apply (its overlap test is exact; outside, gutter,
 * flipped, texel density), and here by brute force: every pair of triangles of
 * different charts whose boxes come within the gutter is measured (segment to
 * segment, or 0 when one holds a corner of the other), every triangle is at
 * least the gutter from the border, and the UV area is summed again for the
 * efficiency. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "layout_check.h"
#include "testdata.h"

/* --- meshes ------------------------------------------------------------- */

/* A cube of 8 shared vertices, 12 outward triangles, no UVs. */
static bake_mesh *cube_mesh(void)
{
    bake_mesh *m = new_mesh(8, 12, 0);
    for (uint32_t v = 0; v < 8; v++) {
        m->positions[3 * v] = (v & 1) ? 1.0f : -1.0f;
        m->positions[3 * v + 1] = (v & 2) ? 1.0f : -1.0f;
        m->positions[3 * v + 2] = (v & 4) ? 1.0f : -1.0f;
    }
    const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; f++) {
        uint32_t *I = &m->indices[6 * f];
        I[0] = q[f][0], I[1] = q[f][1], I[2] = q[f][2];
        I[3] = q[f][0], I[4] = q[f][2], I[5] = q[f][3];
    }
    return m;
}

/* --- synthetic ------------------------------------------------------------ */

static void test_mirror_two_charts(void **state)
{
    (void)state;
    bake_mesh *m = grid_mesh(8, 4, 1);
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 1, &L);
    /* the two halves share one UV square wound oppositely: two charts, from the UVs */
    assert_int_equal(L.chart_count, 2);
    assert_int_equal(L.charts_from_uv, 2);
    assert_int_equal(L.charts_grown, 0);
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *p = &m->positions[3 * m->indices[3 * t]], *q = &m->positions[3 * m->indices[3 * t + 1]],
                    *s = &m->positions[3 * m->indices[3 * t + 2]];
        int left = p[0] + q[0] + s[0] < 0;
        assert_int_equal(L.triangle_chart[t], L.triangle_chart[left ? 0 : m->triangle_count - 1]);
    }
    assert_true(L.triangle_chart[0] != L.triangle_chart[m->triangle_count - 1]);
    check_layout(m, &L, "mirrored grid");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* a strip whose UVs wind 1.5 times round a thin annulus, conformally (no
     * squashing, 2% density spread), the same winding throughout: the second lap
     * overlaps the first, so two charts, cut where the first lap closes */
    m = grid_mesh(60, 1, 2);
    const float k = 3 * 3.14159265f / 2; /* angle k x over x in [-1, 1]: 540 degrees */
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float x = m->positions[3 * v], y = m->positions[3 * v + 1] * 0.01f;
        m->positions[3 * v + 1] = y;
        m->uv[0][2 * v] = 0.5f + 0.3f * expf(k * y) * cosf(k * x);
        m->uv[0][2 * v + 1] = 0.5f + 0.3f * expf(k * y) * sinf(k * x);
    }
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 2);
    assert_int_equal(L.charts_from_uv, 2);
    /* the first lap (two thirds of the strip, from x = -1) is chart 0 */
    uint32_t lap1 = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++)
        lap1 += L.triangle_chart[t] == L.triangle_chart[0];
    printf("wound strip: %u of %u triangles in the first lap's chart\n", lap1, m->triangle_count);
    assert_true(lap1 >= 78 && lap1 <= 82); /* 120 * 2/3, give or take the triangles at the cut */
    check_layout(m, &L, "wound strip");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* the same grid with one plain UV map stays one chart */
    m = grid_mesh(8, 4, 2);
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 1);
    assert_int_equal(L.charts_from_uv, 1);
    check_layout(m, &L, "plain grid");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_apply_split(void **state)
{
    (void)state;
    /* 2 x 1 quads, u = |x|: the two halves become two charts, cut along x = 0,
     * where two vertices (1 and 4) are shared: 6 + 2 vertices */
    bake_mesh *m = bake_mesh_create("synthetic", 6, 4, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS, 2, 1, 0, 0);
    assert_non_null(m);
    bake_mesh *g = grid_mesh(2, 1, 1);
    memcpy(m->positions, g->positions, 18 * sizeof(float));
    memcpy(m->indices, g->indices, 12 * sizeof(uint32_t));
    memcpy(m->uv[0], g->uv[0], 12 * sizeof(float));
    bake_mesh_free(g);
    m->joints = bake__malloc(6 * 4 * sizeof *m->joints);
    m->weights = bake__malloc(6 * 4 * sizeof *m->weights);
    for (uint32_t v = 0; v < 6; v++) {
        for (int k = 0; k < 3; k++)
            m->normals[3 * v + k] = (float)(10 * v + k);
        for (int k = 0; k < 4; k++) {
            m->tangents[4 * v + k] = (float)(100 * v + k);
            m->joints[4 * v + k] = (uint16_t)(v + k);
            m->weights[4 * v + k] = (float)v / 8 + (float)k / 64;
        }
        m->uv[1][2 * v] = 7.0f * v;
        m->uv[1][2 * v + 1] = -3.0f * v;
    }
    topo tp;
    topo_build(m, &tp);
    const uint32_t edges0 = tp.edges.edge_count;
    bake__layout L;
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 2);
    uint32_t set = 9, *split = NULL, nsplit = 0;
    bake_error err = {0};
    assert_int_equal(bake__layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_OK);
    assert_int_equal(set, 2);
    assert_int_equal(m->uv_set_count, 3);
    assert_int_equal(nsplit, 2);
    assert_int_equal(m->vertex_count, 8);
    assert_non_null(split);
    /* the copies are of the seam vertices 1 and 4, in corner order */
    assert_int_equal(split[0] + split[1], 5);
    assert_true(split[0] == 1 || split[0] == 4);
    for (uint32_t i = 0; i < 2; i++) {
        uint32_t k = 6 + i, s = split[i];
        assert_memory_equal(&m->positions[3 * k], &m->positions[3 * s], 3 * sizeof(float));
        assert_memory_equal(&m->normals[3 * k], &m->normals[3 * s], 3 * sizeof(float));
        assert_memory_equal(&m->tangents[4 * k], &m->tangents[4 * s], 4 * sizeof(float));
        assert_memory_equal(&m->joints[4 * k], &m->joints[4 * s], 4 * sizeof *m->joints);
        assert_memory_equal(&m->weights[4 * k], &m->weights[4 * s], 4 * sizeof(float));
        assert_memory_equal(&m->uv[0][2 * k], &m->uv[0][2 * s], 2 * sizeof(float));
        assert_memory_equal(&m->uv[1][2 * k], &m->uv[1][2 * s], 2 * sizeof(float));
    }
    /* every corner reads its fur UV through the new set */
    for (uint32_t c = 0; c < 12; c++)
        assert_memory_equal(&m->uv[2][2 * m->indices[c]], &L.corner_uv[2 * c], 2 * sizeof(float));
    /* the welded topology is unchanged: the same edges through weld + extend */
    assert_int_equal(bake__weld_extend(&tp.weld, m->vertex_count, split), BAKE_OK);
    bake__edges e2 = {0};
    assert_int_equal(bake__edges_build(m->indices, m->triangle_count, &tp.weld, NULL, &e2), BAKE_OK);
    assert_int_equal(e2.edge_count, edges0);
    assert_memory_equal(e2.he_edge, tp.edges.he_edge, 12 * sizeof(uint32_t));
    bake__edges_free(&e2);
    bake_free(split);
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* a cube without UVs: six faces, six grown charts; each of the 8 corners is
     * on three faces, so 8 * 3 vertices */
    m = cube_mesh();
    topo_build(m, &tp);
    const uint32_t ecube = tp.edges.edge_count;
    build(m, &tp, 0, &L);
    assert_int_equal(L.chart_count, 6);
    assert_int_equal(L.charts_grown, 6);
    assert_int_equal(bake__layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, 24);
    assert_int_equal(nsplit, 16);
    assert_int_equal(bake__weld_extend(&tp.weld, m->vertex_count, split), BAKE_OK);
    assert_int_equal(bake__edges_build(m->indices, m->triangle_count, &tp.weld, NULL, &e2), BAKE_OK);
    assert_int_equal(e2.edge_count, ecube);
    bake__edges_free(&e2);
    bake_free(split);
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* no room for another UV set */
    m = grid_mesh(2, 1, 1);
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    m->uv_set_count = BAKE_MAX_UV_SETS; /* the extra sets stay NULL: not read before the refusal */
    assert_int_equal(bake__layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_ERR_UNSUPPORTED);
    m->uv_set_count = 1;
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* Mesh UVs the fur cannot use go back to the surface: a grid mapped
 * conformally (no squashing) but at a scale growing 1.8x across (texel density
 * varies), one squashed 2:1 (uniform density, but circles become ellipses),
 * and one whose UVs are NaN. */
static void test_unusable_uvs(void **state)
{
    (void)state;
    for (int kind = 0; kind < 3; kind++) {
        bake_mesh *m = grid_mesh(8, 4, 2);
        for (uint32_t v = 0; v < m->vertex_count; v++) {
            float x = m->positions[3 * v], y = m->positions[3 * v + 1];
            if (kind == 0) { /* u + iv = exp(0.3 (x + iy)) / 2: conformal, its scale 1.8x across */
                m->uv[0][2 * v] = 0.5f * expf(0.3f * x) * cosf(0.3f * y);
                m->uv[0][2 * v + 1] = 0.5f * expf(0.3f * x) * sinf(0.3f * y);
            } else if (kind == 1)
                m->uv[0][2 * v + 1] = y; /* u = (x + 1) / 2, v = y: 2:1 */
            else
                m->uv[0][2 * v] = NAN;
        }
        topo tp;
        topo_build(m, &tp);
        bake__layout L;
        build(m, &tp, 1, &L);
        assert_int_equal(L.charts_from_uv, 0);
        assert_int_equal(L.chart_count, 1); /* a plane: one surface chart */
        assert_int_equal(L.charts_grown, 1);
        check_layout(m, &L, kind == 0 ? "stretched UVs" : kind == 1 ? "squashed UVs" : "NaN UVs");
        bake__layout_free(&L);
        topo_free(&tp);
        bake_mesh_free(m);
    }
}

/* Skipped triangles (a bad index) stay out; a triangle without area joins a
 * neighbour's chart (its UV triangle has no interior: it cannot overlap). */
static void test_skip_and_degenerate(void **state)
{
    (void)state;
    bake_mesh *g = grid_mesh(4, 2, 0);
    bake_mesh *m = new_mesh(g->vertex_count, g->triangle_count + 1, 0);
    memcpy(m->positions, g->positions, 3 * (size_t)g->vertex_count * sizeof(float));
    memcpy(m->indices, g->indices, 3 * (size_t)g->triangle_count * sizeof(uint32_t));
    const uint32_t deg = g->triangle_count;
    bake_mesh_free(g);
    /* grid points 0, 1, 2 lie on y = 0: (1, 0, 2) has no area, and runs its edges
     * 1-0 and 2-1 against the grid's triangles 0 and 2 */
    m->indices[3 * deg] = 1, m->indices[3 * deg + 1] = 0, m->indices[3 * deg + 2] = 2;
    /* triangle 0 gets a corner index out of range: skipped by the caller's mask */
    const uint32_t bad = m->vertex_count + 5;
    m->indices[2] = bad;
    uint8_t skip[17] = {1};
    topo tp;
    memset(&tp, 0, sizeof tp);
    assert_int_equal(bake__weld_positions(m->positions, m->vertex_count, 0, &tp.weld), BAKE_OK);
    assert_int_equal(bake__edges_build(m->indices, m->triangle_count, &tp.weld, skip, &tp.edges), BAKE_OK);
    bake__layout_desc d = {.texture_size = TEX, .gutter_texels = GUTTER, .skip = skip};
    bake__layout L;
    bake_error err = {0};
    assert_int_equal(bake__layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_OK);
    assert_int_equal(L.triangle_chart[0], UINT32_MAX);
    for (int k = 0; k < 6; k++)
        assert_true(L.corner_uv[k] == 0);
    for (uint32_t t = 1; t < m->triangle_count; t++)
        assert_true(L.triangle_chart[t] < L.chart_count);
    assert_int_equal(L.chart_count, 1);
    assert_int_equal(L.triangle_chart[deg], L.triangle_chart[2]);
    /* without the mask, the bad index is refused by name */
    d.skip = NULL;
    bake__layout L2;
    assert_int_equal(bake__layout_build(m, &tp.weld, &tp.edges, &d, &L2, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "triangle 0"));
    check_layout(m, &L, "skip + degenerate");
    assert_int_equal(m->indices[2], bad); /* the skipped triangle is left as it was */
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_cube_surface(void **state)
{
    (void)state;
    bake_mesh *m = cube_mesh();
    topo tp;
    topo_build(m, &tp);
    bake__layout L;
    build(m, &tp, 0, &L);
    check_layout(m, &L, "cube (no UVs)");
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_no_area(void **state)
{
    (void)state;
    bake_mesh *m = grid_mesh(2, 1, 0);
    for (uint32_t v = 0; v < m->vertex_count; v++)
        m->positions[3 * v + 1] = 0; /* every triangle collapses onto the x axis */
    topo tp;
    topo_build(m, &tp);
    bake__layout_desc d = {0};
    bake__layout L;
    bake_error err = {0};
    assert_int_equal(bake__layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "synthetic"));
    assert_int_equal(bake__layout_build(NULL, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_ARGUMENT);
    /* a non-finite position the caller did not skip is refused by name */
    m->positions[1] = 1;
    m->positions[3 * 4] = NAN;
    assert_int_equal(bake__layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "non-finite"));
    topo_free(&tp);
    bake_mesh_free(m);

    /* a soup of 200 separate triangles cannot fit a 64-texel square with
     * 4-texel gutters (at most 64^2 / 5^2 = 163 charts): refused, not tried */
    m = new_mesh(600, 200, 0);
    for (uint32_t t = 0; t < 200; t++)
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t v = 3 * t + k;
            m->positions[3 * v] = (float)(t % 20) * 3 + (k == 1);
            m->positions[3 * v + 1] = (float)(t / 20) * 3 + (k == 2);
            m->indices[v] = v;
        }
    topo_build(m, &tp);
    d.texture_size = 64;
    d.gutter_texels = 4;
    /* a parameter this mesh cannot take (README: exit 2), not the content's fault */
    assert_int_equal(bake__layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "200 charts do not fit"));
    assert_non_null(strstr(err.message, "--gutter"));
    topo_free(&tp);
    bake_mesh_free(m);
}

/* --- the shared data ------------------------------------------------------ */

static const char *data_dir;

static void check_file(const char *rel, double min_eff)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", data_dir, rel);
    bake_mesh *m = NULL;
    bake_error err = {0};
    bake_import_desc id = {.skip_images = 1};
    if (bake_import(path, &id, &m, &err) != BAKE_OK)
        fail_msg("%s: %s", path, err.message);
    topo tp;
    topo_build(m, &tp);
    bake__layout L, L2;
    build(m, &tp, 1, &L);
    /* determinism: the same input, the same bytes */
    build(m, &tp, 1, &L2);
    assert_int_equal(L.chart_count, L2.chart_count);
    assert_memory_equal(L.corner_uv, L2.corner_uv, 6 * (size_t)m->triangle_count * sizeof(float));
    bake__layout_free(&L2);
    check_layout(m, &L, strrchr(rel, '/') + 1);
    assert_true(L.efficiency >= min_eff);
    bake__layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_duck(void **state)
{
    (void)state;
    check_file("gltf/Duck/Duck.glb", 0.6);
}

static void test_duck_draco(void **state)
{
    (void)state;
    check_file("gltf/Duck/Duck_draco.glb", 0.6);
}

static void test_truck(void **state)
{
    (void)state;
    check_file("gltf/CesiumMilkTruck/CesiumMilkTruck.gltf", 0.6);
}

static void test_bunny(void **state)
{
    (void)state;
    check_file("mesh/bunny.obj", 0.6);
}

int main(void)
{
    const struct CMUnitTest synthetic[] = {
        cmocka_unit_test(test_mirror_two_charts),
        cmocka_unit_test(test_apply_split),
        cmocka_unit_test(test_unusable_uvs),
        cmocka_unit_test(test_skip_and_degenerate),
        cmocka_unit_test(test_cube_surface),
        cmocka_unit_test(test_no_area),
    };
    int fails = cmocka_run_group_tests_name("layout (synthetic)", synthetic, NULL, NULL);
    data_dir = testdata_dir();
    if (!data_dir) {
        fprintf(stderr, "SKIP: shared test data not found (FURBAKE_DATA_DIR=%s): the asset layouts were not "
                        "checked\n",
                getenv("FURBAKE_DATA_DIR") ? getenv("FURBAKE_DATA_DIR") : "(unset)");
        return fails ? 1 : 77;
    }
    const struct CMUnitTest data[] = {
        cmocka_unit_test(test_duck),
        cmocka_unit_test(test_duck_draco),
        cmocka_unit_test(test_truck),
        cmocka_unit_test(test_bunny),
    };
    fails += cmocka_run_group_tests_name("layout (shared data)", data, NULL, NULL);
    return fails ? 1 : 0;
}
