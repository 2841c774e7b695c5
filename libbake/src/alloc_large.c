/* alloc_large.c — big scratch and output arrays, in transparent huge pages where Linux gives them.
 *
 * The bake stages touch tens of megabytes of fresh memory per call. Measured on
 * the project's build machine (a VM), first-touching memory in 4 KiB pages costs
 * about 3.5 ms per MiB (100 MiB: ~350 ms) and in 2 MiB pages about 0.2 ms per
 * MiB, which for tangents on a 1M-triangle mesh is most of the time. So on
 * Linux a block of 4 MiB or more is 2 MiB-aligned and a whole number of 2 MiB
 * pages long, and marked for huge pages (madvise(MADV_HUGEPAGE), a hint the
 * kernel may ignore). Marking only the aligned interior of a malloc'ed block
 * left up to 2 MiB at each end in small pages: about 1200 page faults per
 * tangents call on a 1M-triangle mesh, against under 200 now. The memory comes
 * from aligned_alloc (else bake_malloc) and is freed with bake_free and grown
 * with bake_realloc like any other.
 */
#define _DEFAULT_SOURCE /* madvise under -std=c11 */

#include "tangents_internal.h"

#include <stdint.h>
#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

void *bake_alloc_large(size_t count, size_t size)
{
    size_t bytes = bake_mul_size(count, size);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes != SIZE_MAX && bytes >= 2 * huge && bytes <= SIZE_MAX - huge) {
        /* Whole huge pages: aligned at both ends, so no part of the block is
         * left to 4 KiB pages (a block merely marked on its aligned interior
         * keeps up to 2 MiB at each end in small pages). aligned_alloc's
         * memory is bake_free'd (free) and bake_realloc'ed like malloc's. */
        size_t rounded = (bytes + huge - 1) & ~(huge - 1);
        void *p = aligned_alloc(huge, rounded);
        if (p)
            (void)madvise(p, rounded, MADV_HUGEPAGE); /* only a hint */
        return p;
    }
#endif
    return bake_malloc(bytes);
}
