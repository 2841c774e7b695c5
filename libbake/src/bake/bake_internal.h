/* bake_internal.h — the bake stages behind bake_asset(), one file each. */
#ifndef BAKE_INTERNAL_H
#define BAKE_INTERNAL_H

#include "bake/asset.h"
#include "fur/fur.h"
#include "core.h"
#include "topology.h"
#include "validate_stage.h"

/* skin_check.c: the mesh's skin and clips against the formats reader's rules
 * for SKIN and ANIM (BAKE_ERR_DATA naming the joint or channel at fault). */
bake_result bake__skin_check(const bake_mesh *mesh, bake_error *err);

/* normals.c: smooth normals, area-weighted (angle-free, as most DCC tools), over
 * the welded positions (weld, or an exact weld of its own when NULL), into
 * mesh->normals (allocated). Triangles with an index out of range must not be passed. */
bake_result bake__mesh_generate_normals(bake_mesh *mesh, const bake__weld *weld, bake_error *err);

/* tangents.c: bake_mesh_generate_tangents() with normals (when missing) over weld
 * (may be NULL), and *split_src (may be NULL; bake__malloc'ed, NULL when nothing
 * split) = the source vertex of each vertex appended at a seam. */
bake_result bake__tangents_generate(bake_mesh *mesh, uint32_t uv_set, const bake__weld *weld,
                                   uint32_t **split_src, bake_error *err);

/* frames.c: the mesh's normals / tangents made what the asset promises (unit length within
 * FUR_UNIT_TOLERANCE, tangent w = +-1): those that are not are repaired (frames.c says how);
 * returns how many were. Triangles with an index out of range are skipped. */
uint32_t bake__normals_conform(bake_mesh *mesh);
uint32_t bake__tangents_conform(bake_mesh *mesh);

/* fins.c: the EDGE and FINS chunk records from the welded edges.
 * skip (triangle_count, may be NULL) marks triangles left out of topology. */
typedef struct bake__fin_set {
    uint32_t edge_count, fin_count;
    uint32_t boundary_edges, nonmanifold_edges;
    fur_edge *edges;
    fur_fin *fins;
} bake__fin_set;
bake_result bake__fins_build(const bake_mesh *mesh, const bake__weld *weld, const bake__edges *edges,
                            int keep_nonmanifold, bake__fin_set *out, bake_error *err);
void bake__fin_set_free(bake__fin_set *set);
/* 1 when the set is one fin per edge, each what fur_fins_derive gives (FORMAT.md 2.3): the bake then
 * writes FINS empty and the reader derives them. */
int bake__fins_derivable(const bake_mesh *mesh, const uint32_t *weld, const bake__fin_set *set);

/* basecolor.c: the base colour texture in the fur UV layout, RGBA8 (sRGB), with
 * a mip chain (averaged in linear light). levels[0] is size x size. Material
 * textures are read through their material's UV set; an override image through
 * color_uv_set (the mesh's own UVs; the fur layout where the mesh has none). */
typedef struct bake__texture {
    uint32_t size, levels;
    uint8_t *level[16];
} bake__texture;
bake_result bake__base_color(const bake_mesh *mesh, uint32_t fur_uv_set, uint32_t color_uv_set, uint32_t size,
                            const uint8_t *override_rgba, uint32_t override_w, uint32_t override_h,
                            const float *flat_color, bake__texture *out, bake_error *err);
void bake__texture_free(bake__texture *t);
/* The default base colour side: the smallest power of two at least the larger side of the
 * largest image the base colour reads (override_w x override_h, or the materials' images the
 * triangles use), at most cap; 4 (one block) when it reads no image (flat colours). */
uint32_t bake__base_color_auto_size(const bake_mesh *mesh, uint32_t override_w, uint32_t override_h,
                                   const float *flat_color, uint32_t cap);

/* texcompress.c: levels (size x size, halving) block-compressed into format, FUR_TEXTURE_RGTC2
 * from RG8 or FUR_TEXTURE_BC1 from RGBA8 (alpha dropped); out[l] (levels entries) gets
 * fur_texture_level_bytes() bytes each, freed with bake_free. */
bake_result bake__texture_compress(uint32_t format, uint32_t size, uint32_t levels, const uint8_t *const *in,
                                  uint8_t **out, bake_error *err);
/* HAIR and BASE into the writer, each compressed where asked (stats: their formats and bytes). */
fur_result bake__write_textures(fur_writer *w, const bake_hair_map *hair, const bake__texture *base, int compress_hair,
                               int compress_base, bake_stats *stats, fur_error *err);
/* vpack.c: VNRM and VTAN in their compact 2.3 layouts (octahedral snorm16; FORMAT.md "Compact vertex
 * chunks"), 4 and 8 bytes a vertex; freed with bake_free. */
bake_result bake__vertices_pack(const bake_mesh *mesh, int16_t **normals, int16_t **tangents, bake_error *err);
/* 1 when every GROM texel is (128, 128): hair standing straight everywhere. */
int bake__groom_uniform(const bake_groom *groom);

/* groom.c: GSHP from the groom's desc, the hair's (undercoat) and the layout's scale; and the
 * groom's part of META's "bake" object. */
void bake__groom_shape(const bake_groom_desc *g, const bake_hair_desc *hair, double uv_per_world, fur_shape *out);
/* groom.png in dir (--write-maps): the GROM texels as R, G, with B 128, rows from v = 0 down. */
bake_result bake__groom_write_png(const char *dir, const bake_groom *groom, bake_error *err);
struct cJSON;
void bake__groom_meta(struct cJSON *bake, const bake_groom_desc *g, const bake_hair_desc *hair,
                     const bake_groom *groom);

/* describe.c: the fur UV layout's description (bake_stats_fur_uv_json's object), which META's
 * "bake" object embeds as "fur_uv"; NULL when out of memory. */
struct cJSON *bake__fur_uv_describe(const bake_stats *stats);

#endif
