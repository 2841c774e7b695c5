/* weld.c — vertex welding: exact (hash of the key's bits) or within an epsilon
 * (uniform grid of epsilon-sized cells). Both are one pass in vertex order
 * over open-addressing tables in flat arrays. */
#include "topology.h"

#include <math.h>
#include <string.h>

#define WELD_MAX_DIM 8

static uint32_t float_key(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u == 0x80000000u ? 0u : u; /* -0 welds with +0 */
}

static uint64_t mix64(uint64_t h)
{
    /* splitmix64 finaliser: good avalanche for bit patterns of floats */
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
    return h;
}

static size_t table_capacity(uint32_t n)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)n)
        cap <<= 1;
    return cap;
}

static bake_result weld_alloc(bake_weld *w, uint32_t n)
{
    memset(w, 0, sizeof *w);
    w->vertex_count = n;
    w->remap = bake_malloc(bake_mul_size(n, sizeof *w->remap));
    w->first = bake_malloc(bake_mul_size(n, sizeof *w->first));
    if (!w->remap || !w->first) {
        bake_weld_free(w);
        return BAKE_ERR_NOMEM;
    }
    return BAKE_OK;
}

static void weld_shrink(bake_weld *w)
{
    uint32_t *f = bake_realloc(w->first, bake_mul_size(w->welded_count, sizeof *f));
    if (f)
        w->first = f;
}

void bake_weld_free(bake_weld *w)
{
    if (!w)
        return;
    bake_free(w->remap);
    bake_free(w->first);
    memset(w, 0, sizeof *w);
}

static void load_key(uint32_t *k, uint32_t v, const float *a, unsigned ad, const float *b,
                     unsigned bd)
{
    for (unsigned i = 0; i < ad; i++)
        k[i] = float_key(a[(size_t)v * ad + i]);
    for (unsigned i = 0; i < bd; i++)
        k[ad + i] = float_key(b[(size_t)v * bd + i]);
}

bake_result bake_weld_exact(uint32_t n, const float *a, unsigned ad, const float *b, unsigned bd,
                            bake_weld *out)
{
    if (!out || !a || ad == 0 || ad + bd > WELD_MAX_DIM || (bd && !b))
        return BAKE_ERR_ARGUMENT;
    if (weld_alloc(out, n) != BAKE_OK)
        return BAKE_ERR_NOMEM;
    const unsigned dim = ad + bd;
    size_t cap = table_capacity(n);
    /* slot: high 32 bits a hash tag (saves most key compares), low 32 bits vertex + 1 */
    uint64_t *slots = bake_calloc(cap, sizeof *slots);
    if (!slots) {
        bake_weld_free(out);
        return BAKE_ERR_NOMEM;
    }
    const size_t mask = cap - 1;
    uint32_t key[WELD_MAX_DIM], other[WELD_MAX_DIM];
    uint32_t count = 0;
    /* Hashes are computed a batch ahead and their slots prefetched: the
     * table is far larger than the caches and each probe would otherwise
     * wait for memory. */
    enum { BATCH = 16 };
    uint64_t hb[BATCH];
    for (uint32_t v0 = 0; v0 < n; v0 += BATCH) {
        uint32_t nb = n - v0 < BATCH ? n - v0 : BATCH;
        for (uint32_t i = 0; i < nb; i++) {
            load_key(key, v0 + i, a, ad, b, bd);
            uint64_t h = 0x243f6a8885a308d3ull;
            for (unsigned k = 0; k < dim; k++)
                h = mix64(h ^ key[k]);
            hb[i] = h;
#if defined(__GNUC__)
            __builtin_prefetch(&slots[(size_t)h & mask]);
#endif
        }
        for (uint32_t i = 0; i < nb; i++) {
            uint32_t v = v0 + i;
            uint64_t h = hb[i];
            load_key(key, v, a, ad, b, bd);
            uint32_t tag = (uint32_t)(h >> 32);
            size_t s = (size_t)h & mask;
            for (;;) {
                uint64_t e = slots[s];
                if (e == 0) {
                    slots[s] = ((uint64_t)tag << 32) | (uint64_t)(v + 1u);
                    out->first[count] = v;
                    out->remap[v] = count++;
                    break;
                }
                if ((uint32_t)(e >> 32) == tag) {
                    uint32_t u = (uint32_t)e - 1u;
                    load_key(other, u, a, ad, b, bd);
                    if (memcmp(key, other, dim * sizeof *key) == 0) {
                        out->remap[v] = out->remap[u];
                        break;
                    }
                }
                s = (s + 1) & mask;
            }
        }
    }
    bake_free(slots);
    out->welded_count = count;
    weld_shrink(out);
    return BAKE_OK;
}

