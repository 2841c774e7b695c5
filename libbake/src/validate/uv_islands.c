/* uv_islands.c — UV islands (charts), and which lie outside [0,1] and
 * whether a whole-tile shift brings them in (uv.outside_fixable / _unfixable).
 *
 * The island rule: two triangles are in one island when they share a UV
 * vertex, where a UV vertex is the pair (position, UV) compared bit-exactly
 * (-0 == +0), not the vertex index. Importers split vertices wherever any
 * attribute differs (normals at hard edges, tangents), which would otherwise
 * cut islands apart; keeping the position in the key keeps mirrored halves
 * that reuse the same UVs (a classic source of overlap) as separate islands.
 * Islands are numbered in the order of their first triangle. */
#include "validate_internal.h"

#include <stdio.h>
#include <string.h>

bake_result bv_islands(bv_ctx *c)
{
    bake_report *r = c->r;
    for (uint32_t t = 0; t < c->T; t++)
        r->triangle_island[t] = UINT32_MAX;
    if (!c->uv)
        return BAKE_OK;
    bake_result res = bake__weld_exact(c->V, c->pos, 3, c->uv, 2, &c->uv_weld);
    if (res != BAKE_OK)
        return res;
    const uint32_t W = c->uv_weld.welded_count, *remap = c->uv_weld.remap;
    const uint32_t *idx = c->mesh->indices;
    uint32_t *parent = bake__malloc(bake__mul_size(W ? W : 1, sizeof *parent));
    if (!parent)
        return BAKE_ERR_NOMEM;
    for (uint32_t v = 0; v < W; v++)
        parent[v] = v;
    for (uint32_t t = 0; t < c->T; t++) {
        if (c->skip_uv[t])
            continue;
        const uint32_t *i = &idx[3 * (size_t)t];
        uint32_t a = remap[i[0]], b = remap[i[1]], d = remap[i[2]];
        bake__uf_union(parent, a, b);
        bake__uf_union(parent, b, d);
    }
    /* label roots by first triangle; reuse parent's slots: label[root] */
    uint32_t *label = bake__malloc(bake__mul_size(W ? W : 1, sizeof *label));
    if (!label) {
        bake_free(parent);
        return BAKE_ERR_NOMEM;
    }
    memset(label, 0xff, (size_t)W * sizeof *label);
    uint32_t n = 0;
    for (uint32_t t = 0; t < c->T; t++) {
        if (c->skip_uv[t])
            continue;
        uint32_t root = bake__uf_find(parent, remap[idx[3 * (size_t)t]]);
        if (label[root] == UINT32_MAX)
            label[root] = n++;
        r->triangle_island[t] = label[root];
    }
    bake_free(parent);
    bake_free(label);
    r->islands = bake__calloc(n ? n : 1, sizeof *r->islands);
    if (!r->islands)
        return BAKE_ERR_NOMEM;
    r->island_count = n;
    for (uint32_t k = 0; k < n; k++) {
        bake_island *is = &r->islands[k];
        is->uv_min[0] = is->uv_min[1] = INFINITY;
        is->uv_max[0] = is->uv_max[1] = -INFINITY;
    }
    const float *U = c->uv;
    for (uint32_t t = 0; t < c->T; t++) {
        uint32_t k = r->triangle_island[t];
        if (k == UINT32_MAX)
            continue;
        bake_island *is = &r->islands[k];
        is->triangle_count++;
        is->uv_area += fabs(c->uv_area[t]);
        is->world_area += c->world_area[t];
        for (int j = 0; j < 3; j++) {
            const float *p = &U[2 * (size_t)idx[3 * (size_t)t + j]];
            for (int a = 0; a < 2; a++) {
                is->uv_min[a] = p[a] < is->uv_min[a] ? p[a] : is->uv_min[a];
                is->uv_max[a] = p[a] > is->uv_max[a] ? p[a] : is->uv_max[a];
            }
        }
    }
    bv_note *note = &c->note[BAKE_CHECK_UV_ISLANDS];
    for (uint32_t k = 0; k < n; k++) {
        bake_example e = bv_example();
        e.island = k;
        e.value = r->islands[k].uv_area;
        e.u = 0.5 * ((double)r->islands[k].uv_min[0] + r->islands[k].uv_max[0]);
        e.v = 0.5 * ((double)r->islands[k].uv_min[1] + r->islands[k].uv_max[1]);
        bv_add_example(&note->ex, &e);
    }
    /* the first triangle of each example island */
    for (uint32_t t = 0, left = note->ex.count; t < c->T && left; t++) {
        uint32_t k = r->triangle_island[t];
        if (k < note->ex.count && note->ex.items[k].triangle < 0) {
            note->ex.items[k].triangle = t;
            left--;
        }
    }
    bv_note_set(c, BAKE_CHECK_UV_ISLANDS, n, BAKE_SEVERITY_INFO,
                "%u UV islands (triangles joined by shared position + UV)", n);
    return BAKE_OK;
}

/* The whole-tile shift s with [lo + s, hi + s] inside [-tol, 1 + tol], if any:
 * the least s that lifts lo inside is the only candidate (any larger s pushes
 * hi further out). */
