/* test_clip.c — the clip sampler (furrt/clip.h) against values worked out by hand from
 * the keyframes: LINEAR (lerp; slerp with the shortest-path case), STEP, CUBICSPLINE
 * (tangents scaled by the key interval), looping and clamping, rest values for what a
 * clip does not animate, world and skinning matrices up a hierarchy; and hostile clips
 * refused by the reader at load, before a sampler could see them. No GL needed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fur_sample.h"
#include "furrt/clip.h"

#define S45 0.70710678118654752
#define S225 0.38268343236508977 /* sin 22.5 deg */
#define C225 0.92387953251128676 /* cos 22.5 deg */

static fur_joint g_joints[2];
static fur_channel g_ch[4];
static fur_clip g_clip;
static fur_view g_v;

/* Two joints: 0 a root with base = translation (0, 0, 5) and rest translation (1, 0, 0);
 * 1 its child, rest translation (0, 2, 0), inverse bind = translation (0, -1, 0). */
static void setup_skin(void)
{
    memset(g_joints, 0, sizeof g_joints);
    for (int j = 0; j < 2; j++) {
        g_joints[j].parent = j - 1;
        g_joints[j].rotation[3] = 1;
        g_joints[j].scale[0] = g_joints[j].scale[1] = g_joints[j].scale[2] = 1;
        for (int e = 0; e < 16; e += 5)
            g_joints[j].base[e] = g_joints[j].inverse_bind[e] = 1;
    }
    g_joints[0].base[14] = 5;
    g_joints[0].translation[0] = 1;
    g_joints[1].translation[1] = 2;
    g_joints[1].inverse_bind[13] = -1;
    memset(&g_v, 0, sizeof g_v);
    g_v.joint_count = 2;
    g_v.joints = g_joints;
    g_clip = (fur_clip){"Test", 4, 3.0f, 0, g_ch};
    g_v.clip_count = 1;
    g_v.clips = &g_clip;
}

static void one_channel(uint32_t joint, uint32_t path, uint32_t interp, uint32_t keys, const float *times,
                        const float *values)
{
    setup_skin();
    g_ch[0] = (fur_channel){joint, path, interp, keys, times, values};
    g_clip.channel_count = 1;
}

static furrt_trs at(float t, furrt_clip_wrap wrap)
{
    furrt_trs local[2];
    assert_int_equal(furrt_clip_sample_local(&g_v, 0, t, wrap, local), FURRT_CLIP_OK);
    return local[g_ch[0].joint];
}

static void near(double got, double want)
{
    if (fabs(got - want) > 1e-5)
        fail_msg("%.9g, expected %.9g", got, want);
}

/* translation (0,0,0) at 0 to (4,2,0) at 2: at 0.5 a quarter of the way. */
static void test_linear_translation(void **state)
{
    (void)state;
    static const float t[2] = {0, 2}, v[6] = {0, 0, 0, 4, 2, 0};
    one_channel(1, FUR_ANIM_TRANSLATION, FUR_INTERP_LINEAR, 2, t, v);
    furrt_trs p = at(0.5f, FURRT_CLIP_CLAMP);
    near(p.t[0], 1); near(p.t[1], 0.5); near(p.t[2], 0);
    p = at(2.5f, FURRT_CLIP_CLAMP); /* past the last key: the last value */
    near(p.t[0], 4); near(p.t[1], 2);
    /* the rotation and scale it does not animate keep their rest values */
    near(p.r[3], 1); near(p.s[0], 1);
}

/* STEP: x = 1, 5, 9 at 0, 1, 2: the key at or before. */
static void test_step(void **state)
{
    (void)state;
    static const float t[3] = {0, 1, 2}, v[9] = {1, 0, 0, 5, 0, 0, 9, 0, 0};
    one_channel(0, FUR_ANIM_SCALE, FUR_INTERP_STEP, 3, t, v);
    near(at(0.99f, FURRT_CLIP_CLAMP).s[0], 1);
    near(at(1.0f, FURRT_CLIP_CLAMP).s[0], 5);
    near(at(1.5f, FURRT_CLIP_CLAMP).s[0], 5);
    near(at(2.9f, FURRT_CLIP_CLAMP).s[0], 9);
}

