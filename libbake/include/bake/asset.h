/* bake/asset.h — bake a mesh into a .fur asset (formats/FORMAT.md).
 *
 * The stages, in order (each timed in bake_stats):
 *   validate    the fur checks (bake/validate.h); --fix-tiles shifts islands that a
 *               whole-tile shift brings into [0,1], then validation runs again; a mesh
 *               with errors is refused (BAKE_ERR_VALIDATION) unless forced, and one with
 *               triangles topology must leave out (an index out of range, a NaN
 *               position) always (BAKE_ERR_DATA). Inside it, on a second thread beside
 *               the UV checks (so their times overlap validate's):
 *     weld      positions welded across UV and normal seams (exact, or epsilon)
 *     adjacency welded edges with their one or two faces; non-manifold edges noted
 *   layout      the fur UV layout (fur_uv): under auto, when the mesh's own UVs fail
 *               the fur checks and only UV checks (uv.*: missing, overlap, outside
 *               [0,1] beyond a tile shift) fail, and always under repack, the bake
 *               lays the fur out itself: charts cut from the mesh's UV islands (or
 *               grown from the surface), at one texel density, packed into [0,1]
 *               with gutter_texels between them; vertices whose corners got different
 *               fur UVs are split (they join their source's welded vertex: edges and
 *               fins do not change). The new UV set is validated again on the same
 *               weld and edges; that report is the bake's, the first failure its reason.
 *   normals     smooth area-weighted normals over the weld, when the file has none
 *   tangents    MikkTSpace-compatible (bake/tangents.h) where the file has none
 *               (or always with regen_tangents); may split vertices on mirror seams
 *               (they join their source's welded vertex: edges do not change)
 *   fins        the EDGE and FINS records: one fin per eligible edge
 *   hair        the hair-height texture and its mips (bake/hairmap.h), then the groom
 *               (bake/groom.h): the lean per texel in the final layout's tangent frames
 *   base        base colour resampled into the fur UV layout, with mips
 *   write       the asset, written atomically (temporary file + rename)
 * The weld and the edges are built once and serve validation, normals and fins.
 *
 * The fur UV layout (VUVF) is the mesh's chosen UV set (after --fix-tiles) when it
 * passes the fur checks, else (fur_uv auto or repack) the layout the bake made; the
 * base colour is then resampled from the material's UVs (kept as VUVM) into it, and
 * tangents follow it. Deterministic: the same mesh and options give a
 * byte-identical file.
 */
#ifndef BAKE_ASSET_H
#define BAKE_ASSET_H

#include "bake/groom.h"
#include "bake/hairmap.h"
#include "bake/mesh.h"
#include "bake/validate.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bake_stage { /* in the order they run */
    BAKE_STAGE_VALIDATE = 0,
    BAKE_STAGE_WELD,      /* inside validate */
    BAKE_STAGE_ADJACENCY, /* inside validate */
    BAKE_STAGE_LAYOUT,    /* the fur UV layout, when the bake makes one */
    BAKE_STAGE_NORMALS,
    BAKE_STAGE_TANGENTS,
    BAKE_STAGE_FINS,
    BAKE_STAGE_HAIR,
    BAKE_STAGE_BASE,
    BAKE_STAGE_WRITE,
    BAKE_STAGE_COUNT_
} bake_stage;

BAKE_API const char *bake_stage_name(bake_stage stage); /* "validate", "normals", ... */

/* Where the fur is laid out (bake_desc.fur_uv). */
typedef enum bake_fur_uv {
    BAKE_FUR_UV_AUTO = 0, /* the mesh's UVs when they pass; a layout of the bake's own when only
                           * UV checks fail (uv.missing, uv.overlap, uv.outside_unfixable, ...) */
    BAKE_FUR_UV_MESH,     /* the mesh's UVs, or refused (validation errors) */
    BAKE_FUR_UV_REPACK,   /* always a layout of the bake's own, charts from the mesh's UV islands */
    BAKE_FUR_UV_COUNT_
} bake_fur_uv;

BAKE_API const char *bake_fur_uv_name(bake_fur_uv mode); /* "auto", "mesh", "repack" */

