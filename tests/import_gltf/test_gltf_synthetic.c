/* test_gltf_synthetic.c — glTF files written by the test: topology (strips,
 * fans, non-indexed), sparse accessors, node transforms, error messages,
 * images in data: URIs, and the GLB export round trip. Needs no shared data. */
#include "gltf_test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>

#include "bake/bake.h"

static char *g_dir;

/* Writes <dir>/<name> from a JSON body (the members besides asset and
 * buffers, without braces) and the bytes of buffer 0 (as a data: URI). */
static char *write_gltf(const char *name, const void *buf, size_t n, const char *body)
{
    char *b64 = tu_base64(buf, n);
    size_t cap = strlen(b64) + strlen(body) + 256;
    char *json = malloc(cap);
    snprintf(json, cap,
             "{\"asset\":{\"version\":\"2.0\"},%s,\"buffers\":[{\"byteLength\":%zu,"
             "\"uri\":\"data:application/octet-stream;base64,%s\"}]}",
             body, n, b64);
    char *path = malloc(strlen(g_dir) + strlen(name) + 2);
    sprintf(path, "%s/%s", g_dir, name);
    assert_true(tu_write(path, json, strlen(json)));
    free(json);
    free(b64);
    return path;
}

static bake_mesh *import_ok(const char *path)
{
    bake_mesh *m = NULL;
    bake_error err = {0};
    if (bake_import(path, NULL, &m, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    return m;
}

static bake_result import_err(const char *path, bake_error *err)
{
    bake_mesh *m = (bake_mesh *)1;
    bake_result r = bake_import(path, NULL, &m, err);
    assert_null(m);
    return r;
}

/* z of the triangle's geometric normal (counter-clockwise seen from +z > 0). */
static double tri_z(const bake_mesh *m, uint32_t t)
{
    const float *a = &m->positions[3 * m->indices[3 * t]];
    const float *b = &m->positions[3 * m->indices[3 * t + 1]];
    const float *c = &m->positions[3 * m->indices[3 * t + 2]];
    return (double)(b[0] - a[0]) * (c[1] - a[1]) - (double)(b[1] - a[1]) * (c[0] - a[0]);
}

#define MESH1(prim) "\"meshes\":[{\"primitives\":[" prim "]}]"
#define ACC_VEC3(view, count) \
    "{\"bufferView\":" #view ",\"componentType\":5126,\"count\":" #count ",\"type\":\"VEC3\"}"

/* glTF 2.0 §3.7.2.1: strip triangle i = {v_i, v_(i+1+i%2), v_(i+2-i%2)}. */
static void test_strip(void **state)
{
    (void)state;
    const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};
    char *p = write_gltf("strip.gltf", pos, sizeof pos,
                         MESH1("{\"attributes\":{\"POSITION\":0},\"mode\":5}")
                         ",\"accessors\":[" ACC_VEC3(0, 5) "],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":60}]");
    bake_mesh *m = import_ok(p);
    assert_int_equal(m->triangle_count, 3);
    const uint32_t want[9] = {0, 1, 2, 1, 3, 2, 2, 3, 4};
    assert_memory_equal(m->indices, want, sizeof want);
    for (uint32_t t = 0; t < 2; t++)
        assert_true(tri_z(m, t) > 0);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* Fan triangle i = {v_(i+1), v_(i+2), v_0}; indexed, with uint8 indices. */
static void test_fan(void **state)
{
    (void)state;
    uint8_t buf[60 + 8] = {0};
    const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    memcpy(buf, pos, sizeof pos);
    const uint8_t idx[5] = {0, 1, 2, 3, 4};
    memcpy(buf + 60, idx, sizeof idx);
    char *p = write_gltf("fan.gltf", buf, sizeof buf,
                         MESH1("{\"attributes\":{\"POSITION\":0},\"indices\":1,\"mode\":6}")
                         ",\"accessors\":[" ACC_VEC3(0, 5) ","
                         "{\"bufferView\":1,\"componentType\":5121,\"count\":5,\"type\":\"SCALAR\"}],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":60},"
                         "{\"buffer\":0,\"byteOffset\":60,\"byteLength\":5}]");
    bake_mesh *m = import_ok(p);
    assert_int_equal(m->triangle_count, 3);
    const uint32_t want[9] = {1, 2, 0, 2, 3, 0, 3, 4, 0};
    assert_memory_equal(m->indices, want, sizeof want);
    for (uint32_t t = 0; t < 3; t++)
        assert_true(tri_z(m, t) > 0);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

static void test_non_indexed(void **state)
{
    (void)state;
    float pos[21];
    for (int i = 0; i < 21; i++)
        pos[i] = (float)i;
    char *p = write_gltf("list.gltf", pos, sizeof pos,
                         MESH1("{\"attributes\":{\"POSITION\":0}}")
                         ",\"accessors\":[" ACC_VEC3(0, 7) "],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":84}]");
    bake_mesh *m = import_ok(p);
    /* 7 vertices: two triangles; the seventh vertex is no triangle's. */
    assert_int_equal(m->triangle_count, 2);
    assert_int_equal(m->vertex_count, 7);
    const uint32_t want[6] = {0, 1, 2, 3, 4, 5};
    assert_memory_equal(m->indices, want, sizeof want);
    assert_memory_equal(m->positions, pos, sizeof pos);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* glTF 2.0 §3.6.2.3: sparse values replace the elements their indices name,
 * over a bufferView or over zeros. */
static void test_sparse(void **state)
{
    (void)state;
    uint8_t buf[36 + 4 + 12 + 4 + 24] = {0};
    const float base[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(buf, base, sizeof base);
    const uint16_t si[2] = {1, 0};
    memcpy(buf + 36, si, 2); /* sparse indices of accessor 0: [1] */
    const float sv[3] = {5, 6, 7};
    memcpy(buf + 40, sv, sizeof sv);
    const uint16_t si2[2] = {1, 2};
    memcpy(buf + 52, si2, 4); /* accessor 1: [1, 2] */
    const float sv2[6] = {1, 0, 0, 0, 1, 0};
    memcpy(buf + 56, sv2, sizeof sv2);
    char *p = write_gltf(
        "sparse.gltf", buf, sizeof buf,
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}},"
        "{\"attributes\":{\"POSITION\":1}}]}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
        "\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":1,\"componentType\":5123},"
        "\"values\":{\"bufferView\":2}}},"
        "{\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
        "\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":3,\"componentType\":5123},"
        "\"values\":{\"bufferView\":4}}}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},"
        "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":2},"
        "{\"buffer\":0,\"byteOffset\":40,\"byteLength\":12},"
        "{\"buffer\":0,\"byteOffset\":52,\"byteLength\":4},"
        "{\"buffer\":0,\"byteOffset\":56,\"byteLength\":24}]");
    bake_mesh *m = import_ok(p);
    assert_int_equal(m->vertex_count, 6);
    const float want[18] = {0, 0, 0, 5, 6, 7, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    assert_memory_equal(m->positions, want, sizeof want);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* One triangle with normals and tangents, instanced by the given nodes. */
static char *write_transformed(const char *name, const char *nodes, const char *roots)
{
    float buf[9 + 9 + 12];
    const float pos[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
    const float nrm[9] = {1, 0, 0, 0.6f, 0.8f, 0, 0, 0, 1};
    const float tan[12] = {0, 1, 0, 1, 0, 1, 0, 1, 1, 0, 0, 1};
    memcpy(buf, pos, sizeof pos);
    memcpy(buf + 9, nrm, sizeof nrm);
    memcpy(buf + 18, tan, sizeof tan);
    char body[2048];
    snprintf(body, sizeof body,
             "\"scene\":0,\"scenes\":[{\"nodes\":%s}],\"nodes\":%s,"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
             "\"TANGENT\":2}}]}],"
             "\"accessors\":[" ACC_VEC3(0, 3) "," ACC_VEC3(1, 3) ","
             "{\"bufferView\":2,\"componentType\":5126,\"count\":3,\"type\":\"VEC4\"}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},"
             "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":36},"
             "{\"buffer\":0,\"byteOffset\":72,\"byteLength\":48}]",
             roots, nodes);
    return write_gltf(name, buf, sizeof buf, body);
}

static void assert_vec(const float *v, double x, double y, double z)
{
    if (fabs(v[0] - x) > 1e-5 || fabs(v[1] - y) > 1e-5 || fabs(v[2] - z) > 1e-5)
        fail_msg("got (%g %g %g), want (%g %g %g)", v[0], v[1], v[2], x, y, z);
}

/* glTF 2.0 §3.5.3: world = parent * T * R * S; normals by the inverse
 * transpose; a parent translation on top of a child's TRS. */
static void test_transform(void **state)
{
    (void)state;
    const double h = sqrt(0.5);
    char nodes[512];
    snprintf(nodes, sizeof nodes,
             "[{\"translation\":[10,0,0],\"children\":[1]},"
             "{\"mesh\":0,\"translation\":[1,2,3],\"rotation\":[0,0,%.17g,%.17g],"
             "\"scale\":[2,2,2]}]",
             h, h);
    char *p = write_transformed("trs.gltf", nodes, "[0]");
    bake_mesh *m = import_ok(p);
    /* (1,0,0): scale 2 -> (2,0,0), 90 deg about z -> (0,2,0), +(1,2,3)+(10,0,0). */
    assert_vec(&m->positions[0], 11, 4, 3);
    assert_vec(&m->positions[3], 9, 2, 3);  /* (0,1,0) -> (0,2,0) -> (-2,0,0) */
    assert_vec(&m->positions[6], 11, 2, 3); /* origin */
    assert_vec(&m->normals[0], 0, 1, 0);    /* (1,0,0) turned, unit length */
    assert_vec(&m->normals[3], -0.8, 0.6, 0);
    assert_vec(&m->normals[6], 0, 0, 1);
    assert_vec(&m->tangents[0], -1, 0, 0);  /* (0,1,0) turned */
    assert_true(m->tangents[3] == 1.0f);
    const uint32_t want[3] = {0, 1, 2};
    assert_memory_equal(m->indices, want, sizeof want);
    assert_int_equal(m->primitives[0].node, 1);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* Non-uniform scale: normals go by the inverse transpose (n / s, renormalized),
 * tangents by the matrix itself. */
static void test_nonuniform_scale(void **state)
{
    (void)state;
    char *p = write_transformed("squash.gltf", "[{\"mesh\":0,\"scale\":[1,2,1]}]", "[0]");
    bake_mesh *m = import_ok(p);
    const double l = sqrt(0.6 * 0.6 + 0.4 * 0.4);
    assert_vec(&m->normals[3], 0.6 / l, 0.4 / l, 0);
    assert_vec(&m->tangents[0], 0, 1, 0);  /* (0,1,0) -> (0,2,0), renormalized */
    assert_vec(&m->tangents[8], 1, 0, 0);
    assert_vec(&m->positions[3], 0, 2, 0);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* A mirroring scale turns the winding around (so the front face stays the
 * one the normals point out of) and the tangent's handedness. */
static void test_mirror(void **state)
{
    (void)state;
    char *p = write_transformed("mirror.gltf", "[{\"mesh\":0,\"scale\":[-1,1,1]}]", "[0]");
    bake_mesh *m = import_ok(p);
    assert_vec(&m->positions[0], -1, 0, 0);
    const uint32_t want[3] = {0, 2, 1};
    assert_memory_equal(m->indices, want, sizeof want);
    /* Geometric normal of the output triangle agrees with its vertex normal (0,0,1). */
    assert_vec(&m->normals[6], 0, 0, 1);
    assert_true(tri_z(m, 0) > 0);
    assert_vec(&m->normals[0], -1, 0, 0);
    assert_vec(&m->tangents[8], -1, 0, 0);
    assert_true(m->tangents[3] == -1.0f);
    bake_mesh_free(m);
    remove(p);
    free(p);

    /* A matrix with the same mirror does the same. */
    p = write_transformed("mirror_matrix.gltf",
                          "[{\"mesh\":0,\"matrix\":[-1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}]", "[0]");
    m = import_ok(p);
    assert_memory_equal(m->indices, want, sizeof want);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* Cycles and doubly-parented nodes are refused, not walked forever. */
static void test_node_cycle(void **state)
{
    (void)state;
    char *p = write_transformed("cycle.gltf",
                                "[{\"mesh\":0,\"children\":[1]},{\"children\":[0]}]", "[0]");
    bake_error err = {0};
    assert_int_equal(import_err(p, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "cycle.gltf: node 0 is reached twice"));
    remove(p);
    free(p);
    p = write_transformed("self.gltf", "[{\"mesh\":0,\"children\":[0]}]", "[0]");
    assert_int_equal(import_err(p, &err), BAKE_ERR_DATA);
    remove(p);
    free(p);
}

/* The default scene is read, not scene 0; with no scene every mesh is. */
static void test_scene_choice(void **state)
{
    (void)state;
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    char *p = write_gltf("scenes.gltf", pos, sizeof pos,
                         "\"scene\":1,\"scenes\":[{\"nodes\":[0]},{\"nodes\":[1]}],"
                         "\"nodes\":[{\"mesh\":0},{\"mesh\":1}],"
                         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]},"
                         "{\"primitives\":[{\"attributes\":{\"POSITION\":0}},"
                         "{\"attributes\":{\"POSITION\":0}}]}],"
                         "\"accessors\":[" ACC_VEC3(0, 3) "],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}]");
    bake_mesh *m = import_ok(p);
    assert_int_equal(m->primitive_count, 2);
    assert_int_equal(m->primitives[1].mesh, 1);
    assert_int_equal(m->primitives[1].primitive, 1);
    assert_int_equal(m->primitives[1].node, 1);
    assert_int_equal(m->source_vertex_count, 6);
    bake_mesh_free(m);
    remove(p);
    free(p);
    p = write_gltf("noscene.gltf", pos, sizeof pos,
                   "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]},"
                   "{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
                   "\"accessors\":[" ACC_VEC3(0, 3) "],"
                   "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}]");
    m = import_ok(p);
    assert_int_equal(m->primitive_count, 2);
    assert_int_equal(m->primitives[1].node, -1);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* NORMAL and TANGENT are kept only where every primitive has them; a leading
 * TEXCOORD_n where any has it, NaN on the vertices of those without. */
static void test_attribute_union(void **state)
{
    (void)state;
    float buf[9 + 9 + 6];
    memset(buf, 0, sizeof buf);
    buf[3] = buf[7] = 1;
    for (int i = 9; i < 18; i += 3)
        buf[i + 2] = 1;
    char *p = write_gltf("attrs.gltf", buf, sizeof buf,
                         "\"meshes\":[{\"primitives\":["
                         "{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2}},"
                         "{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":2,\"TEXCOORD_1\":2}}]}],"
                         "\"accessors\":[" ACC_VEC3(0, 3) "," ACC_VEC3(1, 3) ","
                         "{\"bufferView\":2,\"componentType\":5126,\"count\":3,\"type\":\"VEC2\"}],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},"
                         "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":36},"
                         "{\"buffer\":0,\"byteOffset\":72,\"byteLength\":24}]");
    bake_mesh *m = import_ok(p);
    assert_null(m->normals);
    assert_int_equal(m->uv_set_count, 2);
    assert_int_equal(m->vertex_count, 6);
    for (uint32_t v = 0; v < 6; v++) {
        /* set 0: both primitives read accessor 2, (buf[18 + 2k], buf[19 + 2k]) */
        assert_true(m->uv[0][2 * v] == buf[18 + 2 * (v % 3)]);
        assert_true(m->uv[0][2 * v + 1] == buf[19 + 2 * (v % 3)]);
        /* set 1: only the second primitive (vertices 3..5) has it */
        assert_int_equal(isnan(m->uv[1][2 * v]) != 0, v < 3);
        assert_int_equal(isnan(m->uv[1][2 * v + 1]) != 0, v < 3);
    }
    bake_mesh_free(m);
    remove(p);
    free(p);
}

/* A textured primitive beside one without TEXCOORD_0 (CesiumMilkTruck's body and glass):
 * the set is kept, NaN on the second's vertices; validation counts the second's
 * triangles under uv.missing, not mesh.nonfinite. */
static void test_partial_texcoord(void **state)
{
    (void)state;
    /* primitive 0: a quad (4 vertices, 2 triangles) with UVs; primitive 1: a
     * triangle strip of 5 vertices (3 triangles) without */
    float buf[12 + 8 + 15];
    const float quad[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float uv[8] = {0, 0, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f};
    const float strip[15] = {2, 0, 0, 3, 0, 0, 2, 1, 0, 3, 1, 0, 2, 2, 0};
    memcpy(buf, quad, sizeof quad);
    memcpy(buf + 12, uv, sizeof uv);
    memcpy(buf + 20, strip, sizeof strip);
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    uint8_t bytes[sizeof buf + sizeof idx];
    memcpy(bytes, buf, sizeof buf);
    memcpy(bytes + sizeof buf, idx, sizeof idx);
    char *p = write_gltf("partial_uv.gltf", bytes, sizeof bytes,
                         "\"meshes\":[{\"primitives\":["
                         "{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},\"indices\":3},"
                         "{\"attributes\":{\"POSITION\":2},\"mode\":5}]}],"
                         "\"accessors\":[" ACC_VEC3(0, 4) ","
                         "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
                         ACC_VEC3(2, 5) ","
                         "{\"bufferView\":3,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":48},"
                         "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":32},"
                         "{\"buffer\":0,\"byteOffset\":80,\"byteLength\":60},"
                         "{\"buffer\":0,\"byteOffset\":140,\"byteLength\":12}]");
    bake_mesh *m = import_ok(p);
    assert_int_equal(m->vertex_count, 4 + 5);
    assert_int_equal(m->triangle_count, 2 + 3);
    assert_int_equal(m->uv_set_count, 1);
    assert_non_null(m->uv[0]);
    uint32_t nan_vertices = 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        int un = isnan(m->uv[0][2 * v]) != 0, vn = isnan(m->uv[0][2 * v + 1]) != 0;
        assert_int_equal(un, vn);
        nan_vertices += un;
        if (v < 4) {
            assert_true(m->uv[0][2 * v] == uv[2 * v]);
            assert_true(m->uv[0][2 * v + 1] == uv[2 * v + 1]);
        }
    }
    assert_int_equal(nan_vertices, 5); /* exactly the strip's vertices */

    bake_report *r = NULL;
    bake_error err = {0};
    assert_int_equal(bake_validate(m, NULL, &r, &err), BAKE_OK);
    assert_null(bake_report_finding(r, BAKE_CHECK_NONFINITE));
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_MISSING);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(f->count, 3); /* the strip's 5 - 2 triangles */
    assert_non_null(strstr(f->message, "3 triangles have no UVs in set 0"));
    for (uint32_t t = 0; t < 5; t++)
        assert_int_equal(r->triangle_island[t] == UINT32_MAX, m->triangle_primitive[t] == 1);
    bake_report_free(r);

    /* The GLB export writes no TEXCOORD_0 for the second primitive; reimported, the
     * same vertices are NaN again. */
    char *glb = malloc(strlen(g_dir) + 32);
    sprintf(glb, "%s/partial_uv.glb", g_dir);
    assert_int_equal(bake_export_glb(m, glb, &err), BAKE_OK);
    size_t n = 0;
    uint8_t *bytes_out = tu_read(glb, &n);
    assert_non_null(bytes_out);
    size_t found = 0;
    for (size_t k = 0; k + 10 <= n; k++)
        found += memcmp(bytes_out + k, "TEXCOORD_0", 10) == 0;
    assert_int_equal(found, 1); /* the first primitive's only */
    free(bytes_out);
    bake_mesh *back = import_ok(glb);
    assert_int_equal(back->vertex_count, m->vertex_count);
    assert_int_equal(back->uv_set_count, 1);
    for (uint32_t v = 0; v < back->vertex_count; v++)
        assert_int_equal(isnan(back->uv[0][2 * v]) != 0, isnan(m->uv[0][2 * v]) != 0);
    bake_mesh_free(back);
    remove(glb);
    free(glb);
    bake_mesh_free(m);
    remove(p);
    free(p);
}

