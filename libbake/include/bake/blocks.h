/* bake/blocks.h — the bake's algorithms as building blocks over arrays you own.
 *
 * For an engine that has its own importer and asset format: furbake's weld, edge
 * adjacency and fin strips, tangent frames, fur UV layout, hair-height map and UV
 * validation, called on your vertex and index arrays, as meshoptimizer offers its
 * algorithms. No bake_mesh is needed. bake_asset() is built from these same functions
 * (its weld, adjacency, fins, tangents, layout and hair stages call them), so a block
 * gives the bytes the bake would.
 *
 * Conventions, for every function below:
 *   Input:   a bake_arrays (your arrays, read only, never kept after the call).
 *            Strides are in bytes; 0 means tightly packed (12 for positions, 8 for UVs).
 *            A stride must be a multiple of 4 and at least the element's size.
 *            Indices are three uint32 per triangle, counter-clockwise front faces.
 *            UVs follow glTF: u right, v down; a NaN UV means "no UV" (as bake_mesh).
 *   Output:  arrays you allocate, sized by the *_bound function named beside each
 *            call; a block writes only into them (and only the parts its contract names).
 *   State:   none. No globals; each call is independent and may run on any thread
 *            beside others. Scratch memory is allocated and freed inside the call,
 *            as each function says (a strided input is first copied into a packed
 *            scratch array: 12 bytes per vertex for positions, 8 for UVs).
 *   Errors:  a bake_result (BAKE_OK = 0); err (may be NULL) gets a message naming
 *            arrays->name and the element at fault, as the rest of the library.
 *            BAKE_ERR_ARGUMENT: a NULL array the call needs, a bad stride, an output
 *            bound exceeded; BAKE_ERR_DATA: an index out of range, a remap entry out
 *            of range; BAKE_ERR_NOMEM: the scratch could not be allocated. On failure
 *            the outputs hold no meaning.
 *   Determinism: the same input gives the same bytes, whatever the thread count.
 *
 * A typical chain (what the bake does):
 *   bake_arrays_weld       positions -> remap (vertex -> welded id)
 *   bake_arrays_adjacency  indices + remap -> edges between welded ids, with their corners
 *   bake_arrays_fins       edges -> edge records and fin records (formats/FORMAT.md EDGE, FINS)
 *   bake_arrays_fur_layout positions (+ UVs) + remap + edges -> a fur UV per triangle corner
 *   bake_arrays_tangents   positions, normals, UVs -> a tangent per vertex (seams split)
 *   bake_arrays_hair_plan  positions, fur UVs -> the hair texture's size, the defaults
 *   bake_arrays_hair_map   positions, fur UVs, the plan -> the hair-height texture and its mips
 *   bake_arrays_validate   the fur checks (bake/validate.h) on your arrays
 *
 * The header compiles as C11 and as C++.
 */
#ifndef BAKE_BLOCKS_H
#define BAKE_BLOCKS_H

#include "bake/hairmap.h"
#include "bake/mesh.h"
#include "bake/validate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Your mesh, as arrays. Fields a block does not read may be left 0 / NULL. */
typedef struct bake_arrays {
    const char *name;          /* names the mesh in error messages; NULL: "mesh" */
    uint32_t vertex_count;
    const float *positions;    /* 3 floats per vertex */
    size_t position_stride;    /* bytes between vertices; 0 = 12 */
    const float *normals;      /* 3 floats per vertex (unit length), or NULL */
    size_t normal_stride;      /* 0 = 12 */
    const float *tangents;     /* 4 floats per vertex, or NULL (only validation reads them) */
    size_t tangent_stride;     /* 0 = 16 */
    const float *uvs;          /* 2 floats per vertex, or NULL */
    size_t uv_stride;          /* 0 = 8 */
    uint32_t triangle_count;
    const uint32_t *indices;   /* 3 per triangle */
} bake_arrays;

/* ---- weld ------------------------------------------------------------------------------ */

/* Entries of bake_arrays_weld's `first` output: at most one welded id per vertex. */
BAKE_API size_t bake_arrays_weld_bound(uint32_t vertex_count);

/* Welds vertices by position, so that UV and normal seams stop being borders.
 * Reads: positions (vertex_count). epsilon <= 0: positions bit-exactly equal (-0 == +0)
 * weld; epsilon > 0 (finite): a vertex joins the lowest-numbered earlier welded vertex
 * whose first vertex lies within epsilon (Euclidean, in double), else starts a new one
 * (greedy in vertex order, not transitive, as DCC tools' "weld distance"); there a NaN
 * or infinite position welds with nothing (the exact weld compares bits only).
 * Writes: remap[v] (vertex_count) the welded id of v, dense 0..*welded_count-1, numbered
 * in the order of each id's first vertex; first[w] (may be NULL; bake_arrays_weld_bound)
 * the lowest vertex with id w; *welded_count.
 * Errors: BAKE_ERR_ARGUMENT (no positions, remap or welded_count; a bad stride; epsilon
 * NaN or infinite). Cost: O(vertex_count) expected: a hash table of the key bits (two
 * threads from 65536 vertices on; scratch 24 to 40 bytes per vertex), or with an epsilon
 * a hash grid of epsilon cells (scratch 68 to 132 bytes per vertex, 4 more without
 * `first`). */
