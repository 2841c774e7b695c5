/* test_bake.c — bake_asset(): round trip, determinism, refusal, fix-tiles, corruption, the
 * image library loaded only when an image is read or written. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <link.h>
#include <sys/stat.h>

#include "bake/bake.h"
#include "bake/asset.h"
#include "bake/image.h"
#include "fur/fur.h"
#include "testutil.h"

static char work[1024];

static const char *path_in(const char *name)
{
    static char buf[4][1200];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", work, name);
    return buf[k];
}

static bake_mesh *sphere(uint32_t segments)
{
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = segments};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    return m;
}

static bake_desc small_desc(void)
{
    bake_desc d = {0};
    d.hair.size = 128;
    d.hair.seed = 7;
    d.hair.taper = 0.5;
    return d;
}

/* Bake, read back: every chunk holds what the bake had in memory. */
static void test_round_trip(void **state)
{
    (void)state;
    bake_mesh *m = sphere(24);
    bake_desc d = small_desc();
    bake_stats st;
    bake_error err = {0};
    bake_report *rep = NULL;
    assert_int_equal(bake_asset(m, &d, path_in("sphere.fur"), &rep, &st, &err), BAKE_OK);
    assert_non_null(rep);
    assert_false(rep->failed);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    assert_int_equal(fur_open_file(path_in("sphere.fur"), &a, &ferr), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    const fur_params *p = v->params;
    assert_int_equal(p->vertex_count, m->vertex_count);
    assert_int_equal(p->triangle_count, m->triangle_count);
    assert_memory_equal(v->positions, m->positions, 12ull * m->vertex_count);
    assert_memory_equal(v->normals, m->normals, 12ull * m->vertex_count);
    assert_memory_equal(v->tangents, m->tangents, 16ull * m->vertex_count);
    assert_memory_equal(v->fur_uv, m->uv[0], 8ull * m->vertex_count);
    assert_memory_equal(v->triangles, m->indices, 12ull * m->triangle_count);
    assert_int_equal(p->fin_segments, 4);
    assert_int_equal(p->edge_count, st.edges);
    assert_int_equal(p->fin_count, st.fins);
    /* A closed sphere: no boundary, every edge has two faces and a fin; Euler: E = 3T/2. */
    assert_int_equal(st.boundary_edges, 0);
    assert_int_equal(st.nonmanifold_edges, 0);
    assert_int_equal(p->edge_count, 3 * p->triangle_count / 2);
    assert_int_equal(p->fin_count, p->edge_count);
    for (uint32_t e = 0; e < p->edge_count; e++)
        assert_int_not_equal(v->edges[e].f1, FUR_NO_FACE);
    /* Welded: the sphere's seam column and pole fans collapse: V - E + F = 2. */
    assert_int_equal((int64_t)p->welded_count - (int64_t)p->edge_count + (int64_t)p->triangle_count, 2);
    /* Fin i stands on edge i (no edge is left out), between the corners of its face f0 that
     * lie at the edge's welded ends, v0's first; a closed sphere's fins carry no flags. */
    for (uint32_t i = 0; i < p->fin_count; i++) {
        const fur_fin *f = &v->fins[i];
        const fur_edge *e = &v->edges[f->edge];
        assert_int_equal(f->edge, i);
        assert_int_equal(f->flags, 0);
        assert_int_equal(v->weld[f->va], e->v0);
        assert_int_equal(v->weld[f->vb], e->v1);
        int corners = 0;
        for (int k = 0; k < 3; k++)
            corners += (v->triangles[3 * e->f0 + k] == f->va) + (v->triangles[3 * e->f0 + k] == f->vb);
        assert_int_equal(corners, 2);
    }
    /* 16 bytes a fin (FORMAT.md 2.0), and no VUVM: the mesh's UVs are the fur's. */
    for (uint32_t i = 0; i < fur_asset_chunk_count(a); i++) {
        const fur_chunk_info *c = fur_asset_chunk(a, i);
        if (c->type == FUR_CHUNK_FINS)
            assert_int_equal(c->size, 16ull * p->fin_count);
        assert_int_not_equal(c->type, FUR_CHUNK_VUVM);
    }
    assert_null(v->mesh_uv);
    /* The hair texture: the size asked for, a full mip chain, hairs present. */
    assert_int_equal(v->hair.width, 128);
    assert_int_equal(v->hair.levels, 8);
    size_t hair_texels = 0;
    for (size_t i = 0; i < 128 * 128; i++)
        hair_texels += v->hair.level_data[0][2 * i] > 0;
    assert_true(hair_texels > 128 * 128 / 20);
    assert_int_equal(v->base.width, 128);
    assert_true(st.hairs > 0);
    /* META names the tool and the bake's options. */
    assert_non_null(v->meta);
    char *meta = strndup(v->meta, v->meta_size);
    assert_non_null(strstr(meta, "\"furbake\""));
    assert_non_null(strstr(meta, "\"fin_segments\":4"));
    free(meta);
    fur_close(a);
    bake_report_free(rep);
    bake_mesh_free(m);
}

static void test_deterministic(void **state)
{
    (void)state;
    for (int run = 0; run < 2; run++) {
        bake_mesh *m = sphere(20);
        bake_desc d = small_desc();
        assert_int_equal(bake_asset(m, &d, path_in(run ? "det2.fur" : "det1.fur"), NULL, NULL, NULL), BAKE_OK);
        bake_mesh_free(m);
    }
    size_t n1 = 0, n2 = 0;
    uint8_t *a = test_slurp(path_in("det1.fur"), &n1), *b = test_slurp(path_in("det2.fur"), &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    free(a);
    free(b);
    /* another seed: another hair texture */
    bake_mesh *m = sphere(20);
    bake_desc d = small_desc();
    d.hair.seed = 8;
    assert_int_equal(bake_asset(m, &d, path_in("det3.fur"), NULL, NULL, NULL), BAKE_OK);
    bake_mesh_free(m);
    a = test_slurp(path_in("det1.fur"), &n1);
    b = test_slurp(path_in("det3.fur"), &n2);
    assert_true(n1 != n2 || memcmp(a, b, n1) != 0);
    free(a);
    free(b);
}

/* Two UV quads that overlap: refused with the report, no file written, the old one kept. */
static bake_mesh *overlapping_quads(void)
{
    bake_mesh *m = bake_mesh_create("overlap", 8, 4, BAKE_MESH_NORMALS, 1, 1, 1, 0);
    for (int q = 0; q < 2; q++)
        for (int i = 0; i < 4; i++) {
            int v = 4 * q + i;
            float x = (float)(i == 1 || i == 2), y = (float)(i >= 2);
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = (float)q;
            m->normals[3 * v] = m->normals[3 * v + 1] = 0;
            m->normals[3 * v + 2] = 1;
            m->uv[0][2 * v] = 0.5f * x + 0.25f * (float)q;
            m->uv[0][2 * v + 1] = 0.5f * y + 0.125f * (float)q;
        }
    const uint32_t I[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    memcpy(m->indices, I, sizeof I);
    m->primitives[0].triangle_count = 4;
    return m;
}

static void test_refuses_invalid(void **state)
{
    (void)state;
    const char *out = path_in("refused.fur");
    FILE *f = fopen(out, "wb");
    fputs("previous", f);
    fclose(f);
    bake_mesh *m = overlapping_quads();
    bake_desc d = small_desc();
    bake_report *rep = NULL;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, out, &rep, NULL, &err), BAKE_ERR_VALIDATION);
    assert_non_null(rep);
    assert_true(rep->failed);
    assert_non_null(bake_report_finding(rep, BAKE_CHECK_UV_OVERLAP));
    assert_non_null(strstr(err.message, "--force"));
    size_t n;
    uint8_t *d0 = test_slurp(out, &n);
    assert_int_equal(n, 8);
    assert_memory_equal(d0, "previous", 8);
    free(d0);
    bake_report_free(rep);
    /* --force bakes it anyway, and META says so. */
    d.force = 1;
    assert_int_equal(bake_asset(m, &d, out, NULL, NULL, &err), BAKE_OK);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
    char *meta = strndup(fur_asset_view(a)->meta, fur_asset_view(a)->meta_size);
    assert_non_null(strstr(meta, "\"forced\":true"));
    free(meta);
    fur_close(a);
    bake_mesh_free(m);
}

/* A NaN position leaves its triangles out of the weld and the edges: even --force
 * refuses it (BAKE_ERR_DATA, naming the first such triangle), and writes nothing. */
static void test_refuses_nonfinite_even_forced(void **state)
{
    (void)state;
    const char *out = path_in("nan.fur");
    remove(out);
    bake_mesh *m = sphere(16);
    /* the first triangle that uses vertex 40 is the one named */
    uint32_t first = UINT32_MAX;
    for (uint32_t t = 0; t < m->triangle_count && first == UINT32_MAX; t++)
        for (int k = 0; k < 3; k++)
            if (m->indices[3 * (size_t)t + k] == 40)
                first = t;
    assert_int_not_equal(first, UINT32_MAX);
    m->positions[3 * 40 + 1] = NAN;
    bake_desc d = small_desc();
    d.force = 1;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, out, NULL, NULL, &err), BAKE_ERR_DATA);
    char want[64];
    snprintf(want, sizeof want, "triangle %u:", first);
    assert_non_null(strstr(err.message, want));
    assert_null(fopen(out, "rb"));
    bake_mesh_free(m);
}

