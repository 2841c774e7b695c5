/* tangents_internal.h — the pieces behind bake_mesh_generate_tangents().
 *
 *   alloc_large.c    big arrays, with a huge-page hint (page faults dominate otherwise)
 *   tangents_weld.c  vertices with bitwise-identical attributes -> one representative
 *   tangents_mikk.c  MikkTSpace per-corner tangent frames
 *   tangents.c       the public entry: checks, per-vertex output, vertex splitting
 */
#ifndef BAKE_TANGENTS_INTERNAL_H
#define BAKE_TANGENTS_INTERNAL_H

#include "core.h"

/* bake_malloc(count * size) (NULL on overflow) for arrays of megabytes that are
 * written soon after: on Linux the block's interior is marked for transparent
 * huge pages. Free with bake_free. */
#include "core.h"

/* One attribute array of a weld key: width floats per vertex. */
typedef struct bake_tangents_weld_attr {
    const float *data;
    uint32_t width;
} bake_tangents_weld_attr;

/* rep[v] = the lowest vertex index whose key (the attrs' floats, compared as
 * bits) equals v's, so rep[rep[v]] == rep[v]. canon_zero: treat -0.0 as +0.0.
 * Hashing on flat arrays: O(vertex_count), one allocation. */
bake_result bake_tangents_weld(uint32_t vertex_count, const bake_tangents_weld_attr *attrs,
                               uint32_t attr_count, int canon_zero, uint32_t *rep);

/* MikkTSpace frames per triangle corner. Indices must be in range.
 * corner_frame: 3 * triangle_count entries, each an index into *frames
 * (4 floats per frame: unit tangent xyz, w = +-1). Frame 0 is the reference's
 * default (1,0,0) with w = -1, used where the reference leaves a corner's
 * space untouched. *frames is bake_malloc'ed; the caller frees it. */
bake_result bake_mikk_corner_frames(uint32_t vertex_count, const float *positions,
                                    const float *normals, const float *uv,
                                    uint32_t triangle_count, const uint32_t *indices,
                                    uint32_t *corner_frame, float **frames,
                                    uint32_t *frame_count);

#endif
