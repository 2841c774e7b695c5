/* import_gltf.c — glTF 2.0 (.gltf, .glb, KHR_draco_mesh_compression) into a bake_mesh.
 *
 * The file is untrusted. gltf_container.c checks the GLB container and the
 * JSON, the bridge (gltf_bridge.cpp) turns tinygltf's model into gltf_doc.h,
 * and this file checks every index, size and range it reads before reading.
 *
 * What is read: every primitive instanced by the default scene (scene 0 when
 * the file names none; every mesh once, untransformed, when it has no
 * scenes), with node transforms applied. Per vertex: POSITION (required),
 * NORMAL, TANGENT and TEXCOORD_0..3. NORMAL and TANGENT are kept only when
 * every instanced primitive has them, so no vertex gets made-up values. UV
 * sets: each leading TEXCOORD_n that at least one instanced primitive has is
 * kept (a textured body beside untextured glass keeps its texture), and the
 * vertices of the primitives without it get NaN in that set: "this vertex
 * has no UV", which validation counts under uv.missing, the layout gives
 * surface charts and the base colour paints with the material's factor.
 * The groom's optional _FUR_COMB (VEC3 float, bake/groom.h) is kept when any
 * instanced primitive has it (0, straight, on the others), carried through the
 * node transform as a direction with its length kept (read_comb).
 * Skinned primitives (glTF 2.0 §3.7.3): their vertices are placed in the
 * skeleton's rest pose (v' = sum_i w_i * jointWorld_i * inverseBind_i * v, the
 * mesh node's own transform ignored, as the spec says), and when every
 * instanced primitive is skinned by the same skin its JOINTS_n/WEIGHTS_n (the
 * strongest 4 influences, normalised), its joints (parents before children)
 * and the animation channels on those joints are kept (bake_mesh.skin).
 * Morph targets and channels on other nodes are left out and counted
 * (bake_mesh.left_out).
 */
#include "asset_ref.h"
#include "gltf_internal.h"

#include "bake/image.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Output limits: a file's accessors are bounded by its bytes, but accessors
 * without a bufferView (zeros) and node instancing are not; these keep a small
 * hostile file from asking for gigabytes. */
#define GLTF_MAX_OUT_VERTICES (1u << 26)
#define GLTF_MAX_OUT_TRIANGLES (1u << 26)
#define GLTF_MAX_INSTANCES (1u << 20)
#define GLTF_MAX_NODE_DEPTH 512

typedef enum sem { SEM_POSITION, SEM_NORMAL, SEM_TANGENT, SEM_TEXCOORD, SEM_INDICES, SEM_JOINTS, SEM_WEIGHTS,
                  SEM_COMB } sem;
static const char *const sem_names[] = {"POSITION", "NORMAL", "TANGENT", "TEXCOORD", "indices",
                                        "JOINTS",   "WEIGHTS", "_FUR_COMB"};

/* JOINTS_n / WEIGHTS_n sets read per vertex (folded to the strongest 4 influences). */
#define GLTF_MAX_JOINT_SETS 4
/* Keys of one animation sampler, and animation data in all. */
#define GLTF_MAX_KEYS (1u << 24)

/* External files: the rule (asset_ref.h), and the buffers read (depfiles). */
typedef struct gltf_files {
    const bake_refs *refs;
    const char *dir;
    const char *name;
    char **deps;
    uint32_t dep_count, dep_cap;
    uint32_t buffer_no;
} gltf_files;

typedef struct ctx {
    const char *name;
    gltf_files *files;
    const bake_gltf_doc *doc;
    const gltf_draco_table *draco;
    bake_error *err;
    int quantized; /* KHR_mesh_quantization is used: more component types allowed */
    struct skin_state *skins; /* per glTF skin: skinning matrices, joint order */
    int64_t kept_skin;        /* the skin whose joints and weights are kept, or -1 */
} ctx;

#define PFX "%s: mesh %u primitive %u: "

/* --- accessors ----------------------------------------------------------- */

static uint32_t component_size(int64_t type)
{
    switch (type) {
    case BAKE_GLTF_BYTE:
    case BAKE_GLTF_UNSIGNED_BYTE: return 1;
    case BAKE_GLTF_SHORT:
    case BAKE_GLTF_UNSIGNED_SHORT: return 2;
    case BAKE_GLTF_UNSIGNED_INT:
    case BAKE_GLTF_FLOAT: return 4;
    default: return 0;
    }
}

static const char *component_name(int64_t type)
{
    switch (type) {
    case BAKE_GLTF_BYTE: return "BYTE";
    case BAKE_GLTF_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case BAKE_GLTF_SHORT: return "SHORT";
    case BAKE_GLTF_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case BAKE_GLTF_UNSIGNED_INT: return "UNSIGNED_INT";
    case BAKE_GLTF_FLOAT: return "FLOAT";
    default: return "an invalid component type";
    }
}

/* glTF 2.0 §3.7.2.1 (meshes: attribute accessor types), widened by
 * KHR_mesh_quantization when the file uses it. */
static int type_allowed(sem s, int64_t t, int normalized, int quantized)
{
    int i8 = t == BAKE_GLTF_BYTE, u8 = t == BAKE_GLTF_UNSIGNED_BYTE;
    int i16 = t == BAKE_GLTF_SHORT, u16 = t == BAKE_GLTF_UNSIGNED_SHORT;
    int f = t == BAKE_GLTF_FLOAT;
    if (f && normalized)
        return 0; /* glTF 2.0 §3.6.2: normalized MUST NOT be true for FLOAT */
    switch (s) {
    case SEM_POSITION: return f || (quantized && (i8 || u8 || i16 || u16));
    case SEM_NORMAL:
    case SEM_TANGENT: return f || (quantized && (i8 || i16) && normalized);
    case SEM_TEXCOORD:
        return f || ((u8 || u16) && normalized) || (quantized && (i8 || u8 || i16 || u16));
    case SEM_INDICES: return (u8 || u16 || t == BAKE_GLTF_UNSIGNED_INT) && !normalized;
    case SEM_JOINTS: return (u8 || u16) && !normalized;
    case SEM_WEIGHTS: return f || ((u8 || u16) && normalized);
    case SEM_COMB: return f; /* the groom's comb (bake/groom.h): VEC3 float */
    }
    return 0;
}

/* One component as float; normalized integers per glTF 2.0 §3.11 (the
 * normalization table: c / 255, max(c / 127, -1), ...). */
static float component_float(const uint8_t *p, int64_t type, int normalized)
{
    switch (type) {
    case BAKE_GLTF_FLOAT: {
        float f;
        memcpy(&f, p, 4);
        return f;
    }
    case BAKE_GLTF_UNSIGNED_BYTE: return normalized ? p[0] / 255.0f : (float)p[0];
    case BAKE_GLTF_BYTE: {
        int8_t v = (int8_t)p[0];
        return normalized ? fmaxf(v / 127.0f, -1.0f) : (float)v;
    }
    case BAKE_GLTF_UNSIGNED_SHORT: {
        uint16_t v;
        memcpy(&v, p, 2);
        return normalized ? v / 65535.0f : (float)v;
    }
    case BAKE_GLTF_SHORT: {
        int16_t v;
        memcpy(&v, p, 2);
        return normalized ? fmaxf(v / 32767.0f, -1.0f) : (float)v;
    }
    default: return 0.0f;
    }
}

static uint32_t component_u32(const uint8_t *p, int64_t type)
{
    if (type == BAKE_GLTF_UNSIGNED_BYTE)
        return p[0];
    if (type == BAKE_GLTF_UNSIGNED_SHORT) {
        uint16_t v;
        memcpy(&v, p, 2);
        return v;
    }
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}

/* The bytes of bufferView vi, checked against its buffer. what names the
 * referrer for messages ("mesh 0 primitive 0: accessor 3"). */
static bake_result view_bytes(const ctx *c, const char *what, int64_t vi, const uint8_t **data,
                              uint64_t *len, uint64_t *stride)
{
    const bake_gltf_doc *d = c->doc;
    if (vi < 0 || vi >= d->view_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: bufferView %lld does not exist",
                              c->name, what, (long long)vi);
    const bake_gltf_view *v = &d->views[vi];
    if (v->buffer < 0 || v->buffer >= d->buffer_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: bufferView %lld: buffer %lld does not exist",
                              c->name, (long long)vi, (long long)v->buffer);
    const bake_gltf_buffer *b = &d->buffers[v->buffer];
    if (v->length == 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: bufferView %lld has byteLength 0",
                              c->name, (long long)vi);
    if (v->offset > b->size || v->length > b->size - v->offset)
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              "%s: bufferView %lld (offset %llu, length %llu) reaches past the end "
                              "of buffer %lld (%zu bytes)",
                              c->name, (long long)vi, (unsigned long long)v->offset,
                              (unsigned long long)v->length, (long long)v->buffer, b->size);
    *data = b->data + v->offset;
    *len = v->length;
    if (stride)
        *stride = v->stride;
    return BAKE_OK;
}

/* A checked accessor, ready to read. */
typedef struct acc_view {
    const bake_gltf_accessor *a;
    const uint8_t *base;   /* first element, or NULL when there is no bufferView */
    uint64_t stride;
    uint32_t csize, comps;
    const uint8_t *sparse_indices, *sparse_values;
} acc_view;

/* Checks accessor ai as an attribute/index accessor of semantic s with comps
 * components: type, alignment (glTF 2.0 §3.6.2.4), and that every element and
 * the sparse data lie inside their bufferViews. declared_only: a Draco
 * attribute, whose data is in the compressed stream (type and count only). */
