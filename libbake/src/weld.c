/* weld.c — vertices whose attributes are bitwise identical get one representative.
 *
 * Open addressing over a power-of-two table of vertex ids; vertices are
 * inserted in index order, so the representative is always the lowest index
 * (deterministic, independent of the hash).
 */
#include "tangents_internal.h"

#include <string.h>

#define MAX_KEY_WORDS 16

static inline uint32_t key_words(const bake_weld_attr *attrs, uint32_t attr_count, int canon_zero,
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

bake_result bake_weld_vertices(uint32_t vertex_count, const bake_weld_attr *attrs,
                               uint32_t attr_count, int canon_zero, uint32_t *rep)
{
    uint32_t words = 0;
    for (uint32_t a = 0; a < attr_count; a++)
        words += attrs[a].width;
    if (words == 0 || words > MAX_KEY_WORDS)
        return BAKE_ERR_ARGUMENT;
    if (vertex_count == 0)
        return BAKE_OK;
    /* load factor <= 1/2 */
    uint64_t cap = 16;
    while (cap < 2ull * vertex_count)
        cap <<= 1;
    uint32_t *table = bake_alloc_large((size_t)cap, sizeof *table);
    if (!table)
        return BAKE_ERR_NOMEM;
    memset(table, 0xff, (size_t)cap * sizeof *table); /* UINT32_MAX: empty */
    const uint64_t mask = cap - 1;
    uint32_t key[MAX_KEY_WORDS], other[MAX_KEY_WORDS];
    for (uint32_t v = 0; v < vertex_count; v++) {
        key_words(attrs, attr_count, canon_zero, v, key);
        uint64_t slot = hash_words(key, words) & mask;
        for (;;) {
            uint32_t u = table[slot];
            if (u == UINT32_MAX) {
                table[slot] = v;
                rep[v] = v;
                break;
            }
            key_words(attrs, attr_count, canon_zero, u, other);
            if (memcmp(key, other, words * sizeof *key) == 0) {
                rep[v] = u;
                break;
            }
            slot = (slot + 1) & mask;
        }
    }
    bake_free(table);
    return BAKE_OK;
}
