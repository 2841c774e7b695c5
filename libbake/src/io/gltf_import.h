/* gltf_import.h — the parts of the glTF importer, one job per file, and what
 * they share: the import context, the primitive plans, the limits.
 *   gltf_accessor.c   accessors and bufferViews: checked, then read
 *   gltf_transform.c  node transforms, and what they do to normals and tangents
 *   gltf_scene.c      primitive plans and the scene walk that instances them
 *   gltf_skin.c       skins: the skeleton's rest pose, joint order, skinning
 *   gltf_clip.c       animation clips on the kept skin's joints
 *   gltf_primitive.c  reading one primitive instance into the mesh
 *   gltf_material.c   materials and images
 *   import_gltf.c     the importer: container, document, and the steps in order
 * Private to libbake/src/io. */
#ifndef BAKE_GLTF_IMPORT_H
#define BAKE_GLTF_IMPORT_H

#include "gltf_internal.h"
#include "resolve.h"

#include <stddef.h>
#include <stdint.h>

/* Output limits: a file's accessors are bounded by its bytes, but accessors
 * without a bufferView (zeros) and node instancing are not; these keep a small
 * hostile file from asking for gigabytes. */
#define GLTF_MAX_OUT_VERTICES (1u << 26)
#define GLTF_MAX_OUT_TRIANGLES (1u << 26)
#define GLTF_MAX_INSTANCES (1u << 20)
#define GLTF_MAX_NODE_DEPTH 512

typedef enum sem { SEM_POSITION, SEM_NORMAL, SEM_TANGENT, SEM_TEXCOORD, SEM_INDICES, SEM_JOINTS, SEM_WEIGHTS,
                  SEM_COMB } sem;

/* JOINTS_n / WEIGHTS_n sets read per vertex (folded to the strongest 4 influences). */
#define GLTF_MAX_JOINT_SETS 4
/* Keys of one animation sampler, and animation data in all. */
#define GLTF_MAX_KEYS (1u << 24)

/* External files: the resolver, and the buffers read through it. */
typedef struct gltf_files {
    const bake_import_resolver *res; /* NULL: none */
    const char *name;
    const uint8_t *glb_bin;          /* a GLB's BIN chunk (GLTF_GLB_BIN_URI), or NULL */
    size_t glb_bin_size;
    bake__resolved *held; /* buffers' bytes, until the document is loaded */
    char **deps;         /* their names (depfiles) */
    uint32_t count, cap;
} gltf_files;

typedef struct ctx {
    const char *name;
    gltf_files *files;
    const bake__gltf_doc *doc;
    const gltf_draco_table *draco;
    bake_error *err;
    int quantized; /* KHR_mesh_quantization is used: more component types allowed */
    struct skin_state *skins; /* per glTF skin: skinning matrices, joint order */
    int64_t kept_skin;        /* the skin whose joints and weights are kept, or -1 */
} ctx;

#define PFX "%s: mesh %u primitive %u: "

/* --- gltf_accessor.c ----------------------------------------------------- */

/* A checked accessor, ready to read. */
typedef struct acc_view {
    const bake__gltf_accessor *a;
    const uint8_t *base;   /* first element, or NULL when there is no bufferView */
    uint64_t stride;
    uint32_t csize, comps;
    const uint8_t *sparse_indices, *sparse_values;
} acc_view;

uint32_t gltf_component_size(int64_t type);
const char *gltf_component_name(int64_t type);
/* One component as float; normalized integers per glTF 2.0 §3.11. */
float gltf_component_float(const uint8_t *p, int64_t type, int normalized);
/* The bytes of bufferView vi, checked against its buffer. what names the
 * referrer for messages ("mesh 0 primitive 0: accessor 3"). */
bake_result gltf_view_bytes(const ctx *c, const char *what, int64_t vi, const uint8_t **data,
                            uint64_t *len, uint64_t *stride);
/* Checks accessor ai as an attribute/index accessor of semantic s with comps
 * components (type, alignment, bounds); declared_only: a Draco attribute. */
bake_result gltf_check_accessor(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, sem s,
                                uint32_t comps, int declared_only, acc_view *out);
/* Reads a checked accessor as count * comps floats, or as indices. */
bake_result gltf_read_floats(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai,
                             const acc_view *v, float *out);
bake_result gltf_read_u32(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, const acc_view *v,
                          uint32_t *out);
/* Reads a non-mesh accessor (skins, animations) as floats (bake_free *out). */
bake_result gltf_read_data(const ctx *c, const char *what, int64_t ai, uint32_t comps, int matrix,
                           int norm_ok, uint64_t *count, float **out);

