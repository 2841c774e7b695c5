/* hairmap.c — placeholder until the hair-map stage lands. */
#include "bake/hairmap.h"

void bake_hair_defaults(const bake_mesh *mesh, bake_hair_desc *desc)
{
    (void)mesh;
    (void)desc;
}

bake_result bake_hair_generate(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map **out,
                               bake_error *err)
{
    (void)desc;
    *out = NULL;
    return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: hair map not built yet", mesh->source);
}

void bake_hair_map_free(bake_hair_map *map) { (void)map; }
