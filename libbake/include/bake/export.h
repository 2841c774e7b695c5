/* bake/export.h — write a bake_mesh out as a file.
 *
 * The header compiles as C11 and as C++.
 */
#ifndef BAKE_EXPORT_H
#define BAKE_EXPORT_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes mesh as a binary glTF 2.0 file (.glb): one glTF mesh with one
 * primitive per bake_primitive (all triangles in one primitive when the mesh
 * has none), each with the vertices its triangles use (POSITION with min/max,
 * NORMAL, TANGENT, each UV set as TEXCOORD_n up to the first one the
 * primitive's vertices do not have at all (all NaN); uint32 indices), one material
 * per bake_material with its base colour factor, one node, one scene. Images
 * are not written. Positions are written as they are (world space).
 * Writes a temporary file beside path and renames it, so an interrupted write
 * never leaves a partial file. */
BAKE_API bake_result bake_export_glb(const bake_mesh *mesh, const char *path, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_EXPORT_H */
