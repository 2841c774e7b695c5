/* test_bake_frames.c — the bake writes normals and tangents as the asset promises them
 * (FORMAT.md "VNRM", "VTAN": unit length within 1e-3, w = ±1) even when the source's
 * are not: zero, unnormalised, w of another value. The source is a flat grid in z = 0
 * made here, with normals (0, 0, 1) and tangents (1, 0, 0, 1) of its own, a few of them
 * broken; the expected repairs are worked out by hand from the grid's plane. Also the
 * hair parameters: a value that is positive in double but not as f32 is refused at
 * bake time, not written as an asset the reader refuses. */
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
#include <sys/stat.h>

#include "bake/asset.h"
#include "bake/mesh.h"
#include "bake/primitives.h"
#include "fur/fur.h"
#include "testutil.h"

static char work[1024];
static char out[1200];

#define N 8 /* N x N quads, (N + 1)^2 vertices */
#define VERT(i, j) ((uint32_t)((j) * (N + 1) + (i)))

static bake_mesh *grid(void)
{
    bake_mesh *m = bake_mesh_create("grid", (N + 1) * (N + 1), 2 * N * N, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS,
                                    1, 1, 1, 0);
    assert_non_null(m);
    m->uv_set_count = 1;
    for (uint32_t j = 0; j <= N; j++)
        for (uint32_t i = 0; i <= N; i++) {
            const uint32_t v = VERT(i, j);
            const float x = (float)i / N, y = (float)j / N;
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = 0;
            /* every component written: bake_mesh_create's arrays are not zeroed (its comment
             * says they are; under ASan they hold 0xbe bytes) */
            const float n[3] = {0, 0, 1}, t[4] = {1, 0, 0, 1};
            memcpy(&m->normals[3 * v], n, sizeof n);
            memcpy(&m->tangents[4 * v], t, sizeof t);
            m->uv[0][2 * v] = x;
            m->uv[0][2 * v + 1] = y;
        }
    uint32_t t = 0;
    for (uint32_t j = 0; j < N; j++)
        for (uint32_t i = 0; i < N; i++) {
            const uint32_t q[6] = {VERT(i, j), VERT(i + 1, j), VERT(i + 1, j + 1),
                                   VERT(i, j), VERT(i + 1, j + 1), VERT(i, j + 1)};
            memcpy(&m->indices[3 * t], q, sizeof q); /* counter-clockwise seen from +z */
            t += 2;
        }
    return m;
}

static bake_desc desc(void)
{
    bake_desc d = {0};
    d.hair.size = 64;
    d.hair.seed = 3;
    return d;
}

/* The asset's vertex at grid position (i, j), found by its position. */
static uint32_t find(const fur_view *v, uint32_t i, uint32_t j)
{
    for (uint32_t k = 0; k < v->params->vertex_count; k++)
        if (v->positions[3 * k] == (float)i / N && v->positions[3 * k + 1] == (float)j / N)
            return k;
    fail_msg("vertex (%u, %u) not in the asset", i, j);
    return 0;
}

static void near3(const float *got, float x, float y, float z, const char *what)
{
    if (fabsf(got[0] - x) > 1e-6f || fabsf(got[1] - y) > 1e-6f || fabsf(got[2] - z) > 1e-6f)
        fail_msg("%s: (%g %g %g), expected (%g %g %g)", what, (double)got[0], (double)got[1], (double)got[2],
                 (double)x, (double)y, (double)z);
}

