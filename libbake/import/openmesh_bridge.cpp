// openmesh_bridge.cpp — polymesh.h over OpenMesh's format readers (OBJ, PLY,
// OFF, STL). Records what the readers report into plain arrays; no other logic
// (see polymesh.h for why we do not build an OpenMesh mesh). Every exception is
// caught and returned as a result code.
#include "polymesh.h"
#include "core.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/Options.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/Mesh/ArrayKernel.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

// The OFF reader's stream read takes the header flags (NOFF, STOFF, COFF, ...)
// from reader state that only can_u_read sets: publicly from a file name (it
// opens the file), privately from a stream. A mesh read from memory has no
// file, so the stream overload is reached the one standard way that passes an
// access check: a member pointer named in an explicit instantiation
// ([temp.spec.general]: access is not checked there).
using OffHeaderFn = bool (OpenMesh::IO::_OFFReader_::*)(std::istream &) const;
struct OffHeaderTag {
    friend OffHeaderFn off_header_fn(OffHeaderTag);
};
template <OffHeaderFn F> struct OffHeaderAccess {
    friend OffHeaderFn off_header_fn(OffHeaderTag) { return F; }
};
template struct OffHeaderAccess<&OpenMesh::IO::_OFFReader_::can_u_read>;

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// Records the readers' calls. Handles are our own indices; the readers only
// pass them back to us.
class Recorder final : public OpenMesh::IO::BaseImporter {
public:
    std::vector<float> pos, vnormal, vuv;
    bool any_vnormal = false, any_vuv = false;
    std::vector<uint64_t> face_first{0};
    std::vector<int64_t> corner_vertex;
    std::vector<float> cnormal, cuv;
    std::vector<uint32_t> face_uv_count;
    bool any_cnormal = false, any_cuv = false;
    bool has_declared = false;
    uint64_t declared_v = 0, declared_f = 0;
    // Holds only the custom properties the PLY reader creates (Options::Custom);
    // its vertex/face counts follow ours so the property vectors have room.
    OpenMesh::ArrayKernel props;

    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f &p) override
    {
        OpenMesh::VertexHandle vh = add_vertex();
        set_point(vh, p);
        return vh;
    }
    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d &p) override
    {
        return add_vertex(OpenMesh::Vec3f((float)p[0], (float)p[1], (float)p[2]));
    }
    OpenMesh::VertexHandle add_vertex() override
    {
        const int idx = (int)(pos.size() / 3);
        pos.insert(pos.end(), {0.0f, 0.0f, 0.0f});
        vnormal.insert(vnormal.end(), {kNaN, kNaN, kNaN});
        vuv.insert(vuv.end(), {kNaN, kNaN});
        props.new_vertex();
        return OpenMesh::VertexHandle(idx);
    }
    OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override
    {
        return OpenMesh::HalfedgeHandle(); // only the OM format reader builds edges
    }

    OpenMesh::FaceHandle add_face(const VHandles &vs) override
    {
        const size_t f = face_first.size() - 1;
        for (const OpenMesh::VertexHandle &vh : vs) {
            corner_vertex.push_back(vh.idx());
            auto it = pending_normal_.find(vh.idx());
            if (it != pending_normal_.end()) {
                cnormal.insert(cnormal.end(), {it->second[0], it->second[1], it->second[2]});
                any_cnormal = true;
            } else {
                cnormal.insert(cnormal.end(), {kNaN, kNaN, kNaN});
            }
            cuv.insert(cuv.end(), {kNaN, kNaN});
        }
        pending_normal_.clear();
        face_first.push_back(corner_vertex.size());
        face_uv_count.push_back(0);
        props.new_face();
        return OpenMesh::FaceHandle((int)f);
    }
    OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override
    {
        return OpenMesh::FaceHandle();
    }

    void add_face_texcoords(OpenMesh::FaceHandle fh, OpenMesh::VertexHandle,
                            const std::vector<OpenMesh::Vec2f> &tc) override
    {
        if (!face_ok(fh) || tc.empty())
            return;
        const uint64_t first = face_first[(size_t)fh.idx()];
        const uint64_t n = face_first[(size_t)fh.idx() + 1] - first;
        face_uv_count[(size_t)fh.idx()] = (uint32_t)tc.size();
        for (size_t i = 0; i < tc.size() && i < n; i++) {
            cuv[2 * (first + i)] = tc[i][0];
            cuv[2 * (first + i) + 1] = tc[i][1];
        }
        any_cuv = true;
    }
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                            const std::vector<OpenMesh::Vec3f> &) override
    {
    }
    void set_face_texindex(OpenMesh::FaceHandle, int) override {}

    void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f &p) override
    {
        if (!vertex_ok(vh))
            return;
        for (int k = 0; k < 3; k++)
            pos[3 * (size_t)vh.idx() + (size_t)k] = p[k];
    }
    void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}

    void set_normal(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f &n) override
    {
        // OBJ: called once per corner just before add_face (the corner's vn);
        // PLY/OFF: once per vertex. Keep both readings; import_poly.c picks.
        pending_normal_[vh.idx()] = n;
        if (!vertex_ok(vh))
            return;
        for (int k = 0; k < 3; k++)
            vnormal[3 * (size_t)vh.idx() + (size_t)k] = n[k];
        any_vnormal = true;
    }
    void set_normal(OpenMesh::VertexHandle vh, const OpenMesh::Vec3d &n) override
    {
        set_normal(vh, OpenMesh::Vec3f((float)n[0], (float)n[1], (float)n[2]));
    }
    void set_texcoord(OpenMesh::VertexHandle vh, const OpenMesh::Vec2f &t) override
    {
        if (!vertex_ok(vh))
            return;
        vuv[2 * (size_t)vh.idx()] = t[0];
        vuv[2 * (size_t)vh.idx() + 1] = t[1];
        any_vuv = true;
    }
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f &) override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f &) override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f &) override {}
    void request_face_texcoords2D() override {}

    // Colours, status, face normals: the bake mesh has no place for them.
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f &) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f &) override {}
    void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
    void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
    void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f &) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f &) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f &) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d &) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc &) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc &) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f &) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f &) override {}
    void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    // OBJ map_Kd references: obj_mtl.c reads the .mtl itself (OpenMesh keeps
    // no material names per face), so these are not needed.
    void add_texture_information(int, std::string) override {}

    OpenMesh::BaseKernel *kernel() override { return &props; }
    bool is_triangle_mesh() const override { return false; }
    void reserve(unsigned int nv, unsigned int, unsigned int nf) override
    {
        has_declared = true;
        declared_v = nv;
        declared_f = nf;
    }
    size_t n_vertices() const override { return pos.size() / 3; }
    size_t n_faces() const override { return face_first.size() - 1; }
    size_t n_edges() const override { return 0; }

