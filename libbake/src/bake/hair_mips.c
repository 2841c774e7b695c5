/* hair_mips.c — the hair-keeping mip filter (FORMAT.md "Textures", HAIR).
 *
 * A box filter would average a hair with the bare skin around it into a short
 * grey haze. Instead each coarser texel takes the tallest hair among its four
 * children, height and distance-to-axis together, so distant fur thins out
 * into fewer, whole hairs. Ties go to the texel nearest the axis; see
 * bake_hair_texel_key.
 */
#include "hair_internal.h"

#include <string.h>

void bake_hair_mip_down_rect(const uint8_t *src, uint32_t size, uint8_t *dst, uint32_t x0, uint32_t x1, uint32_t y0,
                             uint32_t y1)
{
    const uint32_t half = size / 2;
    const size_t row = (size_t)size * 2; /* bytes per source row */
    for (uint32_t y = y0; y < y1; y++) {
        const uint8_t *r0 = src + (size_t)(2 * y) * row + 4 * (size_t)x0;
        const uint8_t *r1 = r0 + row;
        uint8_t *d = dst + ((size_t)y * half + x0) * 2;
        for (uint32_t x = x0; x < x1; x++, r0 += 4, r1 += 4, d += 2) {
            /* the first of the greatest keys, without branches the hairs would mispredict */
            const uint8_t *c[4] = {r0, r0 + 2, r1, r1 + 2};
            const uint8_t *best = r0;
            uint32_t bk = bake_hair_texel_key(r0);
            for (int i = 1; i < 4; i++) {
                const uint32_t k = bake_hair_texel_key(c[i]);
                const int gt = k > bk;
                bk = gt ? k : bk;
                best = gt ? c[i] : best;
            }
            memcpy(d, best, 2);
        }
    }
}

void bake_hair_mip_down(const uint8_t *src, uint32_t size, uint8_t *dst)
{
    bake_hair_mip_down_rect(src, size, dst, 0, size / 2, 0, size / 2);
}
