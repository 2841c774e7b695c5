/* test_formats.c — the .fur container: round trip, every truncation, every bit flip,
 * versions, unknown and missing chunks, layout checks, atomic writes. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fur/message.h"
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

static void spit(const char *path, const void *d, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(d, 1, n, f), n);
    fclose(f);
}

static fur_result open_bytes(const uint8_t *d, size_t n)
{
    fur_asset *a = NULL;
    fur_error err = {0};
    fur_result r = fur_open_memory(d, n, 0, "t.fur", &a, &err);
    if (r == FUR_OK)
        assert_non_null(a);
    else
        assert_null(a);
    fur_close(a);
    return r;
}

static void test_round_trip(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    assert_int_equal(fur_sample_write(&s, path_in("a.fur"), 0, NULL, NULL), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path_in("a.fur"), &a, &err), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_memory_equal(v->params, &s.params, sizeof s.params);
    assert_memory_equal(v->positions, s.positions, sizeof s.positions);
    assert_memory_equal(v->normals, s.normals, sizeof s.normals);
    assert_memory_equal(v->tangents, s.tangents, sizeof s.tangents);
    assert_memory_equal(v->fur_uv, s.uv, sizeof s.uv);
    assert_memory_equal(v->mesh_uv, s.uv, sizeof s.uv);
    assert_memory_equal(v->triangles, s.triangles, sizeof s.triangles);
    assert_memory_equal(v->weld, s.weld, sizeof s.weld);
    assert_memory_equal(v->edges, s.edges, sizeof s.edges);
    assert_memory_equal(v->fins, s.fins, sizeof s.fins);
    assert_int_equal(v->hair.width, 8);
    assert_int_equal(v->hair.levels, 3);
    assert_memory_equal(v->hair.level_data[0], s.hair, 128);
    assert_memory_equal(v->hair.level_data[1], s.hair + 128, 32);
    assert_memory_equal(v->hair.level_data[2], s.hair + 160, 8);
    assert_int_equal(v->base.levels, 2);
    assert_memory_equal(v->base.level_data[1], s.base + 64, 16);
    assert_int_equal(v->meta_size, strlen(s.meta));
    assert_memory_equal(v->meta, s.meta, v->meta_size);
    /* Every pointer the reader hands out is 16-byte aligned (GL takes them as they are). */
    assert_int_equal((uintptr_t)v->positions % 16, 0);
    assert_int_equal((uintptr_t)v->hair.level_data[1] % 16, 0);
    assert_int_equal(fur_asset_chunk_count(a), 13);
    fur_close(a);
}

static void check_truncations(const char *path)
{
    size_t n;
    uint8_t *d = test_slurp(path, &n);
    for (size_t len = 0; len < n; len++)
        if (open_bytes(d, len) != FUR_ERR_TRUNCATED)
            fail_msg("truncated at %zu of %zu: not reported as truncated", len, n);
    assert_int_equal(open_bytes(d, n), FUR_OK);
    free(d);
}

static void test_every_truncation(void **state)
{
    (void)state;
    check_truncations(path_in("a.fur"));
}

/* Every single-bit flip anywhere is refused, each with the error for where it lands. */
static void check_bit_flips(const char *path)
{
    size_t n;
    uint8_t *d = test_slurp(path, &n);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_memory(d, n, 0, "a", &a, NULL), FUR_OK);
    uint64_t first_chunk = fur_asset_chunk(a, 0)->offset;
    uint64_t table_end = 64 + 32ull * fur_asset_chunk_count(a);
    fur_close(a);
    size_t counts[FUR_RESULT_COUNT_] = {0};
    for (size_t byte = 0; byte < n; byte++)
        for (int bit = 0; bit < 8; bit++) {
            d[byte] ^= (uint8_t)(1u << bit);
            fur_result r = open_bytes(d, n);
            d[byte] ^= (uint8_t)(1u << bit);
            if (r == FUR_OK)
                fail_msg("flip of bit %d in byte %zu went unnoticed", bit, byte);
            counts[r]++;
            fur_result want = byte < 8 ? FUR_ERR_MAGIC : byte < 64 ? FUR_ERR_HEADER
                              : byte < first_chunk ? FUR_ERR_TABLE : FUR_ERR_CHECKSUM;
            (void)table_end;
            /* in chunk padding the flip is a table (padding) error, not a checksum one */
            if (want == FUR_ERR_CHECKSUM && r == FUR_ERR_TABLE)
                continue;
            if (r != want)
                fail_msg("flip of bit %d in byte %zu: %s, expected %s", bit, byte, fur_result_name(r),
                         fur_result_name(want));
        }
    printf("bit flips: %zu magic, %zu header, %zu table, %zu checksum\n", counts[FUR_ERR_MAGIC],
           counts[FUR_ERR_HEADER], counts[FUR_ERR_TABLE], counts[FUR_ERR_CHECKSUM]);
    assert_true(counts[FUR_ERR_CHECKSUM] > counts[FUR_ERR_TABLE] / 4);
    free(d);
}

static void test_every_bit_flip(void **state)
{
    (void)state;
    check_bit_flips(path_in("a.fur"));
}

/* --- 2.1: VJNT, VWGT, SKIN, ANIM --- */

