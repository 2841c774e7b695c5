/* import.c — bake_import() and bake_import_memory(): the file's bytes (read
 * here for the path import, with the rule of asset_ref.h as the resolver), the
 * importer picked by the name's extension, and the importers' contract checked
 * once for all of them. */
#include "import_internal.h"
#include "paths.h"
#include "resolve.h"

#include <stdint.h>
#include <string.h>
#include <sys/stat.h>

/* The largest mesh file read: glTF's sizes are 32 bits (GLB's length field,
 * tinygltf), the other readers' are not. */
#define IMPORT_MAX_FILE_SIZE ((size_t)1 << 32)

/* own: data itself when the caller's copy may be edited (the path import's),
 * else NULL, and the OBJ/PLY/OFF/STL importer gets a copy. */
static bake_result dispatch(const char *source, const uint8_t *data, uint8_t *own, size_t size,
                            const bake_import_desc *desc, const bake_import_resolver *res,
                            bake_mesh **out, bake_error *err)
{
    bake_result r;
    switch (bake_file_kind_of(source)) {
    case BAKE_FILE_GLTF: r = bake__import_gltf(source, data, size, desc, res, out, err); break;
    case BAKE_FILE_POLY:
        if (!own) {
            uint8_t *copy = size < SIZE_MAX ? bake__malloc(size + 1) : NULL;
            if (!copy)
                return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory",
                                      bake__path_basename(source));
            memcpy(copy, data, size);
            copy[size] = 0;
            r = bake__import_poly(source, copy, size, desc, res, out, err);
            bake_free(copy);
        } else {
            r = bake__import_poly(source, own, size, desc, res, out, err);
        }
        break;
    case BAKE_FILE_DRACO: r = bake__import_draco(source, data, size, desc, res, out, err); break;
    default:
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                              "%s: unknown mesh format (expected .gltf .glb .obj .ply .off .stl .drc)",
                              source);
    }
    if (r != BAKE_OK) {
        bake_mesh_free(*out);
        *out = NULL;
        return r;
    }
    /* The importers' contract, checked once for all of them. */
    bake_mesh *m = *out;
    if (m->triangle_count == 0) {
        bake_mesh_free(m);
        *out = NULL;
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: no triangles", source);
    }
    for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
        if (m->indices[i] >= m->vertex_count) {
            uint32_t idx = m->indices[i], n = m->vertex_count;
            bake_mesh_free(m);
            *out = NULL;
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: triangle %llu: vertex index %u out of range (%u vertices)",
                                  source, (unsigned long long)(i / 3), idx, n);
        }
    return BAKE_OK;
}

bake_result bake_import_memory(const void *data, size_t size, const char *name,
                               const bake_import_desc *desc, const bake_import_resolver *resolver,
                               bake_mesh **out, bake_error *err)
{
    static const bake_import_desc defaults = {0};
    if (!out || !name || (!data && size))
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "bake_import_memory: name and out are required, and data when size > 0");
    *out = NULL;
    if (size == 0)
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: empty file", bake__path_basename(name));
    if (size > IMPORT_MAX_FILE_SIZE)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: the file: larger than furbake reads",
                              bake__path_basename(name));
    return dispatch(name, data, NULL, size, desc ? desc : &defaults, resolver, out, err);
}

bake_result bake_import(const char *path, const bake_import_desc *desc, bake_mesh **out,
                        bake_error *err)
{
    static const bake_import_desc defaults = {0};
    if (!out || !path)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_import: path and out are required");
    *out = NULL;
    if (!desc)
        desc = &defaults;
    struct stat st;
    if (stat(path, &st) != 0)
        return bake__error_set(err, BAKE_ERR_IO, "%s: cannot open: no such file", path);
    if (!S_ISREG(st.st_mode))
        return bake__error_set(err, BAKE_ERR_IO, "%s: not a regular file", path);
    bake_file_kind kind = bake_file_kind_of(path);
    if (kind == BAKE_FILE_UNKNOWN)
        return dispatch(path, NULL, NULL, 0, desc, NULL, out, err);

    /* Messages name the glTF file by its last component, the others by the path. */
    const char *name = kind == BAKE_FILE_GLTF ? bake__path_basename(path) : path;
    uint8_t *bytes;
    size_t size;
    bake_result r = bake__read_regular_file(
        path, name, kind == BAKE_FILE_GLTF ? GLTF_MAX_FILE_SIZE : IMPORT_MAX_FILE_SIZE, &bytes,
        &size, err);
    if (r != BAKE_OK)
        return r;
    bake__file_resolver files;
    r = bake__file_resolver_init(&files, path, desc, err);
    if (r == BAKE_OK)
        r = dispatch(path, bytes, bytes, size, desc, &files.resolver, out, err);
    bake__file_resolver_free(&files);
    bake_free(bytes);
    return r;
}
