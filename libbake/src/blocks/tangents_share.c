/* tangents_share.c — the arithmetic of MikkTSpace (tangents_mikk.c), several corners or
 * triangles at a time: step 6 per corner, the corner's share of its group's tangent, its
 * angle (between its edges, in the plane of the vertex normal) times its triangle's dP/du
 * projected onto that plane (EvalTspace without the sum), and the arc cosine that angle
 * takes; a group's frame normalised; steps 2 and 3 per triangle (degenerate, dP/du,
 * orientation, GROUP_WITH_ANY).
 *
 * Eight lanes in AVX where the processor has it (chosen at run time), four in SSE2 where
 * the compiler targets it (tangents_share_lanes.h, once per width): the same float
 * operations in the same order on each lane as the one-at-a-time versions here (no fused
 * multiply-add: ISO C11 does not contract, and AVX has none), so the same bits. The arc
 * cosine is the C library's acosf, one lane at a time (a vector arc cosine would not give
 * its bits).
 */
#include "tangents_mikk.h"

#include <float.h>

#include <math.h>
#include <string.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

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
    const float angle = acosf(cosa);
    out[0] = angle * pos.x;
    out[1] = angle * pos.y;
    out[2] = angle * pos.z;
}

#if defined(__SSE2__)
#define V __m128
#define W 4
#define LANES(name) name##_sse2
#define LANES_TARGET
#define SPLAT _mm_set1_ps
#define BITS(u) _mm_castsi128_ps(_mm_set1_epi32((int)(u)))
#define ADD _mm_add_ps
#define SUB _mm_sub_ps
#define MUL _mm_mul_ps
#define DIV _mm_div_ps
#define SQRT _mm_sqrt_ps
#define AND _mm_and_ps
#define OR _mm_or_ps
#define ANDNOT _mm_andnot_ps
#define XOR _mm_xor_ps
#define EQ _mm_cmpeq_ps
#define LT _mm_cmplt_ps
#define LE _mm_cmple_ps
#define GT _mm_cmpgt_ps
#define NLT _mm_cmpnlt_ps
#define NEQ _mm_cmpneq_ps
#define LOAD _mm_loadu_ps
#define STORE _mm_storeu_ps
#define MASK _mm_movemask_ps
#define ZERO _mm_setzero_ps
#include "tangents_share_lanes.h"
#undef V
#undef W
#undef LANES
#undef LANES_TARGET
#undef SPLAT
#undef BITS
#undef ADD
#undef SUB
#undef MUL
#undef DIV
#undef SQRT
#undef AND
#undef OR
#undef ANDNOT
#undef XOR
#undef EQ
#undef LT
#undef LE
#undef GT
#undef NLT
#undef NEQ
#undef LOAD
#undef STORE
#undef MASK
#undef ZERO

#if defined(__GNUC__) && defined(__x86_64__)
/* AVX where the processor has it (eight lanes: the same operations, the same bits) */
#define HAVE_AVX 1
#define V __m256
#define W 8
#define LANES(name) name##_avx
#define LANES_TARGET __attribute__((target("avx")))
#define SPLAT _mm256_set1_ps
#define BITS(u) _mm256_castsi256_ps(_mm256_set1_epi32((int)(u)))
#define ADD _mm256_add_ps
#define SUB _mm256_sub_ps
#define MUL _mm256_mul_ps
#define DIV _mm256_div_ps
#define SQRT _mm256_sqrt_ps
#define AND _mm256_and_ps
#define OR _mm256_or_ps
#define ANDNOT _mm256_andnot_ps
#define XOR _mm256_xor_ps
#define EQ(a, b) _mm256_cmp_ps(a, b, _CMP_EQ_OQ)
#define LT(a, b) _mm256_cmp_ps(a, b, _CMP_LT_OQ)
#define LE(a, b) _mm256_cmp_ps(a, b, _CMP_LE_OQ)
#define GT(a, b) _mm256_cmp_ps(a, b, _CMP_GT_OQ)
#define NLT(a, b) _mm256_cmp_ps(a, b, _CMP_NLT_UQ)
#define NEQ(a, b) _mm256_cmp_ps(a, b, _CMP_NEQ_UQ)
#define LOAD _mm256_loadu_ps
#define STORE _mm256_storeu_ps
#define MASK _mm256_movemask_ps
#define ZERO _mm256_setzero_ps
#include "tangents_share_lanes.h"
#endif
#endif

size_t bake__mikk_shares(size_t k, const float *in, size_t stride, float *out, int lanes)
{
    size_t i = 0;
    (void)lanes; /* where there are no vector paths */
#if defined(HAVE_AVX)
    /* (libgcc's constructor has read the processor's features by now) */
    if ((lanes == 0 || lanes == 8) && __builtin_cpu_supports("avx")) {
        shares_avx(k, in, stride, out);
        return 8;
    }
#endif
#if defined(__SSE2__)
    if (lanes == 0 || lanes == 4) {
        shares_sse2(k, in, stride, out);
        return 4;
    }
#endif
    for (; i < k; i++) {
        float col[15], s[3];
        for (int c = 0; c < 15; c++)
            col[c] = in[c * stride + i];
        bake__mikk_share1(col, col + 3, col + 6, col + 9, col + 12, s);
        out[i] = s[0];
        out[stride + i] = s[1];
        out[2 * stride + i] = s[2];
    }
    return 1;
}

