/* test_adjacency.c — welding, adjacency and fins against OpenMesh's own half-edge
 * structure on every mesh in the shared data: edges, boundary edges and
 * non-manifold edges agree. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <stdio.h>
#include <string.h>

#include "openmesh_baseline.h"
#include "bake/bake.h"
#include "bake_internal.h"
#include "testdata.h"

static int meshes_checked;

static void check_mesh(const char *path)
{
    bake_mesh *m = NULL;
    bake_error err = {0};
    bake_import_desc idesc = {.skip_images = 1};
    if (bake_import(path, &idesc, &m, &err) != BAKE_OK) {
        fail_msg("%s: import failed: %s", path, err.message);
    }
    bake__weld weld = {0};
    bake__edges edges = {0};
    assert_int_equal(bake__weld_positions(m->positions, m->vertex_count, 0.0, &weld), BAKE_OK);
    assert_int_equal(bake__edges_build(m->indices, m->triangle_count, &weld, NULL, &edges), BAKE_OK);
    bake__fin_set fins = {0};
    assert_int_equal(bake__fins_build(m, &weld, &edges, 1, &fins, &err), BAKE_OK);

    /* Triangles with two corners on one welded vertex have no edges in ours; OpenMesh refuses them. */
    uint64_t collapsed = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        uint32_t a = weld.remap[m->indices[3 * t]], b = weld.remap[m->indices[3 * t + 1]],
                 c = weld.remap[m->indices[3 * t + 2]];
        collapsed += (a == b || b == c || a == c);
    }
    bench_openmesh_counts om;
    assert_int_equal(bench_openmesh_adjacency(m->indices, m->triangle_count, weld.remap, weld.welded_count, &om, &err),
                     BAKE_OK);
    uint32_t fin_boundary = 0, fin_nm = 0;
    for (uint32_t i = 0; i < fins.fin_count; i++) {
        fin_boundary += (fins.fins[i].flags & FUR_FIN_BOUNDARY) != 0;
        fin_nm += (fins.fins[i].flags & FUR_FIN_NONMANIFOLD) != 0;
    }
    printf("%-48s tris %7u  edges %7u / om %7llu  boundary %5u / om %5llu  non-manifold %3u  om refused %llu (collapsed %llu)\n",
           strrchr(path, '/') + 1, m->triangle_count, edges.edge_count, (unsigned long long)om.edges,
           fins.boundary_edges, (unsigned long long)om.boundary_edges, fins.nonmanifold_edges,
           (unsigned long long)om.failed_faces, (unsigned long long)collapsed);
    /* With every fin kept, fins and edges are one to one, flagged alike. */
    assert_int_equal(fins.fin_count, edges.edge_count);
    assert_int_equal(fin_boundary, fins.boundary_edges);
    assert_int_equal(fin_nm, fins.nonmanifold_edges);
    if (om.failed_faces == collapsed) {
        /* OpenMesh took every face we have edges for: the structures must agree exactly. */
        assert_int_equal(fins.nonmanifold_edges, 0);
        assert_int_equal(edges.edge_count, om.edges);
        assert_int_equal(fins.boundary_edges, om.boundary_edges);
    } else {
        /* OpenMesh refuses faces only at complex edges or vertices: ours must see them. */
        assert_true(om.failed_faces > collapsed);
        uint32_t *fans = bake__calloc(weld.welded_count, sizeof *fans);
        assert_int_equal(bake__vertex_fans(m->indices, &weld, &edges, fans), BAKE_OK);
        uint32_t nm_vertices = 0;
        for (uint32_t v = 0; v < weld.welded_count; v++)
            nm_vertices += fans[v] > 1;
        bake_free(fans);
        printf("    OpenMesh refused faces: ours has %u non-manifold edges and %u non-manifold vertices\n",
               fins.nonmanifold_edges, nm_vertices);
        assert_true(fins.nonmanifold_edges + nm_vertices > 0);
    }
    /* Every edge's faces really share its two welded vertices. */
    for (uint32_t e = 0; e < fins.edge_count; e++) {
        const fur_edge *fe = &fins.edges[e];
        for (int s = 0; s < 2; s++) {
            uint32_t f = s ? fe->f1 : fe->f0;
            if (f == FUR_NO_FACE)
                continue;
            int hit = 0;
            for (int k = 0; k < 3; k++) {
                uint32_t w = weld.remap[m->indices[3 * f + k]];
                hit += (w == fe->v0) + (w == fe->v1);
            }
            assert_int_equal(hit, 2);
        }
    }
    bake__fin_set_free(&fins);
    bake__edges_free(&edges);
    bake__weld_free(&weld);
    bake_mesh_free(m);
    meshes_checked++;
}