static bake_result check_accessor(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, sem s,
                                  uint32_t comps, int declared_only, acc_view *out)
{
    const bake_gltf_doc *d = c->doc;
    memset(out, 0, sizeof *out);
    if (ai < 0 || ai >= d->accessor_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, PFX "%s accessor %lld does not exist", c->name,
                              mi, pi, sem_names[s], (long long)ai);
    const bake_gltf_accessor *a = &d->accessors[ai];
    out->a = a;
    if (a->components != comps || a->is_matrix)
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              PFX "accessor %lld (%s) has %u components, %u expected", c->name, mi,
                              pi, (long long)ai, sem_names[s], a->components, comps);
    if (!type_allowed(s, a->component_type, a->normalized, c->quantized))
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              PFX "accessor %lld (%s) is %s%s, which glTF does not allow there",
                              c->name, mi, pi, (long long)ai, sem_names[s],
                              a->normalized ? "normalized " : "", component_name(a->component_type));
    if (a->count == 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, PFX "accessor %lld has count 0", c->name, mi,
                              pi, (long long)ai);
    uint64_t limit = s == SEM_INDICES ? 3ull * GLTF_MAX_OUT_TRIANGLES + 2 : GLTF_MAX_OUT_VERTICES;
    if (a->count > limit)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "accessor %lld has %llu elements, more than furbake reads",
                              c->name, mi, pi, (long long)ai, (unsigned long long)a->count);
    out->csize = component_size(a->component_type);
    out->comps = comps;
    if (declared_only)
        return BAKE_OK;
    const uint64_t elem = (uint64_t)comps * out->csize;
    char what[96];
    snprintf(what, sizeof what, "mesh %u primitive %u: accessor %lld", mi, pi, (long long)ai);
    if (a->view >= 0) {
        const uint8_t *data;
        uint64_t len, vstride;
        bake_result r = view_bytes(c, what, a->view, &data, &len, &vstride);
        if (r != BAKE_OK)
            return r;
        if (s == SEM_INDICES && vstride != 0)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "index accessor %lld: bufferView %lld has a byteStride", c->name,
                                  mi, pi, (long long)ai, (long long)a->view);
        if (vstride != 0 && vstride < elem)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: byteStride %llu of bufferView %lld is smaller "
                                  "than an element (%llu bytes)",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)vstride,
                                  (long long)a->view, (unsigned long long)elem);
        const uint64_t stride = vstride ? vstride : elem;
        const uint64_t total = d->views[a->view].offset + a->offset;
        if (a->offset % out->csize != 0 || total % out->csize != 0)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: byte offset %llu is not a multiple of its "
                                  "component size %u",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)total,
                                  out->csize);
        /* glTF 2.0 §3.6.2.4: vertex attribute elements are 4-byte aligned. */
        if (s != SEM_INDICES && (total % 4 != 0 || stride % 4 != 0))
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld (%s) is not aligned to 4 bytes", c->name, mi,
                                  pi, (long long)ai, sem_names[s]);
        if (a->offset > len || len - a->offset < elem ||
            (a->count - 1) > (len - a->offset - elem) / stride)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld reads past the end of bufferView %lld",
                                  c->name, mi, pi, (long long)ai, (long long)a->view);
        out->base = data + a->offset;
        out->stride = stride;
    }
    if (a->sparse) {
        /* glTF 2.0 §3.6.2.3 (sparse accessors). */
        if (a->sparse_count < 1 || (uint64_t)a->sparse_count > a->count)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse count %lld is outside 1..%llu", c->name,
                                  mi, pi, (long long)ai, (long long)a->sparse_count,
                                  (unsigned long long)a->count);
        uint32_t isize = component_size(a->sparse_indices_type);
        if (a->sparse_indices_type != BAKE_GLTF_UNSIGNED_BYTE &&
            a->sparse_indices_type != BAKE_GLTF_UNSIGNED_SHORT &&
            a->sparse_indices_type != BAKE_GLTF_UNSIGNED_INT)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse indices are %s", c->name, mi, pi,
                                  (long long)ai, component_name(a->sparse_indices_type));
        const int64_t views[2] = {a->sparse_indices_view, a->sparse_values_view};
        const int64_t offs[2] = {a->sparse_indices_offset, a->sparse_values_offset};
        const uint64_t sizes[2] = {isize, elem};
        const char *parts[2] = {"sparse indices", "sparse values"};
        for (int k = 0; k < 2; k++) {
            const uint8_t *data;
            uint64_t len, vstride;
            char w2[128];
            snprintf(w2, sizeof w2, "%s %s", what, parts[k]);
            bake_result r = view_bytes(c, w2, views[k], &data, &len, &vstride);
            if (r != BAKE_OK)
                return r;
            if (vstride != 0)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld: %s bufferView %lld has a byteStride",
                                      c->name, mi, pi, (long long)ai, parts[k], (long long)views[k]);
            const uint64_t need = (uint64_t)a->sparse_count * sizes[k];
            const uint64_t vtotal = d->views[views[k]].offset + (uint64_t)offs[k];
            if (offs[k] < 0 || (uint64_t)offs[k] > len || len - (uint64_t)offs[k] < need)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld: %s read past the end of bufferView %lld",
                                      c->name, mi, pi, (long long)ai, parts[k], (long long)views[k]);
            if (vtotal % (k == 0 ? isize : out->csize) != 0)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld: %s are not aligned to their component size",
                                      c->name, mi, pi, (long long)ai, parts[k]);
            if (k == 0)
                out->sparse_indices = data + offs[k];
            else
                out->sparse_values = data + offs[k];
        }
    }
    return BAKE_OK;
}

/* Applies a sparse accessor's substitutions through put(element, bytes). */
static bake_result read_sparse(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai,
                               const acc_view *v, float *fout, uint32_t *uout)
{
    const bake_gltf_accessor *a = v->a;
    const uint32_t isize = component_size(a->sparse_indices_type);
    const uint64_t elem = (uint64_t)v->comps * v->csize;
    uint64_t prev = 0;
    for (uint64_t k = 0; k < (uint64_t)a->sparse_count; k++) {
        uint64_t idx = component_u32(v->sparse_indices + k * isize, a->sparse_indices_type);
        if (idx >= a->count || (k > 0 && idx <= prev))
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse index %llu (entry %llu) is out of range "
                                  "or not increasing",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)idx,
                                  (unsigned long long)k);
        prev = idx;
        const uint8_t *src = v->sparse_values + k * elem;
        for (uint32_t j = 0; j < v->comps; j++) {
            if (fout)
                fout[idx * v->comps + j] =
                    component_float(src + j * v->csize, a->component_type, a->normalized);
            else
                uout[idx] = component_u32(src, a->component_type);
        }
    }
    return BAKE_OK;
}

/* Reads a checked accessor as count * comps floats. */
static bake_result read_floats(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai,
                               const acc_view *v, float *out)
{
    const bake_gltf_accessor *a = v->a;
    for (uint64_t i = 0; i < a->count; i++)
        for (uint32_t j = 0; j < v->comps; j++)
            out[i * v->comps + j] =
                v->base ? component_float(v->base + i * v->stride + j * v->csize, a->component_type,
                                          a->normalized)
                        : 0.0f; /* glTF 2.0 §3.6.2.1: no bufferView: zeros */
    return a->sparse ? read_sparse(c, mi, pi, ai, v, out, NULL) : BAKE_OK;
}

static bake_result read_u32(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, const acc_view *v,
                            uint32_t *out)
{
    const bake_gltf_accessor *a = v->a;
    for (uint64_t i = 0; i < a->count; i++)
        out[i] = v->base ? component_u32(v->base + i * v->stride, a->component_type) : 0;
    return a->sparse ? read_sparse(c, mi, pi, ai, v, NULL, out) : BAKE_OK;
}

/* --- transforms ---------------------------------------------------------- */

/* 4x4 column-major, as glTF stores node.matrix. */
static void mat_identity(double m[16])
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = m[15] = 1.0;
}

static void mat_mul(const double a[16], const double b[16], double out[16])
{
    double r[16];
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + row] * b[col * 4 + k];
            r[col * 4 + row] = s;
        }
    memcpy(out, r, sizeof r);
}

static int mat_is_identity(const double m[16])
{
    double id[16];
    mat_identity(id);
    return memcmp(m, id, sizeof id) == 0;
}

/* glTF 2.0 §3.5.3 (transformations): matrix, or T * R * S. */
static bake_result node_local(const ctx *c, int64_t ni, double m[16])
{
    const bake_gltf_node *n = &c->doc->nodes[ni];
    mat_identity(m);
    if (n->matrix_len) {
        if (n->matrix_len != 16)
            return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: matrix has %u numbers, not 16",
                                  c->name, (long long)ni, n->matrix_len);
        memcpy(m, n->matrix, 16 * sizeof *m);
        return BAKE_OK;
    }
    if ((n->translation_len && n->translation_len != 3) || (n->scale_len && n->scale_len != 3) ||
        (n->rotation_len && n->rotation_len != 4))
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              "%s: node %lld: translation, rotation or scale has the wrong length",
                              c->name, (long long)ni);
    double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
    if (n->translation_len)
        memcpy(t, n->translation, sizeof t);
    if (n->scale_len)
        memcpy(s, n->scale, sizeof s);
    if (n->rotation_len) {
        memcpy(q, n->rotation, sizeof q);
        /* Unit quaternions are required; renormalize what rounding left. */
        double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (len > 0.0 && isfinite(len))
            for (int i = 0; i < 4; i++)
                q[i] /= len;
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double r[9] = {/* column-major rotation from (x, y, z, w) */
                         1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int col = 0; col < 3; col++)
        for (int row = 0; row < 3; row++)
            m[col * 4 + row] = r[col * 3 + row] * s[col];
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    return BAKE_OK;
}

/* What a primitive instance's matrix does to normals and tangents. */
typedef struct xform {
    int identity;
    double m[16];
    double nrm[9]; /* |det| * inverse-transpose of the 3x3 part (column-major) */
    double det;
} xform;

static void xform_init(xform *x, const double m[16])
{
    memcpy(x->m, m, sizeof x->m);
    x->identity = mat_is_identity(m);
    const double a = m[0], b = m[4], cc = m[8];
    const double d = m[1], e = m[5], f = m[9];
    const double g = m[2], h = m[6], i = m[10];
    /* The cofactor matrix C = det(M) * M^-T, defined even when M is singular;
     * listed here column by column, as nrm is stored. */
    const double cof[9] = {e * i - f * h,    -(b * i - cc * h), b * f - cc * e,
                           -(d * i - f * g), a * i - cc * g,    -(a * f - cc * d),
                           d * h - e * g,    -(a * h - b * g),  a * e - b * d};
    x->det = a * (e * i - f * h) - b * (d * i - f * g) + cc * (d * h - e * g);
    const double sign = x->det < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 9; k++)
        x->nrm[k] = sign * cof[k];
}

static void normalize3(float *v)
{
    double l = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]);
    if (l > 0.0) {
        v[0] = (float)(v[0] / l);
        v[1] = (float)(v[1] / l);
        v[2] = (float)(v[2] / l);
    }
}

static void xform_apply(const xform *x, uint32_t n, float *pos, float *nrm, float *tan)
{
    if (x->identity)
        return;
    const double *m = x->m;
    for (uint32_t v = 0; v < n; v++) {
        float *p = pos + 3 * (size_t)v;
        double px = p[0], py = p[1], pz = p[2];
        p[0] = (float)(m[0] * px + m[4] * py + m[8] * pz + m[12]);
        p[1] = (float)(m[1] * px + m[5] * py + m[9] * pz + m[13]);
        p[2] = (float)(m[2] * px + m[6] * py + m[10] * pz + m[14]);
        if (nrm) {
            float *q = nrm + 3 * (size_t)v;
            double nx = q[0], ny = q[1], nz = q[2];
            const double *k = x->nrm;
            q[0] = (float)(k[0] * nx + k[3] * ny + k[6] * nz);
            q[1] = (float)(k[1] * nx + k[4] * ny + k[7] * nz);
            q[2] = (float)(k[2] * nx + k[5] * ny + k[8] * nz);
            normalize3(q);
        }
        if (tan) {
            float *t = tan + 4 * (size_t)v;
            double tx = t[0], ty = t[1], tz = t[2];
            t[0] = (float)(m[0] * tx + m[4] * ty + m[8] * tz);
            t[1] = (float)(m[1] * tx + m[5] * ty + m[9] * tz);
            t[2] = (float)(m[2] * tx + m[6] * ty + m[10] * tz);
            normalize3(t);
            /* A mirroring transform turns the bitangent cross(N, T) * w
             * around relative to the mirrored surface: keep it by flipping w. */
            if (x->det < 0)
                t[3] = -t[3];
        }
    }
}

/* --- primitive plans ----------------------------------------------------- */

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

static int64_t find_attr(const bake_gltf_primitive *p, const char *name)
{
    for (uint32_t i = 0; i < p->attribute_count; i++)
        if (p->attributes[i].name && strcmp(p->attributes[i].name, name) == 0)
            return p->attributes[i].accessor;
    return -1;
}

static int draco_has(const gltf_draco_prim *d, const char *name, uint32_t *id)
{
    for (uint32_t i = 0; d && i < d->attribute_count; i++)
        if (strcmp(d->attributes[i].name, name) == 0) {
            if (id)
                *id = d->attributes[i].id;
            return 1;
        }
    return 0;
}

static const char *mode_name(int64_t mode)
{
    static const char *const names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    return mode >= 0 && mode < 4 ? names[mode] : "unknown";
}

/* Checks primitive (mi, pi) as far as it can without reading its data, and
 * counts its vertices and triangles. */

/* The groom's optional per-vertex comb, glTF attribute _FUR_COMB (bake/groom.h): VEC3 float in
 * the mesh's object space, its length the lean's sine; pl->comb its accessor or -1. */
static bake_result plan_comb(const ctx *c, uint32_t mi, uint32_t pi, const bake_gltf_primitive *p, plan *pl)
{
    acc_view v;
    pl->comb = find_attr(p, "_FUR_COMB");
    if (pl->comb < 0)
        return BAKE_OK;
    bake_result r = check_accessor(c, mi, pi, pl->comb, SEM_COMB, 3, draco_has(pl->draco, "_FUR_COMB", NULL), &v);
    if (r == BAKE_OK && v.a->count != pl->vcount)
        r = bake_error_set(c->err, BAKE_ERR_DATA, PFX "accessor %lld (_FUR_COMB) has %llu elements, POSITION has %llu",
                           c->name, mi, pi, (long long)pl->comb, (unsigned long long)v.a->count,
                           (unsigned long long)pl->vcount);
    return r;
}

