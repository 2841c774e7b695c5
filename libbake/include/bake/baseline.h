/* bake/baseline.h — OpenMesh's half-edge structure as a reference for our own
 * adjacency (tests compare counts; the benchmark prints its time as a baseline). */
#ifndef BAKE_BASELINE_H
#define BAKE_BASELINE_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bake_openmesh_counts {
    uint64_t vertices;       /* OpenMesh vertices (one per welded id) */
    uint64_t faces;          /* faces OpenMesh accepted */
    uint64_t failed_faces;   /* faces add_face refused: complex edge/vertex or a repeated vertex */
    uint64_t edges;          /* OpenMesh edges */
    uint64_t boundary_edges; /* edges with a boundary half-edge */
} bake_openmesh_counts;

/* Builds an OpenMesh TriMesh from triangles over welded vertex ids (weld[v] for
 * each index, ids < welded_count) and counts its parts. */
bake_result bake_openmesh_adjacency(const uint32_t *indices, uint32_t triangle_count,
                                    const uint32_t *weld, uint32_t welded_count,
                                    bake_openmesh_counts *out, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif
