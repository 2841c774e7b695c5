/* bake/hairmap.h — the hair-height texture.
 *
 * Hairs are placed per triangle by its WORLD area, so the density stays
 * uniform on the surface however the UVs stretch: a triangle of area A gets
 * floor(density * A) hairs plus one more with probability frac(density * A)
 * (the expected count is exactly density * A, with less clumping between
 * triangles than a Poisson count), each root uniform in the triangle
 * (sqrt-barycentric sampling). Each hair is a disc of world radius `radius`
 * around its root, drawn into UV space through the triangle's Jacobian (an
 * ellipse in UV), so it stays round on the surface; the full ellipse is drawn
 * (it may spill past its triangle's UV edges), clamped to the texture. The
 * texel holding the root is always drawn, so a hair thinner than a texel
 * still shows. Hairs whose root lies outside [0,1]^2 are dropped.
 *
 * Texels (RG8, FORMAT.md "HAIR"; rows from v = 0 upwards in memory, texel row
 * y covers v in [y, y+1) / size, no flip):
 *   R = round(255 * the hair's height / hair_length), 0 = no hair (a hair that
 *       would round to 0 is not placed);
 *   G = round(255 * world distance from the texel centre to the hair's axis /
 *       radius), at most 255.
 * Where hairs overlap the taller one wins, at equal height the one whose axis
 * is nearer (smaller G). Mip levels keep hairs: each coarser texel takes the
 * winner of its four by the same rule, instead of averaging hairs into haze.
 *
 * Determinism: every random draw is a counter-based function of (seed,
 * triangle index, draw number) (SplitMix64's mix), and the per-texel rule is
 * order-independent, so the same mesh, desc and seed give the same bytes.
 *
 * Auto size (size = 0): the texel density of a triangle is
 * size * sqrt(uv_area / world_area) texels per world unit. The size is the
 * smallest power of two in 64..4096 at which the radius spans at least 1.5
 * texels on triangles holding at least half of the mesh's WORLD area (the
 * area-weighted median of the texel density; weighting by area keeps the
 * choice independent of the tessellation); 4096 when even that is not enough.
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
    double taper;             /* 0..1, stored in the asset (the texel's G channel serves it);
                               * the bake only checks it: the writer takes it from here */
    uint64_t seed;            /* random seed; same seed, same texture */
    /* The undercoat: a second population drawn into the same texture after the first (the
     * taller hair wins each texel, as within one population), undercoat_density times as
     * dense (1..16) and undercoat_length times as long (0 < l <= 1), with the same radius,
     * variation and maps, from random streams of its own (the first population's hairs do
     * not move when it is switched on). Both 0: none. */
    double undercoat_density, undercoat_length;
    /* Optional grey maps in the fur UV layout: RGBA8 as bake_image_load returns
     * them (w * h * 4 bytes, row 0 = v 0), R channel used, 0..255 -> 0..1,
     * sampled bilinearly at the hair's root (clamped at the border). The density
     * map is the probability that a placed hair is kept (thinning); the length
     * map scales the hair's length. NULL = 1 everywhere. */
    const uint8_t *length_map; uint32_t length_map_w, length_map_h;
    const uint8_t *density_map; uint32_t density_map_w, density_map_h;
    /* With has_map_uv_set, the maps are read through UV set map_uv_set instead of
     * uv_set (the bake: the mesh's own UVs, where it laid the fur out anew and the
     * maps were painted over the mesh's layout); the same barycentric point. */
    int has_map_uv_set;
    uint32_t map_uv_set;
} bake_hair_desc;

/* Mip levels of the largest texture (16384 wide: FORMAT.md's limit): 15. */
#define BAKE_HAIR_MAX_LEVELS 15
typedef struct bake_hair_map {
    uint32_t size;            /* width = height */
    uint32_t levels;          /* full mip chain down to 1x1 */
    uint8_t *level[BAKE_HAIR_MAX_LEVELS]; /* RG8 texels, rows from v = 0 upwards in memory (GL order) */
    uint64_t hair_count;      /* hairs drawn (kept by the density map, non-zero height,
                               * root inside the texture); some may be hidden by taller ones */
    double hair_length;       /* the length R = 255 stands for (the desc's length) */
    double hair_radius;       /* as used, after defaults */
    double density;           /* as used, after defaults */
} bake_hair_map;

/* Fills in the defaults for fields left 0, from the mesh's size and from each
 * other, in this order: length = 2% of the diagonal of the bounding box of all
 * vertices; radius = length / 20 (hairs ten times longer than thick); density =
 * 0.33 / (pi radius^2), so the hairs' discs add up to a third of the surface
 * (they overlap at random, so they cover 1 - e^-0.33 ~ 28% of it). size stays 0
 * (auto); uv_set 0, length_variation and taper 0, seed as given. */
BAKE_API void bake_hair_defaults(const bake_mesh *mesh, bake_hair_desc *desc);

/* What a bake of desc on mesh would do, computed in one pass over the triangles
 * before any texel is drawn, and the limits it is held to:
 *   - at most 2^28 hairs expected (density x world area, times 1 + undercoat_density
 *     with an undercoat), whether the density was given or derived from the radius;
 *   - at least one hair expected: a density (given or derived) that places none
 *     on this mesh is refused;
 *   - at most 2^31 texels drawn (each hair's footprint, its world disc pulled
 *     back into UV, clamped to the texture; both populations): a radius that makes each hair cover
 *     much of the texture is refused before the work is spent.
 * Refusals are BAKE_ERR_ARGUMENT with a message naming the parameter and how
 * it was derived; a mesh without any surface area is BAKE_ERR_DATA. */
typedef struct bake_hair_plan {
    bake_hair_desc desc;      /* with defaults filled in */
    uint32_t size;            /* the texture side it would use */
    double area;              /* world area of the triangles that can hold hairs */
    double expected_hairs;    /* density x area (x (1 + undercoat_density)) */
    double expected_texels;   /* texels drawn, summed over the hairs' footprints */
} bake_hair_plan;
#define BAKE_HAIR_MAX_HAIRS (1ull << 28)
#define BAKE_HAIR_MAX_TEXELS (1ull << 31)
BAKE_API bake_result bake_hair_plan_make(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_plan *plan,
                                bake_error *err);

/* Bakes the texture with its full mip chain; fields left 0 take the defaults
 * above (desc itself is not changed). BAKE_ERR_ARGUMENT for a missing UV set, a
 * size that is not a power of two in 1..16384, a non-positive length, radius or
 * density (a mesh without extent has no default length), variation or taper
 * outside 0..1, an undercoat outside its ranges (or only one of its scales 0), a map of size 0, and what bake_hair_plan_make refuses (too many
 * or no hairs, too many texels); BAKE_ERR_DATA for a vertex index out of range.
 * *out is NULL on failure. */
BAKE_API bake_result bake_hair_generate(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map **out,
                               bake_error *err);
/* Frees the map and its levels. NULL is a no-op. */
BAKE_API void bake_hair_map_free(bake_hair_map *map);

#ifdef __cplusplus
}
#endif
#endif
