/* test_tangents_gltf.c — our tangents against the ones exporters wrote into glTF files.
 *
 * Each asset in ../shared/data/gltf listed below carries a TANGENT attribute
 * made by its exporter's MikkTSpace. We import it, keep the file's tangents,
 * regenerate, map split vertices back to the file's vertex through the
 * triangle corners, and print the mean and max angle and how many w agree.
 *
 * Skips (exit 77) when the shared data is missing, or while bake_import()
 * cannot read glTF yet (BAKE_ERR_UNSUPPORTED).
 */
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
#include "testdata.h"

#define PI 3.14159265358979323846

typedef struct asset {
    const char *path;   /* under the data folder */
    uint32_t uv_set;    /* the set the exporter computed its tangents from */
    double mean_deg;    /* bounds on the angles to the file's tangents */
    double max_deg;
    int w_must_agree;   /* 0: the exporter's w follows another convention (see below) */
} asset;

/* Bounds were set after seeing the numbers (mean / max over a reader written
 * for these files before the importer existed): Sphere 0.049 / 0.77 deg (the
 * file is Draco-decoded, so positions and UVs were quantised after the
 * tangents were made), TwoSidedPlane and MultiUVTest 0 / 0 (exact).
 *  - MultiUVTest (Blender exporter) has no normal texture; its tangents come
 *    from TEXCOORD_1 (Blender's active UV map): with set 0 they are 90 deg off.
 *  - TwoSidedPlane (VKTS exporter) wrote w for MikkTSpace run on glTF's v-down
 *    UVs as they are; Blender and the Draco sphere's source, and our
 *    convention (glTF normal maps are +Y up), use 1 - v: all its w disagree. */
static const asset assets[] = {
    {"gltf/Sphere/sphere.gltf", 0, 0.25, 2.0, 1},
    {"gltf/TwoSidedPlane/TwoSidedPlane.gltf", 0, 0.01, 0.1, 0},
    {"gltf/MultiUVTest/MultiUVTest.gltf", 1, 0.01, 0.1, 1},
};

static const char *data_dir;

static void check_asset(const asset *a)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", data_dir, a->path);
    bake_mesh *m = NULL;
    bake_error err;
    bake_result r = bake_import(path, NULL, &m, &err);
    if (r != BAKE_OK)
        fail_msg("%s: import failed: %s", a->path, err.message);
    if (!m->tangents)
        fail_msg("%s: the importer kept no TANGENT attribute", a->path);
    assert_true(a->uv_set < m->uv_set_count);
    const uint32_t nv = m->vertex_count, nc = 3 * m->triangle_count;
    float *file_t = malloc(4 * sizeof(float) * nv);
    uint32_t *old_idx = malloc(sizeof(uint32_t) * nc);
    memcpy(file_t, m->tangents, 4 * sizeof(float) * nv);
    memcpy(old_idx, m->indices, sizeof(uint32_t) * nc);

    assert_int_equal(bake_mesh_generate_tangents(m, a->uv_set, &err), BAKE_OK);
    /* the file's tangent for each of our (possibly split) vertices */
    float *want = calloc((size_t)m->vertex_count * 4, sizeof(float));
    for (uint32_t c = 0; c < nc; c++)
        memcpy(&want[4 * (size_t)m->indices[c]], &file_t[4 * (size_t)old_idx[c]], 4 * sizeof(float));
    double mean = 0, max = 0;
    uint32_t n = bake_tangents_compare(want, m->tangents, m->vertex_count, &mean, &max);
    uint32_t w_agree = 0, used = 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        if (want[4 * v] == 0 && want[4 * v + 1] == 0 && want[4 * v + 2] == 0)
            continue;
        used++;
        w_agree += (want[4 * v + 3] < 0) == (m->tangents[4 * v + 3] < 0);
    }
    printf("%-40s uv %u: %u vertices (%u after splits), %u compared: mean %.4f deg, max %.4f deg, "
           "w agrees on %u of %u\n",
           a->path, a->uv_set, nv, m->vertex_count, n, mean * 180 / PI, max * 180 / PI, w_agree,
           used);
    assert_true(n > 0);
    assert_true(n == used);
    if (mean * 180 / PI >= a->mean_deg || max * 180 / PI >= a->max_deg)
        fail_msg("%s: mean %.4f / max %.4f deg, bounds %.2f / %.2f", a->path, mean * 180 / PI,
                 max * 180 / PI, a->mean_deg, a->max_deg);
    if (a->w_must_agree)
        assert_int_equal(w_agree, used);
    free(file_t);
    free(old_idx);
    free(want);
    bake_mesh_free(m);
}

static void test_sphere(void **state)
{
    (void)state;
    check_asset(&assets[0]);
}

static void test_two_sided_plane(void **state)
{
    (void)state;
    check_asset(&assets[1]);
}

static void test_multi_uv(void **state)
{
    (void)state;
    check_asset(&assets[2]);
}

int main(void)
{
    TESTDATA_REQUIRE(dir);
    data_dir = dir;
    /* Until the glTF importer is merged, bake_import says "unsupported". */
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, assets[0].path);
    bake_mesh *m = NULL;
    bake_error err;
    bake_result r = bake_import(path, NULL, &m, &err);
    bake_mesh_free(m);
    if (r == BAKE_ERR_UNSUPPORTED) {
        fprintf(stderr, "SKIP: glTF importer not built yet (%s)\n", err.message);
        return 77;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_two_sided_plane),
        cmocka_unit_test(test_multi_uv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
