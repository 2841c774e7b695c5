/* hair_internal.h — pieces of the hair-map stage shared between its files (private). */
#ifndef BAKE_HAIR_INTERNAL_H
#define BAKE_HAIR_INTERNAL_H

#include <stdint.h>

#include "bake/hairmap.h"

/* Orders two RG8 hair texels: the taller hair wins; at equal height the texel
 * nearer its hair's axis (smaller G) wins. An empty texel (R = 0) loses to any
 * hair. Equal keys mean equal texels, so a max over keys is order-independent. */
static inline uint32_t bake__hair_texel_key(const uint8_t *t)
{
    /* t[0] ? t[0] << 8 | (255 - t[1]) : 0, without a branch */
    return (((uint32_t)t[0] << 8) | (uint32_t)(255u - t[1])) & (0u - (uint32_t)(t[0] != 0));
}

/* hair_mips.c: fills dst (size/2 x size/2 RG8) from src (size x size RG8, size >= 2),
 * each texel the winner (bake__hair_texel_key) of its four children. */
void bake__hair_mip_down(const uint8_t *src, uint32_t size, uint8_t *dst);
/* The same over dst's texels [x0, x1) x [y0, y1) only. */
void bake__hair_mip_down_rect(const uint8_t *src, uint32_t size, uint8_t *dst, uint32_t x0, uint32_t x1, uint32_t y0,
                             uint32_t y1);

/* hairmap.c: rules 3 to 5 (placement, raster, mips) of the plan (bake_hair_plan_make's, on
 * this mesh) into level[0 .. log2(size)] (size >> l squared RG8 texels each; level 0 zeroed
 * by the caller): bake_hair_generate's drawing, which the hair block (bake/blocks.h) calls
 * on the caller's buffer. *hair_count gets the hairs drawn. */
bake_result bake__hair_draw(const bake_mesh *mesh, const bake_hair_plan *plan, uint8_t *const level[],
                           uint64_t *hair_count, bake_error *err);

#endif