BAKE_API bake_result bake_arrays_weld(const bake_arrays *arrays, double epsilon, uint32_t *remap,
                                      uint32_t *first, uint32_t *welded_count, bake_error *err);

/* ---- edge adjacency --------------------------------------------------------------------- */

/* Corner ("half-edge") h = 3 * t + k is the edge of triangle t from corner k to corner
 * (k + 1) % 3. Edges are undirected pairs of welded ids. */
#define BAKE_ARRAYS_NO_EDGE 0xFFFFFFFFu

/* The edges, as arrays you allocate: bound = bake_arrays_adjacency_bound(triangle_count). */
typedef struct bake_adjacency {
    uint32_t edge_count;       /* written */
    uint32_t *edge_verts;      /* 2 * bound: the welded ids of edge e, edge_verts[2e] < edge_verts[2e+1] */
    uint32_t *edge_first;      /* bound + 1: edge e's corners are edge_corners[edge_first[e] .. edge_first[e+1]) */
    uint32_t *edge_corners;    /* 3 * triangle_count: the corners grouped by edge, each group ascending */
    uint32_t *corner_edge;     /* 3 * triangle_count: the edge of each corner, or BAKE_ARRAYS_NO_EDGE */
} bake_adjacency;

/* Edges a mesh of triangle_count triangles can have at most: 3 * triangle_count. */
BAKE_API size_t bake_arrays_adjacency_bound(uint32_t triangle_count);

/* Builds the edges between welded vertices and the corners on each.
 * Reads: indices (triangle_count), vertex_count, remap (vertex_count, as bake_arrays_weld
 * writes it: every entry < welded_count), skip (triangle_count bytes, may be NULL:
 * non-zero leaves a triangle out, for indices out of range or NaN positions).
 * A triangle with two corners on one welded vertex ("collapsed") has no edges; its
 * corners, and a skipped triangle's, get BAKE_ARRAYS_NO_EDGE.
 * Writes: adj->edge_count and its arrays. Edges come sorted by (lower id, higher id).
 * An edge with one corner is a border, two a manifold edge, more non-manifold.
 * Errors: BAKE_ERR_ARGUMENT (NULL arrays), BAKE_ERR_DATA (an index >= vertex_count in
 * a triangle not skipped; a remap entry >= welded_count). Cost: O(triangle_count +
 * welded_count) (a counting sort on the lower id; fans of more than 64 edges sorted by
 * qsort); scratch 4 bytes per welded id (and 8 per edge of the longest such fan). */
BAKE_API bake_result bake_arrays_adjacency(const bake_arrays *arrays, const uint32_t *remap,
                                           uint32_t welded_count, const uint8_t *skip,
                                           bake_adjacency *adj, bake_error *err);

/* ---- fin strips ------------------------------------------------------------------------- */

#define BAKE_ARRAYS_NO_FACE 0xFFFFFFFFu
enum { BAKE_ARRAYS_FIN_BOUNDARY = 1u << 0, BAKE_ARRAYS_FIN_NONMANIFOLD = 1u << 1 };

/* An edge and its first two faces (FORMAT.md "EDGE"): f1 = BAKE_ARRAYS_NO_FACE on a border. */
typedef struct bake_edge_record {
    uint32_t v0, v1, f0, f1;
} bake_edge_record;

/* A fin on an edge (FORMAT.md "FINS"): the edge's two vertices as face f0 has them, va the
 * one welded to v0; flags BAKE_ARRAYS_FIN_*. */
typedef struct bake_fin {
    uint32_t edge, va, vb, flags;
} bake_fin;

typedef struct bake_fin_counts {
    uint32_t fins;             /* records written to fins */
    uint32_t boundary_edges;   /* edges with one face */
    uint32_t nonmanifold_edges;/* edges with more than two */
} bake_fin_counts;

/* Fin records bake_arrays_fins can write for edge_count edges: edge_count. */
BAKE_API size_t bake_arrays_fins_bound(uint32_t edge_count);

