/* test_import_memory.c — bake_import_memory(): meshes held in bytes, their
 * referenced files served by a resolver from memory (no file is written or
 * read for those), a resolver that refuses, none at all, and the path
 * import's resolver still confining references to the asset's folder.
 * Expected numbers come from the bytes written here. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bake/bake.h"

/* One triangle, as a glTF buffer holds it. */
static const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

/* --- a resolver over a table in memory, recording what it is asked ---------- */

typedef struct served {
    const char *base, *uri; /* the request it answers */
    const void *data;
    size_t size;
    const char *path;       /* bake_import_file.path, or NULL */
} served;

typedef struct request {
    char uri[64], base[64], referrer[64], what[32];
    int check_only;
} request;

typedef struct table {
    const served *files;
    int count;
    bake_result refuse;     /* != BAKE_OK: answer every read with it */
    int refuse_silently;    /* ... without a message */
    request asked[8];
    int asks, releases;
    int handles_ok;         /* every release got a handle read gave out */
} table;

static bake_result table_read(void *user, const bake_import_ref *ref, bake_import_file *file,
                              bake_error *err)
{
    table *t = user;
    assert_true(t->asks < 8);
    request *q = &t->asked[t->asks++];
    snprintf(q->uri, sizeof q->uri, "%s", ref->uri);
    snprintf(q->base, sizeof q->base, "%s", ref->base);
    snprintf(q->referrer, sizeof q->referrer, "%s", ref->referrer);
    snprintf(q->what, sizeof q->what, "%s", ref->what);
    q->check_only = ref->check_only;
    if (t->refuse != BAKE_OK) {
        if (!t->refuse_silently) {
            err->code = t->refuse;
            snprintf(err->message, sizeof err->message, "%s: %s: refused by the test's rule",
                     ref->referrer, ref->uri);
        }
        return t->refuse;
    }
    for (int i = 0; i < t->count; i++)
        if (!strcmp(t->files[i].base, ref->base) && !strcmp(t->files[i].uri, ref->uri)) {
            if (ref->check_only)
                return BAKE_OK;
            file->data = t->files[i].data;
            file->size = t->files[i].size;
            file->path = t->files[i].path;
            file->handle = (void *)(uintptr_t)(i + 1); /* which entry */
            return BAKE_OK;
        }
    err->code = BAKE_ERR_IO;
    snprintf(err->message, sizeof err->message, "%s: %s: not in the table", ref->referrer,
             ref->uri);
    return BAKE_ERR_IO;
}

static void table_release(void *user, bake_import_file *file)
{
    table *t = user;
    t->releases++;
    uintptr_t h = (uintptr_t)file->handle;
    t->handles_ok &= h >= 1 && h <= (uintptr_t)t->count;
}

static table table_of(const served *files, int count, bake_result refuse)
{
    table t;
    memset(&t, 0, sizeof t);
    t.files = files;
    t.count = count;
    t.refuse = refuse;
    t.handles_ok = 1;
    return t;
}

static bake_import_resolver resolver_of(table *t)
{
    bake_import_resolver r = {table_read, table_release, t};
    return r;
}

/* --- inputs ------------------------------------------------------------------ */

/* A .gltf with its buffer in "tri.bin" (and, with image, an image "tex a.png"). */
static char *gltf_text(int image)
{
    static char s[1024];
    snprintf(s, sizeof s,
             "{\"asset\":{\"version\":\"2.0\"},"
             "\"buffers\":[{\"uri\":\"tri.bin\",\"byteLength\":36}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
             "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
             "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
             "%s"
             "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}",
             image ? "\"images\":[{\"uri\":\"tex%20a.png\"}]," : "");
    return s;
}

