/* seen_set.c — the (device, inode) set of seen_set.h. */
#include "seen_set.h"

#include <stdint.h>
#include <stdlib.h>

static size_t slot_of(dev_t dev, ino_t ino, size_t mask)
{
    uint64_t h = (uint64_t)ino * 0x9E3779B97F4A7C15ull ^ ((uint64_t)dev + 0x632BE59BD9B4E019ull);
    h ^= h >> 31; /* splitmix64's finaliser: consecutive inodes spread over the table */
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return (size_t)h & mask;
}

/* Linear probing from (dev, ino)'s slot: the slot holding it or the free one it goes in. */
static seen_slot *find(seen_set *s, dev_t dev, ino_t ino)
{
    const size_t mask = s->cap - 1;
    for (size_t i = slot_of(dev, ino, mask);; i = (i + 1) & mask) {
        s->probes++;
        seen_slot *x = &s->slots[i];
        if (!x->used || (x->dev == dev && x->ino == ino))
            return x; /* the table is never full: a free slot ends every probe */
    }
}

static int grow(seen_set *s)
{
    const size_t cap = s->cap ? 2 * s->cap : 64;
    seen_slot *old = s->slots;
    const size_t old_cap = s->cap;
    s->slots = calloc(cap, sizeof *s->slots);
    if (!s->slots) {
        s->slots = old;
        return -1;
    }
    s->cap = cap;
    for (size_t i = 0; i < old_cap; i++)
        if (old[i].used)
            *find(s, old[i].dev, old[i].ino) = old[i];
    free(old);
    return 0;
}

int seen_set_add(seen_set *s, dev_t dev, ino_t ino)
{
    if (2 * (s->count + 1) > s->cap && grow(s) != 0)
        return -1;
    seen_slot *x = find(s, dev, ino);
    if (x->used)
        return 1;
    x->dev = dev;
    x->ino = ino;
    x->used = 1;
    s->count++;
    return 0;
}

void seen_set_free(seen_set *s)
{
    free(s->slots);
    s->slots = NULL;
    s->cap = s->count = s->probes = 0;
}
