/* split.c — one vertex per distinct corner value (split.h). */
#include "split.h"

#include <string.h>

typedef struct slot {
    uint32_t key;  /* BAKE_SPLIT_KEEP until a corner claims the vertex */
    uint32_t next; /* the next copy of the same source vertex, or UINT32_MAX */
    uint32_t src;  /* the source vertex it copies */
} slot;

bake_result bake__split_corners(const uint32_t *indices, size_t corners, uint32_t V, uint32_t *key,
                               bake__split_same_fn same, const void *ctx, bake__split *out)
{
    memset(out, 0, sizeof *out);
    size_t cap = (size_t)V + V / 16 + 16, n = V;
    /* on huge pages (core/alloc.c): a malloc'ed block's first touch costs several times more */
    slot *s = bake__alloc_large(cap, sizeof *s);
    if (!s)
        return BAKE_ERR_NOMEM;
    for (uint32_t v = 0; v < V; v++)
        s[v] = (slot){BAKE_SPLIT_KEEP, UINT32_MAX, v};
    for (size_t c = 0; c < corners; c++) {
        uint32_t v = indices[c], k = key[c];
        if (k == BAKE_SPLIT_KEEP) {
            key[c] = v;
            continue;
        }
        if (s[v].key == BAKE_SPLIT_KEEP) {
            s[v].key = k;
            key[c] = v;
            continue;
        }
        uint32_t u = v;
        while (s[u].key != k && !same(ctx, s[u].key, k)) {
            if (s[u].next != UINT32_MAX) {
                u = s[u].next;
                continue;
            }
            if (n >= BAKE_MAX_VERTICES) {
                bake_free(s);
                return BAKE_ERR_DATA;
            }
            if (n == cap) {
                size_t ncap = cap + cap / 2;
                slot *p = bake__realloc(s, bake__mul_size(ncap, sizeof *p));
                if (!p) {
                    bake_free(s);
                    return BAKE_ERR_NOMEM;
                }
                s = p;
                cap = ncap;
            }
            s[n] = (slot){k, UINT32_MAX, v};
            s[u].next = (uint32_t)n;
            u = (uint32_t)n++;
            break;
        }
        key[c] = u;
    }
    const uint32_t NV = (uint32_t)n;
    out->src = NV > V ? bake__malloc(bake__mul_size(NV - V, sizeof *out->src)) : NULL;
    if (NV > V && !out->src) {
        bake_free(s);
        return BAKE_ERR_NOMEM;
    }
    for (uint32_t k = V; k < NV; k++)
        out->src[k - V] = s[k].src;
    /* The keys packed in place at the front of the slots (word k lies in slot k / 3 <= k,
     * read before it is written), which become vertex_key: no fresh block to fault in. */
    uint32_t *key_of = (uint32_t *)(void *)s;
    for (uint32_t k = 0; k < NV; k++) {
        const uint32_t kk = s[k].key;
        key_of[k] = kk;
    }
    uint32_t *shrunk = bake__realloc(key_of, bake__mul_size(NV ? NV : 1, sizeof *shrunk));
    out->vertex_key = shrunk ? shrunk : key_of;
    out->vertex_count = NV;
    return BAKE_OK;
}

void bake__split_free(bake__split *split)
{
    bake_free(split->vertex_key);
    bake_free(split->src);
    memset(split, 0, sizeof *split);
}

/* Grows a per-vertex array (NULL stays NULL) to n vertices of `bytes` each. */
static int grow(void **arr, uint32_t n, size_t bytes)
{
    if (!*arr)
        return 1;
    void *p = bake__realloc(*arr, bake__mul_size(n, bytes));
    if (!p)
        return 0;
    *arr = p;
    return 1;
}

bake_result bake__mesh_append_copies(bake_mesh *m, const uint32_t *src, uint32_t count)
{
    if (count == 0)
        return BAKE_OK;
    const uint32_t V = m->vertex_count;
    if (count > BAKE_MAX_VERTICES - V)
        return BAKE_ERR_DATA;
    const uint32_t NV = V + count;
    typedef struct attr {
        void **arr;
        size_t bytes;
    } attr;
    attr a[6 + BAKE_MAX_UV_SETS] = {
        {(void **)&m->positions, 3 * sizeof(float)}, {(void **)&m->normals, 3 * sizeof(float)},
        {(void **)&m->tangents, 4 * sizeof(float)},  {(void **)&m->joints, 4 * sizeof(uint16_t)},
        {(void **)&m->weights, 4 * sizeof(float)},   {(void **)&m->comb, 3 * sizeof(float)},
    };
    int na = 6;
    for (uint32_t s = 0; s < m->uv_set_count && s < BAKE_MAX_UV_SETS; s++)
        a[na++] = (attr){(void **)&m->uv[s], 2 * sizeof(float)};
    for (int i = 0; i < na; i++)
        if (!grow(a[i].arr, NV, a[i].bytes))
            return BAKE_ERR_NOMEM; /* the arrays are only larger: the mesh is still valid */
    for (int i = 0; i < na; i++) {
        unsigned char *p = *a[i].arr;
        if (!p)
            continue;
        for (uint32_t k = 0; k < count; k++)
            memcpy(p + (size_t)(V + k) * a[i].bytes, p + (size_t)src[k] * a[i].bytes, a[i].bytes);
    }
    m->vertex_count = NV;
    return BAKE_OK;
}
