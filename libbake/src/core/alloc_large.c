/* alloc_large.c — big scratch and output arrays, with a transparent-huge-page hint.
 *
 * The bake stages touch tens of megabytes of fresh memory per call. Measured on
 * the project's build machine (a VM), first-touching memory in 4 KiB pages costs
 * about 3.5 ms per MiB (100 MiB: ~350 ms) and in 2 MiB pages about 0.2 ms per
 * MiB, which for tangents on a 1M-triangle mesh is most of the time. So on
 * Linux we ask for huge pages on the block's 2 MiB-aligned interior
 * (madvise(MADV_HUGEPAGE), a hint the kernel may ignore). The memory still
 * comes from bake_malloc and is freed with bake_free.
 */
#define _DEFAULT_SOURCE /* madvise under -std=c11 */

#include "tangents_internal.h"

#include <stdint.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

void *bake_alloc_large(size_t count, size_t size)
{
    size_t bytes = bake_mul_size(count, size);
    void *p = bake_malloc(bytes);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (p && bytes != SIZE_MAX && bytes >= 2 * huge) {
        uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
        uintptr_t e = ((uintptr_t)p + bytes) & ~(huge - 1);
        if (e > a)
            (void)madvise((void *)a, e - a, MADV_HUGEPAGE); /* only a hint */
    }
#endif
    return p;
}
