/* bake/tangents.h — MikkTSpace-compatible tangent frames.
 *
 * No packaged MikkTSpace library exists in Debian 12, so this is our own
 * implementation of Morten Mikkelsen's algorithm ("Simulation of Wrinkled
 * Surfaces Revisited", 2008; the reference mikktspace.c as used by Blender and
 * the glTF exporters): per-corner tangents from the UV gradients, grouped by
 * smoothing group and by handedness, accumulated angle-weighted, orthogonalised
 * against the normal. Results agree with exporters' MikkTSpace tangents to
 * within float noise for ordinary meshes (measured in tests/bake).
 */
#ifndef BAKE_TANGENTS_H
#define BAKE_TANGENTS_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Computes tangents for mesh (normals required; generates flat normals first when
 * the mesh has none) from UV set uv_set into mesh->tangents (xyz unit, w = +-1).
 * Where corners of one vertex need different tangents (a mirror seam), the vertex
 * is split: vertex_count may grow, indices are rewritten, attributes copied. */
bake_result bake_mesh_generate_tangents(bake_mesh *mesh, uint32_t uv_set, bake_error *err);

/* Angle in radians between two tangent sets' xyz, per vertex; fills mean and max.
 * Vertices whose tangent is zero in either set are skipped. Returns the number compared. */
uint32_t bake_tangents_compare(const float *a, const float *b, uint32_t vertex_count, double *mean,
                               double *max);

#ifdef __cplusplus
}
#endif
#endif
