/* tangents.c — placeholder until the tangent stage lands. */
#include "bake/tangents.h"

bake_result bake_mesh_generate_tangents(bake_mesh *mesh, uint32_t uv_set, bake_error *err)
{
    (void)uv_set;
    return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: tangents not built yet", mesh->source);
}

uint32_t bake_tangents_compare(const float *a, const float *b, uint32_t vertex_count, double *mean,
                               double *max)
{
    (void)a;
    (void)b;
    (void)vertex_count;
    *mean = *max = 0;
    return 0;
}
