/* polymesh.h — what the OpenMesh bridge hands to import_poly.c: the file's
 * polygons on the file's vertices, as plain arrays. Private to libbake.
 *
 * Why not read_mesh() into an OpenMesh mesh: OpenMesh's ImporterT::add_face()
 * (OpenMesh/Core/IO/importer/ImporterT.hh) first tries PolyConnectivity::add_face();
 * when that fails on a non-manifold face (a complex edge shared by more than two
 * faces, or a complex vertex) it SILENTLY appends a fresh copy of each of the
 * face's vertices (mesh_.add_vertex(point)) and adds the face on the copies,
 * marking them status().fixed_nonmanifold() only when vertex/face/edge status was
 * requested. It also drops faces with an invalid or repeated vertex index
 * ("Face contains invalid vertex index", "Face has equal vertices") without
 * telling the caller. Either way the topology we would read back is not the file's.
 *
 * So the bridge does not use ImporterT at all. It hands OpenMesh's format readers
 * (IOManager().read(istream, ext, importer, options)) its own
 * OpenMesh::IO::BaseImporter that records every add_vertex/add_face call as it
 * comes: no halfedge structure is built, nothing is duplicated, nothing is
 * dropped by the importer, and vertex indices arrive exactly as the reader parsed
 * them (possibly out of range: import_poly.c checks them). A non-manifold edge in
 * the file stays a non-manifold edge. What the *readers* themselves do is
 * unchanged and documented where it matters in import_poly.c (OBJ: a face's
 * repeated vertices are removed, faces left with < 3 vertices skipped; STL:
 * vertices welded by exact position, triangles whose corners weld together skipped).
 *
 * Per-corner data: OBJ readers call set_normal(vertex) for each corner just before
 * add_face (ImporterT keeps these in a per-face map for halfedge normals; we keep
 * them as corner normals), and add_face_texcoords(face, first vertex, list) with one
 * texcoord per corner starting at the face's first corner (OBJ vt; PLY per-face
 * "texcoord" lists come as an OpenMesh custom face property, which the bridge reads
 * through a property-only ArrayKernel it exposes as the importer's kernel()).
 * Values a reader did not give are NaN.
 */
#ifndef BAKE_POLYMESH_H
#define BAKE_POLYMESH_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bake__poly_format {
    BAKE_POLY_OBJ,
    BAKE_POLY_PLY,
    BAKE_POLY_OFF,
    BAKE_POLY_STL_ASCII,
    BAKE_POLY_STL_BINARY
} bake__poly_format;

#define BAKE_POLY_UV_COUNT_ODD 0xffffffffu

typedef struct bake__polymesh {
    uint64_t vertex_count;      /* add_vertex calls */
    float *positions;           /* 3 * vertex_count */
    float *vertex_normals;      /* 3 * vertex_count (NaN where not set), or NULL when none was set */
    float *vertex_uvs;          /* 2 * vertex_count (NaN where not set), or NULL */

    uint64_t face_count;        /* add_face calls with a vertex list, in call order */
    uint64_t *face_first;       /* face_count + 1: face f's corners are [face_first[f], face_first[f+1]) */
    uint64_t corner_count;
    int64_t *corner_vertex;     /* corner_count: vertex index as the reader parsed it */
    float *corner_normals;      /* 3 * corner_count (NaN where none), or NULL when no corner had one */
    float *corner_uvs;          /* 2 * corner_count (NaN where none), or NULL */
    uint32_t *face_uv_count;    /* face_count: how many texcoords the reader gave the face
                                 * (BAKE_POLY_UV_COUNT_ODD: a PLY list of an odd number of values) */

    int stream_failed;          /* a value could not be parsed (meaningful for PLY: its
                                 * ascii reader carries on with zeros rather than fail) */
    int has_declared;           /* the reader announced counts through reserve() (PLY, OFF) */
    uint64_t declared_vertices;
    uint64_t declared_faces;
} bake__polymesh;

/* Parses size bytes of a file of kind fmt (name is used in messages) into *out.
 * On failure *out is left empty (safe to free). Never throws. */
bake_result bake__polymesh_read(const char *name, const void *data, size_t size,
                               bake__poly_format fmt, bake__polymesh *out, bake_error *err);

/* Frees the arrays (not the struct); zeroes it. */
void bake__polymesh_free(bake__polymesh *m);

#ifdef __cplusplus
}
#endif
#endif
