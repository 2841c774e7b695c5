/* tangents.c — bake_mesh_generate_tangents(): MikkTSpace frames per vertex, on a bake_mesh.
 *
 * The frames and the vertex splits at seams are the tangent block's
 * (blocks/block_tangents.c, bake/blocks.h); here they are put onto the mesh: split
 * vertices appended with all their attributes, the indices rewritten.
 */
#include "bake/tangents.h"

#include "bake_internal.h"
#include "blocks_internal.h"
#include "split.h"

#include <math.h>
#include <string.h>


bake_result bake_mesh_generate_tangents(bake_mesh *mesh, uint32_t uv_set, bake_error *err)
{
    return bake__tangents_generate(mesh, uv_set, NULL, NULL, err);
}

bake_result bake__tangents_generate(bake_mesh *mesh, uint32_t uv_set, const bake__weld *weld,
                                   uint32_t **split_src, bake_error *err)
{
    if (split_src)
        *split_src = NULL;
    if (!mesh)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_mesh_generate_tangents: no mesh");
    const char *src = mesh->source ? mesh->source : "(mesh)";
    if (uv_set >= mesh->uv_set_count || uv_set >= BAKE_MAX_UV_SETS || !mesh->uv[uv_set])
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: UV set %u does not exist (%u sets)",
                              src, uv_set, mesh->uv_set_count);
    if (mesh->triangle_count == 0)
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: tangents: no triangles", src);
    if (!mesh->positions || !mesh->indices)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: mesh has no positions or indices",
                              src);
    if (mesh->triangle_count > UINT32_MAX / 3 || mesh->vertex_count > BAKE_MAX_VERTICES)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: %u triangles / %u vertices: too many",
                              src, mesh->triangle_count, mesh->vertex_count);
    const uint32_t V = mesh->vertex_count, T = mesh->triangle_count;
    const size_t corners = 3 * (size_t)T;
    for (size_t c = 0; c < corners; c++)
        if (mesh->indices[c] >= V)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: tangents: triangle %zu: vertex index %u out of range (%u vertices)",
                                  src, c / 3, mesh->indices[c], V);

    if (!mesh->normals) {
        bake_result r = bake__mesh_generate_normals(mesh, weld, err); /* the bake's normals stage (normals.c) */
        if (r != BAKE_OK)
            return r;
    }

    /* The tangent block (blocks/block_tangents.c) into arrays at its bound, then onto the
     * mesh: everything is allocated before the mesh changes, so a failure leaves it as it was. */
    const size_t bound = bake_arrays_tangents_bound(V, T);
    uint32_t *corner = bake__alloc_large(corners, sizeof *corner);
    /* at the bound, of which only the vertices after the splits are touched: on huge pages
     * (core/alloc.c), as a malloc'ed block's first touch costs several times more */
    float *tangents = bake__alloc_large(bound, 4 * sizeof *tangents);
    uint32_t *src_of = bake__malloc(bake__mul_size(bound - V, sizeof *src_of));
    uint32_t NV = 0;
    bake_result r = BAKE_ERR_NOMEM;
    if (!corner || !tangents || !src_of) {
        bake__error_set(err, r, "%s: tangents: out of memory (%u vertices, %u triangles)", src, V, T);
        goto fail;
    }
    const bake_arrays a = bake__arrays_of(mesh, uv_set);
    r = bake_arrays_tangents(&a, tangents, corner, src_of, &NV, err);
    if (r != BAKE_OK)
        goto fail;
    float *shrunk = bake__realloc(tangents, bake__mul_size(NV, 4 * sizeof *tangents));
    if (shrunk)
        tangents = shrunk;
    if (bake__mesh_append_copies(mesh, src_of, NV - V) != BAKE_OK) {
        r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: tangents: out of memory (%u vertices, %u triangles)", src,
                           V, T);
        goto fail;
    }
    bake_free(mesh->indices); /* the rewritten indices become the mesh's (no copy) */
    mesh->indices = corner;
    corner = NULL;
    bake_free(mesh->tangents);
    mesh->tangents = tangents;
    if (split_src && NV > V) {
        uint32_t *s = bake__realloc(src_of, bake__mul_size(NV - V, sizeof *s));
        *split_src = s ? s : src_of;
    } else {
        bake_free(src_of);
    }
    bake_free(corner);
    return BAKE_OK;

fail:
    bake_free(corner);
    bake_free(tangents);
    bake_free(src_of);
    return r;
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
