/* hair_mips.c — the hair-keeping mip filter (FORMAT.md "Textures", HAIR).
 *
 * A box filter would average a hair with the bare skin around it into a short
 * grey haze. Instead each coarser texel takes the tallest hair among its four
 * children, height and distance-to-axis together, so distant fur thins out
 * into fewer, whole hairs. Ties go to the texel nearest the axis; see
 * bake__hair_texel_key.
 */
#include "hair_internal.h"

#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#ifdef __SSE2__
/* Four coarse texels from 8 texels of each of two source rows, as the loop below makes them.
 * A texel is a 16-bit lane (R low, G high); its key (bake__hair_texel_key) is R << 8 | 255 - G,
 * 0 where R is 0. The greatest of four keys gives the texel back (equal keys, equal texels);
 * where all four are 0 the first child is kept. Keys are compared as signed after flipping
 * their top bit. */
static inline __m128i mip4(__m128i a, __m128i b)
{
    const __m128i lo8 = _mm_set1_epi16(0xff), flip = _mm_set1_epi16((short)0x8000);
    __m128i ka = _mm_or_si128(_mm_slli_epi16(a, 8), _mm_srli_epi16(_mm_andnot_si128(a, _mm_set1_epi16(-1)), 8));
    __m128i kb = _mm_or_si128(_mm_slli_epi16(b, 8), _mm_srli_epi16(_mm_andnot_si128(b, _mm_set1_epi16(-1)), 8));
    ka = _mm_andnot_si128(_mm_cmpeq_epi16(_mm_and_si128(a, lo8), _mm_setzero_si128()), ka);
    kb = _mm_andnot_si128(_mm_cmpeq_epi16(_mm_and_si128(b, lo8), _mm_setzero_si128()), kb);
    __m128i k = _mm_max_epi16(_mm_xor_si128(ka, flip), _mm_xor_si128(kb, flip));
    k = _mm_max_epi16(k, _mm_srli_epi32(k, 16)); /* lane 2j: the greatest of its four, flipped */
    k = _mm_xor_si128(k, flip);
    /* back to a texel: R = key >> 8, G = 255 - (key & 255); key 0: the first child (a's lane 2j) */
    const __m128i t = _mm_or_si128(_mm_srli_epi16(k, 8), _mm_slli_epi16(_mm_xor_si128(_mm_and_si128(k, lo8), lo8), 8));
    const __m128i none = _mm_cmpeq_epi16(k, _mm_setzero_si128());
    __m128i r = _mm_or_si128(_mm_and_si128(none, a), _mm_andnot_si128(none, t));
    r = _mm_shufflelo_epi16(r, _MM_SHUFFLE(3, 3, 2, 0));
    r = _mm_shufflehi_epi16(r, _MM_SHUFFLE(3, 3, 2, 0));
    return _mm_shuffle_epi32(r, _MM_SHUFFLE(3, 3, 2, 0)); /* the four in the low 8 bytes */
}
#endif

void bake__hair_mip_down_rect(const uint8_t *src, uint32_t size, uint8_t *dst, uint32_t x0, uint32_t x1, uint32_t y0,
                             uint32_t y1)
{
    const uint32_t half = size / 2;
    const size_t row = (size_t)size * 2; /* bytes per source row */
    for (uint32_t y = y0; y < y1; y++) {
        const uint8_t *r0 = src + (size_t)(2 * y) * row + 4 * (size_t)x0;
        const uint8_t *r1 = r0 + row;
        uint8_t *d = dst + ((size_t)y * half + x0) * 2;
        uint32_t x = x0;
#ifdef __SSE2__
        for (; x + 4 <= x1; x += 4, r0 += 16, r1 += 16, d += 8)
            _mm_storel_epi64((__m128i *)(void *)d, mip4(_mm_loadu_si128((const __m128i *)(const void *)r0),
                                                        _mm_loadu_si128((const __m128i *)(const void *)r1)));
#endif
        for (; x < x1; x++, r0 += 4, r1 += 4, d += 2) {
            /* the first of the greatest keys, without branches the hairs would mispredict */
            const uint8_t *c[4] = {r0, r0 + 2, r1, r1 + 2};
            const uint8_t *best = r0;
            uint32_t bk = bake__hair_texel_key(r0);
            for (int i = 1; i < 4; i++) {
                const uint32_t k = bake__hair_texel_key(c[i]);
                const int gt = k > bk;
                bk = gt ? k : bk;
                best = gt ? c[i] : best;
            }
            memcpy(d, best, 2);
        }
    }
}

void bake__hair_mip_down(const uint8_t *src, uint32_t size, uint8_t *dst)
{
    bake__hair_mip_down_rect(src, size, dst, 0, size / 2, 0, size / 2);
}
