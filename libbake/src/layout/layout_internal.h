/* layout_internal.h — what the layout's steps share (layout.c runs them in order):
 *
 *   charts.c   cuts the mesh's UV islands into charts that do not overlap
 *              themselves and grows charts from the surface for the rest;
 *   merge.c    merges neighbouring charts whose union still flattens (fewer
 *              seams) and smooths their borders;
 *   flatten.c  plane projection, the per-chart density normalisation and the
 *              rotation to the minimum-area bounding box;
 *   pack.c     the raster (skyline) packer and the search for the global scale.
 *
 * Between the steps a chart is a list of triangles with local 2D corner
 * coordinates (lay_ctx.loc, in world units once flatten.c has normalised them,
 * so every chart has the same texel density at the same scale).
 */
#ifndef BAKE_LAYOUT_INTERNAL_H
#define BAKE_LAYOUT_INTERNAL_H

#include "geom.h"
#include "layout.h"

#define LAY_NONE UINT32_MAX

/* Surface charts: a face joins while its normal stays within this cone of the
 * chart's mean normal; the flattened density then varies by sqrt(cos) of the
 * angle (at 40 deg: 12% at the rim; Duck, bunny and the truck come out at a
 * per-triangle spread (CV) of about 3%). */
#define LAY_CONE_DEG 40.0
/* A surface chart filling less than this of its tightest box (a ring or a C of
 * faces within the cone round the top of a torus, whose hole packs as if full)
 * is grown again within half its reach from the seed, at most LAY_RING_RETRIES
 * times. */
#define LAY_COMPACT_MIN 0.5
#define LAY_RING_RETRIES 4

/* Merging (merge.c): a union must still fill LAY_MERGE_FILL of its tightest box
 * (or what the host filled alone); a host grows by guests of more than
 * LAY_MERGE_TINY triangles only up to LAY_MERGE_SHARE of the surface; guests of
 * at most LAY_MERGE_SMALL triangles (a scan's noisy faces that no cone took) may
 * lean up to LAY_MERGE_SMALL_CONE_DEG from the host's plane (their few faces move
 * the density spread little: the scan-like bench mesh goes from 2.2 to 2.6% CV
 * for 714 -> 54 charts). Then LAY_EAR_PASSES sweeps hand each ear (a face with
 * two edges on another chart's border) to that chart when it passes the same
 * tests: ragged borders pack as their box. */
#define LAY_MERGE_FILL 0.6
#define LAY_MERGE_TINY 16u
#define LAY_MERGE_SHARE (1.0 / 150)
#define LAY_MERGE_SMALL 8u
#define LAY_MERGE_SMALL_CONE_DEG 50.0
#define LAY_EAR_PASSES 2

/* A mesh UV chart is kept when its per-triangle density (sqrt(uv area / world
 * area)) stays within this fraction of its mean; else it is re-flattened from
 * the surface. */
#define LAY_UV_MAX_DEV 0.10
/* A mesh UV triangle is not used when it squashes a circle on the surface
 * into an ellipse more elongated than this (area stretch alone is what
 * density measures; hair also needs the shape). */
#define LAY_UV_MAX_ANISO 1.5
#define LAY_UV_MAX_CV 0.025

typedef struct lay_chart {
    uint32_t first, count; /* its triangles: lay_ctx.order[first .. first + count) */
    uint32_t from_uv;      /* 1: cut from the mesh UVs, 0: grown from the surface */
    double world_area;     /* sum of its triangles' world areas */
    double uv_area;        /* sum of |local area| (world units^2 after normalising) */
    double w, h;           /* its local bounding box after rotation: [0,w] x [0,h] */
    double n[3];           /* a surface chart's plane (unit normal; lay_plane_basis gives the
                              axes its corners were projected on) */
} lay_chart;

typedef struct lay_ctx {
    const bake_mesh *mesh;
    const bake__weld *weld;
    const bake__edges *edges;
    const float *uv;           /* the mesh UV set, or NULL */
    const uint8_t *skip;       /* may be NULL */
    uint32_t T;
    uint32_t texture_size;
    double gutter;             /* texels */

    double *world_area;        /* T */
    uint8_t *degenerate;       /* T: zero world area (or skipped) */
    uint8_t *uv_ok;            /* T: usable mesh UVs */
    double *loc;               /* 6 T: local corner coordinates */
    uint32_t *tri_chart;       /* T: chart, LAY_NONE unassigned / skipped */

    lay_chart *charts;
    uint32_t chart_count, chart_cap;
    uint32_t charts_from_uv_count; /* charts [0, this) are cut from the mesh UVs */
    uint32_t *order;           /* T: triangles grouped by chart (filled by lay_order) */
    uint32_t laid_count;       /* triangles in charts */
    double *seg;               /* the charts' outlines: 4 doubles (x0 y0 x1 y1) per edge of a
                                  triangle whose neighbour across is not in the chart at the
                                  same local coordinates (lay_outline) */
    uint32_t *seg_first;       /* chart_count + 1: chart i's are seg[4 * seg_first[i] ..) */
    double total_world;
} lay_ctx;

