/* topology.c — edges of a welded mesh (counting sort), vertex fans and
 * connected components (union-find). */
#include "topology.h"

#include <stdlib.h>
#include <string.h>

bake_result bake__weld_extend(bake__weld *w, uint32_t n, const uint32_t *src)
{
    if (n <= w->vertex_count)
        return n == w->vertex_count ? BAKE_OK : BAKE_ERR_ARGUMENT;
    uint32_t *remap = bake__realloc(w->remap, bake__mul_size(n, sizeof *remap));
    if (!remap)
        return BAKE_ERR_NOMEM;
    w->remap = remap;
    for (uint32_t v = w->vertex_count; v < n; v++) {
        uint32_t from = src[v - w->vertex_count];
        if (from >= w->vertex_count)
            return BAKE_ERR_ARGUMENT;
        remap[v] = remap[from];
    }
    w->vertex_count = n;
    return BAKE_OK;
}

void bake__topology_free(bake__topology *t)
{
    if (!t)
        return;
    bake_free(t->skip);
    bake__weld_free(&t->weld);
    bake__edges_free(&t->edges);
    memset(t, 0, sizeof *t);
}

void bake__edges_free(bake__edges *e)
{
    if (!e)
        return;
    bake_free(e->verts);
    bake_free(e->first);
    bake_free(e->he);
    bake_free(e->he_edge);
    memset(e, 0, sizeof *e);
}

/* The welded corners of triangle t, or 0 when it is skipped or collapsed. */
static int tri_corners(const uint32_t *indices, const bake__weld *w, const uint8_t *skip,
                       uint32_t t, uint32_t c[3])
{
    if (skip && skip[t])
        return 0;
    c[0] = w->remap[indices[3 * (size_t)t]];
    c[1] = w->remap[indices[3 * (size_t)t + 1]];
    c[2] = w->remap[indices[3 * (size_t)t + 2]];
    return c[0] != c[1] && c[1] != c[2] && c[2] != c[0];
}

/* (hi, he) pairs, for the rare long buckets. */
static int he_entry_cmp(const void *pa, const void *pb)
{
    const uint32_t *a = pa, *b = pb;
    if (a[0] != b[0])
        return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : a[1] > b[1];
}

/* The higher welded id of half-edge h's ends. */
static uint32_t he_hi(const uint32_t *indices, const bake__weld *w, uint32_t h)
{
    uint32_t t = h / 3, k = h % 3;
    uint32_t a = w->remap[indices[3 * (size_t)t + k]];
    uint32_t b = w->remap[indices[3 * (size_t)t + (k + 1) % 3]];
    return a > b ? a : b;
}

#define SHORT_BUCKET 64

