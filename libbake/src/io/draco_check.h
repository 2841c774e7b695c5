/* draco_check.h — the counts a Draco stream declares, checked against its size before
 * the Draco bridge (dracomesh.h) decodes it (draco_check.c). Internal to libbake. */
#ifndef BAKE_DRACO_CHECK_H
#define BAKE_DRACO_CHECK_H

#include "bake/mesh.h"

#include <stddef.h>

/* The counts the stream's connectivity header declares, checked against its size before
 * Draco reserves memory from them (BAKE_ERR_FORMAT naming the count). import_draco.c runs
 * it before bake__dracomesh_decode, gltf_primitive.c before bake__gltf_draco_decode. */
bake_result bake__draco_check_counts(const char *name, const void *data, size_t size, bake_error *err);

#endif