private:
    std::unordered_map<int, OpenMesh::Vec3f> pending_normal_;

    bool vertex_ok(OpenMesh::VertexHandle vh) const
    {
        return vh.idx() >= 0 && (size_t)vh.idx() < pos.size() / 3;
    }
    bool face_ok(OpenMesh::FaceHandle fh) const
    {
        return fh.idx() >= 0 && (size_t)fh.idx() < face_first.size() - 1;
    }
};

// PLY per-face texcoord lists ("property list uchar float texcoord", as VCG and
// others write them) arrive as a custom face property of that name.
template <typename T>
bool copy_face_texcoord_property(Recorder &rec)
{
    OpenMesh::FPropHandleT<std::vector<T>> ph;
    if (!rec.props.get_property_handle(ph, "texcoord"))
        return false;
    const size_t nf = rec.face_first.size() - 1;
    for (size_t f = 0; f < nf; f++) {
        const std::vector<T> &v = rec.props.property(ph, OpenMesh::FaceHandle((int)f));
        if (v.empty())
            continue;
        std::vector<OpenMesh::Vec2f> tc;
        for (size_t i = 0; i + 1 < v.size(); i += 2)
            tc.emplace_back((float)v[i], (float)v[i + 1]);
        rec.add_face_texcoords(OpenMesh::FaceHandle((int)f), OpenMesh::VertexHandle(), tc);
        // An odd number of values is no list of (u, v) pairs: say so.
        if (v.size() & 1)
            rec.face_uv_count[f] = BAKE_POLY_UV_COUNT_ODD;
    }
    return true;
}

template <typename T>
bool copy_out(const std::vector<T> &v, T **dst)
{
    *dst = (T *)bake__malloc(bake__mul_size(v.size(), sizeof(T)));
    if (!*dst)
        return false;
    if (!v.empty())
        std::memcpy(*dst, v.data(), v.size() * sizeof(T));
    return true;
}

} // namespace