typedef struct bake_desc {
    uint32_t uv_set;              /* the UV set to check and to lay the fur out in (default 0) */
    bake_hair_desc hair;          /* zero fields take bake_hair_defaults(); hair.uv_set is set from uv_set */
    bake_groom_desc groom;        /* the groom (GROM, GSHP); zero: straight hair, no clumps or curl;
                                   * a comb map is read through the same UV set as the hair maps */
    uint32_t fin_segments;        /* segments per fin strip, 1..64; 0 = 4 */
    double weld_epsilon;          /* 0 = exact position weld */
    int keep_nonmanifold_fins;    /* 0: drop fins on non-manifold edges (default); 1: keep them */
    int fix_tiles;                /* shift islands into [0,1] where a whole-tile shift fixes them */
    bake_fur_uv fur_uv;           /* the fur UV layout: auto (default), mesh, repack */
    double gutter_texels;         /* a layout the bake makes: the least gap between charts and to the
                                   * border, in texels of the hair texture (at least 2048); 0 = 4 */
    int force;                    /* bake despite validation errors */
    int regen_tangents;           /* ignore the file's tangents */
    /* Base colour: color_image (a path, read through the mesh's UVs like the
     * material's own texture) overrides the material's texture; with neither, the
     * materials' base colour factors (or flat_color when has_flat_color) fill it. */
    const char *color_image;
    int has_flat_color;
    float flat_color[4];          /* linear RGBA */
    uint32_t base_size;           /* base colour texture side; 0 = follows the input: the smallest power
                                   * of two at least the larger side of the largest image it reads, at
                                   * most the hair texture's and 2048; 4 for one flat colour; the hair
                                   * texture's (at most 2048) for several colours without an image */
    bake_validate_desc validate;  /* severity overrides etc.; the bake validates with its own copy,
                                   * uv_set, weld_epsilon and progress set from above */
    const char *write_maps_dir;   /* when set, also write hair-height.png, hair-distance.png, base.png,
                                   * groom.png (GROM's R, G; B 128) and layout.png (the fur UV
                                   * layout's overlay) there */
    bake_progress_fn progress;    /* stage: bake_stage_name(), or a check's code during validate */
    void *progress_user;
    /* Block compression (FORMAT.md "Textures", 2.3): HAIR as RGTC2 (BC5) instead of RG8, BASE as
     * BC1 instead of RGBA8 (its alpha, which the runtime does not read, dropped). 0: uncompressed. */
    int compress_hair, compress_base;
    /* Compact vertices (FORMAT.md "Compact vertex chunks", 2.3): VNRM and VTAN as octahedral snorm16
     * (4 and 8 bytes a vertex instead of 12 and 16; directions within 0.003 degrees). 0: f32. */
    int compact_vertices;
} bake_desc;

typedef struct bake_stats {
    double seconds[BAKE_STAGE_COUNT_];
    double total_seconds;
    uint32_t vertices, triangles, welded_vertices;
    uint32_t edges, boundary_edges, nonmanifold_edges, fins;
    uint32_t split_vertices;      /* added by the tangent stage */
    uint32_t fixed_islands;       /* shifted by fix_tiles */
    int repacked;                 /* the bake made the fur UV layout (layout stage) */
    bake_check layout_reason;     /* repacked under auto: the first UV error of the mesh's own UVs;
                                   * BAKE_CHECK_COUNT_ otherwise (not repacked, or repack asked for) */
    uint32_t charts;              /* the layout's charts (0 when not repacked) */
    double efficiency;            /* the layout's charts' area / [0,1]^2 (0 when not repacked) */
    uint32_t layout_split_vertices; /* vertices the layout split (its charts' seams) */
    double layout_gutter_texels;  /* the layout's least gap between charts (0 when not repacked) */
    uint32_t hair_size, base_size;
    uint64_t hairs;
    uint64_t asset_bytes;
    bake_groom_source groom_source; /* what the groom was made from */
    double groom_lean_deg;        /* the comb's or comb map's full lean (0 otherwise) */
    double uv_per_world;          /* GSHP's */
    uint64_t groom_leaning_texels; /* covered texels whose hair leans */
    uint64_t groom_bytes;         /* GROM + GSHP chunk bytes */
    double tangent_mean_deg, tangent_max_deg; /* vs the file's tangents, when it had them; else NAN */
    uint32_t hair_format, base_format; /* as written: fur.h's FUR_TEXTURE_* */
    uint64_t hair_bytes, base_bytes;   /* HAIR and BASE chunk bytes */
} bake_stats;

/* The fur UV layout as the bake made it (not the mode asked for), as JSON text:
 * {"repacked": bool} and, when repacked, "reason" (the check code of the mesh's first UV
 * error under auto, else "requested"), "gutter_texels", "charts", "efficiency",
 * "split_vertices". The asset's META carries this object as "bake"."fur_uv", and
 * `furbake bake --json` as "fur_uv" (after the "mode" asked for): one description, so the
 * two cannot drift. Returns text to free with bake_free(), or NULL when out of memory. */
BAKE_API char *bake_stats_fur_uv_json(const bake_stats *stats);

/* Parameters the mesh cannot take are refused with BAKE_ERR_ARGUMENT before any
 * stage runs: a weld epsilon at least the mesh's bounding-box diagonal (every
 * vertex would weld into one: no edges, no fins), and what bake_hair_plan_make
 * refuses (no hair, too many hairs, too many texels to draw), and what bake_groom_check
 * refuses (against the hair length after defaults).
 * Bakes mesh into a .fur at out_path. mesh is modified: generated normals and
 * tangents, vertices split at tangent and layout seams (indices rewritten), and
 * with fix_tiles or a layout of the bake's own a UV set appended for the fur
 * layout (the mesh's own stay as read); a repacked mesh's tangents are the fur
 * layout's (the file's, if any, compared as with regen_tangents). desc is not changed (defaults are filled into the bake's own copy). *report (may be NULL) receives the
 * validation report, also when the bake is refused; the caller frees it.
 * mesh->source, when it names a readable file, is hashed (XXH64) into the metadata. */
BAKE_API bake_result bake_asset(bake_mesh *mesh, const bake_desc *desc, const char *out_path,
                       bake_report **report, bake_stats *stats, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_ASSET_H */
