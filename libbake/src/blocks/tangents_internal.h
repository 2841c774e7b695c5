/* tangents_internal.h — the pieces behind bake_mesh_generate_tangents().
 *
 *   (core/weld.c     bake__weld_keys: vertices with bitwise-identical attributes -> one
 *                    representative, the start of MikkTSpace's grouping)
 *   tangents_mikk.c  MikkTSpace per-corner tangent frames
 *   block_tangents.c the tangent block over caller arrays: frames, vertex splitting
 *   (bake/tangents.c the public entry on a bake_mesh, through the block)
 */
#ifndef BAKE_TANGENTS_INTERNAL_H
#define BAKE_TANGENTS_INTERNAL_H

#include "core.h"


#include "topology.h" /* bake_weld_keys: the weld the tangent groups start from */

/* MikkTSpace frames per triangle corner. Indices must be in range.
 * corner_frame: 3 * triangle_count entries, each an index into *frames
 * (4 floats per frame: unit tangent xyz, w = +-1). Frame 0 is the reference's
 * default (1,0,0) with w = -1, used where the reference leaves a corner's
 * space untouched. *frames is bake__malloc'ed; the caller frees it. */
bake_result bake__mikk_corner_frames(uint32_t vertex_count, const float *positions,
                                    const float *normals, const float *uv,
                                    uint32_t triangle_count, const uint32_t *indices,
                                    uint32_t *corner_frame, float **frames,
                                    uint32_t *frame_count);

#endif
