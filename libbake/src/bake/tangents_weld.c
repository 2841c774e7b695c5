/* tangents_weld.c — vertices whose attributes are bitwise identical get one representative.
 *
 * Open addressing over a power-of-two table of vertex ids; vertices are
 * inserted in index order, so the representative is always the lowest index
 * (deterministic, independent of the hash).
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
    /* load factor <= 1/2; a slot holds vertex + 1 (0: empty) and the hash's
     * high 32 bits, so most mismatches are seen without reading the other
     * vertex's attributes */
    uint64_t cap = 16;
    while (cap < 2ull * vertex_count)
        cap <<= 1;
    uint64_t *table = bake_alloc_large((size_t)cap, sizeof *table);
    if (!table)
        return BAKE_ERR_NOMEM;
    memset(table, 0, (size_t)cap * sizeof *table);
    const uint64_t mask = cap - 1;
    uint32_t keys[32][MAX_KEY_WORDS], other[MAX_KEY_WORDS];
    /* Hash a batch ahead and prefetch its slots: the table is far bigger than
     * the caches, so each insert would otherwise wait for one miss. */
    enum { BATCH = sizeof keys / sizeof keys[0] };
    uint64_t hashes[BATCH];
    for (uint32_t base = 0; base < vertex_count; base += BATCH) {
        uint32_t n = vertex_count - base < BATCH ? vertex_count - base : BATCH;
        for (uint32_t k = 0; k < n; k++) {
            key_words(attrs, attr_count, canon_zero, base + k, keys[k]);
            hashes[k] = hash_words(keys[k], words);
            __builtin_prefetch(&table[hashes[k] & mask]);
        }
        for (uint32_t k = 0; k < n; k++) {
            const uint32_t v = base + k;
            const uint64_t tag = hashes[k] >> 32;
            const uint32_t *key = keys[k];
            uint64_t slot = hashes[k] & mask;
            for (;;) {
                uint64_t e = table[slot];
                if (e == 0) {
                    table[slot] = (tag << 32) | ((uint64_t)v + 1);
                    rep[v] = v;
                    break;
                }
                if ((e >> 32) == tag) {
                    uint32_t u = (uint32_t)(e & 0xffffffffu) - 1;
                    key_words(attrs, attr_count, canon_zero, u, other);
                    if (memcmp(key, other, words * sizeof *key) == 0) {
                        rep[v] = u;
                        break;
                    }
                }
                slot = (slot + 1) & mask;
            }
        }
    }
    bake_free(table);
    return BAKE_OK;
}
