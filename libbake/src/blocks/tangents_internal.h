/* tangents_internal.h — the pieces behind bake_mesh_generate_tangents().
 *
 *   (core/weld.c     bake__weld_keys: vertices with bitwise-identical attributes -> one
 *                    representative, the start of MikkTSpace's grouping)
 *   tangents_mikk.c  MikkTSpace per-corner tangent frames
 *   tangents_fan.c   its steps 4-6 per welded vertex (tangents_mikk.h: what they share)
 *   tangents_share.c its step 6 per corner: a corner's share of its group's tangent
 *   block_tangents.c the tangent block over caller arrays: frames, vertex splitting
 *   (bake/tangents.c the public entry on a bake_mesh, through the block)
 */
#ifndef BAKE_TANGENTS_INTERNAL_H
#define BAKE_TANGENTS_INTERNAL_H

#include "core.h"

#include <math.h>


#include "topology.h" /* bake_weld_keys: the weld the tangent groups start from */

/* MikkTSpace frames per triangle corner. Indices must be in range.
 * corner_frame: 3 * triangle_count entries, each an index into *frames
 * (4 floats per frame: unit tangent xyz, w = +-1). Frame 0 is the reference's
 * default (1,0,0) with w = -1, used where the reference leaves a corner's
 * space untouched. *frames is bake__malloc'ed; the caller frees it. */
/* Small vectors by value, so the hot loops keep them in registers. */
typedef struct vec3 {
    float x, y, z;
} vec3;

static inline vec3 load3(const float *p) { return (vec3){p[0], p[1], p[2]}; }
static inline vec3 sub3(vec3 a, vec3 b) { return (vec3){a.x - b.x, a.y - b.y, a.z - b.z}; }
static inline float dot3(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline vec3 scale3(float s, vec3 a) { return (vec3){s * a.x, s * a.y, s * a.z}; }

/* NormalizeSafe: v / |v|, or v itself when its length is 0. */
static inline vec3 normalize_safe(vec3 v)
{
    float len = sqrtf(dot3(v, v));
    return len != 0.0f ? scale3(1.0f / len, v) : v;
}

/* Step 6 for one corner at position p with vertex normal n (EvalTspace without the sum):
 * its triangle's dP/du os projected on the plane of n, times the corner's angle between
 * its edges to a (the corner before it) and b (after it) projected on that plane: out. */
void bake__mikk_share1(const float *p, const float *n, const float *a, const float *b, const float *os,
                       float *out);

/* bake__mikk_share1 for k corners, the same bits, several at a time: in: 15 columns of
 * stride floats (p's x, y, z, n's, a's, b's, os's), out: 3 (x, y, z); stride >= k rounded
 * up to 8, the columns' entries from k to there set (to anything). lanes: 0 for the widest
 * the processor has, or 8 (AVX), 4 (SSE2), 1; returns the lanes it used (fewer where
 * those are not there). */
size_t bake__mikk_shares(size_t k, const float *in, size_t stride, float *out, int lanes);

/* normalize_safe on the xyz of n frames of 4 floats (w kept), the same bits, several
 * at a time; lanes as for bake__mikk_shares (0, 4 or 1). */
void bake__mikk_normalize(float *frames, size_t n, int lanes);

bake_result bake__mikk_corner_frames(uint32_t vertex_count, const float *positions,
                                    const float *normals, const float *uv,
                                    uint32_t triangle_count, const uint32_t *indices,
                                    uint32_t *corner_frame, float **frames,
                                    uint32_t *frame_count);

#endif
