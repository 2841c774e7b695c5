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


/* Meshes of this many triangles or more take two threads (weld, steps 3 and 4). */
#define BAKE_TANGENTS_THREAD_MIN 65536u

/* Runs fn(ctx, 0) on this thread and fn(ctx, 1) on a second one, and waits for
 * both; with threads == 1, or when no thread can be started, both run here one
 * after the other. The parts must not depend on each other's order. */
typedef void (*bake_tangents_part_fn)(void *ctx, uint32_t part);
void bake_tangents_run2(bake_tangents_part_fn fn, void *ctx, int threads);

/* Part (0 or 1) of n items: [begin, end). */
static inline size_t bake_tangents_part_begin(size_t n, uint32_t part) { return part ? n / 2 : 0; }
static inline size_t bake_tangents_part_end(size_t n, uint32_t part) { return part ? n : n / 2; }

/* One attribute array of a weld key: width floats per vertex. */
typedef struct bake_tangents_weld_attr {
    const float *data;
    uint32_t width;
} bake_tangents_weld_attr;

/* rep[v] = the lowest vertex index whose key (the attrs' floats, compared as
 * bits) equals v's, so rep[rep[v]] == rep[v]. canon_zero: treat -0.0 as +0.0.
 * Hashing on flat arrays: O(vertex_count); two threads from
 * BAKE_TANGENTS_THREAD_MIN vertices on, with the same result. */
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
