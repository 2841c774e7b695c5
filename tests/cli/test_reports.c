/* test_reports.c — the JSON reports of `validate`, `bake` and `info`, field by field, on meshes
 * whose every answer is computed here by hand (docs/validate-report.md says what each field is).
 *
 * The meshes are squares of side 2 in 3D, each split into two triangles along one diagonal, with
 * UV squares of side 0.25:
 *   overlap.obj: A and B on the same UV square [0.1, 0.35]^2 (B elsewhere in 3D), C on
 *                [0.6, 0.85]^2: the pairs (A0, B0), (A1, B1) overlap wholly (A0 and B1 only
 *                share the diagonal);
 *   gap.obj:     A on [0.1, 0.35]^2, D beside it, GAP texels (at 2048) to its right.
 * Each UV triangle has area 0.25^2 / 2 = 0.03125 and world area 2: stretch 64, texel density
 * 2048 sqrt(0.03125 / 2) = 256 texels per world unit. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <xxhash.h>

#include "cli_run.h"

static const char *furbake_exe;
static const char *work;

#define GAP 10.0 /* texels at 2048 between gap.obj's squares */

static int run(const char *args) { return test_cli_run(furbake_exe, work, args); }
static cJSON *load_json(const char *name) { return test_load_json(work, name); }
static double num(const cJSON *j, const char *path) { return test_json_num(j, path); }

static void near(const cJSON *j, const char *path, double want, double tol)
{
    double got = num(j, path);
    if (!(fabs(got - want) <= tol))
        fail_msg("%s = %.9g, expected %.9g (+- %g)", path, got, want, tol);
}

static const char *str(const cJSON *j, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, key);
    assert_true(cJSON_IsString(x));
    return x->valuestring;
}

/* One square: 3D corner (x, 0, 0) side 2 in the z = 0 plane; UV corner (u, v) side 0.25. */
static void square(FILE *f, int base, double x, double u, double v)
{
    for (int k = 0; k < 4; k++) {
        int dx = k == 1 || k == 2, dy = k >= 2;
        fprintf(f, "v %.9g %.9g 0\nvt %.9g %.9g\n", x + 2 * dx, 2.0 * dy, u + 0.25 * dx, v + 0.25 * dy);
    }
    fprintf(f, "f %d/%d %d/%d %d/%d\n", base + 1, base + 1, base + 2, base + 2, base + 3, base + 3);
    fprintf(f, "f %d/%d %d/%d %d/%d\n", base + 1, base + 1, base + 3, base + 3, base + 4, base + 4);
}

static void write_mesh(const char *name, int overlap)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    square(f, 0, 0, 0.1, 0.1);
    if (overlap) {
        square(f, 4, 5, 0.1, 0.1);
        square(f, 8, 10, 0.6, 0.6);
    } else {
        square(f, 4, 5, 0.35 + GAP / 2048.0, 0.1);
    }
    assert_int_equal(fclose(f), 0);
}

/* The fields every report of these meshes shares: per-triangle stretch and density. */
static void uniform_squares(const cJSON *r, int squares)
{
    near(r, "counts.vertices", 4 * squares, 0);
    near(r, "counts.triangles", 2 * squares, 0);
    const char *zero[] = {"bad_index_triangles", "nonfinite_values", "nonfinite_triangles", "no_uv_triangles",
                          "degenerate_uv_triangles", "degenerate_3d_triangles", "flipped_triangles"};
    for (size_t i = 0; i < sizeof zero / sizeof *zero; i++) {
        char p[128];
        snprintf(p, sizeof p, "stats.data.%s", zero[i]);
        near(r, p, 0, 0);
    }
    near(r, "stats.outside.triangles", 0, 0);
    near(r, "stats.outside.islands", 0, 0);
    near(r, "stats.outside.fixable_islands", 0, 0);
    near(r, "stats.coverage.uv_area", squares * 0.0625, 1e-6);
    const char *sum[] = {"min", "max", "p05", "p50", "p95", "mean"};
    for (size_t i = 0; i < 6; i++) {
        char p[128];
        snprintf(p, sizeof p, "stats.stretch.%s", sum[i]);
        near(r, p, 64, 1e-4);
        snprintf(p, sizeof p, "stats.texel_density.%s", sum[i]);
        near(r, p, 256, 1e-4);
    }
    near(r, "stats.stretch.cv", 0, 1e-6);
    near(r, "stats.texel_density.cv", 0, 1e-6);
    near(r, "stats.world_area", 4.0 * squares, 1e-9);
    /* separate squares: 4 corners each, 5 edges (4 on the border), one component each */
    near(r, "stats.topology.welded_vertices", 4 * squares, 0);
    near(r, "stats.topology.edges", 5 * squares, 0);
    near(r, "stats.topology.boundary_edges", 4 * squares, 0);
    near(r, "stats.topology.nonmanifold_edges", 0, 0);
    near(r, "stats.topology.nonmanifold_vertices", 0, 0);
    near(r, "stats.topology.components", squares, 0);
}

