/* weld.c — vertex welding, for every stage that welds: exact (a hash of the
 * key's bits: positions, position + UV, or the tangent stage's position +
 * normal + UV; bake__weld_keys is the one engine) or within an epsilon (uniform
 * grid of epsilon-sized cells). Open-addressing tables in flat arrays, vertices
 * taken in index order, so every result is deterministic.
 *
 * Exact: open addressing over a power-of-two table of vertex ids; the
 * representative is always the lowest index (independent of the hash). For
 * large meshes the hashes are computed on two threads, then each thread inserts
 * the vertices whose hash has its top bit (equal keys have equal hashes) into
 * its own half of the table: still in index order, so the result is the same. */
#include "topology.h"

#include <math.h>
#include <string.h>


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

static bake_result weld_alloc(bake__weld *w, uint32_t n)
{
    memset(w, 0, sizeof *w);
    w->vertex_count = n;
    w->remap = bake__malloc(bake__mul_size(n, sizeof *w->remap));
    w->first = bake__malloc(bake__mul_size(n, sizeof *w->first));
    if (!w->remap || !w->first) {
        bake__weld_free(w);
        return BAKE_ERR_NOMEM;
    }
    return BAKE_OK;
}

static void weld_shrink(bake__weld *w)
{
    uint32_t *f = bake__realloc(w->first, bake__mul_size(w->welded_count, sizeof *f));
    if (f)
        w->first = f;
}

void bake__weld_free(bake__weld *w)
{
    if (!w)
        return;
    bake_free(w->remap);
    bake_free(w->first);
    memset(w, 0, sizeof *w);
}

#define MAX_KEY_WORDS 16

static inline uint32_t key_words(const bake__weld_attr *attrs, uint32_t attr_count, int canon_zero,
                          uint32_t v, uint32_t *key)
{
    uint32_t n = 0;
    for (uint32_t a = 0; a < attr_count; a++) {
        const float *src = attrs[a].data + (size_t)v * attrs[a].width;
        for (uint32_t k = 0; k < attrs[a].width; k++) {
            uint32_t w;
            memcpy(&w, &src[k], sizeof w);
            if (canon_zero && w == 0x80000000u)
                w = 0;
            key[n++] = w;
        }
    }
    return n;
}

static inline uint64_t hash_words(const uint32_t *key, uint32_t n)
{
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (uint32_t i = 0; i < n; i++) {
        h ^= key[i];
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 32;
    }
    /* murmur3 finaliser: spread every input bit over the table bits */
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return h;
}

typedef struct keys_ctx {
    uint32_t vertex_count, words, attr_count;
    int canon_zero;
    const bake__weld_attr *attrs;
    uint64_t *hashes; /* per vertex */
    uint64_t *table;  /* two halves of half_mask + 1 slots */
    uint64_t half_mask;
    uint32_t *rep;
} keys_ctx;

static void hash_part(void *pc, uint32_t part)
{
    keys_ctx *x = pc;
    uint32_t key[MAX_KEY_WORDS];
    for (size_t v = bake__part_begin(x->vertex_count, part),
                ve = bake__part_end(x->vertex_count, part);
         v < ve; v++) {
        key_words(x->attrs, x->attr_count, x->canon_zero, (uint32_t)v, key);
        x->hashes[v] = hash_words(key, x->words);
    }
}

/* Part's vertices (hash top bit == part) into part's half of the table, in index order. */
static void insert_part(void *pc, uint32_t part)
{
    keys_ctx *x = pc;
    const uint64_t mask = x->half_mask;
    uint64_t *table = x->table + (size_t)part * (mask + 1);
    uint32_t key[MAX_KEY_WORDS], other[MAX_KEY_WORDS];
    /* A batch of part's vertices ahead, their slots prefetched: the table is far
     * bigger than the caches, so each insert would otherwise wait for one miss. */
    enum { BATCH = 32 };
    uint32_t batch[BATCH];
    uint32_t v = 0;
    while (v < x->vertex_count) {
        uint32_t n = 0;
        for (; v < x->vertex_count && n < BATCH; v++)
            if ((x->hashes[v] >> 63) == part) {
                batch[n++] = v;
                __builtin_prefetch(&table[x->hashes[v] & mask]);
            }
        for (uint32_t k = 0; k < n; k++) {
            const uint32_t u0 = batch[k];
            const uint64_t h = x->hashes[u0], tag = h >> 32;
            uint64_t slot = h & mask;
            int have_key = 0;
            for (;;) {
                uint64_t e = table[slot];
                if (e == 0) {
                    table[slot] = (tag << 32) | ((uint64_t)u0 + 1);
                    x->rep[u0] = u0;
                    break;
                }
                if ((e >> 32) == tag) {
                    uint32_t u = (uint32_t)(e & 0xffffffffu) - 1;
                    if (!have_key) {
                        key_words(x->attrs, x->attr_count, x->canon_zero, u0, key);
                        have_key = 1;
                    }
                    key_words(x->attrs, x->attr_count, x->canon_zero, u, other);
                    if (memcmp(key, other, x->words * sizeof *key) == 0) {
                        x->rep[u0] = u;
                        break;
                    }
                }
                slot = (slot + 1) & mask;
            }
        }
    }
}

