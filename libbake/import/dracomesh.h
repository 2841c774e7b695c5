/* dracomesh.h — what the Draco bridge hands to import_draco.c: a decoded
 * Draco mesh as plain arrays. Private to libbake.
 *
 * Draco's points are its own split vertices: each point has one value index per
 * attribute (PointAttribute::mapped_index), and faces are triples of point ids.
 * The bridge copies the faces, and for every attribute its values converted to
 * float (GeometryAttribute::ConvertValue, which applies the attribute's
 * normalized flag) plus each point's value index. Checks live in import_draco.c.
 */
#ifndef BAKE_DRACOMESH_H
#define BAKE_DRACOMESH_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bake__draco_attr_type {
    BAKE_DRACO_POSITION,
    BAKE_DRACO_NORMAL,
    BAKE_DRACO_COLOR,
    BAKE_DRACO_TEX_COORD,
    BAKE_DRACO_GENERIC,
    BAKE_DRACO_OTHER
} bake__draco_attr_type;

typedef struct bake__draco_attribute {
    bake__draco_attr_type type;
    uint32_t components;     /* floats per value */
    uint32_t value_count;    /* unique values (PointAttribute::size()) */
    float *values;           /* components * value_count */
    uint32_t *point_value;   /* point_count: the value index of each point */
} bake__draco_attribute;

typedef struct bake__dracomesh {
    uint32_t point_count;
    uint32_t face_count;
    uint32_t *faces;         /* 3 * face_count point ids */
    uint32_t attribute_count;
    bake__draco_attribute *attributes;
} bake__dracomesh;

/* Decodes size bytes of a .drc file (name for messages) into *out. A point
 * cloud is BAKE_ERR_UNSUPPORTED. On failure *out is empty (safe to free).
 * Draco reserves memory from the counts the stream declares: the caller checks
 * them first (io/draco_check.h). */
bake_result bake__dracomesh_decode(const char *name, const void *data, size_t size,
                                  bake__dracomesh *out, bake_error *err);

/* Frees the arrays (not the struct); zeroes it. */
void bake__dracomesh_free(bake__dracomesh *m);

#ifdef __cplusplus
}
#endif
#endif
