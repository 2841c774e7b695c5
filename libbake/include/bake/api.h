/* bake/api.h — BAKE_API marks the functions libfurbake_bake exports; the library
 * is built with hidden visibility, so everything else in it stays internal.
 * The header compiles as C11 and as C++. */
#ifndef BAKE_API_H
#define BAKE_API_H

#if defined(__GNUC__)
#define BAKE_API __attribute__((visibility("default")))
#else
#define BAKE_API
#endif

#endif /* BAKE_API_H */