static void test_repairs(void **state)
{
    (void)state;
    bake_mesh *m = grid();
    float *n = m->normals, *t = m->tangents;
    memset(&n[3 * VERT(3, 3)], 0, 3 * sizeof *n);         /* zero: the plane's normal, +z */
    n[3 * VERT(4, 4) + 2] = 5.0f;                          /* (0, 0, 5) */
    n[3 * VERT(2, 5) + 1] = 0.66f;                         /* (0, .66, .88) = 1.1 (0, .6, .8) */
    n[3 * VERT(2, 5) + 2] = 0.88f;
    n[3 * VERT(5, 2) + 2] = 1.0015f;                       /* just outside 1e-3 */
    memset(&t[4 * VERT(1, 1)], 0, 3 * sizeof *t);         /* zero xyz: perpendicular to +z */
    t[4 * VERT(6, 6) + 3] = 0.3f;                          /* w: its sign */
    t[4 * VERT(6, 5) + 3] = -7.0f;
    t[4 * VERT(6, 4) + 3] = 0.0f;                          /* w without a sign: +1 */
    t[4 * VERT(5, 5)] = 2.0f;                              /* (2, 0, 0) */
    n[3 * VERT(0, 0) + 2] = 1.0005f;                       /* within 1e-3: written as it is */
    snprintf(out, sizeof out, "%s/repaired.fur", work);
    bake_desc d = desc();
    bake_error err = {0};
    if (bake_asset(m, &d, out, NULL, NULL, &err) != BAKE_OK)
        fail_msg("bake: %s", err.message);
    bake_mesh_free(m);

    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(out, &a, &ferr) != FUR_OK)
        fail_msg("the baked asset does not open: %s", ferr.message);
    const fur_view *v = fur_asset_view(a);
    near3(&v->normals[3 * find(v, 3, 3)], 0, 0, 1, "zero normal");
    near3(&v->normals[3 * find(v, 4, 4)], 0, 0, 1, "normal (0, 0, 5)");
    near3(&v->normals[3 * find(v, 2, 5)], 0, 0.6f, 0.8f, "normal 1.1 (0, .6, .8)");
    near3(&v->normals[3 * find(v, 5, 2)], 0, 0, 1, "normal (0, 0, 1.0015)");
    assert_true(v->normals[3 * find(v, 0, 0) + 2] == 1.0005f);
    assert_true(v->normals[3 * find(v, 7, 7) + 2] == 1.0f);
    const float *tz = &v->tangents[4 * find(v, 1, 1)];
    near3(tz, 1, 0, 0, "zero tangent"); /* e_x less its +z part: x is the first axis +z leans on least */
    assert_true(tz[3] == 1.0f);
    assert_true(v->tangents[4 * find(v, 6, 6) + 3] == 1.0f);
    assert_true(v->tangents[4 * find(v, 6, 5) + 3] == -1.0f);
    assert_true(v->tangents[4 * find(v, 6, 4) + 3] == 1.0f);
    near3(&v->tangents[4 * find(v, 5, 5)], 1, 0, 0, "tangent (2, 0, 0)");
    fur_close(a);
}

/* Positive in double, but 0 or infinite as the asset's f32: refused before anything is written. */
static void test_hair_parameters_fit_f32(void **state)
{
    (void)state;
    const struct { double length, radius, density; } bad[] = {
        {1e39, 0, 0}, {0.1, 1e-50, 100}, {0.1, 0.01, 1e-50}, {0.1, 0.01, 1e40},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        bake_mesh *m = grid();
        bake_desc d = desc();
        d.hair.length = bad[i].length;
        d.hair.radius = bad[i].radius;
        d.hair.density = bad[i].density;
        snprintf(out, sizeof out, "%s/f32-%zu.fur", work, i);
        remove(out);
        bake_error err = {0};
        bake_result r = bake_asset(m, &d, out, NULL, NULL, &err);
        bake_mesh_free(m);
        if (r != BAKE_ERR_ARGUMENT)
            fail_msg("case %zu: result %d (%s), expected BAKE_ERR_ARGUMENT", i, (int)r, err.message);
        struct stat sb;
        assert_int_not_equal(stat(out, &sb), 0);
    }
}

static double angle_deg(const float *a, const float *b)
{
    double c = (a[0] * (double)b[0] + a[1] * (double)b[1] + a[2] * (double)b[2]) /
               sqrt((a[0] * (double)a[0] + a[1] * (double)a[1] + a[2] * (double)a[2]) *
                    (b[0] * (double)b[0] + b[1] * (double)b[1] + b[2] * (double)b[2]));
    return acos(c > 1 ? 1 : c) * 180 / 3.14159265358979;
}

/* Compact vertices (FORMAT.md "Compact vertex chunks", 2.3): a sphere baked with f32 and with
 * octahedral VNRM and VTAN reads back the same frames within 0.003 degrees (16-bit octahedral
 * steps of 1/32767 over an octant's diagonal of length 1: at most about 0.0025 degrees) and the
 * same tangent signs; the chunks are 4 and 8 bytes a vertex. A compact VTAN whose w is 2 or whose
 * reserved i16 is set is refused, naming the vertex. Red with the decoder's octahedral fold left
 * out (the lower hemisphere's normals come out mirrored). */
