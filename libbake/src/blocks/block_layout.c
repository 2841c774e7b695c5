/* block_layout.c — the fur UV layout block of bake/blocks.h: the caller's arrays, weld
 * and edges as the views bake__layout_build (layout/layout.c) reads, its corner UVs and
 * charts copied out. The bake's layout stage runs through it. */
#include "blocks_internal.h"
#include "layout.h"

#include <string.h>

size_t bake_arrays_fur_layout_bound(uint32_t triangle_count)
{
    return 6 * (size_t)triangle_count;
}

bake_result bake_arrays_fur_layout(const bake_arrays *a, const uint32_t *remap, uint32_t welded_count,
                                   const bake_adjacency *adj, const uint8_t *skip,
                                   const bake_fur_layout_desc *desc, float *corner_uv, uint32_t *triangle_chart,
                                   bake_fur_layout_info *info, bake_error *err)
{
    const char *src = bake__arrays_name(a);
    if (info)
        memset(info, 0, sizeof *info);
    if (!a || !adj || (a->vertex_count && (!a->positions || !remap)) ||
        (a->triangle_count && (!a->indices || !corner_uv || !triangle_chart || !adj->edge_verts ||
                               !adj->edge_first || !adj->edge_corners || !adj->corner_edge)))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: layout: positions, indices, remap, the edges and both "
                              "outputs are required", src);
    const uint32_t V = a->vertex_count, T = a->triangle_count;
    /* the weld's first vertices (the layout reads the weld as the bake made it) */
    uint32_t *first = bake__malloc(bake__mul_size(welded_count ? welded_count : 1, sizeof *first));
    if (!first)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: layout: out of memory", src);
    for (uint32_t w = 0; w < welded_count; w++)
        first[w] = UINT32_MAX;
    for (uint32_t v = V; v-- > 0;) {
        if (remap[v] >= welded_count) {
            bake_free(first);
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: layout: vertex %u: welded id %u out of range (%u welded vertices)", src, v,
                                  remap[v], welded_count);
        }
        first[remap[v]] = v;
    }
    const float *p, *uv;
    float *sp = NULL, *su = NULL;
    bake_result r = bake__arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &sp, err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "UVs", a->uvs, a->uv_stride, 2, &uv, &su, err);
    if (r == BAKE_OK) {
        bake_mesh view;
        memset(&view, 0, sizeof view);
        view.source = bake__view_ptr(a->name); /* messages only */
        view.vertex_count = V;
        view.positions = bake__view_ptr(p);
        view.triangle_count = T;
        view.indices = bake__view_ptr(a->indices);
        const bake__weld weld = {V, welded_count, bake__view_ptr(remap), first};
        const bake__edges edges = {T, adj->edge_count, adj->edge_verts, adj->edge_first, adj->edge_corners,
                                  adj->corner_edge};
        bake__layout_desc ld = {0};
        ld.uv = uv;
        ld.texture_size = desc ? desc->texture_size : 0;
        ld.gutter_texels = desc ? desc->gutter_texels : 0;
        ld.skip = skip;
        bake__layout L;
        r = bake__layout_build(&view, &weld, &edges, &ld, &L, err);
        if (r == BAKE_OK) {
            memcpy(corner_uv, L.corner_uv, bake_arrays_fur_layout_bound(T) * sizeof *corner_uv);
            memcpy(triangle_chart, L.triangle_chart, (size_t)T * sizeof *triangle_chart);
            if (info) {
                info->chart_count = L.chart_count;
                info->charts_from_uv = L.charts_from_uv;
                info->charts_grown = L.charts_grown;
                info->efficiency = L.efficiency;
                info->scale = L.scale;
            }
            bake__layout_free(&L);
        }
    }
    bake_free(first);
    bake_free(sp);
    bake_free(su);
    return r;
}

bake_result bake__layout_arrays(const bake_mesh *mesh, const bake__weld *weld, const bake__edges *edges,
                               const bake__layout_desc *ld, bake__layout *out, bake_error *err)
{
    memset(out, 0, sizeof *out);
    const uint32_t T = mesh->triangle_count;
    out->corner_uv = bake__alloc_large(bake_arrays_fur_layout_bound(T ? T : 1), sizeof *out->corner_uv);
    out->triangle_chart = bake__alloc_large(T ? T : 1, sizeof *out->triangle_chart);
    if (!out->corner_uv || !out->triangle_chart)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: layout: out of memory", mesh->source);
    bake_arrays arrays = bake__arrays_of(mesh, BAKE_MAX_UV_SETS);
    arrays.uvs = ld->uv;
    const bake_adjacency adj = {edges->edge_count, edges->verts, edges->first, edges->he, edges->he_edge};
    const bake_fur_layout_desc fd = {ld->texture_size, ld->gutter_texels};
    bake_fur_layout_info info;
    bake_result r = bake_arrays_fur_layout(&arrays, weld->remap, weld->welded_count, &adj, ld->skip, &fd,
                                           out->corner_uv, out->triangle_chart, &info, err);
    if (r != BAKE_OK)
        return r;
    out->triangle_count = T;
    out->chart_count = info.chart_count;
    out->charts_from_uv = info.charts_from_uv;
    out->charts_grown = info.charts_grown;
    out->efficiency = info.efficiency;
    out->scale = info.scale;
    return BAKE_OK;
}
