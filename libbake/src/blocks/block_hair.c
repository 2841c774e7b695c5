/* block_hair.c — the hair-height map block of bake/blocks.h: the caller's arrays as a
 * mesh view (UV set 0 the fur layout, set 1 the maps' UVs), then bake_hair_plan_make /
 * bake_hair_generate (bake/hairmap.c), whose texture is copied into the caller's buffer.
 * The bake's hair stage runs through it. */
#include "blocks_internal.h"

#include <string.h>

#define MAX_SIZE 16384u /* FORMAT.md: textures are 1..16384 wide */

size_t bake_arrays_hair_map_bound(uint32_t size)
{
    if (size == 0 || size > MAX_SIZE || (size & (size - 1)))
        return 0;
    size_t bytes = 0;
    for (uint32_t s = size;; s /= 2) {
        bytes += 2 * (size_t)s * s;
        if (s == 1)
            return bytes;
    }
}

/* The view and its desc; scratch[3] gets the packed copies (freed by the caller). */
static bake_result hair_view(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                             const bake_hair_desc *desc, bake_mesh *view, bake_hair_desc *d, float *scratch[3],
                             bake_error *err)
{
    scratch[0] = scratch[1] = scratch[2] = NULL;
    const char *src = bake_arrays_name(a);
    if (!a || !desc || (a->vertex_count && !a->positions) || (a->triangle_count && !a->indices) || !a->uvs)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: positions, indices, UVs (the fur layout) and "
                              "a desc are required", src);
    if (a->triangle_count > UINT32_MAX / 3)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: %u triangles: too many", src,
                              a->triangle_count);
    const float *p, *uv, *muv;
    bake_result r = bake_arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &scratch[0], err);
    if (r == BAKE_OK)
        r = bake_arrays_packed(a, "UVs", a->uvs, a->uv_stride, 2, &uv, &scratch[1], err);
    if (r == BAKE_OK)
        r = bake_arrays_packed(a, "map UVs", map_uvs, map_uv_stride, 2, &muv, &scratch[2], err);
    if (r != BAKE_OK)
        return r;
    memset(view, 0, sizeof *view);
    view->source = bake_view_ptr(a->name); /* messages only */
    view->vertex_count = a->vertex_count;
    view->positions = bake_view_ptr(p);
    view->triangle_count = a->triangle_count;
    view->indices = bake_view_ptr(a->indices);
    view->uv_set_count = muv ? 2 : 1;
    view->uv[0] = bake_view_ptr(uv);
    view->uv[1] = bake_view_ptr(muv);
    *d = *desc;
    d->uv_set = 0;
    d->has_map_uv_set = muv != NULL;
    d->map_uv_set = 1;
    return BAKE_OK;
}

static void free3(float *s[3])
{
    for (int k = 0; k < 3; k++)
        bake_free(s[k]);
}

bake_result bake_arrays_hair_plan(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                                  const bake_hair_desc *desc, bake_hair_plan *plan, bake_error *err)
{
    if (plan)
        memset(plan, 0, sizeof *plan);
    if (!plan)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: plan is NULL", bake_arrays_name(a));
    bake_mesh view;
    bake_hair_desc d;
    float *scratch[3];
    bake_result r = hair_view(a, map_uvs, map_uv_stride, desc, &view, &d, scratch, err);
    if (r == BAKE_OK)
        r = bake_hair_plan_make(&view, &d, plan, err);
    free3(scratch);
    return r;
}

bake_result bake_arrays_hair_map(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                                 const bake_hair_desc *desc, uint8_t *texels, size_t texels_size,
                                 bake_hair_info *info, bake_error *err)
{
    if (info)
        memset(info, 0, sizeof *info);
    if (!texels)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: texels is NULL", bake_arrays_name(a));
    bake_mesh view;
    bake_hair_desc d;
    float *scratch[3];
    bake_hair_map *map = NULL;
    bake_result r = hair_view(a, map_uvs, map_uv_stride, desc, &view, &d, scratch, err);
    if (r == BAKE_OK)
        r = bake_hair_generate(&view, &d, &map, err);
    free3(scratch);
    if (r != BAKE_OK)
        return r;
    const size_t need = bake_arrays_hair_map_bound(map->size);
    if (texels_size < need) {
        r = bake_error_set(err, BAKE_ERR_ARGUMENT,
                           "%s: hair map: %zu bytes of texels hold less than the %ux%u texture's chain (%zu bytes)",
                           bake_arrays_name(a), texels_size, map->size, map->size, need);
        bake_hair_map_free(map);
        return r;
    }
    size_t at = 0;
    for (uint32_t l = 0, s = map->size; l < map->levels; l++, s /= 2) {
        memcpy(texels + at, map->level[l], 2 * (size_t)s * s);
        at += 2 * (size_t)s * s;
    }
    if (info) {
        info->size = map->size;
        info->levels = map->levels;
        info->hair_count = map->hair_count;
        info->length = map->hair_length;
        info->radius = map->hair_radius;
        info->density = map->density;
    }
    bake_hair_map_free(map);
    return BAKE_OK;
}