static const cJSON *finding(const cJSON *r, const char *code)
{
    const cJSON *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(r, "findings"))
    if (strcmp(str(f, "code"), code) == 0)
        return f;
    return NULL;
}

static void test_validate_overlap_report(void **state)
{
    (void)state;
    write_mesh("overlap.obj", 1);
    char args[4096];
    snprintf(args, sizeof args, "validate %s/overlap.obj --json %s/overlap.json", work, work);
    assert_int_equal(run(args), 1);
    cJSON *r = load_json("overlap.json");
    assert_string_equal(str(r, "schema"), "furbake.validate/1");
    assert_string_equal(str(r, "result"), "fail");
    near(r, "uv_set", 0, 0);
    near(r, "texture_size", 2048, 0);
    uniform_squares(r, 3);
    /* two pairs of wholly overlapping triangles, four triangles in them, each pair 0.03125 */
    near(r, "stats.overlap.pairs", 2, 0);
    near(r, "stats.overlap.triangles", 4, 0);
    near(r, "stats.overlap.area", 0.0625, 1e-6);
    near(r, "stats.overlap.percent", 100 * 0.0625 / 0.1875, 1e-4);
    /* the union: A = B, and C */
    near(r, "stats.coverage.covered_fraction", 0.125, 1e-6);
    near(r, "stats.coverage.islands", 3, 0);
    const cJSON *f = finding(r, "uv.overlap");
    assert_non_null(f);
    assert_string_equal(str(f, "severity"), "error");
    near(r, "counts.errors", 1, 0);
    cJSON_Delete(r);
}

static void test_validate_gutter_report(void **state)
{
    (void)state;
    write_mesh("gap.obj", 0);
    char args[4096];
    snprintf(args, sizeof args, "validate %s/gap.obj --json %s/gap.json", work, work);
    assert_int_equal(run(args), 0);
    cJSON *r = load_json("gap.json");
    assert_string_equal(str(r, "result"), "pass");
    uniform_squares(r, 2);
    near(r, "stats.overlap.pairs", 0, 0);
    near(r, "stats.overlap.area", 0, 0);
    near(r, "stats.coverage.covered_fraction", 0.125, 1e-6);
    near(r, "stats.coverage.islands", 2, 0);
    /* edge to edge, GAP texels at 2048 (within a float's rounding of the UVs) */
    near(r, "stats.coverage.min_gutter_texels", GAP, 1e-3);
    const cJSON *gi = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(
                                                           cJSON_GetObjectItemCaseSensitive(r, "stats"), "coverage"),
                                                       "gutter_islands");
    assert_int_equal(cJSON_GetArraySize(gi), 2);
    assert_int_equal(cJSON_GetArrayItem(gi, 0)->valueint + cJSON_GetArrayItem(gi, 1)->valueint, 1);
    near(r, "counts.errors", 0, 0);
    cJSON_Delete(r);
}

/* A block-compressed texture chunk's size (FORMAT.md "Textures", 2.3) for a square texture of side n
 * with every level: ceil(side / 4)^2 blocks of block bytes a level, each padded to 16. */
static uint64_t block_chunk_size(uint32_t n, uint32_t block)
{
    uint32_t levels = 1;
    while ((n >> (levels - 1)) > 1)
        levels++;
    uint64_t pos = (32 + 16ull * levels + 15) & ~15ull;
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t b = ((n >> l) + 3) / 4;
        pos = (pos + b * b * block + 15) & ~15ull;
    }
    return pos;
}

