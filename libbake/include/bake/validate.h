/* bake/validate.h — can this mesh carry fur? The UV and topology checks.
 *
 * bake_validate() runs every check on one UV set of a bake_mesh and fills a
 * bake_report: the numbers of each check (stats), per-triangle flags for the
 * overlay picture, per-island data, and a list of findings. A finding has a
 * stable code (bake_check_code()), a severity, a count and capped examples.
 * A report "fails" when any finding that is not ignored has error severity.
 *
 * Conventions: UV areas are in units of the [0,1]^2 square (1 = the whole
 * layout); texel figures are at desc->texture_size. The overlap test is exact
 * (triangle-triangle intersection by convex clipping), not a raster.
 *
 * Default severities (overridable per code):
 *   error:   uv.missing, uv.outside_unfixable, uv.overlap (above the threshold),
 *            mesh.nonfinite, mesh.index_range
 *   warning: uv.outside_fixable, uv.overlap (at or below the threshold),
 *            uv.flipped, uv.degenerate, mesh.degenerate, topo.nonmanifold_edges,
 *            topo.nonmanifold_vertices, uv.gutter (below desc->min_gutter_texels)
 *   info:    topo.boundary_edges, topo.components, uv.islands, uv.coverage,
 *            uv.stretch, uv.texel_density, uv.gutter (otherwise)
 */
#ifndef BAKE_VALIDATE_H
#define BAKE_VALIDATE_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bake_severity {
    BAKE_SEVERITY_INFO = 0,
    BAKE_SEVERITY_WARNING,
    BAKE_SEVERITY_ERROR,
    BAKE_SEVERITY_COUNT_
} bake_severity;

/* The checks. The order is the report's order; codes never change. */
typedef enum bake_check {
    BAKE_CHECK_UV_MISSING = 0,        /* "uv.missing": the chosen UV set does not exist, or triangles have no (finite) UVs in it */
    BAKE_CHECK_INDEX_RANGE,           /* "mesh.index_range": triangle indices >= vertex_count */
    BAKE_CHECK_NONFINITE,             /* "mesh.nonfinite": NaN/Inf in positions, normals or tangents */
    BAKE_CHECK_UV_OUTSIDE_UNFIXABLE,  /* "uv.outside_unfixable": islands outside [0,1] no whole-tile shift brings in */
    BAKE_CHECK_UV_OUTSIDE_FIXABLE,    /* "uv.outside_fixable": islands outside [0,1] a whole-tile shift brings in */
    BAKE_CHECK_UV_OVERLAP,            /* "uv.overlap": UV triangles whose areas overlap */
    BAKE_CHECK_UV_FLIPPED,            /* "uv.flipped": UV winding opposite to the layout's dominant winding */
    BAKE_CHECK_UV_DEGENERATE,         /* "uv.degenerate": zero-area triangles in UV space */
    BAKE_CHECK_MESH_DEGENERATE,       /* "mesh.degenerate": zero-area triangles in 3D */
    BAKE_CHECK_TOPO_NONMANIFOLD_EDGE, /* "topo.nonmanifold_edges": welded edges with more than two faces */
    BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX, /* "topo.nonmanifold_vertices": welded vertices whose faces form more than one fan */
    BAKE_CHECK_TOPO_BOUNDARY,         /* "topo.boundary_edges": welded edges with one face (holes, open borders) */
    BAKE_CHECK_TOPO_COMPONENTS,       /* "topo.components": connected components of the welded mesh */
    BAKE_CHECK_UV_ISLANDS,            /* "uv.islands": UV islands (charts) */
    BAKE_CHECK_UV_GUTTER,             /* "uv.gutter": smallest gap between two islands, in texels */
    BAKE_CHECK_UV_COVERAGE,           /* "uv.coverage": fraction of [0,1]^2 covered */
    BAKE_CHECK_UV_STRETCH,            /* "uv.stretch": 3D area / UV area per triangle */
    BAKE_CHECK_UV_TEXEL_DENSITY,      /* "uv.texel_density": texels per world unit at texture_size */
    BAKE_CHECK_NO_HAIR_AREA,          /* "mesh.no_hair_area": no triangle has area both in 3D and in UV */
    BAKE_CHECK_UV_LOW_COVERAGE,       /* "uv.low_coverage": the UVs cover under 1% of [0,1]^2 (few texels, few hairs) */
    BAKE_CHECK_COUNT_
} bake_check;

BAKE_API const char *bake_check_code(bake_check check);        /* "uv.overlap" */
BAKE_API bake_check bake_check_from_code(const char *code);     /* BAKE_CHECK_COUNT_ when unknown */
BAKE_API const char *bake_severity_name(bake_severity s);       /* "info", "warning", "error" */
BAKE_API bake_severity bake_severity_from_name(const char *name); /* BAKE_SEVERITY_COUNT_ when unknown */

/* Options; zero-initialised fields take the defaults given beside them. */
typedef struct bake_validate_desc {
    uint32_t uv_set;              /* which UV set (default 0) */
    uint32_t texture_size;        /* texel figures at this size; 0 = 2048 */
    double uv_tolerance;          /* how far outside [0,1] still counts as inside; 0 = 1e-4 */
    double overlap_threshold;     /* uv.overlap is an error above this percent of the layout area; 0 = 0.1 */
    double min_gutter_texels;     /* uv.gutter warns below this; 0 = 2 */
    uint32_t max_examples;        /* examples kept per finding; 0 = 10 */
    double weld_epsilon;          /* topology welds positions closer than this; 0 = exact */
    /* Per-check severity: BAKE_SEVERITY_COUNT_ (or 0 when the mask bit is clear) keeps the default. */
    uint32_t severity_override_mask;              /* bit c: severity_override[c] applies */
    bake_severity severity_override[BAKE_CHECK_COUNT_];
    uint32_t ignore_mask;         /* bit c: check c is run but its finding is dropped */
    /* Progress: called now and then with done/total in [0,1]; may be NULL. */
    bake_progress_fn progress;
    void *progress_user;
} bake_validate_desc;

