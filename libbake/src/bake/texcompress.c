/* texcompress.c — a texture's levels block-compressed for the file (FORMAT.md "Textures",
 * 2.3): RG8 into RGTC2 (two BC4 blocks, R then G; the fit below) and RGBA8 into BC1 without
 * alpha through Debian's stb_dxt.h (C, public domain; compiled here, static). Blocks past a level's edge
 * (levels under 4 texels wide) repeat its last column and row. */
#include "bake_internal.h"

#include "alloc.h"
#include "core.h"
#include "fur/message.h"

#include <pthread.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#define STB_DXT_STATIC
#define STB_DXT_IMPLEMENTATION
#include <stb/stb_dxt.h>
#pragma GCC diagnostic pop

/* Squared error of v[16] under end points r0, r1, each texel at its nearest palette entry
 * (its index into idx; of equally near entries the first). With SSE2 all 16 texels at once:
 * |v - pal[k]| as bytes (saturating differences both ways), the strictly smaller one kept,
 * so the indices and the error are those of the loop below. */
static unsigned bc4_fit(const uint8_t v[16], unsigned r0, unsigned r1, uint8_t idx[16])
{
    unsigned pal[8], sse = 0;
    fur_bc4_palette(r0, r1, pal);
#ifdef __SSE2__
    const __m128i x = _mm_loadu_si128((const __m128i *)(const void *)v), bias = _mm_set1_epi8((char)0x80);
    __m128i best = _mm_set1_epi8((char)0xff), bi = _mm_setzero_si128();
    for (int k = 0; k < 8; k++) {
        const __m128i p = _mm_set1_epi8((char)pal[k]);
        const __m128i d = _mm_or_si128(_mm_subs_epu8(x, p), _mm_subs_epu8(p, x));
        const __m128i lt = _mm_cmplt_epi8(_mm_xor_si128(d, bias), _mm_xor_si128(best, bias));
        best = _mm_min_epu8(best, d);
        bi = _mm_or_si128(_mm_andnot_si128(lt, bi), _mm_and_si128(lt, _mm_set1_epi8((char)k)));
    }
    _mm_storeu_si128((__m128i *)(void *)idx, bi);
    const __m128i z = _mm_setzero_si128(), lo = _mm_unpacklo_epi8(best, z), hi = _mm_unpackhi_epi8(best, z);
    __m128i s = _mm_add_epi32(_mm_madd_epi16(lo, lo), _mm_madd_epi16(hi, hi));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(1, 0, 3, 2)));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(2, 3, 0, 1)));
    sse = (unsigned)_mm_cvtsi128_si32(s);
#else
    for (int i = 0; i < 16; i++) {
        unsigned best = ~0u;
        for (uint8_t k = 0; k < 8; k++) {
            int d = (int)v[i] - (int)pal[k];
            if ((unsigned)(d * d) < best) {
                best = (unsigned)(d * d);
                idx[i] = k;
            }
        }
        sse += best;
    }
#endif
    return sse;
}

/* One BC4 block of a HAIR channel. Both the hair height and the distance to the axis are 0
 * outside the hairs, and the distance reaches 255 at their rims: the six-value mode (0 and 255
 * for free, six steps between the block's other least and greatest values) keeps 0, the rim
 * and the two end values exact, which stb_dxt's eight-value fit over min..max does not (a block
 * with 0 and two heights comes out exact). The one of the two fits with the smaller error. */