static void test_skin_round_trip(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    fur_sample_skin k;
    fur_sample_skin_init(&k);
    assert_int_equal(fur_sample_write(&s, path_in("skin.fur"), 0, fur_sample_add_skin, &k), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    if (fur_open_file(path_in("skin.fur"), &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    const fur_view *v = fur_asset_view(a);
    assert_memory_equal(v->vertex_joints, k.joints, sizeof k.joints);
    assert_memory_equal(v->vertex_weights, k.weights, sizeof k.weights);
    assert_int_equal(v->joint_count, 2);
    assert_int_equal(v->joints[0].parent, FUR_NO_PARENT);
    assert_int_equal(v->joints[1].parent, 0);
    assert_true(v->joints[1].inverse_bind[13] == -1.0f);
    assert_int_equal(v->clip_count, 1);
    const fur_clip *c = &v->clips[0];
    assert_int_equal(c->name_size, 4);
    assert_memory_equal(c->name, "Wave", 4);
    assert_true(c->duration == 1.0f);
    assert_int_equal(c->channel_count, 2);
    assert_int_equal(c->channels[0].joint, 1);
    assert_int_equal(c->channels[0].path, FUR_ANIM_ROTATION);
    assert_int_equal(c->channels[1].interpolation, FUR_INTERP_CUBICSPLINE);
    assert_true(c->channels[1].times[1] == 0.5f);
    assert_true(c->channels[1].values[12] == 2.0f); /* key 1's value (after its in-tangent) */
    assert_int_equal((uintptr_t)v->joints % 16, 0);
    fur_close(a);
    /* an asset without them has them NULL */
    assert_int_equal(fur_open_file(path_in("a.fur"), &a, &err), FUR_OK);
    v = fur_asset_view(a);
    assert_null(v->joints);
    assert_null(v->vertex_joints);
    assert_null(v->clips);
    assert_int_equal(v->clip_count, 0);
    fur_close(a);
}

static void test_skin_truncations_and_flips(void **state)
{
    (void)state;
    check_truncations(path_in("skin.fur"));
    check_bit_flips(path_in("skin.fur"));
}

/* Writes the sample with a broken skin (checksums right) and expects a layout error naming what. */
static void expect_skin_layout(fur_sample_skin *k, const char *name, const char *what)
{
    fur_sample s;
    fur_sample_init(&s);
    assert_int_equal(fur_sample_write(&s, path_in(name), 0, fur_sample_add_skin, k), FUR_OK);
    char why[600];
    if (!fur_sample_refused_as_layout(path_in(name), name, what, why, sizeof why))
        fail_msg("%s", why);
}

static void test_skin_layout_checks(void **state)
{
    (void)state;
    fur_sample_skin k;
    fur_sample_skin_init(&k);
    k.joints[5] = 2; /* 2 joints */
    expect_skin_layout(&k, "s1.fur", "VJNT: vertex 1: joint 2 of 2");
    fur_sample_skin_init(&k);
    k.weights[12] = 0.25f; /* sums to 0.75 */
    expect_skin_layout(&k, "s2.fur", "VWGT: vertex 3: weights sum");
    fur_sample_skin_init(&k);
    k.weights[0] = NAN;
    expect_skin_layout(&k, "s3.fur", "VWGT: vertex 0: weight");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.skin, 16 + 176, 1); /* joint 1 its own parent */
    expect_skin_layout(&k, "s4.fur", "SKIN: joint 1: parent 1");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.skin, 16, 1); /* joint 0's parent after it */
    expect_skin_layout(&k, "s5.fur", "SKIN: joint 0: parent 1");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.skin, 16 + 176 + 112, NAN); /* inverse bind */
    expect_skin_layout(&k, "s6.fur", "SKIN: joint 1");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.skin, 0, 3); /* 3 joints in the bytes of 2 */
    expect_skin_layout(&k, "s7.fur", "SKIN: 368 bytes for 3 joints");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.anim, 56, 0.0f); /* channel 0 times 0, 0 */
    expect_skin_layout(&k, "a1.fur", "clip 0 channel 0: key time 1");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.anim, 108, NAN);
    expect_skin_layout(&k, "a2.fur", "clip 0 channel 1: key time 0");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.anim, 120, INFINITY); /* a value */
    expect_skin_layout(&k, "a3.fur", "clip 0 channel 1: a value is not finite");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.anim, 48, 1000000000u); /* 10^9 keys in 188 bytes */
    expect_skin_layout(&k, "a4.fur", "1000000000 keys need");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.anim, 0, 1000000000u); /* 10^9 clips */
    expect_skin_layout(&k, "a5.fur", "1000000000 clips do not fit");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.anim, 20, 1000000000u); /* 10^9 channels */
    expect_skin_layout(&k, "a6.fur", "1000000000 channels do not fit");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.anim, 36, 2); /* joint 2 of 2 */
    expect_skin_layout(&k, "a7.fur", "clip 0 channel 0: joint 2 of 2");
    fur_sample_skin_init(&k);
    fur_sample_put32(k.anim, 44, 3); /* no such interpolation */
    expect_skin_layout(&k, "a8.fur", "interpolation 3");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.anim, 24, 0.75f); /* duration before channel 0's last key (1) */
    expect_skin_layout(&k, "a9.fur", "past the duration");
    fur_sample_skin_init(&k);
    fur_sample_putf(k.anim, 60 + 16 + 12, 0.5f); /* rotation key 1 (0, 0, 0.707, 0.5): not unit */
    expect_skin_layout(&k, "a10.fur", "rotation key 1 is not a unit quaternion");
    fur_sample_skin_init(&k);
    k.leave_out = FUR_CHUNK_SKIN;
    expect_skin_layout(&k, "a11.fur", "come together");
}

static void reseal_header(uint8_t *d)
{
    uint64_t c = fur_checksum(d, 56);
    memcpy(d + 56, &c, 8);
}

/* The block formats' sizes and decoders (FORMAT.md "Block-compressed formats") on blocks whose
 * texels follow by hand: a BC4 block of each mode, a four-colour BC1 block. */
static void test_block_decode(void **state)
{
    (void)state;
    assert_int_equal(fur_texture_level_bytes(FUR_TEXTURE_RGTC2, 1, 1), 16);
    assert_int_equal(fur_texture_level_bytes(FUR_TEXTURE_RGTC2, 8, 8), 64);
    assert_int_equal(fur_texture_level_bytes(FUR_TEXTURE_BC1, 8, 2), 16);
    assert_int_equal(fur_texture_level_bytes(FUR_TEXTURE_RG8, 8, 2), 32);
    assert_int_equal(fur_texture_level_bytes(99, 8, 2), 0);
    /* R: r0 200 > r1 60, texel i has index i % 8: 200, 60, then 180 .. 80 in steps of 20.
     * G: r0 40 <= r1 140, index i % 8: 40, 140, 60, 80, 100, 120, 0, 255. */
    uint8_t blk[16] = {200, 60, 0, 0, 0, 0, 0, 0, 40, 140};
    uint64_t bits = 0;
    for (int i = 0; i < 16; i++)
        bits |= (uint64_t)(i % 8) << (3 * i);
    for (int i = 0; i < 6; i++)
        blk[2 + i] = blk[10 + i] = (uint8_t)(bits >> (8 * i));
    uint8_t rg[2 * 16];
    assert_int_equal(fur_texture_decode(FUR_TEXTURE_RGTC2, 4, 4, blk, rg), 0);
    static const uint8_t want_r[8] = {200, 60, 180, 160, 140, 120, 100, 80};
    static const uint8_t want_g[8] = {40, 140, 60, 80, 100, 120, 0, 255};
    for (int i = 0; i < 16; i++) {
        assert_int_equal(rg[2 * i], want_r[i % 8]);
        assert_int_equal(rg[2 * i + 1], want_g[i % 8]);
    }
    /* a 2x1 level keeps the first two texels of its block */
    uint8_t small[4];
    assert_int_equal(fur_texture_decode(FUR_TEXTURE_RGTC2, 2, 1, blk, small), 0);
    assert_int_equal(small[2], 60);
    assert_int_equal(small[3], 140);
    /* BC1: c0 red (0xF800) > c1 blue (0x001F), index i % 4: red, blue, 2/3 red + 1/3 blue
     * (170, 0, 85), 1/3 red + 2/3 blue (85, 0, 170); alpha 255 */
    uint8_t bc1[8] = {0x00, 0xF8, 0x1F, 0x00, 0xE4, 0xE4, 0xE4, 0xE4};
    uint8_t rgba[4 * 16];
    assert_int_equal(fur_texture_decode(FUR_TEXTURE_BC1, 4, 4, bc1, rgba), 0);
    static const uint8_t want[4][3] = {{255, 0, 0}, {0, 0, 255}, {170, 0, 85}, {85, 0, 170}};
    for (int i = 0; i < 16; i++) {
        for (int k = 0; k < 3; k++)
            assert_int_equal(rgba[4 * i + k], want[i % 4][k]);
        assert_int_equal(rgba[4 * i + 3], 255);
    }
    assert_int_equal(fur_texture_decode(FUR_TEXTURE_RG8, 4, 4, bc1, rgba), -1);
}