static void test_bake_and_info_reports(void **state)
{
    (void)state;
    write_mesh("gap.obj", 0);
    char args[4096], fur[1024];
    snprintf(fur, sizeof fur, "%s/gap.fur", work);
    /* 50 hairs per unit^2 on triangles of area 2: exactly 100 each (the whole part of density x area) */
    snprintf(args, sizeof args, "bake %s/gap.obj -o %s --length 0.1 --density 50 --base-size 64 --json %s/bake.json",
             work, fur, work);
    assert_int_equal(run(args), 0);
    cJSON *b = load_json("bake.json");
    assert_string_equal(str(b, "schema"), "furbake.bake/1");
    assert_string_equal(str(b, "result"), "baked");
    near(b, "counts.vertices", 8, 0);
    near(b, "counts.triangles", 4, 0);
    near(b, "counts.welded_vertices", 8, 0);
    near(b, "counts.edges", 10, 0);
    near(b, "counts.boundary_edges", 8, 0);
    near(b, "counts.nonmanifold_edges", 0, 0);
    near(b, "counts.fins", 10, 0);
    near(b, "counts.split_vertices", 0, 0);
    near(b, "counts.hairs", 400, 0);
    /* radius L/20 = 0.005 spans 1.5 texels at S * 0.125 texels per unit from S = 2400: 4096 */
    near(b, "counts.hair_size", 4096, 0);
    near(b, "counts.base_size", 64, 0);
    struct stat st;
    assert_int_equal(stat(fur, &st), 0);
    near(b, "counts.asset_bytes", (double)st.st_size, 0);
    uniform_squares(cJSON_GetObjectItemCaseSensitive(b, "validation"), 2);
    cJSON_Delete(b);

    snprintf(args, sizeof args, "info %s --json > %s/info.json", fur, work);
    assert_int_equal(run(args), 0);
    cJSON *in = load_json("info.json");
    assert_string_equal(str(in, "schema"), "furbake.info/1");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(in, "ok")));
    near(in, "size", (double)st.st_size, 0);
    near(in, "params.vertices", 8, 0);
    near(in, "params.triangles", 4, 0);
    near(in, "params.welded_vertices", 8, 0);
    near(in, "params.edges", 10, 0);
    near(in, "params.fins", 10, 0);
    near(in, "params.hair_length", 0.1, 1e-7);
    near(in, "params.hair_radius", 0.005, 1e-9);
    near(in, "params.density", 50, 0);
    const cJSON *bmin = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(in, "params"), "bounds_min");
    const cJSON *bmax = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(in, "params"), "bounds_max");
    const double want_min[3] = {0, 0, 0}, want_max[3] = {7, 2, 0};
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(cJSON_GetArrayItem(bmin, k)->valuedouble - want_min[k]) < 1e-9);
        assert_true(fabs(cJSON_GetArrayItem(bmax, k)->valuedouble - want_max[k]) < 1e-9);
    }
    /* every chunk: its size by FORMAT.md, 64-aligned, and its checksum as xxHash computes it */
    size_t fsize = 0;
    uint8_t *bytes = test_slurp(fur, &fsize);
    assert_non_null(bytes);
    const struct { const char *type; uint64_t size; } want[] = {
        /* 2.3 by default: compact normals (4 bytes) and tangents (8), FINS derived from EDGE (one fin
         * an edge: empty), HAIR RGTC2 (16 bytes a 4x4 block), BASE BC1 (8) */
        {"PARM", 128}, {"VPOS", 12 * 8}, {"VNRM", 4 * 8}, {"VTAN", 8 * 8}, {"VUVF", 8 * 8},
        {"TIDX", 12 * 4}, {"WELD", 4 * 8}, {"EDGE", 16 * 10}, {"FINS", 0},
        {"HAIR", block_chunk_size(4096, 16)}, {"BASE", block_chunk_size(64, 8)},
        /* the groom, straight: one RG8 texel (2.3), padded to 16, after its 32-byte header and one level entry */
        {"GROM", 32 + 16 + 16}, {"GSHP", 64},
    };
    size_t matched = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(in, "chunks"))
    {
        assert_string_equal(str(c, "status"), "ok");
        uint64_t off = (uint64_t)num(c, "offset"), size = (uint64_t)num(c, "size");
        assert_int_equal(off % 64, 0);
        assert_true(off + size <= fsize);
        char hex[17];
        snprintf(hex, sizeof hex, "%016llx", (unsigned long long)XXH64(bytes + off, (size_t)size, 0));
        assert_string_equal(str(c, "xxh64"), hex);
        for (size_t i = 0; i < sizeof want / sizeof *want; i++)
            if (strcmp(str(c, "type"), want[i].type) == 0) {
                if (size != want[i].size)
                    fail_msg("chunk %s: %llu bytes, FORMAT.md gives %llu", want[i].type, (unsigned long long)size,
                             (unsigned long long)want[i].size);
                matched++;
            }
    }
    assert_int_equal(matched, sizeof want / sizeof *want);
    /* the shape: no clumps, curl or undercoat; 2 x 2 squares on 0.25 x 0.25 of UV: 0.125 per unit */
    near(in, "groom.clump", 0, 0);
    near(in, "groom.curl", 0, 0);
    near(in, "groom.undercoat_density", 0, 0);
    near(in, "groom.uv_per_world", 0.125, 1e-7);
    free(bytes);
    cJSON_Delete(in);
}

