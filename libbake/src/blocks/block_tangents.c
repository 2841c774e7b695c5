/* block_tangents.c — the tangent-frame block of bake/blocks.h: MikkTSpace frames per
 * corner (tangents_mikk.c), then one vertex per distinct frame (core/split.c).
 * The bake's tangent stage (bake/tangents.c) runs through it.
 *
 * A vertex whose corners got different frames (the two sides of a mirror seam have
 * opposite w; fans separated by a degenerate triangle can differ too) is split: the
 * corners with the first frame met (in index order) keep the vertex, each further frame
 * gets an appended copy, and those corners' indices are rewritten. This is what
 * exporters do when they weld by (position, normal, UV, tangent). */
#include "blocks_internal.h"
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

/* bake__split_corners' comparison: two frame ids hold the same frame. */
static int same_frame_id(const void *ctx, uint32_t a, uint32_t b)
{
    const float *frames = ctx;
    return same_frame(&frames[4 * (size_t)a], &frames[4 * (size_t)b]);
}

size_t bake_arrays_tangents_bound(uint32_t vertex_count, uint32_t triangle_count)
{
    return (size_t)vertex_count + 3 * (size_t)triangle_count;
}

bake_result bake_arrays_tangents(const bake_arrays *a, float *tangents, uint32_t *indices_out,
                                 uint32_t *vertex_source, uint32_t *vertex_count_out, bake_error *err)
{
    const char *src = bake__arrays_name(a);
    if (vertex_count_out)
        *vertex_count_out = 0;
    if (!a || !tangents || !indices_out || !vertex_source || !vertex_count_out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: the arrays and all four outputs are required",
                              src);
    if (a->triangle_count == 0)
        return bake__error_set(err, BAKE_ERR_EMPTY, "%s: tangents: no triangles", src);
    if (!a->positions || !a->normals || !a->uvs || !a->indices)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: positions, normals, UVs and indices are "
                              "required", src);
    if (a->triangle_count > UINT32_MAX / 3 || a->vertex_count > BAKE_MAX_VERTICES)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: %u triangles / %u vertices: too many", src,
                              a->triangle_count, a->vertex_count);
    if (indices_out == a->indices)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: tangents: indices_out may not be the input indices",
                              src);
    const uint32_t V = a->vertex_count, T = a->triangle_count;
    const size_t corners = 3 * (size_t)T;
    for (size_t c = 0; c < corners; c++)
        if (a->indices[c] >= V)
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: tangents: triangle %zu: vertex index %u out of range (%u vertices)", src,
                                  c / 3, a->indices[c], V);
    const float *p, *n, *uv;
    float *sp = NULL, *sn = NULL, *su = NULL, *frames = NULL;
    bake__split split = {0};
    bake_result r = bake__arrays_packed(a, "positions", a->positions, a->position_stride, 3, &p, &sp, err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "normals", a->normals, a->normal_stride, 3, &n, &sn, err);
    if (r == BAKE_OK)
        r = bake__arrays_packed(a, "UVs", a->uvs, a->uv_stride, 2, &uv, &su, err);
    if (r != BAKE_OK)
        goto done;
    /* Frames per corner: indices_out holds each corner's frame id, then (split.h) its vertex. */
    uint32_t frame_count = 0;
    r = bake__mikk_corner_frames(V, p, n, uv, T, a->indices, indices_out, &frames, &frame_count);
    if (r == BAKE_OK)
        r = bake__split_corners(a->indices, corners, V, indices_out, same_frame_id, frames, &split);
    if (r != BAKE_OK) {
        if (r == BAKE_ERR_DATA)
            bake__error_set(err, r, "%s: tangents: splitting seams needs more than %u vertices", src,
                           BAKE_MAX_VERTICES);
        else
            bake__error_set(err, r, "%s: tangents: out of memory (%u vertices, %u triangles)", src, V, T);
        goto done;
    }
    const uint32_t NV = split.vertex_count;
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
    if (NV > V)
        memcpy(vertex_source, split.src, (size_t)(NV - V) * sizeof *vertex_source);
    *vertex_count_out = NV;
done:
    bake__split_free(&split);
    bake_free(frames);
    bake_free(sp);
    bake_free(sn);
    bake_free(su);
    return r;
}