/* A sphere whose UVs sit one tile right and two up: --fix-tiles brings them home,
 * the mesh's own UVs stay in VUVM as read. */
static void test_fix_tiles(void **state)
{
    (void)state;
    bake_mesh *m = sphere(16);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        m->uv[0][2 * v] += 1.0f;
        m->uv[0][2 * v + 1] += 2.0f;
    }
    bake_desc d = small_desc();
    d.fix_tiles = 1;
    bake_stats st;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, path_in("tiles.fur"), NULL, &st, &err), BAKE_OK);
    assert_int_equal(st.fixed_islands, 1);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(path_in("tiles.fur"), &a, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_non_null(v->mesh_uv); /* the UVs differ: VUVM is written */
    for (uint32_t i = 0; i < v->params->vertex_count; i++) {
        assert_true(v->fur_uv[2 * i] >= 0.0f && v->fur_uv[2 * i] <= 1.0f);
        assert_true(v->fur_uv[2 * i + 1] >= 0.0f && v->fur_uv[2 * i + 1] <= 1.0f);
        assert_true(fabsf(v->mesh_uv[2 * i] - v->fur_uv[2 * i] - 1.0f) < 1e-6f);
        assert_true(fabsf(v->mesh_uv[2 * i + 1] - v->fur_uv[2 * i + 1] - 2.0f) < 1e-6f);
    }
    fur_close(a);
    bake_mesh_free(m);
}