/* The same triangle as a GLB with its buffer in the BIN chunk. */
static size_t glb_bytes(uint8_t *out, size_t cap)
{
    const char *json = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36}],"
                       "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
                       "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
                       "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],"
                       "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
                       "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}";
    uint32_t jl = (uint32_t)strlen(json), jp = (jl + 3) & ~3u, bl = sizeof tri;
    uint32_t total = 12 + 8 + jp + 8 + bl;
    assert_true(total <= cap);
    uint32_t head[5] = {0x46546C67u, 2, total, jp, 0x4E4F534Au};
    memcpy(out, head, sizeof head);
    memcpy(out + 20, json, jl);
    memset(out + 20 + jl, ' ', jp - jl);
    uint32_t bin[2] = {bl, 0x004E4942u};
    memcpy(out + 20 + jp, bin, sizeof bin);
    memcpy(out + 28 + jp, tri, bl);
    return total;
}

static void expect_triangle(const bake_mesh *m)
{
    assert_int_equal(m->triangle_count, 1);
    assert_int_equal(m->vertex_count, 3);
    for (uint32_t c = 0; c < 3; c++)
        for (int k = 0; k < 3; k++)
            assert_float_equal(m->positions[3 * m->indices[c] + k], tri[3 * c + k], 0);
}

static void expect_asked(const request *q, const char *uri, const char *base,
                         const char *referrer, const char *what, int check_only)
{
    assert_string_equal(q->uri, uri);
    assert_string_equal(q->base, base);
    assert_string_equal(q->referrer, referrer);
    assert_string_equal(q->what, what);
    assert_int_equal(q->check_only, check_only);
}

/* --- tests ---------------------------------------------------------------------- */

/* A .gltf and its buffer from memory: the resolver is asked for the decoded
 * uri relative to the mesh, each read is released, the mesh keeps none of the
 * bytes, and the buffer is recorded as a file the mesh depends on. */
static void test_gltf_served_from_memory(void **state)
{
    (void)state;
    float bin[9];
    memcpy(bin, tri, sizeof bin);
    const served files[] = {{"", "tri.bin", bin, sizeof bin, NULL}};
    table t = table_of(files, 1, BAKE_OK);
    bake_import_resolver r = resolver_of(&t);
    char *text = strdup(gltf_text(1));
    bake_mesh *m = NULL;
    bake_error err;
    /* a folder that does not exist: a file read would fail */
    assert_int_equal(bake_import_memory(text, strlen(text), "no-such-folder/scene.gltf", NULL, &r,
                                        &m, &err),
                     BAKE_OK);
    memset(text, '#', strlen(text)); /* the bytes are not kept */
    memset(bin, 0xAB, sizeof bin);
    free(text);
    expect_triangle(m);
    assert_int_equal(t.asks, 2);
    expect_asked(&t.asked[0], "tri.bin", "", "scene.gltf", "buffer uri", 0);
    expect_asked(&t.asked[1], "tex a.png", "", "scene.gltf", "image 0 uri", 0);
    assert_int_equal(t.releases, 1); /* the buffer; the image was not served */
    assert_true(t.handles_ok);
    assert_int_equal(m->image_count, 1);
    assert_int_equal(m->images[0].width, 0); /* missing: kept with width 0 */
    assert_string_equal(m->images[0].uri, "tex%20a.png");
    assert_int_equal(m->file_count, 1);
    assert_string_equal(m->files[0], "tri.bin"); /* base + uri */
    assert_string_equal(m->source, "no-such-folder/scene.gltf");
    bake_mesh_free(m);

    /* the resolver's own name for the file is what the mesh records */
    const served named[] = {{"", "tri.bin", tri, sizeof tri, "served/tri.bin"}};
    table t2 = table_of(named, 1, BAKE_OK);
    r = resolver_of(&t2);
    text = gltf_text(0);
    assert_int_equal(bake_import_memory(text, strlen(text), "scene.gltf", NULL, &r, &m, &err),
                     BAKE_OK);
    assert_int_equal(m->file_count, 1);
    assert_string_equal(m->files[0], "served/tri.bin");
    assert_int_equal(t2.releases, 1);
    bake_mesh_free(m);
}

