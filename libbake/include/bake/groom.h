/* bake/groom.h — the groom: which way each hair leans (GROM) and the strand shape (GSHP).
 *
 * GROM (formats/FORMAT.md "Chunks added in version 2.2") holds, per texel of the hair
 * texture's level 0, the hair's lean vector g in the tangent frame of the fur UV layout:
 * g.x along the tangent T (VTAN.xyz), g.y along the bitangent B = w * cross(N, T) (up the
 * image, towards -v: bake/tangents.h), |g| = sin(theta), theta the angle between the hair
 * and the normal, at most 85 degrees; texel R = round(128 + 127 g.x), G = round(128 + 127 g.y).
 *
 * Each triangle of the fur UV layout is rasterised over the texel centres it covers; the
 * normal, tangent and source data are interpolated there (barycentric), the tangent made
 * orthogonal to the normal, and the hair's world lean vector L (in the tangent plane,
 * |L| = sin(theta)) written as g = (L.T, L.B). Texels no triangle covers (gutters) take the
 * mean of their covered neighbours, grown outward BAKE_GROOM_DILATE texels, so bilinear
 * sampling at chart borders does not blend towards straight hair; beyond that (128, 128).
 *
 * Sources, one per bake, in this precedence:
 *   comb:      an object-space direction d. The hair leans by lean_deg towards d's
 *              projection onto the tangent plane. Where the projection vanishes (d along the
 *              normal, e.g. the poles of a sphere under a vertical comb) the hair stands
 *              straight: with alpha the angle between d and the normal's line
 *              (sin(alpha) = |projection| / |d|), the lean is lean_deg * s(alpha / 10 deg),
 *              s(x) = x^2 (3 - 2x) on 0..1 (smoothstep), so it fades over the last 10 degrees.
 *   comb map:  a tangent-space flow map painted over the mesh's UVs (RGBA8 as
 *              bake_image_load returns it: row 0 the image's top, v = 0), sampled bilinearly
 *              at the texel's point through map_uv_set (has_map_uv_set) or the fur UVs.
 *              m = ((R - 128) / 127, (G - 128) / 127): R along +u (the image's right), G up
 *              the image (-v: "green up", as Flowmap Painter, Houdini and Unity paint them;
 *              an Unreal / DirectX "green down" map needs its green inverted). The direction
 *              is carried to the surface through the triangle's map-UV -> world Jacobian (so
 *              it follows a layout of the bake's own that turned or mirrored the chart);
 *              |m| (clamped to 1) is the strength: theta = |m| * lean_deg. (128, 128) and
 *              triangles without finite map UVs: straight.
 *   attribute: the mesh's per-vertex comb vectors (bake_mesh.comb, glTF _FUR_COMB, object
 *              space; |c| the lean's sine), interpolated; the lean is asin(min(|c|, 1)) (at
 *              most 85 degrees) towards c's projection, faded like the comb's.
 *   none:      every texel (128, 128): straight hair.
 * The CLI's comb and comb map take precedence over the attribute, which is used only when
 * neither is given (use_attribute).
 *
 * uv_per_world (GSHP): the world-area-weighted median over the fur layout's triangles of
 * sqrt(uv_area / world_area): fur UV units per world unit.
 *
 * Deterministic: no randomness; the same mesh and desc give the same bytes.
 */
#ifndef BAKE_GROOM_H
#define BAKE_GROOM_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BAKE_GROOM_DEFAULT_LEAN 45.0 /* degrees, when a comb or comb map is given without a lean */
#define BAKE_GROOM_MAX_LEAN 85.0
#define BAKE_GROOM_FADE_DEG 10.0     /* the comb's fade near the normal */
#define BAKE_GROOM_DILATE 8          /* texels the groom grows past the charts */
#define BAKE_GROOM_MAX_CURL 16.0
#define BAKE_GROOM_MAX_UNDERCOAT_DENSITY 16.0

typedef enum bake_groom_source {
    BAKE_GROOM_NONE = 0,
    BAKE_GROOM_COMB,
    BAKE_GROOM_COMB_MAP,
    BAKE_GROOM_ATTRIBUTE,
} bake_groom_source;

BAKE_API const char *bake_groom_source_name(bake_groom_source s); /* "none", "comb", "comb-map", "attribute" */

typedef struct bake_groom_desc {
    int has_comb;
    double comb[3];           /* object space, any non-zero length */
    int has_lean;
    double lean_deg;          /* 0..85; without has_lean BAKE_GROOM_DEFAULT_LEAN */
    const uint8_t *comb_map;  /* RGBA8 flow map, comb_map_w * comb_map_h * 4 bytes, or NULL */
    uint32_t comb_map_w, comb_map_h;
    int has_map_uv_set;       /* read the map through map_uv_set (the mesh's own UVs) */
    uint32_t map_uv_set;
    int use_attribute;        /* use bake_mesh.comb when the mesh has it and no comb / map is given */
    /* The strand shape (GSHP; the runtime draws it, the bake records it). */
    double clump_size;        /* world units, >= 0 (0: no clumps) */
    double clump;             /* 0..1 */
    double curl;              /* turns per hair length, 0..16 */
    double curl_radius;       /* world units, 0..the hair length */
} bake_groom_desc;

typedef struct bake_groom {
    uint32_t size;            /* width = height = the hair texture's level 0 */
    uint8_t *texels;          /* RG8, size * size * 2, rows from v = 0 upwards in memory */
    bake_groom_source source; /* what it was made from */
    double lean_deg;          /* the lean used (comb, comb map), 0 otherwise */
    double uv_per_world;
    uint64_t leaning_texels;  /* covered texels whose hair leans (not (128, 128)) */
} bake_groom;

/* Ranges of desc against the hair length (after defaults): BAKE_ERR_ARGUMENT naming the
 * option (--comb, --lean, --clump-size, ...) when one is out of range, a comb of zero or
 * non-finite length, comb and comb map together, a lean without a comb or comb map, a map
 * without size. */
BAKE_API bake_result bake_groom_check(const bake_groom_desc *desc, double hair_length, bake_error *err);

/* The groom of mesh (normals and tangents required: run after the tangent stage, in the
 * asset's final vertex layout) in UV set uv_set at size x size. *out NULL on failure. */
BAKE_API bake_result bake_groom_generate(const bake_mesh *mesh, uint32_t uv_set, uint32_t size,
                                         const bake_groom_desc *desc, bake_groom **out, bake_error *err);
BAKE_API void bake_groom_free(bake_groom *groom);

#ifdef __cplusplus
}
#endif
#endif
