/* alloc.c — every allocation of the library: bake__malloc, bake__calloc, bake__realloc,
 * bake_free, the overflow-safe size product, and huge pages for large blocks.
 *
 * The import and the bake stages touch hundreds of megabytes of fresh memory
 * per call. Measured on the project's build machine (a VM), first-touching
 * memory in 4 KiB pages costs about 3.5 ms per MiB (100 MiB: ~350 ms) and in
 * 2 MiB pages about 0.2 ms per MiB: page faults were most of the tangent stage
 * and of `furbake validate` on a 1M-triangle GLB (1.1 s, against 0.4-0.6 s
 * with every large block on huge pages). Two ways in, on Linux, both for blocks
 * of 4 MiB or more (madvise(MADV_HUGEPAGE), a hint the kernel may ignore):
 *   bake__alloc_large  whole huge pages: 2 MiB-aligned, a whole number of 2 MiB
 *                     pages long (marking only a malloc'ed block's aligned
 *                     interior left up to 2 MiB at each end in small pages:
 *                     about 1200 page faults per tangents call on a
 *                     1M-triangle mesh, against under 200 this way);
 *   bake__huge_hint    what bake__malloc, bake__calloc and bake__realloc do to
 *                     every large block: mark its aligned interior (glibc
 *                     serves such blocks with mmap, so no page is touched yet).
 * Both are freed with bake_free and grown with bake__realloc like any other.
 */
#define _DEFAULT_SOURCE /* madvise under -std=c11 */

#include "core.h"

#include <stdint.h>
#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

size_t bake__mul_size(size_t count, size_t size)
{
    if (size != 0 && count > SIZE_MAX / size)
        return SIZE_MAX;
    return count * size;
}

void *bake__malloc(size_t size) { return bake__huge_hint(malloc(size ? size : 1), size); }
void *bake__calloc(size_t count, size_t size)
{
    return bake__huge_hint(calloc(count ? count : 1, size ? size : 1), bake__mul_size(count, size));
}
void *bake__realloc(void *p, size_t size) { return bake__huge_hint(realloc(p, size ? size : 1), size); }
void bake_free(void *p) { free(p); }

void *bake__alloc_large(size_t count, size_t size)
{
    size_t bytes = bake__mul_size(count, size);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes != SIZE_MAX && bytes >= 2 * huge && bytes <= SIZE_MAX - huge) {
        size_t rounded = (bytes + huge - 1) & ~(huge - 1);
        void *p = aligned_alloc(huge, rounded);
        if (p)
            (void)madvise(p, rounded, MADV_HUGEPAGE); /* only a hint */
        return p;
    }
#endif
    return bake__malloc(bytes);
}

void *bake__huge_hint(void *p, size_t bytes)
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
