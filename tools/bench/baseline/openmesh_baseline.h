/* openmesh_baseline.h — OpenMesh's half-edge structure as a reference for our own
 * adjacency (tests/bake/test_adjacency compares counts; bench_bake prints its time as
 * a baseline). Benchmark and test code only: the library furbake_openmesh_baseline
 * (tools/bench/CMakeLists.txt), not part of libbake or its headers. */
#ifndef FURBAKE_OPENMESH_BASELINE_H
#define FURBAKE_OPENMESH_BASELINE_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bench_openmesh_counts {
    uint64_t vertices;       /* OpenMesh vertices (one per welded id) */
    uint64_t faces;          /* faces OpenMesh accepted */
    uint64_t failed_faces;   /* faces add_face refused: complex edge/vertex or a repeated vertex */
    uint64_t edges;          /* OpenMesh edges */
    uint64_t boundary_edges; /* edges with a boundary half-edge */
} bench_openmesh_counts;

/* Builds an OpenMesh TriMesh from triangles over welded vertex ids (weld[v] for
 * each index, ids < welded_count) and counts its parts. */
bake_result bench_openmesh_adjacency(const uint32_t *indices, uint32_t triangle_count,
                                     const uint32_t *weld, uint32_t welded_count,
                                     bench_openmesh_counts *out, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif
