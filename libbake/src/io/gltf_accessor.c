/* gltf_accessor.c — glTF accessors (glTF 2.0 §3.6.2): each is checked against
 * its bufferView and buffer (type, alignment, bounds, sparse data) before a
 * byte is read, then read as floats or indices. */
#include "gltf_import.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const sem_names[] = {"POSITION", "NORMAL", "TANGENT", "TEXCOORD", "indices",
                                        "JOINTS",   "WEIGHTS", "_FUR_COMB"};

uint32_t gltf_component_size(int64_t type)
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

const char *gltf_component_name(int64_t type)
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
float gltf_component_float(const uint8_t *p, int64_t type, int normalized)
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
bake_result gltf_view_bytes(const ctx *c, const char *what, int64_t vi, const uint8_t **data,
                            uint64_t *len, uint64_t *stride)
{
    const bake__gltf_doc *d = c->doc;
    if (vi < 0 || vi >= d->view_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: bufferView %lld does not exist",
                              c->name, what, (long long)vi);
    const bake__gltf_view *v = &d->views[vi];
    if (v->buffer < 0 || v->buffer >= d->buffer_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: bufferView %lld: buffer %lld does not exist",
                              c->name, (long long)vi, (long long)v->buffer);
    const bake__gltf_buffer *b = &d->buffers[v->buffer];
    if (v->length == 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: bufferView %lld has byteLength 0",
                              c->name, (long long)vi);
    if (v->offset > b->size || v->length > b->size - v->offset)
        return bake__error_set(c->err, BAKE_ERR_DATA,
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

/* Checks accessor ai as an attribute/index accessor of semantic s with comps
 * components: type, alignment (glTF 2.0 §3.6.2.4), and that every element and
 * the sparse data lie inside their bufferViews. declared_only: a Draco
 * attribute, whose data is in the compressed stream (type and count only). */
bake_result gltf_check_accessor(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, sem s,
                                uint32_t comps, int declared_only, acc_view *out)
{
    const bake__gltf_doc *d = c->doc;
    memset(out, 0, sizeof *out);
    if (ai < 0 || ai >= d->accessor_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, PFX "%s accessor %lld does not exist", c->name,
                              mi, pi, sem_names[s], (long long)ai);
    const bake__gltf_accessor *a = &d->accessors[ai];
    out->a = a;
    if (a->components != comps || a->is_matrix)
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              PFX "accessor %lld (%s) has %u components, %u expected", c->name, mi,
                              pi, (long long)ai, sem_names[s], a->components, comps);
    if (!type_allowed(s, a->component_type, a->normalized, c->quantized))
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              PFX "accessor %lld (%s) is %s%s, which glTF does not allow there",
                              c->name, mi, pi, (long long)ai, sem_names[s],
                              a->normalized ? "normalized " : "", gltf_component_name(a->component_type));
    if (a->count == 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, PFX "accessor %lld has count 0", c->name, mi,
                              pi, (long long)ai);
    uint64_t limit = s == SEM_INDICES ? 3ull * GLTF_MAX_OUT_TRIANGLES + 2 : GLTF_MAX_OUT_VERTICES;
    if (a->count > limit)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "accessor %lld has %llu elements, more than furbake reads",
                              c->name, mi, pi, (long long)ai, (unsigned long long)a->count);
    out->csize = gltf_component_size(a->component_type);
    out->comps = comps;
    if (declared_only)
        return BAKE_OK;
    const uint64_t elem = (uint64_t)comps * out->csize;
    char what[96];
    snprintf(what, sizeof what, "mesh %u primitive %u: accessor %lld", mi, pi, (long long)ai);
    if (a->view >= 0) {
        const uint8_t *data;
        uint64_t len, vstride;
        bake_result r = gltf_view_bytes(c, what, a->view, &data, &len, &vstride);
        if (r != BAKE_OK)
            return r;
        if (s == SEM_INDICES && vstride != 0)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "index accessor %lld: bufferView %lld has a byteStride", c->name,
                                  mi, pi, (long long)ai, (long long)a->view);
        if (vstride != 0 && vstride < elem)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: byteStride %llu of bufferView %lld is smaller "
                                  "than an element (%llu bytes)",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)vstride,
                                  (long long)a->view, (unsigned long long)elem);
        const uint64_t stride = vstride ? vstride : elem;
        const uint64_t total = d->views[a->view].offset + a->offset;
        if (a->offset % out->csize != 0 || total % out->csize != 0)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: byte offset %llu is not a multiple of its "
                                  "component size %u",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)total,
                                  out->csize);
        /* glTF 2.0 §3.6.2.4: vertex attribute elements are 4-byte aligned. */
        if (s != SEM_INDICES && (total % 4 != 0 || stride % 4 != 0))
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld (%s) is not aligned to 4 bytes", c->name, mi,
                                  pi, (long long)ai, sem_names[s]);
        if (a->offset > len || len - a->offset < elem ||
            (a->count - 1) > (len - a->offset - elem) / stride)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld reads past the end of bufferView %lld",
                                  c->name, mi, pi, (long long)ai, (long long)a->view);
        out->base = data + a->offset;
        out->stride = stride;
    }
    if (a->sparse) {
        /* glTF 2.0 §3.6.2.3 (sparse accessors). */
        if (a->sparse_count < 1 || (uint64_t)a->sparse_count > a->count)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse count %lld is outside 1..%llu", c->name,
                                  mi, pi, (long long)ai, (long long)a->sparse_count,
                                  (unsigned long long)a->count);
        uint32_t isize = gltf_component_size(a->sparse_indices_type);
        if (a->sparse_indices_type != BAKE_GLTF_UNSIGNED_BYTE &&
            a->sparse_indices_type != BAKE_GLTF_UNSIGNED_SHORT &&
            a->sparse_indices_type != BAKE_GLTF_UNSIGNED_INT)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse indices are %s", c->name, mi, pi,
                                  (long long)ai, gltf_component_name(a->sparse_indices_type));
        const int64_t views[2] = {a->sparse_indices_view, a->sparse_values_view};
        const int64_t offs[2] = {a->sparse_indices_offset, a->sparse_values_offset};
        const uint64_t sizes[2] = {isize, elem};
        const char *parts[2] = {"sparse indices", "sparse values"};
        for (int k = 0; k < 2; k++) {
            const uint8_t *data;
            uint64_t len, vstride;
            char w2[128];
            snprintf(w2, sizeof w2, "%s %s", what, parts[k]);
            bake_result r = gltf_view_bytes(c, w2, views[k], &data, &len, &vstride);
            if (r != BAKE_OK)
                return r;
            if (vstride != 0)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld: %s bufferView %lld has a byteStride",
                                      c->name, mi, pi, (long long)ai, parts[k], (long long)views[k]);
            const uint64_t need = (uint64_t)a->sparse_count * sizes[k];
            const uint64_t vtotal = d->views[views[k]].offset + (uint64_t)offs[k];
            if (offs[k] < 0 || (uint64_t)offs[k] > len || len - (uint64_t)offs[k] < need)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld: %s read past the end of bufferView %lld",
                                      c->name, mi, pi, (long long)ai, parts[k], (long long)views[k]);
            if (vtotal % (k == 0 ? isize : out->csize) != 0)
                return bake__error_set(c->err, BAKE_ERR_DATA,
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
    const bake__gltf_accessor *a = v->a;
    const uint32_t isize = gltf_component_size(a->sparse_indices_type);
    const uint64_t elem = (uint64_t)v->comps * v->csize;
    uint64_t prev = 0;
    for (uint64_t k = 0; k < (uint64_t)a->sparse_count; k++) {
        uint64_t idx = component_u32(v->sparse_indices + k * isize, a->sparse_indices_type);
        if (idx >= a->count || (k > 0 && idx <= prev))
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld: sparse index %llu (entry %llu) is out of range "
                                  "or not increasing",
                                  c->name, mi, pi, (long long)ai, (unsigned long long)idx,
                                  (unsigned long long)k);
        prev = idx;
        const uint8_t *src = v->sparse_values + k * elem;
        for (uint32_t j = 0; j < v->comps; j++) {
            if (fout)
                fout[idx * v->comps + j] =
                    gltf_component_float(src + j * v->csize, a->component_type, a->normalized);
            else
                uout[idx] = component_u32(src, a->component_type);
        }
    }
    return BAKE_OK;
}

