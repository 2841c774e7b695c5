/* test_gltf_data.c — the real glTF assets in ../shared/data/gltf.
 *
 * 1. every .gltf/.glb imports, with vertex, triangle and primitive counts
 *    computed from the file's own JSON (node instancing followed here), and
 *    NaN in UV set 0 on exactly the vertices of primitives without TEXCOORD_0;
 * 2. each Draco file decodes to the triangles of its plain twin;
 * 3. images: the external PNG and the GLB-embedded one decode to their
 *    IHDR sizes (data: URI images: test_gltf_synthetic.c, the data has none).
 */
#include "gltf_test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>

#include "bake/bake.h"
#include "testdata.h"

static const char *g_data;

/* --- expected counts, from the JSON alone -------------------------------- */

typedef struct expect {
    uint64_t vertices, triangles, primitives;
    uint64_t uv_primitives;  /* instances with TEXCOORD_0 */
    uint64_t no_uv_vertices; /* vertices of instances without it (NaN in set 0) */
} expect;

static void count_mesh(const cJSON *root, int mesh, expect *e)
{
    const cJSON *meshes = cJSON_GetObjectItemCaseSensitive(root, "meshes");
    const cJSON *accessors = cJSON_GetObjectItemCaseSensitive(root, "accessors");
    const cJSON *prims =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(meshes, mesh), "primitives");
    const cJSON *p;
    cJSON_ArrayForEach(p, prims)
    {
        const cJSON *attrs = cJSON_GetObjectItemCaseSensitive(p, "attributes");
        int pos = tu_int(attrs, "POSITION", -1);
        assert_true(pos >= 0);
        /* Draco primitives: these accessors carry the decoded counts
         * (KHR_draco_mesh_compression), so the same rule applies. */
        uint64_t nv = (uint64_t)tu_int(cJSON_GetArrayItem(accessors, pos), "count", 0);
        int idx = tu_int(p, "indices", -1);
        uint64_t n = idx >= 0 ? (uint64_t)tu_int(cJSON_GetArrayItem(accessors, idx), "count", 0) : nv;
        int mode = tu_int(p, "mode", 4);
        e->vertices += nv;
        e->triangles += mode == 4 ? n / 3 : (n >= 3 ? n - 2 : 0);
        e->primitives++;
        if (tu_int(attrs, "TEXCOORD_0", -1) >= 0)
            e->uv_primitives++;
        else
            e->no_uv_vertices += nv;
    }
}

static void count_node(const cJSON *root, int node, expect *e, int depth)
{
    assert_true(depth < 64);
    const cJSON *n = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "nodes"), node);
    assert_non_null(n);
    int mesh = tu_int(n, "mesh", -1);
    if (mesh >= 0)
        count_mesh(root, mesh, e);
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(n, "children"))
        count_node(root, (int)c->valuedouble, e, depth + 1);
}

static expect expected_counts(const cJSON *root)
{
    expect e = {0, 0, 0, 0, 0};
    const cJSON *scenes = cJSON_GetObjectItemCaseSensitive(root, "scenes");
    if (cJSON_GetArraySize(scenes) == 0) {
        for (int m = 0; m < cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "meshes")); m++)
            count_mesh(root, m, &e);
        return e;
    }
    const cJSON *scene = cJSON_GetArrayItem(scenes, tu_int(root, "scene", 0));
    const cJSON *n;
    cJSON_ArrayForEach(n, cJSON_GetObjectItemCaseSensitive(scene, "nodes"))
        count_node(root, (int)n->valuedouble, &e, 0);
    return e;
}

static int is_gltf_name(const char *n)
{
    size_t l = strlen(n);
    return (l > 5 && strcmp(n + l - 5, ".gltf") == 0) || (l > 4 && strcmp(n + l - 4, ".glb") == 0);
}

