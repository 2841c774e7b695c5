/* tangents_weld.c — vertices whose attributes are bitwise identical get one representative.
 *
 * Open addressing over a power-of-two table of vertex ids; vertices are
 * inserted in index order, so the representative is always the lowest index
 * (deterministic, independent of the hash). For large meshes the hashes are
 * computed on two threads, then each thread inserts the vertices whose hash has
 * its top bit (equal keys have equal hashes) into its own half of the table:
 * still in index order, so the result is the same.
 */
#include "tangents_internal.h"

#include <string.h>

#define MAX_KEY_WORDS 16

static inline uint32_t key_words(const bake_tangents_weld_attr *attrs, uint32_t attr_count, int canon_zero,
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

typedef struct weld_ctx {
    uint32_t vertex_count, words, attr_count;
    int canon_zero;
    const bake_tangents_weld_attr *attrs;
    uint64_t *hashes; /* per vertex */
    uint64_t *table;  /* two halves of half_mask + 1 slots */
    uint64_t half_mask;
    uint32_t *rep;
} weld_ctx;

static void hash_part(void *pc, uint32_t part)
{
    weld_ctx *x = pc;
    uint32_t key[MAX_KEY_WORDS];
    for (size_t v = bake_tangents_part_begin(x->vertex_count, part),
                ve = bake_tangents_part_end(x->vertex_count, part);
         v < ve; v++) {
        key_words(x->attrs, x->attr_count, x->canon_zero, (uint32_t)v, key);
        x->hashes[v] = hash_words(key, x->words);
    }
}

/* Part's vertices (hash top bit == part) into part's half of the table, in index order. */
static void insert_part(void *pc, uint32_t part)
{
    weld_ctx *x = pc;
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

bake_result bake_tangents_weld(uint32_t vertex_count, const bake_tangents_weld_attr *attrs,
                               uint32_t attr_count, int canon_zero, uint32_t *rep)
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
    uint64_t *table = bake_alloc_large((size_t)(2 * half), sizeof *table);
    uint64_t *hashes = bake_alloc_large(vertex_count, sizeof *hashes);
    if (!table || !hashes) {
        bake_free(table);
        bake_free(hashes);
        return BAKE_ERR_NOMEM;
    }
    memset(table, 0, (size_t)(2 * half) * sizeof *table);
    weld_ctx x = {vertex_count, words, attr_count, canon_zero, attrs, hashes, table, half - 1, rep};
    const int threads = vertex_count >= BAKE_TANGENTS_THREAD_MIN ? 2 : 1;
    bake_tangents_run2(hash_part, &x, threads);
    bake_tangents_run2(insert_part, &x, threads);
    bake_free(table);
    bake_free(hashes);
    return BAKE_OK;
}
