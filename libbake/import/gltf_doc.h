/* gltf_doc.h — the plain C view of a parsed glTF 2.0 document.
 *
 * gltf_bridge.cpp fills it from a tinygltf::Model and import_gltf.c reads it.
 * Nothing here is checked: every index and size is copied as the file wrote
 * it (-1 where the file has none), so the C side checks everything it uses.
 * Pointers point into the model the bridge keeps alive until
 * bake__gltf_doc_free().
 *
 * Draco (KHR_draco_mesh_compression) is not decoded by tinygltf: its 2.7
 * decoder trusts the file's indices and attribute ids (see gltf_bridge.cpp).
 * import_gltf.c finds the extension in the JSON, checks it and decodes the
 * compressed bufferView with bake__gltf_draco_decode().
 */
#ifndef BAKE_GLTF_DOC_H
#define BAKE_GLTF_DOC_H

#include "bake/mesh.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* glTF enums (glTF 2.0 §5: accessor.componentType, primitive.mode). */
enum {
    BAKE_GLTF_BYTE = 5120,
    BAKE_GLTF_UNSIGNED_BYTE = 5121,
    BAKE_GLTF_SHORT = 5122,
    BAKE_GLTF_UNSIGNED_SHORT = 5123,
    BAKE_GLTF_UNSIGNED_INT = 5125,
    BAKE_GLTF_FLOAT = 5126
};
enum {
    BAKE_GLTF_POINTS = 0,
    BAKE_GLTF_LINES = 1,
    BAKE_GLTF_LINE_LOOP = 2,
    BAKE_GLTF_LINE_STRIP = 3,
    BAKE_GLTF_TRIANGLES = 4,
    BAKE_GLTF_TRIANGLE_STRIP = 5,
    BAKE_GLTF_TRIANGLE_FAN = 6
};

typedef struct bake__gltf_buffer {
    const uint8_t *data;
    size_t size;
    const char *uri;         /* as written: a file or a data: URI; a GLB BIN chunk's is the
                              * pre-pass's GLTF_GLB_BIN_URI (gltf_internal.h) */
} bake__gltf_buffer;

typedef struct bake__gltf_view {
    int64_t buffer;
    uint64_t offset, length;
    uint64_t stride; /* 0: not defined (tightly packed) */
} bake__gltf_view;

typedef struct bake__gltf_accessor {
    int64_t view;            /* -1: no bufferView (all zeros, sparse may override) */
    uint64_t offset;
    int64_t component_type;  /* BAKE_GLTF_* */
    uint32_t components;     /* 1 SCALAR, 2 VEC2, 3 VEC3, 4 VEC4, 4/9/16 for MAT2/3/4 */
    int is_matrix;
    int normalized;
    uint64_t count;
    int sparse;
    int64_t sparse_count;
    int64_t sparse_indices_view, sparse_indices_offset, sparse_indices_type;
    int64_t sparse_values_view, sparse_values_offset;
} bake__gltf_accessor;

typedef struct bake__gltf_attribute {
    const char *name;        /* "POSITION", "TEXCOORD_0", ... */
    int64_t accessor;
} bake__gltf_attribute;

typedef struct bake__gltf_primitive {
    const bake__gltf_attribute *attributes;
    uint32_t attribute_count;
    int64_t indices;         /* accessor, or -1 */
    int64_t material;        /* or -1 */
    int64_t mode;
    uint32_t target_count;   /* morph targets (not read) */
} bake__gltf_primitive;

typedef struct bake__gltf_mesh {
    const char *name;
    const bake__gltf_primitive *primitives;
    uint32_t primitive_count;
} bake__gltf_mesh;

typedef struct bake__gltf_node {
    int64_t mesh, skin;
    const int *children;
    uint32_t child_count;
    const double *matrix, *translation, *rotation, *scale;
    uint32_t matrix_len, translation_len, rotation_len, scale_len; /* 0 when absent */
} bake__gltf_node;

typedef struct bake__gltf_skin {
    int64_t inverse_bind_matrices; /* accessor, or -1 (identity matrices) */
    const int *joints;       /* node indices */
    uint32_t joint_count;
} bake__gltf_skin;

typedef struct bake__gltf_anim_channel {
    int64_t sampler;
    int64_t target_node;     /* -1 when absent */
    const char *path;        /* "translation", "rotation", "scale", "weights", ... */
} bake__gltf_anim_channel;

