/* import_poly.c — placeholder until the poly importer lands. */
#include "import_internal.h"

bake_result bake_import_poly(const char *path, const bake_import_desc *desc, bake_mesh **out,
                          bake_error *err)
{
    (void)desc;
    *out = NULL;
    return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: importer not built yet", path);
}