/* One fin per edge with one or two faces (Lengyel et al. 2001), and on non-manifold edges
 * too when keep_nonmanifold. Reads: indices, vertex_count, remap, adj (as
 * bake_arrays_adjacency wrote it). Writes: edges[e] (adj->edge_count) for every edge, its
 * first two faces (by corner order) in f0, f1; fins (bake_arrays_fins_bound), in edge
 * order; *counts. Errors: BAKE_ERR_ARGUMENT (NULL arrays), BAKE_ERR_DATA (an edge's
 * first corner out of range). Cost: O(edge_count); no scratch. */
BAKE_API bake_result bake_arrays_fins(const bake_arrays *arrays, const uint32_t *remap,
                                      const bake_adjacency *adj, int keep_nonmanifold,
                                      bake_edge_record *edges, bake_fin *fins, bake_fin_counts *counts,
                                      bake_error *err);

/* ---- tangent frames --------------------------------------------------------------------- */

/* Output vertices bake_arrays_tangents can make: vertex_count + 3 * triangle_count. */
BAKE_API size_t bake_arrays_tangents_bound(uint32_t vertex_count, uint32_t triangle_count);

/* MikkTSpace-compatible tangent frames (bake/tangents.h: the convention, glTF's) from
 * positions, normals and uvs (all three required; normals unit length). Frames come per
 * corner; a vertex whose corners need different frames (a mirror seam) is split.
 * Writes: *vertex_count_out (NV >= vertex_count); indices_out (3 * triangle_count) the
 * triangles over the NV vertices (vertices < vertex_count keep their number; each vertex
 * NV > k >= vertex_count is a copy of vertex_source[k - vertex_count], whose attributes
 * you copy); tangents (4 floats per vertex, NV of them: xyz unit along +u, w = +-1; a
 * vertex no triangle uses gets 0,0,0,1); vertex_source (NV - vertex_count entries).
 * All three arrays sized by bake_arrays_tangents_bound. indices_out may not alias
 * arrays->indices. Errors: BAKE_ERR_ARGUMENT (a missing array, a bad stride),
 * BAKE_ERR_DATA (an index out of range; a split past BAKE_MAX_VERTICES), BAKE_ERR_EMPTY
 * (no triangles). Cost: O(triangle_count) expected (MikkTSpace's grouping by hashing, the
 * split per vertex), threads of its own on large meshes (joined before it returns);
 * scratch: MikkTSpace's per-corner working arrays and the split's per-vertex tables,
 * allocated and freed inside the call. */
BAKE_API bake_result bake_arrays_tangents(const bake_arrays *arrays, float *tangents, uint32_t *indices_out,
                                          uint32_t *vertex_source, uint32_t *vertex_count_out,
                                          bake_error *err);

/* ---- fur UV layout ---------------------------------------------------------------------- */

typedef struct bake_fur_layout_desc {
    uint32_t texture_size;     /* the hair texture's side: gutters are texels of it; 0 = 2048 */
    double gutter_texels;      /* the least gap between charts and to the border; 0 = 4 */
} bake_fur_layout_desc;

typedef struct bake_fur_layout_info {
    uint32_t chart_count;
    uint32_t charts_from_uv;   /* charts cut from the mesh's own UV islands */
    uint32_t charts_grown;     /* charts grown from the surface */
    double efficiency;         /* the charts' UV area / the square's */
    double scale;              /* UV units per world unit, the same for every chart */
} bake_fur_layout_info;

/* Corner UVs bake_arrays_fur_layout writes: 6 floats per triangle (triangle_chart: 1 per). */
BAKE_API size_t bake_arrays_fur_layout_bound(uint32_t triangle_count);

/* The fur UV layout (bake/asset.h "layout"): charts without overlap at one texel density
 * over the surface, packed into [0,1]^2 with gutters. Charts are cut from the mesh's UV
 * islands where arrays->uvs is given and usable there (finite, not degenerate, not
 * stretched past the layout's limits), else grown from the surface.
 * Reads: positions, uvs (may be NULL), indices; remap, welded_count and adj (as
 * bake_arrays_weld / bake_arrays_adjacency made them, with the same skip); skip
 * (triangle_count bytes, may be NULL). Writes: corner_uv (6 * triangle_count: corner k of
 * triangle t at [6t + 2k], [6t + 2k + 1], in [0,1]; 0 for skipped triangles),
 * triangle_chart (triangle_count: its chart, UINT32_MAX for skipped), *info (may be NULL).
 * Vertices whose corners got different UVs are yours to split.
 * Errors: BAKE_ERR_ARGUMENT (NULL arrays, a gutter over a quarter of the texture, more
 * charts than fit with their gutters), BAKE_ERR_DATA (a remap entry >= welded_count; no
 * triangle with area; an index out of range or a NaN position in a triangle not
 * skipped). Cost: grows with the triangles (cutting, growing and flattening charts) and
 * with the charts (the packing); scratch: the layout's per-triangle and per-chart working
 * arrays and its own copy of the outputs (28 bytes per triangle), plus 4 bytes per
 * welded id, all freed before it returns. */
