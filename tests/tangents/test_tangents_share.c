/* test_tangents_share.c — the MikkTSpace corner shares (libbake/src/blocks/tangents_share.c).
 *
 * The shares of several corners at once (eight lanes in AVX, four in SSE2, as
 * the processor has them) must be the bits of the one-corner version, on random fans and on the corner cases of its formula:
 * zero edges, straight and folded corners (the cosine clamped to +-1), dP/du along the
 * normal (nothing left to normalise). So must the groups' frames normalised several at
 * once, and the triangles' flags and dP/du (steps 2 and 3).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tangents_mikk.h"

static uint32_t bits(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static float rnd(void) /* in [-1, 1) */
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (float)((double)(rng_state >> 40) / (double)(1ull << 23) - 1.0);
}

/* k corners around p, normal n: random edges and dP/du, with the special cases mixed in;
 * the shares on each lane width against one at a time. */
static void check_fan(const float *p, const float *n, size_t k, int kind)
{
    enum { MAXK = 24, STRIDE = 24 };
    float in[15 * STRIDE] = {0}, out[3 * STRIDE];
    assert_true(k <= MAXK);
    for (size_t i = 0; i < k; i++) {
        float a[3], b[3], os[3];
        for (int c = 0; c < 3; c++) {
            a[c] = p[c] + rnd();
            b[c] = p[c] + rnd();
            os[c] = rnd();
        }
        switch ((kind + i) % 7) {
        case 1: /* a zero edge */
            memcpy(a, p, sizeof a);
            break;
        case 2: /* straight: b on the far side of p from a, same line */
            for (int c = 0; c < 3; c++)
                b[c] = p[c] - 2 * (a[c] - p[c]);
            break;
        case 3: /* folded: b on a's side */
            for (int c = 0; c < 3; c++)
                b[c] = p[c] + 3 * (a[c] - p[c]);
            break;
        case 4: /* dP/du along the normal, and the edges too */
            memcpy(os, n, sizeof os);
            for (int c = 0; c < 3; c++)
                a[c] = p[c] + 2 * n[c];
            break;
        case 5: /* a zero dP/du (a triangle without one) */
            os[0] = os[1] = os[2] = 0;
            break;
        default:
            break;
        }
        for (int c = 0; c < 3; c++) {
            in[c * STRIDE + i] = p[c];
            in[(3 + c) * STRIDE + i] = n[c];
            in[(6 + c) * STRIDE + i] = a[c];
            in[(9 + c) * STRIDE + i] = b[c];
            in[(12 + c) * STRIDE + i] = os[c];
        }
    }
    const int widths[] = {0, 8, 4, 1};
    for (size_t wi = 0; wi < sizeof widths / sizeof *widths; wi++) {
        memset(out, 0xff, sizeof out);
        const size_t lanes = bake__mikk_shares(k, in, STRIDE, out, widths[wi]);
        for (size_t i = 0; i < k; i++) {
            const float *col = &in[i];
            const float pp[3] = {col[0], col[STRIDE], col[2 * STRIDE]};
            const float nn[3] = {col[3 * STRIDE], col[4 * STRIDE], col[5 * STRIDE]};
            const float a[3] = {col[6 * STRIDE], col[7 * STRIDE], col[8 * STRIDE]};
            const float b[3] = {col[9 * STRIDE], col[10 * STRIDE], col[11 * STRIDE]};
            const float os[3] = {col[12 * STRIDE], col[13 * STRIDE], col[14 * STRIDE]};
            float one[3];
            bake__mikk_share1(pp, nn, a, b, os, one);
            for (int c = 0; c < 3; c++)
                if (bits(one[c]) != bits(out[c * STRIDE + i]))
                    fail_msg("fan of %zu (kind %d, %zu lanes), corner %zu, component %d: %a, one at a time %a", k,
                             kind, lanes, i, c, (double)out[c * STRIDE + i], (double)one[c]);
        }
    }
}

static void test_shares_match_one_at_a_time(void **state)
{
    (void)state;
    for (int round = 0; round < 400; round++) {
        float p[3] = {10 * rnd(), 10 * rnd(), 10 * rnd()}, n[3] = {rnd(), rnd(), rnd()};
        const float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int c = 0; c < 3; c++)
            n[c] = len > 0 ? n[c] / len : 0;
        check_fan(p, n, 1 + (size_t)round % 24, round);
    }
    /* a flat fan: the corner angles of a regular hexagon, cos exactly +-0.5 */
    const float p[3] = {0, 0, 0}, n[3] = {0, 0, 1};
    check_fan(p, n, 6, 6);
}

/* The frames' normalisation several at a time against normalize_safe one at a time, on
 * random sums, zero ones (kept as they are), huge and tiny ones; w untouched. */
