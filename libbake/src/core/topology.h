/* topology.h — welding and edge adjacency, the base validation and the later
 * bake stages (fin strips, tangent frames) share. Internal to libbake.
 *
 * A bake_mesh has split vertices (one per position+normal+UV combination), so
 * every UV or normal seam would be a border. Topology is computed on a *weld*:
 * a map from each vertex to a welded vertex id, where vertices with equal (or,
 * with an epsilon, close) keys share one id. Edges are then pairs of welded
 * ids with the triangle corners ("half-edges") that use them.
 *
 * Half-edge h = 3 * t + k is the edge of triangle t from corner k to corner
 * (k + 1) % 3, in the triangle's own (counter-clockwise front) order.
 */
#ifndef BAKE_TOPOLOGY_H
#define BAKE_TOPOLOGY_H

#include "core.h"

#define BAKE_NO_EDGE UINT32_MAX

/* A vertex -> welded vertex map. Ids are dense, 0..welded_count-1, numbered in
 * the order of each id's first vertex (so a weld is deterministic). */
typedef struct bake__weld {
    uint32_t vertex_count;
    uint32_t welded_count;
    uint32_t *remap; /* vertex_count: welded id of each vertex */
    uint32_t *first; /* welded_count: the lowest vertex index with that id */
} bake__weld;

/* Welds vertices whose positions are equal (epsilon <= 0: bit-exact, with
 * -0 == +0) or at most epsilon apart (Euclidean, in double). The epsilon weld is greedy in
 * vertex order: a vertex joins the lowest-numbered earlier welded vertex whose
 * *first* vertex lies within epsilon, else starts a new one. That is not
 * transitive (a chain of points each epsilon apart stays split), which is the
 * usual meaning of "weld distance" in DCC tools. Non-finite positions are
 * never welded with anything. */
bake_result bake__weld_positions(const float *positions, uint32_t vertex_count, double epsilon,
                                bake__weld *out);

/* The weld engine behind bake__weld_positions and the public bake_arrays_weld (bake/blocks.h):
 * the same rule into the caller's arrays, remap (vertex_count), first (vertex_count
 * entries at most; may be NULL) and *welded_count. epsilon NaN or +-infinite:
 * BAKE_ERR_ARGUMENT. */
bake_result bake__weld_positions_into(const float *positions, uint32_t vertex_count, double epsilon,
                                     uint32_t *remap, uint32_t *first, uint32_t *welded_count);

/* One attribute array of a weld key: width floats per vertex. */
typedef struct bake__weld_attr {
    const float *data;
    uint32_t width;
} bake__weld_attr;

/* The one exact weld engine (the others are built on it): rep[v] = the lowest
 * vertex index whose key (the attrs' floats concatenated, at most 16, compared as
 * bits; canon_zero: -0.0 as +0.0) equals v's, so rep[rep[v]] == rep[v]. Hashing
 * on flat arrays, O(vertex_count), two threads from BAKE_THREAD_MIN vertices on
 * with the same result. */
bake_result bake__weld_keys(uint32_t vertex_count, const bake__weld_attr *attrs, uint32_t attr_count,
                           int canon_zero, uint32_t *rep);

/* Welds vertices whose concatenated attributes are bit-exactly equal (-0 ==
 * +0): a_dim floats from a and b_dim floats from b per vertex (b may be NULL
 * with b_dim 0). E.g. position + UV for UV islands. */
bake_result bake__weld_exact(uint32_t vertex_count, const float *a, unsigned a_dim, const float *b,
                            unsigned b_dim, bake__weld *out);

void bake__weld_free(bake__weld *weld);

/* Undirected edges between welded vertices and the half-edges on each.
 * Edges are sorted by (lower id, higher id); an edge's half-edges by index. */
typedef struct bake__edges {
    uint32_t triangle_count;
    uint32_t edge_count;
    uint32_t *verts;   /* 2 * edge_count: welded ids, verts[2e] < verts[2e + 1] */
    uint32_t *first;   /* edge_count + 1: edge e's half-edges are he[first[e] .. first[e + 1]) */
    uint32_t *he;      /* the half-edges grouped by edge (first[edge_count] of them) */
    uint32_t *he_edge; /* 3 * triangle_count: the edge of each half-edge, or BAKE_NO_EDGE */
} bake__edges;

/* Number of faces (half-edges) on edge e. */
static inline uint32_t bake__edge_faces(const bake__edges *e, uint32_t edge)
{
    return e->first[edge + 1] - e->first[edge];
}