static void test_every_asset_imports(void **state)
{
    (void)state;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/gltf", g_data);
    DIR *top = opendir(dir);
    assert_non_null(top);
    int files = 0;
    struct dirent *sub;
    while ((sub = readdir(top))) {
        if (sub->d_name[0] == '.')
            continue;
        char subdir[1300];
        snprintf(subdir, sizeof subdir, "%s/%s", dir, sub->d_name);
        DIR *d = opendir(subdir);
        if (!d)
            continue;
        struct dirent *f;
        while ((f = readdir(d))) {
            if (!is_gltf_name(f->d_name))
                continue;
            char path[1600];
            snprintf(path, sizeof path, "%s/%s", subdir, f->d_name);
            uint8_t *bytes;
            cJSON *root = tu_gltf_json(path, &bytes, NULL, NULL);
            assert_non_null(root);
            expect e = expected_counts(root);
            bake_mesh *m = NULL;
            bake_error err = {0};
            bake_result r = bake_import(path, NULL, &m, &err);
            if (r != BAKE_OK)
                fail_msg("%s: %s", path, err.message);
            printf("  %-48s %6u vertices %6u triangles %2u primitives (expected %llu %llu %llu)\n",
                   f->d_name, m->vertex_count, m->triangle_count, m->primitive_count,
                   (unsigned long long)e.vertices, (unsigned long long)e.triangles,
                   (unsigned long long)e.primitives);
            assert_int_equal(m->vertex_count, e.vertices);
            assert_int_equal(m->source_vertex_count, e.vertices);
            assert_int_equal(m->triangle_count, e.triangles);
            assert_int_equal(m->primitive_count, e.primitives);
            /* TEXCOORD_0 is kept when any instance has it; NaN on the others' vertices
             * (CesiumMilkTruck: its glass and window trim) */
            assert_int_equal(m->uv_set_count >= 1, e.uv_primitives > 0);
            if (m->uv_set_count) {
                uint64_t nan_v = 0;
                for (uint32_t v = 0; v < m->vertex_count; v++)
                    nan_v += isnan(m->uv[0][2 * v]) && isnan(m->uv[0][2 * v + 1]);
                if (e.no_uv_vertices)
                    printf("  %-48s %6llu vertices without TEXCOORD_0 (expected %llu)\n", f->d_name,
                           (unsigned long long)nan_v, (unsigned long long)e.no_uv_vertices);
                assert_int_equal(nan_v, e.no_uv_vertices);
            }
            /* Each primitive's triangles are its own contiguous range. */
            for (uint32_t p = 0; p < m->primitive_count; p++)
                for (uint32_t t = 0; t < m->primitives[p].triangle_count; t++)
                    assert_int_equal(m->triangle_primitive[m->primitives[p].first_triangle + t], p);
            bake_mesh_free(m);
            cJSON_Delete(root);
            free(bytes);
            files++;
        }
        closedir(d);
    }
    closedir(top);
    printf("  %d glTF files imported\n", files);
    assert_true(files >= 2);
}

/* --- Draco twins --------------------------------------------------------- */

typedef struct tri {
    float p[3][3];
    float uv[3][2];
    int used;
} tri;

/* Triangles as corner positions (and first UVs), in their winding order. */
static tri *triangles_of(const bake_mesh *m)
{
    tri *t = calloc(m->triangle_count, sizeof *t);
    for (uint32_t i = 0; i < m->triangle_count; i++)
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->indices[3 * i + k];
            memcpy(t[i].p[k], &m->positions[3 * v], sizeof t[i].p[k]);
            if (m->uv_set_count)
                memcpy(t[i].uv[k], &m->uv[0][2 * v], sizeof t[i].uv[k]);
        }
    return t;
}

/* Largest corner distance (max norm) between a and b with b's corners
 * rotated by rot (same winding, another first corner). */
static double tri_dist(const tri *a, const tri *b, int rot, int uv)
{
    double d = 0;
    for (int k = 0; k < 3; k++) {
        const int kb = (k + rot) % 3;
        if (uv)
            for (int c = 0; c < 2; c++)
                d = fmax(d, fabs((double)a->uv[k][c] - b->uv[kb][c]));
        else
            for (int c = 0; c < 3; c++)
                d = fmax(d, fabs((double)a->p[k][c] - b->p[kb][c]));
    }
    return d;
}

