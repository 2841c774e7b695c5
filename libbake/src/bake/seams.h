/* seams.h — the hair map continued over the cuts of a fur UV layout (seams.c). Internal.
 *
 * A chart border of a fur layout is an edge whose two triangles meet on the surface but
 * lie in different places in UV. The hair raster draws each hair with its own triangle's
 * mapping only, so the texels just outside a chart (its gutter) hold height 0, and the
 * hairs of the chart across the cut are missing there: the runtime's bilinear filter and
 * mips then read a hole or a thin line along every border. bake__seams_hair continues the
 * map over each cut through the edge adjacency:
 *   - a gutter texel (its centre inside no triangle) within `band` texels of a border edge
 *     of triangle t, on the far side of the edge, takes the value at the same surface point
 *     in the neighbouring triangle's chart (the neighbour unfolded about the shared edge),
 *     keeping the taller hair (bake__hair_texel_key) of that and its own; of several border
 *     edges within reach, the nearest one (then the lowest edge index) decides;
 *   - a texel inside t within `band` texels of the edge takes the taller of its own value
 *     and the neighbour chart's gutter value at the same surface point (the neighbour's
 *     hairs that spill over the cut), so hairs rooted near a cut show on both sides.
 * Values are read from level 0 as the raster left it, so the result does not depend on the
 * order of the edges. The coarser levels are built again where level 0 changed (they must
 * hold level 0's mips on entry, as bake__hair_draw leaves them). */
#ifndef BAKE_SEAMS_H
#define BAKE_SEAMS_H

#include "core.h"
#include "topology.h"
#include "bake/groom.h"
#include "bake_internal.h"

/* How far (texels of level 0) a cut is continued: enough for the bilinear filter and the
 * first three mips to read hair, not empty gutter, at a chart's border. */
#define BAKE_SEAM_BAND 8.0

/* level[0..levels) as bake__hair_draw made them (size x size RG8 at level 0, its mips above); uv the fur
 * layout's UV set; skip (triangle_count, may be NULL) the triangles topology left out.
 * *gutter_texels / *inner_texels (may be NULL) get how many texels changed. Only
 * BAKE_ERR_NOMEM fails. */
bake_result bake__seams_hair(const bake_mesh *m, const float *uv, const bake__weld *weld, const bake__edges *edges,
                            const uint8_t *skip, uint8_t *const level[], uint32_t levels, uint32_t size,
                            double band, uint64_t *gutter_texels, uint64_t *inner_texels, bake_error *err);

/* The cuts of a fur layout for the groom and the base colour, which are continued over them the
 * same way: a gutter texel (one the texture's raster did not draw) within band texels of a border edge of
 * triangle t, on the far side (and at most a texel past the edge's ends), belongs to the nearest
 * such edge (then the lower edge index), and takes the value of the texel holding the same
 * surface point in the neighbour's chart (unfolded about the edge, as above), or the nearest of
 * the four around that point, where that texel was drawn and its centre lies in the neighbour's
 * chart (reached from the neighbour by walking across edges inside the chart, never a cut); a
 * texel without one is left to the gutter filling. Values are read from drawn texels only and
 * written to undrawn ones only, so the order of the edges does not matter. The texels written
 * count as drawn for the gutter filling that follows. */
typedef struct bake__seam_cuts {
    const float *uv; /* the fur layout's UV set */
    const bake__weld *weld;
    const bake__edges *edges;
    const uint8_t *skip; /* triangle_count, may be NULL */
    double band;         /* texels of the texture continued */
} bake__seam_cuts;

/* The base colour in linear light (4 floats a texel, size^2), covered[i] 1 where the raster drew
 * (0 elsewhere; "drawn" above): the colour copied as it is. Only BAKE_ERR_NOMEM fails. */
bake_result bake__seams_color(const bake_mesh *m, const bake__seam_cuts *cuts, uint32_t size, float *lin,
                             uint8_t *covered, bake_error *err);

/* The groom (RG8 tangent-space lean, size^2), mask[i] 1 where the raster drew (0 elsewhere;
 * "drawn" above): the far chart's
 * lean is a world vector through its frame at the texel read (the vertex frames interpolated at
 * that point, clamped into the far triangle), written in the near triangle's frame at the nearest
 * point of the edge, projected onto its tangent plane with its length kept. Needs the mesh's
 * normals and tangents (nothing is done without). Only BAKE_ERR_NOMEM fails. */
bake_result bake__seams_groom(const bake_mesh *m, const bake__seam_cuts *cuts, uint32_t size, uint8_t *tex,
                             uint8_t *mask, bake_error *err);

/* groom.c: bake_groom_generate with the cuts continued (bake__seams_groom) before the gutters
 * are grown; cuts NULL: bake_groom_generate. */
bake_result bake__groom_generate_cut(const bake_mesh *mesh, uint32_t uv_set, uint32_t size,
                                    const bake_groom_desc *desc, const bake__seam_cuts *cuts, bake_groom **out,
                                    bake_error *err);

/* basecolor.c: bake__base_color with the cuts continued (bake__seams_color) before the gutters are
 * filled; cuts NULL: bake__base_color. */
bake_result bake__base_color_cut(const bake_mesh *mesh, uint32_t fur_uv_set, uint32_t color_uv_set, uint32_t size,
                                const uint8_t *override_rgba, uint32_t override_w, uint32_t override_h,
                                const float *flat_color, const bake__seam_cuts *cuts, bake__texture *out,
                                bake_error *err);

/* The corners of half-edge h = 3t + k: from k, to k + 1, and the third. */
static inline void bake__seam_he_corners(const bake_mesh *m, uint32_t h, uint32_t *from, uint32_t *to,
                                        uint32_t *third)
{
    const uint32_t *ix = &m->indices[3 * (size_t)(h / 3)];
    *from = ix[h % 3];
    *to = ix[(h + 1) % 3];
    *third = ix[(h + 2) % 3];
}

/* Whether corners a and b sit at the same UV. */
static inline int bake__seam_same_uv(const float *uv, uint32_t a, uint32_t b)
{
    return uv[2 * (size_t)a] == uv[2 * (size_t)b] && uv[2 * (size_t)a + 1] == uv[2 * (size_t)b + 1];
}

#endif
