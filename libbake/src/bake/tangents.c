/* tangents.c — bake_mesh_generate_tangents(): MikkTSpace frames per vertex.
 *
 * The frames come per triangle corner (tangents_mikk.c). A GPU wants one per
 * vertex, so a vertex whose corners got different frames (the two sides of a
 * mirror seam have opposite w; fans separated by a degenerate triangle can
 * differ too) is split: the corners with the first frame met (in index order)
 * keep the vertex, each further frame gets an appended copy of it with all its
 * attributes, and those corners' indices are rewritten. This is what exporters
 * do when they weld by (position, normal, UV, tangent).
 */
#include "bake/tangents.h"

#include "bake_internal.h"
#include "split.h"
#include "tangents_internal.h"

#include <math.h>
#include <string.h>


/* Frames closer than this per component count as one (float noise only:
 * corners of one group share their frame exactly). */
#define SAME_FRAME_EPS 1e-5f

static int same_frame(const float *a, const float *b)
{
    return a[3] == b[3] && fabsf(a[0] - b[0]) <= SAME_FRAME_EPS &&
           fabsf(a[1] - b[1]) <= SAME_FRAME_EPS && fabsf(a[2] - b[2]) <= SAME_FRAME_EPS;
}

/* bake_split_corners' comparison: two frame ids hold the same frame. */
static int same_frame_id(const void *ctx, uint32_t a, uint32_t b)
{
    const float *frames = ctx;
    return same_frame(&frames[4 * (size_t)a], &frames[4 * (size_t)b]);
}

bake_result bake_mesh_generate_tangents(bake_mesh *mesh, uint32_t uv_set, bake_error *err)
{
    return bake_tangents_generate(mesh, uv_set, NULL, NULL, err);
}

bake_result bake_tangents_generate(bake_mesh *mesh, uint32_t uv_set, const bake_weld *weld,
                                   uint32_t **split_src, bake_error *err)
{
    if (split_src)
        *split_src = NULL;
    if (!mesh)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "bake_mesh_generate_tangents: no mesh");
    const char *src = mesh->source ? mesh->source : "(mesh)";
    if (uv_set >= mesh->uv_set_count || uv_set >= BAKE_MAX_UV_SETS || !mesh->uv[uv_set])
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: UV set %u does not exist (%u sets)",
                              src, uv_set, mesh->uv_set_count);
    if (mesh->triangle_count == 0)
        return bake_error_set(err, BAKE_ERR_EMPTY, "%s: tangents: no triangles", src);
    if (!mesh->positions || !mesh->indices)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: mesh has no positions or indices",
                              src);
    if (mesh->triangle_count > UINT32_MAX / 3 || mesh->vertex_count > BAKE_MAX_VERTICES)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: %u triangles / %u vertices: too many",
                              src, mesh->triangle_count, mesh->vertex_count);
    const uint32_t V = mesh->vertex_count, T = mesh->triangle_count;
    const size_t corners = 3 * (size_t)T;
    for (size_t c = 0; c < corners; c++)
        if (mesh->indices[c] >= V)
            return bake_error_set(err, BAKE_ERR_DATA,
                                  "%s: tangents: triangle %zu: vertex index %u out of range (%u vertices)",
                                  src, c / 3, mesh->indices[c], V);

    if (!mesh->normals) {
        bake_result r = bake_mesh_generate_normals(mesh, weld, err); /* the bake's normals stage (normals.c) */
        if (r != BAKE_OK)
            return r;
    }

    uint32_t *corner = bake_alloc_large(corners, sizeof *corner);
    float *frames = NULL;
    uint32_t frame_count = 0;
    bake_split split = {0};
    float *tangents = NULL;
    bake_result r = BAKE_ERR_NOMEM;
    if (!corner)
        goto fail;
    r = bake_mikk_corner_frames(V, mesh->positions, mesh->normals, mesh->uv[uv_set], T,
                                mesh->indices, corner, &frames, &frame_count);
    if (r != BAKE_OK)
        goto fail;

    /* Frames to vertices (split.h); corner[c] becomes c's (possibly new) vertex. */
    r = bake_split_corners(mesh->indices, corners, V, corner, same_frame_id, frames, &split);
    if (r != BAKE_OK)
        goto fail;
    r = BAKE_ERR_NOMEM;

    /* Allocate everything before changing the mesh, so a failure leaves it as it was. */
    const uint32_t NV = split.vertex_count;
    uint32_t *src_of = NULL;
    tangents = bake_alloc_large(NV, 4 * sizeof *tangents);
    if (!tangents)
        goto fail;
    if (split_src && NV > V) {
        src_of = bake_malloc(bake_mul_size(NV - V, sizeof *src_of));
        if (!src_of)
            goto fail;
        memcpy(src_of, split.src, (NV - V) * sizeof *src_of);
    }
    if (bake_mesh_append_copies(mesh, split.src, NV - V) != BAKE_OK) {
        bake_free(src_of);
        goto fail;
    }
    for (uint32_t k = 0; k < NV; k++) {
        float *d = &tangents[4 * (size_t)k];
        if (split.vertex_key[k] == BAKE_SPLIT_KEEP) {
            /* referenced by no triangle: no tangent (zero, which compare skips) */
            d[0] = d[1] = d[2] = 0;
            d[3] = 1;
        } else {
            memcpy(d, &frames[4 * (size_t)split.vertex_key[k]], 4 * sizeof *d);
        }
    }
    memcpy(mesh->indices, corner, corners * sizeof *corner);
    bake_free(mesh->tangents);
    mesh->tangents = tangents;
    if (split_src)
        *split_src = src_of;
    bake_free(corner);
    bake_free(frames);
    bake_split_free(&split);
    return BAKE_OK;

fail:
    bake_free(corner);
    bake_free(frames);
    bake_split_free(&split);
    bake_free(tangents);
    if (r == BAKE_ERR_DATA)
        return bake_error_set(err, r, "%s: tangents: splitting seams needs more than %u vertices", src,
                              BAKE_MAX_VERTICES);
    return bake_error_set(err, r, "%s: tangents: out of memory (%u vertices, %u triangles)", src, V, T);
}

uint32_t bake_tangents_compare(const float *a, const float *b, uint32_t vertex_count, double *mean,
                               double *max)
{
    double sum = 0, worst = 0;
    uint32_t count = 0;
    for (uint32_t v = 0; a && b && v < vertex_count; v++) {
        const float *p = &a[4 * (size_t)v], *q = &b[4 * (size_t)v];
        if ((p[0] == 0 && p[1] == 0 && p[2] == 0) || (q[0] == 0 && q[1] == 0 && q[2] == 0))
            continue;
        double cx = (double)p[1] * q[2] - (double)p[2] * q[1];
        double cy = (double)p[2] * q[0] - (double)p[0] * q[2];
        double cz = (double)p[0] * q[1] - (double)p[1] * q[0];
        double dot = (double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2];
        /* atan2 of |a x b| and a . b: exact near 0 and pi, no need for unit inputs */
        double angle = atan2(sqrt(cx * cx + cy * cy + cz * cz), dot);
        if (!isfinite(angle))
            angle = 3.14159265358979323846; /* NaN/Inf in either: as different as can be */
        sum += angle;
        if (angle > worst)
            worst = angle;
        count++;
    }
    if (mean)
        *mean = count ? sum / count : 0;
    if (max)
        *max = worst;
    return count;
}
