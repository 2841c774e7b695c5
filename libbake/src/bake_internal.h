/* bake_internal.h — the bake stages behind bake_asset(), one file each. */
#ifndef BAKE_INTERNAL_H
#define BAKE_INTERNAL_H

#include "bake/asset.h"
#include "fur/fur.h"
#include "alloc_large.h"
#include "topology.h"

/* mesh.c: the diagonal of the positions' bounding box (NaN or infinite for such positions;
 * 0 without vertices). */
double bake_mesh_diagonal(const bake_mesh *mesh);

/* normals.c: smooth normals, area-weighted (angle-free, as most DCC tools), over
 * the welded positions, into mesh->normals (allocated). */
bake_result bake_mesh_generate_normals(bake_mesh *mesh, bake_error *err);

/* fins.c: the EDGE and FINS chunk records from the welded edges.
 * skip (triangle_count, may be NULL) marks triangles left out of topology. */
typedef struct bake_fin_set {
    uint32_t edge_count, fin_count;
    uint32_t boundary_edges, nonmanifold_edges;
    fur_edge *edges;
    fur_fin *fins;
} bake_fin_set;
bake_result bake_fins_build(const bake_mesh *mesh, const bake_weld *weld, const bake_edges *edges,
                            int keep_nonmanifold, bake_fin_set *out, bake_error *err);
void bake_fin_set_free(bake_fin_set *set);

/* The same records in blocks, for streaming them into the writer without
 * holding them all: counts first (edge_count, fin_count, boundary and
 * non-manifold edges; no arrays), then edges [first, first + n) into
 * edge_out (n records, may be NULL) and their fins into fin_out (may be NULL);
 * returns the number of fins written. */
void bake_fins_count(const bake_edges *edges, int keep_nonmanifold, bake_fin_set *counts);
uint32_t bake_fins_emit(const bake_mesh *mesh, const bake_weld *weld, const bake_edges *edges,
                        int keep_nonmanifold, uint32_t first, uint32_t n, fur_edge *edge_out,
                        fur_fin *fin_out);

/* basecolor.c: the base colour texture in the fur UV layout, RGBA8 (sRGB), with
 * a mip chain (averaged in linear light). levels[0] is size x size. */
typedef struct bake_texture {
    uint32_t size, levels;
    uint8_t *level[16];
} bake_texture;
bake_result bake_base_color(const bake_mesh *mesh, uint32_t fur_uv_set, uint32_t size,
                            const uint8_t *override_rgba, uint32_t override_w, uint32_t override_h,
                            const float *flat_color, bake_texture *out, bake_error *err);
void bake_texture_free(bake_texture *t);

/* fix_tiles.c: shifts every fixable island of report into [0,1]; returns how many. */
uint32_t bake_fix_tiles(bake_mesh *mesh, uint32_t uv_set, const bake_report *report);

#endif