/* Without a resolver no file is read: a GLB imports, a .gltf whose buffer is a
 * file fails as a missing input, naming the reference. */
static void test_no_resolver(void **state)
{
    (void)state;
    uint8_t glb[2048];
    size_t n = glb_bytes(glb, sizeof glb);
    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_import_memory(glb, n, "tri.glb", NULL, NULL, &m, &err), BAKE_OK);
    expect_triangle(m);
    assert_int_equal(m->file_count, 0);
    bake_mesh_free(m);

    const char *text = gltf_text(0);
    assert_int_equal(bake_import_memory(text, strlen(text), "scene.gltf", NULL, NULL, &m, &err),
                     BAKE_ERR_IO);
    assert_null(m);
    assert_non_null(strstr(err.message, "scene.gltf"));
    assert_non_null(strstr(err.message, "\"tri.bin\""));
    assert_non_null(strstr(err.message, "without a resolver"));

    /* the name picks the format: these bytes are no OBJ */
    assert_int_equal(bake_import_memory(glb, n, "tri.glb.txt", NULL, NULL, &m, &err),
                     BAKE_ERR_UNSUPPORTED);
    assert_int_equal(bake_import_memory(glb, 0, "tri.glb", NULL, NULL, &m, &err), BAKE_ERR_EMPTY);
}

/* A GLB whose JSON chunk is padded with zeros and which carries a chunk of an
 * unknown type after BIN (both allowed) imports as the plain one does. */
static void test_glb_not_canonical(void **state)
{
    (void)state;
    uint8_t glb[2048], odd[2048];
    size_t n = glb_bytes(glb, sizeof glb);
    uint32_t jl;
    memcpy(&jl, glb + 12, 4);
    const char *json = (const char *)glb + 20;
    size_t used = jl;
    while (used > 0 && json[used - 1] == ' ')
        used--;
    used = (used + 3) & ~(size_t)3; /* the text and its spaces to a multiple of 4 */
    /* JSON: that, then 4 zero bytes */
    uint32_t jp = (uint32_t)(used + 4);
    memcpy(odd, glb, 20);
    memcpy(odd + 12, &jp, 4);
    memcpy(odd + 20, json, used);
    memset(odd + 20 + used, 0, jp - used);
    size_t at = 20 + jp, bin_chunk = n - (20 + jl);
    memcpy(odd + at, glb + 20 + jl, bin_chunk);
    at += bin_chunk;
    const uint32_t extra[3] = {4, 0x54584554u /* "TEXT" */, 0x21212121u};
    memcpy(odd + at, extra, sizeof extra);
    at += sizeof extra;
    uint32_t total = (uint32_t)at;
    memcpy(odd + 8, &total, 4);
    bake_mesh *m = NULL;
    bake_error err;
    bake_result r = bake_import_memory(odd, at, "odd.glb", NULL, NULL, &m, &err);
    if (r != BAKE_OK)
        fail_msg("odd.glb: %s", err.message);
    expect_triangle(m);
    bake_mesh_free(m);
}

/* A GLB buffer longer than its BIN chunk is refused as malformed, naming the
 * sizes; one exactly as long as the chunk imports. */
static void test_glb_bin_too_short(void **state)
{
    (void)state;
    uint8_t glb[2048];
    size_t n = glb_bytes(glb, sizeof glb);
    bake_mesh *m = NULL;
    bake_error err;
    const char *key = "\"buffers\":[{\"byteLength\":36}";
    uint8_t *len = NULL;
    const size_t kl = strlen(key);
    for (size_t i = 20; i + kl <= n && !len; i++)
        if (memcmp(glb + i, key, kl) == 0)
            len = glb + i + kl - 3; /* the "36" */
    assert_non_null(len);
    memcpy(len, "40", 2);
    assert_int_equal(bake_import_memory(glb, n, "long.glb", NULL, NULL, &m, &err), BAKE_ERR_FORMAT);
    assert_null(m);
    assert_non_null(strstr(err.message, "byteLength 40 is more than the GLB's BIN chunk (36 bytes)"));
    memcpy(len, "36", 2);
    assert_int_equal(bake_import_memory(glb, n, "long.glb", NULL, NULL, &m, &err), BAKE_OK);
    expect_triangle(m);
    bake_mesh_free(m);
}

