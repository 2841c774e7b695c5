// draco_bridge.cpp — dracomesh.h over Draco's decoder. Converts the decoded
// mesh into plain arrays; no other logic. Every exception is caught and
// returned as a result code.
#include "dracomesh.h"
#include "core.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/mesh/mesh.h>

#include <cstring>
#include <new>
#include <string>

namespace {

bake__draco_attr_type type_of(draco::GeometryAttribute::Type t)
{
    switch (t) {
    case draco::GeometryAttribute::POSITION: return BAKE_DRACO_POSITION;
    case draco::GeometryAttribute::NORMAL: return BAKE_DRACO_NORMAL;
    case draco::GeometryAttribute::COLOR: return BAKE_DRACO_COLOR;
    case draco::GeometryAttribute::TEX_COORD: return BAKE_DRACO_TEX_COORD;
    case draco::GeometryAttribute::GENERIC: return BAKE_DRACO_GENERIC;
    default: return BAKE_DRACO_OTHER;
    }
}

bake_result copy_mesh(const char *name, const draco::Mesh &mesh, bake__dracomesh *out,
                      bake_error *err)
{
    out->point_count = mesh.num_points();
    out->face_count = mesh.num_faces();
    out->faces = (uint32_t *)bake__malloc(bake__mul_size(out->face_count, 3 * sizeof(uint32_t)));
    const int32_t na = mesh.num_attributes();
    out->attributes = (bake__draco_attribute *)bake__calloc(na > 0 ? (size_t)na : 0,
                                                          sizeof(bake__draco_attribute));
    if (!out->faces || !out->attributes)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    for (uint32_t f = 0; f < out->face_count; f++) {
        const draco::Mesh::Face &face = mesh.face(draco::FaceIndex(f));
        for (int k = 0; k < 3; k++)
            out->faces[3 * (size_t)f + (size_t)k] = face[k].value();
    }
    for (int32_t a = 0; a < na; a++) {
        const draco::PointAttribute *att = mesh.attribute(a);
        if (!att)
            continue;
        /* Draco's bool conversion loads the stored bytes as C++ bool (undefined for any
         * byte but 0 and 1: found by fuzzing); no mesh attribute we read is boolean. */
        switch (att->data_type()) {
        case draco::DT_INT8: case draco::DT_UINT8: case draco::DT_INT16: case draco::DT_UINT16:
        case draco::DT_INT32: case draco::DT_UINT32: case draco::DT_INT64: case draco::DT_UINT64:
        case draco::DT_FLOAT32: case draco::DT_FLOAT64:
            break;
        default:
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: attribute %d: data type %d is not a number type", name,
                                  (int)a, (int)att->data_type());
        }
        bake__draco_attribute *dst = &out->attributes[out->attribute_count++];
        dst->type = type_of(att->attribute_type());
        dst->components = att->num_components();
        dst->value_count = (uint32_t)att->size();
        dst->values = (float *)bake__malloc(
            bake__mul_size(dst->value_count, bake__mul_size(dst->components, sizeof(float))));
        dst->point_value = (uint32_t *)bake__malloc(bake__mul_size(out->point_count, sizeof(uint32_t)));
        if (!dst->values || !dst->point_value)
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        for (uint32_t v = 0; v < dst->value_count; v++)
            if (!att->ConvertValue<float>(draco::AttributeValueIndex(v), (int8_t)dst->components,
                                          &dst->values[(size_t)v * dst->components]))
                return bake__error_set(err, BAKE_ERR_FORMAT,
                                      "%s: attribute %d: value %u cannot be converted to float",
                                      name, (int)a, v);
        for (uint32_t p = 0; p < out->point_count; p++)
            dst->point_value[p] = att->mapped_index(draco::PointIndex(p)).value();
    }
    return BAKE_OK;
}

} // namespace

extern "C" void bake__dracomesh_free(bake__dracomesh *m)
{
    if (!m)
        return;
    bake_free(m->faces);
    if (m->attributes)
        for (uint32_t a = 0; a < m->attribute_count; a++) {
            bake_free(m->attributes[a].values);
            bake_free(m->attributes[a].point_value);
        }
    bake_free(m->attributes);
    std::memset(m, 0, sizeof *m);
}

extern "C" bake_result bake__dracomesh_decode(const char *name, const void *data, size_t size,
                                             bake__dracomesh *out, bake_error *err)
{
    std::memset(out, 0, sizeof *out);
    try {
        draco::DecoderBuffer buf;
        buf.Init((const char *)data, size);
        auto kind = draco::Decoder::GetEncodedGeometryType(&buf);
        if (!kind.ok())
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a Draco file: %s", name,
                                  kind.status().error_msg());
        if (kind.value() == draco::POINT_CLOUD)
            return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                                  "%s: a Draco point cloud, not a mesh (no faces)", name);
        if (kind.value() != draco::TRIANGULAR_MESH)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: unknown Draco geometry type %d",
                                  name, (int)kind.value());
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&buf);
        if (!decoded.ok())
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: Draco cannot decode it: %s", name,
                                  decoded.status().error_msg());
        std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        if (!mesh)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: Draco decoded no mesh", name);
        bake_result r = copy_mesh(name, *mesh, out, err);
        if (r != BAKE_OK)
            bake__dracomesh_free(out);
        return r;
    } catch (const std::bad_alloc &) {
        bake__dracomesh_free(out);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory while decoding", name);
    } catch (const std::exception &e) {
        bake__dracomesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: Draco failed: %s", name, e.what());
    } catch (...) {
        bake__dracomesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: Draco failed", name);
    }
}