/* identity to 90 deg about z: half way is 45 deg about z = (0, 0, sin 22.5, cos 22.5). */
static void test_slerp(void **state)
{
    (void)state;
    static const float t[2] = {0, 1}, v[8] = {0, 0, 0, 1, 0, 0, (float)S45, (float)S45};
    one_channel(1, FUR_ANIM_ROTATION, FUR_INTERP_LINEAR, 2, t, v);
    furrt_trs p = at(0.5f, FURRT_CLIP_CLAMP);
    near(p.r[0], 0); near(p.r[1], 0); near(p.r[2], S225); near(p.r[3], C225);
    /* a quarter: 22.5 deg = (0, 0, sin 11.25, cos 11.25) (slerp, not nlerp, keeps the speed even) */
    p = at(0.25f, FURRT_CLIP_CLAMP);
    near(p.r[2], sin(11.25 * 3.14159265358979323846 / 180)); near(p.r[3], cos(11.25 * 3.14159265358979323846 / 180));
}

/* The same 90 deg stored as -q: the shortest path still turns 45 deg about +z half way
 * (the long way would be 135 deg about -z: (0, 0, -0.924, 0.383)). */
static void test_slerp_shortest_path(void **state)
{
    (void)state;
    static const float t[2] = {0, 1}, v[8] = {0, 0, 0, 1, 0, 0, (float)-S45, (float)-S45};
    one_channel(1, FUR_ANIM_ROTATION, FUR_INTERP_LINEAR, 2, t, v);
    furrt_trs p = at(0.5f, FURRT_CLIP_CLAMP);
    near(p.r[2], S225); near(p.r[3], C225);
    near(sqrt(p.r[0] * p.r[0] + p.r[1] * p.r[1] + p.r[2] * p.r[2] + p.r[3] * p.r[3]), 1);
}

/* Keys at 1 and 3 (dt = 2): v0 = 0 with out-tangent b0 = 1, v1 = 2 with in-tangent a1 = 3.
 * At t = 2 (u = 1/2): h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8:
 * p = 0 + 2 (1/8) 1 + (1/2) 2 + 2 (-1/8) 3 = 0.25 + 1 - 0.75 = 0.5 (unscaled tangents: 0.75).
 * At t = 1.5 (u = 1/4): h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64:
 * p = 2 (9/64) + (5/32) 2 - 2 (3/64) 3 = 18/64 + 20/64 - 18/64 = 20/64 = 0.3125. */
static void test_cubicspline(void **state)
{
    (void)state;
    static const float t[2] = {1, 3};
    /* per key: in-tangent, value, out-tangent (x only; y, z zero) */
    static const float v[18] = {9, 0, 0, 0, 0, 0, 1, 0, 0, /* key 0: a0 = 9 (unused), v0 = 0, b0 = 1 */
                                3, 0, 0, 2, 0, 0, 7, 0, 0 /* key 1: a1 = 3, v1 = 2, b1 = 7 (unused) */};
    one_channel(0, FUR_ANIM_TRANSLATION, FUR_INTERP_CUBICSPLINE, 2, t, v);
    near(at(2.0f, FURRT_CLIP_CLAMP).t[0], 0.5);
    near(at(1.5f, FURRT_CLIP_CLAMP).t[0], 0.3125);
    near(at(0.5f, FURRT_CLIP_CLAMP).t[0], 0); /* before the first key: its value */
    near(at(3.0f, FURRT_CLIP_CLAMP).t[0], 2);
}

/* A CUBICSPLINE rotation comes out normalised: between identity and 90 deg about z
 * with zero tangents, at u = 1/2: h00 = h01 = 1/2, so (0, 0, S45/2, (1 + S45)/2), normalised. */
