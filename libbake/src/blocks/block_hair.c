/* block_hair.c — the hair-height map block of bake/blocks.h: the caller's arrays as a
 * mesh view (UV set 0 the fur layout, set 1 the maps' UVs), then bake_hair_plan_make and
 * bake__hair_draw (bake/hairmap.c: bake_hair_generate's drawing) into the caller's buffer.
 * The bake's hair stage runs through it. */
#include "blocks_internal.h"
#include "hair_internal.h"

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
    const char *src = bake__arrays_name(a);
    if (!a || !desc || (a->vertex_count && !a->positions) || (a->triangle_count && !a->indices) || !a->uvs)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: positions, indices, UVs (the fur layout) and "
                              "a desc are required", src);
    if (a->triangle_count > UINT32_MAX / 3)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: %u triangles: too many", src,
                              a->triangle_count);
    const float *p, *uv, *muv;
    bake_result r = bake__arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &scratch[0], err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "UVs", a->uvs, a->uv_stride, 2, &uv, &scratch[1], err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "map UVs", map_uvs, map_uv_stride, 2, &muv, &scratch[2], err);
    if (r != BAKE_OK)
        return r;
    memset(view, 0, sizeof *view);
    view->source = bake__view_ptr(a->name); /* messages only */
    view->vertex_count = a->vertex_count;
    view->positions = bake__view_ptr(p);
    view->triangle_count = a->triangle_count;
    view->indices = bake__view_ptr(a->indices);
    view->uv_set_count = muv ? 2 : 1;
    view->uv[0] = bake__view_ptr(uv);
    view->uv[1] = bake__view_ptr(muv);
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

/* Zeroes n bytes of a caller's buffer, without writing where they are zero already (its
 * untouched pages stay unmapped). */
static void clear(uint8_t *p, size_t n)
{
    enum { STEP = 4096 };
    for (size_t at = 0; at < n; at += STEP) {
        const size_t len = n - at < STEP ? n - at : STEP;
        size_t k = 0;
        while (k < len && p[at + k] == 0)
            k++;
        if (k < len)
            memset(p + at + k, 0, len - k);
    }
}

bake_result bake_arrays_hair_plan(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                                  const bake_hair_desc *desc, bake_hair_plan *plan, bake_error *err)
{
    if (plan)
        memset(plan, 0, sizeof *plan);
    if (!plan)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: plan is NULL", bake__arrays_name(a));
    bake_mesh view;
    bake_hair_desc d;
    float *scratch[3];
    bake_result r = hair_view(a, map_uvs, map_uv_stride, desc, &view, &d, scratch, err);
    if (r == BAKE_OK)
        r = bake_hair_plan_make(&view, &d, plan, err);
    free3(scratch);
    return r;
}

/* bake_arrays_hair_map; zeroed: level 0 is known to be zero already (the bake's calloc), so
 * not even read before the raster (a read faults a page in, zeroed, on this thread alone,
 * where the raster's threads would share that work). */
static bake_result hair_map(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                            const bake_hair_plan *plan, uint8_t *texels, size_t texels_size, int zeroed,
                            bake_hair_info *info, bake_error *err)
{
    if (info)
        memset(info, 0, sizeof *info);
    const char *src = bake__arrays_name(a);
    if (!plan || !texels)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: plan and texels are required", src);
    const size_t need = bake_arrays_hair_map_bound(plan->size);
    if (need == 0)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: hair map: the plan's size %u is not a power of two "
                              "in 1..%u (a plan from bake_arrays_hair_plan?)", src, plan->size, MAX_SIZE);
    if (texels_size < need)
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: hair map: %zu bytes of texels hold less than the %ux%u texture's chain (%zu bytes)",
                              src, texels_size, plan->size, plan->size, need);
    bake_mesh view;
    bake_hair_plan p = *plan;
    float *scratch[3];
    bake_result r = hair_view(a, map_uvs, map_uv_stride, &plan->desc, &view, &p.desc, scratch, err);
    if (r != BAKE_OK) {
        free3(scratch);
        return r;
    }
    /* the chain in one buffer, level 0 cleared (no hair yet) */
    uint8_t *level[BAKE_HAIR_MAX_LEVELS] = {NULL};
    uint32_t levels = 0;
    size_t at = 0;
    for (uint32_t s = p.size;; s /= 2) {
        level[levels++] = texels + at;
        at += 2 * (size_t)s * s;
        if (s == 1)
            break;
    }
    if (!zeroed)
        clear(texels, 2 * (size_t)p.size * p.size);
    uint64_t hairs = 0;
    r = bake__hair_draw(&view, &p, level, &hairs, err);
    free3(scratch);
    if (r != BAKE_OK)
        return r;
    if (info) {
        info->size = p.size;
        info->levels = levels;
        info->hair_count = hairs;
        info->length = p.desc.length;
        info->radius = p.desc.radius;
        info->density = p.desc.density;
    }
    return BAKE_OK;
}

bake_result bake_arrays_hair_map(const bake_arrays *a, const float *map_uvs, size_t map_uv_stride,
                                 const bake_hair_plan *plan, uint8_t *texels, size_t texels_size,
                                 bake_hair_info *info, bake_error *err)
{
    return hair_map(a, map_uvs, map_uv_stride, plan, texels, texels_size, 0, info, err);
}

bake_result bake__hair_arrays(const bake_mesh *mesh, const bake_hair_desc *desc, bake_hair_map *map,
                             uint8_t **texels, bake_error *err)
{
    memset(map, 0, sizeof *map);
    *texels = NULL;
    const bake_arrays arrays = bake__arrays_of(mesh, desc->uv_set);
    const float *map_uv = desc->has_map_uv_set && desc->map_uv_set < mesh->uv_set_count &&
                                  desc->map_uv_set < BAKE_MAX_UV_SETS
                              ? mesh->uv[desc->map_uv_set] : NULL;
    bake_hair_plan plan;
    bake_result r = bake_arrays_hair_plan(&arrays, map_uv, 0, desc, &plan, err);
    if (r != BAKE_OK)
        return r;
    const size_t bytes = bake_arrays_hair_map_bound(plan.size);
    *texels = bake__calloc(bytes, 1); /* zero pages: the block leaves them untouched */
    if (!*texels)
        return bake__error_set(err, BAKE_ERR_NOMEM, "hair map: out of memory for %ux%u", plan.size, plan.size);
    bake_hair_info info;
    r = hair_map(&arrays, map_uv, 0, &plan, *texels, bytes, 1, &info, err);
    if (r != BAKE_OK)
        return r;
    map->size = info.size;
    map->levels = info.levels;
    size_t at = 0;
    for (uint32_t l = 0, s = info.size; l < info.levels; at += 2 * (size_t)s * s, l++, s /= 2)
        map->level[l] = *texels + at;
    map->hair_count = info.hair_count;
    map->hair_length = info.length;
    map->hair_radius = info.radius;
    map->density = info.density;
    return BAKE_OK;
}