static bake_result plan_primitive(const ctx *c, uint32_t mi, uint32_t pi, plan *pl)
{
    const bake_gltf_primitive *p = &c->doc->meshes[mi].primitives[pi];
    pl->mi = mi;
    pl->pi = pi;
    pl->mode = p->mode;
    pl->material = p->material;
    const gltf_draco_prim *info = gltf_prim_info(c->draco, mi, pi);
    if (!info)
        return bake_error_set(c->err, BAKE_ERR_INTERNAL, PFX "not in the JSON pre-pass", c->name,
                              mi, pi);
    pl->draco = info->present ? info : NULL;
    if (p->mode >= BAKE_GLTF_POINTS && p->mode <= BAKE_GLTF_LINE_STRIP)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "mode %s (%lld) is not supported: furbake reads TRIANGLES, "
                              "TRIANGLE_STRIP and TRIANGLE_FAN",
                              c->name, mi, pi, mode_name(p->mode), (long long)p->mode);
    if (p->mode < BAKE_GLTF_TRIANGLES || p->mode > BAKE_GLTF_TRIANGLE_FAN)
        return bake_error_set(c->err, BAKE_ERR_DATA, PFX "invalid mode %lld", c->name, mi, pi,
                              (long long)p->mode);
    if (pl->draco && p->mode != BAKE_GLTF_TRIANGLES)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "Draco-compressed primitive with mode %lld (furbake reads "
                              "TRIANGLES)",
                              c->name, mi, pi, (long long)p->mode);
    if (p->material < -1 || p->material >= (int64_t)c->doc->material_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, PFX "material %lld does not exist", c->name,
                              mi, pi, (long long)p->material);

    acc_view v;
    pl->pos = find_attr(p, "POSITION");
    if (pl->pos < 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, PFX "has no POSITION attribute", c->name, mi,
                              pi);
    bake_result r = check_accessor(c, mi, pi, pl->pos, SEM_POSITION, 3,
                                   draco_has(pl->draco, "POSITION", NULL), &v);
    if (r != BAKE_OK)
        return r;
    pl->vcount = v.a->count;

    struct {
        const char *name;
        sem s;
        uint32_t comps;
        int64_t *slot;
    } opt[2 + BAKE_MAX_UV_SETS] = {{"NORMAL", SEM_NORMAL, 3, &pl->nrm},
                                   {"TANGENT", SEM_TANGENT, 4, &pl->tan}};
    static const char *const uv_names[BAKE_MAX_UV_SETS] = {"TEXCOORD_0", "TEXCOORD_1",
                                                           "TEXCOORD_2", "TEXCOORD_3"};
    for (int s = 0; s < BAKE_MAX_UV_SETS; s++) {
        opt[2 + s].name = uv_names[s];
        opt[2 + s].s = SEM_TEXCOORD;
        opt[2 + s].comps = 2;
        opt[2 + s].slot = &pl->uv[s];
    }
    pl->uv_count = 0;
    int uv_gap = 0;
    for (int k = 0; k < 2 + BAKE_MAX_UV_SETS; k++) {
        int64_t ai = find_attr(p, opt[k].name);
        *opt[k].slot = ai;
        if (ai < 0) {
            if (k >= 2)
                uv_gap = 1;
            continue;
        }
        r = check_accessor(c, mi, pi, ai, opt[k].s, opt[k].comps,
                           draco_has(pl->draco, opt[k].name, NULL), &v);
        if (r != BAKE_OK)
            return r;
        /* glTF 2.0 §3.7.2.1: all attribute accessors of a primitive have the same count. */
        if (v.a->count != pl->vcount)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld (%s) has %llu elements, POSITION has %llu",
                                  c->name, mi, pi, (long long)ai, opt[k].name,
                                  (unsigned long long)v.a->count, (unsigned long long)pl->vcount);
        if (k >= 2 && !uv_gap)
            pl->uv_count++;
    }

    r = plan_comb(c, mi, pi, p, pl);
    if (r != BAKE_OK)
        return r;

    /* Skinning attributes: the leading JOINTS_n/WEIGHTS_n pairs. */
    pl->jw_sets = 0;
    pl->targets = p->target_count;
    for (uint32_t k = 0; k < GLTF_MAX_JOINT_SETS; k++) {
        char jn[24], wn[24];
        snprintf(jn, sizeof jn, "JOINTS_%u", k);
        snprintf(wn, sizeof wn, "WEIGHTS_%u", k);
        int64_t ja = find_attr(p, jn), wa = find_attr(p, wn);
        if (ja < 0 || wa < 0)
            break;
        const int64_t ai[2] = {ja, wa};
        const sem ss[2] = {SEM_JOINTS, SEM_WEIGHTS};
        for (int q = 0; q < 2; q++) {
            r = check_accessor(c, mi, pi, ai[q], ss[q], 4, draco_has(pl->draco, q ? wn : jn, NULL), &v);
            if (r != BAKE_OK)
                return r;
            if (v.a->count != pl->vcount)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld (%s) has %llu elements, POSITION has %llu",
                                      c->name, mi, pi, (long long)ai[q], q ? wn : jn,
                                      (unsigned long long)v.a->count, (unsigned long long)pl->vcount);
        }
        pl->jnt[k] = ja;
        pl->wgt[k] = wa;
        pl->jw_sets++;
    }

    /* From the pre-pass, which may have hidden it from tinygltf. */
    pl->indices = info->indices;
    if (pl->draco && pl->indices < 0)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "Draco-compressed primitive without indices", c->name, mi, pi);
    if (pl->indices >= 0) {
        r = check_accessor(c, mi, pi, pl->indices, SEM_INDICES, 1, pl->draco != NULL, &v);
        if (r != BAKE_OK)
            return r;
        pl->icount = v.a->count;
    } else {
        pl->icount = pl->vcount;
    }
    /* glTF 2.0 §3.7.2.1 (topology types). Indices past the last whole
     * triangle are ignored, as GL draws them. */
    if (p->mode == BAKE_GLTF_TRIANGLES)
        pl->tris = pl->icount / 3;
    else
        pl->tris = pl->icount >= 3 ? pl->icount - 2 : 0;
    return BAKE_OK;
}

static bake_result add_instances(const ctx *c, plans *ps, uint32_t mi, int64_t node,
                                 int64_t skin, const double m[16])
{
    const bake_gltf_mesh *mesh = &c->doc->meshes[mi];
    for (uint32_t pi = 0; pi < mesh->primitive_count; pi++) {
        if (ps->n >= GLTF_MAX_INSTANCES)
            return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                                  "%s: more than %u primitive instances", c->name,
                                  GLTF_MAX_INSTANCES);
        if (ps->n == ps->cap) {
            size_t cap = ps->cap ? ps->cap * 2 : 16;
            plan *np = bake_realloc(ps->p, bake_mul_size(cap, sizeof *np));
            if (!np)
                return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            ps->p = np;
            ps->cap = cap;
        }
        plan *pl = &ps->p[ps->n];
        memset(pl, 0, sizeof *pl);
        bake_result r = plan_primitive(c, mi, pi, pl);
        if (r != BAKE_OK)
            return r;
        pl->node = node;
        pl->skin = skin;
        if (skin >= 0 && pl->jw_sets == 0)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  PFX "is skinned by node %lld (skin %lld) but has no JOINTS_0 and "
                                  "WEIGHTS_0",
                                  c->name, mi, pi, (long long)node, (long long)skin);
        memcpy(pl->m, m, sizeof pl->m);
        ps->n++;
    }
    return BAKE_OK;
}

typedef struct walk {
    const ctx *c;
    plans *ps;
    uint8_t *visited;
} walk;

/* glTF 2.0 §3.5.2: nodes form disjoint strict trees. A node reached twice
 * (a cycle, or two parents) is refused, which also bounds the walk by the
 * node count; the depth limit bounds the recursion. */
static bake_result visit(walk *w, int64_t ni, const double parent[16], uint32_t depth)
{
    const ctx *c = w->c;
    if (ni < 0 || ni >= c->doc->node_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld does not exist", c->name,
                              (long long)ni);
    if (w->visited[ni])
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              "%s: node %lld is reached twice (the node hierarchy must be a set "
                              "of disjoint trees)",
                              c->name, (long long)ni);
    if (depth > GLTF_MAX_NODE_DEPTH)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              "%s: node hierarchy deeper than %u at node %lld", c->name,
                              GLTF_MAX_NODE_DEPTH, (long long)ni);
    w->visited[ni] = 1;
    const bake_gltf_node *n = &c->doc->nodes[ni];
    double local[16], world[16];
    bake_result r = node_local(c, ni, local);
    if (r != BAKE_OK)
        return r;
    mat_mul(parent, local, world);
    if (n->mesh >= 0 || n->mesh < -1) {
        if (n->mesh >= c->doc->mesh_count || n->mesh < 0)
            return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: mesh %lld does not exist",
                                  c->name, (long long)ni, (long long)n->mesh);
        /* glTF 2.0 §3.7.3 (skins): the transform of a skinned mesh's node is
         * ignored; its joints place its vertices (read_instance). */
        if (n->skin < -1 || n->skin >= (int64_t)c->doc->skin_count)
            return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: skin %lld does not exist",
                                  c->name, (long long)ni, (long long)n->skin);
        double id[16];
        mat_identity(id);
        r = add_instances(c, w->ps, (uint32_t)n->mesh, ni, n->skin, n->skin >= 0 ? id : world);
        if (r != BAKE_OK)
            return r;
    }
    for (uint32_t k = 0; k < n->child_count; k++) {
        r = visit(w, n->children[k], world, depth + 1);
        if (r != BAKE_OK)
            return r;
    }
    return BAKE_OK;
}

static bake_result collect(const ctx *c, plans *ps)
{
    const bake_gltf_doc *d = c->doc;
    double id[16];
    mat_identity(id);
    if (d->scene_count == 0) {
        for (uint32_t mi = 0; mi < d->mesh_count; mi++) {
            bake_result r = add_instances(c, ps, mi, -1, -1, id);
            if (r != BAKE_OK)
                return r;
        }
        return BAKE_OK;
    }
    int64_t si = d->default_scene >= 0 ? d->default_scene : 0;
    if (d->default_scene < -1 || si >= d->scene_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: scene %lld does not exist", c->name,
                              (long long)d->default_scene);
    walk w = {c, ps, bake_calloc(d->node_count, 1)};
    if (!w.visited)
        return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    bake_result r = BAKE_OK;
    const bake_gltf_scene *s = &d->scenes[si];
    for (uint32_t k = 0; r == BAKE_OK && k < s->node_count; k++)
        r = visit(&w, s->nodes[k], id, 0);
    bake_free(w.visited);
    return r;
}

/* --- skins and animations ------------------------------------------------ */

typedef struct skin_state {
    int ready;
    uint32_t joint_count;
    double *skinning;     /* 16 per joint, in the file's joint order: world(joint) * inverseBind */
    uint32_t *new_index;  /* the file's joint k -> its index parents-first */
    bake_joint *joints;   /* parents-first */
} skin_state;

static void skin_states_free(skin_state *s, uint32_t n)
{
    for (uint32_t i = 0; s && i < n; i++) {
        bake_free(s[i].skinning);
        bake_free(s[i].new_index);
        bake_free(s[i].joints);
    }
    bake_free(s);
}

/* Each node's parent (-1 for roots) and depth (its ancestors), refusing a node
 * with two parents and cycles (glTF 2.0 §3.5.2: the nodes form disjoint strict
 * trees). Linear: each node's depth is found once, walking up only to the
 * first node whose depth is known. */
