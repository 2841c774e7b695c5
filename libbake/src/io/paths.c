/* paths.c — what the importers and the reference rule ask of a path: its last component and
 * the kind of mesh file its extension names (below the importers: they call these, and
 * import.c's dispatch calls the importers). */
#include "paths.h"

#include <ctype.h>
#include <string.h>

const char *bake__path_basename(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static int ext_is(const char *ext, const char *want)
{
    for (; *ext && *want; ext++, want++)
        if (tolower((unsigned char)*ext) != *want)
            return 0;
    return *ext == 0 && *want == 0;
}

bake_file_kind bake_file_kind_of(const char *path)
{
    const char *base = bake__path_basename(path);
    const char *dot = strrchr(base, '.');
    if (!dot)
        return BAKE_FILE_UNKNOWN;
    dot++;
    if (ext_is(dot, "gltf") || ext_is(dot, "glb"))
        return BAKE_FILE_GLTF;
    if (ext_is(dot, "obj") || ext_is(dot, "ply") || ext_is(dot, "off") || ext_is(dot, "stl"))
        return BAKE_FILE_POLY;
    if (ext_is(dot, "drc"))
        return BAKE_FILE_DRACO;
    return BAKE_FILE_UNKNOWN;
}