/* --- gltf_transform.c ---------------------------------------------------- */

/* What a primitive instance's matrix does to normals and tangents. */
typedef struct xform {
    int identity;
    double m[16];
    double nrm[9]; /* |det| * inverse-transpose of the 3x3 part (column-major) */
    double det;
} xform;

/* 4x4 column-major, as glTF stores node.matrix. */
void gltf_mat_identity(double m[16]);
void gltf_mat_mul(const double a[16], const double b[16], double out[16]);
/* Node ni's local matrix (glTF 2.0 §3.5.3: matrix, or T * R * S). */
bake_result gltf_node_local(const ctx *c, int64_t ni, double m[16]);
void gltf_xform_init(xform *x, const double m[16]);
/* Transforms n positions, and normals and tangents when not NULL, in place. */
void gltf_xform_apply(const xform *x, uint32_t n, float *pos, float *nrm, float *tan);

/* --- gltf_scene.c -------------------------------------------------------- */

/* One primitive instance: the accessors it reads and the matrix placing it. */
typedef struct plan {
    uint32_t mi, pi;
    int64_t node;
    double m[16];
    int64_t pos, nrm, tan, uv[BAKE_MAX_UV_SETS];
    uint32_t uv_count;   /* leading TEXCOORD_n present */
    int64_t indices;     /* accessor, or -1 */
    int64_t mode, material;
    const gltf_draco_prim *draco;
    uint64_t vcount, icount, tris;
    int64_t skin;                     /* the instancing node's skin, or -1 */
    int64_t jnt[GLTF_MAX_JOINT_SETS], wgt[GLTF_MAX_JOINT_SETS];
    uint32_t jw_sets;                 /* leading JOINTS_n/WEIGHTS_n pairs present */
    uint32_t targets;                 /* morph targets (left out) */
    int64_t comb;                     /* the groom's _FUR_COMB accessor, or -1 */
} plan;

typedef struct plans {
    plan *p;
    size_t n, cap;
} plans;

/* Whether Draco primitive d carries attribute name (its unique id in *id). */
int gltf_draco_has(const gltf_draco_prim *d, const char *name, uint32_t *id);
/* The primitive instances of the default scene (or of every mesh once). */
bake_result gltf_collect(const ctx *c, plans *ps);

/* --- gltf_skin.c --------------------------------------------------------- */

typedef struct skin_state {
    int ready;
    uint32_t joint_count;
    double *skinning;     /* 16 per joint, in the file's joint order: world(joint) * inverseBind */
    uint32_t *new_index;  /* the file's joint k -> its index parents-first */
    bake_joint *joints;   /* parents-first */
} skin_state;

void gltf_skin_states_free(skin_state *s, uint32_t n);
/* Each node's parent (-1 for roots) and depth, refusing two parents and cycles. */
bake_result gltf_node_parents(const ctx *c, int64_t **out, uint32_t **depth_out);
/* Checks skin si and computes its skinning matrices and joint order. */
bake_result gltf_skin_prepare(const ctx *c, const int64_t *parent, const uint32_t *node_depth,
                              int64_t si, skin_state *st);
/* A skinned instance's vertices in the rest pose, and (keep) its joints and weights; comb (NULL
 * for none) is carried as a direction through the same blend, each vector's length kept. */
bake_result gltf_skin_instance(const ctx *c, const plan *pl, const float *jsets,
                               const float *wsets, int keep, uint32_t vbase, bake_mesh *m,
                               float *pos, float *nrm, float *tan, float *comb);

/* --- gltf_clip.c --------------------------------------------------------- */

/* The animation clips on the kept skin si's joints, into m->skin. */
bake_result gltf_read_clips(const ctx *c, int64_t si, const skin_state *st, bake_mesh *m);

/* --- gltf_primitive.c ---------------------------------------------------- */

/* Where the next instance goes in the output mesh. */
typedef struct out_cursor {
    bake_mesh *m;
    uint32_t vbase, tbase, prim;
} out_cursor;

/* Reads instance pl into the mesh at oc, then advances oc. */
bake_result gltf_read_instance(const ctx *c, const plan *pl, unsigned want, uint32_t uv_sets,
                               out_cursor *oc);

/* --- gltf_material.c ----------------------------------------------------- */

bake_result gltf_copy_materials(const ctx *c, bake_mesh *m);
/* Images (decoded when decode); a missing or broken one keeps width 0. */
bake_result gltf_copy_images(const ctx *c, int decode, bake_mesh *m);
/* Whether a required extension is one furbake can honour. */
int gltf_extension_supported(const char *e);

#endif