typedef struct bake__gltf_anim_sampler {
    int64_t input, output;   /* accessors */
    const char *interpolation; /* "LINEAR", "STEP", "CUBICSPLINE" (tinygltf's default LINEAR) */
} bake__gltf_anim_sampler;

typedef struct bake__gltf_animation {
    const char *name;
    const bake__gltf_anim_channel *channels;
    uint32_t channel_count;
    const bake__gltf_anim_sampler *samplers;
    uint32_t sampler_count;
} bake__gltf_animation;

typedef struct bake__gltf_scene {
    const int *nodes;
    uint32_t node_count;
} bake__gltf_scene;

typedef struct bake__gltf_material {
    const char *name;
    const double *base_color;
    uint32_t base_color_len;
    int64_t base_color_texture; /* texture index, or -1 */
    int64_t base_color_texcoord;
} bake__gltf_material;

typedef struct bake__gltf_image {
    const char *uri;         /* as written; "" when the image is in a bufferView */
    const char *name;
    const char *mime_type;
    int64_t view;            /* -1 unless stored in a bufferView */
    const uint8_t *bytes;    /* a data: URI's decoded bytes, or NULL */
    size_t size;
} bake__gltf_image;

typedef struct bake__gltf_doc {
    const bake__gltf_buffer *buffers;
    uint32_t buffer_count;
    const bake__gltf_view *views;
    uint32_t view_count;
    const bake__gltf_accessor *accessors;
    uint32_t accessor_count;
    const bake__gltf_mesh *meshes;
    uint32_t mesh_count;
    const bake__gltf_node *nodes;
    uint32_t node_count;
    const bake__gltf_scene *scenes;
    uint32_t scene_count;
    const bake__gltf_skin *skins;
    uint32_t skin_count;
    const bake__gltf_animation *animations;
    uint32_t animation_count;
    int64_t default_scene;   /* -1 when the file names none */
    const bake__gltf_material *materials;
    uint32_t material_count;
    const int64_t *texture_sources; /* texture i -> image index, or -1 */
    uint32_t texture_count;
    const bake__gltf_image *images;
    uint32_t image_count;
    const char *const *extensions_used;
    uint32_t extensions_used_count;
    const char *const *extensions_required;
    uint32_t extensions_required_count;
    void *impl_;             /* the bridge's model */
} bake__gltf_doc;

/* Reads the external file a buffer's uri names (uri as tinygltf decoded
 * it); fills *data and *size, or err. The bytes stay the caller's: valid
 * until bake__gltf_doc_load returns (the model keeps a copy). */
typedef bake_result (*bake__gltf_read_fn)(void *user, const char *uri, const uint8_t **data,
                                         size_t *size, bake_error *err);

/* Parses glTF JSON (binary = 0) or a GLB container (binary = 1) held in
 * memory; external buffers are read only through read (tinygltf's own file
 * access is replaced). External images are not read (the C side does that);
 * data: URI images come back undecoded. name is used in messages. */
bake_result bake__gltf_doc_load(const uint8_t *bytes, size_t size, int binary,
                               bake__gltf_read_fn read, void *read_user, const char *name,
                               bake__gltf_doc **out, bake_error *err);
void bake__gltf_doc_free(bake__gltf_doc *doc);

/* One decoded Draco attribute, converted to float (normalized integers map to
 * [0,1] / [-1,1] as Draco's ConvertValue does). */
typedef struct bake__gltf_draco_attribute {
    uint32_t unique_id;
    uint32_t components;
    float *values;           /* components * point_count, bake__malloc'ed */
} bake__gltf_draco_attribute;

typedef struct bake__gltf_draco_mesh {
    uint32_t point_count;
    uint32_t face_count;
    uint32_t *faces;         /* 3 * face_count, bake__malloc'ed */
    uint32_t attribute_count;
    bake__gltf_draco_attribute *attributes;
} bake__gltf_draco_mesh;

/* Decodes a Draco mesh from data and converts the attributes with the given
 * unique ids (in that order) to float. Fails when the bytes are not a Draco
 * triangle mesh or an id is not in it. Free with bake__gltf_draco_mesh_free. */
bake_result bake__gltf_draco_decode(const uint8_t *data, size_t size, const uint32_t *ids,
                                   uint32_t id_count, const char *name,
                                   bake__gltf_draco_mesh *out, bake_error *err);
void bake__gltf_draco_mesh_free(bake__gltf_draco_mesh *m);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_GLTF_DOC_H */