BAKE_API bake_result bake_arrays_fur_layout(const bake_arrays *arrays, const uint32_t *remap,
                                            uint32_t welded_count, const bake_adjacency *adj,
                                            const uint8_t *skip, const bake_fur_layout_desc *desc,
                                            float *corner_uv, uint32_t *triangle_chart,
                                            bake_fur_layout_info *info, bake_error *err);

/* ---- hair-height map -------------------------------------------------------------------- */

/* Bytes of a hair-height texture of side size with its full mip chain (RG8; level l,
 * (size >> l)^2 texels, follows level l - 1 directly); 0 when size is not a power of
 * two in 1..16384. */
BAKE_API size_t bake_arrays_hair_map_bound(uint32_t size);

/* What bake_arrays_hair_map will do (bake_hair_plan_make on your arrays): the size it
 * uses (desc->size, or the auto size), the defaults, the expected hairs; the same
 * refusals. Reads: positions, uvs (the fur layout: required), indices; map_uvs (2
 * floats per vertex, map_uv_stride bytes apart; may be NULL) is the UV set the length
 * and density maps are read through (NULL: uvs). desc->uv_set, has_map_uv_set and
 * map_uv_set are ignored. Cost: O(triangle_count), no scratch beyond packed copies of
 * strided inputs. */
BAKE_API bake_result bake_arrays_hair_plan(const bake_arrays *arrays, const float *map_uvs, size_t map_uv_stride,
                                           const bake_hair_desc *desc, bake_hair_plan *plan, bake_error *err);

typedef struct bake_hair_info {
    uint32_t size, levels;     /* level 0's side; the mip levels written (down to 1x1) */
    uint64_t hair_count;       /* hairs drawn (bake_hair_map.hair_count) */
    double length, radius, density; /* as used, after defaults */
} bake_hair_info;

/* The hair-height texture (bake/hairmap.h: the rules, the texel encoding) with its mip
 * chain, as plan says (bake_arrays_hair_plan's, on these arrays and map UVs: its desc with
 * defaults and its size), into texels (texels_size bytes, at least
 * bake_arrays_hair_map_bound(plan->size)). Reads: as bake_arrays_hair_plan (and the desc's
 * maps). Writes: every byte of the chain; *info (may be NULL). Errors: BAKE_ERR_ARGUMENT
 * for a plan size that is no power of two in 1..16384 or texels_size too small (the
 * message gives the size needed), BAKE_ERR_ARGUMENT past 2^28 hairs.
 * Cost: O(hairs x their footprint in texels) plus O(size^2) for the mips; no scratch
 * beyond packed copies of strided inputs. A texture 512 or more wide with at least 1e5
 * texels of hair is drawn by a second thread too, each thread its half of the rows (the
 * bytes are the same). */
BAKE_API bake_result bake_arrays_hair_map(const bake_arrays *arrays, const float *map_uvs, size_t map_uv_stride,
                                          const bake_hair_plan *plan, uint8_t *texels, size_t texels_size,
                                          bake_hair_info *info, bake_error *err);

/* ---- validation ------------------------------------------------------------------------- */

/* The fur checks of bake/validate.h (UV: missing, outside [0,1], overlap, flips,
 * degenerate, islands, gutters, coverage, stretch, texel density; data: index range,
 * NaN/Inf in positions, normals, tangents; topology of the position weld) on your
 * arrays. Reads: positions, normals and tangents (may be NULL), uvs (NULL: uv.missing),
 * indices. desc as bake_validate's (NULL: defaults), except that desc->uv_set is
 * ignored: the UVs are arrays->uvs, reported as set 0.
 * Writes: *out, a report the library allocates (its findings and examples vary in
 * number), freed with bake_report_free; report->source is arrays->name (not copied:
 * keep it alive while you use the report). Errors: BAKE_ERR_ARGUMENT (no positions or
 * indices where counts say there are some, a bad stride), BAKE_ERR_NOMEM; a bad mesh is
 * reported, not refused. Cost: about linear in the triangles for most layouts (the exact
 * overlap test has a grid broad phase; stacked overlaps cost more, within a work budget);
 * a second thread runs the topology checks (the weld and adjacency above); scratch: per-
 * triangle working arrays, a position + UV weld, freed before it returns. */
BAKE_API bake_result bake_arrays_validate(const bake_arrays *arrays, const bake_validate_desc *desc,
                                          bake_report **out, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_BLOCKS_H */
