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
 * From memory: bake_import_memory() reads a mesh held in bytes, named for its
 * format and for messages, and asks a resolver (bake_import_resolver) for the
 * files it refers to; without one it reads no file at all. bake_import() is
 * bake_import_memory() over the file's bytes with the rule above as its
 * resolver.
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

/* Reads path into *out (set to NULL on failure). desc may be NULL for defaults. The files
 * the mesh refers to are read under the rule above (the path import's resolver). */
BAKE_API bake_result bake_import(const char *path, const bake_import_desc *desc, bake_mesh **out,
                        bake_error *err);

/* One file a mesh refers to, as an importer asks a resolver for it. */
typedef struct bake_import_ref {
    const char *uri;      /* the reference as the file writes it: a glTF buffer or image uri
                           * (%XX escapes decoded), an OBJ mtllib or map_Kd ('\\' made '/') */
    const char *base;     /* the referring file's folder relative to the mesh's own: "" for the
                           * mesh itself, "mats/" for an .mtl the mesh names as "mats/a.mtl"
                           * (absolute when that .mtl's reference was); ends in '/' or is "" */
    const char *referrer; /* the name of the file that holds the reference, for messages */
    const char *what;     /* the referring element, for messages: "buffer uri", "image 0 uri",
                           * "mtllib", "map_Kd" */
    size_t max_size;      /* the most bytes the importer takes; a larger file is refused
                           * (BAKE_ERR_UNSUPPORTED) whether or not the resolver checks */
    int check_only;       /* 1: only say whether the reference may be read, read nothing
                           * (an image under skip_images); the file is left untouched */
} bake_import_ref;

/* What a resolver hands back for one reference. */
typedef struct bake_import_file {
    const void *data;     /* the file's bytes, valid until release is called for this file (or,
                           * without release, until bake_import_memory() returns) */
    size_t size;          /* bytes at data; 0 is refused as an empty file (BAKE_ERR_EMPTY) */
    const char *path;     /* optional: the name bake_mesh.files records for depfiles (copied
                           * before release); NULL records base + uri */
    void *handle;         /* the resolver's own, for release */
} bake_import_file;

/* The files a mesh refers to, served by the caller (cgltf's file callbacks do the same).
 *
 * read(user, ref, file, err): fill *file with the bytes ref names and return BAKE_OK, or
 * return a code with err set (bake_error: code and message; name ref->referrer and ref->uri;
 * without a message the importer writes one):
 *   BAKE_ERR_DATA  refused (the reference breaks the caller's rule): the import fails with
 *                  it, the asset is at fault; so does BAKE_ERR_NOMEM;
 *   BAKE_ERR_IO    missing or unreadable; it, and any other code, fails the import for a
 *                  glTF buffer, and for an image (kept with width 0) or an .mtl (materials
 *                  left at their defaults) counts as missing.
 * With ref->check_only, read only answers BAKE_OK or a refusal and fills nothing (an
 * answer of BAKE_ERR_IO counts as BAKE_OK: the file would not be read either way). read is
 * called from the importing thread only, one reference at a time, once for each place the
 * file refers (a uri written twice may be asked for twice); it must not call back into the
 * import.
 * release(user, file) (optional) is called once for every read that returned BAKE_OK and
 * filled data, when the importer is done with the bytes, always before
 * bake_import_memory() returns. */
typedef struct bake_import_resolver {
    bake_result (*read)(void *user, const bake_import_ref *ref, bake_import_file *file,
                        bake_error *err);
    void (*release)(void *user, bake_import_file *file);
    void *user;
} bake_import_resolver;

/* Reads a mesh held in memory into *out (set to NULL on failure).
 * data, size: the file's bytes, read only during the call (nothing keeps a pointer into
 * them afterwards); at most 4 GiB (glTF: 4 GiB - 16).
 * name: the file's name: its extension picks the format (as bake_import() does by the
 * path's), its last component names it in messages, and it becomes bake_mesh.source.
 * resolver: reads the files the mesh refers to; NULL reads none: every reference answers
 * as missing (BAKE_ERR_IO, so a glTF with an external buffer fails, an image keeps width
 * 0), and no reference is refused. desc: as for bake_import(), except that allow_outside
 * is the path import's rule and means nothing here. The same checks as bake_import(): the
 * same results for the same bytes and the same files. */
BAKE_API bake_result bake_import_memory(const void *data, size_t size, const char *name,
                                        const bake_import_desc *desc,
                                        const bake_import_resolver *resolver, bake_mesh **out,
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
