/* tangents_share.c — step 6 of MikkTSpace (tangents_mikk.c) per corner: the corner's
 * share of its group's tangent, its angle (between its edges, in the plane of the vertex
 * normal) times its triangle's dP/du projected onto that plane (EvalTspace without the
 * sum), and the arc cosine that angle takes.
 *
 * The corners of one welded vertex are computed together, four at a time in SSE2 where
 * the compiler targets it: the same float operations in the same order on each lane as
 * bake__mikk_share1 on one corner (no fused multiply-add: ISO C11 does not contract), so
 * the same bits. The arc cosine is fdlibm's acosf (below, with its notice), which is the
 * one glibc's libm runs for floats (Debian 12, glibc 2.36: __ieee754_acosf, the same
 * constants and operations): our own copy gives its bits on every C library, and a vector
 * form of it. Lanes outside its main ranges (|x| >= 1, |x| <= 2^-26, NaN) are redone one
 * at a time.
 *
 * fdlibm's e_acosf.c (FreeBSD's and glibc's sysdeps/ieee754/flt-32):
 * Conversion to float by Ian Lance Taylor, Cygnus Support, ian@cygnus.com.
 * ====================================================
 * Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
 *
 * Developed at SunPro, a Sun Microsystems, Inc. business.
 * Permission to use, copy, modify, and distribute this
 * software is freely granted, provided that this notice
 * is preserved.
 * ====================================================
 */
#include "tangents_internal.h"

#include <math.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

static const float one = 1.0000000000e+00f,  /* 0x3F800000 */
    pi = 3.1415925026e+00f,                  /* 0x40490fda */
    pio2_hi = 1.5707962513e+00f,             /* 0x3fc90fda */
    pio2_lo = 7.5497894159e-08f,             /* 0x33a22168 */
    pS0 = 1.6666667163e-01f,                 /* 0x3e2aaaab */
    pS1 = -3.2556581497e-01f,                /* 0xbea6b090 */
    pS2 = 2.0121252537e-01f,                 /* 0x3e4e0aa8 */
    pS3 = -4.0055535734e-02f,                /* 0xbd241146 */
    pS4 = 7.9153501429e-04f,                 /* 0x3a4f7f04 */
    pS5 = 3.4793309169e-05f,                 /* 0x3811ef08 */
    qS1 = -2.4033949375e+00f,                /* 0xc019d139 */
    qS2 = 2.0209457874e+00f,                 /* 0x4001572d */
    qS3 = -6.8828397989e-01f,                /* 0xbf303361 */
    qS4 = 7.7038154006e-02f;                 /* 0x3d9dc62e */

static inline uint32_t bits_of(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static inline float float_of(uint32_t u)
{
    float x;
    memcpy(&x, &u, sizeof x);
    return x;
}

float bake__mikk_acosf(float x)
{
    float z, p, q, r, w, s, c, df;
    const uint32_t hx = bits_of(x), ix = hx & 0x7fffffffu;
    if (ix == 0x3f800000u) /* |x| == 1 */
        return hx >> 31 ? pi + 2.0f * pio2_lo : 0.0f;
    if (ix > 0x7f800000u) /* NaN */
        return (x - x) / (x - x);
    if (ix > 0x3f800000u) /* |x| > 1: the NaN glibc's wrapper returns there */
        return NAN;
    if (ix < 0x3f000000u) { /* |x| < 0.5 */
        if (ix <= 0x32800000u) /* |x| < 2**-26 */
            return pio2_hi + pio2_lo;
        z = x * x;
        p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
        q = one + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
        r = p / q;
        return pio2_hi - (x - (pio2_lo - x * r));
    }
    if (hx >> 31) { /* x < -0.5 */
        z = (one + x) * 0.5f;
        p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
        q = one + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
        s = sqrtf(z);
        r = p / q;
        w = r * s - pio2_lo;
        return pi - 2.0f * (s + w);
    }
    /* x > 0.5 */
    z = (one - x) * 0.5f;
    s = sqrtf(z);
    df = float_of(bits_of(s) & 0xfffff000u);
    c = (z - df * df) / (s + df);
    p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
    q = one + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
    r = p / q;
    w = r * s + c;
    return 2.0f * (df + w);
}

/* v minus its component along n, normalised safely (the reference's "project"). */
static inline vec3 project_normalize(vec3 n, vec3 v)
{
    return normalize_safe(sub3(v, scale3(dot3(n, v), n)));
}

/* The reference normalises both edges first, we divide once (same value up to rounding;
 * a zero edge gives cos 0 in both). */
void bake__mikk_share1(const float *p3, const float *n3, const float *a3, const float *b3, const float *os3,
                       float *out)
{
    const vec3 p = load3(p3), n = load3(n3);
    const vec3 pos = project_normalize(n, load3(os3));
    const vec3 e1 = sub3(load3(a3), p), e2 = sub3(load3(b3), p);
    const vec3 a1 = sub3(e1, scale3(dot3(n, e1), n));
    const vec3 a2 = sub3(e2, scale3(dot3(n, e2), n));
    const float den = sqrtf(dot3(a1, a1)) * sqrtf(dot3(a2, a2));
    float cosa = den > 0 ? dot3(a1, a2) / den : 0.0f;
    cosa = cosa > 1 ? 1 : (cosa < -1 ? -1 : cosa);
    const float angle = bake__mikk_acosf(cosa);
    out[0] = angle * pos.x;
    out[1] = angle * pos.y;
    out[2] = angle * pos.z;
}

#if defined(__SSE2__)
typedef __m128 v4;

static inline v4 splat(float x) { return _mm_set1_ps(x); }
static inline v4 pick(v4 mask, v4 a, v4 b) { return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b)); }
static inline v4 dot4(v4 ax, v4 ay, v4 az, v4 bx, v4 by, v4 bz)
{
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz));
}