/* A resolver that refuses fails the import with its code and its message; one
 * that fails without a message gets one naming the reference; a served empty
 * file is refused as empty. */
static void test_refusing_resolver(void **state)
{
    (void)state;
    const char *text = gltf_text(0);
    table t = table_of(NULL, 0, BAKE_ERR_DATA);
    bake_import_resolver r = resolver_of(&t);
    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_import_memory(text, strlen(text), "scene.gltf", NULL, &r, &m, &err),
                     BAKE_ERR_DATA);
    assert_null(m);
    assert_non_null(strstr(err.message, "refused by the test's rule"));
    assert_int_equal(t.releases, 0);

    const char *obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    t.asks = 0;
    assert_int_equal(bake_import_memory(obj, strlen(obj), "a.obj", NULL, &r, &m, &err),
                     BAKE_ERR_DATA);
    assert_int_equal(t.asks, 1);
    expect_asked(&t.asked[0], "m.mtl", "", "a.obj", "mtllib", 0);
    assert_non_null(strstr(err.message, "refused by the test's rule"));

    t.refuse = BAKE_ERR_NOMEM;
    t.refuse_silently = 1;
    assert_int_equal(bake_import_memory(text, strlen(text), "scene.gltf", NULL, &r, &m, &err),
                     BAKE_ERR_NOMEM);
    assert_non_null(strstr(err.message, "scene.gltf: buffer uri \"tri.bin\": not read"));

    const served empty[] = {{"", "tri.bin", tri, 0, NULL}};
    table t2 = table_of(empty, 1, BAKE_OK);
    r = resolver_of(&t2);
    assert_int_equal(bake_import_memory(text, strlen(text), "scene.gltf", NULL, &r, &m, &err),
                     BAKE_ERR_EMPTY);
    assert_non_null(strstr(err.message, "is empty"));
    assert_int_equal(t2.releases, 1); /* handed back all the same */
}

/* An OBJ whose .mtl lies in a subfolder: the .mtl is asked for relative to the
 * OBJ, its map_Kd relative to the .mtl's folder, named by the .mtl. */
static void test_obj_mtl_from_memory(void **state)
{
    (void)state;
    const char *obj = "mtllib mats/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                      "vt 0 0\nvt 1 0\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3\n";
    const char *mtl = "newmtl red\nKd 0.25 0.5 0.75\nmap_Kd tex.png\n";
    const served files[] = {{"", "mats/m.mtl", mtl, strlen(mtl), NULL}};
    table t = table_of(files, 1, BAKE_OK);
    bake_import_resolver r = resolver_of(&t);
    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_import_memory(obj, strlen(obj), "scene.obj", NULL, &r, &m, &err),
                     BAKE_OK);
    assert_int_equal(m->triangle_count, 1);
    assert_int_equal(t.asks, 2);
    expect_asked(&t.asked[0], "mats/m.mtl", "", "scene.obj", "mtllib", 0);
    expect_asked(&t.asked[1], "tex.png", "mats/", "m.mtl", "map_Kd", 0);
    assert_int_equal(t.releases, 1);
    assert_int_equal(m->material_count, 1);
    const float kd[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    for (int k = 0; k < 4; k++)
        assert_float_equal(m->materials[0].base_color[k], kd[k], 0);
    assert_int_equal(m->image_count, 1);
    assert_int_equal(m->images[0].width, 0);
    assert_int_equal(m->file_count, 1);
    assert_string_equal(m->files[0], "mats/m.mtl");
    bake_mesh_free(m);

    /* skip_images: the image is only checked, never read */
    bake_import_desc d = {0};
    d.skip_images = 1;
    t.asks = t.releases = 0;
    assert_int_equal(bake_import_memory(obj, strlen(obj), "scene.obj", &d, &r, &m, &err), BAKE_OK);
    assert_int_equal(t.asks, 2);
    expect_asked(&t.asked[1], "tex.png", "mats/", "m.mtl", "map_Kd", 1);
    assert_int_equal(t.releases, 1);
    bake_mesh_free(m);
}

