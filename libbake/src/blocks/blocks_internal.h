/* blocks_internal.h — what the public building blocks (bake/blocks.h) share: stride
 * handling, and the entry the bake's validate stage calls (it hands the weld and
 * edges over to the later stages). Internal to libbake. */
#ifndef BAKE_BLOCKS_INTERNAL_H
#define BAKE_BLOCKS_INTERNAL_H

#include "bake/blocks.h"

#include <stdint.h>
#include "core.h"
#include "topology.h"

/* A read-only array in a view whose struct has non-const fields (bake_mesh, bake__weld,
 * bake__edges): the algorithms behind the blocks only read those views. */
static inline void *bake__view_ptr(const void *p)
{
    return (void *)(uintptr_t)p;
}

/* arrays->name, or "mesh". */
const char *bake__arrays_name(const bake_arrays *a);

/* width floats per vertex (vertex_count of them) packed: *out = data itself when stride
 * is 0 or 4 * width, else a copy into *scratch (bake__malloc'ed; the caller frees it, also
 * on failure). NULL data gives *out = NULL. BAKE_ERR_ARGUMENT names `what` for a stride
 * that is not a multiple of 4 or shorter than the element. */
bake_result bake__arrays_packed(const bake_arrays *a, const char *what, const float *data, size_t stride,
                               uint32_t width, const float **out, float **scratch, bake_error *err);

/* A view of a bake_mesh's arrays (packed; the UVs of set uv_set, NULL when it has none). */
bake_arrays bake__arrays_of(const bake_mesh *mesh, uint32_t uv_set);

/* bake_arrays_validate with the bake's extras: the UVs stand for UV set uv_set of a mesh
 * with uv_set_count sets (the report and its messages say so), and topo as in
 * bake__validate_on (the weld and edges handed over, or reused). */
bake_result bake__arrays_validate_on(const bake_arrays *a, uint32_t uv_set, uint32_t uv_set_count,
                                    const bake_validate_desc *desc, bake__topology *topo, bake_report **out,
                                    bake_error *err);

/* The bake's layout stage through bake_arrays_fur_layout: bake__layout_build's contract
 * (layout.h; ld->uv the mesh's UV set or NULL), its arrays allocated here (free with
 * bake__layout_free, also on failure). */
struct bake__layout_desc;
struct bake__layout;
bake_result bake__layout_arrays(const bake_mesh *mesh, const bake__weld *weld, const bake__edges *edges,
                               const struct bake__layout_desc *ld, struct bake__layout *out, bake_error *err);

/* The bake's hair stage through bake_arrays_hair_plan and bake_arrays_hair_map: the texture
 * of bake_hair_generate(mesh, desc) into *texels (bake__malloc'ed, the chain in one buffer;
 * the caller frees it, also on failure) and *map, a view whose levels point into it (not
 * for bake_hair_map_free). */
bake_result bake__hair_arrays(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map *map,
                             uint8_t **texels, bake_error *err);

#endif