/* bake__mikk_acosf on four lanes; *special: a mask of the lanes it leaves to be redone
 * one at a time (|x| >= 1, |x| <= 2^-26, NaN). */
static inline v4 acos4(v4 x, int *special)
{
    const __m128i ix = _mm_and_si128(_mm_castps_si128(x), _mm_set1_epi32(0x7fffffff));
    /* signed compares are right for ix <= 0x7fffffff */
    const __m128i big = _mm_cmpgt_epi32(ix, _mm_set1_epi32(0x3f7fffff));
    const __m128i tiny = _mm_cmplt_epi32(ix, _mm_set1_epi32(0x32800001));
    *special = _mm_movemask_ps(_mm_castsi128_ps(_mm_or_si128(big, tiny)));
    const v4 small = _mm_castsi128_ps(_mm_cmplt_epi32(ix, _mm_set1_epi32(0x3f000000)));
    const v4 neg = _mm_cmplt_ps(x, _mm_setzero_ps());
    const v4 half = splat(0.5f), vone = splat(one);
    /* z: x * x, (1 + x) / 2 below -0.5, (1 - x) / 2 above 0.5 */
    const v4 z = pick(small, _mm_mul_ps(x, x),
                      _mm_mul_ps(pick(neg, _mm_add_ps(vone, x), _mm_sub_ps(vone, x)), half));
    v4 p = _mm_add_ps(splat(pS4), _mm_mul_ps(z, splat(pS5)));
    p = _mm_add_ps(splat(pS3), _mm_mul_ps(z, p));
    p = _mm_add_ps(splat(pS2), _mm_mul_ps(z, p));
    p = _mm_add_ps(splat(pS1), _mm_mul_ps(z, p));
    p = _mm_add_ps(splat(pS0), _mm_mul_ps(z, p));
    p = _mm_mul_ps(z, p);
    v4 q = _mm_add_ps(splat(qS3), _mm_mul_ps(z, splat(qS4)));
    q = _mm_add_ps(splat(qS2), _mm_mul_ps(z, q));
    q = _mm_add_ps(splat(qS1), _mm_mul_ps(z, q));
    q = _mm_add_ps(vone, _mm_mul_ps(z, q));
    const v4 r = _mm_div_ps(p, q);
    const v4 s = _mm_sqrt_ps(z);
    /* |x| < 0.5: pio2_hi - (x - (pio2_lo - x * r)) */
    const v4 rs = _mm_sub_ps(splat(pio2_hi), _mm_sub_ps(x, _mm_sub_ps(splat(pio2_lo), _mm_mul_ps(x, r))));
    /* x < -0.5: pi - 2 (s + (r s - pio2_lo)) */
    const v4 rn = _mm_sub_ps(splat(pi),
                             _mm_mul_ps(splat(2.0f), _mm_add_ps(s, _mm_sub_ps(_mm_mul_ps(r, s), splat(pio2_lo)))));
    /* x > 0.5: 2 (df + (r s + c)), df = s with its low 12 bits cleared */
    const v4 df = _mm_and_ps(s, _mm_castsi128_ps(_mm_set1_epi32((int)0xfffff000u)));
    const v4 c = _mm_div_ps(_mm_sub_ps(z, _mm_mul_ps(df, df)), _mm_add_ps(s, df));
    const v4 rp = _mm_mul_ps(splat(2.0f), _mm_add_ps(df, _mm_add_ps(_mm_mul_ps(r, s), c)));
    return pick(small, rs, pick(neg, rn, rp));
}

