/* block_topology.c — the weld, edge adjacency and fin blocks of bake/blocks.h: the
 * caller's arrays checked and packed, then the engines the bake runs (core/weld.c,
 * core/topology.c: bake__weld_positions_into and bake__edges_fill_checked, which the
 * bake's bake__weld_positions and bake__edges_build run too); the bake's bake__fins_build
 * (bake/fins.c) is built on the fins block, so each gives the same bytes. */
#include "blocks_internal.h"

#include <math.h>
#include <string.h>

size_t bake_arrays_weld_bound(uint32_t vertex_count)
{
    return vertex_count;
}

bake_result bake_arrays_weld(const bake_arrays *a, double epsilon, uint32_t *remap, uint32_t *first,
                             uint32_t *welded_count, bake_error *err)
{
    if (welded_count)
        *welded_count = 0;
    if (!a || !remap || !welded_count || (a->vertex_count && !a->positions))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: weld: positions, remap and welded_count are required",
                              bake__arrays_name(a));
    if (!isfinite(epsilon))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: weld: epsilon %g: must be finite",
                              bake__arrays_name(a), epsilon);
    if (a->vertex_count > BAKE_MAX_VERTICES)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: weld: %u vertices: at most %u", bake__arrays_name(a),
                              a->vertex_count, BAKE_MAX_VERTICES);
    const float *p;
    float *scratch;
    bake_result r = bake__arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &scratch, err);
    if (r == BAKE_OK && a->vertex_count) {
        r = bake__weld_positions_into(p, a->vertex_count, epsilon > 0 ? epsilon : 0, remap, first, welded_count);
        if (r != BAKE_OK)
            bake__error_set(err, r, "%s: weld: %s", bake__arrays_name(a),
                           r == BAKE_ERR_NOMEM ? "out of memory" : bake_result_name(r));
    }
    bake_free(scratch);
    return r;
}

size_t bake_arrays_adjacency_bound(uint32_t triangle_count)
{
    return 3 * (size_t)triangle_count;
}

bake_result bake_arrays_adjacency(const bake_arrays *a, const uint32_t *remap, uint32_t welded_count,
                                  const uint8_t *skip, bake_adjacency *adj, bake_error *err)
{
    if (adj)
        adj->edge_count = 0;
    const char *name = bake__arrays_name(a);
    if (!a || !adj || (a->triangle_count && (!a->indices || !remap || !adj->edge_verts || !adj->edge_first ||
                                             !adj->edge_corners || !adj->corner_edge)) ||
        (!a->triangle_count && !adj->edge_first))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: adjacency: indices, remap and the four edge arrays "
                              "are required", name);
    const uint32_t T = a->triangle_count;
    if (T > UINT32_MAX / 3)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: adjacency: %u triangles: too many", name, T);
    const bake__weld w = {a->vertex_count, welded_count, bake__view_ptr(remap), NULL};
    return bake__edges_fill_checked(name, a->indices, T, &w, skip, adj->edge_verts, adj->edge_first,
                                   adj->edge_corners, adj->corner_edge, &adj->edge_count, err);
}

size_t bake_arrays_fins_bound(uint32_t edge_count)
{
    return edge_count;
}

bake_result bake_arrays_fins(const bake_arrays *a, const uint32_t *remap, const bake_adjacency *adj,
                             int keep_nonmanifold, bake_edge_record *edges, bake_fin *fins,
                             bake_fin_counts *counts, bake_error *err)
{
    const char *name = bake__arrays_name(a);
    if (counts)
        memset(counts, 0, sizeof *counts);
    if (!a || !adj || !counts)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: fins: arrays, adjacency and counts are required", name);
    const uint32_t E = adj->edge_count;
    if (E && (!a->indices || !remap || !adj->edge_verts || !adj->edge_first || !adj->edge_corners || !edges ||
              !fins))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: fins: indices, remap, the edges and both outputs "
                              "are required", name);
    /* locals: the outputs are uint32 too, and could alias the inputs' fields */
    const size_t corners = 3 * (size_t)a->triangle_count;
    const uint32_t V = a->vertex_count, *idx = a->indices, *first = adj->edge_first, *he = adj->edge_corners,
                   *ev = adj->edge_verts;
    uint32_t F = 0, boundary = 0, nonmanifold = 0;
    for (uint32_t e = 0; e < E; e++) {
        const uint32_t nf = first[e + 1] - first[e];
        const uint32_t h0 = nf ? he[first[e]] : UINT32_MAX;
        if (nf == 0 || h0 >= corners || (nf >= 2 && he[first[e] + 1] >= corners))
            return bake__error_set(err, BAKE_ERR_DATA, "%s: fins: edge %u: no corner, or one out of range "
                                  "(%zu corners)", name, e, corners);
        boundary += nf == 1;
        nonmanifold += nf > 2;
        const uint32_t t0 = h0 / 3;
        const uint32_t t1 = nf >= 2 ? he[first[e] + 1] / 3 : BAKE_ARRAYS_NO_FACE;
        const uint32_t v0 = ev[2 * (size_t)e];
        edges[e] = (bake_edge_record){v0, ev[2 * (size_t)e + 1], t0, t1};
        if (nf > 2 && !keep_nonmanifold)
            continue;
        /* The edge's vertices as face t0 has them, v0's end first. */
        uint32_t va = idx[h0], vb = idx[3 * (size_t)t0 + (h0 % 3 + 1) % 3];
        if (va >= V || vb >= V)
            return bake__error_set(err, BAKE_ERR_DATA, "%s: fins: triangle %u: vertex index out of range "
                                  "(%u vertices)", name, t0, V);
        if (remap[va] != v0) {
            uint32_t s = va;
            va = vb;
            vb = s;
        }
        fins[F++] = (bake_fin){e, va, vb,
                               nf == 1 ? BAKE_ARRAYS_FIN_BOUNDARY : nf > 2 ? BAKE_ARRAYS_FIN_NONMANIFOLD : 0u};
    }
    counts->fins = F;
    counts->boundary_edges = boundary;
    counts->nonmanifold_edges = nonmanifold;
    return BAKE_OK;
}
