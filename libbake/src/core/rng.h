/* rng.h — a counter-based random stream (private).
 *
 * Each draw is a pure function of (seed, stream, counter): SplitMix64's
 * output mix (Steele, Lea, Flood, "Fast Splittable Pseudorandom Number
 * Generators", OOPSLA 2014; the mix constants are Stafford's "Mix13") applied
 * to key + counter * golden gamma. A bake stage gives every work item (a
 * triangle) its own stream, so results never depend on the order or the
 * thread in which the items are processed.
 */
#ifndef BAKE_RNG_H
#define BAKE_RNG_H

#include <stdint.h>

#define BAKE_RNG_GAMMA 0x9e3779b97f4a7c15ull

static inline uint64_t bake__mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

typedef struct bake__rng {
    uint64_t key;
    uint64_t counter;
} bake__rng;

/* The stream of work item `stream` under `seed`. */
static inline bake__rng bake__rng_stream(uint64_t seed, uint64_t stream)
{
    bake__rng r;
    r.key = bake__mix64(seed ^ bake__mix64(stream + BAKE_RNG_GAMMA));
    r.counter = 0;
    return r;
}

static inline uint64_t bake__rng_next(bake__rng *r)
{
    r->counter++;
    return bake__mix64(r->key + r->counter * BAKE_RNG_GAMMA);
}

/* Uniform in [0, 1), 53 bits. */
static inline double bake__rng_unit(bake__rng *r)
{
    return (double)(bake__rng_next(r) >> 11) * 0x1.0p-53;
}

#endif