static void test_lines_unsupported(void **state)
{
    (void)state;
    const float pos[6] = {0, 0, 0, 1, 0, 0};
    char *p = write_gltf("lines.gltf", pos, sizeof pos,
                         MESH1("{\"attributes\":{\"POSITION\":0},\"mode\":1}")
                         ",\"accessors\":[" ACC_VEC3(0, 2) "],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":24}]");
    bake_error err = {0};
    assert_int_equal(import_err(p, &err), BAKE_ERR_UNSUPPORTED);
    assert_int_equal(err.code, BAKE_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.message, "lines.gltf: mesh 0 primitive 0: mode LINES"));
    remove(p);
    free(p);
}

static void test_accessor_past_end(void **state)
{
    (void)state;
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    char *p = write_gltf("short.gltf", pos, sizeof pos,
                         MESH1("{\"attributes\":{\"POSITION\":0}}")
                         ",\"accessors\":[" ACC_VEC3(0, 4) "],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}]");
    bake_error err = {0};
    assert_int_equal(import_err(p, &err), BAKE_ERR_DATA);
    assert_string_equal(err.message,
                        "short.gltf: mesh 0 primitive 0: accessor 0 reads past the end of "
                        "bufferView 0");
    remove(p);
    free(p);

    /* A bufferView past the end of its buffer. */
    p = write_gltf("longview.gltf", pos, sizeof pos,
                   MESH1("{\"attributes\":{\"POSITION\":0}}")
                   ",\"accessors\":[" ACC_VEC3(0, 3) "],"
                   "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":4,\"byteLength\":36}]");
    assert_int_equal(import_err(p, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "bufferView 0 (offset 4, length 36) reaches past the end"));
    remove(p);
    free(p);
}

