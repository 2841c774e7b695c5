/* alloc.h — the library's allocation, and big arrays with a transparent-huge-page hint (alloc.c). */
#ifndef BAKE_CORE_ALLOC_H
#define BAKE_CORE_ALLOC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Library allocation: everything the library owns goes through these (and bake_free). */
void *bake__malloc(size_t size);
void *bake__calloc(size_t count, size_t size);
void *bake__realloc(void *p, size_t size);
/* count * size, or SIZE_MAX when that overflows (so the allocation fails). */
size_t bake__mul_size(size_t count, size_t size);
/* count * size bytes (overflow-checked: NULL), in whole huge pages on Linux from 4 MiB on;
 * free with bake_free, grow with bake__realloc. */
void *bake__alloc_large(size_t count, size_t size);
/* Asks for transparent huge pages on the 2 MiB-aligned interior of p's bytes
 * when they are at least 4 MiB (alloc.c says why); returns p. */
void *bake__huge_hint(void *p, size_t bytes);

#ifdef __cplusplus
}
#endif
#endif
