/* split.h — one vertex per distinct corner value. Internal to libbake.
 *
 * A bake_mesh has one value of each attribute per vertex; a stage that computes a
 * value per triangle corner (the tangent stage's MikkTSpace frames, the fur UV
 * layout's chart UVs) needs a vertex split wherever the corners of one vertex got
 * different values. This is that split, for both:
 *   1. bake__split_corners(): in corner (index) order, the first corner of a vertex
 *      claims it; a later corner with an equal value (the caller's `same`) joins the
 *      copy holding that value, one with a new value gets a new vertex (an
 *      appended copy, index >= vertex_count). Deterministic, O(corners * copies per
 *      vertex).
 *   2. bake__mesh_append_copies(): appends those copies to the mesh with every
 *      attribute of their source vertex (positions, normals, tangents, every UV
 *      set, joints, weights, the groom's comb).
 * The caller then writes its per-vertex values and rewrites mesh->indices. */
#ifndef BAKE_SPLIT_H
#define BAKE_SPLIT_H

#include "core.h"

#define BAKE_SPLIT_KEEP UINT32_MAX /* a corner key: keep the corner's vertex, claim nothing */

/* Whether the values behind two corner keys are the same. */
typedef int (*bake__split_same_fn)(const void *ctx, uint32_t key_a, uint32_t key_b);

typedef struct bake__split {
    uint32_t vertex_count;  /* after the split (>= the mesh's) */
    uint32_t *vertex_key;   /* vertex_count: the key of the corners on each vertex, or
                               BAKE_SPLIT_KEEP for a vertex no corner claimed */
    uint32_t *src;          /* vertex_count - the old count: the source of each new vertex */
} bake__split;

/* indices: corners vertex indices (< vertex_count); key[c] the value key of corner c
 * (BAKE_SPLIT_KEEP: the corner keeps its vertex). On success key[c] becomes corner
 * c's vertex and *out is filled (free with bake__split_free). BAKE_ERR_NOMEM, or
 * BAKE_ERR_DATA when the split needs more than BAKE_MAX_VERTICES vertices. */
bake_result bake__split_corners(const uint32_t *indices, size_t corners, uint32_t vertex_count,
                               uint32_t *key, bake__split_same_fn same, const void *ctx,
                               bake__split *out);
void bake__split_free(bake__split *split);

/* Appends copies of vertices src[0..count) at mesh->vertex_count + k with all their
 * attributes and raises vertex_count. BAKE_ERR_NOMEM leaves the mesh valid (its arrays
 * only grow; vertex_count stays). */
bake_result bake__mesh_append_copies(bake_mesh *mesh, const uint32_t *src, uint32_t count);

#endif
