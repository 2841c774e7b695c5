/* bake/primitives.h — generated UV-mapped meshes (the built-in default, tests, benchmarks).
 *
 * Every generated mesh has normals, one UV set with clean UVs inside [0,1]
 * (no overlap, no flips, no degenerate triangles) and closed topology once
 * positions are welded across the UV seam.
 */
#ifndef BAKE_PRIMITIVES_H
#define BAKE_PRIMITIVES_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bake_primitive_kind {
    BAKE_PRIM_SPHERE = 0,
    BAKE_PRIM_TORUS,
    BAKE_PRIM_KIND_COUNT_
} bake_primitive_kind;

typedef struct bake_primitive_desc {
    bake_primitive_kind kind;
    uint32_t segments;    /* around the main axis; 0 = 64 */
    uint32_t rings;       /* along the other direction; 0 = segments / 2 (sphere) or segments / 2 (torus) */
    float radius;         /* sphere radius / torus major radius; 0 = 1 */
    float minor_radius;   /* torus tube radius; 0 = radius / 3 */
} bake_primitive_desc;

/* Generates the mesh; *out is NULL on failure. Triangles: 2 * segments * (rings - 1)
 * for the sphere (one triangle per segment at each pole), 2 * segments * rings for the torus. */
BAKE_API bake_result bake_primitive_generate(const bake_primitive_desc *desc, bake_mesh **out,
                                    bake_error *err);

/* The kind called name ("sphere", "torus"), or BAKE_PRIM_KIND_COUNT_ when unknown. */
BAKE_API bake_primitive_kind bake_primitive_kind_from_name(const char *name);
BAKE_API const char *bake_primitive_kind_name(bake_primitive_kind kind);

/* Picks segments and rings so the mesh has about triangles triangles. */
BAKE_API void bake_primitive_desc_for_triangles(bake_primitive_desc *desc, uint64_t triangles);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_PRIMITIVES_H */
