/* alloc_large.c — the transparent-huge-page hint every large library allocation gets.
 *
 * The import and the bake stages touch hundreds of megabytes of fresh memory
 * per call. Measured on the project's build machine (a VM), first-touching
 * memory in 4 KiB pages costs about 3.5 ms per MiB (100 MiB: ~350 ms) and in
 * 2 MiB pages about 0.2 ms per MiB: page faults were most of `furbake
 * validate` on a 1M-triangle GLB (1.1 s, against 0.5-0.7 s with every large
 * block on huge pages). So on Linux bake_malloc, bake_calloc and bake_realloc
 * ask for huge pages on a block's 2 MiB-aligned interior when it is at least
 * 4 MiB (madvise(MADV_HUGEPAGE), a hint the kernel may ignore; glibc serves
 * such blocks with mmap, so their pages are not touched yet).
 */
#define _DEFAULT_SOURCE /* madvise under -std=c11 */

#include "core.h"

#include <stdint.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

void *bake_alloc_large(size_t count, size_t size)
{
    return bake_malloc(bake_mul_size(count, size));
}

void *bake_huge_hint(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (p && bytes != SIZE_MAX && bytes >= 2 * huge) {
        uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
        uintptr_t e = ((uintptr_t)p + bytes) & ~(huge - 1);
        if (e > a)
            (void)madvise((void *)a, e - a, MADV_HUGEPAGE); /* only a hint */
    }
#else
    (void)bytes;
#endif
    return p;
}