static void test_index_out_of_range(void **state)
{
    (void)state;
    uint8_t buf[36 + 4] = {0};
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(buf, pos, sizeof pos);
    buf[36] = 0, buf[37] = 1, buf[38] = 7;
    char *p = write_gltf("badindex.gltf", buf, sizeof buf,
                         MESH1("{\"attributes\":{\"POSITION\":0},\"indices\":1}")
                         ",\"accessors\":[" ACC_VEC3(0, 3) ","
                         "{\"bufferView\":1,\"componentType\":5121,\"count\":3,\"type\":\"SCALAR\"}],"
                         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},"
                         "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":3}]");
    bake_error err = {0};
    assert_int_equal(import_err(p, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "mesh 0 primitive 0: index 7"));
    remove(p);
    free(p);
}
/* The data set has no image in a data: URI, so this builds one: a 3x2 PNG
 * written with bake_image_write_png, and a one-triangle buffer, both as
 * base64 data: URIs in a .gltf. */
static void test_data_uri(void **state)
{
    (void)state;
    const char *dir = g_dir;
    assert_non_null(dir);
    char png_path[600], gltf_path[600];
    snprintf(png_path, sizeof png_path, "%s/t.png", dir);
    snprintf(gltf_path, sizeof gltf_path, "%s/datauri.gltf", dir);
    uint8_t px[3 * 2 * 4];
    for (int i = 0; i < 6; i++) {
        px[4 * i] = (uint8_t)(40 * i);
        px[4 * i + 1] = (uint8_t)(255 - 40 * i);
        px[4 * i + 2] = 7;
        px[4 * i + 3] = 255;
    }
    bake_error err = {0};
    assert_int_equal(bake_image_write_png(png_path, 3, 2, px, &err), BAKE_OK);
    size_t png_n = 0;
    uint8_t *png = tu_read(png_path, &png_n);
    assert_non_null(png);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    char *b64_buf = tu_base64((const uint8_t *)pos, sizeof pos);
    char *b64_png = tu_base64(png, png_n);
    size_t cap = strlen(b64_buf) + strlen(b64_png) + 2048;
    char *json = malloc(cap);
    snprintf(json, cap,
             "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
             "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":"
             "{\"POSITION\":0},\"material\":0}]}],"
             "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,0.25,1,1],"
             "\"baseColorTexture\":{\"index\":0}}}],"
             "\"textures\":[{\"source\":0}],"
             "\"images\":[{\"uri\":\"data:image/png;base64,%s\"}],"
             "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
             "\"min\":[0,0,0],\"max\":[1,1,0]}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
             "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,%s\"}]}",
             b64_png, b64_buf);
    assert_true(tu_write(gltf_path, json, strlen(json)));
    bake_mesh *m = NULL;
    if (bake_import(gltf_path, NULL, &m, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    assert_int_equal(m->triangle_count, 1);
    assert_memory_equal(m->positions, pos, sizeof pos);
    assert_int_equal(m->image_count, 1);
    assert_string_equal(m->images[0].uri, ""); /* embedded */
    assert_int_equal(m->images[0].width, 3);
    assert_int_equal(m->images[0].height, 2);
    assert_memory_equal(m->images[0].rgba, px, sizeof px);
    assert_true(m->materials[0].base_color[1] == 0.25f);
    assert_int_equal(m->materials[0].base_color_image, 0);
    bake_mesh_free(m);
    remove(gltf_path);
    remove(png_path);
    free(json);
    free(b64_buf);
    free(b64_png);
    free(png);
}

/* An image that is missing or cannot be read does not fail the mesh: its
 * reference stays, width 0 (a missing file, a data: URI of a type tinygltf
 * does not decode, a bufferView that does not exist). */
static void test_missing_image(void **state)
{
    (void)state;
    const char *dir = g_dir;
    char path[600];
    snprintf(path, sizeof path, "%s/missing.gltf", dir);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    char *b64 = tu_base64((const uint8_t *)pos, sizeof pos);
    char json[2048];
    snprintf(json, sizeof json,
             "{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{\"primitives\":[{\"attributes\":"
             "{\"POSITION\":0}}]}],\"images\":[{\"uri\":\"no%%20such.png\"},"
             "{\"uri\":\"data:image/x-unknown;base64,AAAA\"},{\"bufferView\":99}],"
             "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
             "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,%s\"}]}",
             b64);
    assert_true(tu_write(path, json, strlen(json)));
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_import(path, NULL, &m, &err), BAKE_OK);
    assert_int_equal(m->image_count, 3);
    assert_string_equal(m->images[0].uri, "no%20such.png");
    assert_string_equal(m->images[1].uri, "");
    assert_string_equal(m->images[2].uri, "");
    for (int i = 0; i < 3; i++) {
        assert_int_equal(m->images[i].width, 0);
        assert_null(m->images[i].rgba);
    }
    bake_mesh_free(m);
    remove(path);
    free(b64);
}


/* Export a generated sphere, check the GLB with an independent reader
 * (its JSON: counts, POSITION bounds), import it back: the same mesh. */
static void test_export_round_trip(void **state)
{
    (void)state;
    bake_primitive_desc desc = {BAKE_PRIM_SPHERE, 24, 12, 1.5f, 0};
    bake_mesh *a = NULL, *b = NULL;
    bake_error err = {0};
    assert_int_equal(bake_primitive_generate(&desc, &a, &err), BAKE_OK);
    char path[600];
    snprintf(path, sizeof path, "%s/sphere.glb", g_dir);
    if (bake_export_glb(a, path, &err) != BAKE_OK)
        fail_msg("%s", err.message);

    uint8_t *file;
    const uint8_t *bin;
    size_t bin_size = 0;
    cJSON *root = tu_gltf_json(path, &file, &bin, &bin_size);
    assert_non_null(root);
    assert_non_null(bin);
    if (!file)
        fail();
    assert_int_equal(tu_le32(file + 8), tu_le32(file + 12) + 20 + 8 + bin_size);
    const cJSON *prim = cJSON_GetArrayItem(
        cJSON_GetObjectItemCaseSensitive(
            cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "meshes"), 0), "primitives"),
        0);
    const cJSON *accs = cJSON_GetObjectItemCaseSensitive(root, "accessors");
    const cJSON *attrs = cJSON_GetObjectItemCaseSensitive(prim, "attributes");
    const cJSON *pa = cJSON_GetArrayItem(accs, tu_int(attrs, "POSITION", -1));
    assert_int_equal(tu_int(pa, "count", 0), a->vertex_count);
    assert_int_equal(tu_int(cJSON_GetArrayItem(accs, tu_int(prim, "indices", -1)), "count", 0),
                     3 * a->triangle_count);
    for (int k = 0; k < 3; k++) {
        float lo = INFINITY, hi = -INFINITY;
        for (uint32_t v = 0; v < a->vertex_count; v++) {
            lo = fminf(lo, a->positions[3 * v + k]);
            hi = fmaxf(hi, a->positions[3 * v + k]);
        }
        assert_true(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(pa, "min"), k)->valuedouble == lo);
        assert_true(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(pa, "max"), k)->valuedouble == hi);
    }
    cJSON_Delete(root);
    free(file);

    b = import_ok(path);
    assert_int_equal(b->vertex_count, a->vertex_count);
    assert_int_equal(b->triangle_count, a->triangle_count);
    assert_int_equal(b->uv_set_count, a->uv_set_count);
    assert_memory_equal(b->positions, a->positions, 3 * sizeof(float) * a->vertex_count);
    assert_non_null(b->normals);
    assert_memory_equal(b->normals, a->normals, 3 * sizeof(float) * a->vertex_count);
    assert_memory_equal(b->uv[0], a->uv[0], 2 * sizeof(float) * a->vertex_count);
    assert_memory_equal(b->indices, a->indices, 3 * sizeof(uint32_t) * a->triangle_count);
    assert_int_equal(b->material_count, a->material_count);
    for (uint32_t i = 0; i < a->material_count; i++)
        assert_memory_equal(b->materials[i].base_color, a->materials[i].base_color,
                            sizeof a->materials[i].base_color);
    bake_mesh_free(a);
    bake_mesh_free(b);
    remove(path);
}

int main(void)
{
    g_dir = tu_tempdir();
    if (!g_dir)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strip),
        cmocka_unit_test(test_fan),
        cmocka_unit_test(test_non_indexed),
        cmocka_unit_test(test_sparse),
        cmocka_unit_test(test_transform),
        cmocka_unit_test(test_nonuniform_scale),
        cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_node_cycle),
        cmocka_unit_test(test_scene_choice),
        cmocka_unit_test(test_attribute_union),
        cmocka_unit_test(test_partial_texcoord),
        cmocka_unit_test(test_lines_unsupported),
        cmocka_unit_test(test_accessor_past_end),
        cmocka_unit_test(test_index_out_of_range),
        cmocka_unit_test(test_data_uri),
        cmocka_unit_test(test_missing_image),
        cmocka_unit_test(test_export_round_trip),
    };
    int r = cmocka_run_group_tests(tests, NULL, NULL);
    rmdir(g_dir);
    free(g_dir);
    return r;
}
