/* meshgen.h — small synthetic meshes for the validation tests. */
#ifndef FURBAKE_TEST_MESHGEN_H
#define FURBAKE_TEST_MESHGEN_H

#include "bake/bake.h"

#define MB_MAX_V 20000
#define MB_MAX_T 40000

/* A growing mesh: positions, one UV set, normals (+z unless set), triangles. */
typedef struct mb {
    uint32_t nv, nt;
    float pos[3 * MB_MAX_V];
    float uv[2 * MB_MAX_V];
    float nrm[3 * MB_MAX_V];
    uint32_t idx[3 * MB_MAX_T];
} mb;

mb *mb_new(void);
uint32_t mb_vertex(mb *m, float x, float y, float z, float u, float v);
void mb_tri(mb *m, uint32_t a, uint32_t b, uint32_t c);
/* nx * ny quads in the plane z = z0, x in [x0, x0 + w], y in [y0, y0 + h], UVs
 * [u0, u0 + uw] x [v0, v0 + vh]; each quad split along its (0,0)-(1,1)
 * diagonal, counter-clockwise seen from +z. Returns the first vertex. */
uint32_t mb_grid(mb *m, int nx, int ny, float x0, float y0, float z0, float w, float h, float u0,
                 float v0, float uw, float vh);
/* An axis-aligned cube (centre, half size), 4 vertices per face (split, as
 * importers write them), outward counter-clockwise faces, each face's UVs in
 * cell (f % 3, f / 3) of a 3 x 2 atlas inset by margin. skip_face: -1 or a face
 * (0..5) to leave out. jitter: added to each vertex's x, times the face index. */
void mb_cube(mb *m, float cx, float cy, float cz, float half, int skip_face, float margin,
             float jitter);
/* The bake_mesh (uv_sets 0 or 1); the caller frees it. */
bake_mesh *mb_mesh(const mb *m, uint32_t uv_sets);

/* Validation with a zeroed desc but these fields; fails the test on error. */
bake_report *validate_or_die(const bake_mesh *mesh, const bake_validate_desc *desc);
/* Severity of check's finding, or -1 when absent. */
int finding_severity(const bake_report *r, bake_check check);
/* Count of warnings + errors. */
uint32_t problem_count(const bake_report *r);

#endif