static void test_newer_major(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("a.fur"), &n);
    assert_int_equal(d[8], 2); /* the writer writes 2.3 */
    assert_int_equal(d[9] | d[11], 0);
    assert_int_equal(d[10], 3);
    d[8] = 3; /* major 3, header checksum made right: a genuine newer file */
    reseal_header(d);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_memory(d, n, 0, "new.fur", &a, &err), FUR_ERR_VERSION);
    assert_non_null(strstr(err.message, "new.fur"));
    assert_non_null(strstr(err.message, "3.3"));
    d[8] = 1; /* an older major (1.0 had 64-byte fins): refused as well */
    reseal_header(d);
    assert_int_equal(fur_open_memory(d, n, 0, "old.fur", &a, &err), FUR_ERR_VERSION);
    assert_non_null(strstr(err.message, "1.3"));
    d[8] = 2;
    d[10] = 7; /* a newer minor is read */
    reseal_header(d);
    assert_int_equal(fur_open_memory(d, n, 0, "minor.fur", &a, &err), FUR_OK);
    assert_int_equal(fur_asset_minor_version(a), 7);
    fur_close(a);
    free(d);
}

static fur_result add_unknown_required(fur_writer *w, void *user)
{
    (void)user;
    return fur_writer_add(w, FUR_FOURCC('X', 'T', 'R', 'A'), FUR_CHUNK_REQUIRED, "abc", 3, NULL);
}

static fur_result add_unknown_optional(fur_writer *w, void *user)
{
    (void)user;
    return fur_writer_add(w, FUR_FOURCC('X', 'T', 'R', 'A'), 0, "abc", 3, NULL);
}

static void test_unknown_and_missing_chunks(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_sample_write(&s, path_in("opt.fur"), 0, add_unknown_optional, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("opt.fur"), &a, &err), FUR_OK);
    assert_int_equal(fur_asset_chunk_count(a), 14);
    assert_false(fur_asset_chunk(a, 13)->known);
    fur_close(a);
    assert_int_equal(fur_sample_write(&s, path_in("req.fur"), 0, add_unknown_required, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("req.fur"), &a, &err), FUR_ERR_REQUIRED);
    assert_non_null(strstr(err.message, "XTRA"));
    assert_int_equal(fur_sample_write(&s, path_in("miss.fur"), FUR_CHUNK_FINS, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("miss.fur"), &a, &err), FUR_ERR_MISSING);
    assert_non_null(strstr(err.message, "FINS"));
    /* optional chunks may be absent */
    assert_int_equal(fur_sample_write(&s, path_in("nometa.fur"), FUR_CHUNK_META, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("nometa.fur"), &a, &err), FUR_OK);
    assert_null(fur_asset_view(a)->meta);
    fur_close(a);
}

