/* normals.c — smooth vertex normals for meshes whose file has none.
 * Face normals weighted by face area (the unnormalised cross product), summed
 * over the welded position so UV seams do not crease, normalised. */
#include "bake_internal.h"

#include <math.h>
#include <string.h>

bake_result bake__mesh_generate_normals(bake_mesh *m, const bake__weld *given, bake_error *err)
{
    bake__weld own = {0};
    if (!given) {
        bake_result r = bake__weld_positions(m->positions, m->vertex_count, 0.0, &own);
        if (r != BAKE_OK)
            return bake__error_set(err, r, "%s: normals: cannot weld positions", m->source);
    } else if (given->vertex_count != m->vertex_count) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: normals: the weld has %u vertices, the mesh %u",
                              m->source, given->vertex_count, m->vertex_count);
    }
    const bake__weld weld = given ? *given : own;
    double *acc = bake__alloc_large(weld.welded_count, 3 * sizeof(double));
    float *normals = bake__alloc_large(m->vertex_count, 3 * sizeof(float));
    if (acc)
        memset(acc, 0, (size_t)weld.welded_count * 3 * sizeof(double));
    if (!acc || !normals) {
        bake_free(acc);
        bake_free(normals);
        bake__weld_free(&own);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: normals: out of memory", m->source);
    }
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *ix = &m->indices[3 * (size_t)t];
        const float *a = &m->positions[3 * (size_t)ix[0]], *b = &m->positions[3 * (size_t)ix[1]],
                    *c = &m->positions[3 * (size_t)ix[2]];
        double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
        double e2[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        if (!isfinite(n[0] + n[1] + n[2]))
            continue;
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++)
                acc[3 * (size_t)weld.remap[ix[k]] + j] += n[j];
    }
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const double *n = &acc[3 * (size_t)weld.remap[v]];
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int j = 0; j < 3; j++)
            normals[3 * (size_t)v + j] = len > 0 ? (float)(n[j] / len) : (j == 2 ? 1.0f : 0.0f);
    }
    bake_free(acc);
    bake__weld_free(&own);
    bake_free(m->normals);
    m->normals = normals;
    return BAKE_OK;
}
