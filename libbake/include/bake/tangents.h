/* bake/tangents.h — MikkTSpace-compatible tangent frames.
 *
 * No packaged MikkTSpace library exists in Debian 12, so this is our own
 * implementation of Morten Mikkelsen's algorithm ("Simulation of Wrinkled
 * Surfaces Revisited", 2008; the reference mikktspace.c as used by Blender and
 * the glTF exporters): per-corner tangents from the UV gradients, grouped by
 * shared edges and by handedness, accumulated angle-weighted, orthogonalised
 * against the normal. Where a file carries its exporter's MikkTSpace tangents,
 * ours agree with them within a degree on average (bake_tangents_compare measures
 * it; furbake bake --regen-tangents reports it).
 *
 * Convention: glTF's. UVs are v-down (bake_mesh), and like the Blender glTF
 * exporter we run MikkTSpace on (u, 1 - v), so the bitangent
 * w * cross(normal, tangent.xyz) points up the image (towards -v), as glTF
 * normal textures expect (+Y up). tangent.xyz points along +u.
 */
#ifndef BAKE_TANGENTS_H
#define BAKE_TANGENTS_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Computes tangents for mesh from UV set uv_set into mesh->tangents (replacing
 * any; xyz unit, w = +-1; a vertex no triangle uses gets 0,0,0,1). Normals are
 * required: when the mesh has none, smooth ones are generated first (face
 * normals, area-weighted, summed over the vertices sharing a position) and kept
 * in mesh->normals. Where corners of one vertex need different tangents (a
 * mirror seam), the vertex is split: vertex_count may grow, indices are
 * rewritten, attributes copied. On failure the mesh is unchanged (except for
 * generated normals). */
BAKE_API bake_result bake_mesh_generate_tangents(bake_mesh *mesh, uint32_t uv_set, bake_error *err);

/* Angle in radians between two tangent sets' xyz, per vertex; fills mean and max.
 * Vertices whose tangent is zero in either set are skipped. Returns the number compared. */
BAKE_API uint32_t bake_tangents_compare(const float *a, const float *b, uint32_t vertex_count, double *mean,
                               double *max);

#ifdef __cplusplus
}
#endif
#endif