static bake_result node_parents(const ctx *c, int64_t **out, uint32_t **depth_out)
{
    const bake_gltf_doc *d = c->doc;
    int64_t *parent = bake_malloc(bake_mul_size(d->node_count, sizeof *parent));
    uint32_t *depth = bake_malloc(bake_mul_size(d->node_count, sizeof *depth));
    uint32_t *path = bake_malloc(bake_mul_size(d->node_count, sizeof *path));
    if (!parent || !depth || !path) {
        bake_free(parent);
        bake_free(depth);
        bake_free(path);
        return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    }
    bake_result r = BAKE_OK;
    for (uint32_t n = 0; n < d->node_count; n++)
        parent[n] = -1;
    for (uint32_t n = 0; r == BAKE_OK && n < d->node_count; n++)
        for (uint32_t k = 0; r == BAKE_OK && k < d->nodes[n].child_count; k++) {
            int ch = d->nodes[n].children[k];
            if (ch < 0 || (uint32_t)ch >= d->node_count)
                r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %u: child %d does not exist",
                                   c->name, n, ch);
            else if ((uint32_t)ch == n)
                r = bake_error_set(c->err, BAKE_ERR_DATA,
                                   "%s: node %u lists itself as a child (a cycle in the node hierarchy)",
                                   c->name, n);
            else if (parent[ch] >= 0)
                r = bake_error_set(c->err, BAKE_ERR_DATA,
                                   "%s: node %d has two parents (nodes %lld and %u): the node "
                                   "hierarchy must be a set of disjoint trees",
                                   c->name, ch, (long long)parent[ch], n);
            else
                parent[ch] = n;
        }
    /* depth UINT32_MAX: not known yet; UINT32_MAX - 1: on the walk now (met
     * again, the walk has gone round a cycle) */
    const uint32_t unknown = UINT32_MAX, walking = UINT32_MAX - 1;
    for (uint32_t n = 0; n < d->node_count; n++)
        depth[n] = unknown;
    for (uint32_t n = 0; r == BAKE_OK && n < d->node_count; n++) {
        uint32_t len = 0;
        int64_t p = n;
        while (p >= 0 && depth[p] == unknown) {
            depth[p] = walking;
            path[len++] = (uint32_t)p;
            p = parent[p];
        }
        if (p >= 0 && depth[p] == walking) {
            r = bake_error_set(c->err, BAKE_ERR_DATA,
                               "%s: node %lld: the node hierarchy has a cycle through it", c->name,
                               (long long)p);
            break;
        }
        uint32_t dd = p >= 0 ? depth[p] + 1 : 0;
        while (len > 0)
            depth[path[--len]] = dd++;
    }
    bake_free(path);
    if (r != BAKE_OK) {
        bake_free(parent);
        bake_free(depth);
        return r;
    }
    *out = parent;
    *depth_out = depth;
    return BAKE_OK;
}

/* The product of the local matrices of node `from`'s ancestors below `stop`
 * (exclusive; -1: up to the root), times from's own when with_self. */
static bake_result chain_matrix(const ctx *c, const int64_t *parent, int64_t from, int64_t stop,
                                int with_self, double out[16])
{
    double acc[16], local[16];
    mat_identity(acc);
    int64_t n = with_self ? from : parent[from];
    while (n >= 0 && n != stop) {
        bake_result r = node_local(c, n, local);
        if (r != BAKE_OK)
            return r;
        mat_mul(local, acc, acc); /* ancestors multiply from the left */
        n = parent[n];
    }
    memcpy(out, acc, sizeof acc);
    return BAKE_OK;
}

/* Whether v keeps its meaning as a 32-bit float (the asset's SKIN is f32):
 * finite, and not a non-zero value that underflows to a subnormal or zero. */
static int f32_fits(double v)
{
    const float f = (float)v;
    return isfinite(f) && (v == 0 || fabsf(f) >= FLT_MIN);
}

static int f32_fits_all(const double *v, int n)
{
    for (int k = 0; k < n; k++)
        if (!f32_fits(v[k]))
            return 0;
    return 1;
}

/* A node's rest translation, rotation and scale (a matrix is decomposed; glTF
 * 2.0 §3.5.3: animated nodes use TRS, so a matrix is a rest pose only). */
static bake_result node_trs(const ctx *c, int64_t ni, float t[3], float q[4], float s[3])
{
    const bake_gltf_node *n = &c->doc->nodes[ni];
    double m[16];
    bake_result r = node_local(c, ni, m);
    if (r != BAKE_OK)
        return r;
    if (!n->matrix_len) {
        double tt[3] = {0, 0, 0}, ss[3] = {1, 1, 1}, qq[4] = {0, 0, 0, 1};
        if (n->translation_len)
            memcpy(tt, n->translation, sizeof tt);
        if (n->scale_len)
            memcpy(ss, n->scale, sizeof ss);
        if (n->rotation_len)
            memcpy(qq, n->rotation, sizeof qq);
        double ql = sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
        if (!(ql > 0.0) || !isfinite(ql))
            return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: rotation is not a unit quaternion",
                                  c->name, (long long)ni);
        for (int k = 0; k < 3; k++) {
            t[k] = (float)tt[k];
            s[k] = (float)ss[k];
        }
        for (int k = 0; k < 4; k++)
            q[k] = (float)(qq[k] / ql);
    } else {
        double sc[3];
        for (int col = 0; col < 3; col++)
            sc[col] = sqrt(m[col * 4] * m[col * 4] + m[col * 4 + 1] * m[col * 4 + 1] +
                           m[col * 4 + 2] * m[col * 4 + 2]);
        const double det = m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
                           m[8] * (m[1] * m[6] - m[5] * m[2]);
        if (det < 0)
            sc[0] = -sc[0];
        if (!(sc[0] != 0 && sc[1] != 0 && sc[2] != 0))
            return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: matrix has a zero scale",
                                  c->name, (long long)ni);
        double R[9];
        for (int col = 0; col < 3; col++)
            for (int row = 0; row < 3; row++)
                R[col * 3 + row] = m[col * 4 + row] / sc[col];
        /* rotation matrix (column-major) to quaternion (Shepperd) */
        double w, x, y, z, tr = R[0] + R[4] + R[8];
        if (tr > 0) {
            double k = 2 * sqrt(tr + 1);
            w = k / 4, x = (R[5] - R[7]) / k, y = (R[6] - R[2]) / k, z = (R[1] - R[3]) / k;
        } else if (R[0] > R[4] && R[0] > R[8]) {
            double k = 2 * sqrt(1 + R[0] - R[4] - R[8]);
            w = (R[5] - R[7]) / k, x = k / 4, y = (R[3] + R[1]) / k, z = (R[6] + R[2]) / k;
        } else if (R[4] > R[8]) {
            double k = 2 * sqrt(1 + R[4] - R[0] - R[8]);
            w = (R[6] - R[2]) / k, x = (R[3] + R[1]) / k, y = k / 4, z = (R[7] + R[5]) / k;
        } else {
            double k = 2 * sqrt(1 + R[8] - R[0] - R[4]);
            w = (R[1] - R[3]) / k, x = (R[6] + R[2]) / k, y = (R[7] + R[5]) / k, z = k / 4;
        }
        double ql = sqrt(w * w + x * x + y * y + z * z);
        q[0] = (float)(x / ql), q[1] = (float)(y / ql), q[2] = (float)(z / ql), q[3] = (float)(w / ql);
        for (int k = 0; k < 3; k++) {
            t[k] = (float)m[12 + k];
            s[k] = (float)sc[k];
        }
    }
    for (int k = 0; k < 3; k++)
        if (!isfinite(t[k]) || !f32_fits(s[k]))
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  "%s: node %lld: translation or scale is not finite in 32-bit floats",
                                  c->name, (long long)ni);
    const double ql = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    if (!(fabs(ql - 1) <= 1e-3))
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: rotation is not a unit quaternion",
                              c->name, (long long)ni);
    return BAKE_OK;
}

/* Reads a non-mesh accessor (skins, animations) as floats: comps per element
 * (a MAT4 when matrix), FLOAT, or normalized integers when norm_ok (glTF 2.0
 * §3.11: rotation outputs). Sparse accessors are not read. */
static bake_result read_data(const ctx *c, const char *what, int64_t ai, uint32_t comps, int matrix,
                             int norm_ok, uint64_t *count, float **out)
{
    const bake_gltf_doc *d = c->doc;
    *out = NULL;
    if (ai < 0 || ai >= d->accessor_count)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld does not exist", c->name,
                              what, (long long)ai);
    const bake_gltf_accessor *a = &d->accessors[ai];
    if (a->components != comps || a->is_matrix != matrix)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld has %u components, %u expected",
                              c->name, what, (long long)ai, a->components, comps);
    const int64_t t = a->component_type;
    const int ok = (t == BAKE_GLTF_FLOAT && !a->normalized) ||
                   (norm_ok && a->normalized && t >= BAKE_GLTF_BYTE && t <= BAKE_GLTF_UNSIGNED_SHORT);
    if (!ok)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld is %s%s, which glTF does not allow there",
                              c->name, what, (long long)ai, a->normalized ? "normalized " : "",
                              component_name(t));
    if (a->count == 0 || a->count > GLTF_MAX_KEYS)
        return bake_error_set(c->err, a->count ? BAKE_ERR_UNSUPPORTED : BAKE_ERR_DATA,
                              "%s: %s: accessor %lld has %llu elements (1..%u are read)", c->name, what,
                              (long long)ai, (unsigned long long)a->count, GLTF_MAX_KEYS);
    if (a->sparse)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: %s: accessor %lld is sparse, which furbake does not read there",
                              c->name, what, (long long)ai);
    if (a->view < 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld has no bufferView", c->name,
                              what, (long long)ai);
    const uint8_t *data;
    uint64_t len, vstride;
    char w2[160];
    snprintf(w2, sizeof w2, "%s: accessor %lld", what, (long long)ai);
    bake_result r = view_bytes(c, w2, a->view, &data, &len, &vstride);
    if (r != BAKE_OK)
        return r;
    const uint32_t csize = component_size(t);
    const uint64_t elem = (uint64_t)comps * csize;
    const uint64_t stride = vstride ? vstride : elem;
    const uint64_t total = d->views[a->view].offset + a->offset;
    if (vstride && vstride < elem)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: byteStride %llu is smaller than an element",
                              c->name, what, (long long)ai, (unsigned long long)vstride);
    if (total % csize != 0 || stride % csize != 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld is not aligned to its component size",
                              c->name, what, (long long)ai);
    if (a->offset > len || len - a->offset < elem || (a->count - 1) > (len - a->offset - elem) / stride)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld reads past the end of bufferView %lld",
                              c->name, what, (long long)ai, (long long)a->view);
    float *f = bake_malloc(bake_mul_size(a->count, elem / csize * sizeof(float)));
    if (!f)
        return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    const uint8_t *base = data + a->offset;
    for (uint64_t i = 0; i < a->count; i++)
        for (uint32_t j = 0; j < comps; j++) {
            f[i * comps + j] = component_float(base + i * stride + j * csize, t, a->normalized);
            if (!isfinite(f[i * comps + j])) {
                bake_free(f);
                return bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: element %llu is not finite (NaN or infinite)",
                                      c->name, what, (long long)ai, (unsigned long long)i);
            }
        }
    *count = a->count;
    *out = f;
    return BAKE_OK;
}

/* The inverse of an affine column-major matrix; 0 when it is singular or not finite. */
static int affine_inverse(const double m[16], double out[16])
{
    const double a = m[0], b = m[4], cc = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + cc * (d * h - e * g);
    if (!isfinite(det) || fabs(det) < 1e-300)
        return 0;
    const double inv[9] = {/* row-major inverse of the 3x3 part */
                           (e * i - f * h) / det,  (cc * h - b * i) / det, (b * f - cc * e) / det,
                           (f * g - d * i) / det,  (a * i - cc * g) / det, (cc * d - a * f) / det,
                           (d * h - e * g) / det,  (b * g - a * h) / det,  (a * e - b * d) / det};
    memset(out, 0, 16 * sizeof *out);
    for (int row = 0; row < 3; row++) {
        for (int col = 0; col < 3; col++)
            out[col * 4 + row] = inv[row * 3 + col];
        out[12 + row] = -(inv[row * 3] * m[12] + inv[row * 3 + 1] * m[13] + inv[row * 3 + 2] * m[14]);
    }
    out[15] = 1;
    for (int k = 0; k < 16; k++)
        if (!isfinite(out[k]))
            return 0;
    return 1;
}

/* For a chain product (chain_matrix's) that does not fit in 32-bit floats:
 * the node whose local matrix first takes the product up the chain (or, when
 * inverse, its inverse) out of that range; -1 when none does. */
static int64_t chain_culprit(const ctx *c, const int64_t *parent, int64_t from, int64_t stop,
                             int with_self, int inverse)
{
    double acc[16], local[16], inv[16];
    mat_identity(acc);
    for (int64_t n = with_self ? from : parent[from]; n >= 0 && n != stop; n = parent[n]) {
        if (node_local(c, n, local) != BAKE_OK)
            return n;
        mat_mul(local, acc, acc);
        if (!f32_fits_all(acc, 16) || (inverse && (!affine_inverse(acc, inv) || !f32_fits_all(inv, 16))))
            return n;
    }
    return -1;
}