void bake__mikk_normalize(float *frames, size_t n, int lanes)
{
    size_t i = 0;
#if defined(__SSE2__)
    if (lanes == 0 || lanes == 4)
        for (; i + 4 <= n; i += 4) {
            float *f = &frames[4 * i];
            __m128 x = _mm_loadu_ps(f), y = _mm_loadu_ps(f + 4), z = _mm_loadu_ps(f + 8), w = _mm_loadu_ps(f + 12);
            _MM_TRANSPOSE4_PS(x, y, z, w); /* now the four frames' x, y, z and w */
            const __m128 len = _mm_sqrt_ps(dot_sse2(x, y, z, x, y, z));
            const __m128 nonzero = _mm_cmpneq_ps(len, _mm_setzero_ps());
            const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), len);
            x = pick_sse2(nonzero, _mm_mul_ps(inv, x), x);
            y = pick_sse2(nonzero, _mm_mul_ps(inv, y), y);
            z = pick_sse2(nonzero, _mm_mul_ps(inv, z), z);
            _MM_TRANSPOSE4_PS(x, y, z, w);
            _mm_storeu_ps(f, x);
            _mm_storeu_ps(f + 4, y);
            _mm_storeu_ps(f + 8, z);
            _mm_storeu_ps(f + 12, w);
        }
#else
    (void)lanes;
#endif
    for (; i < n; i++) {
        const vec3 v = normalize_safe(load3(&frames[4 * i]));
        frames[4 * i] = v.x;
        frames[4 * i + 1] = v.y;
        frames[4 * i + 2] = v.z;
    }
}

/* The reference's NotZero(): only true zeros and denormals count as zero. */
static inline int not_zero(float x) { return fabsf(x) > FLT_MIN; }

static inline int veq(const float *a, const float *b)
{
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

uint8_t bake__mikk_tri1(const float *v1, const float *v2, const float *v3, const float *t1, const float *t2,
                        const float *t3, float *os)
{
    os[0] = os[1] = os[2] = 0;
    if (veq(v1, v2) || veq(v1, v3) || veq(v2, v3))
        return TRI_DEGENERATE;
    /* v negated: glTF's v runs down the image, MikkTSpace as the exporters
     * run it sees v up (Blender hands it 1 - v); see tangents_mikk.c. */
    float t21x = t2[0] - t1[0], t21y = t1[1] - t2[1];
    float t31x = t3[0] - t1[0], t31y = t1[1] - t3[1];
    float d1[3] = {v2[0] - v1[0], v2[1] - v1[1], v2[2] - v1[2]};
    float d2[3] = {v3[0] - v1[0], v3[1] - v1[1], v3[2] - v1[2]};
    float area2 = t21x * t31y - t21y * t31x;
    /* eq. 18, 19: the derivatives times the signed UV area */
    float vos[3] = {t31y * d1[0] - t21y * d2[0], t31y * d1[1] - t21y * d2[1],
                    t31y * d1[2] - t21y * d2[2]};
    float vot[3] = {-t31x * d1[0] + t21x * d2[0], -t31x * d1[1] + t21x * d2[1],
                    -t31x * d1[2] + t21x * d2[2]};
    uint8_t f = TRI_GROUP_WITH_ANY | (area2 > 0 ? TRI_ORIENT : 0);
    if (not_zero(area2)) {
        float abs_area = fabsf(area2);
        float len_os = sqrtf(vos[0] * vos[0] + vos[1] * vos[1] + vos[2] * vos[2]);
        float len_ot = sqrtf(vot[0] * vot[0] + vot[1] * vot[1] + vot[2] * vot[2]);
        float s = (f & TRI_ORIENT) ? 1.0f : -1.0f;
        if (not_zero(len_os)) {
            float k = s / len_os;
            os[0] = k * vos[0], os[1] = k * vos[1], os[2] = k * vos[2];
        }
        if (not_zero(len_os / abs_area) && not_zero(len_ot / abs_area))
            f &= (uint8_t)~TRI_GROUP_WITH_ANY;
    }
    return f;
}

size_t bake__mikk_tris(size_t k, const float *in, size_t stride, float *os, uint8_t *flags, int lanes)
{
    (void)lanes; /* where there are no vector paths */
#if defined(HAVE_AVX)
    if ((lanes == 0 || lanes == 8) && __builtin_cpu_supports("avx")) {
        tris_avx(k, in, stride, os, flags);
        return 8;
    }
#endif
#if defined(__SSE2__)
    if (lanes == 0 || lanes == 4) {
        tris_sse2(k, in, stride, os, flags);
        return 4;
    }
#endif
    for (size_t i = 0; i < k; i++) {
        float col[15], o[3];
        for (int c = 0; c < 15; c++)
            col[c] = in[c * stride + i];
        flags[i] = bake__mikk_tri1(col, col + 3, col + 6, col + 9, col + 11, col + 13, o);
        os[i] = o[0];
        os[stride + i] = o[1];
        os[2 * stride + i] = o[2];
    }
    return 1;
}
