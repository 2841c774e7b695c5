/* block_validate.c — the validation block of bake/blocks.h: the caller's arrays as the
 * mesh view bake__validate_on (validate/validate.c) reads. The bake's validate stage
 * runs through bake__arrays_validate_on, which keeps the UV set's number and hands the
 * weld and edges over to the later stages. */
#include "blocks_internal.h"
#include "validate_stage.h"

#include <string.h>

bake_result bake__arrays_validate_on(const bake_arrays *a, uint32_t uv_set, uint32_t uv_set_count,
                                    const bake_validate_desc *desc, bake__topology *topo, bake_report **out,
                                    bake_error *err)
{
    if (out)
        *out = NULL;
    if (!a || !out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_validate: arrays or out is NULL");
    float *scratch[4] = {NULL, NULL, NULL, NULL};
    const float *p, *n, *t, *uv;
    bake_result r = bake__arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &scratch[0], err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "normals", a->normals, a->normal_stride, 3, &n, &scratch[1], err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "tangents", a->tangents, a->tangent_stride, 4, &t, &scratch[2], err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "UVs", a->uvs, a->uv_stride, 2, &uv, &scratch[3], err);
    if (r == BAKE_OK) {
        bake_mesh view;
        memset(&view, 0, sizeof view);
        view.source = bake__view_ptr(a->name);
        view.vertex_count = a->vertex_count;
        view.positions = bake__view_ptr(p);
        view.normals = bake__view_ptr(n);
        view.tangents = bake__view_ptr(t);
        view.uv_set_count = uv_set_count;
        if (uv_set < BAKE_MAX_UV_SETS)
            view.uv[uv_set] = bake__view_ptr(uv);
        view.triangle_count = a->triangle_count;
        view.indices = bake__view_ptr(a->indices);
        bake_validate_desc d;
        memset(&d, 0, sizeof d);
        if (desc)
            d = *desc;
        d.uv_set = uv_set;
        r = bake__validate_on(&view, &d, topo, out, err);
    }
    for (int k = 0; k < 4; k++)
        bake_free(scratch[k]);
    return r;
}

bake_result bake_arrays_validate(const bake_arrays *a, const bake_validate_desc *desc, bake_report **out,
                                 bake_error *err)
{
    return bake__arrays_validate_on(a, 0, a && a->uvs ? 1 : 0, desc, NULL, out, err);
}