/* Checks skin si and computes its skinning matrices and joint order. */
static bake_result skin_prepare(const ctx *c, const int64_t *parent, const uint32_t *node_depth,
                                int64_t si, skin_state *st)
{
    const bake_gltf_doc *d = c->doc;
    const bake_gltf_skin *sk = &d->skins[si];
    const uint32_t J = sk->joint_count;
    if (J == 0)
        return bake_error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld has no joints", c->name, (long long)si);
    if (J > BAKE_MAX_JOINTS)
        return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: skin %lld has %u joints, more than %u",
                              c->name, (long long)si, J, BAKE_MAX_JOINTS);
    int32_t *joint_of = bake_malloc(bake_mul_size(d->node_count, sizeof *joint_of));
    uint32_t *depth = bake_calloc(J, sizeof *depth);
    float *ib = NULL;
    st->skinning = bake_malloc(bake_mul_size(J, 16 * sizeof(double)));
    st->new_index = bake_malloc(bake_mul_size(J, sizeof *st->new_index));
    st->joints = bake_calloc(J, sizeof *st->joints);
    st->joint_count = J;
    bake_result r = BAKE_OK;
    if (!joint_of || !depth || !st->skinning || !st->new_index || !st->joints) {
        r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto done;
    }
    for (uint32_t n = 0; n < d->node_count; n++)
        joint_of[n] = -1;
    for (uint32_t k = 0; k < J; k++) {
        int n = sk->joints[k];
        if (n < 0 || (uint32_t)n >= d->node_count) {
            r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld: joint %u: node %d does not exist",
                               c->name, (long long)si, k, n);
            goto done;
        }
        if (joint_of[n] >= 0) {
            r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld: node %d is joint %d and joint %u",
                               c->name, (long long)si, n, joint_of[n], k);
            goto done;
        }
        /* the scene walk's depth limit, also for joints outside the scene:
         * it bounds each joint's walk up to its ancestors */
        if (node_depth[n] > GLTF_MAX_NODE_DEPTH) {
            r = bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                               "%s: skin %lld: joint %u: node hierarchy deeper than %u at node %d",
                               c->name, (long long)si, k, GLTF_MAX_NODE_DEPTH, n);
            goto done;
        }
        joint_of[n] = (int32_t)k;
    }
    if (sk->inverse_bind_matrices >= 0) {
        char what[64];
        snprintf(what, sizeof what, "skin %lld inverseBindMatrices", (long long)si);
        uint64_t n = 0;
        r = read_data(c, what, sk->inverse_bind_matrices, 16, 1, 0, &n, &ib);
        if (r != BAKE_OK)
            goto done;
        if (n < J) {
            r = bake_error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: inverseBindMatrices accessor %lld has %llu matrices for %u joints",
                               c->name, (long long)si, (long long)sk->inverse_bind_matrices,
                               (unsigned long long)n, J);
            goto done;
        }
    }
    /* per joint: parent joint, base (non-joint nodes between), rest TRS, skinning matrix */
    int32_t *parent_joint = bake_malloc(bake_mul_size(J, sizeof *parent_joint));
    if (!parent_joint) {
        r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto done;
    }
    for (uint32_t k = 0; r == BAKE_OK && k < J; k++) {
        const int64_t node = sk->joints[k];
        int64_t up = parent[node];
        while (up >= 0 && joint_of[up] < 0)
            up = parent[up];
        parent_joint[k] = up >= 0 ? joint_of[up] : -1;
        bake_joint *o = &st->joints[k]; /* file order for now */
        double base[16], world[16], inv[16];
        r = chain_matrix(c, parent, node, up, 0, base);
        if (r == BAKE_OK)
            r = chain_matrix(c, parent, node, -1, 1, world);
        if (r == BAKE_OK)
            r = node_trs(c, node, o->translation, o->rotation, o->scale);
        if (r != BAKE_OK)
            break;
        for (int e = 0; e < 16; e++) {
            o->base[e] = (float)base[e];
            inv[e] = ib ? ib[16 * (size_t)k + e] : (e % 5 == 0 ? 1.0 : 0.0);
        }
        mat_mul(world, inv, st->skinning + 16 * (size_t)k);
        /* The vertices are baked in the rest pose, so the asset's inverse bind matrix is
         * the inverse of the rest world matrix: the rest pose skins onto itself (FORMAT.md
         * "SKIN"); the file's bind matrices live on in the baked vertices. */
        double rest_inv[16];
        if (!affine_inverse(world, rest_inv)) {
            r = bake_error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: joint %u (node %lld): its rest transform cannot be inverted "
                               "(a zero or non-finite scale)",
                               c->name, (long long)si, k, (long long)node);
            break;
        }
        for (int e = 0; e < 16; e++)
            o->inverse_bind[e] = (float)rest_inv[e];
        /* FORMAT.md "SKIN": the asset holds these as 32-bit floats, which the
         * reader takes only finite: a scale along the chain that overflows
         * (or underflows) them is the file's, named here rather than written */
        const int base_bad = !f32_fits_all(base, 16), inv_bad = !f32_fits_all(rest_inv, 16);
        if (base_bad || inv_bad) {
            int64_t at = base_bad ? chain_culprit(c, parent, node, up, 0, 0)
                                  : chain_culprit(c, parent, node, -1, 1, 1);
            r = bake_error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: joint %u (node %lld): its %s does not fit in "
                               "32-bit floats: the scale along its node chain is too large or too "
                               "small at node %lld",
                               c->name, (long long)si, k, (long long)node,
                               base_bad ? "base matrix (the nodes between it and its parent joint)"
                                        : "inverse bind matrix (the inverse of its rest transform)",
                               (long long)(at >= 0 ? at : node));
            break;
        }
    }
    /* depth = joint ancestors (acyclic: node_parents checked), then parents first, stable */
    uint32_t maxd = 0;
    for (uint32_t k = 0; r == BAKE_OK && k < J; k++) {
        uint32_t dd = 0;
        for (int32_t p = parent_joint[k]; p >= 0; p = parent_joint[p])
            dd++;
        depth[k] = dd;
        maxd = dd > maxd ? dd : maxd;
    }
    if (r == BAKE_OK) {
        uint32_t next = 0;
        for (uint32_t dd = 0; dd <= maxd; dd++)
            for (uint32_t k = 0; k < J; k++)
                if (depth[k] == dd)
                    st->new_index[k] = next++;
        bake_joint *sorted = bake_malloc(bake_mul_size(J, sizeof *sorted));
        if (!sorted) {
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        } else {
            for (uint32_t k = 0; k < J; k++) {
                sorted[st->new_index[k]] = st->joints[k];
                sorted[st->new_index[k]].parent =
                    parent_joint[k] >= 0 ? (int32_t)st->new_index[parent_joint[k]] : -1;
            }
            bake_free(st->joints);
            st->joints = sorted;
            st->ready = 1;
        }
    }
    bake_free(parent_joint);
done:
    bake_free(ib);
    bake_free(depth);
    bake_free(joint_of);
    return r;
}

/* Replaces each byte that is not part of a well-formed UTF-8 sequence with '?', in place
 * (clip names go into the asset, whose reader takes UTF-8 only). */
static void utf8_fix(char *t)
{
    unsigned char *p = (unsigned char *)t;
    while (*p) {
        const unsigned char c = *p;
        size_t len = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
        for (size_t i = 1; i < len; i++)
            if ((p[i] & 0xC0) != 0x80) /* also stops at the NUL */
                len = 0;
        if (len > 1 && ((c == 0xE0 && p[1] < 0xA0) || (c == 0xED && p[1] > 0x9F) || (c == 0xF0 && p[1] < 0x90) ||
                        (c == 0xF4 && p[1] > 0x8F)))
            len = 0;
        if (!len) {
            *p++ = '?';
            continue;
        }
        p += len;
    }
}

static const char *anim_label(const bake_gltf_animation *a) { return a->name && a->name[0] ? a->name : "unnamed"; }

/* The clips of the document whose channels move the kept skin's joints. */
static bake_result read_clips(const ctx *c, int64_t si, const skin_state *st, bake_mesh *m)
{
    const bake_gltf_doc *d = c->doc;
    bake_skin *skin = m->skin;
    int32_t *joint_of = bake_malloc(bake_mul_size(d->node_count, sizeof *joint_of));
    if (!joint_of)
        return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    for (uint32_t n = 0; n < d->node_count; n++)
        joint_of[n] = -1;
    for (uint32_t k = 0; k < d->skins[si].joint_count; k++)
        joint_of[d->skins[si].joints[k]] = (int32_t)st->new_index[k];
    bake_result r = BAKE_OK;
    skin->clips = bake_calloc(d->animation_count, sizeof *skin->clips);
    if (!skin->clips) {
        bake_free(joint_of);
        return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    }
    uint64_t total_keys = 0;
    for (uint32_t ai = 0; r == BAKE_OK && ai < d->animation_count; ai++) {
        const bake_gltf_animation *an = &d->animations[ai];
        bake_anim_clip *clip = &skin->clips[skin->clip_count];
        clip->channels = bake_calloc(an->channel_count, sizeof *clip->channels);
        if (!clip->channels || bake_mesh_set_string(&clip->name, an->name ? an->name : "") != BAKE_OK) {
            bake_free(clip->channels);
            clip->channels = NULL;
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            break;
        }
        skin->clip_count++;
        utf8_fix(clip->name);
        for (uint32_t ci = 0; ci < an->channel_count; ci++) {
            const bake_gltf_anim_channel *ch = &an->channels[ci];
            if (ch->sampler < 0 || ch->sampler >= (int64_t)an->sampler_count) {
                r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) channel %u: sampler %lld does not exist",
                                   c->name, ai, anim_label(an), ci, (long long)ch->sampler);
                break;
            }
            if (ch->target_node < -1 || ch->target_node >= (int64_t)d->node_count) {
                r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) channel %u: node %lld does not exist",
                                   c->name, ai, anim_label(an), ci, (long long)ch->target_node);
                break;
            }
            const char *path = ch->path ? ch->path : "";
            uint32_t kind = strcmp(path, "translation") == 0 ? BAKE_ANIM_TRANSLATION
                            : strcmp(path, "rotation") == 0  ? BAKE_ANIM_ROTATION
                            : strcmp(path, "scale") == 0     ? BAKE_ANIM_SCALE
                                                             : 0;
            if (strcmp(path, "weights") == 0) {
                m->left_out.morph_channels++;
                continue;
            }
            if (!kind || ch->target_node < 0 || joint_of[ch->target_node] < 0) {
                m->left_out.other_channels++;
                continue;
            }
            const bake_gltf_anim_sampler *sa = &an->samplers[ch->sampler];
            const char *ip = sa->interpolation ? sa->interpolation : "LINEAR";
            uint32_t interp = strcmp(ip, "LINEAR") == 0 ? BAKE_ANIM_LINEAR
                              : strcmp(ip, "STEP") == 0 ? BAKE_ANIM_STEP
                              : strcmp(ip, "CUBICSPLINE") == 0 ? BAKE_ANIM_CUBICSPLINE : 99;
            if (interp == 99) {
                r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) sampler %lld: unknown interpolation '%s'",
                                   c->name, ai, anim_label(an), (long long)ch->sampler, ip);
                break;
            }
            char what[BAKE_ERROR_MESSAGE_MAX / 4];
            snprintf(what, sizeof what, "animation %u (%s) sampler %lld input", ai, anim_label(an),
                     (long long)ch->sampler);
            bake_anim_channel *o = &clip->channels[clip->channel_count];
            uint64_t n = 0, nv = 0;
            r = read_data(c, what, sa->input, 1, 0, 0, &n, &o->times);
            if (r != BAKE_OK)
                break;
            clip->channel_count++; /* owns times now */
            for (uint64_t k = 0; k < n; k++)
                if ((k == 0 && o->times[0] < 0) || (k > 0 && !(o->times[k] > o->times[k - 1]))) {
                    r = bake_error_set(c->err, BAKE_ERR_DATA,
                                       "%s: %s: accessor %lld: time %llu (%g) is %s", c->name, what,
                                       (long long)sa->input, (unsigned long long)k, (double)o->times[k],
                                       k == 0 ? "negative" : "not greater than the one before (key times must increase)");
                    break;
                }
            if (r != BAKE_OK)
                break;
            const uint32_t comps = kind == BAKE_ANIM_ROTATION ? 4 : 3;
            snprintf(what, sizeof what, "animation %u (%s) sampler %lld output", ai, anim_label(an),
                     (long long)ch->sampler);
            r = read_data(c, what, sa->output, comps, 0, kind == BAKE_ANIM_ROTATION, &nv, &o->values);
            if (r != BAKE_OK)
                break;
            const uint64_t want = interp == BAKE_ANIM_CUBICSPLINE ? 3 * n : n;
            if (nv != want) {
                r = bake_error_set(c->err, BAKE_ERR_DATA,
                                   "%s: %s: accessor %lld has %llu values, %s needs %llu for %llu keys",
                                   c->name, what, (long long)sa->output, (unsigned long long)nv, ip,
                                   (unsigned long long)want, (unsigned long long)n);
                break;
            }
            if (kind == BAKE_ANIM_ROTATION) {
                /* glTF: rotation values are unit quaternions; rounding and quantisation are
                 * normalised away, a zero one is refused (tangents stay as they are) */
                const uint64_t step = interp == BAKE_ANIM_CUBICSPLINE ? 12 : 4, first = interp == BAKE_ANIM_CUBICSPLINE ? 4 : 0;
                for (uint64_t k = 0; k < n; k++) {
                    float *q = o->values + k * step + first;
                    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
                    if (!(l > 1e-6)) {
                        r = bake_error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: rotation %llu is zero",
                                           c->name, what, (long long)sa->output, (unsigned long long)k);
                        break;
                    }
                    for (int e = 0; e < 4; e++)
                        q[e] = (float)(q[e] / l);
                }
                if (r != BAKE_OK)
                    break;
            }
            total_keys += nv;
            if (total_keys > GLTF_MAX_KEYS) {
                r = bake_error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: the animations hold more than %u keys",
                                   c->name, GLTF_MAX_KEYS);
                break;
            }
            o->joint = (uint32_t)joint_of[ch->target_node];
            o->path = kind;
            o->interpolation = interp;
            o->key_count = (uint32_t)n;
            if (o->times[n - 1] > clip->duration)
                clip->duration = o->times[n - 1];
        }
        if (r == BAKE_OK && clip->channel_count == 0) {
            m->left_out.clips++;
            bake_free(clip->name);
            bake_free(clip->channels);
            memset(clip, 0, sizeof *clip);
            skin->clip_count--;
        }
    }
    bake_free(joint_of);
    return r;
}