/* A real baked asset: truncation, a flipped bit in a chunk, a newer major: each its own error. */
static void test_corrupted_asset(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("det1.fur"), &n);

    fur_asset *a = NULL;
    assert_int_equal(fur_open_memory(d, n / 2, 0, "half", &a, NULL), FUR_ERR_TRUNCATED);
    assert_int_equal(fur_open_memory(d, n, 0, "whole", &a, NULL), FUR_OK);
    uint64_t off = fur_asset_chunk(a, 1)->offset; /* VPOS */
    fur_close(a);
    d[off + 5] ^= 0x10;
    fur_error err = {0};
    assert_int_equal(fur_open_memory(d, n, 0, "flip", &a, &err), FUR_ERR_CHECKSUM);
    assert_non_null(strstr(err.message, "VPOS"));
    d[off + 5] ^= 0x10;
    assert_int_equal(d[8], 2);
    d[8] = 3;
    uint64_t c = fur_checksum(d, 56);
    memcpy(d + 56, &c, 8);
    assert_int_equal(fur_open_memory(d, n, 0, "v3", &a, NULL), FUR_ERR_VERSION);
    free(d);
}

static int find_oiio(struct dl_phdr_info *info, size_t size, void *found)
{
    (void)size;
    if (info->dlpi_name && strstr(info->dlpi_name, "libOpenImageIO"))
        *(int *)found = 1;
    return 0;
}

static int oiio_loaded(void)
{
    int found = 0;
    dl_iterate_phdr(find_oiio, &found);
    return found;
}

/* OpenImageIO (and what it loads) is not part of a process until an image is read or written:
 * a bake without images leaves it out; --write-maps brings it in, and its PNGs read back. Runs
 * first: nothing in this process has touched an image yet. */
static void test_image_library_on_first_use(void **state)
{
    (void)state;
    assert_false(oiio_loaded());
    bake_mesh *m = sphere(12);
    bake_desc d = small_desc();
    assert_int_equal(bake_asset(m, &d, path_in("noimage.fur"), NULL, NULL, NULL), BAKE_OK);
    assert_false(oiio_loaded());
    mkdir(path_in("maps"), 0755);
    d.write_maps_dir = path_in("maps");
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, path_in("maps.fur"), NULL, NULL, &err), BAKE_OK);
    assert_true(oiio_loaded());
    uint32_t w = 0, h = 0;
    uint8_t *rgba = NULL;
    assert_int_equal(bake_image_load(path_in("maps/base.png"), &w, &h, &rgba, &err), BAKE_OK);
    assert_int_equal(w, 128);
    assert_int_equal(h, 128);
    bake_free(rgba);
    bake_mesh_free(m);
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "bake-work");
    char cmd[2200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    if (system(cmd) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_image_library_on_first_use),
        cmocka_unit_test(test_round_trip),      cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_refuses_invalid), cmocka_unit_test(test_fix_tiles),
        cmocka_unit_test(test_corrupted_asset), cmocka_unit_test(test_refuses_nonfinite_even_forced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