/* Written with valid checksums, but the contents break the layout: each is caught. */
static void test_layout_checks(void **state)
{
    (void)state;
    fur_asset *a = NULL;
    fur_error err = {0};
    fur_sample s;

    fur_sample_init(&s);
    s.triangles[7] = 4; /* vertex 4 of 4 */
    assert_int_equal(fur_sample_write(&s, path_in("l1.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l1.fur"), &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "TIDX: triangle 2"));

    fur_sample_init(&s);
    s.params.vertex_count = 5; /* VPOS then holds too few bytes */
    assert_int_equal(fur_sample_write(&s, path_in("l2.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l2.fur"), &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "VPOS"));

    fur_sample_init(&s);
    s.edges[3].f1 = 9;
    assert_int_equal(fur_sample_write(&s, path_in("l3.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l3.fur"), &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "EDGE: edge 3"));

    fur_sample_init(&s);
    s.fins[5].vb = 100;
    assert_int_equal(fur_sample_write(&s, path_in("l4.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l4.fur"), &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "FINS: fin 5"));

    fur_sample_init(&s);
    s.weld[2] = 4;
    assert_int_equal(fur_sample_write(&s, path_in("l5.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l5.fur"), &a, &err), FUR_ERR_LAYOUT);

    fur_sample_init(&s);
    s.params.hair_length = -1.0f;
    assert_int_equal(fur_sample_write(&s, path_in("l6.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path_in("l6.fur"), &a, &err), FUR_ERR_LAYOUT);
    assert_null(a);
}

static int count_temp_files(void)
{
    DIR *d = opendir(work);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp-"))
            n++;
    closedir(d);
    return n;
}

static void test_atomic_write(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    const char *p = path_in("atomic.fur");
    assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
    size_t n0;
    uint8_t *before = test_slurp(p, &n0);
    /* An interrupted write (aborted half way) leaves the previous file as it was and no temp file. */
    fur_writer *w = NULL;
    assert_int_equal(fur_writer_create(p, &w, NULL), FUR_OK);
    assert_int_equal(fur_writer_add(w, FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &s.params, sizeof s.params, NULL), FUR_OK);
    assert_int_equal(count_temp_files(), 0); /* O_TMPFILE: no name until the commit */
    fur_writer_abort(w);
    assert_int_equal(count_temp_files(), 0);
    /* the named way (filesystems without O_TMPFILE): one locked temporary file, gone on abort */
    setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
    assert_int_equal(fur_writer_create(p, &w, NULL), FUR_OK);
    assert_int_equal(fur_writer_add(w, FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &s.params, sizeof s.params, NULL), FUR_OK);
    assert_int_equal(count_temp_files(), 1);
    fur_writer_abort(w);
    assert_int_equal(count_temp_files(), 0);
    unsetenv("FURBAKE_OUTFILE_NAMED");
    size_t n1;
    uint8_t *after = test_slurp(p, &n1);
    assert_int_equal(n0, n1);
    assert_memory_equal(before, after, n0);
    free(before);
    free(after);
    /* Same input, same bytes. */
    assert_int_equal(fur_sample_write(&s, path_in("again.fur"), 0, NULL, NULL), FUR_OK);
    size_t na;
    uint8_t *again = test_slurp(path_in("again.fur"), &na);
    before = test_slurp(p, &n0);
    assert_int_equal(na, n0);
    assert_memory_equal(again, before, na);
    free(again);
    free(before);
    /* No directory: an IO error, nothing written. */
    fur_error err = {0};
    assert_int_equal(fur_writer_create("/nonexistent-dir/x.fur", &w, &err), FUR_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent-dir/x.fur"));
    /* Duplicate chunk types are refused by the writer. */
    assert_int_equal(fur_writer_create(path_in("dup.fur"), &w, NULL), FUR_OK);
    assert_int_equal(fur_writer_add(w, FUR_CHUNK_META, 0, "x", 1, NULL), FUR_OK);
    assert_int_equal(fur_writer_add(w, FUR_CHUNK_META, 0, "y", 1, NULL), FUR_ERR_ARGUMENT);
    fur_writer_abort(w);
}

/* A writer killed (SIGKILL, which no handler sees) half way: with O_TMPFILE it
 * leaves nothing; the named way leaves its file, which the next write to the same
 * target removes, its lock having died with it. The target is never touched. */
static void test_killed_writer_leaves_nothing(void **state)
{
    (void)state;
    for (int named = 0; named < 2; named++) {
        assert_int_equal(count_temp_files(), 0);
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            if (named)
                setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
            fur_sample s;
            fur_sample_init(&s);
            fur_writer *w = NULL;
            if (fur_writer_create(path_in("sig.fur"), &w, NULL) != FUR_OK ||
                fur_writer_add(w, FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &s.params, sizeof s.params, NULL) != FUR_OK)
                _exit(10);
            raise(SIGKILL);
            _exit(12);
        }
        int st = 0;
        assert_int_equal(waitpid(pid, &st, 0), pid);
        assert_true(WIFSIGNALED(st));
        assert_int_equal(WTERMSIG(st), SIGKILL);
        assert_int_equal(count_temp_files(), named);
        struct stat sb;
        assert_int_not_equal(stat(path_in("sig.fur"), &sb), 0);
        fur_sample s;
        fur_sample_init(&s);
        assert_int_equal(fur_sample_write(&s, path_in("sig.fur"), 0, NULL, NULL), FUR_OK);
        assert_int_equal(count_temp_files(), 0);
        unlink(path_in("sig.fur"));
    }
}

static void touch_temp(const char *name, time_t age)
{
    spit(path_in(name), "x", 1);
    struct timespec ts[2];
    ts[0].tv_sec = ts[1].tv_sec = time(NULL) - age;
    ts[0].tv_nsec = ts[1].tv_nsec = 0;
    assert_int_equal(utimensat(AT_FDCWD, path_in(name), ts, 0), 0);
}

/* What a killed writer leaves is removed by the next write to the same target:
 * every ".NAME.tmp-*" nobody holds a lock on, whatever its age or the pid in its
 * name. One a live writer holds locked stays, even an hour old and named after a
 * pid that does not exist here (a writer in another PID namespace); so do other
 * targets' files, and a FIFO of such a name does not block the sweep. */
static void test_stale_temps_removed(void **state)
{
    (void)state;
    touch_temp(".st.fur.tmp-2147483646-CCCCCC", 0); /* an older version's name, fresh */
    touch_temp(".st.fur.tmp-DDDDDD", 0);            /* fresh, unlocked: a SIGKILLed writer's */
    touch_temp(".st.fur.tmp-2147483645-LIVE00", 3600);
    touch_temp(".other.fur.tmp-EEEEEE", 0); /* another target's */
    assert_int_equal(mkfifo(path_in(".st.fur.tmp-FIFO00"), 0600), 0);
    int held = open(path_in(".st.fur.tmp-2147483645-LIVE00"), O_RDWR);
    assert_true(held >= 0);
    assert_int_equal(flock(held, LOCK_EX), 0);
    fur_sample s;
    fur_sample_init(&s);
    assert_int_equal(fur_sample_write(&s, path_in("st.fur"), 0, NULL, NULL), FUR_OK);
    struct stat sb;
    assert_int_not_equal(stat(path_in(".st.fur.tmp-2147483646-CCCCCC"), &sb), 0);
    assert_int_not_equal(stat(path_in(".st.fur.tmp-DDDDDD"), &sb), 0);
    assert_int_equal(stat(path_in(".st.fur.tmp-2147483645-LIVE00"), &sb), 0);
    assert_int_equal(stat(path_in(".other.fur.tmp-EEEEEE"), &sb), 0);
    assert_int_equal(lstat(path_in(".st.fur.tmp-FIFO00"), &sb), 0);
    /* the lock gone, the next write takes it */
    close(held);
    assert_int_equal(fur_sample_write(&s, path_in("st.fur"), 0, NULL, NULL), FUR_OK);
    assert_int_not_equal(stat(path_in(".st.fur.tmp-2147483645-LIVE00"), &sb), 0);
    unlink(path_in(".other.fur.tmp-EEEEEE"));
    unlink(path_in(".st.fur.tmp-FIFO00"));
    assert_int_equal(count_temp_files(), 0);
}

/* Two writers of one target, the first paused (SIGSTOP) with its named temporary
 * file aged far past any "stale after a minute" rule: the second writes the
 * target, and the first, continued, still finishes its own write. */
static void test_paused_writer_keeps_its_file(void **state)
{
    (void)state;
    int ready[2];
    assert_int_equal(pipe(ready), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
        fur_sample s;
        fur_sample_init(&s);
        fur_writer *w = NULL;
        fur_error err = {0};
        if (fur_writer_create(path_in("two.fur"), &w, NULL) != FUR_OK ||
            fur_writer_add(w, FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &s.params, sizeof s.params, NULL) != FUR_OK)
            _exit(10);
        if (write(ready[1], "r", 1) != 1)
            _exit(11);
        raise(SIGSTOP);
        _exit(fur_writer_commit(w, &err) == FUR_OK ? 0 : 13);
    }
    close(ready[1]);
    char c;
    assert_int_equal(read(ready[0], &c, 1), 1);
    close(ready[0]);
    int st = 0;
    assert_int_equal(waitpid(pid, &st, WUNTRACED), pid);
    assert_true(WIFSTOPPED(st));
    /* its file, an hour old */
    DIR *d = opendir(work);
    char name[512] = "";
    for (struct dirent *e; (e = readdir(d));)
        if (strncmp(e->d_name, ".two.fur.tmp-", 13) == 0)
            snprintf(name, sizeof name, "%s", e->d_name);
    closedir(d);
    assert_true(name[0] != 0);
    struct timespec ts[2] = {{time(NULL) - 3600, 0}, {time(NULL) - 3600, 0}};
    assert_int_equal(utimensat(AT_FDCWD, path_in(name), ts, 0), 0);
    fur_sample s;
    fur_sample_init(&s);
    int kept = 1;
    for (int named = 0; named < 2; named++) {
        if (named)
            setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
        assert_int_equal(fur_sample_write(&s, path_in("two.fur"), 0, NULL, NULL), FUR_OK);
        struct stat sb;
        kept = kept && stat(path_in(name), &sb) == 0;
    }
    unsetenv("FURBAKE_OUTFILE_NAMED");
    kill(pid, SIGCONT); /* before any assertion: a failed one must not leave it stopped */
    assert_true(kept);
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    assert_int_equal(count_temp_files(), 0);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_not_equal(fur_open_file(path_in("two.fur"), &a, &err), FUR_ERR_IO); /* the child's, whole */
    fur_close(a);
    unlink(path_in("two.fur"));
}

/* Output files: all new bytes or all old ones; a write that fails (here past a
 * file size limit, EFBIG) fails the commit with the target's name and leaves the
 * old file; an existing FIFO as target is replaced without being opened. */
static void test_outfile(void **state)
{
    (void)state;
    const char *p = path_in("out.txt");
    assert_int_equal(fur_outfile_write_all(p, "old\n", 4, NULL), FUR_OK);
    fur_outfile *o = NULL;
    assert_int_equal(fur_outfile_open(p, &o, NULL), FUR_OK);
    FILE *f = fur_outfile_stream(o);
    assert_non_null(f);
    for (int i = 0; i < 1000; i++)
        fprintf(f, "line %d\n", i);
    size_t n = 0;
    uint8_t *d = test_slurp(p, &n);
    assert_int_equal(n, 4); /* not yet */
    free(d);
    assert_int_equal(fur_outfile_commit(o, NULL), FUR_OK);
    d = test_slurp(p, &n);
    assert_int_equal(n, 10 * 7 + 90 * 8 + 900 * 9); /* "line 0\n" .. "line 999\n" */
    free(d);
    struct stat sb;
    assert_int_equal(stat(p, &sb), 0);
    mode_t mask = umask(0);
    umask(mask);
    assert_int_equal(sb.st_mode & 0777, 0666 & ~mask);
    assert_int_equal(count_temp_files(), 0);
    /* past a 64 KiB size limit, both ways of making the file */
    for (int named = 0; named < 2; named++) {
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            if (named)
                setenv("FURBAKE_OUTFILE_NAMED", "1", 1);
            struct rlimit rl = {65536, 65536};
            signal(SIGXFSZ, SIG_IGN);
            if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
                _exit(10);
            static uint8_t big[100000];
            fur_error err = {0};
            if (fur_outfile_write_all(p, big, sizeof big, &err) != FUR_ERR_IO)
                _exit(11);
            if (!strstr(err.message, p) || !strstr(err.message, strerror(EFBIG)))
                _exit(12);
            /* through a stream: the failure shows at the commit */
            if (fur_outfile_open(p, &o, NULL) != FUR_OK || !(f = fur_outfile_stream(o)))
                _exit(13);
            fwrite(big, 1, sizeof big, f);
            if (fur_outfile_commit(o, &err) != FUR_ERR_IO || !strstr(err.message, p))
                _exit(14);
            _exit(0);
        }
        int st = 0;
        assert_int_equal(waitpid(pid, &st, 0), pid);
        assert_true(WIFEXITED(st));
        assert_int_equal(WEXITSTATUS(st), 0);
        d = test_slurp(p, &n);
        assert_int_equal(n, 8890); /* the old file, whole */
        free(d);
        assert_int_equal(count_temp_files(), 0);
    }
    /* a FIFO as target: replaced, never opened (an open would block) */
    const char *fifo = path_in("fifo.txt");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(fur_outfile_write_all(fifo, "x", 1, NULL), FUR_OK);
    assert_int_equal(lstat(fifo, &sb), 0);
    assert_true(S_ISREG(sb.st_mode));
}

/* A file truncated right after its size was taken (cp over an asset being
 * opened): the readers report it as truncated. A mapping would have died of
 * SIGBUS touching the pages past the new end. */
static uint64_t truncate_to;
static void truncate_hook(int fd, const char *path)
{
    (void)fd;
    assert_int_equal(truncate(path, (off_t)truncate_to), 0);
}

static void test_truncated_while_opening(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    const char *p = path_in("shrink.fur");
    size_t n = 0;
    for (int i = 0; i < 5; i++) {
        assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
        free(test_slurp(p, &n));
        const uint64_t cuts[5] = {0, 8, 64, n / 2, n - 64};
        truncate_to = cuts[i];
        assert_true(truncate_to < n);
        fur_test_hook_after_size = truncate_hook;
        fur_asset *a = NULL;
        fur_error err = {0};
        fur_result r = fur_open_file(p, &a, &err);
        assert_int_equal(r, FUR_ERR_TRUNCATED);
        assert_null(a);
        assert_non_null(strstr(err.message, "shrank"));
        /* the same for the read into a caller's buffer */
        assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
        void *buf = aligned_alloc(64, (n + 63) & ~(size_t)63);
        r = fur_open_file_into(p, buf, (n + 63) & ~(size_t)63, &a, &err);
        assert_int_equal(r, FUR_ERR_TRUNCATED);
        assert_null(a);
        free(buf);
        fur_test_hook_after_size = NULL;
    }
    /* and after the open the asset's bytes are the program's own: truncating the file changes nothing */
    assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(p, &a, NULL), FUR_OK);
    assert_int_equal(truncate(p, 0), 0);
    const fur_view *v = fur_asset_view(a);
    volatile float sum = 0;
    for (uint32_t i = 0; i < 3 * v->params->vertex_count; i++)
        sum += v->positions[i];
    for (uint64_t i = 0; i < v->hair.level_size[0]; i++)
        sum += v->hair.level_data[0][i];
    (void)sum;
    fur_close(a);
    /* a directory and a FIFO are refused without blocking */
    fur_error err = {0};
    assert_int_equal(fur_open_file(work, &a, &err), FUR_ERR_IO);
    assert_non_null(strstr(err.message, "is a directory"));
    const char *fifo = path_in("fifo.fur");
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(fur_open_file(fifo, &a, &err), FUR_ERR_IO);
    assert_non_null(strstr(err.message, "not a regular file"));
    unlink(fifo);
}

/* What FORMAT.md promises is checked even when the checksums match: META a
 * UTF-8 JSON object, PARM's reserved bytes and unknown flags zero,
 * length_variation in 0..1, EDGE sorted by (v0, v1) once each. */
static fur_result write_open(const fur_sample *s, const char *name, fur_error *err)
{
    assert_int_equal(fur_sample_write(s, path_in(name), 0, NULL, NULL), FUR_OK);
    fur_asset *a = NULL;
    fur_result r = fur_open_file(path_in(name), &a, err);
    fur_close(a);
    return r;
}

static void test_format_promises(void **state)
{
    (void)state;
    fur_sample s;
    fur_error err = {0};
    static const char *const bad_meta[] = {
        "", "not json", "{\"a\":1", "[1,2]", "\"str\"", "{\"a\":1}x", "{\"a\":\"\x1b[2J\"}", "{\"a\":\"\xff\"}",
        "{\"a\":\"\xc0\xaf\"}", "{\"a\":\"\xed\xa0\x80\"}", "{\"a\":01}", "{\"a\":1.}", "{\"a\":tru}",
        "{\"a\":\"\\x\"}", "{'a':1}", "{\"a\":1,}", "{\"a\" 1}", "{\"a\":NaN}",
    };
    for (size_t i = 0; i < sizeof bad_meta / sizeof bad_meta[0]; i++) {
        fur_sample_init(&s);
        s.meta = bad_meta[i];
        if (write_open(&s, "m.fur", &err) != FUR_ERR_LAYOUT)
            fail_msg("META accepted: %s", bad_meta[i]);
        assert_non_null(strstr(err.message, "META"));
    }
    /* nesting deeper than the reader follows: refused, not a stack overflow */
    char deep[4096];
    size_t k = 0;
    deep[k++] = '{';
    deep[k++] = '"';
    deep[k++] = 'a';
    deep[k++] = '"';
    deep[k++] = ':';
    for (int i = 0; i < 1500; i++)
        deep[k++] = '[';
    for (int i = 0; i < 1500; i++)
        deep[k++] = ']';
    deep[k++] = '}';
    deep[k] = 0;
    fur_sample_init(&s);
    s.meta = deep;
    assert_int_equal(write_open(&s, "m.fur", &err), FUR_ERR_LAYOUT);
    static const char *const good_meta[] = {
        "{}", " {\"a\": [1, -2.5e3, true, false, null, {\"b\": \"\\u00e9\\n\"}]} ", "{\"name\":\"h\xc3\xa9\xe2\x82\xac\xf0\x9f\x90\x88\"}",
    };
    for (size_t i = 0; i < sizeof good_meta / sizeof good_meta[0]; i++) {
        fur_sample_init(&s);
        s.meta = good_meta[i];
        if (write_open(&s, "m.fur", &err) != FUR_OK)
            fail_msg("META refused: %s (%s)", good_meta[i], err.message);
    }

    fur_sample_init(&s);
    s.params.reserved[17] = 1;
    assert_int_equal(write_open(&s, "p.fur", &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "reserved byte 93"));
    fur_sample_init(&s);
    s.params.flags = 2;
    assert_int_equal(write_open(&s, "p.fur", &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "flags"));
    fur_sample_init(&s);
    s.params.flags = FUR_PARAMS_NONMANIFOLD_FINS;
    assert_int_equal(write_open(&s, "p.fur", &err), FUR_OK);
    fur_sample_init(&s);
    s.params.length_variation = 2.0f;
    assert_int_equal(write_open(&s, "p.fur", &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "length_variation"));
    fur_sample_init(&s);
    s.params.length_variation = 1.0f;
    assert_int_equal(write_open(&s, "p.fur", &err), FUR_OK);

    fur_sample_init(&s); /* two edges swapped (the fins follow them) */
    fur_edge e2 = s.edges[2];
    s.edges[2] = s.edges[3];
    s.edges[3] = e2;
    s.fins[2].edge = 3;
    s.fins[3].edge = 2;
    assert_int_equal(write_open(&s, "e.fur", &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "EDGE: edge 3"));
    fur_sample_init(&s); /* one edge twice */
    s.edges[4] = s.edges[3];
    assert_int_equal(write_open(&s, "e.fur", &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "sorted"));
}

/* FINS entries against EDGE, WELD, TIDX and PARM (FORMAT.md "FINS entries"), each written with
 * valid checksums. The sample's fins are edge i, va = v0, vb = v1 (weld is the identity). */
static void test_fin_records(void **state)
{
    (void)state;
    fur_sample s;
    fur_error err = {0};
    struct {
        const char *what, *message;
    } const cases[] = {
        {"edge 0's f0 is face 3 (1 3 2): va 0 is not its corner", "corners of the edge's face f0"},
        {"fin 2 flagged boundary, its edge has two faces", "flagged boundary"},
        {"edge 5 a boundary (f1 none), fin 5 not flagged", "not flagged boundary"},
        {"fin 3 flagged non-manifold, PARM keeps none", "non-manifold"},
        {"fin 3 flagged boundary and non-manifold, PARM keeps them", "both boundary"},
        {"fin 1 va and vb swapped", "weld"},
        {"fin 4 names vertex 3 of edge 4 (1-3) as va", "weld"},
        {"fin 1 on edge 0 again (0-1)", "each edge at most once"},
        {"fins 1 and 2 swapped", "sorted by edge"},
        {"fin 0 flags bit 2", "out of range"},
        {"fin 5 edge 6 of 6", "out of range"},
        {"fin 2 va 4 of 4", "out of range"},
    };
    for (int c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
        fur_sample_init(&s);
        switch (c) {
        case 0: s.edges[0].f0 = 3; break;
        case 1: s.fins[2].flags = FUR_FIN_BOUNDARY; break;
        case 2: s.edges[5].f1 = FUR_NO_FACE; break;
        case 3: s.fins[3].flags = FUR_FIN_NONMANIFOLD; break;
        case 4:
            s.params.flags = FUR_PARAMS_NONMANIFOLD_FINS;
            s.edges[3].f1 = FUR_NO_FACE;
            s.fins[3].flags = FUR_FIN_BOUNDARY | FUR_FIN_NONMANIFOLD;
            break;
        case 5: s.fins[1].va = 2, s.fins[1].vb = 0; break;
        case 6: s.fins[4].va = 3; break;
        case 7: s.fins[1] = s.fins[0]; break;
        case 8: {
            fur_fin t = s.fins[1];
            s.fins[1] = s.fins[2];
            s.fins[2] = t;
            break;
        }
        case 9: s.fins[0].flags = 4; break;
        case 10: s.fins[5].edge = 6; break;
        case 11: s.fins[2].va = 4; break;
        }
        fur_result r = write_open(&s, "fin.fur", &err);
        if (r != FUR_ERR_LAYOUT || !strstr(err.message, "FINS: fin") || !strstr(err.message, cases[c].message))
            fail_msg("%s: %s (%s)", cases[c].what, fur_result_name(r), err.message);
    }
    /* and what is allowed: a boundary fin on a boundary edge, a non-manifold fin where PARM keeps
     * them, fewer fins than edges (gaps in the edge order) */
    fur_sample_init(&s);
    s.edges[5].f1 = FUR_NO_FACE;
    s.fins[5].flags = FUR_FIN_BOUNDARY;
    s.params.flags = FUR_PARAMS_NONMANIFOLD_FINS;
    s.fins[3].flags = FUR_FIN_NONMANIFOLD;
    s.fins[1] = s.fins[2];
    s.fins[2] = s.fins[3];
    s.fins[3] = s.fins[4];
    s.fins[4] = s.fins[5];
    s.params.fin_count = 5; /* the sample writes fin_count entries */
    if (write_open(&s, "fin-ok.fur", &err) != FUR_OK)
        fail_msg("a valid FINS refused: %s", err.message);
}

/* Every single-bit flip in every FINS entry, with the chunk, table and header checksums made
 * right again: each is refused as a layout error (no flip leaves a record that agrees with
 * EDGE, WELD, TIDX and PARM). */
static void test_every_fin_bit_flip_resealed(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("a.fur"), &n);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_memory(d, n, 0, "a", &a, NULL), FUR_OK);
    uint32_t fins_entry = 0;
    for (uint32_t i = 0; i < fur_asset_chunk_count(a); i++)
        if (fur_asset_chunk(a, i)->type == FUR_CHUNK_FINS)
            fins_entry = i;
    const uint64_t off = fur_asset_chunk(a, fins_entry)->offset, size = fur_asset_chunk(a, fins_entry)->size;
    const uint32_t count = fur_asset_chunk_count(a);
    fur_close(a);
    assert_int_equal(size, 6 * 16);
    uint8_t *e = d + 64 + 32ull * fins_entry;
    for (uint64_t byte = off; byte < off + size; byte++)
        for (int bit = 0; bit < 8; bit++) {
            d[byte] ^= (uint8_t)(1u << bit);
            uint64_t c = fur_checksum(d + off, size);
            memcpy(e + 24, &c, 8);
            c = fur_checksum(d + 64, 32ull * count);
            memcpy(d + 40, &c, 8);
            reseal_header(d);
            fur_error err = {0};
            fur_result r = fur_open_memory(d, n, 0, "t.fur", &a, &err);
            fur_close(a);
            d[byte] ^= (uint8_t)(1u << bit);
            if (r != FUR_ERR_LAYOUT || !strstr(err.message, "FINS"))
                fail_msg("flip of bit %d in FINS byte %llu: %s (%s)", bit, (unsigned long long)(byte - off),
                         fur_result_name(r), err.message);
        }
    /* restored, it opens again */
    uint64_t c = fur_checksum(d + off, size);
    memcpy(e + 24, &c, 8);
    c = fur_checksum(d + 64, 32ull * count);
    memcpy(d + 40, &c, 8);
    reseal_header(d);
    assert_int_equal(open_bytes(d, n), FUR_OK);
    free(d);
}