static void test_normalize_matches_one_at_a_time(void **state)
{
    (void)state;
    enum { N = 203 };
    static float frames[4 * N], out[4 * N];
    for (size_t i = 0; i < N; i++) {
        const float scale = i % 5 == 0 ? 0.0f : i % 5 == 1 ? 1e18f : i % 5 == 2 ? 1e-18f : 3.0f;
        for (int c = 0; c < 3; c++)
            frames[4 * i + c] = scale * rnd();
        frames[4 * i + 3] = i % 2 ? 1.0f : -1.0f;
    }
    const int widths[] = {0, 4, 1};
    for (size_t wi = 0; wi < sizeof widths / sizeof *widths; wi++) {
        memcpy(out, frames, sizeof out);
        bake__mikk_normalize(out, N, widths[wi]);
        for (size_t i = 0; i < N; i++) {
            const vec3 v = normalize_safe(load3(&frames[4 * i]));
            const float want[4] = {v.x, v.y, v.z, frames[4 * i + 3]};
            for (int c = 0; c < 4; c++)
                if (bits(want[c]) != bits(out[4 * i + c]))
                    fail_msg("frame %zu (lanes %d), component %d: %a, one at a time %a", i, widths[wi], c,
                             (double)out[4 * i + c], (double)want[c]);
        }
    }
    /* a hand value: (3, 0, 4) / 5 */
    float f[4] = {3, 0, 4, -1};
    bake__mikk_normalize(f, 1, 0);
    assert_true(f[0] == 0.6f && f[1] == 0 && f[2] == 0.8f && f[3] == -1);
}

/* Steps 2 and 3 several triangles at a time against one at a time, flags and dP/du, on
 * random triangles and the cases that set the flags: corners at equal positions
 * (degenerate), zero UV area, UVs along a line, mirrored UVs, an edge with no length in
 * UV (a zero dP/du), tiny areas near FLT_MIN. */
static void test_tris_match_one_at_a_time(void **state)
{
    (void)state;
    enum { K = 61, STRIDE = 64 };
    float in[15 * STRIDE] = {0}, os[3 * STRIDE];
    uint8_t flags[STRIDE + 8];
    for (size_t i = 0; i < K; i++) {
        float v[9], t[6];
        for (int c = 0; c < 9; c++)
            v[c] = rnd();
        for (int c = 0; c < 6; c++)
            t[c] = rnd();
        switch (i % 9) {
        case 1: /* corners 1 and 3 at one position */
            memcpy(&v[6], &v[0], 3 * sizeof *v);
            break;
        case 2: /* zero UV area: all three UVs equal */
            t[2] = t[4] = t[0], t[3] = t[5] = t[1];
            break;
        case 3: /* UVs on a line */
            t[4] = 2 * t[2] - t[0], t[5] = 2 * t[3] - t[1];
            break;
        case 4: /* mirrored: u negated */
            t[0] = -t[0], t[2] = -t[2], t[4] = -t[4];
            break;
        case 5: /* v the same at all corners: dP/dv has no length */
            t[3] = t[5] = t[1];
            break;
        case 6: /* a UV area near FLT_MIN */
            for (int c = 0; c < 6; c++)
                t[c] *= 1e-19f;
            break;
        case 7: /* corners 2 and 3 at one position */
            memcpy(&v[6], &v[3], 3 * sizeof *v);
            break;
        default:
            break;
        }
        for (int c = 0; c < 9; c++)
            in[c * STRIDE + i] = v[c];
        for (int c = 0; c < 6; c++)
            in[(9 + c) * STRIDE + i] = t[c];
    }
    const int widths[] = {0, 8, 4, 1};
    int seen[16] = {0};
    for (size_t wi = 0; wi < sizeof widths / sizeof *widths; wi++) {
        memset(os, 0xff, sizeof os);
        memset(flags, 0xff, sizeof flags);
        const size_t lanes = bake__mikk_tris(K, in, STRIDE, os, flags, widths[wi]);
        for (size_t i = 0; i < K; i++) {
            float v[9], t[6], one[3];
            for (int c = 0; c < 9; c++)
                v[c] = in[c * STRIDE + i];
            for (int c = 0; c < 6; c++)
                t[c] = in[(9 + c) * STRIDE + i];
            const uint8_t f = bake__mikk_tri1(v, v + 3, v + 6, t, t + 2, t + 4, one);
            seen[f & 15] = 1;
            if (f != flags[i])
                fail_msg("triangle %zu (%zu lanes): flags %u, one at a time %u", i, lanes, flags[i], f);
            for (int c = 0; c < 3; c++)
                if (bits(one[c]) != bits(os[c * STRIDE + i]))
                    fail_msg("triangle %zu (%zu lanes), dP/du %d: %a, one at a time %a", i, lanes, c,
                             (double)os[c * STRIDE + i], (double)one[c]);
        }
    }
    /* every kind of triangle met: degenerate (1), group with any (4, 12), good (0, 8) */
    assert_true(seen[1] && seen[4] && seen[12] && seen[0] && seen[8]);
}

/* The share itself against a hand computation: a right angle in the plane of the normal
 * +z, dP/du (1, 0, 1) projected to (1, 0, 0): share = pi / 2 * (1, 0, 0). */
static void test_share_right_angle(void **state)
{
    (void)state;
    const float p[3] = {0, 0, 0}, n[3] = {0, 0, 1}, a[3] = {2, 0, 5}, b[3] = {0, 3, -1}, os[3] = {1, 0, 1};
    float s[3];
    bake__mikk_share1(p, n, a, b, os, s);
    assert_true(fabsf(s[0] - (float)(3.14159265358979323846 / 2)) <= 1e-6f);
    assert_true(s[1] == 0 && s[2] == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shares_match_one_at_a_time),
        cmocka_unit_test(test_normalize_matches_one_at_a_time),
        cmocka_unit_test(test_tris_match_one_at_a_time),
        cmocka_unit_test(test_share_right_angle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