/* Each member of want (an object) is in got and equal to it, skipping the member named skip. */
static void members_equal(const cJSON *want, const cJSON *got, const char *skip, const char *what)
{
    const cJSON *w;
    cJSON_ArrayForEach(w, want)
    {
        if (skip && strcmp(w->string, skip) == 0)
            continue;
        const cJSON *g = cJSON_GetObjectItemCaseSensitive(got, w->string);
        if (!g || !cJSON_Compare(w, g, 1)) {
            char *wt = cJSON_PrintUnformatted(w), *gt = g ? cJSON_PrintUnformatted(g) : NULL;
            fail_msg("%s.%s: %s in one, %s in the other", what, w->string, wt, gt ? gt : "missing");
        }
    }
}

/* META and `bake --json` describe the same bake: where they overlap (the fur UV layout, the
 * counts, the texture sizes) they say the same. overlap.obj fails uv.overlap, so auto repacks it
 * and the layout's description has all its members. */
static void test_meta_matches_bake_json(void **state)
{
    (void)state;
    write_mesh("overlap.obj", 1);
    char args[4096];
    snprintf(args, sizeof args, "bake %s/overlap.obj -o %s/overlap.fur --length 0.1 --density 50 --hair-size 256 "
             "--base-size 64 --json %s/overlap-bake.json", work, work, work);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "info %s/overlap.fur --json > %s/overlap-info.json", work, work);
    assert_int_equal(run(args), 0);
    cJSON *b = load_json("overlap-bake.json"), *in = load_json("overlap-info.json");
    const cJSON *meta = cJSON_GetObjectItemCaseSensitive(in, "meta");
    const cJSON *mbake = cJSON_GetObjectItemCaseSensitive(meta, "bake");
    const cJSON *mfu = cJSON_GetObjectItemCaseSensitive(mbake, "fur_uv");
    const cJSON *jfu = cJSON_GetObjectItemCaseSensitive(b, "fur_uv");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(mfu, "repacked")));
    assert_string_equal(str(mfu, "reason"), "uv.overlap");
    /* both ways: META's layout in --json's, and --json's (but the mode asked for) in META's */
    members_equal(mfu, jfu, NULL, "fur_uv");
    members_equal(jfu, mfu, "mode", "fur_uv");
    assert_string_equal(str(jfu, "mode"), "auto");
    const cJSON *counts = cJSON_GetObjectItemCaseSensitive(b, "counts");
    members_equal(cJSON_GetObjectItemCaseSensitive(meta, "result"), counts, NULL, "result/counts");
    /* the groom: META's members all in --json's (which adds its sizes) */
    members_equal(cJSON_GetObjectItemCaseSensitive(mbake, "groom"), cJSON_GetObjectItemCaseSensitive(b, "groom"),
                  NULL, "groom");
    const char *sizes[] = {"hair_size", "base_size"};
    for (size_t i = 0; i < 2; i++)
        assert_true(cJSON_Compare(cJSON_GetObjectItemCaseSensitive(mbake, sizes[i]),
                                  cJSON_GetObjectItemCaseSensitive(counts, sizes[i]), 1));
    near(b, "counts.hair_size", 256, 0);
    cJSON_Delete(b);
    cJSON_Delete(in);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_reports FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    mkdir(work, 0777);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validate_overlap_report),
        cmocka_unit_test(test_validate_gutter_report),
        cmocka_unit_test(test_bake_and_info_reports),
        cmocka_unit_test(test_meta_matches_bake_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
