/* alloc_large.h — big arrays with a transparent-huge-page hint (alloc_large.c). */
#ifndef BAKE_ALLOC_LARGE_H
#define BAKE_ALLOC_LARGE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* bake_malloc(count * size) (overflow-checked), hinting huge pages on Linux; free with bake_free. */
void *bake_alloc_large(size_t count, size_t size);

#ifdef __cplusplus
}
#endif
#endif
