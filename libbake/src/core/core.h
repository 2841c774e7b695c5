/* core.h — what every part of libbake shares and its users do not see: errors,
 * allocation, and small facts about a mesh. Internal (hidden in the shared library). */
#ifndef BAKE_CORE_H
#define BAKE_CORE_H

#include "bake/mesh.h"
#include "alloc.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sets err (if not NULL) to code and a printf-formatted message, cut to the buffer as
 * fur/message.h says; returns code. */
bake_result bake__error_set(bake_error *err, bake_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Records a file the import read (see bake_mesh.files); duplicates are kept once. */
bake_result bake__mesh_add_file(bake_mesh *mesh, const char *path);
/* Frees a skin and its clips (mesh.c). NULL is a no-op. */
void bake__skin_free(bake_skin *skin);

/* The diagonal of the positions' bounding box (NaN or infinite for such positions;
 * 0 without vertices). */
double bake__mesh_diagonal(const bake_mesh *mesh);

/* Work split in two: fn(ctx, 0) on this thread and fn(ctx, 1) on a second one,
 * then both joined; with threads == 1, or when no thread can be started, both
 * run here one after the other. The parts must not depend on each other's order
 * (threads.c). Worth it from about BAKE_THREAD_MIN items on. */
#define BAKE_THREAD_MIN 65536u
typedef void (*bake__part_fn)(void *ctx, uint32_t part);
void bake__run2(bake__part_fn fn, void *ctx, int threads);

/* Part (0 or 1) of n items: [begin, end). */
static inline size_t bake__part_begin(size_t n, uint32_t part) { return part ? n / 2 : 0; }
static inline size_t bake__part_end(size_t n, uint32_t part) { return part ? n : n / 2; }

#ifdef __cplusplus
}
#endif
#endif /* BAKE_CORE_H */