static int tile_shift(double lo, double hi, double tol, int32_t *shift)
{
    double s = ceil(-tol - lo);
    if (!(fabs(s) < 1e9) || hi + s > 1 + tol)
        return 0;
    *shift = (int32_t)s;
    return 1;
}

bake_result bv_outside(bv_ctx *c)
{
    bake_report *r = c->r;
    if (!c->uv)
        return BAKE_OK;
    const double tol = c->d.uv_tolerance, lo = -tol, hi = 1 + tol;
    uint64_t outside_islands = 0, fixable = 0;
    for (uint32_t k = 0; k < r->island_count; k++) {
        bake_island *is = &r->islands[k];
        if (is->uv_min[0] >= lo && is->uv_min[1] >= lo && is->uv_max[0] <= hi && is->uv_max[1] <= hi)
            continue;
        is->outside = 1;
        outside_islands++;
        int32_t su = 0, sv = 0;
        if (tile_shift(is->uv_min[0], is->uv_max[0], tol, &su) &&
            tile_shift(is->uv_min[1], is->uv_max[1], tol, &sv)) {
            is->fixable = 1;
            is->shift_u = su;
            is->shift_v = sv;
            fixable++;
        }
    }
    const uint32_t *idx = c->mesh->indices;
    const float *U = c->uv;
    uint64_t tris = 0, tris_fixable = 0;
    /* per island: the first outside triangle, for the examples */
    for (uint32_t t = 0; t < c->T; t++) {
        uint32_t k = r->triangle_island[t];
        if (k == UINT32_MAX || !r->islands[k].outside)
            continue;
        int out = 0;
        for (int j = 0; j < 3; j++) {
            const float *p = &U[2 * (size_t)idx[3 * (size_t)t + j]];
            out |= !(p[0] >= lo && p[0] <= hi && p[1] >= lo && p[1] <= hi);
        }
        if (!out)
            continue;
        tris++;
        r->triangle_flags[t] |= BAKE_TRI_OUTSIDE;
        if (r->islands[k].fixable) {
            r->triangle_flags[t] |= BAKE_TRI_OUTSIDE_FIXABLE;
            tris_fixable++;
        }
    }
    r->outside_triangles = tris;
    r->outside_islands = outside_islands;
    r->fixable_islands = fixable;
    if (!outside_islands)
        return BAKE_OK;
    for (uint32_t k = 0; k < r->island_count; k++) {
        const bake_island *is = &r->islands[k];
        if (!is->outside)
            continue;
        bake_example e = bv_example();
        e.island = k;
        /* the bounding-box corner furthest out, and how far out it is */
        e.u = is->uv_min[0] < lo ? is->uv_min[0] : is->uv_max[0] > hi ? is->uv_max[0] : is->uv_min[0];
        e.v = is->uv_min[1] < lo ? is->uv_min[1] : is->uv_max[1] > hi ? is->uv_max[1] : is->uv_min[1];
        double du = e.u < 0 ? -e.u : e.u > 1 ? e.u - 1 : 0;
        double dv = e.v < 0 ? -e.v : e.v > 1 ? e.v - 1 : 0;
        e.value = du > dv ? du : dv;
        e.shift_u = is->shift_u;
        e.shift_v = is->shift_v;
        bake_check chk = is->fixable ? BAKE_CHECK_UV_OUTSIDE_FIXABLE : BAKE_CHECK_UV_OUTSIDE_UNFIXABLE;
        bv_add_example(&c->note[chk].ex, &e);
    }
    /* first triangle of each example's island */
    for (int pass = 0; pass < 2; pass++) {
        bv_examples *ex = &c->note[pass ? BAKE_CHECK_UV_OUTSIDE_FIXABLE
                                        : BAKE_CHECK_UV_OUTSIDE_UNFIXABLE].ex;
        for (uint32_t t = 0, left = ex->count; t < c->T && left; t++) {
            uint32_t k = r->triangle_island[t];
            for (uint32_t i = 0; i < ex->count && k != UINT32_MAX; i++)
                if (ex->items[i].island == (int64_t)k && ex->items[i].triangle < 0 &&
                    (r->triangle_flags[t] & BAKE_TRI_OUTSIDE)) {
                    ex->items[i].triangle = t;
                    left--;
                }
        }
    }
    if (fixable)
        bv_note_set(c, BAKE_CHECK_UV_OUTSIDE_FIXABLE, fixable, BAKE_SEVERITY_WARNING,
                    "%llu UV islands (%llu triangles) lie outside [0,1] but a whole-tile shift "
                    "brings each inside (see the examples' shift_u/shift_v)",
                    (unsigned long long)fixable, (unsigned long long)tris_fixable);
    if (outside_islands > fixable)
        bv_note_set(c, BAKE_CHECK_UV_OUTSIDE_UNFIXABLE, outside_islands - fixable,
                    BAKE_SEVERITY_ERROR,
                    "%llu UV islands (%llu triangles) reach outside [0,1] and no whole-tile "
                    "shift brings them inside (they straddle a tile border or span more than "
                    "one tile)",
                    (unsigned long long)(outside_islands - fixable),
                    (unsigned long long)(tris - tris_fixable));
    return BAKE_OK;
}
