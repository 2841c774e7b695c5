/* bake/mesh.h — furbake's mesh model, result codes and errors.
 *
 * Every importer reads into one bake_mesh: split vertices (one per unique
 * combination of position, normal, tangent and UVs, as a GPU wants them),
 * triangle indices, the primitive each triangle came from, materials and the
 * decoded base colour images. Validation and the bake stages read only this.
 *
 * Ownership: a bake_mesh and everything it points to is one allocation tree,
 * freed by bake_mesh_free(). Arrays are allocated by bake_mesh_create();
 * strings and images through the bake_mesh_* setters below.
 *
 * The header compiles as C11 and as C++.
 */
#ifndef BAKE_MESH_H
#define BAKE_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "bake/api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Result codes. 0 is success; each failure has a one-line meaning. */
typedef enum bake_result {
    BAKE_OK = 0,
    BAKE_ERR_IO,          /* a file cannot be opened, read or written */
    BAKE_ERR_FORMAT,      /* the bytes are not a well-formed file of their kind */
    BAKE_ERR_DATA,        /* well-formed, but the data is inconsistent (range, size, index) */
    BAKE_ERR_UNSUPPORTED, /* valid, but uses a feature furbake does not read (e.g. line primitives) */
    BAKE_ERR_EMPTY,       /* the file holds no triangles */
    BAKE_ERR_NOMEM,       /* an allocation failed or a size would overflow */
    BAKE_ERR_ARGUMENT,    /* the caller passed an invalid argument */
    BAKE_ERR_INTERNAL,    /* a library raised an unexpected exception */
    BAKE_ERR_VALIDATION,  /* the bake refused a mesh with validation errors (see the report) */
    BAKE_RESULT_COUNT_
} bake_result;

/* The library's version, "MAJOR.MINOR.PATCH". */
BAKE_API const char *bake_version(void);

/* A stable lower-case name for a result code ("ok", "io", "format", ...). */
BAKE_API const char *bake_result_name(bake_result r);

/* A failure's code and a message naming the file and the element at fault,
 * e.g. "Duck.gltf: mesh 0 primitive 0: accessor 3 reads past the end of bufferView 1". */
#define BAKE_ERROR_MESSAGE_MAX 512
typedef struct bake_error {
    bake_result code;
    char message[BAKE_ERROR_MESSAGE_MAX];
} bake_error;

/* Progress of a long call (bake_validate, bake_asset): stage is a stable name
 * ("uv.overlap", "tangents", ...), fraction runs from 0 to 1 over the whole call
 * and never goes back. Called on the calling thread. */
typedef void (*bake_progress_fn)(void *user, const char *stage, double fraction);

/* Limits. */
#define BAKE_MAX_UV_SETS 4          /* TEXCOORD_0..3; more are ignored on import */
#define BAKE_MAX_VERTICES 0x7fffffffu /* indices are uint32; keep headroom for int math */

/* A decoded image: 8-bit RGBA, rows top to bottom, as the file stores them. */
typedef struct bake_image {
    char *uri;        /* reference as written in the source ("DuckCM.png"), or "" when embedded */
    char *name;       /* the file's name for it, or "" */
    uint32_t width;   /* 0 when the image could not be decoded (then rgba is NULL) */
    uint32_t height;
    uint8_t *rgba;    /* width * height * 4 bytes */
} bake_image;

typedef struct bake_material {
    char *name;                /* "" when unnamed */
    float base_color[4];       /* base colour factor, linear RGBA; 1,1,1,1 by default */
    int32_t base_color_image;  /* index into bake_mesh.images, or -1 */
    uint32_t base_color_uv;    /* which UV set the base colour texture reads */
} bake_material;

/* One source primitive (glTF mesh primitive, OBJ material group, ...). */
typedef struct bake_primitive {
    int32_t mesh;             /* source mesh index (glTF), or -1 */
    int32_t primitive;        /* primitive index within that mesh, or -1 */
    int32_t node;             /* glTF node that instanced it, or -1 */
    int32_t material;         /* index into bake_mesh.materials, or -1 */
    uint32_t first_triangle;  /* its triangles are [first_triangle, first_triangle + triangle_count) */
    uint32_t triangle_count;
} bake_primitive;

/* Skinning (glTF 2.0 §3.7.3) and the animation clips that move the joints. */
#define BAKE_MAX_JOINTS 65535u      /* joint indices are stored as uint16 */

/* One joint, parents before children. Its rest world matrix is
 * world(parent) * base * T * R * S (world(parent) = identity for a root joint);
 * base holds the transforms of the nodes between the parent joint (or the
 * scene root) and this joint that are not joints themselves. */
typedef struct bake_joint {
    int32_t parent;              /* index of the parent joint (< this joint's index), or -1 */
    float translation[3], rotation[4], scale[3]; /* rest local TRS; rotation x, y, z, w */
    float base[16];              /* column-major */
    float inverse_bind[16];      /* column-major: the inverse of the rest world matrix (the vertices
                                  * are in the rest pose, which so skins onto itself) */
} bake_joint;