static void test_compact_vertices(void **state)
{
    (void)state;
    char path[2][1200];
    fur_asset *a[2] = {NULL, NULL};
    for (int c = 0; c < 2; c++) {
        bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = 24};
        bake_mesh *m = NULL;
        assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
        snprintf(path[c], sizeof path[c], "%s/%s.fur", work, c ? "compact" : "f32");
        bake_desc d = desc();
        d.compact_vertices = c;
        bake_error err = {0};
        if (bake_asset(m, &d, path[c], NULL, NULL, &err) != BAKE_OK)
            fail_msg("bake: %s", err.message);
        bake_mesh_free(m);
        fur_error ferr = {0};
        if (fur_open_file(path[c], &a[c], &ferr) != FUR_OK)
            fail_msg("%s: %s", path[c], ferr.message);
    }
    const fur_view *f = fur_asset_view(a[0]), *k = fur_asset_view(a[1]);
    const uint32_t V = f->params->vertex_count;
    assert_int_equal(k->params->vertex_count, V);
    for (uint32_t i = 0; i < fur_asset_chunk_count(a[1]); i++) {
        const fur_chunk_info *ci = fur_asset_chunk(a[1], i);
        if (ci->type == FUR_CHUNK_VNRM)
            assert_int_equal(ci->size, 4ull * V);
        if (ci->type == FUR_CHUNK_VTAN)
            assert_int_equal(ci->size, 8ull * V);
    }
    double worst_n = 0, worst_t = 0;
    for (uint32_t i = 0; i < V; i++) {
        worst_n = fmax(worst_n, angle_deg(&f->normals[3 * i], &k->normals[3 * i]));
        worst_t = fmax(worst_t, angle_deg(&f->tangents[4 * i], &k->tangents[4 * i]));
        assert_true(f->tangents[4 * i + 3] == k->tangents[4 * i + 3]);
    }
    print_message("compact vertices: normals within %.5f deg, tangents within %.5f deg\n", worst_n, worst_t);
    assert_true(worst_n <= 0.003 && worst_t <= 0.003);
    const fur_chunk_info vt = *fur_asset_chunk(a[1], 3);
    assert_int_equal(vt.type, FUR_CHUNK_VTAN);
    fur_close(a[0]);
    fur_close(a[1]);
    /* w 2, then the reserved i16 set, on vertex 5: chunk checksum, table and header resealed */
    size_t n = 0;
    FILE *fp = fopen(path[1], "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    n = (size_t)ftell(fp);
    rewind(fp);
    uint8_t *b = malloc(n);
    assert_true(fread(b, 1, n, fp) == n);
    fclose(fp);
    for (int bad = 0; bad < 2; bad++) {
        int16_t *t = (int16_t *)(void *)(b + vt.offset + 8 * 5);
        t[2] = bad == 0 ? 2 : 1;
        t[3] = bad == 0 ? 0 : 7;
        uint64_t cs = fur_checksum(b + vt.offset, (size_t)vt.size), ts;
        memcpy(b + 64 + 32 * 3 + 24, &cs, 8);
        uint32_t count;
        memcpy(&count, b + 16, 4);
        ts = fur_checksum(b + 64, 32ull * count);
        memcpy(b + 40, &ts, 8);
        uint64_t hs = fur_checksum(b, 56);
        memcpy(b + 56, &hs, 8);
        fur_asset *x = NULL;
        fur_error ferr = {0};
        assert_int_equal(fur_open_memory(b, n, 0, "bad.fur", &x, &ferr), FUR_ERR_LAYOUT);
        print_message("%s\n", ferr.message);
        assert_non_null(strstr(ferr.message, "VTAN"));
        assert_non_null(strstr(ferr.message, "vertex 5"));
        assert_non_null(strstr(ferr.message, bad == 0 ? "w is not" : "reserved"));
    }
    free(b);
}

/* Writes b (n bytes) to path with chunk i's checksum, the table's and the header's made right. */
static void reseal_write(const char *path, uint8_t *b, size_t n, uint32_t i)
{
    uint64_t off, size, c;
    uint32_t count;
    memcpy(&off, b + 64 + 32 * i + 8, 8);
    memcpy(&size, b + 64 + 32 * i + 16, 8);
    memcpy(&count, b + 16, 4);
    c = fur_checksum(b + off, (size_t)size);
    memcpy(b + 64 + 32 * i + 24, &c, 8);
    c = fur_checksum(b + 64, 32ull * count);
    memcpy(b + 40, &c, 8);
    c = fur_checksum(b, 56);
    memcpy(b + 56, &c, 8);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_true(fwrite(b, 1, n, fp) == n);
    fclose(fp);
}

/* The inspection's verdict on path is fur_open_file's, word for word, and names want. */
static void inspect_agrees(const char *path, const char *want)
{
    fur_asset *x = NULL, *y = NULL;
    fur_error e1 = {0}, e2 = {0};
    fur_inspection in;
    fur_result r = fur_open_file(path, &x, &e1);
    fur_close(x);
    assert_int_equal(fur_inspect_file_asset(path, &in, &y, &e2), FUR_OK);
    print_message("%s | %s\n", e1.message, in.verdict_error.message);
    assert_int_equal(in.verdict, r);
    assert_string_equal(in.verdict_error.message, e1.message);
    assert_null(y);
    assert_non_null(strstr(e1.message, want));
    fur_inspection_free(&in);
}

