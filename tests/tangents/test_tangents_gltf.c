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
    int draco;          /* 1: positions, UVs and normals were Draco-quantised after the tangents */
    int w_must_agree;   /* 0: the exporter's w follows another convention (see below) */
} asset;

/* Bounds, per vertex, from how each file was made:
 *  - TwoSidedPlane and MultiUVTest hold the data their exporter ran MikkTSpace on: the same
 *    algorithm on the same floats, up to the order of float operations: 1e-5 rad (a few
 *    dozen roundings of 2^-24 on unit vectors).
 *  - Sphere was Draco-encoded after its tangents were made (its generator is draco_decoder),
 *    at the encoder's default quantisation (positions 11 bits, texture coordinates 10, normals
 *    8, each over the attribute's largest extent). A coordinate moved by half a step d moves
 *    an edge by at most 2 d per coordinate, so a triangle's tangent turns by at most
 *    atan(2 d_uv sqrt 2 / l_uv + 2 d_p sqrt 3 / l_p) to first order, l the vertex's shortest
 *    UV and 3D edges; the normal it is made perpendicular to moves by at most an octahedral
 *    half step, sqrt 2 / (2^8 - 1), doubled by the map to the sphere. The mean is bounded by
 *    the mean of the bounds.
 *  - MultiUVTest (Blender exporter) has no normal texture; its tangents come
 *    from TEXCOORD_1 (Blender's active UV map): with set 0 they are 90 deg off.
 *  - TwoSidedPlane (VKTS exporter) wrote w for MikkTSpace run on glTF's v-down
 *    UVs as they are; Blender and the Draco sphere's source, and our
 *    convention (glTF normal maps are +Y up), use 1 - v: all its w disagree. */
static const asset assets[] = {
    {"gltf/Sphere/sphere.gltf", 0, 1, 1},
    {"gltf/TwoSidedPlane/TwoSidedPlane.gltf", 0, 0, 0},
    {"gltf/MultiUVTest/MultiUVTest.gltf", 1, 0, 1},
};

/* The largest extent over an attribute's components, as Draco quantises. */
static double extent(const float *x, uint32_t n, int comps)
{
    double e = 0;
    for (int c = 0; c < comps; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (uint32_t i = 0; i < n; i++) {
            lo = fmin(lo, x[comps * (size_t)i + c]);
            hi = fmax(hi, x[comps * (size_t)i + c]);
        }
        e = fmax(e, hi - lo);
    }
    return e;
}

/* Per vertex of m, the bound described above (radians). */
static double *tangent_bounds(const bake_mesh *m, uint32_t uv_set, int draco)
{
    double *bound = malloc(sizeof(double) * m->vertex_count);
    for (uint32_t v = 0; v < m->vertex_count; v++)
        bound[v] = 1e-5;
    if (!draco)
        return bound;
    double *luv = malloc(sizeof(double) * m->vertex_count), *lp = malloc(sizeof(double) * m->vertex_count);
    for (uint32_t v = 0; v < m->vertex_count; v++)
        luv[v] = lp[v] = INFINITY;
    const float *uv = m->uv[uv_set];
    for (uint32_t t = 0; t < m->triangle_count; t++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = m->indices[3 * t + k], b = m->indices[3 * t + (k + 1) % 3];
            double du = (double)uv[2 * a] - uv[2 * b], dv = (double)uv[2 * a + 1] - uv[2 * b + 1];
            double l2 = sqrt(du * du + dv * dv), l3 = 0;
            for (int c = 0; c < 3; c++)
                l3 += pow((double)m->positions[3 * a + c] - m->positions[3 * b + c], 2);
            l3 = sqrt(l3);
            luv[a] = fmin(luv[a], l2), luv[b] = fmin(luv[b], l2);
            lp[a] = fmin(lp[a], l3), lp[b] = fmin(lp[b], l3);
        }
    double d_uv = extent(uv, m->vertex_count, 2) / ((1 << 10) - 1) / 2;
    double d_p = extent(m->positions, m->vertex_count, 3) / ((1 << 11) - 1) / 2;
    double e_n = 2 * sqrt(2.0) / ((1 << 8) - 1);
    for (uint32_t v = 0; v < m->vertex_count; v++)
        bound[v] += atan(2 * d_uv * sqrt(2.0) / luv[v] + 2 * d_p * sqrt(3.0) / lp[v]) + e_n;
    free(luv);
    free(lp);
    return bound;
}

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
    double *bound = tangent_bounds(m, a->uv_set, a->draco);
    double bound_sum = 0, bound_max = 0;
    uint32_t w_agree = 0, used = 0, over = 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        if (want[4 * v] == 0 && want[4 * v + 1] == 0 && want[4 * v + 2] == 0)
            continue;
        used++;
        w_agree += (want[4 * v + 3] < 0) == (m->tangents[4 * v + 3] < 0);
        double ang = 0;
        bake_tangents_compare(&want[4 * v], &m->tangents[4 * v], 1, &ang, NULL);
        over += ang > bound[v];
        bound_sum += bound[v];
        bound_max = fmax(bound_max, bound[v]);
    }
    printf("%-40s uv %u: %u vertices (%u after splits), %u compared: mean %.4f deg, max %.4f deg "
           "(bounds: mean %.4f, largest %.4f, %u vertices over theirs), w agrees on %u of %u\n",
           a->path, a->uv_set, nv, m->vertex_count, n, mean * 180 / PI, max * 180 / PI,
           bound_sum / used * 180 / PI, bound_max * 180 / PI, over, w_agree, used);
    assert_true(n > 0);
    assert_true(n == used);
    if (over > 0 || mean > bound_sum / used)
        fail_msg("%s: %u vertices over their bound, mean %.4f deg against %.4f", a->path, over,
                 mean * 180 / PI, bound_sum / used * 180 / PI);
    free(bound);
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