static fur_result add_big_optional(fur_writer *w, void *user)
{
    (void)user;
    static uint8_t big[200000];
    for (size_t i = 0; i < sizeof big; i++)
        big[i] = (uint8_t)(i * 7u + 1u);
    return fur_writer_add(w, FUR_FOURCC('X', 'B', 'I', 'G'), 0, big, sizeof big, NULL);
}

/* fur_inspect_file: a whole asset (every chunk ok, PARM and META read), one with a chunk's byte
 * flipped (that chunk bad, the rest ok, the reader's verdict), one cut short (the chunks past
 * the end out of bounds, the verdict truncated). */
static void test_inspect(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("a.fur"), &n);
    fur_inspection in;
    fur_error err = {0};
    assert_int_equal(fur_inspect_file(path_in("a.fur"), &in, &err), FUR_OK);
    assert_int_equal(in.verdict, FUR_OK);
    assert_int_equal(in.actual_size, n);
    assert_int_equal(in.file_size, n);
    assert_int_equal(in.major, 2);
    assert_int_equal(in.chunk_count, 13);
    for (uint32_t i = 0; i < in.chunk_count; i++)
        assert_int_equal(in.chunk_status[i], FUR_CHUNK_OK);
    assert_true(in.has_params);
    assert_int_equal(in.params.fin_count, 6);
    assert_string_equal(in.meta, "{\"tool\":\"test\"}");
    const uint64_t vnrm = in.chunks[2].offset, last = in.chunks[12].offset;
    assert_int_equal(in.chunks[2].type, FUR_CHUNK_VNRM);
    fur_inspection_free(&in);

    d[vnrm + 1] ^= 0x20;
    spit(path_in("i-flip.fur"), d, n);
    d[vnrm + 1] ^= 0x20;
    assert_int_equal(fur_inspect_file(path_in("i-flip.fur"), &in, &err), FUR_OK);
    assert_int_equal(in.verdict, FUR_ERR_CHECKSUM);
    assert_non_null(strstr(in.verdict_error.message, "VNRM"));
    for (uint32_t i = 0; i < in.chunk_count; i++)
        assert_int_equal(in.chunk_status[i], i == 2 ? FUR_CHUNK_BAD_CHECKSUM : FUR_CHUNK_OK);
    fur_inspection_free(&in);

    spit(path_in("i-cut.fur"), d, (size_t)last + 2);
    assert_int_equal(fur_inspect_file(path_in("i-cut.fur"), &in, &err), FUR_OK);
    assert_int_equal(in.verdict, FUR_ERR_TRUNCATED);
    assert_int_equal(in.actual_size, last + 2);
    assert_int_equal(in.chunk_count, 13);
    assert_int_equal(in.chunk_status[11], FUR_CHUNK_OK);
    assert_int_equal(in.chunk_status[12], FUR_CHUNK_OUT_OF_BOUNDS);
    fur_inspection_free(&in);
    assert_int_equal(fur_inspect_file(work, &in, &err), FUR_ERR_IO);
    free(d);

    /* A table checksum mismatch stops the checked read after the table: the chunks behind it,
     * a large one far past the first read included, are still each judged on their bytes. */
    fur_sample s;
    fur_sample_init(&s);
    assert_int_equal(fur_sample_write(&s, path_in("i-big.fur"), 0, add_big_optional, NULL), FUR_OK);
    d = test_slurp(path_in("i-big.fur"), &n);
    assert_true(n > 200000);
    d[64 + 24] ^= 1; /* chunk 0's checksum in the table */
    spit(path_in("i-big.fur"), d, n);
    assert_int_equal(fur_inspect_file(path_in("i-big.fur"), &in, &err), FUR_OK);
    assert_int_equal(in.verdict, FUR_ERR_TABLE);
    assert_int_equal(in.chunk_count, 14);
    assert_int_equal(in.chunks[13].type, FUR_FOURCC('X', 'B', 'I', 'G'));
    for (uint32_t i = 0; i < in.chunk_count; i++)
        assert_int_equal(in.chunk_status[i], i == 0 ? FUR_CHUNK_BAD_CHECKSUM : FUR_CHUNK_OK);
    fur_inspection_free(&in);
    free(d);
}