bake_result bake__edges_fill(const uint32_t *indices, uint32_t T, const bake__weld *w, const uint8_t *skip,
                            uint32_t *verts, uint32_t *first, uint32_t *he, uint32_t *he_edge,
                            uint32_t *edge_count)
{
    const uint32_t W = w->welded_count;
    uint32_t *start = bake__calloc((size_t)W + 1, sizeof *start);
    if (!start)
        return BAKE_ERR_NOMEM;
    /* count half-edges per lower welded id */
    size_t H = 0;
    uint32_t c[3];
    for (uint32_t t = 0; t < T; t++) {
        if (!tri_corners(indices, w, skip, t, c)) {
            he_edge[3 * (size_t)t] = he_edge[3 * (size_t)t + 1] = he_edge[3 * (size_t)t + 2] = BAKE_NO_EDGE;
            continue;
        }
        for (int k = 0; k < 3; k++) {
            uint32_t a = c[k], b = c[(k + 1) % 3];
            start[a < b ? a : b]++;
            H++;
        }
    }
    uint32_t sum = 0;
    for (uint32_t v = 0; v <= W; v++) {
        uint32_t n = start[v];
        start[v] = sum;
        sum += n;
    }
    /* scatter in half-edge order: each bucket comes out sorted by half-edge */
    for (uint32_t t = 0; t < T; t++) {
        if (!tri_corners(indices, w, skip, t, c))
            continue;
        for (int k = 0; k < 3; k++) {
            uint32_t a = c[k], b = c[(k + 1) % 3];
            he[start[a < b ? a : b]++] = 3 * t + (uint32_t)k;
        }
    }
    /* start[v] is now the end of bucket v: bucket v is [start[v-1], start[v]).
     * Each bucket is sorted by the higher id (stable), then its edges are
     * written. Short buckets (all of them in a typical mesh) sort in a local
     * array, long ones (fans around one vertex) with qsort. There are at most
     * H edges (the caller's verts and first have room for 3T). */
    uint32_t *big = NULL;
    size_t big_cap = 0;
    uint32_t e = 0;
    int oom = 0;
    for (uint32_t v = 0, b0 = 0; v < W && !oom; b0 = start[v], v++) {
        uint32_t n = start[v] - b0, *L = he + b0;
        uint32_t local[2 * SHORT_BUCKET], *P = local;
        if (n > SHORT_BUCKET) {
            if (2 * (size_t)n > big_cap) {
                uint32_t *q = bake__realloc(big, bake__mul_size(n, 2 * sizeof *q));
                if (!q) {
                    oom = 1;
                    break;
                }
                big = q;
                big_cap = 2 * (size_t)n;
            }
            P = big;
        }
        for (uint32_t i = 0; i < n; i++) {
            P[2 * i] = he_hi(indices, w, L[i]);
            P[2 * i + 1] = L[i];
        }
        if (n > SHORT_BUCKET) {
            qsort(P, n, 2 * sizeof *P, he_entry_cmp);
        } else {
            for (uint32_t i = 1; i < n; i++) { /* stable insertion sort by hi */
                uint32_t xh = P[2 * i], xe = P[2 * i + 1], j = i;
                while (j > 0 && P[2 * (j - 1)] > xh) {
                    P[2 * j] = P[2 * (j - 1)];
                    P[2 * j + 1] = P[2 * (j - 1) + 1];
                    j--;
                }
                P[2 * j] = xh;
                P[2 * j + 1] = xe;
            }
        }
        for (uint32_t i = 0; i < n; i++) {
            if (i == 0 || P[2 * i] != P[2 * (i - 1)]) {
                verts[2 * (size_t)e] = v;
                verts[2 * (size_t)e + 1] = P[2 * i];
                first[e++] = b0 + i;
            }
            L[i] = P[2 * i + 1];
            he_edge[L[i]] = e - 1;
        }
    }
    bake_free(big);
    bake_free(start);
    if (oom)
        return BAKE_ERR_NOMEM;
    first[e] = (uint32_t)H;
    *edge_count = e;
    return BAKE_OK;
}

bake_result bake__edges_fill_checked(const char *name, const uint32_t *indices, uint32_t T, const bake__weld *w,
                                    const uint8_t *skip, uint32_t *verts, uint32_t *first, uint32_t *he,
                                    uint32_t *he_edge, uint32_t *edge_count, bake_error *err)
{
    const uint32_t V = w->vertex_count;
    for (size_t c = 0; c < 3 * (size_t)T; c++) {
        if (skip && skip[c / 3])
            continue;
        const uint32_t v = indices[c];
        if (v >= V)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: adjacency: triangle %zu: vertex index %u out of range (%u vertices)", name,
                                  c / 3, v, V);
        if (w->remap[v] >= w->welded_count)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: adjacency: vertex %u: welded id %u out of range (%u welded vertices)", name,
                                  v, w->remap[v], w->welded_count);
    }
    bake_result r = bake__edges_fill(indices, T, w, skip, verts, first, he, he_edge, edge_count);
    if (r != BAKE_OK)
        return bake__error_set(err, r, "%s: adjacency: out of memory (%u welded vertices)", name, w->welded_count);
    return BAKE_OK;
}

bake_result bake__edges_build(const uint32_t *indices, uint32_t T, const bake__weld *w,
                             const uint8_t *skip, bake__edges *out)
{
    if (!out || !w || (T && !indices) || T > UINT32_MAX / 3)
        return BAKE_ERR_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->triangle_count = T;
    /* At most 3T edges and half-edges: the arrays get that much address space, of
     * which only the part written is ever touched, and are shrunk at the end. */
    const size_t H = 3 * (size_t)T;
    out->verts = bake__malloc(bake__mul_size(H ? H : 1, 2 * sizeof *out->verts));
    out->first = bake__malloc(bake__mul_size(H + 1, sizeof *out->first));
    out->he = bake__malloc(bake__mul_size(H ? H : 1, sizeof *out->he));
    out->he_edge = bake__malloc(bake__mul_size(H ? H : 1, sizeof *out->he_edge));
    if (!out->verts || !out->first || !out->he || !out->he_edge) {
        bake__edges_free(out);
        return BAKE_ERR_NOMEM;
    }
    /* the checked engine the public block bake_arrays_adjacency (blocks/block_topology.c) runs
     * too, so both give the same edges */
    uint32_t e = 0;
    bake_result r = bake__edges_fill_checked("mesh", indices, T, w, skip, out->verts, out->first, out->he,
                                            out->he_edge, &e, NULL);
    if (r != BAKE_OK) {
        bake__edges_free(out);
        return r;
    }
    out->edge_count = e;
    uint32_t *q = bake__realloc(out->verts, bake__mul_size(e ? e : 1, 2 * sizeof *q));
    if (q)
        out->verts = q;
    q = bake__realloc(out->first, bake__mul_size((size_t)e + 1, sizeof *q));
    if (q)
        out->first = q;
    const size_t used = out->first[e];
    q = bake__realloc(out->he, bake__mul_size(used ? used : 1, sizeof *q));
    if (q)
        out->he = q;
    return BAKE_OK;
}

