/* block_arrays.c — strides and views: what every building block (bake/blocks.h) does
 * with the caller's arrays before its algorithm runs. */
#include "blocks_internal.h"

#include <string.h>

const char *bake__arrays_name(const bake_arrays *a)
{
    return a && a->name ? a->name : "mesh";
}

bake_result bake__arrays_packed(const bake_arrays *a, const char *what, const float *data, size_t stride,
                               uint32_t width, const float **out, float **scratch, bake_error *err)
{
    *out = NULL;
    *scratch = NULL;
    const size_t packed = (size_t)width * sizeof(float);
    if (stride == 0)
        stride = packed;
    if (stride % sizeof(float) != 0 || stride < packed)
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: %s stride %zu bytes: must be a multiple of 4 and at least %zu (0: packed)",
                              bake__arrays_name(a), what, stride, packed);
    if (!data || stride == packed) {
        *out = data;
        return BAKE_OK;
    }
    const uint32_t n = a->vertex_count;
    float *copy = bake__malloc(bake__mul_size(n ? n : 1, packed));
    if (!copy)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory for a packed copy of the %s (%u vertices)",
                              bake__arrays_name(a), what, n);
    const size_t step = stride / sizeof(float);
    for (size_t v = 0; v < n; v++)
        memcpy(&copy[v * width], &data[v * step], packed);
    *out = copy;
    *scratch = copy;
    return BAKE_OK;
}

bake_arrays bake__arrays_of(const bake_mesh *m, uint32_t uv_set)
{
    bake_arrays a;
    memset(&a, 0, sizeof a);
    a.name = m->source;
    a.vertex_count = m->vertex_count;
    a.positions = m->positions;
    a.normals = m->normals;
    a.tangents = m->tangents;
    a.uvs = uv_set < m->uv_set_count && uv_set < BAKE_MAX_UV_SETS ? m->uv[uv_set] : NULL;
    a.triangle_count = m->triangle_count;
    a.indices = m->indices;
    return a;
}