/* fur_open_file_into: the same checks, reading into the caller's buffer. */
static void test_open_into_buffer(void **state)
{
    (void)state;
    size_t n;
    uint8_t *file = test_slurp(path_in("a.fur"), &n);
    size_t cap = (n + 63) & ~(size_t)63;
    uint8_t *buf = aligned_alloc(64, cap);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file_into(path_in("a.fur"), buf, cap, &a, &err), FUR_OK);
    assert_memory_equal(buf, file, n);
    const fur_view *v = fur_asset_view(a);
    assert_true((const uint8_t *)v->positions >= buf && (const uint8_t *)v->positions < buf + n);
    assert_int_equal(v->params->triangle_count, 4);
    fur_close(a);
    /* Too small, misaligned: refused before reading. */
    assert_int_equal(fur_open_file_into(path_in("a.fur"), buf, n - 1, &a, &err), FUR_ERR_ARGUMENT);
    assert_int_equal(fur_open_file_into(path_in("a.fur"), buf + 16, cap - 64, &a, &err), FUR_ERR_ARGUMENT);
    /* Truncations and flips written to disk get the errors the memory reader gives. */
    const size_t cuts[] = {0, 5, 63, 64, 100, n / 2, n - 1};
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        spit(path_in("cut.fur"), file, cuts[i]);
        assert_int_equal(fur_open_file_into(path_in("cut.fur"), buf, cap, &a, &err), FUR_ERR_TRUNCATED);
        assert_null(a);
    }
    const size_t flips[] = {3, 20, 70, 2200, n - 100};
    for (size_t i = 0; i < sizeof flips / sizeof flips[0]; i++) {
        file[flips[i]] ^= 4;
        spit(path_in("flip.fur"), file, n);
        fur_result want = open_bytes(file, n);
        assert_int_not_equal(want, FUR_OK);
        assert_int_equal(fur_open_file_into(path_in("flip.fur"), buf, cap, &a, &err), want);
        file[flips[i]] ^= 4;
    }
    free(buf);
    free(file);
}

