/* seams.h — the hair map continued over the cuts of a fur UV layout (seams.c). Internal.
 *
 * A chart border of a fur layout is an edge whose two triangles meet on the surface but
 * lie in different places in UV. The hair raster draws each hair with its own triangle's
 * mapping only, so the texels just outside a chart (its gutter) hold height 0, and the
 * hairs of the chart across the cut are missing there: the runtime's bilinear filter and
 * mips then read a hole or a thin line along every border. bake_seams_hair continues the
 * map over each cut through the edge adjacency:
 *   - a gutter texel (its centre inside no triangle) within `band` texels of a border edge
 *     of triangle t, on the far side of the edge, takes the value at the same surface point
 *     in the neighbouring triangle's chart (the neighbour unfolded about the shared edge),
 *     keeping the taller hair (bake_hair_texel_key) of that and its own; of several border
 *     edges within reach, the nearest one (then the lowest edge index) decides;
 *   - a texel inside t within `band` texels of the edge takes the taller of its own value
 *     and the neighbour chart's gutter value at the same surface point (the neighbour's
 *     hairs that spill over the cut), so hairs rooted near a cut show on both sides.
 * Values are read from level 0 as the raster left it, so the result does not depend on the
 * order of the edges. The coarser levels are built again where level 0 changed (they must
 * hold level 0's mips on entry, as bake_hair_draw leaves them). */
#ifndef BAKE_SEAMS_H
#define BAKE_SEAMS_H

#include "core.h"
#include "topology.h"

/* How far (texels of level 0) a cut is continued: enough for the bilinear filter and the
 * first three mips to read hair, not empty gutter, at a chart's border. */
#define BAKE_SEAM_BAND 8.0

/* level[0..levels) as bake_hair_draw made them (size x size RG8 at level 0, its mips above); uv the fur
 * layout's UV set; skip (triangle_count, may be NULL) the triangles topology left out.
 * *gutter_texels / *inner_texels (may be NULL) get how many texels changed. Only
 * BAKE_ERR_NOMEM fails. */
bake_result bake_seams_hair(const bake_mesh *m, const float *uv, const bake_weld *weld, const bake_edges *edges,
                            const uint8_t *skip, uint8_t *const level[], uint32_t levels, uint32_t size,
                            double band, uint64_t *gutter_texels, uint64_t *inner_texels, bake_error *err);

#endif
