/* import_internal.h — the importers behind bake_import() and
 * bake_import_memory(), one per file kind. Each reads size bytes at data (not
 * kept), named source (the path, or bake_import_memory's name: its last
 * component names the file in messages, the whole becomes bake_mesh.source),
 * and asks res (NULL: none) for the files they refer to (resolve.h). */
#ifndef BAKE_IMPORT_INTERNAL_H
#define BAKE_IMPORT_INTERNAL_H

#include "bake/import.h"
#include "core.h"
#include "paths.h"

/* The largest .gltf/.glb furbake reads: GLB's length field and tinygltf's
 * sizes are 32 bits. */
#define GLTF_MAX_FILE_SIZE 0xFFFFFFF0u

/* glTF 2.0 .gltf/.glb (import_gltf.c, over the tinygltf bridge). */
bake_result bake__import_gltf(const char *source, const uint8_t *data, size_t size,
                             const bake_import_desc *desc, const bake_import_resolver *res,
                             bake_mesh **out, bake_error *err);
/* OBJ, PLY, OFF, STL (import_poly.c, over the OpenMesh bridge). data is the
 * caller's own copy, with a zero byte past size: its checks edit it in place. */
bake_result bake__import_poly(const char *source, uint8_t *data, size_t size,
                             const bake_import_desc *desc, const bake_import_resolver *res,
                             bake_mesh **out, bake_error *err);
/* Raw Draco .drc (import_draco.c, over the Draco bridge). */
bake_result bake__import_draco(const char *source, const uint8_t *data, size_t size,
                              const bake_import_desc *desc, const bake_import_resolver *res,
                              bake_mesh **out, bake_error *err);

#endif