/* Reads a checked accessor as count * comps floats. */
bake_result gltf_read_floats(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai,
                             const acc_view *v, float *out)
{
    const bake__gltf_accessor *a = v->a;
    if (v->base && a->component_type == BAKE_GLTF_FLOAT) { /* the bits as they are: copied */
        const size_t row = (size_t)v->comps * 4;
        if (v->stride == row)
            memcpy(out, v->base, (size_t)a->count * row);
        else
            for (uint64_t i = 0; i < a->count; i++)
                memcpy(out + i * v->comps, v->base + i * v->stride, row);
        return a->sparse ? read_sparse(c, mi, pi, ai, v, out, NULL) : BAKE_OK;
    }
    for (uint64_t i = 0; i < a->count; i++)
        for (uint32_t j = 0; j < v->comps; j++)
            out[i * v->comps + j] =
                v->base ? gltf_component_float(v->base + i * v->stride + j * v->csize, a->component_type,
                                          a->normalized)
                        : 0.0f; /* glTF 2.0 §3.6.2.1: no bufferView: zeros */
    return a->sparse ? read_sparse(c, mi, pi, ai, v, out, NULL) : BAKE_OK;
}

bake_result gltf_read_u32(const ctx *c, uint32_t mi, uint32_t pi, int64_t ai, const acc_view *v,
                          uint32_t *out)
{
    const bake__gltf_accessor *a = v->a;
    if (v->base && a->component_type == BAKE_GLTF_UNSIGNED_INT && v->stride == 4)
        memcpy(out, v->base, (size_t)a->count * 4); /* tightly packed u32: copied */
    else
        for (uint64_t i = 0; i < a->count; i++)
            out[i] = v->base ? component_u32(v->base + i * v->stride, a->component_type) : 0;
    return a->sparse ? read_sparse(c, mi, pi, ai, v, NULL, out) : BAKE_OK;
}