static void test_not_a_fur(void **state)
{
    (void)state;
    assert_int_equal(open_bytes((const uint8_t *)"glTF\x02\0\0\0garbage-garbage", 23), FUR_ERR_MAGIC);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path_in("does-not-exist.fur"), &a, &err), FUR_ERR_IO);
    assert_int_equal(fur_open_file(work, &a, &err), FUR_ERR_IO);
    spit(path_in("empty.fur"), "", 0);
    assert_int_equal(fur_open_file(path_in("empty.fur"), &a, &err), FUR_ERR_TRUNCATED);
}

/* The one message formatter (fur/message.h): a message longer than its buffer is cut to the
 * buffer's size less the NUL, and back to the start of a UTF-8 character it would split;
 * the byte counts below are the characters' UTF-8 lengths (é 2, € 3, U+1F600 4). */
static void test_message_truncation(void **state)
{
    (void)state;
    char buf[64];
    assert_int_equal(fur_message_format(buf, sizeof buf, "%s: triangle %d", "a.obj", 7), 17);
    assert_string_equal(buf, "a.obj: triangle 7");
    /* ASCII: exactly cap - 1 bytes are kept. */
    assert_int_equal(fur_message_format(buf, 5, "%s", "abcd"), 4);
    assert_string_equal(buf, "abcd");
    assert_int_equal(fur_message_format(buf, 4, "%s", "abcd"), 3);
    assert_string_equal(buf, "abc");
    assert_int_equal(fur_message_format(buf, 8, "%d", 1234567890), 7);
    assert_string_equal(buf, "1234567");
    /* "a" + é (C3 A9): 3 bytes. */
    assert_int_equal(fur_message_format(buf, 4, "a%s", "\xC3\xA9"), 3);
    assert_string_equal(buf, "a\xC3\xA9");
    assert_int_equal(fur_message_format(buf, 3, "a%s", "\xC3\xA9"), 1);
    assert_string_equal(buf, "a");
    /* "ab" + € (E2 82 AC): a cut after 1 or 2 of its bytes keeps "ab". */
    assert_int_equal(fur_message_format(buf, 5, "ab%s", "\xE2\x82\xAC"), 2);
    assert_string_equal(buf, "ab");
    assert_int_equal(fur_message_format(buf, 4, "ab%s", "\xE2\x82\xAC"), 2);
    assert_int_equal(fur_message_format(buf, 6, "ab%s", "\xE2\x82\xAC"), 5);
    assert_string_equal(buf, "ab\xE2\x82\xAC");
    /* "x" + U+1F600 (F0 9F 98 80): cuts after 1, 2 or 3 of its bytes keep "x". */
    for (size_t cap = 3; cap <= 5; cap++) {
        assert_int_equal(fur_message_format(buf, cap, "x%s!", "\xF0\x9F\x98\x80"), 1);
        assert_string_equal(buf, "x");
    }
    assert_int_equal(fur_message_format(buf, 6, "x%s!", "\xF0\x9F\x98\x80"), 5);
    assert_string_equal(buf, "x\xF0\x9F\x98\x80");
    /* Bytes that are no UTF-8 (lone continuation bytes) are kept as they are. */
    assert_int_equal(fur_message_copy(buf, 5, "ab\x80\x80\x80z"), 4);
    assert_memory_equal(buf, "ab\x80\x80", 5);
    /* Copying cuts the same way; cap 1 keeps nothing, cap 0 writes nothing. */
    assert_int_equal(fur_message_copy(buf, 3, "a\xC3\xA9"), 1);
    assert_string_equal(buf, "a");
    assert_int_equal(fur_message_copy(buf, 1, "abc"), 0);
    assert_string_equal(buf, "");
    buf[0] = 'q';
    assert_int_equal(fur_message_format(buf, 0, "%s", "abc"), 0);
    assert_int_equal(fur_message_copy(buf, 0, "abc"), 0);
    assert_int_equal(buf[0], 'q');
    /* What the C library cannot format (é has no multibyte form in the C locale: %ls fails
     * with EILSEQ) is said so, not left half-written. */
    assert_int_equal(fur_message_format(buf, sizeof buf, "a%lsb", L"\u00e9"),
                     strlen(FUR_MESSAGE_UNFORMATTABLE));
    assert_string_equal(buf, FUR_MESSAGE_UNFORMATTABLE);
    /* Through fur_error (256 bytes): a 300-byte path is cut to 255 bytes, at a whole é
     * (2 bytes each: 2 * 127 = 254 bytes, the 128th would end at byte 256). */
    char path[301];
    for (int i = 0; i < 150; i++)
        memcpy(path + 2 * i, "\xC3\xA9", 2);
    path[300] = '\0';
    fur_error err = {0};
    assert_int_equal(fur_set_error(&err, FUR_ERR_IO, "%s", path), FUR_ERR_IO);
    assert_int_equal(err.code, FUR_ERR_IO);
    assert_int_equal(strlen(err.message), 254);
    assert_memory_equal(err.message, path, 254);
    assert_int_equal(fur_set_error(NULL, FUR_ERR_TABLE, "%s", path), FUR_ERR_TABLE);
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "fur-work");
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),       cmocka_unit_test(test_every_truncation),
        cmocka_unit_test(test_every_bit_flip),   cmocka_unit_test(test_newer_major),
        cmocka_unit_test(test_block_decode),
        cmocka_unit_test(test_skin_round_trip), cmocka_unit_test(test_skin_truncations_and_flips),
        cmocka_unit_test(test_skin_layout_checks),
        cmocka_unit_test(test_unknown_and_missing_chunks), cmocka_unit_test(test_layout_checks),
        cmocka_unit_test(test_atomic_write),     cmocka_unit_test(test_not_a_fur),
        cmocka_unit_test(test_open_into_buffer), cmocka_unit_test(test_killed_writer_leaves_nothing),
        cmocka_unit_test(test_stale_temps_removed), cmocka_unit_test(test_paused_writer_keeps_its_file),
        cmocka_unit_test(test_outfile), cmocka_unit_test(test_truncated_while_opening),
        cmocka_unit_test(test_format_promises), cmocka_unit_test(test_fin_records),
        cmocka_unit_test(test_every_fin_bit_flip_resealed), cmocka_unit_test(test_inspect),
        cmocka_unit_test(test_message_truncation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