/* Four lanes of bake__mikk_share1 (its operations lane by lane), columns at i. */
static void shares4(const float *p3, const float *n3, const float *in, size_t stride, size_t i, float *out)
{
    const v4 px = splat(p3[0]), py = splat(p3[1]), pz = splat(p3[2]);
    const v4 nx = splat(n3[0]), ny = splat(n3[1]), nz = splat(n3[2]);
    const v4 ox = _mm_loadu_ps(&in[6 * stride + i]), oy = _mm_loadu_ps(&in[7 * stride + i]),
             oz = _mm_loadu_ps(&in[8 * stride + i]);
    /* project_normalize(n, os) */
    const v4 d = dot4(nx, ny, nz, ox, oy, oz);
    const v4 vx = _mm_sub_ps(ox, _mm_mul_ps(d, nx)), vy = _mm_sub_ps(oy, _mm_mul_ps(d, ny)),
             vz = _mm_sub_ps(oz, _mm_mul_ps(d, nz));
    const v4 len = _mm_sqrt_ps(dot4(vx, vy, vz, vx, vy, vz));
    const v4 nonzero = _mm_cmpneq_ps(len, _mm_setzero_ps());
    const v4 inv = _mm_div_ps(splat(1.0f), len);
    const v4 qx = pick(nonzero, _mm_mul_ps(inv, vx), vx), qy = pick(nonzero, _mm_mul_ps(inv, vy), vy),
             qz = pick(nonzero, _mm_mul_ps(inv, vz), vz);
    /* the edges to the corners before (a) and after (b), projected */
    const v4 e1x = _mm_sub_ps(_mm_loadu_ps(&in[0 * stride + i]), px),
             e1y = _mm_sub_ps(_mm_loadu_ps(&in[1 * stride + i]), py),
             e1z = _mm_sub_ps(_mm_loadu_ps(&in[2 * stride + i]), pz);
    const v4 e2x = _mm_sub_ps(_mm_loadu_ps(&in[3 * stride + i]), px),
             e2y = _mm_sub_ps(_mm_loadu_ps(&in[4 * stride + i]), py),
             e2z = _mm_sub_ps(_mm_loadu_ps(&in[5 * stride + i]), pz);
    const v4 d1 = dot4(nx, ny, nz, e1x, e1y, e1z), d2 = dot4(nx, ny, nz, e2x, e2y, e2z);
    const v4 a1x = _mm_sub_ps(e1x, _mm_mul_ps(d1, nx)), a1y = _mm_sub_ps(e1y, _mm_mul_ps(d1, ny)),
             a1z = _mm_sub_ps(e1z, _mm_mul_ps(d1, nz));
    const v4 a2x = _mm_sub_ps(e2x, _mm_mul_ps(d2, nx)), a2y = _mm_sub_ps(e2y, _mm_mul_ps(d2, ny)),
             a2z = _mm_sub_ps(e2z, _mm_mul_ps(d2, nz));
    const v4 den = _mm_mul_ps(_mm_sqrt_ps(dot4(a1x, a1y, a1z, a1x, a1y, a1z)),
                              _mm_sqrt_ps(dot4(a2x, a2y, a2z, a2x, a2y, a2z)));
    v4 cosa = pick(_mm_cmpgt_ps(den, _mm_setzero_ps()), _mm_div_ps(dot4(a1x, a1y, a1z, a2x, a2y, a2z), den),
                   _mm_setzero_ps());
    cosa = pick(_mm_cmpgt_ps(cosa, splat(1.0f)), splat(1.0f), cosa);
    cosa = pick(_mm_cmplt_ps(cosa, splat(-1.0f)), splat(-1.0f), cosa);
    int special;
    v4 angle = acos4(cosa, &special);
    if (special) {
        float a[4], c[4];
        _mm_storeu_ps(a, angle);
        _mm_storeu_ps(c, cosa);
        for (int l = 0; l < 4; l++)
            if (special >> l & 1)
                a[l] = bake__mikk_acosf(c[l]);
        angle = _mm_loadu_ps(a);
    }
    _mm_storeu_ps(&out[0 * stride + i], _mm_mul_ps(angle, qx));
    _mm_storeu_ps(&out[1 * stride + i], _mm_mul_ps(angle, qy));
    _mm_storeu_ps(&out[2 * stride + i], _mm_mul_ps(angle, qz));
}
#endif

void bake__mikk_shares(const float *p3, const float *n3, size_t k, const float *in, size_t stride, float *out)
{
    size_t i = 0;
#if defined(__SSE2__)
    for (; i < k; i += 4)
        shares4(p3, n3, in, stride, i, out);
#endif
    for (; i < k; i++) {
        const float a[3] = {in[i], in[stride + i], in[2 * stride + i]};
        const float b[3] = {in[3 * stride + i], in[4 * stride + i], in[5 * stride + i]};
        const float os[3] = {in[6 * stride + i], in[7 * stride + i], in[8 * stride + i]};
        float s[3];
        bake__mikk_share1(p3, n3, a, b, os, s);
        out[i] = s[0];
        out[stride + i] = s[1];
        out[2 * stride + i] = s[2];
    }
}