static void test_cubicspline_rotation_normalised(void **state)
{
    (void)state;
    static const float t[2] = {0, 1};
    static const float v[24] = {0, 0, 0, 0, 0, 0, 0, 1,         0, 0, 0, 0,
                                0, 0, 0, 0, 0, 0, (float)S45, (float)S45, 0, 0, 0, 0};
    one_channel(1, FUR_ANIM_ROTATION, FUR_INTERP_CUBICSPLINE, 2, t, v);
    furrt_trs p = at(0.5f, FURRT_CLIP_CLAMP);
    const double z = S45 / 2, w = (1 + S45) / 2, l = sqrt(z * z + w * w);
    near(p.r[2], z / l); near(p.r[3], w / l);
}

/* duration 3: 3.5 loops to 0.5 and -0.5 to 2.5; clamped, 3.5 is 3. */
static void test_loop_and_clamp(void **state)
{
    (void)state;
    static const float t[2] = {0, 3}, v[6] = {0, 0, 0, 3, 0, 0};
    one_channel(0, FUR_ANIM_TRANSLATION, FUR_INTERP_LINEAR, 2, t, v);
    near(furrt_clip_time(&g_v, 0, 3.5f, FURRT_CLIP_LOOP), 0.5);
    near(furrt_clip_time(&g_v, 0, -0.5f, FURRT_CLIP_LOOP), 2.5);
    near(furrt_clip_time(&g_v, 0, 3.5f, FURRT_CLIP_CLAMP), 3);
    near(furrt_clip_time(&g_v, 0, -1.0f, FURRT_CLIP_CLAMP), 0);
    near(at(3.5f, FURRT_CLIP_LOOP).t[0], 0.5);
    near(at(7.0f, FURRT_CLIP_CLAMP).t[0], 3);
}

/* Rest pose up the hierarchy: world0 = base0 T0 = translation (1, 0, 5); joint 1 rotated
 * 90 deg about z by the clip: world1 = world0 T1 R1, origin at (1, 2, 5), its x axis
 * along +y. skinning1 = world1 * translation (0, -1, 0): the point (0, 1, 0) goes to
 * world1's origin (1, 2, 5), and (1, 1, 0) to (1, 3, 5). */
static void test_world_and_skinning(void **state)
{
    (void)state;
    static const float t[1] = {0}, v[4] = {0, 0, (float)S45, (float)S45};
    one_channel(1, FUR_ANIM_ROTATION, FUR_INTERP_STEP, 1, t, v);
    furrt_trs local[2];
    float world[32], skin[32];
    assert_int_equal(furrt_clip_skinning(&g_v, 0, 0.0f, FURRT_CLIP_LOOP, local, world, skin), FURRT_CLIP_OK);
    near(world[12], 1); near(world[13], 0); near(world[14], 5);
    near(world[16 + 12], 1); near(world[16 + 13], 2); near(world[16 + 14], 5);
    near(world[16 + 0], 0); near(world[16 + 1], 1); /* x axis along +y */
    const float p[2][3] = {{0, 1, 0}, {1, 1, 0}};
    const double want[2][3] = {{1, 2, 5}, {1, 3, 5}};
    for (int i = 0; i < 2; i++)
        for (int r = 0; r < 3; r++)
            near(skin[16 + r] * p[i][0] + skin[16 + 4 + r] * p[i][1] + skin[16 + 8 + r] * p[i][2] + skin[16 + 12 + r],
                 want[i][r]);
    /* the rest pose (clip -1): joint 1 unrotated, skinning1 maps (0, 1, 0) to (1, 2, 5) as well */
    assert_int_equal(furrt_clip_skinning(&g_v, -1, 0.0f, FURRT_CLIP_LOOP, local, world, skin), FURRT_CLIP_OK);
    near(world[16 + 0], 1); near(skin[16 + 4 + 0] + skin[16 + 12 + 0], 1); near(skin[16 + 4 + 1] + skin[16 + 13], 2);
}