/* PLY, OFF (its header's N flag: normals per vertex) and STL from memory, with
 * the numbers their text gives. */
static void test_poly_formats_from_memory(void **state)
{
    (void)state;
    const char *off = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    const char *ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const char *stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                      "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    const char *texts[] = {off, ply, stl};
    const char *names[] = {"t.off", "t.ply", "t.stl"};
    for (int i = 0; i < 3; i++) {
        bake_mesh *m = NULL;
        bake_error err;
        bake_result r = bake_import_memory(texts[i], strlen(texts[i]), names[i], NULL, NULL, &m,
                                           &err);
        if (r != BAKE_OK)
            fail_msg("%s: %s", names[i], err.message);
        expect_triangle(m);
        if (i == 0) {
            assert_non_null(m->normals);
            for (uint32_t v = 0; v < 3; v++)
                for (int k = 0; k < 3; k++)
                    assert_float_equal(m->normals[3 * v + k], k == 2 ? 1.0f : 0.0f, 0);
        }
        bake_mesh_free(m);
    }
}

/* The path import's resolver: a reference into a sibling folder whose name
 * extends the asset's (assets -> assets2) is refused though the file is there
 * and holds a valid buffer; the same bytes from memory, with a resolver that
 * serves it, import (the rule is the resolver's, not the importer's). */
static void test_default_resolver_confines(void **state)
{
    (void)state;
    char root[PATH_MAX], dir[PATH_MAX + 16], sib[PATH_MAX + 16], path[PATH_MAX + 32];
    snprintf(root, sizeof root, "%s/furbake-memory-XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    assert_non_null(mkdtemp(root));
    snprintf(dir, sizeof dir, "%s/assets", root);
    snprintf(sib, sizeof sib, "%s/assets2", root);
    assert_int_equal(mkdir(dir, 0700), 0);
    assert_int_equal(mkdir(sib, 0700), 0);
    char text[1024];
    snprintf(text, sizeof text, "%s", gltf_text(0));
    char *u = strstr(text, "tri.bin");
    memmove(u + 11, u, strlen(u) + 1);
    memcpy(u, "../assets2/", 11);
    char bin_path[PATH_MAX + 32];
    snprintf(bin_path, sizeof bin_path, "%s/tri.bin", sib);
    FILE *f = fopen(bin_path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(tri, 1, sizeof tri, f), sizeof tri);
    fclose(f);
    snprintf(path, sizeof path, "%s/m.gltf", dir);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    fclose(f);

    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_import(path, NULL, &m, &err), BAKE_ERR_DATA);
    assert_null(m);
    assert_non_null(strstr(err.message, "leads outside the asset's folder"));

    const served files[] = {{"", "../assets2/tri.bin", tri, sizeof tri, NULL}};
    table t = table_of(files, 1, BAKE_OK);
    bake_import_resolver r = resolver_of(&t);
    assert_int_equal(bake_import_memory(text, strlen(text), path, NULL, &r, &m, &err), BAKE_OK);
    expect_triangle(m);
    bake_mesh_free(m);

    unlink(bin_path);
    unlink(path);
    rmdir(sib);
    rmdir(dir);
    rmdir(root);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gltf_served_from_memory),
        cmocka_unit_test(test_no_resolver),
        cmocka_unit_test(test_glb_not_canonical),
        cmocka_unit_test(test_glb_bin_too_short),
        cmocka_unit_test(test_refusing_resolver),
        cmocka_unit_test(test_obj_mtl_from_memory),
        cmocka_unit_test(test_poly_formats_from_memory),
        cmocka_unit_test(test_default_resolver_confines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
