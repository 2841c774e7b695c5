/* bake/hairmap.h — the hair-height texture.
 *
 * Hairs are placed per triangle by its WORLD area (a Poisson-distributed count
 * with mean density * area, positions uniform in the triangle), so the density
 * stays uniform on the surface however the UVs stretch. Each hair is a disc of
 * world radius `radius` around its root, drawn into UV space through the
 * triangle's Jacobian (an ellipse in UV), so it stays round on the surface.
 * Texels (RG8, FORMAT.md "HAIR"): R = the hair's height / max height * 255
 * (0 = no hair), G = distance from the texel centre to the hair's axis as a
 * fraction of the radius * 255 (for tapering). Where hairs overlap the taller
 * one wins. Mip levels keep hairs: each coarser texel takes the tallest of its
 * four (its R and G), instead of averaging hairs into haze.
 */
#ifndef BAKE_HAIRMAP_H
#define BAKE_HAIRMAP_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bake_hair_desc {
    uint32_t uv_set;          /* the fur UV layout the texture is drawn in (default 0) */
    uint32_t size;            /* texture side, a power of two; 0 = auto from the texel density */
    double density;           /* hairs per world unit^2; 0 = default (bake_hair_defaults) */
    double length;            /* world length of the longest hair; 0 = default */
    double length_variation;  /* 0..1: each hair's length is length * (1 - variation * U[0,1)) */
    double radius;            /* hair radius in world units; 0 = default */
    double taper;             /* 0..1, stored in the asset (the texel's G channel serves it) */
    uint64_t seed;            /* random seed; same seed, same texture */
    /* Optional grey maps in the fur UV layout (R channel used, 0..255 -> 0..1)
     * scaling each hair's length and the local density. NULL = 1 everywhere. */
    const uint8_t *length_map; uint32_t length_map_w, length_map_h;
    const uint8_t *density_map; uint32_t density_map_w, density_map_h;
} bake_hair_desc;

typedef struct bake_hair_map {
    uint32_t size;            /* width = height */
    uint32_t levels;          /* full mip chain down to 1x1 */
    uint8_t *level[16];       /* RG8 texels, rows from v = 0 upwards in memory (GL order) */
    uint64_t hair_count;      /* hairs placed */
    double hair_length;       /* the length R = 255 stands for */
    double hair_radius;
    double density;
} bake_hair_map;

/* Fills in the defaults for fields left 0, from the mesh's size:
 * length = 2% of the bounding-box diagonal, radius = length / 20, density such that
 * hairs cover about a third of the surface (density = 0.33 / (pi radius^2)), size = auto. */
void bake_hair_defaults(const bake_mesh *mesh, bake_hair_desc *desc);

bake_result bake_hair_generate(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map **out,
                               bake_error *err);
void bake_hair_map_free(bake_hair_map *map);

#ifdef __cplusplus
}
#endif
#endif
