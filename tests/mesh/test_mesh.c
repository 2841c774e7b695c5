/* test_mesh.c — the mesh model, result names, file kinds and generated primitives. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "bake/bake.h"
#include "core.h" /* internal: bake_error_set, bake_mul_size */

static void test_result_names(void **state)
{
    (void)state;
    assert_string_equal(bake_result_name(BAKE_OK), "ok");
    assert_string_equal(bake_result_name(BAKE_ERR_FORMAT), "format");
    assert_string_equal(bake_result_name((bake_result)999), "unknown");
    bake_error err;
    assert_int_equal(bake__error_set(&err, BAKE_ERR_DATA, "%s: triangle %d", "a.obj", 7), BAKE_ERR_DATA);
    assert_int_equal(err.code, BAKE_ERR_DATA);
    assert_string_equal(err.message, "a.obj: triangle 7");
    /* Longer than the buffer: cut to its size less the NUL, before a character it would split
     * (formats' fur/message.h): 510 bytes of 'x', then a 2-byte é that does not fit. */
    char long_name[513];
    memset(long_name, 'x', 510);
    memcpy(long_name + 510, "\xC3\xA9", 3);
    assert_int_equal(bake__error_set(&err, BAKE_ERR_IO, "%s", long_name), BAKE_ERR_IO);
    assert_int_equal(strlen(err.message), 510);
    assert_int_equal(strspn(err.message, "x"), 510);
}

static void test_file_kinds(void **state)
{
    (void)state;
    assert_int_equal(bake_file_kind_of("a/b/Duck.GLB"), BAKE_FILE_GLTF);
    assert_int_equal(bake_file_kind_of("x.gltf"), BAKE_FILE_GLTF);
    assert_int_equal(bake_file_kind_of("x.Obj"), BAKE_FILE_POLY);
    assert_int_equal(bake_file_kind_of("x.stl"), BAKE_FILE_POLY);
    assert_int_equal(bake_file_kind_of("x.drc"), BAKE_FILE_DRACO);
    assert_int_equal(bake_file_kind_of("x.fbx"), BAKE_FILE_UNKNOWN);
    assert_int_equal(bake_file_kind_of("dir.obj/noext"), BAKE_FILE_UNKNOWN);
}

static void test_create_limits(void **state)
{
    (void)state;
    bake_mesh *m = bake_mesh_create("t", 4, 2, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS, 2, 1, 3, 1);
    assert_non_null(m);
    assert_non_null(m->normals);
    assert_non_null(m->tangents);
    assert_non_null(m->uv[1]);
    assert_null(m->uv[2]);
    assert_int_equal(m->materials[2].base_color_image, -1);
    assert_true(m->materials[1].base_color[3] == 1.0f);
    assert_int_equal(m->primitives[0].material, -1);
    assert_string_equal(m->images[0].uri, "");
    bake_mesh_free(m);
    assert_null(bake_mesh_create("t", 1, UINT32_MAX, 0, 0, 0, 0, 0));
    assert_null(bake_mesh_create("t", 1, 1, 0, BAKE_MAX_UV_SETS + 1, 0, 0, 0));
    assert_int_equal(bake__mul_size(SIZE_MAX / 2, 3), SIZE_MAX);
}

/* Every generated primitive: the documented triangle count, UVs in [0,1],
 * unit-ish normals that agree with the winding (front faces point outward). */
static void check_primitive(bake_primitive_kind kind, uint32_t S, uint32_t R, uint64_t want_tris)
{
    bake_primitive_desc d = {.kind = kind, .segments = S, .rings = R};
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_primitive_generate(&d, &m, &err), BAKE_OK);
    assert_int_equal(m->triangle_count, want_tris);
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        float u = m->uv[0][2 * i], v = m->uv[0][2 * i + 1];
        assert_true(u >= 0.0f && u <= 1.0f && v >= 0.0f && v <= 1.0f);
        const float *n = &m->normals[3 * i];
        assert_true(fabs(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1.0) < 1e-5);
    }
    uint32_t outward = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *ix = &m->indices[3 * t];
        const float *a = &m->positions[3 * ix[0]], *b = &m->positions[3 * ix[1]], *c = &m->positions[3 * ix[2]];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2], nz = e1[0] * e2[1] - e1[1] * e2[0];
        const float *vn = &m->normals[3 * ix[0]];
        if (nx * vn[0] + ny * vn[1] + nz * vn[2] > 0)
            outward++;
    }
    assert_int_equal(outward, m->triangle_count);
    bake_mesh_free(m);
}

static void test_primitives(void **state)
{
    (void)state;
    check_primitive(BAKE_PRIM_SPHERE, 16, 8, 2u * 16 * 7);
    check_primitive(BAKE_PRIM_TORUS, 24, 12, 2u * 24 * 12);
    bake_primitive_desc d = {0};
    bake_primitive_desc_for_triangles(&d, 1000000);
    assert_true(d.segments >= 990 && d.segments <= 1010);
    bake_mesh *m = NULL;
    bake_error err = {0};
    d.kind = BAKE_PRIM_TORUS;
    d.segments = 2;
    assert_int_equal(bake_primitive_generate(&d, &m, &err), BAKE_ERR_ARGUMENT);
    assert_null(m);
    assert_non_null(strstr(err.message, "builtin:torus"));
    assert_int_equal(bake_primitive_kind_from_name("torus"), BAKE_PRIM_TORUS);
    assert_int_equal(bake_primitive_kind_from_name("cube"), BAKE_PRIM_KIND_COUNT_);
}

static void test_import_errors(void **state)
{
    (void)state;
    bake_mesh *m = (bake_mesh *)1;
    bake_error err = {0};
    assert_int_equal(bake_import("/nonexistent/x.obj", NULL, &m, &err), BAKE_ERR_IO);
    assert_null(m);
    assert_non_null(strstr(err.message, "/nonexistent/x.obj"));
    assert_int_equal(bake_import("/tmp", NULL, &m, &err), BAKE_ERR_IO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_result_names), cmocka_unit_test(test_file_kinds),
        cmocka_unit_test(test_create_limits), cmocka_unit_test(test_primitives),
        cmocka_unit_test(test_import_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
