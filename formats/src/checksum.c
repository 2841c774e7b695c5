/* checksum.c — XXH64 for the .fur format, from Debian's xxHash header compiled
 * inline: formats/ links nothing but libc. */
#include "fur_internal.h"

#define XXH_INLINE_ALL
#include <xxhash.h>

_Static_assert(sizeof(XXH64_state_t) <= sizeof(((fur_hasher *)0)->state), "hasher state fits");

uint64_t fur_checksum(const void *data, size_t size) { return XXH64(data, size, 0); }

void fur_hasher_reset(fur_hasher *h) { XXH64_reset((XXH64_state_t *)(void *)h->state, 0); }

void fur_hasher_update(fur_hasher *h, const void *data, size_t size)
{
    XXH64_update((XXH64_state_t *)(void *)h->state, data, size);
}

uint64_t fur_hasher_digest(const fur_hasher *h)
{
    return XXH64_digest((const XXH64_state_t *)(const void *)h->state);
}
