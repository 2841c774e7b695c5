/* alloc_large.h — big arrays with a transparent-huge-page hint (alloc_large.c). */
#ifndef BAKE_ALLOC_LARGE_H
#define BAKE_ALLOC_LARGE_H

#include <stddef.h>

/* count * size bytes (overflow-checked: NULL), in whole huge pages on Linux from 4 MiB on;
 * free with bake_free, grow with bake_realloc. */
void *bake_alloc_large(size_t count, size_t size);

#endif