static void test_arguments(void **state)
{
    (void)state;
    setup_skin();
    furrt_trs local[2];
    float world[32], skin[32];
    assert_int_equal(furrt_clip_sample_local(&g_v, 1, 0, FURRT_CLIP_LOOP, local), FURRT_CLIP_ERR_ARGUMENT);
    assert_int_equal(furrt_clip_skinning(NULL, 0, 0, FURRT_CLIP_LOOP, local, world, skin), FURRT_CLIP_ERR_ARGUMENT);
    assert_int_equal(furrt_skin_matrices(&g_v, world, world), FURRT_CLIP_ERR_ARGUMENT);
    fur_view none;
    memset(&none, 0, sizeof none);
    assert_int_equal(furrt_clip_sample_local(&none, -1, 0, FURRT_CLIP_LOOP, local), FURRT_CLIP_ERR_ARGUMENT);
    assert_int_equal(furrt_clip_find(&g_v, "Test"), 0);
    assert_int_equal(furrt_clip_find(&g_v, "Tes"), -1);
}

/* A clip from a file: the sample asset's "Wave" (FORMAT.md bytes written by fur_sample.h),
 * then hostile versions refused by the reader, so a sampler never gets them. */
static void test_from_file_and_hostile(void **state)
{
    const char *dir = *state;
    char path[1100];
    snprintf(path, sizeof path, "%s/clip.fur", dir);
    fur_sample s;
    fur_sample_init(&s);
    fur_sample_skin k;
    fur_sample_skin_init(&k);
    assert_int_equal(fur_sample_write(&s, path, 0, fur_sample_add_skin, &k), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    int c = furrt_clip_find(v, "Wave");
    assert_int_equal(c, 0);
    furrt_trs local[2];
    /* channel 0: joint 1 rotation, identity to 90 deg about z over 1 s: at 0.5, 45 deg */
    assert_int_equal(furrt_clip_sample_local(v, c, 0.5f, FURRT_CLIP_CLAMP, local), FURRT_CLIP_OK);
    near(local[1].r[2], S225); near(local[1].r[3], C225);
    /* channel 1: joint 0 translation x, 0 to 2 over 0.5 s, zero tangents: at 0.5 its last key, 2;
     * at 0.25 (u = 1/2) h01 = 1/2: 1 */
    near(local[0].t[0], 2);
    assert_int_equal(furrt_clip_sample_local(v, c, 0.25f, FURRT_CLIP_CLAMP, local), FURRT_CLIP_OK);
    near(local[0].t[0], 1);
    fur_close(a);
    /* hostile: non-increasing times, NaN value, 10^9 keys, joint out of range */
    const struct { size_t off; uint32_t bits; } bad[] = {
        {56, 0}, {120, 0x7fc00000u}, {48, 1000000000u}, {36, 2},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fur_sample_skin_init(&k);
        fur_sample_put32(k.anim, bad[i].off, bad[i].bits);
        assert_int_equal(fur_sample_write(&s, path, 0, fur_sample_add_skin, &k), FUR_OK);
        a = NULL;
        assert_int_equal(fur_open_file(path, &a, &err), FUR_ERR_LAYOUT);
        assert_null(a);
        assert_non_null(strstr(err.message, "ANIM"));
    }
    remove(path);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_clip WORKDIR\n");
        return 2;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_translation),
        cmocka_unit_test(test_step),
        cmocka_unit_test(test_slerp),
        cmocka_unit_test(test_slerp_shortest_path),
        cmocka_unit_test(test_cubicspline),
        cmocka_unit_test(test_cubicspline_rotation_normalised),
        cmocka_unit_test(test_loop_and_clamp),
        cmocka_unit_test(test_world_and_skinning),
        cmocka_unit_test(test_arguments),
        cmocka_unit_test_prestate(test_from_file_and_hostile, argv[1]),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
