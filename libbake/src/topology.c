/* topology.c — edges of a welded mesh (counting sort), vertex fans and
 * connected components (union-find). */
#include "topology.h"

#include <stdlib.h>
#include <string.h>

void bake_edges_free(bake_edges *e)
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
static int tri_corners(const uint32_t *indices, const bake_weld *w, const uint8_t *skip,
                       uint32_t t, uint32_t c[3])
{
    if (skip && skip[t])
        return 0;
    c[0] = w->remap[indices[3 * (size_t)t]];
    c[1] = w->remap[indices[3 * (size_t)t + 1]];
    c[2] = w->remap[indices[3 * (size_t)t + 2]];
    return c[0] != c[1] && c[1] != c[2] && c[2] != c[0];
}

typedef struct he_entry {
    uint32_t hi, he;
} he_entry;

static int he_entry_cmp(const void *pa, const void *pb)
{
    const he_entry *a = pa, *b = pb;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    return a->he < b->he ? -1 : a->he > b->he;
}

bake_result bake_edges_build(const uint32_t *indices, uint32_t T, const bake_weld *w,
                             const uint8_t *skip, bake_edges *out)
{
    if (!out || !w || (T && !indices))
        return BAKE_ERR_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->triangle_count = T;
    const uint32_t W = w->welded_count;
    uint32_t *start = bake_calloc((size_t)W + 1, sizeof *start);
    out->he_edge = bake_malloc(bake_mul_size(T, 3 * sizeof *out->he_edge));
    if (!start || !out->he_edge) {
        bake_free(start);
        bake_edges_free(out);
        return BAKE_ERR_NOMEM;
    }
    /* count half-edges per lower welded id */
    size_t H = 0;
    uint32_t c[3];
    for (uint32_t t = 0; t < T; t++) {
        if (!tri_corners(indices, w, skip, t, c)) {
            out->he_edge[3 * (size_t)t] = out->he_edge[3 * (size_t)t + 1] =
                out->he_edge[3 * (size_t)t + 2] = BAKE_NO_EDGE;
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
    he_entry *ent = bake_malloc(bake_mul_size(H, sizeof *ent));
    if (!ent) {
        bake_free(start);
        bake_edges_free(out);
        return BAKE_ERR_NOMEM;
    }
    /* scatter in half-edge order: each bucket comes out sorted by half-edge */
    for (uint32_t t = 0; t < T; t++) {
        if (!tri_corners(indices, w, skip, t, c))
            continue;
        for (int k = 0; k < 3; k++) {
            uint32_t a = c[k], b = c[(k + 1) % 3];
            uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
            ent[start[lo]++] = (he_entry){hi, 3 * t + (uint32_t)k};
        }
    }
    /* start[v] is now the end of bucket v: bucket v is [start[v-1], start[v]) */
    size_t edge_count = 0;
    for (uint32_t v = 0, b0 = 0; v < W; b0 = start[v], v++) {
        uint32_t b1 = start[v], n = b1 - b0;
        he_entry *e = ent + b0;
        if (n > 32) {
            qsort(e, n, sizeof *e, he_entry_cmp);
        } else {
            for (uint32_t i = 1; i < n; i++) { /* stable insertion sort by hi */
                he_entry x = e[i];
                uint32_t j = i;
                while (j > 0 && e[j - 1].hi > x.hi) {
                    e[j] = e[j - 1];
                    j--;
                }
                e[j] = x;
            }
        }
        for (uint32_t i = 0; i < n; i++)
            edge_count += (i == 0 || e[i].hi != e[i - 1].hi);
    }
    out->verts = bake_malloc(bake_mul_size(edge_count, 2 * sizeof *out->verts));
    out->first = bake_malloc(bake_mul_size(edge_count + 1, sizeof *out->first));
    out->he = bake_malloc(bake_mul_size(H, sizeof *out->he));
    if (!out->verts || !out->first || !out->he) {
        bake_free(start);
        bake_free(ent);
        bake_edges_free(out);
        return BAKE_ERR_NOMEM;
    }
    uint32_t e = 0;
    for (uint32_t v = 0, b0 = 0; v < W; b0 = start[v], v++) {
        for (uint32_t i = b0; i < start[v]; i++) {
            if (i == b0 || ent[i].hi != ent[i - 1].hi) {
                out->verts[2 * (size_t)e] = v;
                out->verts[2 * (size_t)e + 1] = ent[i].hi;
                out->first[e++] = i;
            }
            out->he[i] = ent[i].he;
            out->he_edge[ent[i].he] = e - 1;
        }
    }
    out->first[e] = (uint32_t)H;
    out->edge_count = e;
    bake_free(start);
    bake_free(ent);
    return BAKE_OK;
}

/* The corner of half-edge h that sits on welded vertex x. */
static uint32_t he_corner_at(const uint32_t *indices, const bake_weld *w, uint32_t h, uint32_t x)
{
    uint32_t t = h / 3, k = h % 3;
    return w->remap[indices[3 * (size_t)t + k]] == x ? h : 3 * t + (k + 1) % 3;
}

bake_result bake_vertex_fans(const uint32_t *indices, const bake_weld *w, const bake_edges *E,
                             uint32_t *fans)
{
    if (!w || !E || !fans)
        return BAKE_ERR_ARGUMENT;
    const size_t C = (size_t)E->triangle_count * 3;
    uint32_t *parent = bake_malloc(bake_mul_size(C, sizeof *parent));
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
                fans[x] -= (uint32_t)bake_uf_union(parent, c0,
                                                   he_corner_at(indices, w, E->he[i], x));
        }
    }
    bake_free(parent);
    return BAKE_OK;
}

bake_result bake_components(const uint32_t *indices, uint32_t T, const bake_weld *w,
                            const uint8_t *skip, uint32_t *component, uint32_t *count)
{
    if (!w || !count || (T && !indices))
        return BAKE_ERR_ARGUMENT;
    const uint32_t W = w->welded_count;
    uint32_t *parent = bake_malloc(bake_mul_size(W, sizeof *parent));
    uint32_t *label = bake_malloc(bake_mul_size(W, sizeof *label));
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
        bake_uf_union(parent, a, b);
        bake_uf_union(parent, b, c);
    }
    uint32_t n = 0;
    for (uint32_t t = 0; t < T; t++) {
        if (skip && skip[t]) {
            if (component)
                component[t] = UINT32_MAX;
            continue;
        }
        uint32_t r = bake_uf_find(parent, w->remap[indices[3 * (size_t)t]]);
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