/* Builds the edges of the triangles indices[3t..3t+2] through weld->remap.
 * skip (triangle_count bytes, may be NULL): non-zero skips a triangle (e.g.
 * indices out of range, non-finite positions); the caller must skip every
 * triangle with an index >= weld->vertex_count. Triangles with two corners on
 * the same welded vertex ("collapsed") have no edges either. Half-edges are
 * sorted by a counting sort on the lower welded id, then by the higher id
 * within each (short) bucket: O(n) time, no per-element allocation. */
bake_result bake__edges_build(const uint32_t *indices, uint32_t triangle_count,
                             const bake__weld *weld, const uint8_t *skip, bake__edges *out);
void bake__edges_free(bake__edges *edges);

/* The engine behind bake__edges_build and the public bake_arrays_adjacency (bake/blocks.h):
 * the same edges into the caller's arrays (verts 6T, first 3T + 1, he and he_edge 3T);
 * indices must be in range for triangles not skipped, remap < weld->welded_count. */
bake_result bake__edges_fill(const uint32_t *indices, uint32_t triangle_count, const bake__weld *weld,
                            const uint8_t *skip, uint32_t *verts, uint32_t *first, uint32_t *he,
                            uint32_t *he_edge, uint32_t *edge_count);

/* bake__edges_fill with its precondition checked first: BAKE_ERR_DATA, named "NAME: adjacency:
 * ..." in err (may be NULL), for a triangle not skipped with an index >= weld->vertex_count or
 * a vertex whose welded id is >= weld->welded_count; BAKE_ERR_NOMEM likewise. What
 * bake__edges_build and the public bake_arrays_adjacency (bake/blocks.h) run. */
bake_result bake__edges_fill_checked(const char *name, const uint32_t *indices, uint32_t triangle_count,
                                    const bake__weld *weld, const uint8_t *skip, uint32_t *verts, uint32_t *first,
                                    uint32_t *he, uint32_t *he_edge, uint32_t *edge_count, bake_error *err);

/* The weld and edges of one mesh, built once and shared by every stage that needs
 * them (validation's topology checks, normals, fins). Validation builds it
 * (bake__validate_on); skip marks the triangles it left out: an index >= the
 * vertex count or a non-finite position at a corner (mesh.index_range and
 * mesh.nonfinite). */
typedef struct bake__topology {
    double epsilon;  /* the weld's epsilon (0: exact) */
    uint8_t *skip;   /* triangle_count */
    bake__weld weld;
    bake__edges edges;
    double weld_seconds, edges_seconds; /* what building them took */
} bake__topology;

/* Vertices appended to the mesh after the weld (copies of earlier vertices,
 * e.g. split at a tangent seam) join their source's welded id:
 * remap[old_count + i] = remap[src[i]] for i < new_count - old_count. */
bake_result bake__weld_extend(bake__weld *weld, uint32_t new_count, const uint32_t *src);
void bake__topology_free(bake__topology *topo);

/* Fans around each welded vertex: the triangles at a vertex, joined when they
 * share an edge through it (any edge with two or more faces, so a vertex on a
 * non-manifold edge is not counted again as a non-manifold vertex). fans[v]
 * (weld->welded_count) gets the number of groups; a manifold vertex has one
 * (zero when no edge-carrying triangle uses it). Union-find over corners. */
bake_result bake__vertex_fans(const uint32_t *indices, const bake__weld *weld,
                             const bake__edges *edges, uint32_t *fans);

/* Connected components of the welded mesh over the triangles not skipped
 * (collapsed triangles included). component[t] (triangle_count, may be NULL)
 * gets a dense component id numbered by first triangle, UINT32_MAX for skipped
 * triangles; returns the count in *count. */
bake_result bake__components(const uint32_t *indices, uint32_t triangle_count,
                            const bake__weld *weld, const uint8_t *skip, uint32_t *component,
                            uint32_t *count);

/* Union-find over flat arrays (path halving, the lower root wins so the
 * result does not depend on the order of unions). */
static inline uint32_t bake__uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/* Returns 1 when a and b were in different sets. */
static inline int bake__uf_union(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = bake__uf_find(parent, a);
    b = bake__uf_find(parent, b);
    if (a == b)
        return 0;
    if (a < b)
        parent[b] = a;
    else
        parent[a] = b;
    return 1;
}

#endif