/* A skinned instance's vertices in the rest pose, and (kept) its joints and weights. */
static bake_result skin_instance(const ctx *c, const plan *pl, const float *jsets, const float *wsets,
                                 int keep, uint32_t vbase, bake_mesh *m, float *pos, float *nrm, float *tan)
{
    const skin_state *st = &c->skins[pl->skin];
    const uint32_t vcount = (uint32_t)pl->vcount;
    for (uint32_t v = 0; v < vcount; v++) {
        uint32_t jn[4 * GLTF_MAX_JOINT_SETS];
        double wt[4 * GLTF_MAX_JOINT_SETS];
        uint32_t n = 0;
        for (uint32_t s = 0; s < pl->jw_sets; s++)
            for (int k = 0; k < 4; k++) {
                const float jf = jsets[((size_t)s * vcount + v) * 4 + k];
                const float wf = wsets[((size_t)s * vcount + v) * 4 + k];
                if (!(jf >= 0) || jf != floorf(jf) || jf >= (float)st->joint_count)
                    return bake_error_set(c->err, BAKE_ERR_DATA,
                                          PFX "vertex %u: JOINTS_%u names joint %g, skin %lld has %u joints",
                                          c->name, pl->mi, pl->pi, v, s, (double)jf, (long long)pl->skin,
                                          st->joint_count);
                if (!(wf >= 0) || !isfinite(wf))
                    return bake_error_set(c->err, BAKE_ERR_DATA,
                                          PFX "vertex %u: WEIGHTS_%u holds %g (weights are finite and not negative)",
                                          c->name, pl->mi, pl->pi, v, s, (double)wf);
                if (wf == 0)
                    continue;
                uint32_t j = (uint32_t)jf, q = 0;
                while (q < n && jn[q] != j)
                    q++;
                if (q == n) {
                    jn[n] = j;
                    wt[n++] = 0;
                }
                wt[q] += wf;
            }
        /* the strongest 4 (selection by weight, ties to the earlier) */
        for (uint32_t a = 0; a < n && a < 4; a++) {
            uint32_t best = a;
            for (uint32_t b = a + 1; b < n; b++)
                if (wt[b] > wt[best])
                    best = b;
            uint32_t tj = jn[a];
            double tw = wt[a];
            jn[a] = jn[best], wt[a] = wt[best];
            jn[best] = tj, wt[best] = tw;
        }
        if (n > 4)
            n = 4;
        double sum = 0;
        for (uint32_t a = 0; a < n; a++)
            sum += wt[a];
        if (!(sum > 0)) { /* no influence: the first joint the vertex names holds it */
            n = 1;
            jn[0] = (uint32_t)jsets[(size_t)v * 4];
            wt[0] = sum = 1;
        }
        double M[16] = {0};
        for (uint32_t a = 0; a < n; a++) {
            wt[a] /= sum;
            const double *S = st->skinning + 16 * (size_t)jn[a];
            for (int e = 0; e < 16; e++)
                M[e] += wt[a] * S[e];
        }
        if (keep) {
            for (uint32_t a = 0; a < 4; a++) {
                m->joints[4 * ((size_t)vbase + v) + a] = (uint16_t)(a < n ? st->new_index[jn[a]] : 0);
                m->weights[4 * ((size_t)vbase + v) + a] = a < n ? (float)wt[a] : 0.0f;
            }
        }
        xform x;
        xform_init(&x, M);
        x.identity = 0;
        xform_apply(&x, 1, pos + 3 * (size_t)v, nrm ? nrm + 3 * (size_t)v : NULL,
                    tan ? tan + 4 * (size_t)v : NULL);
    }
    return BAKE_OK;
}

/* --- reading a primitive instance ---------------------------------------- */

typedef struct out_cursor {
    bake_mesh *m;
    uint32_t vbase, tbase, prim;
} out_cursor;

/* Decodes a Draco primitive's stream and checks it against its accessors
 * (KHR_draco_mesh_compression: the accessors describe the decoded data). */
static bake_result draco_decode(const ctx *c, const plan *pl, const uint32_t *ids, uint32_t nids,
                                bake_gltf_draco_mesh *dm)
{
    char what[64];
    snprintf(what, sizeof what, "mesh %u primitive %u: Draco", pl->mi, pl->pi);
    const uint8_t *data;
    uint64_t len;
    bake_result r = view_bytes(c, what, pl->draco->view, &data, &len, NULL);
    if (r != BAKE_OK)
        return r;
    char label[BAKE_ERROR_MESSAGE_MAX / 2];
    snprintf(label, sizeof label, "%s: mesh %u primitive %u", c->name, pl->mi, pl->pi);
    r = bake_gltf_draco_decode(data, (size_t)len, ids, nids, label, dm, c->err);
    if (r != BAKE_OK)
        return r;
    if (dm->point_count != pl->vcount)
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              PFX "Draco stream has %u points, the POSITION accessor says %llu",
                              c->name, pl->mi, pl->pi, dm->point_count,
                              (unsigned long long)pl->vcount);
    if (3ull * dm->face_count != pl->icount)
        return bake_error_set(c->err, BAKE_ERR_DATA,
                              PFX "Draco stream has %u triangles, the indices accessor says %llu "
                              "indices",
                              c->name, pl->mi, pl->pi, dm->face_count,
                              (unsigned long long)pl->icount);
    return BAKE_OK;
}

/* Reads one attribute of an instance into out (vcount * comps floats). */
static bake_result read_attr(const ctx *c, const plan *pl, const char *name, int64_t ai, sem s,
                             uint32_t comps, const bake_gltf_draco_mesh *dm, float *out)
{
    uint32_t id;
    if (draco_has(pl->draco, name, &id)) {
        for (uint32_t k = 0; k < dm->attribute_count; k++)
            if (dm->attributes[k].unique_id == id) {
                const bake_gltf_draco_attribute *da = &dm->attributes[k];
                if (da->components != comps)
                    return bake_error_set(c->err, BAKE_ERR_DATA,
                                          PFX "Draco attribute %u (%s) has %u components, %u "
                                          "expected",
                                          c->name, pl->mi, pl->pi, id, name, da->components, comps);
                memcpy(out, da->values, (size_t)pl->vcount * comps * sizeof(float));
                return BAKE_OK;
            }
        return bake_error_set(c->err, BAKE_ERR_INTERNAL, PFX "Draco attribute %u not decoded",
                              c->name, pl->mi, pl->pi, id);
    }
    acc_view v;
    bake_result r = check_accessor(c, pl->mi, pl->pi, ai, s, comps, 0, &v);
    if (r != BAKE_OK)
        return r;
    return read_floats(c, pl->mi, pl->pi, ai, &v, out);
}

/* Reads an instance's comb into out (3 per vertex) and carries it through the instance's
 * transform as a direction (the matrix's linear part, as tangents are), keeping each vector's
 * own length (the lean's sine); a skinned instance's (mtx NULL) is taken as written. Zero where
 * the primitive has none. Non-finite values are the file's fault. */
static bake_result read_comb(const ctx *c, const plan *pl, const bake_gltf_draco_mesh *dm, const double *mtx,
                             float *out)
{
    const size_t n = (size_t)pl->vcount;
    if (pl->comb < 0) {
        memset(out, 0, 3 * n * sizeof *out);
        return BAKE_OK;
    }
    bake_result r = read_attr(c, pl, "_FUR_COMB", pl->comb, SEM_COMB, 3, dm, out);
    for (size_t v = 0; r == BAKE_OK && v < n; v++) {
        float *q = out + 3 * v;
        const double x = q[0], y = q[1], z = q[2], len = sqrt(x * x + y * y + z * z);
        if (!isfinite(len))
            return bake_error_set(c->err, BAKE_ERR_DATA, PFX "_FUR_COMB (accessor %lld) of vertex %zu is not finite",
                                  c->name, pl->mi, pl->pi, (long long)pl->comb, v);
        if (!mtx || len == 0)
            continue;
        double o[3];
        for (int k = 0; k < 3; k++)
            o[k] = mtx[k] * x + mtx[4 + k] * y + mtx[8 + k] * z;
        const double ol = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        for (int k = 0; k < 3; k++)
            q[k] = ol > 0 ? (float)(o[k] * len / ol) : 0.0f;
    }
    return r;
}