/* Per-triangle flags (bake_report.triangle_flags). */
enum {
    BAKE_TRI_OUTSIDE = 1u << 0,        /* a UV outside [0,1] (beyond the tolerance) */
    BAKE_TRI_OUTSIDE_FIXABLE = 1u << 1,/* ... and its island comes inside by a whole-tile shift */
    BAKE_TRI_OVERLAP = 1u << 2,        /* overlaps another triangle in UV */
    BAKE_TRI_FLIPPED = 1u << 3,
    BAKE_TRI_DEGENERATE_UV = 1u << 4,
    BAKE_TRI_DEGENERATE_3D = 1u << 5,
    BAKE_TRI_NONFINITE = 1u << 6,
    BAKE_TRI_BAD_INDEX = 1u << 7
};

/* An example of a finding. Fields that do not apply are -1 (ints) or NAN. */
typedef struct bake_example {
    int64_t triangle;      /* a triangle index */
    int64_t other;         /* the second triangle of a pair (overlap), or a vertex/edge end */
    int64_t island;        /* a UV island index */
    double value;          /* the quantity at fault: overlap area, UV area, shift, ... */
    double u, v;           /* a UV point (e.g. the offending coordinate) */
    int32_t shift_u, shift_v; /* whole-tile shift (uv.outside_fixable) */
} bake_example;

typedef struct bake_finding {
    bake_check check;
    bake_severity severity;   /* after overrides */
    uint64_t count;           /* how many triangles / pairs / edges / islands */
    char message[256];        /* one line for people */
    uint32_t example_count;
    bake_example *examples;
} bake_finding;

typedef struct bake_island {
    uint32_t triangle_count;
    float uv_min[2], uv_max[2];  /* bounding box of its UVs */
    double uv_area;              /* sum of |UV area| of its triangles */
    double world_area;
    int outside;                 /* some UV outside [0,1] */
    int fixable;                 /* outside, and shift_u/shift_v bring it all inside */
    int32_t shift_u, shift_v;    /* the whole-tile shift to apply (add to u, v) */
} bake_island;

typedef struct bake_summary {   /* min, max, percentiles, mean, coefficient of variation */
    double min, max, p05, p50, p95, mean, cv;
} bake_summary;

typedef struct bake_report {
    const char *source;       /* mesh->source at validation time (not owned) */
    uint32_t uv_set;
    uint32_t texture_size;
    uint32_t vertex_count, triangle_count;

    /* data */
    uint64_t bad_index_triangles, nonfinite_values, nonfinite_triangles;
    uint64_t no_uv_triangles;  /* triangles on a non-finite UV of the chosen set (uv.missing) */
    uint64_t degenerate_uv, degenerate_3d, flipped;
    /* outside [0,1] */
    uint64_t outside_triangles, outside_islands, fixable_islands;
    /* overlap (exact) */
    uint64_t overlap_pairs, overlap_triangles;
    double overlap_area;        /* sum over overlapping pairs of their intersection area */
    double overlap_percent;     /* 100 * overlap_area / uv_area */
    /* coverage and islands */
    double uv_area;             /* sum of |UV area| over all triangles */
    double coverage;            /* fraction of [0,1]^2 covered (clipped to the square, overlap counted once) */
    uint32_t island_count;
    double min_gutter_texels;   /* smallest gap between two islands; INFINITY with one island */
    int64_t gutter_islands[2];  /* the two islands that gap is between, or -1 */
    /* stretch: world area / UV area, over triangles with both non-zero */
    bake_summary stretch;
    bake_summary texel_density; /* texels per world unit: texture_size * sqrt(uv_area / world_area) */
    double world_area;
    /* topology of the position-welded mesh */
    uint32_t welded_vertices;
    uint64_t edges, boundary_edges, nonmanifold_edges;
    uint32_t nonmanifold_vertices, components;

    /* per triangle */
    uint8_t *triangle_flags;    /* BAKE_TRI_* (triangle_count) */
    float *triangle_stretch;    /* world area / UV area, 0 when undefined (triangle_count) */
    uint32_t *triangle_island;  /* triangle_count; UINT32_MAX for triangles without a valid UV */
    bake_island *islands;       /* island_count */

    uint32_t finding_count;
    bake_finding *findings;     /* in bake_check order; only checks with something to say */
    int failed;                 /* any error finding */
    double seconds[BAKE_CHECK_COUNT_]; /* time each check took (bench, -v); shared stages charged once */
} bake_report;

/* Runs every check. *out is NULL on failure (only for bad arguments or memory:
 * a bad mesh is reported, not refused). desc may be NULL for defaults. */
BAKE_API bake_result bake_validate(const bake_mesh *mesh, const bake_validate_desc *desc,
                          bake_report **out, bake_error *err);
BAKE_API void bake_report_free(bake_report *report);

/* The finding for check, or NULL when the report has none. */
BAKE_API const bake_finding *bake_report_finding(const bake_report *report, bake_check check);

/* The report as JSON (schema: docs/validate-report.md); a malloc'ed string
 * the caller frees with bake_free(). NULL when out of memory. */
BAKE_API char *bake_report_to_json(const bake_report *report);

/* Draws the overlay: the UV layout over a grid, triangles coloured by problem
 * and shaded by stretch, into a size x size RGBA8 image (rows top = v 0). */
BAKE_API bake_result bake_report_overlay(const bake_mesh *mesh, const bake_report *report, uint32_t size,
                                uint8_t *rgba);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_VALIDATE_H */