extern "C" void bake__polymesh_free(bake__polymesh *m)
{
    if (!m)
        return;
    bake_free(m->positions);
    bake_free(m->vertex_normals);
    bake_free(m->vertex_uvs);
    bake_free(m->face_first);
    bake_free(m->corner_vertex);
    bake_free(m->corner_normals);
    bake_free(m->corner_uvs);
    bake_free(m->face_uv_count);
    std::memset(m, 0, sizeof *m);
}

extern "C" bake_result bake__polymesh_read(const char *name, const void *data, size_t size,
                                          bake__poly_format fmt, bake__polymesh *out,
                                          bake_error *err)
{
    std::memset(out, 0, sizeof *out);
    try {
        // OpenMesh's readers print to stderr through these streams, in their
        // words and for things import_poly.c and poly_check.c report
        // themselves: silence them.
        omerr().disable();
        omlog().disable();
        omout().disable();
        namespace IO = OpenMesh::IO;
        IO::Options opt = IO::Options::VertexNormal;
        opt += IO::Options::VertexTexCoord;
        opt += IO::Options::FaceTexCoord;
        const char *ext = "obj";
        switch (fmt) {
        case BAKE_POLY_OBJ: ext = "obj"; break;
        case BAKE_POLY_PLY:
            ext = "ply";
            // Without Custom the PLY reader skips an unknown list property as a
            // single value and loses its place in the file (ascii and binary).
            opt += IO::Options::Custom;
            break;
        case BAKE_POLY_OFF: {
            ext = "off";
            // The OFF reader's stream read uses the header flags its last
            // can_u_read found (reader state, not per call): set them.
            std::istringstream head(std::string((const char *)data, size < 4096 ? size : 4096),
                                    std::ios_base::in | std::ios_base::binary);
            if (!(IO::OFFReader().*off_header_fn(OffHeaderTag{}))(head))
                return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a readable OFF file", name);
            break;
        }
        case BAKE_POLY_STL_ASCII: ext = "stl"; break;
        case BAKE_POLY_STL_BINARY:
            ext = "stl";
            opt += IO::Options::Binary; // the stream reader takes the kind from here
            break;
        }
        Recorder rec;
        std::istringstream in(std::string((const char *)data, size),
                              std::ios_base::in | std::ios_base::binary);
        if (!IO::IOManager().read(in, ext, rec, opt))
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: OpenMesh cannot read it as %s (malformed or truncated)", name,
                                  fmt == BAKE_POLY_OBJ   ? "OBJ"
                                  : fmt == BAKE_POLY_PLY ? "PLY"
                                  : fmt == BAKE_POLY_OFF ? "OFF"
                                                         : "STL");
        if (fmt == BAKE_POLY_PLY && !copy_face_texcoord_property<float>(rec))
            copy_face_texcoord_property<double>(rec);

        out->vertex_count = rec.pos.size() / 3;
        out->face_count = rec.face_first.size() - 1;
        out->corner_count = rec.corner_vertex.size();
        out->stream_failed = in.fail();
        out->has_declared = rec.has_declared;
        out->declared_vertices = rec.declared_v;
        out->declared_faces = rec.declared_f;
        bool ok = copy_out(rec.pos, &out->positions) && copy_out(rec.face_first, &out->face_first) &&
                  copy_out(rec.corner_vertex, &out->corner_vertex) &&
                  copy_out(rec.face_uv_count, &out->face_uv_count);
        if (ok && rec.any_vnormal)
            ok = copy_out(rec.vnormal, &out->vertex_normals);
        if (ok && rec.any_vuv)
            ok = copy_out(rec.vuv, &out->vertex_uvs);
        if (ok && rec.any_cnormal)
            ok = copy_out(rec.cnormal, &out->corner_normals);
        if (ok && rec.any_cuv)
            ok = copy_out(rec.cuv, &out->corner_uvs);
        if (!ok) {
            bake__polymesh_free(out);
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        }
        return BAKE_OK;
    } catch (const std::bad_alloc &) {
        bake__polymesh_free(out);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory while reading", name);
    } catch (const std::exception &e) {
        bake__polymesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: OpenMesh failed: %s", name, e.what());
    } catch (...) {
        bake__polymesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: OpenMesh failed", name);
    }
}