static bake_result read_instance(const ctx *c, const plan *pl, unsigned want, uint32_t uv_sets,
                                 out_cursor *oc)
{
    bake_mesh *m = oc->m;
    bake_gltf_draco_mesh dm = {0};
    uint32_t *raw = NULL;
    float *jsets = NULL;
    bake_result r = BAKE_OK;
    const uint32_t vcount = (uint32_t)pl->vcount;

    if (pl->draco) {
        uint32_t ids[4 + BAKE_MAX_UV_SETS + 2 * GLTF_MAX_JOINT_SETS], nids = 0, id;
        if (m->comb && draco_has(pl->draco, "_FUR_COMB", &id))
            ids[nids++] = id;
        if (draco_has(pl->draco, "POSITION", &id))
            ids[nids++] = id;
        if ((want & BAKE_MESH_NORMALS) && draco_has(pl->draco, "NORMAL", &id))
            ids[nids++] = id;
        if ((want & BAKE_MESH_TANGENTS) && draco_has(pl->draco, "TANGENT", &id))
            ids[nids++] = id;
        static const char *const uvn[] = {"TEXCOORD_0", "TEXCOORD_1", "TEXCOORD_2", "TEXCOORD_3"};
        for (uint32_t s = 0; s < uv_sets && s < pl->uv_count; s++)
            if (draco_has(pl->draco, uvn[s], &id))
                ids[nids++] = id;
        for (uint32_t s = 0; pl->skin >= 0 && s < pl->jw_sets; s++) {
            char jn[24], wn[24];
            snprintf(jn, sizeof jn, "JOINTS_%u", s);
            snprintf(wn, sizeof wn, "WEIGHTS_%u", s);
            if (draco_has(pl->draco, jn, &id))
                ids[nids++] = id;
            if (draco_has(pl->draco, wn, &id))
                ids[nids++] = id;
        }
        r = draco_decode(c, pl, ids, nids, &dm);
        if (r != BAKE_OK)
            goto done;
    }

    float *pos = m->positions + 3 * (size_t)oc->vbase;
    float *nrm = (want & BAKE_MESH_NORMALS) ? m->normals + 3 * (size_t)oc->vbase : NULL;
    float *tan = (want & BAKE_MESH_TANGENTS) ? m->tangents + 4 * (size_t)oc->vbase : NULL;
    r = read_attr(c, pl, "POSITION", pl->pos, SEM_POSITION, 3, &dm, pos);
    if (r == BAKE_OK && nrm)
        r = read_attr(c, pl, "NORMAL", pl->nrm, SEM_NORMAL, 3, &dm, nrm);
    if (r == BAKE_OK && tan)
        r = read_attr(c, pl, "TANGENT", pl->tan, SEM_TANGENT, 4, &dm, tan);
    static const char *const uvn[] = {"TEXCOORD_0", "TEXCOORD_1", "TEXCOORD_2", "TEXCOORD_3"};
    for (uint32_t s = 0; r == BAKE_OK && s < uv_sets; s++) {
        float *dst = m->uv[s] + 2 * (size_t)oc->vbase;
        if (s < pl->uv_count) {
            r = read_attr(c, pl, uvn[s], pl->uv[s], SEM_TEXCOORD, 2, &dm, dst);
        } else {
            /* a set this primitive lacks (or has after a gap): no UV here */
            for (size_t k = 0; k < 2 * (size_t)vcount; k++)
                dst[k] = NAN;
        }
    }
    if (r == BAKE_OK && m->comb)
        r = read_comb(c, pl, &dm, pl->skin >= 0 ? NULL : pl->m, m->comb + 3 * (size_t)oc->vbase);
    if (r != BAKE_OK)
        goto done;
    xform x;
    xform_init(&x, pl->m);
    if (pl->skin >= 0) {
        /* glTF 2.0 §3.7.3: the rest pose through the joints; the node's transform is ignored. */
        const size_t per_set = (size_t)vcount * 4;
        jsets = bake_malloc(bake_mul_size(per_set * pl->jw_sets, 2 * sizeof(float)));
        if (!jsets) {
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto done;
        }
        float *wsets = jsets + per_set * pl->jw_sets;
        for (uint32_t s = 0; r == BAKE_OK && s < pl->jw_sets; s++) {
            char jn[24], wn[24];
            snprintf(jn, sizeof jn, "JOINTS_%u", s);
            snprintf(wn, sizeof wn, "WEIGHTS_%u", s);
            r = read_attr(c, pl, jn, pl->jnt[s], SEM_JOINTS, 4, &dm, jsets + per_set * s);
            if (r == BAKE_OK)
                r = read_attr(c, pl, wn, pl->wgt[s], SEM_WEIGHTS, 4, &dm, wsets + per_set * s);
        }
        if (r == BAKE_OK)
            r = skin_instance(c, pl, jsets, wsets, pl->skin == c->kept_skin, oc->vbase, m, pos, nrm, tan);
        if (r != BAKE_OK)
            goto done;
    } else {
        xform_apply(&x, vcount, pos, nrm, tan);
    }

    /* Indices as the primitive lists them, then triangles by mode. */
    if (pl->draco) {
        raw = dm.faces;
        dm.faces = NULL;
    } else if (pl->indices >= 0) {
        raw = bake_malloc(bake_mul_size(pl->icount, sizeof *raw));
        if (!raw) {
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto done;
        }
        acc_view v;
        r = check_accessor(c, pl->mi, pl->pi, pl->indices, SEM_INDICES, 1, 0, &v);
        if (r == BAKE_OK)
            r = read_u32(c, pl->mi, pl->pi, pl->indices, &v, raw);
        if (r != BAKE_OK)
            goto done;
    }
    if (raw)
        for (uint64_t i = 0; i < pl->icount; i++)
            if (raw[i] >= vcount) {
                r = bake_error_set(c->err, BAKE_ERR_DATA,
                                   PFX "index %u (entry %llu of accessor %lld) is out of range: "
                                   "the primitive has %u vertices",
                                   c->name, pl->mi, pl->pi, raw[i], (unsigned long long)i,
                                   (long long)pl->indices, vcount);
                goto done;
            }
    const int flip = x.det < 0; /* a mirroring transform turns the winding around */
    uint32_t *tri = m->indices + 3 * (size_t)oc->tbase;
    for (uint64_t t = 0; t < pl->tris; t++) {
        uint64_t k[3];
        if (pl->mode == BAKE_GLTF_TRIANGLES) {
            k[0] = 3 * t, k[1] = 3 * t + 1, k[2] = 3 * t + 2;
        } else if (pl->mode == BAKE_GLTF_TRIANGLE_STRIP) {
            /* p_i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))} */
            k[0] = t, k[1] = t + 1 + t % 2, k[2] = t + 2 - t % 2;
        } else {
            /* fan: p_i = {v_(i+1), v_(i+2), v_0} */
            k[0] = t + 1, k[1] = t + 2, k[2] = 0;
        }
        uint32_t v[3];
        for (int j = 0; j < 3; j++)
            v[j] = (raw ? raw[k[j]] : (uint32_t)k[j]) + oc->vbase;
        tri[3 * t] = v[0];
        tri[3 * t + 1] = flip ? v[2] : v[1];
        tri[3 * t + 2] = flip ? v[1] : v[2];
        m->triangle_primitive[oc->tbase + t] = oc->prim;
    }
    bake_primitive *bp = &m->primitives[oc->prim];
    bp->mesh = (int32_t)pl->mi;
    bp->primitive = (int32_t)pl->pi;
    bp->node = (int32_t)pl->node;
    bp->material = (int32_t)pl->material;
    bp->first_triangle = oc->tbase;
    bp->triangle_count = (uint32_t)pl->tris;
    oc->vbase += vcount;
    oc->tbase += (uint32_t)pl->tris;
    oc->prim++;
done:
    bake_free(jsets);
    bake_free(raw);
    bake_gltf_draco_mesh_free(&dm);
    return r;
}

/* --- materials and images ------------------------------------------------ */

static bake_result copy_materials(const ctx *c, bake_mesh *m)
{
    const bake_gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->material_count; i++) {
        const bake_gltf_material *s = &d->materials[i];
        bake_material *o = &m->materials[i];
        if (bake_mesh_set_string(&o->name, s->name) != BAKE_OK)
            return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        if (s->base_color_len != 4)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  "%s: material %u: baseColorFactor has %u numbers, not 4", c->name,
                                  i, s->base_color_len);
        for (int k = 0; k < 4; k++)
            o->base_color[k] = (float)s->base_color[k];
        o->base_color_image = -1;
        if (s->base_color_texture >= 0) {
            if (s->base_color_texture >= d->texture_count)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      "%s: material %u: texture %lld does not exist", c->name, i,
                                      (long long)s->base_color_texture);
            int64_t img = d->texture_sources[s->base_color_texture];
            if (img < -1 || img >= d->image_count)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      "%s: texture %lld: image %lld does not exist", c->name,
                                      (long long)s->base_color_texture, (long long)img);
            /* No source: the image is in an extension (KTX2, WebP) we do not read. */
            o->base_color_image = (int32_t)img;
        }
        if (s->base_color_texcoord < 0 || s->base_color_texcoord > UINT32_MAX)
            return bake_error_set(c->err, BAKE_ERR_DATA,
                                  "%s: material %u: invalid baseColorTexture texCoord %lld",
                                  c->name, i, (long long)s->base_color_texcoord);
        o->base_color_uv = (uint32_t)s->base_color_texcoord;
    }
    return BAKE_OK;
}

static int hexval(char ch)
{
    if (ch >= '0' && ch <= '9')
        return ch - '0';
    if (ch >= 'a' && ch <= 'f')
        return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F')
        return ch - 'A' + 10;
    return -1;
}

/* The URI with %XX escapes decoded (RFC 3986 §2.1), or NULL for a %00 or
 * when out of memory. */
static char *decode_uri(const char *uri)
{
    size_t ul = strlen(uri);
    char *o = bake_malloc(ul + 1);
    if (!o)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < ul; i++) {
        int hi, lo;
        if (uri[i] == '%' && i + 2 < ul + 1 && (hi = hexval(uri[i + 1])) >= 0 &&
            (lo = hexval(uri[i + 2])) >= 0) {
            char ch = (char)(hi * 16 + lo);
            if (ch == 0) {
                bake_free(o);
                return NULL;
            }
            o[k++] = ch;
            i += 2;
        } else {
            o[k++] = uri[i];
        }
    }
    o[k] = 0;
    return o;
}

/* The largest external image file read. */
#define GLTF_MAX_IMAGE_FILE ((size_t)1 << 30)

/* Images are optional for the mesh: one that is missing or does not decode
 * keeps its reference with width 0 (validation reports it). */
static bake_result copy_images(const ctx *c, const char *dir, int decode, bake_mesh *m)
{
    const bake_gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->image_count; i++) {
        const bake_gltf_image *s = &d->images[i];
        int data_uri = strncmp(s->uri, "data:", 5) == 0 || strcmp(s->uri, GLTF_UNREADABLE_IMAGE) == 0;
        if (bake_mesh_set_string(&m->images[i].uri, data_uri ? "" : s->uri) != BAKE_OK ||
            bake_mesh_set_string(&m->images[i].name, s->name) != BAKE_OK)
            return bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        if (!decode) {
            /* not read, but a reference the rule refuses is still the asset's fault */
            if (!data_uri && s->uri[0]) {
                char *ref = decode_uri(s->uri);
                char what[32];
                snprintf(what, sizeof what, "image %u uri", i);
                bake_result r = ref ? bake_refs_check_text(c->files->refs, dir, ref, c->name,
                                                           what, c->err)
                                    : bake_error_set(c->err, BAKE_ERR_DATA,
                                                     "%s: image %u: uri holds a %%00 (NUL) escape",
                                                     c->name, i);
                bake_free(ref);
                if (r != BAKE_OK)
                    return r;
            }
            continue;
        }
        char label[BAKE_ERROR_MESSAGE_MAX / 2];
        snprintf(label, sizeof label, "%s: image %u", c->name, i);
        bake_error ierr;
        ctx ic = *c; /* a broken image is not the mesh's error: messages go to ierr */
        ic.err = &ierr;
        uint32_t w = 0, h = 0;
        uint8_t *rgba = NULL;
        bake_result r = BAKE_ERR_DATA;
        if (s->view >= 0) {
            const uint8_t *data;
            uint64_t len;
            if (view_bytes(&ic, label, s->view, &data, &len, NULL) == BAKE_OK)
                r = bake_image_load_memory(data, (size_t)len, label, &w, &h, &rgba, &ierr);
        } else if (s->bytes) {
            r = bake_image_load_memory(s->bytes, s->size, label, &w, &h, &rgba, &ierr);
        } else if (!data_uri && s->uri[0]) {
            char *ref = decode_uri(s->uri);
            if (!ref)
                return bake_error_set(c->err, BAKE_ERR_DATA,
                                      "%s: image %u: uri holds a %%00 (NUL) escape", c->name, i);
            char what[32];
            snprintf(what, sizeof what, "image %u uri", i);
            uint8_t *bytes = NULL;
            size_t nbytes = 0;
            char *dep = NULL;
            r = bake_refs_read(c->files->refs, dir, ref, c->name, what, GLTF_MAX_IMAGE_FILE,
                               &bytes, &nbytes, &dep, &ierr);
            bake_free(ref);
            if (r == BAKE_ERR_DATA || r == BAKE_ERR_NOMEM) {
                /* refused by the rule: the asset's fault, not a broken image */
                if (c->err)
                    *c->err = ierr;
                return r;
            }
            if (r == BAKE_OK) {
                r = bake_image_load_memory(bytes, nbytes, label, &w, &h, &rgba, &ierr);
                bake_free(bytes);
                if (r == BAKE_OK && bake_mesh_add_file(m, dep) != BAKE_OK) {
                    bake_free(dep);
                    bake_free(rgba);
                    return BAKE_ERR_NOMEM;
                }
            }
            bake_free(dep);
        }
        if (r == BAKE_OK)
            bake_mesh_set_image_pixels(m, i, w, h, rgba);
        else
            bake_free(rgba);
    }
    return BAKE_OK;
}

