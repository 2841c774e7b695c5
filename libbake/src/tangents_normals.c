/* tangents_normals.c — smooth vertex normals for meshes that come without any.
 *
 * Each triangle adds its cross product (twice its area times its unit normal,
 * so large faces weigh more) to every position its corners sit on; positions
 * are welded bitwise first, so vertices that were split for a UV seam still
 * share one normal and the seam stays invisible in shading.
 */
#include "tangents_internal.h"

#include <math.h>
#include <string.h>

bake_result bake_tangents_smooth_normals(uint32_t vertex_count, const float *positions,
                                uint32_t triangle_count, const uint32_t *indices, float *normals)
{
    uint32_t *rep = bake_alloc_large(vertex_count, sizeof *rep);
    if (!rep)
        return BAKE_ERR_NOMEM;
    const bake_tangents_weld_attr key = {positions, 3};
    bake_result r = bake_tangents_weld(vertex_count, &key, 1, 1, rep);
    if (r != BAKE_OK) {
        bake_free(rep);
        return r;
    }
    /* Sums live in the representatives' rows of normals. */
    memset(normals, 0, bake_mul_size(vertex_count, 3 * sizeof *normals));
    for (uint32_t t = 0; t < triangle_count; t++) {
        const uint32_t *tri = &indices[3 * (size_t)t];
        const float *p0 = &positions[3 * (size_t)tri[0]];
        const float *p1 = &positions[3 * (size_t)tri[1]];
        const float *p2 = &positions[3 * (size_t)tri[2]];
        float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++) {
            float *d = &normals[3 * (size_t)rep[tri[k]]];
            d[0] += n[0];
            d[1] += n[1];
            d[2] += n[2];
        }
    }
    /* Normalise the sums in place first, then copy them to the other members
     * (a representative is always the lowest index of its class). */
    for (uint32_t v = 0; v < vertex_count; v++) {
        float *d = &normals[3 * (size_t)v];
        if (rep[v] == v) {
            float len = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (len > 0 && isfinite(len)) {
                d[0] /= len;
                d[1] /= len;
                d[2] /= len;
            } else {
                d[0] = d[1] = d[2] = 0;
            }
        } else {
            memcpy(d, &normals[3 * (size_t)rep[v]], 3 * sizeof *d);
        }
    }
    bake_free(rep);
    return BAKE_OK;
}
