/* mesh_build.h — shared by the OBJ/PLY/OFF/STL and Draco importers:
 * building a bake_mesh from polygons whose corners carry
 * their own attributes (triangulation, vertex splitting, primitive grouping). */
#ifndef BAKE_MESH_BUILD_H
#define BAKE_MESH_BUILD_H

#include "core.h"

typedef struct bake__corner_input {
    const char *name;               /* file name for messages */
    const char *source;             /* path, copied into bake_mesh.source */
    int one_based;                  /* report vertex indices + 1 (OBJ numbering) */
    uint64_t position_count;
    const float *positions;         /* 3 * position_count */
    uint64_t face_count;
    const uint64_t *face_first;     /* face_count + 1; faces with < 3 corners make no triangles */
    const int64_t *corner_position; /* per corner: index into positions (checked here) */
    const float *corner_normals;    /* 3 per corner, or NULL */
    uint32_t uv_sets;               /* 0..BAKE_MAX_UV_SETS */
    const float *corner_uvs[BAKE_MAX_UV_SETS]; /* 2 per corner, already in bake_mesh's convention */
    const uint32_t *face_group;     /* per face, < group_count; NULL: all in group 0 */
    uint32_t group_count;           /* >= 1: one bake_primitive each, in this order */
    uint64_t source_vertex_count;
} bake__corner_input;

/* Builds *out: polygons triangulated (see mesh_build.c), triangles ordered by
 * group, one vertex per unique (position index, normal, UVs) corner (bitwise
 * comparison, so NaN and -0 are values like any other). primitives[g] covers
 * group g; material_count materials and image_count images are allocated with
 * defaults for the caller to fill. */
bake_result bake__build_from_corners(const bake__corner_input *in, uint32_t material_count,
                                    uint32_t image_count, bake_mesh **out, bake_error *err);

/* Triangulates one polygon of n >= 3 points (3 floats each, pts[i*3]) into
 * n - 2 triangles of local corner numbers, written to tris (3 * (n - 2)).
 * Keeps the polygon's winding. work holds n * 4 doubles + n * 2 uint32
 * (bake__triangulate_work_size). Exposed for the tests' sake via import only. */
size_t bake__triangulate_work_size(size_t n);
void bake__triangulate_polygon(const float *const *pts, uint32_t n, uint32_t *tris, void *work);

#endif