/* Epsilon weld: a grid of epsilon cells; a point within epsilon of p lies in
 * one of the 27 cells around p's cell. Each cell lists the welded vertices
 * (by their first vertex) that started in it. */
typedef struct weld_cell {
    int64_t x, y, z;
    uint32_t head; /* welded id + 1 of the list's first entry; 0 = empty slot */
} weld_cell;

static int64_t cell_coord(double x, double inv)
{
    double c = floor(x * inv);
    const double lim = 4.0e18; /* absurd magnitudes share the outermost cells */
    if (c > lim)
        c = lim;
    if (c < -lim)
        c = -lim;
    return (int64_t)c;
}

static size_t cell_hash(int64_t x, int64_t y, int64_t z)
{
    uint64_t h = mix64((uint64_t)x ^ 0x9e3779b97f4a7c15ull);
    h = mix64(h ^ (uint64_t)y);
    return (size_t)mix64(h ^ (uint64_t)z);
}

static weld_cell *cell_find(weld_cell *cells, size_t mask, int64_t x, int64_t y, int64_t z,
                            int insert)
{
    size_t s = cell_hash(x, y, z) & mask;
    for (;;) {
        weld_cell *c = &cells[s];
        if (c->head == 0) {
            if (!insert)
                return NULL;
            c->x = x;
            c->y = y;
            c->z = z;
            return c;
        }
        if (c->x == x && c->y == y && c->z == z)
            return c;
        s = (s + 1) & mask;
    }
}

bake_result bake_weld_positions(const float *p, uint32_t n, double epsilon, bake_weld *out)
{
    if (!(epsilon > 0))
        return bake_weld_exact(n, p, 3, NULL, 0, out);
    if (!out || !p || !isfinite(epsilon))
        return BAKE_ERR_ARGUMENT;
    if (weld_alloc(out, n) != BAKE_OK)
        return BAKE_ERR_NOMEM;
    size_t cap = table_capacity(n);
    weld_cell *cells = bake_calloc(cap, sizeof *cells);
    uint32_t *next = bake_malloc(bake_mul_size(n, sizeof *next)); /* per welded id */
    if (!cells || !next) {
        bake_free(cells);
        bake_free(next);
        bake_weld_free(out);
        return BAKE_ERR_NOMEM;
    }
    const size_t mask = cap - 1;
    const double inv = 1.0 / epsilon, eps2 = epsilon * epsilon;
    uint32_t count = 0;
    for (uint32_t v = 0; v < n; v++) {
        const float *q = &p[3 * (size_t)v];
        if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2])) {
            out->first[count] = v;
            out->remap[v] = count++;
            continue;
        }
        int64_t cx = cell_coord(q[0], inv), cy = cell_coord(q[1], inv), cz = cell_coord(q[2], inv);
        uint32_t best = UINT32_MAX;
        for (int dz = -1; dz <= 1; dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    weld_cell *c = cell_find(cells, mask, cx + dx, cy + dy, cz + dz, 0);
                    for (uint32_t id = c ? c->head : 0; id != 0; id = next[id - 1]) {
                        if (id - 1 >= best)
                            continue;
                        const float *r = &p[3 * (size_t)out->first[id - 1]];
                        double ex = (double)q[0] - r[0], ey = (double)q[1] - r[1],
                               ez = (double)q[2] - r[2];
                        if (ex * ex + ey * ey + ez * ez <= eps2)
                            best = id - 1;
                    }
                }
        if (best != UINT32_MAX) {
            out->remap[v] = best;
            continue;
        }
        weld_cell *c = cell_find(cells, mask, cx, cy, cz, 1);
        out->first[count] = v;
        next[count] = c->head;
        c->head = count + 1;
        out->remap[v] = count++;
    }
    bake_free(cells);
    bake_free(next);
    out->welded_count = count;
    weld_shrink(out);
    return BAKE_OK;
}