static void bc4_encode(const uint8_t v[16], uint8_t out[8])
{
    unsigned lo = 255, hi = 0, mn = 255, mx = 0;
#ifdef __SSE2__
    {
        /* least and greatest value, and of the values other than 0 and 255 (those as 255 for the least,
         * 0 for the greatest: what the loop below leaves where there are none) */
        const __m128i x = _mm_loadu_si128((const __m128i *)(const void *)v);
        const __m128i free_ =
            _mm_or_si128(_mm_cmpeq_epi8(x, _mm_setzero_si128()), _mm_cmpeq_epi8(x, _mm_set1_epi8(-1)));
        __m128i a = x, b = x, c = _mm_or_si128(x, free_), e = _mm_andnot_si128(free_, x);
#define BC4_FOLD(n)                                                                                          \
    a = _mm_min_epu8(a, _mm_srli_si128(a, n)), b = _mm_max_epu8(b, _mm_srli_si128(b, n)),                   \
    c = _mm_min_epu8(c, _mm_srli_si128(c, n)), e = _mm_max_epu8(e, _mm_srli_si128(e, n))
        BC4_FOLD(8);
        BC4_FOLD(4);
        BC4_FOLD(2);
        BC4_FOLD(1);
#undef BC4_FOLD
        mn = (unsigned)_mm_cvtsi128_si32(a) & 255;
        mx = (unsigned)_mm_cvtsi128_si32(b) & 255;
        lo = (unsigned)_mm_cvtsi128_si32(c) & 255;
        hi = (unsigned)_mm_cvtsi128_si32(e) & 255;
    }
#else
    for (int i = 0; i < 16; i++) {
        mn = v[i] < mn ? v[i] : mn;
        mx = v[i] > mx ? v[i] : mx;
        if (v[i] != 0 && v[i] != 255) {
            lo = v[i] < lo ? v[i] : lo;
            hi = v[i] > hi ? v[i] : hi;
        }
    }
#endif
    if (mn == mx) { /* one value (most blocks: no hair at all): both end points, every index 0 */
        memset(out, 0, 8);
        out[0] = out[1] = (uint8_t)mn;
        return;
    }
    if (lo > hi)
        lo = hi = 0; /* only 0 and 255: the free values */
    uint8_t idx[16], alt[16];
    unsigned r0 = lo, r1 = hi, sse = bc4_fit(v, lo, hi, idx);
    if (sse > 0 && bc4_fit(v, mx, mn, alt) < sse) {
        r0 = mx;
        r1 = mn;
        memcpy(idx, alt, sizeof idx);
    }
    out[0] = (uint8_t)r0;
    out[1] = (uint8_t)r1;
    /* the sixteen 3-bit indices, eight bytes at a time: pairs into 6 bits, fours into 12, eights into 24 */
    uint64_t half[2];
    for (int k = 0; k < 2; k++) {
        uint64_t x = 0;
        for (int i = 7; i >= 0; i--)
            x = x << 8 | idx[8 * k + i];
        x = (x | x >> 5) & 0x003f003f003f003full;
        x = (x | x >> 10) & 0x00000fff00000fffull;
        half[k] = (x | x >> 20) & 0xffffffull;
    }
    const uint64_t bits = half[0] | half[1] << 24;
    for (int i = 0; i < 6; i++)
        out[2 + i] = (uint8_t)(bits >> (8 * i));
}

/* Block rows [by0, by1) of one level: in is w x h texels of `texel` bytes (2: RG8, 4: RGBA8). */
typedef struct level_job {
    const uint8_t *in;
    uint32_t w, h, by0, by1;
    size_t texel;
    uint8_t *out;
} level_job;

static void compress_rows(const level_job *j)
{
    const uint8_t *in = j->in;
    const uint32_t w = j->w, h = j->h, bw = (w + 3) / 4;
    const size_t texel = j->texel, block = texel == 2 ? 16 : 8;
    uint8_t *out = j->out;
    for (uint32_t by = j->by0; by < j->by1; by++)
        for (uint32_t bx = 0; bx < bw; bx++) {
            uint8_t *dst = out + block * ((size_t)by * bw + bx);
#ifdef __SSE2__
            if (texel == 2 && 4 * bx + 3 < w && 4 * by + 3 < h) { /* a whole block: four rows of 8 bytes */
                const uint8_t *p = in + 2 * ((size_t)4 * by * w + 4 * bx);
                const size_t row = 2 * (size_t)w;
                const __m128i a = _mm_unpacklo_epi64(_mm_loadl_epi64((const __m128i *)(const void *)p),
                                                     _mm_loadl_epi64((const __m128i *)(const void *)(p + row)));
                const __m128i b = _mm_unpacklo_epi64(_mm_loadl_epi64((const __m128i *)(const void *)(p + 2 * row)),
                                                     _mm_loadl_epi64((const __m128i *)(const void *)(p + 3 * row)));
                if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_or_si128(a, b), _mm_setzero_si128())) == 0xffff) {
                    memset(dst, 0, 16); /* no hair: both channels 0, as bc4_encode's one value */
                    continue;
                }
                const __m128i lo = _mm_set1_epi16(0xff);
                uint8_t r[16], g[16];
                _mm_storeu_si128((__m128i *)(void *)r, _mm_packus_epi16(_mm_and_si128(a, lo), _mm_and_si128(b, lo)));
                _mm_storeu_si128((__m128i *)(void *)g, _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8)));
                bc4_encode(r, dst);
                bc4_encode(g, dst + 8);
                continue;
            }
