/* test_format_groom.c — the 2.2 groom chunks (FORMAT.md "Chunks added in version 2.2"): a groomed
 * asset opens with GROM and GSHP in its view, an older one without them, and every broken field of
 * either is refused as a layout error naming the chunk and the field. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fur_internal.h"
#include "fur_sample.h"
#include "testutil.h"

static char work[1024];

static char *path_in(const char *name)
{
    static char buf[4][1200];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", work, name);
    return buf[k];
}

static fur_result write_groomed(fur_sample_groom *g, const char *name)
{
    fur_sample s;
    fur_sample_init(&s);
    return fur_sample_write(&s, path_in(name), 0, fur_sample_add_groom, g);
}

static void test_groom_round_trip(void **state)
{
    (void)state;
    fur_sample_groom g;
    fur_sample_groom_init(&g);
    assert_int_equal(write_groomed(&g, "groom.fur"), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    if (fur_open_file(path_in("groom.fur"), &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    assert_int_equal(fur_asset_minor_version(a), 3); /* this writer writes 2.3 */
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->groom.width, 8);
    assert_int_equal(v->groom.height, 8);
    assert_int_equal(v->groom.levels, 1);
    assert_int_equal(v->groom.format, FUR_TEXTURE_RG8);
    assert_int_equal(v->groom.level_size[0], 8 * 8 * 2);
    assert_memory_equal(v->groom.level_data[0], g.grom, 8 * 8 * 2);
    assert_non_null(v->shape);
    assert_memory_equal(v->shape, &g.shape, 64);
    assert_true(v->shape->curl == 2.0f && v->shape->uv_per_world == 0.25f);
    assert_int_equal((uintptr_t)v->shape % 16, 0);
    fur_close(a);
    /* without them (a 2.1 asset's chunks): no groom in the view */
    fur_sample s;
    fur_sample_init(&s);
    assert_int_equal(fur_sample_write(&s, path_in("plain.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("plain.fur"), &a, &err), FUR_OK);
    v = fur_asset_view(a);
    assert_int_equal(v->groom.levels, 0);
    assert_null(v->groom.level_data[0]);
    assert_null(v->shape);
    fur_close(a);
    /* no undercoat (both scales 0) and no clumps, curl: valid */
    fur_sample_groom_init(&g);
    g.shape.undercoat_density = g.shape.undercoat_length = 0;
    g.shape.clump_size = g.shape.clump = g.shape.curl = g.shape.curl_radius = 0;
    assert_int_equal(write_groomed(&g, "groom0.fur"), FUR_OK);
    if (fur_open_file(path_in("groom0.fur"), &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    fur_close(a);
}

/* A groomed file whose version reads 2.1 loads the same (minors only add chunks), and one whose
 * header says 2.1 but holds no groom is what a 2.1 writer wrote: it loads. */
static void test_older_minor_loads(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("plain.fur"), &n);
    assert_int_equal(d[10], 3);
    d[10] = 1;
    uint64_t c = fur_checksum(d, 56);
    memcpy(d + 56, &c, 8);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_memory(d, n, 0, "old.fur", &a, &err), FUR_OK);
    assert_int_equal(fur_asset_minor_version(a), 1);
    assert_null(fur_asset_view(a)->shape);
    fur_close(a);
    free(d);
}

/* Every truncation of the groomed asset is a truncation; a bit flip in GROM or GSHP a checksum error. */
static void test_groom_truncations_and_flips(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("groom.fur"), &n);
    fur_asset *a = NULL;
    fur_error err = {0};
    for (size_t len = 0; len < n; len++) {
        if (fur_open_memory(d, len, 0, "t.fur", &a, &err) != FUR_ERR_TRUNCATED)
            fail_msg("truncated at %zu of %zu: not reported as truncated", len, n);
    }
    assert_int_equal(fur_open_memory(d, n, 0, "t.fur", &a, &err), FUR_OK);
    size_t flips = 0;
    for (uint32_t i = 0; i < fur_asset_chunk_count(a); i++) {
        const fur_chunk_info *c = fur_asset_chunk(a, i);
        if (c->type != FUR_CHUNK_GROM && c->type != FUR_CHUNK_GSHP)
            continue;
        for (uint64_t b = c->offset; b < c->offset + c->size; b++)
            for (int bit = 0; bit < 8; bit++) {
                fur_asset *x = NULL;
                d[b] ^= (uint8_t)(1u << bit);
                fur_result r = fur_open_memory(d, n, 0, "t.fur", &x, &err);
                d[b] ^= (uint8_t)(1u << bit);
                if (r != FUR_ERR_CHECKSUM)
                    fail_msg("flip of bit %d in byte %llu: %s", bit, (unsigned long long)b, fur_result_name(r));
                flips++;
            }
    }
    assert_int_equal(flips, 8 * (32 + 16 + 128 + 64));
    fur_close(a);
    free(d);
}

/* Writes the groomed sample as broken (checksums right), expects a layout error naming what. */
static void expect_layout(fur_sample_groom *g, const char *name, const char *what)
{
    assert_int_equal(write_groomed(g, name), FUR_OK);
    char why[600];
    if (!fur_sample_refused_as_layout(path_in(name), name, what, why, sizeof why))
        fail_msg("%s", why);
}

static void test_groom_layout_checks(void **state)
{
    (void)state;
    fur_sample_groom g;
#define BREAK(stmt, name, what)      \
    do {                             \
        fur_sample_groom_init(&g);   \
        stmt;                        \
        expect_layout(&g, name, what); \
    } while (0)
    BREAK(g.leave_out = FUR_CHUNK_GSHP, "g1.fur", "GROM without GSHP");
    BREAK(g.leave_out = FUR_CHUNK_GROM, "g2.fur", "GSHP without GROM");
    BREAK((g.width = 4, g.height = 4), "g3.fur", "GROM: 4x4 with 1 levels, expected HAIR's level-0 size 8x8");
    BREAK(g.height = 4, "g4.fur", "GROM: 8x4");
    BREAK(g.levels = 2, "g5.fur", "GROM: 8x8 with 2 levels");
    BREAK(g.format = FUR_TEXTURE_RGBA8, "g6.fur", "GROM: format 2, expected 1");
    BREAK(g.shape_size = 60, "g7.fur", "GSHP: 60 bytes, expected 64");
    BREAK(g.shape.clump_size = -0.1f, "g8.fur", "GSHP: clump_size -0.1");
    BREAK(g.shape.clump_size = INFINITY, "g9.fur", "GSHP: clump_size inf");
    BREAK(g.shape.clump = 1.5f, "g10.fur", "GSHP: clump 1.5");
    BREAK(g.shape.clump = NAN, "g11.fur", "GSHP: clump nan");
    BREAK(g.shape.curl = 17.0f, "g12.fur", "GSHP: curl 17");
    BREAK(g.shape.curl = -1.0f, "g13.fur", "GSHP: curl -1");
    BREAK(g.shape.curl_radius = 0.25f, "g14.fur", "GSHP: curl_radius 0.25 is not finite in 0..0.2"); /* L 0.2 */
    BREAK(g.shape.undercoat_density = NAN, "g15.fur", "GSHP: undercoat_density nan");
    BREAK(g.shape.undercoat_length = 1.5f, "g16.fur", "GSHP: undercoat_length 1.5");
    BREAK(g.shape.undercoat_length = 0.0f, "g17.fur", "undercoat_density 2 and undercoat_length 0: both 0");
    BREAK(g.shape.undercoat_density = 0.0f, "g18.fur", "undercoat_density 0 and undercoat_length 0.5: both 0");
    BREAK(g.shape.uv_per_world = 0.0f, "g19.fur", "GSHP: uv_per_world 0 is not > 0");
    BREAK(g.shape.uv_per_world = -1.0f, "g20.fur", "GSHP: uv_per_world -1");
    BREAK(g.shape.uv_per_world = NAN, "g21.fur", "GSHP: uv_per_world nan");
    BREAK(g.shape.flags = 1, "g22.fur", "GSHP: unknown flags 0x1");
    BREAK(g.shape.reserved[5] = 1, "g23.fur", "GSHP: reserved byte 37");
    BREAK(g.shape.reserved[31] = 0x80, "g24.fur", "GSHP: reserved byte 63");
#undef BREAK
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "fur-groom-work");
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_groom_round_trip), cmocka_unit_test(test_older_minor_loads),
        cmocka_unit_test(test_groom_truncations_and_flips), cmocka_unit_test(test_groom_layout_checks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