/* fur_inspect_file_asset checks a baked asset's compact VNRM / VTAN and derived fins a block of
 * 2048 at a time without holding them: a whole one gives the same view as fur_open_file less the
 * normals, tangents and fins; broken ones (resealed), each past the first block, are refused with
 * the full reader's verdict and message: a tangent w of 2, an edge whose face f0 has no side on
 * it, two edges out of order. Red with the lean checks' loops stopped after the first block. */
static void test_lean_inspection(void **state)
{
    (void)state;
    char path[1200], bad[1200];
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = 72};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    snprintf(path, sizeof path, "%s/lean.fur", work);
    snprintf(bad, sizeof bad, "%s/lean-bad.fur", work);
    bake_desc d = desc();
    d.compact_vertices = 1;
    bake_error err = {0};
    if (bake_asset(m, &d, path, NULL, NULL, &err) != BAKE_OK)
        fail_msg("bake: %s", err.message);
    bake_mesh_free(m);
    fur_asset *full = NULL, *lean = NULL;
    fur_error ferr = {0};
    fur_inspection in;
    assert_int_equal(fur_open_file(path, &full, &ferr), FUR_OK);
    assert_int_equal(fur_inspect_file_asset(path, &in, &lean, &ferr), FUR_OK);
    assert_int_equal(in.verdict, FUR_OK);
    assert_non_null(lean);
    const fur_view *f = fur_asset_view(full), *l = fur_asset_view(lean);
    const uint32_t V = f->params->vertex_count, E = f->params->edge_count;
    print_message("lean inspection: %u vertices, %u edges\n", V, E);
    assert_true(V > 2048 && E > 2 * 2048);
    assert_memory_equal(l->params, f->params, sizeof *f->params);
    assert_memory_equal(l->triangles, f->triangles, 12ull * f->params->triangle_count);
    assert_memory_equal(l->edges, f->edges, 16ull * E);
    assert_null(l->positions);
    assert_null(l->hair.level_data[0]);
    assert_int_equal(l->hair.width, f->hair.width);
    assert_int_equal(l->hair.levels, f->hair.levels);
    assert_int_equal(l->hair.format, f->hair.format);
    assert_memory_equal(l->hair.level_size, f->hair.level_size, sizeof f->hair.level_size);
    assert_null(l->normals);
    assert_null(l->tangents);
    assert_null(l->fins);
    assert_non_null(f->fins);
    fur_inspection_free(&in);
    uint32_t vtan = 0, edge = 0;
    for (uint32_t i = 0; i < fur_asset_chunk_count(full); i++) {
        vtan = fur_asset_chunk(full, i)->type == FUR_CHUNK_VTAN ? i : vtan;
        edge = fur_asset_chunk(full, i)->type == FUR_CHUNK_EDGE ? i : edge;
    }
    const fur_chunk_info vt = *fur_asset_chunk(full, vtan), ed = *fur_asset_chunk(full, edge);
    assert_int_equal(vt.size, 8ull * V);
    assert_int_equal(ed.size, 16ull * E);
    fur_close(full);
    fur_close(lean);
    size_t n = 0;
    uint8_t *b = test_slurp(path, &n);
    char want[64];
    /* w 2 on vertex V - 3 */
    int16_t *t = (int16_t *)(void *)(b + vt.offset + 8ull * (V - 3));
    const int16_t w = t[2];
    t[2] = 2;
    reseal_write(bad, b, n, vtan);
    snprintf(want, sizeof want, "VTAN: vertex %u: w is not", V - 3);
    inspect_agrees(bad, want);
    t[2] = w;
    reseal_write(bad, b, n, vtan);
    /* edge E - 5 on a face far from it */
    fur_edge *e = (fur_edge *)(void *)(b + ed.offset);
    const fur_edge keep = e[E - 5], keep2 = e[E - 9];
    e[E - 5].f0 = e[0].f0 == e[E - 5].f0 ? e[0].f1 : e[0].f0;
    reseal_write(bad, b, n, edge);
    snprintf(want, sizeof want, "empty, and edge %u has no fin", E - 5);
    inspect_agrees(bad, want);
    e[E - 5] = keep;
    /* edges E - 10 and E - 9 swapped */
    e[E - 9] = e[E - 10];
    e[E - 10] = keep2;
    reseal_write(bad, b, n, edge);
    snprintf(want, sizeof want, "EDGE: edge %u ", E - 9);
    inspect_agrees(bad, want);
    free(b);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_bake_frames WORKDIR\n");
        return 2;
    }
    snprintf(work, sizeof work, "%s", argv[1]);
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repairs),
        cmocka_unit_test(test_hair_parameters_fit_f32),
        cmocka_unit_test(test_compact_vertices),
        cmocka_unit_test(test_lean_inspection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