static void walk(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    char names[256][256];
    int n = 0;
    while ((e = readdir(d)) && n < 256)
        if (e->d_name[0] != '.')
            snprintf(names[n++], sizeof names[0], "%s", e->d_name);
    closedir(d);
    qsort(names, (size_t)n, sizeof names[0], (int (*)(const void *, const void *))strcmp);
    for (int i = 0; i < n; i++) {
        char p[1024];
        if (snprintf(p, sizeof p, "%s/%s", dir, names[i]) >= (int)sizeof p)
            continue;
        struct stat st;
        if (stat(p, &st) != 0)
            continue;
        if (S_ISDIR(st.st_mode))
            walk(p);
        else if (bake_file_kind_of(p) != BAKE_FILE_UNKNOWN)
            check_mesh(p);
    }
}

static const char *data_dir;

static void test_against_openmesh(void **state)
{
    (void)state;
    char p[1024];
    snprintf(p, sizeof p, "%s/mesh", data_dir);
    walk(p);
    snprintf(p, sizeof p, "%s/gltf", data_dir);
    walk(p);
    printf("%d meshes agree with OpenMesh\n", meshes_checked);
    assert_true(meshes_checked >= 25);
}

/* A synthetic non-manifold edge and a hole: our counts are known exactly. */
static void test_known_topology(void **state)
{
    (void)state;
    /* Three triangles on edge 0-1 (non-manifold) plus a lone triangle: */
    bake_mesh *m = bake_mesh_create("nm", 6, 4, 0, 1, 1, 1, 0);
    const float P[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 5, 5, 5};
    memcpy(m->positions, P, sizeof P);
    memset(m->uv[0], 0, 6 * 2 * sizeof(float));
    const uint32_t I[12] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 5, 2, 3};
    memcpy(m->indices, I, sizeof I);
    bake__weld weld = {0};
    bake__edges edges = {0};
    bake__fin_set fins = {0};
    bake_error err = {0};
    assert_int_equal(bake__weld_positions(m->positions, 6, 0.0, &weld), BAKE_OK);
    assert_int_equal(bake__edges_build(m->indices, 4, &weld, NULL, &edges), BAKE_OK);
    assert_int_equal(bake__fins_build(m, &weld, &edges, 0, &fins, &err), BAKE_OK);
    /* edges: 0-1 (3 faces), 0-2, 1-2, 0-3, 1-3, 0-4, 1-4, 5-2, 2-3, 3-5 */
    assert_int_equal(fins.edge_count, 10);
    assert_int_equal(fins.nonmanifold_edges, 1);
    assert_int_equal(fins.boundary_edges, 9);
    assert_int_equal(fins.fin_count, 9); /* the non-manifold edge's fin dropped by default */
    bake__fin_set_free(&fins);
    assert_int_equal(bake__fins_build(m, &weld, &edges, 1, &fins, &err), BAKE_OK);
    assert_int_equal(fins.fin_count, 10);
    bench_openmesh_counts om;
    assert_int_equal(bench_openmesh_adjacency(m->indices, 4, weld.remap, weld.welded_count, &om, &err), BAKE_OK);
    assert_int_equal(om.failed_faces, 1); /* the third face on 0-1 */
    bake__fin_set_free(&fins);
    bake__edges_free(&edges);
    bake__weld_free(&weld);
    bake_mesh_free(m);
}

int main(void)
{
    const struct CMUnitTest synthetic[] = {cmocka_unit_test(test_known_topology)};
    int rc = cmocka_run_group_tests(synthetic, NULL, NULL);
    data_dir = testdata_dir();
    if (!data_dir) {
        fprintf(stderr, "SKIP: shared test data not found: the OpenMesh comparison did not run\n");
        return rc ? rc : 77;
    }
    const struct CMUnitTest data[] = {cmocka_unit_test(test_against_openmesh)};
    return rc | cmocka_run_group_tests(data, NULL, NULL);
}