#endif
            uint8_t px[64];
            for (uint32_t y = 0; y < 4; y++)
                for (uint32_t x = 0; x < 4; x++) {
                    uint32_t sx = 4 * bx + x < w ? 4 * bx + x : w - 1, sy = 4 * by + y < h ? 4 * by + y : h - 1;
                    memcpy(px + texel * (4 * y + x), in + texel * ((size_t)sy * w + sx), texel);
                }
            if (texel == 2) {
                uint8_t r[16], g[16];
                for (int i = 0; i < 16; i++) {
                    r[i] = px[2 * i];
                    g[i] = px[2 * i + 1];
                }
                bc4_encode(r, dst);
                bc4_encode(g, dst + 8);
            } else
                stb_compress_dxt_block(dst, px, 0, STB_DXT_HIGHQUAL);
        }
}

static void *compress_thread(void *arg)
{
    compress_rows(arg);
    return NULL;
}

/* One level, its block rows split between this thread and one more when it is large (the bytes
 * are the same either way: each block depends on its own texels only). */
static void compress_level(const uint8_t *in, uint32_t w, uint32_t h, size_t texel, uint8_t *out)
{
    const uint32_t bh = (h + 3) / 4;
    level_job a = {in, w, h, 0, bh, texel, out}, b = a;
    pthread_t t;
    if ((uint64_t)w * h >= (1u << 18)) {
        a.by1 = b.by0 = bh / 2;
        if (pthread_create(&t, NULL, compress_thread, &b) == 0) {
            compress_rows(&a);
            pthread_join(t, NULL);
            return;
        }
        a.by1 = bh; /* no thread: all here */
    }
    compress_rows(&a);
}

bake_result bake__texture_compress(uint32_t format, uint32_t size, uint32_t levels, const uint8_t *const *in,
                                  uint8_t **out, bake_error *err)
{
    if (format != FUR_TEXTURE_RGTC2 && format != FUR_TEXTURE_BC1)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "texture compression: format %u is not a block format", format);
    memset(out, 0, sizeof *out * levels);
    uint32_t s = size;
    for (uint32_t l = 0; l < levels; l++, s = s > 1 ? s / 2 : 1) {
        out[l] = bake__alloc_large((size_t)fur_texture_level_bytes(format, s, s), 1);
        if (!out[l]) {
            for (uint32_t k = 0; k < l; k++)
                bake_free(out[k]);
            return bake__error_set(err, BAKE_ERR_NOMEM, "texture compression: out of memory");
        }
        compress_level(in[l], s, s, format == FUR_TEXTURE_RGTC2 ? 2 : 4, out[l]);
    }
    return BAKE_OK;
}

/* One texture chunk: as it is, or its levels compressed into block_format first. */
static fur_result add_texture(fur_writer *w, uint32_t type, uint32_t size, uint32_t levels, uint32_t raw_format,
                              uint32_t block_format, const uint8_t *const *level, uint32_t *format_out,
                              uint64_t *bytes_out, fur_error *err)
{
    uint8_t *packed[FUR_MAX_LEVELS] = {0};
    const uint8_t *const *data = level;
    uint32_t format = raw_format;
    if (block_format) {
        bake_error be;
        memset(&be, 0, sizeof be);
        if (bake__texture_compress(block_format, size, levels, level, packed, &be) != BAKE_OK) {
            if (err) {
                err->code = FUR_ERR_NOMEM;
                fur_message_copy(err->message, sizeof err->message, "texture compression: out of memory");
            }
            return FUR_ERR_NOMEM;
        }
        data = (const uint8_t *const *)packed;
        format = block_format;
    }
    fur_result r = fur_writer_add_texture(w, type, FUR_CHUNK_REQUIRED, size, size, levels, format, data, err);
    *format_out = format;
    *bytes_out = fur_texture_encode(size, size, levels, format, data, NULL);
    for (uint32_t l = 0; l < levels; l++)
        bake_free(packed[l]);
    return r;
}

fur_result bake__write_textures(fur_writer *w, const bake_hair_map *hair, const bake__texture *base, int compress_hair,
                               int compress_base, bake_stats *stats, fur_error *err)
{
    fur_result r = add_texture(w, FUR_CHUNK_HAIR, hair->size, hair->levels, FUR_TEXTURE_RG8,
                               compress_hair ? FUR_TEXTURE_RGTC2 : 0, (const uint8_t *const *)hair->level,
                               &stats->hair_format, &stats->hair_bytes, err);
    if (r == FUR_OK)
        r = add_texture(w, FUR_CHUNK_BASE, base->size, base->levels, FUR_TEXTURE_RGBA8,
                        compress_base ? FUR_TEXTURE_BC1 : 0, (const uint8_t *const *)base->level,
                        &stats->base_format, &stats->base_bytes, err);
    return r;
}

int bake__groom_uniform(const bake_groom *groom)
{
    const size_t n = 2 * (size_t)groom->size * groom->size;
    for (size_t i = 0; i < n; i++)
        if (groom->texels[i] != 128)
            return 0;
    return 1;
}
