/* layout.h — the fur UV layout: charts, their flattening and their packing into
 * [0,1]^2, for meshes whose own UVs cannot carry fur (they overlap, tile, stretch,
 * or are missing). Internal to libbake; the bake's "layout" stage calls it.
 *
 * Charts: the mesh's own UV islands (when desc->uv is given), cut at UV seams and
 * wherever a chart would overlap itself (mirrored halves become two charts); faces
 * without usable UVs (missing, degenerate, non-finite) get charts grown from the
 * surface (normal clustering, a flattening that cannot fold, checked for overlap).
 * Neighbouring charts are then merged where their union still flattens within
 * the same bound (every chart border is a fur seam).
 * Each chart is scaled by its world area (uniform texel density over the surface),
 * rotated to a tight bounding box and packed without overlap, at least
 * desc->gutter_texels texels (at desc->texture_size) from every other chart and
 * from the square's border. Deterministic: the same input gives the same layout.
 */
#ifndef BAKE_LAYOUT_H
#define BAKE_LAYOUT_H

#include "core.h"
#include "topology.h"

typedef struct bake__layout_desc {
    const float *uv;        /* the mesh UV set charts start from (2 floats per vertex), or NULL:
                               every chart is grown from the surface */
    uint32_t texture_size;  /* the hair texture's side; gutters are texels of it (0 = 2048) */
    double gutter_texels;   /* G: the least gap between charts and to the border (0 = 4) */
    const uint8_t *skip;    /* triangle_count bytes, non-zero: left out (bad index, NaN
                               position); may be NULL */
} bake__layout_desc;

typedef struct bake__layout {
    uint32_t triangle_count;
    float *corner_uv;         /* 6 * triangle_count: fur UV of corner k of triangle t at
                                 [6t + 2k], [6t + 2k + 1], inside [0,1]; 0 for skipped */
    uint32_t *triangle_chart; /* triangle_count: chart of each triangle, UINT32_MAX if skipped */
    uint32_t chart_count;
    uint32_t charts_from_uv;  /* charts taken from the mesh's UVs (after cutting) */
    uint32_t charts_grown;    /* charts grown from the surface */
    double efficiency;        /* sum of the charts' UV areas / the square's area (1) */
    double scale;             /* UV units per world unit, the same for every chart */
} bake__layout;

/* Builds the layout of mesh over its welded topology (weld, edges: as validation
 * built them). BAKE_ERR_ARGUMENT for a NULL argument (or a weld/edges of another
 * mesh, a gutter over a quarter of the texture), BAKE_ERR_NOMEM, and
 * BAKE_ERR_DATA when no triangle has world area (nothing to lay out), when a
 * triangle not in desc->skip has an index out of range or a non-finite
 * position, or when the charts cannot fit the square with their gutters at any
 * scale (e.g. a soup of more separate triangles than texture_size^2 / (G+1)^2).
 * Mesh UV charts are kept only where their UVs are usable for fur: finite, not
 * degenerate, squashing a circle by at most LAY_UV_MAX_ANISO, and a chart's
 * texel density within LAY_UV_MAX_DEV of its mean (layout_internal.h); the rest
 * is grown from the surface. */
bake_result bake__layout_build(const bake_mesh *mesh, const bake__weld *weld, const bake__edges *edges,
                              const bake__layout_desc *desc, bake__layout *out, bake_error *err);

/* Applies a layout to mesh: vertices whose corners got different fur UVs are split
 * (every attribute copied: normals, tangents, UV sets, joints, weights), the
 * indices rewritten, and the fur UVs appended as a new UV set, its index in
 * *fur_uv_set. *split_src (bake__malloc'ed; NULL when nothing split) gets the
 * source vertex of each appended vertex, *split_count their number, for
 * bake__weld_extend. BAKE_ERR_UNSUPPORTED when the mesh already has
 * BAKE_MAX_UV_SETS sets. */
bake_result bake__layout_apply(bake_mesh *mesh, const bake__layout *layout, uint32_t *fur_uv_set,
                              uint32_t **split_src, uint32_t *split_count, bake_error *err);

void bake__layout_free(bake__layout *layout);

#endif
