// openmesh_baseline.cpp — openmesh_baseline.h: triangles into OpenMesh's half-edge
// mesh, and OpenMesh's own counts back out. Conversion only; every exception is
// caught here and becomes a bake_error.
#include "openmesh_baseline.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstdarg>
#include <cstdio>
#include <exception>
#include <vector>

namespace {
// The error as libbake would set it (its own setter is internal to the library).
bake_result set_error(bake_error *err, bake_result code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
bake_result set_error(bake_error *err, bake_result code, const char *fmt, ...)
{
    if (err) {
        err->code = code;
        va_list ap;
        va_start(ap, fmt);
        std::vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

struct Traits : OpenMesh::DefaultTraits {};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
} // namespace

extern "C" bake_result bench_openmesh_adjacency(const uint32_t *indices, uint32_t triangle_count,
                                                const uint32_t *weld, uint32_t welded_count,
                                                bench_openmesh_counts *out, bake_error *err)
{
    *out = bench_openmesh_counts{};
    try {
        Mesh mesh;
        // OpenMesh prints each refused face to its log; keep stderr for our messages.
        omerr().disable();
        mesh.reserve(welded_count, 3u * triangle_count / 2u, triangle_count);
        std::vector<Mesh::VertexHandle> v(welded_count);
        for (uint32_t i = 0; i < welded_count; i++)
            v[i] = mesh.add_vertex(Mesh::Point(0, 0, 0));
        for (uint32_t t = 0; t < triangle_count; t++) {
            uint32_t a = weld[indices[3 * t]], b = weld[indices[3 * t + 1]], c = weld[indices[3 * t + 2]];
            if (a >= welded_count || b >= welded_count || c >= welded_count)
                return set_error(err, BAKE_ERR_ARGUMENT, "triangle %u: welded id out of range", t);
            if (mesh.add_face(v[a], v[b], v[c]).is_valid())
                out->faces++;
            else
                out->failed_faces++;
        }
        omerr().enable();
        out->vertices = mesh.n_vertices();
        out->edges = mesh.n_edges();
        for (auto e : mesh.edges())
            out->boundary_edges += mesh.is_boundary(e);
        return BAKE_OK;
    } catch (const std::exception &e) {
        return set_error(err, BAKE_ERR_INTERNAL, "OpenMesh: %s", e.what());
    } catch (...) {
        return set_error(err, BAKE_ERR_INTERNAL, "OpenMesh failed");
    }
}
