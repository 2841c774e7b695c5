/* bake/import.h — read a mesh file into a bake_mesh.
 *
 * Formats, chosen by the file's extension (case-insensitive):
 *   .gltf .glb  glTF 2.0 (tinygltf), incl. KHR_draco_mesh_compression, sparse
 *               accessors, strips and fans; every primitive of the default
 *               scene (or of all meshes when there is none), node transforms applied;
 *               NORMAL and TANGENT are kept only when every primitive read
 *               has them; a leading TEXCOORD_n when any has it, NaN on the
 *               vertices of those without; an image that cannot be read keeps width 0
 *   .obj .ply .off .stl   through OpenMesh; per-corner texcoords kept (NaN on
 *               the corners of faces without), polygons triangulated; an OBJ
 *               material's map_Kd is the base colour
 *   .drc        a raw Draco mesh
 * Images (base colour) are decoded with OpenImageIO.
 *
 * Files read: the mesh file, and the files it refers to, only where they
 * resolve inside the mesh file's folder (or an allow_outside folder); only
 * regular files, never FIFOs, devices, folders or sockets. A reference the
 * rule refuses fails the import (BAKE_ERR_DATA) whether or not its target
 * exists; a missing image or .mtl inside the folder does not (the image keeps
 * width 0, the material its defaults).
 *
 * Every failure returns a result code and fills err with a message that names
 * the file and the element at fault. A successful import has at least one
 * triangle and every index in range; it may still hold NaN/Inf attribute
 * values or degenerate triangles: reporting those is validation's job.
 */
#ifndef BAKE_IMPORT_H
#define BAKE_IMPORT_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bake_import_desc {
    int skip_images;      /* 0: decode base colour images (default); 1: keep references only */
    /* Folders, besides the mesh file's own, that the files a mesh refers to
     * (glTF buffer and image URIs, OBJ mtllib and map_Kd) may lie in: for a
     * trusted pipeline. Without them a reference must resolve (".." and
     * symbolic links followed) inside the mesh file's folder, and absolute
     * paths and URI schemes other than glTF data: are refused. At most 16. */
    const char *const *allow_outside;
    uint32_t allow_outside_count;
} bake_import_desc;

/* Reads path into *out (set to NULL on failure). desc may be NULL for defaults. */
BAKE_API bake_result bake_import(const char *path, const bake_import_desc *desc, bake_mesh **out,
                        bake_error *err);

/* The file kinds bake_import() recognises. */
typedef enum bake_file_kind {
    BAKE_FILE_UNKNOWN = 0,
    BAKE_FILE_GLTF,   /* .gltf or .glb */
    BAKE_FILE_POLY,   /* .obj .ply .off .stl */
    BAKE_FILE_DRACO   /* .drc */
} bake_file_kind;

/* The kind of file path names, by its extension. */
BAKE_API bake_file_kind bake_file_kind_of(const char *path);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_IMPORT_H */