/* The corner of half-edge h that sits on welded vertex x. */
static uint32_t he_corner_at(const uint32_t *indices, const bake__weld *w, uint32_t h, uint32_t x)
{
    uint32_t t = h / 3, k = h % 3;
    return w->remap[indices[3 * (size_t)t + k]] == x ? h : 3 * t + (k + 1) % 3;
}

bake_result bake__vertex_fans(const uint32_t *indices, const bake__weld *w, const bake__edges *E,
                             uint32_t *fans)
{
    if (!w || !E || !fans)
        return BAKE_ERR_ARGUMENT;
    const size_t C = (size_t)E->triangle_count * 3;
    uint32_t *parent = bake__malloc(bake__mul_size(C, sizeof *parent));
    if (!parent)
        return BAKE_ERR_NOMEM;
    memset(fans, 0, (size_t)w->welded_count * sizeof *fans);
    for (size_t i = 0; i < C; i++) {
        parent[i] = (uint32_t)i;
        if (E->he_edge[i] != BAKE_NO_EDGE) /* a corner of a triangle with edges */
            fans[w->remap[indices[i]]]++;
    }
    /* Each successful union of two corners at x joins two of x's groups. */
    for (uint32_t e = 0; e < E->edge_count; e++) {
        uint32_t f0 = E->first[e], f1 = E->first[e + 1];
        if (f1 - f0 < 2)
            continue;
        uint32_t h0 = E->he[f0];
        for (int end = 0; end < 2; end++) {
            uint32_t x = E->verts[2 * (size_t)e + end];
            uint32_t c0 = he_corner_at(indices, w, h0, x);
            for (uint32_t i = f0 + 1; i < f1; i++)
                fans[x] -= (uint32_t)bake__uf_union(parent, c0,
                                                   he_corner_at(indices, w, E->he[i], x));
        }
    }
    bake_free(parent);
    return BAKE_OK;
}

bake_result bake__components(const uint32_t *indices, uint32_t T, const bake__weld *w,
                            const uint8_t *skip, uint32_t *component, uint32_t *count)
{
    if (!w || !count || (T && !indices))
        return BAKE_ERR_ARGUMENT;
    const uint32_t W = w->welded_count;
    uint32_t *parent = bake__malloc(bake__mul_size(W, sizeof *parent));
    uint32_t *label = bake__malloc(bake__mul_size(W, sizeof *label));
    if (!parent || !label) {
        bake_free(parent);
        bake_free(label);
        return BAKE_ERR_NOMEM;
    }
    for (uint32_t v = 0; v < W; v++) {
        parent[v] = v;
        label[v] = UINT32_MAX;
    }
    for (uint32_t t = 0; t < T; t++) {
        if (skip && skip[t])
            continue;
        const uint32_t *i = &indices[3 * (size_t)t];
        uint32_t a = w->remap[i[0]], b = w->remap[i[1]], c = w->remap[i[2]];
        bake__uf_union(parent, a, b);
        bake__uf_union(parent, b, c);
    }
    uint32_t n = 0;
    for (uint32_t t = 0; t < T; t++) {
        if (skip && skip[t]) {
            if (component)
                component[t] = UINT32_MAX;
            continue;
        }
        uint32_t r = bake__uf_find(parent, w->remap[indices[3 * (size_t)t]]);
        if (label[r] == UINT32_MAX)
            label[r] = n++;
        if (component)
            component[t] = label[r];
    }
    bake_free(parent);
    bake_free(label);
    *count = n;
    return BAKE_OK;
}