typedef enum bake_anim_path { BAKE_ANIM_TRANSLATION = 1, BAKE_ANIM_ROTATION = 2, BAKE_ANIM_SCALE = 3 } bake_anim_path;
typedef enum bake_anim_interp { BAKE_ANIM_LINEAR = 0, BAKE_ANIM_STEP = 1, BAKE_ANIM_CUBICSPLINE = 2 } bake_anim_interp;

/* One animated property of one joint: key times (strictly increasing, >= 0)
 * and values, 3 (translation, scale) or 4 (rotation) floats per key;
 * CUBICSPLINE keys hold in-tangent, value, out-tangent (3 times as many). */
typedef struct bake_anim_channel {
    uint32_t joint;
    uint32_t path;               /* bake_anim_path */
    uint32_t interpolation;      /* bake_anim_interp */
    uint32_t key_count;
    float *times;
    float *values;
} bake_anim_channel;

typedef struct bake_anim_clip {
    char *name;                  /* "" when unnamed */
    float duration;              /* the last key time over its channels */
    uint32_t channel_count;
    bake_anim_channel *channels;
} bake_anim_clip;

typedef struct bake_skin {
    uint32_t joint_count;
    bake_joint *joints;
    uint32_t clip_count;
    bake_anim_clip *clips;
} bake_skin;

/* What a glTF import read but left out, for the bake's report. */
typedef struct bake_left_out {
    uint32_t morph_targets;      /* morph targets of instanced primitives */
    uint32_t morph_channels;     /* animation channels on morph weights */
    uint32_t other_channels;     /* animation channels on nodes that are not joints of a kept skin
                                  * (all of them when no skin is kept) */
    uint32_t clips;              /* clips with no channel left */
    uint32_t skins;              /* skins not kept (the scene's primitives are not all skinned by one skin) */
} bake_left_out;

typedef struct bake_mesh {
    char *source;               /* path it was read from (for messages), or a generator name */

    uint32_t vertex_count;
    float *positions;           /* 3 * vertex_count, world space (node transforms applied) */
    float *normals;             /* 3 * vertex_count, or NULL when the file has none */
    float *tangents;            /* 4 * vertex_count (xyz, w = handedness), or NULL */
    uint32_t uv_set_count;
    float *uv[BAKE_MAX_UV_SETS];/* 2 * vertex_count each; u right, v down (glTF convention); NaN: no UV (its primitive lacks the set) */
    /* Skinned meshes: positions, normals and tangents are the skeleton's rest
     * pose; per vertex 4 joint indices (< skin->joint_count) and their weights
     * (each in [0,1], summing to 1; unused slots weight 0). All three NULL when
     * the mesh is not skinned. */
    /* The groom's per-vertex comb (glTF _FUR_COMB; bake/groom.h): 3 * vertex_count,
     * object space like the positions, its length the lean's sine; NULL when absent. */
    float *comb;
    uint16_t *joints;           /* 4 * vertex_count */
    float *weights;             /* 4 * vertex_count */
    bake_skin *skin;
    bake_left_out left_out;

    uint32_t triangle_count;
    uint32_t *indices;          /* 3 * triangle_count, counter-clockwise front faces */
    uint32_t *triangle_primitive; /* triangle_count: index into primitives */

    uint32_t primitive_count;
    bake_primitive *primitives;
    uint32_t material_count;
    bake_material *materials;
    uint32_t image_count;
    bake_image *images;

    /* As counted by the file itself, for checks: glTF: sum of the POSITION
     * accessors' counts over the instanced primitives; OBJ/PLY/OFF/STL/DRC:
     * the file's vertex (position) count. */
    uint64_t source_vertex_count;

    /* Every other file the import read (glTF buffers and images, OBJ .mtl and
     * textures), as paths usable from the working directory: for depfiles. */
    uint32_t file_count;
    char **files;
} bake_mesh;

/* Attributes a bake_mesh_create() call allocates besides positions. */
enum {
    BAKE_MESH_NORMALS = 1u << 0,
    BAKE_MESH_TANGENTS = 1u << 1
};

/* Allocates a mesh with zeroed arrays: positions, indices and
 * triangle_primitive always; normals/tangents per flags; uv_sets UV arrays
 * (0..BAKE_MAX_UV_SETS). primitive, material and image arrays of the given
 * counts are zeroed (materials get base_color 1 and base_color_image -1).
 * source is copied. Returns NULL when out of memory or a count is too large. */
BAKE_API bake_mesh *bake_mesh_create(const char *source, uint32_t vertex_count, uint32_t triangle_count,
                            unsigned flags, uint32_t uv_sets, uint32_t primitive_count,
                            uint32_t material_count, uint32_t image_count);

/* Frees the mesh and everything it owns. NULL is a no-op. */
BAKE_API void bake_mesh_free(bake_mesh *mesh);

/* Copies s into *dst (freeing what was there). Returns BAKE_ERR_NOMEM on failure. */
BAKE_API bake_result bake_mesh_set_string(char **dst, const char *s);

/* Takes ownership of a malloc'ed RGBA8 buffer for mesh->images[i]. */
BAKE_API void bake_mesh_set_image_pixels(bake_mesh *mesh, uint32_t i, uint32_t width, uint32_t height,
                                uint8_t *rgba);

/* Frees what the library returned to you for freeing (bake_report_to_json's text, ...).
 * NULL is a no-op. */
BAKE_API void bake_free(void *p);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_MESH_H */