static inline int lay_skipped(const lay_ctx *c, uint32_t t) { return c->skip && c->skip[t]; }

/* overlap_grid.c: the overlap test of a chart's triangles in local coordinates */
typedef struct lay_grid_node {
    uint32_t tri;
    int32_t next;
    uint32_t cell;
} lay_grid_node;

typedef struct lay_grid {
    const double *loc;         /* the corner coordinates (lay_ctx.loc) */
    double x0, y0, inv;
    uint32_t gx, gy;
    int32_t *head;
    size_t head_cap;
    lay_grid_node *node;
    size_t ncount, ncap;
    uint32_t *used;
    size_t ucount, ucap;
    uint32_t *big;
    size_t bcount, bcap;
    int nomem;                 /* an insert ran out of memory */
} lay_grid;

typedef struct lay_grid_mark {
    size_t nodes, used, big;
} lay_grid_mark;

/* Grows *p (of *cap elements of elem bytes) to at least need; 0 when out of memory. */
int lay_grow_buf(void **p, size_t *cap, size_t need, size_t elem);
/* The larger side of a triangle's box (6 doubles). */
double lay_tri_side(const double *p);
/* Sets the (empty) grid over box [x0,x1] x [y0,y1] for about n triangles of mean
 * box side tri; 0 when out of memory. */
int lay_grid_setup(lay_grid *g, double x0, double y0, double x1, double y1, uint32_t n, double tri);
void lay_grid_insert(lay_grid *g, uint32_t t);
/* 1 when the interior of triangle t meets that of a triangle in the grid (touching is not). */
int lay_grid_hit(const lay_grid *g, uint32_t t);
/* Inserts after a mark can be undone (lay_grid_rollback) in one go. */
lay_grid_mark lay_grid_mark_now(const lay_grid *g);
void lay_grid_rollback(lay_grid *g, lay_grid_mark m);
void lay_grid_clear(lay_grid *g);
void lay_grid_free(lay_grid *g);

/* charts.c */
bake_result lay_charts(lay_ctx *c);
/* The other half-edge of h's edge when it has exactly two faces, else LAY_NONE. */
uint32_t lay_mate(const lay_ctx *c, uint32_t h);
/* Triangle t's normal scaled by its area (half the cross product of its edges). */
void lay_tri_normal(const lay_ctx *c, uint32_t t, double n[3]);
/* Triangle t's corners onto the plane axes e1, e2, into c->loc. */
void lay_project(lay_ctx *c, uint32_t t, const double e1[3], const double e2[3]);

/* merge.c: a chart joins a neighbouring surface chart when the union still
 * flattens within the surface charts' bound (see merge.c); empties are dropped
 * and the charts renumbered (mesh UV charts first, as before). */
bake_result lay_merge(lay_ctx *c);
/* Groups triangles by chart into c->order (counting sort, in triangle order
 * within a chart) and sets each chart's first/count. */
bake_result lay_order(lay_ctx *c);

/* flatten.c */
/* An orthonormal basis (e1, e2) of the plane with unit normal n (deterministic). */
void lay_plane_basis(const double n[3], double e1[3], double e2[3]);
/* Scales every chart to world units (sqrt(world area / local area)), mirrors
 * charts wound clockwise, rotates each to its minimum-area bounding box with
 * the origin at its lower-left corner, and fills w, h, uv_area. */
bake_result lay_normalise(lay_ctx *c);
/* Lists each chart's outline edges (c->seg): where a chart's extent in any
 * direction is decided (the extremes of a union of triangles lie on its
 * border), so the packer's raster reads them instead of every triangle. */
bake_result lay_outline(lay_ctx *c);

/* pack.c: finds the largest scale (UV units per world unit) at which every
 * chart fits in [0,1]^2 with the gutter, places them and writes corner_uv. */
bake_result lay_pack(lay_ctx *c, float *corner_uv, double *scale);

#endif