static double diagonal(const bake_mesh *m)
{
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fminf(lo[k], m->positions[3 * v + k]);
            hi[k] = fmaxf(hi[k], m->positions[3 * v + k]);
        }
    return sqrt((double)(hi[0] - lo[0]) * (hi[0] - lo[0]) + (double)(hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (double)(hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* Every triangle of a has one partner in b with all corners within tol
 * (Draco quantizes positions; the default 11..14 bits of the bounding box
 * stay well inside 1/500 of its diagonal) and UVs within uv_tol. */
static void compare_twins(const char *plain, const char *draco, int with_uv)
{
    char pa[1024], pb[1024];
    snprintf(pa, sizeof pa, "%s/gltf/%s", g_data, plain);
    snprintf(pb, sizeof pb, "%s/gltf/%s", g_data, draco);
    bake_mesh *a = NULL, *b = NULL;
    bake_error err = {0};
    if (bake_import(pa, NULL, &a, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    if (bake_import(pb, NULL, &b, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    assert_int_equal(a->triangle_count, b->triangle_count);
    if (with_uv) {
        assert_true(a->uv_set_count >= 1);
        assert_true(b->uv_set_count >= 1);
    }
    const double diag = diagonal(a);
    assert_true(diag > 0);
    const double tol = diag / 500.0, uv_tol = 1.0 / 500.0;
    tri *ta = triangles_of(a), *tb = triangles_of(b);
    uint32_t matched = 0;
    double worst = 0, worst_uv = 0;
    for (uint32_t i = 0; i < a->triangle_count; i++) {
        for (uint32_t j = 0; j < b->triangle_count; j++) {
            if (tb[j].used)
                continue;
            int rot = 0;
            double d = tol + 1, duv = 0;
            for (int r = 0; r < 3 && d > tol; r++) {
                d = tri_dist(&ta[i], &tb[j], r, 0);
                rot = r;
            }
            if (d > tol)
                continue;
            if (with_uv && (duv = tri_dist(&ta[i], &tb[j], rot, 1)) > uv_tol)
                continue;
            tb[j].used = 1;
            matched++;
            worst = fmax(worst, d);
            worst_uv = fmax(worst_uv, duv);
            break;
        }
    }
    printf("  %s vs %s: %u of %u triangles match (worst position error %.3g = %.2g of the "
           "diagonal, worst UV error %.3g)\n",
           plain, draco, matched, a->triangle_count, worst, worst / diag, worst_uv);
    assert_int_equal(matched, a->triangle_count);
    free(ta);
    free(tb);
    bake_mesh_free(a);
    bake_mesh_free(b);
}

static void test_draco_duck(void **state)
{
    (void)state;
    compare_twins("Duck/Duck.gltf", "Duck/Duck_draco.glb", 1);
}

static void test_draco_box(void **state)
{
    (void)state;
    compare_twins("Box/Box.glb", "Box/Box_Draco.glb", 0);
}

/* --- images -------------------------------------------------------------- */

/* A PNG's size from its IHDR chunk (PNG spec §11.2.2), read here. */
static void png_size(const uint8_t *png, size_t n, uint32_t *w, uint32_t *h)
{
    assert_true(n >= 24);
    assert_memory_equal(png, "\x89PNG\r\n\x1a\n", 8);
    assert_memory_equal(png + 12, "IHDR", 4);
    *w = tu_be32(png + 16);
    *h = tu_be32(png + 20);
}

static void test_external_image(void **state)
{
    (void)state;
    char path[1024], png[1024];
    snprintf(path, sizeof path, "%s/gltf/Duck/Duck.gltf", g_data);
    snprintf(png, sizeof png, "%s/gltf/Duck/DuckCM.png", g_data);
    size_t n = 0;
    uint8_t *bytes = tu_read(png, &n);
    assert_non_null(bytes);
    uint32_t w, h;
    png_size(bytes, n, &w, &h);
    free(bytes);
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_import(path, NULL, &m, &err), BAKE_OK);
    assert_int_equal(m->image_count, 1);
    assert_string_equal(m->images[0].uri, "DuckCM.png");
    assert_int_equal(m->images[0].width, w);
    assert_int_equal(m->images[0].height, h);
    assert_non_null(m->images[0].rgba);
    assert_int_equal(m->material_count, 1);
    assert_int_equal(m->materials[0].base_color_image, 0);
    bake_mesh_free(m);

    /* skip_images keeps the reference and decodes nothing. */
    bake_import_desc skip = {.skip_images = 1};
    assert_int_equal(bake_import(path, &skip, &m, &err), BAKE_OK);
    assert_string_equal(m->images[0].uri, "DuckCM.png");
    assert_int_equal(m->images[0].width, 0);
    assert_null(m->images[0].rgba);
    bake_mesh_free(m);
}

static void test_embedded_image(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/gltf/Duck/Duck.glb", g_data);
    uint8_t *file;
    const uint8_t *bin;
    size_t bin_size = 0;
    cJSON *root = tu_gltf_json(path, &file, &bin, &bin_size);
    assert_non_null(root);
    assert_non_null(bin);
    int view = tu_int(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "images"), 0),
                      "bufferView", -1);
    assert_true(view >= 0);
    const cJSON *bv = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "bufferViews"), view);
    size_t off = (size_t)tu_int(bv, "byteOffset", 0), len = (size_t)tu_int(bv, "byteLength", 0);
    assert_true(off + len <= bin_size);
    uint32_t w, h;
    png_size(bin + off, len, &w, &h);
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_import(path, NULL, &m, &err), BAKE_OK);
    assert_int_equal(m->image_count, 1);
    assert_string_equal(m->images[0].uri, "");
    assert_int_equal(m->images[0].width, w);
    assert_int_equal(m->images[0].height, h);
    assert_non_null(m->images[0].rgba);
    bake_mesh_free(m);
    cJSON_Delete(root);
    free(file);
}

int main(void)
{
    TESTDATA_REQUIRE(data);
    g_data = data;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_asset_imports),
        cmocka_unit_test(test_draco_duck),
        cmocka_unit_test(test_draco_box),
        cmocka_unit_test(test_external_image),
        cmocka_unit_test(test_embedded_image),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
