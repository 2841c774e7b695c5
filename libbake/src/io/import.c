/* import.c — bake_import(): picks the importer by the file's extension. */
#include "import_internal.h"
#include "paths.h"

#include <string.h>
#include <sys/stat.h>

bake_result bake_import(const char *path, const bake_import_desc *desc, bake_mesh **out,
                        bake_error *err)
{
    static const bake_import_desc defaults = {0};
    if (!out || !path)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "bake_import: path and out are required");
    *out = NULL;
    if (!desc)
        desc = &defaults;
    struct stat st;
    if (stat(path, &st) != 0)
        return bake_error_set(err, BAKE_ERR_IO, "%s: cannot open: no such file", path);
    if (!S_ISREG(st.st_mode))
        return bake_error_set(err, BAKE_ERR_IO, "%s: not a regular file", path);

    bake_result r;
    switch (bake_file_kind_of(path)) {
    case BAKE_FILE_GLTF: r = bake_import_gltf(path, desc, out, err); break;
    case BAKE_FILE_POLY: r = bake_import_poly(path, desc, out, err); break;
    case BAKE_FILE_DRACO: r = bake_import_draco(path, desc, out, err); break;
    default:
        return bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                              "%s: unknown mesh format (expected .gltf .glb .obj .ply .off .stl .drc)",
                              path);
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
        return bake_error_set(err, BAKE_ERR_EMPTY, "%s: no triangles", path);
    }
    for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
        if (m->indices[i] >= m->vertex_count) {
            uint32_t idx = m->indices[i], n = m->vertex_count;
            bake_mesh_free(m);
            *out = NULL;
            return bake_error_set(err, BAKE_ERR_DATA,
                                  "%s: triangle %llu: vertex index %u out of range (%u vertices)",
                                  path, (unsigned long long)(i / 3), idx, n);
        }
    return BAKE_OK;
}
