/* alloc_large.h — big arrays with a transparent-huge-page hint (alloc_large.c). */
#ifndef BAKE_ALLOC_LARGE_H
#define BAKE_ALLOC_LARGE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* count * size bytes (overflow-checked: NULL), in whole huge pages on Linux from 4 MiB on;
 * free with bake_free, grow with bake_realloc. */
void *bake_alloc_large(size_t count, size_t size);
/* Asks for transparent huge pages on the 2 MiB-aligned interior of p's bytes
 * when they are at least 4 MiB (alloc_large.c says why); returns p. */
void *bake_huge_hint(void *p, size_t bytes);

#ifdef __cplusplus
}
#endif
#endif
