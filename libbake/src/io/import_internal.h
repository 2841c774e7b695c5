/* import_internal.h — the importers behind bake_import(), one per file kind. */
#ifndef BAKE_IMPORT_INTERNAL_H
#define BAKE_IMPORT_INTERNAL_H

#include "bake/import.h"
#include "core.h"
#include "paths.h"

/* glTF 2.0 .gltf/.glb (import_gltf.c, over the tinygltf bridge). */
bake_result bake_import_gltf(const char *path, const bake_import_desc *desc, bake_mesh **out,
                             bake_error *err);
/* OBJ, PLY, OFF, STL (import_poly.c, over the OpenMesh bridge). */
bake_result bake_import_poly(const char *path, const bake_import_desc *desc, bake_mesh **out,
                             bake_error *err);
/* Raw Draco .drc (import_draco.c, over the Draco bridge). */
bake_result bake_import_draco(const char *path, const bake_import_desc *desc, bake_mesh **out,
                              bake_error *err);

#endif