/* Reads a non-mesh accessor (skins, animations) as floats: comps per element
 * (a MAT4 when matrix), FLOAT, or normalized integers when norm_ok (glTF 2.0
 * §3.11: rotation outputs). Sparse accessors are not read. */
bake_result gltf_read_data(const ctx *c, const char *what, int64_t ai, uint32_t comps, int matrix,
                           int norm_ok, uint64_t *count, float **out)
{
    const bake__gltf_doc *d = c->doc;
    *out = NULL;
    if (ai < 0 || ai >= d->accessor_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld does not exist", c->name,
                              what, (long long)ai);
    const bake__gltf_accessor *a = &d->accessors[ai];
    if (a->components != comps || a->is_matrix != matrix)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld has %u components, %u expected",
                              c->name, what, (long long)ai, a->components, comps);
    const int64_t t = a->component_type;
    const int ok = (t == BAKE_GLTF_FLOAT && !a->normalized) ||
                   (norm_ok && a->normalized && t >= BAKE_GLTF_BYTE && t <= BAKE_GLTF_UNSIGNED_SHORT);
    if (!ok)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld is %s%s, which glTF does not allow there",
                              c->name, what, (long long)ai, a->normalized ? "normalized " : "",
                              gltf_component_name(t));
    if (a->count == 0 || a->count > GLTF_MAX_KEYS)
        return bake__error_set(c->err, a->count ? BAKE_ERR_UNSUPPORTED : BAKE_ERR_DATA,
                              "%s: %s: accessor %lld has %llu elements (1..%u are read)", c->name, what,
                              (long long)ai, (unsigned long long)a->count, GLTF_MAX_KEYS);
    if (a->sparse)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: %s: accessor %lld is sparse, which furbake does not read there",
                              c->name, what, (long long)ai);
    if (a->view < 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld has no bufferView", c->name,
                              what, (long long)ai);
    const uint8_t *data;
    uint64_t len, vstride;
    char w2[160];
    snprintf(w2, sizeof w2, "%s: accessor %lld", what, (long long)ai);
    bake_result r = gltf_view_bytes(c, w2, a->view, &data, &len, &vstride);
    if (r != BAKE_OK)
        return r;
    const uint32_t csize = gltf_component_size(t);
    const uint64_t elem = (uint64_t)comps * csize;
    const uint64_t stride = vstride ? vstride : elem;
    const uint64_t total = d->views[a->view].offset + a->offset;
    if (vstride && vstride < elem)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: byteStride %llu is smaller than an element",
                              c->name, what, (long long)ai, (unsigned long long)vstride);
    if (total % csize != 0 || stride % csize != 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld is not aligned to its component size",
                              c->name, what, (long long)ai);
    if (a->offset > len || len - a->offset < elem || (a->count - 1) > (len - a->offset - elem) / stride)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld reads past the end of bufferView %lld",
                              c->name, what, (long long)ai, (long long)a->view);
    float *f = bake__malloc(bake__mul_size(a->count, elem / csize * sizeof(float)));
    if (!f)
        return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    const uint8_t *base = data + a->offset;
    for (uint64_t i = 0; i < a->count; i++)
        for (uint32_t j = 0; j < comps; j++) {
            f[i * comps + j] = gltf_component_float(base + i * stride + j * csize, t, a->normalized);
            if (!isfinite(f[i * comps + j])) {
                bake_free(f);
                return bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: element %llu is not finite (NaN or infinite)",
                                      c->name, what, (long long)ai, (unsigned long long)i);
            }
        }
    *count = a->count;
    *out = f;
    return BAKE_OK;
}