/* Required extensions furbake can honour: its own geometry ones, and those
 * that change only materials, textures or lights, which it does not read. */
static int extension_supported(const char *e)
{
    static const char *const ok[] = {"KHR_draco_mesh_compression", "KHR_mesh_quantization",
                                     "KHR_texture_basisu", "EXT_texture_webp",
                                     "KHR_lights_punctual", "KHR_materials_"};
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++) {
        size_t n = strlen(ok[i]);
        if (ok[i][n - 1] == '_' ? strncmp(e, ok[i], n) == 0 : strcmp(e, ok[i]) == 0)
            return 1;
    }
    return 0;
}

/* --- the importer -------------------------------------------------------- */

static bake_result build(const ctx *c0, const char *path, const char *dir,
                         const bake_import_desc *desc, bake_mesh **out)
{
    ctx cc = *c0;
    const ctx *c = &cc;
    int64_t *parent = NULL;
    uint32_t *node_depth = NULL;
    const bake_gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->extensions_required_count; i++)
        if (!extension_supported(d->extensions_required[i]))
            return bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                                  "%s: requires extension %s, which furbake does not support",
                                  c->name, d->extensions_required[i]);
    plans ps = {0};
    bake_result r = collect(c, &ps);
    bake_mesh *m = NULL;
    if (r != BAKE_OK)
        goto fail;
    uint64_t verts = 0, tris = 0, source_verts = 0;
    unsigned want = BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS;
    uint32_t uv_sets = 0; /* the most leading TEXCOORD_n of any instance */
    for (size_t i = 0; i < ps.n; i++) {
        const plan *pl = &ps.p[i];
        verts += pl->vcount;
        tris += pl->tris;
        source_verts += pl->vcount;
        if (pl->nrm < 0)
            want &= ~(unsigned)BAKE_MESH_NORMALS;
        if (pl->tan < 0)
            want &= ~(unsigned)BAKE_MESH_TANGENTS;
        if (pl->uv_count > uv_sets)
            uv_sets = pl->uv_count;
        if (verts > GLTF_MAX_OUT_VERTICES || tris > GLTF_MAX_OUT_TRIANGLES) {
            r = bake_error_set(c->err, BAKE_ERR_UNSUPPORTED,
                               "%s: the scene has more than %u vertices or triangles", c->name,
                               GLTF_MAX_OUT_VERTICES);
            goto fail;
        }
    }
    if (tris == 0) {
        r = bake_error_set(c->err, BAKE_ERR_EMPTY,
                           "%s: no triangles (%zu primitive instances in the %s)", c->name, ps.n,
                           d->scene_count ? "scene" : "file's meshes");
        goto fail;
    }
    m = bake_mesh_create(path, (uint32_t)verts, (uint32_t)tris, want, uv_sets, (uint32_t)ps.n,
                         d->material_count, d->image_count);
    if (!m) {
        r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto fail;
    }
    m->source_vertex_count = source_verts;
    for (size_t i = 0; i < ps.n && !m->comb; i++)
        if (ps.p[i].comb >= 0 && !(m->comb = bake_malloc(bake_mul_size(m->vertex_count, 3 * sizeof *m->comb)))) {
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto fail;
        }
    /* Skins: every skin an instance uses places its vertices; one skin is kept
     * when every instance is skinned by it. */
    int any_skin = 0;
    cc.kept_skin = ps.n ? ps.p[0].skin : -1;
    for (size_t i = 0; i < ps.n; i++) {
        any_skin |= ps.p[i].skin >= 0;
        if (ps.p[i].skin != cc.kept_skin)
            cc.kept_skin = -1;
        m->left_out.morph_targets += ps.p[i].targets;
    }
    if (any_skin) {
        r = node_parents(c, &parent, &node_depth);
        if (r == BAKE_OK && !(cc.skins = bake_calloc(d->skin_count, sizeof *cc.skins)))
            r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        for (size_t i = 0; r == BAKE_OK && i < ps.n; i++)
            if (ps.p[i].skin >= 0 && !cc.skins[ps.p[i].skin].ready)
                r = skin_prepare(c, parent, node_depth, ps.p[i].skin, &cc.skins[ps.p[i].skin]);
        if (r != BAKE_OK)
            goto fail;
        if (cc.kept_skin < 0) {
            for (uint32_t k = 0; k < d->skin_count; k++)
                m->left_out.skins += cc.skins[k].ready;
        } else {
            m->joints = bake_malloc(bake_mul_size(m->vertex_count, 4 * sizeof *m->joints));
            m->weights = bake_malloc(bake_mul_size(m->vertex_count, 4 * sizeof *m->weights));
            m->skin = bake_calloc(1, sizeof *m->skin);
            if (!m->joints || !m->weights || !m->skin) {
                r = bake_error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
                goto fail;
            }
            skin_state *st = &cc.skins[cc.kept_skin];
            m->skin->joint_count = st->joint_count;
            m->skin->joints = st->joints;
            st->joints = NULL;
            r = read_clips(c, cc.kept_skin, st, m);
            if (r != BAKE_OK)
                goto fail;
        }
    }
    if (cc.kept_skin < 0) /* animations only move kept joints */
        for (uint32_t a = 0; a < d->animation_count; a++)
            for (uint32_t k = 0; k < d->animations[a].channel_count; k++) {
                const char *pth = d->animations[a].channels[k].path;
                if (pth && strcmp(pth, "weights") == 0)
                    m->left_out.morph_channels++;
                else
                    m->left_out.other_channels++;
            }
    out_cursor oc = {m, 0, 0, 0};
    for (size_t i = 0; i < ps.n; i++) {
        r = read_instance(c, &ps.p[i], want, uv_sets, &oc);
        if (r != BAKE_OK)
            goto fail;
    }
    r = copy_materials(c, m);
    if (r == BAKE_OK)
        r = copy_images(c, dir, !desc->skip_images, m);
    /* External buffers are files the mesh depends on (depfiles). */
    for (uint32_t i = 0; r == BAKE_OK && i < c->files->dep_count; i++)
        if (bake_mesh_add_file(m, c->files->deps[i]) != BAKE_OK)
            r = BAKE_ERR_NOMEM;
    if (r != BAKE_OK)
        goto fail;
    bake_free(ps.p);
    bake_free(parent);
    bake_free(node_depth);
    skin_states_free(cc.skins, d->skin_count);
    *out = m;
    return BAKE_OK;
fail:
    bake_free(ps.p);
    bake_free(parent);
    bake_free(node_depth);
    skin_states_free(cc.skins, d->skin_count);
    bake_mesh_free(m);
    return r;
}

/* tinygltf's only way to a file: a buffer's uri, under the rule. */
static bake_result read_buffer_file(void *user, const char *uri, uint8_t **data, size_t *size,
                                    bake_error *err)
{
    gltf_files *f = user;
    char what[32];
    snprintf(what, sizeof what, "buffer uri");
    char *dep = NULL;
    bake_result r = bake_refs_read(f->refs, f->dir, uri, f->name, what, GLTF_MAX_FILE_SIZE, data,
                                   size, &dep, err);
    if (r != BAKE_OK)
        return r;
    if (f->dep_count == f->dep_cap) {
        uint32_t cap = f->dep_cap ? 2 * f->dep_cap : 4;
        char **d = cap < f->dep_cap ? NULL : bake_realloc(f->deps, bake_mul_size(cap, sizeof *d));
        if (!d) {
            bake_free(dep);
            bake_free(*data);
            *data = NULL;
            return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", f->name);
        }
        f->deps = d;
        f->dep_cap = cap;
    }
    f->deps[f->dep_count++] = dep;
    return BAKE_OK;
}

bake_result bake_import_gltf(const char *path, const bake_import_desc *desc, bake_mesh **out,
                             bake_error *err)
{
    static const bake_import_desc defaults = {0};
    *out = NULL;
    if (!desc)
        desc = &defaults;
    const char *name = bake_path_basename(path);
    uint8_t *file = NULL, *composed = NULL;
    char *rewritten = NULL, *dir = NULL;
    size_t size = 0;
    gltf_draco_table draco = {0};
    bake_gltf_doc *doc = NULL;
    bake_refs refs = {0};
    gltf_files files = {0};

    bake_result r = gltf_read_file(path, name, &file, &size, err);
    if (r != BAKE_OK)
        return r;
    /* The container is told by its magic; a .glb that is not one says so. */
    const int binary = gltf_is_glb(file, size);
    const size_t ext_len = strlen(name);
    if (!binary && bake_file_kind_of(path) == BAKE_FILE_GLTF && ext_len >= 4 &&
        (name[ext_len - 1] | 0x20) == 'b' && name[ext_len - 4] == '.') {
        r = bake_error_set(err, BAKE_ERR_FORMAT, "%s: not a GLB file (bad magic)", name);
        goto done;
    }
    gltf_glb glb = {0};
    const uint8_t *json = file;
    size_t json_size = size;
    if (binary) {
        r = gltf_glb_split(name, file, size, &glb, err);
        if (r != BAKE_OK)
            goto done;
        json = glb.json;
        json_size = glb.json_size;
    }
    size_t rewritten_size = 0;
    r = gltf_json_prepass(name, json, json_size, &draco, &rewritten, &rewritten_size, err);
    if (r != BAKE_OK)
        goto done;
    if (rewritten) {
        json = (const uint8_t *)rewritten;
        json_size = rewritten_size;
    }
    const uint8_t *bytes = json;
    size_t bytes_size = json_size;
    if (binary) {
        /* tinygltf gets a canonical container: JSON, then BIN if not empty. */
        r = gltf_glb_compose(name, json, json_size, glb.bin, glb.has_bin ? glb.bin_size : 0,
                             &composed, &bytes_size, err);
        if (r != BAKE_OK)
            goto done;
        bytes = composed;
    }
    const char *slash = strrchr(path, '/');
    const char *dir_src = slash ? path : ".";
    size_t dl = !slash ? 1 : slash == path ? 1 : (size_t)(slash - path);
    dir = bake_malloc(dl + 1);
    if (!dir) {
        r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        goto done;
    }
    memcpy(dir, dir_src, dl);
    dir[dl] = 0;
    r = bake_refs_init(&refs, path, desc, err);
    if (r != BAKE_OK)
        goto done;
    files.refs = &refs;
    files.dir = dir;
    files.name = name;
    r = bake_gltf_doc_load(bytes, bytes_size, binary, read_buffer_file, &files, name, &doc, err);
    if (r != BAKE_OK)
        goto done;
    if (doc->mesh_count != draco.mesh_count || (doc->mesh_count && !draco.mesh_first)) {
        r = bake_error_set(err, BAKE_ERR_FORMAT, "%s: meshes could not be read", name);
        goto done;
    }
    for (uint32_t mi = 0; mi < doc->mesh_count; mi++)
        if (doc->meshes[mi].primitive_count != draco.mesh_first[mi + 1] - draco.mesh_first[mi]) {
            r = bake_error_set(err, BAKE_ERR_FORMAT, "%s: mesh %u: primitives could not be read",
                               name, mi);
            goto done;
        }
    ctx c = {name, &files, doc, &draco, err, 0, NULL, -1};
    for (uint32_t i = 0; i < doc->extensions_used_count; i++)
        if (strcmp(doc->extensions_used[i], "KHR_mesh_quantization") == 0)
            c.quantized = 1;
    r = build(&c, path, dir, desc, out);
done:
    for (uint32_t i = 0; i < files.dep_count; i++)
        bake_free(files.deps[i]);
    bake_free(files.deps);
    bake_refs_free(&refs);
    bake_gltf_doc_free(doc);
    gltf_draco_table_free(&draco);
    bake_free(dir);
    bake_free(rewritten);
    bake_free(composed);
    bake_free(file);
    return r;
}