bake_result bake__weld_keys(uint32_t vertex_count, const bake__weld_attr *attrs, uint32_t attr_count,
                           int canon_zero, uint32_t *rep)
{
    uint32_t words = 0;
    for (uint32_t a = 0; a < attr_count; a++)
        words += attrs[a].width;
    if (words == 0 || words > MAX_KEY_WORDS)
        return BAKE_ERR_ARGUMENT;
    if (vertex_count == 0)
        return BAKE_OK;
    /* each half holds up to vertex_count entries at a load factor of 1/2 when the
     * halves share them evenly; a slot holds vertex + 1 (0: empty) and the hash's
     * high 32 bits, so most mismatches are seen without reading the other
     * vertex's attributes */
    uint64_t half = 16;
    while (half <= vertex_count)
        half <<= 1;
    /* the hashes after the table in one block: whole huge pages (core/alloc.c), where the
     * hashes alone (8 bytes a vertex: under 4 MiB up to 524,288 vertices) would fault in
     * small pages, about 1000 of them at 500k vertices */
    uint64_t *table = bake__alloc_large((size_t)(2 * half) + vertex_count, sizeof *table);
    if (!table)
        return BAKE_ERR_NOMEM;
    uint64_t *hashes = table + 2 * half;
    memset(table, 0, (size_t)(2 * half) * sizeof *table);
    keys_ctx x = {vertex_count, words, attr_count, canon_zero, attrs, hashes, table, half - 1, rep};
    const int threads = vertex_count >= BAKE_THREAD_MIN ? 2 : 1;
    bake__run2(hash_part, &x, threads);
    bake__run2(insert_part, &x, threads);
    bake_free(table);
    return BAKE_OK;
}

/* rep[] into dense ids in the order of each id's first vertex (rep[v] <= v, so its id
 * is known when v is reached), in place; first[] (may be NULL) gets each id's first vertex. */
static uint32_t dense_ids(uint32_t n, uint32_t *remap, uint32_t *first)
{
    uint32_t count = 0;
    for (uint32_t v = 0; v < n; v++) {
        uint32_t rep = remap[v];
        if (rep == v) {
            if (first)
                first[count] = v;
            remap[v] = count++;
        } else {
            remap[v] = remap[rep];
        }
    }
    return count;
}

bake_result bake__weld_exact(uint32_t n, const float *a, unsigned ad, const float *b, unsigned bd,
                            bake__weld *out)
{
    if (!out || !a || ad == 0 || ad + bd > MAX_KEY_WORDS || (bd && !b))
        return BAKE_ERR_ARGUMENT;
    if (weld_alloc(out, n) != BAKE_OK)
        return BAKE_ERR_NOMEM;
    const bake__weld_attr attrs[2] = {{a, ad}, {b, bd}};
    bake_result r = bake__weld_keys(n, attrs, bd ? 2 : 1, 1, out->remap);
    if (r != BAKE_OK) {
        bake__weld_free(out);
        return r;
    }
    out->welded_count = dense_ids(n, out->remap, out->first);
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

bake_result bake__weld_positions_into(const float *p, uint32_t n, double epsilon, uint32_t *remap,
                                     uint32_t *first, uint32_t *welded_count)
{
    if (!p || !remap || !welded_count || !isfinite(epsilon))
        return BAKE_ERR_ARGUMENT;
    *welded_count = 0;
    if (!(epsilon > 0)) {
        const bake__weld_attr attr = {p, 3};
        bake_result r = bake__weld_keys(n, &attr, 1, 1, remap);
        if (r == BAKE_OK)
            *welded_count = dense_ids(n, remap, first);
        return r;
    }
    size_t cap = table_capacity(n);
    weld_cell *cells = bake__calloc(cap, sizeof *cells);
    uint32_t *next = bake__malloc(bake__mul_size(n, sizeof *next));   /* per welded id */
    uint32_t *own_first = first ? NULL : bake__malloc(bake__mul_size(n, sizeof *own_first));
    if (!cells || !next || (!first && !own_first)) {
        bake_free(cells);
        bake_free(next);
        bake_free(own_first);
        return BAKE_ERR_NOMEM;
    }
    uint32_t *fst = first ? first : own_first; /* the candidates' first vertices */
    const size_t mask = cap - 1;
    const double inv = 1.0 / epsilon, eps2 = epsilon * epsilon;
    uint32_t count = 0;
    for (uint32_t v = 0; v < n; v++) {
        const float *q = &p[3 * (size_t)v];
        if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2])) {
            fst[count] = v;
            remap[v] = count++;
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
                        const float *r = &p[3 * (size_t)fst[id - 1]];
                        double ex = (double)q[0] - r[0], ey = (double)q[1] - r[1],
                               ez = (double)q[2] - r[2];
                        if (ex * ex + ey * ey + ez * ez <= eps2)
                            best = id - 1;
                    }
                }
        if (best != UINT32_MAX) {
            remap[v] = best;
            continue;
        }
        weld_cell *c = cell_find(cells, mask, cx, cy, cz, 1);
        fst[count] = v;
        next[count] = c->head;
        c->head = count + 1;
        remap[v] = count++;
    }
    bake_free(cells);
    bake_free(next);
    bake_free(own_first);
    *welded_count = count;
    return BAKE_OK;
}

bake_result bake__weld_positions(const float *p, uint32_t n, double epsilon, bake__weld *out)
{
    if (!(epsilon > 0))
        epsilon = 0; /* exact, NaN included */
    if (!out || !p || !isfinite(epsilon))
        return BAKE_ERR_ARGUMENT;
    if (weld_alloc(out, n) != BAKE_OK)
        return BAKE_ERR_NOMEM;
    /* the engine the public block bake_arrays_weld (blocks/block_topology.c) runs too, so
     * both weld alike */
    bake_result r = n > BAKE_MAX_VERTICES ? BAKE_ERR_ARGUMENT : BAKE_OK;
    out->welded_count = 0;
    if (r == BAKE_OK && n)
        r = bake__weld_positions_into(p, n, epsilon, out->remap, out->first, &out->welded_count);
    if (r != BAKE_OK) {
        bake__weld_free(out);
        return r;
    }
    weld_shrink(out);
    return BAKE_OK;
}
