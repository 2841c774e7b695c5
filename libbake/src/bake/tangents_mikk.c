/* tangents_mikk.c — MikkTSpace tangent frames per triangle corner.
 *
 * Our own implementation of Morten S. Mikkelsen's algorithm ("Simulation of
 * Wrinkled Surfaces Revisited", 2008) following the reference mikktspace.c
 * (2011, zlib licence; the copy in Blender's intern/mikktspace, which the
 * Blender and other glTF exporters run) step by step, so that our tangents
 * agree with the ones baked into normal maps. The reference's function names
 * are given at each step. Only triangles exist here (the reference also takes
 * quads), and the reference's per-corner structures become flat arrays sorted
 * or hashed in O(n) passes, without per-corner allocations.
 *
 * Steps:
 *  1. GenerateSharedVerticesIndexList: corners with identical position, normal
 *     and UV are one vertex ("welded index"). The reference hashes the float
 *     bits, so we compare bits too.
 *  2. Degenerate triangles (two corners at equal positions) take no part in
 *     steps 3-5 (DegenPrologue).
 *  3. InitTriInfo: per triangle, the UV-space derivatives dP/du, dP/dv (eq. 18,
 *     19 of the paper), normalised with their sign fixed so they point along +u,
 *     +v; ORIENT_PRESERVING when the UV triangle's signed area is > 0;
 *     GROUP_WITH_ANY when the UV area or a derivative is zero.
 *  4. BuildNeighborsFast: triangles sharing an edge (same two welded indices,
 *     opposite directions) are neighbours; edges sorted by (lower index, higher
 *     index, triangle), pairs taken in that order as the reference does for
 *     edges with more than two triangles.
 *  5. Build4RuleGroups / AssignRecur: from each unassigned corner of a good
 *     triangle, a group collects the corners at the same welded index reached by
 *     walking across shared edges through triangles of the same orientation;
 *     a GROUP_WITH_ANY triangle takes the orientation of the first group that
 *     reaches it. Same visiting order as the reference (depth first, the edge
 *     leaving the corner before the edge entering it).
 *  6. GenerateTSpaces / EvalTspace: a group's tangent is the sum over its good
 *     triangles of dP/du projected onto the plane of the vertex normal,
 *     weighted by the triangle's corner angle (measured in that plane), then
 *     normalised. w = +1 for orientation-preserving groups, -1 otherwise.
 *  7. DegenEpilogue: a corner of a degenerate triangle copies the frame of the
 *     first good corner with the same welded index. Corners no group reached
 *     keep the reference's initial space: (1,0,0) with w = -1.
 *
 * UVs: glTF's v runs down the image; the exporters (Blender) run MikkTSpace
 * on v-up coordinates, 1 - v. We negate the v differences instead, which is
 * exact in floats and gives the same frames up to rounding: dP/du unchanged,
 * orientation (hence w) flipped.
 *
 * Differences from the reference:
 *  - fAngularThreshold: the reference's default entry (genTangSpaceDefault,
 *    180 degrees, what exporters call) splits a group into subgroups only when
 *    two of its projected derivatives are exactly opposite (cos <= -1); we
 *    never split. Magnitudes and bitangents (m_setTSpace) are not produced.
 *  - Quads: the reference takes quads and splits them itself (along the
 *    shorter UV diagonal, both halves always in one group, their shared
 *    corners averaged). Our meshes are triangles already, so an exporter that
 *    fed MikkTSpace quads may differ where its diagonal or grouping differs.
 *  - Float detail: acosf for (float)acos, the corner angle's cosine from one
 *    division instead of two normalised edges, UV v negated instead of 1 - v:
 *    differences in the last bits only.
 */
#include "tangents_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE UINT32_MAX

enum {
    TRI_DEGENERATE = 1,     /* MARK_DEGENERATE */
    TRI_GROUP_WITH_ANY = 4, /* GROUP_WITH_ANY */
    TRI_ORIENT = 8          /* ORIENT_PRESERVING */
};

/* The reference's NotZero(): only true zeros and denormals count as zero. */
static inline int not_zero(float x) { return fabsf(x) > FLT_MIN; }

static inline uint32_t next3(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
static inline uint32_t prev3(uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }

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

/* v minus its component along n, normalised safely (the reference's "project"). */
static inline vec3 project_normalize(vec3 n, vec3 v)
{
    return normalize_safe(sub3(v, scale3(dot3(n, v), n)));
}

static inline int veq(const float *a, const float *b)
{
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/* A growable array of uint32 (group members, the walk's stack). */
typedef struct u32vec {
    uint32_t *v;
    size_t n, cap;
} u32vec;

static int u32vec_grow(u32vec *a)
{
    {
        size_t cap = a->cap ? 2 * a->cap : 64;
        uint32_t *p = bake_realloc(a->v, bake_mul_size(cap, sizeof *p));
        if (!p)
            return 0;
        a->v = p;
        a->cap = cap;
    }
    return 1;
}

static inline int u32vec_push(u32vec *a, uint32_t x)
{
    if (a->n == a->cap && !u32vec_grow(a))
        return 0;
    a->v[a->n++] = x;
    return 1;
}

/* An edge as BuildNeighborsFast sorts it: the higher welded index (the lower
 * one is the bucket) and the corner the edge starts at (3 * triangle + edge). */
typedef struct edge_entry {
    uint32_t hi;
    uint32_t corner;
} edge_entry;

static int edge_cmp(const void *pa, const void *pb)
{
    const edge_entry *a = pa, *b = pb;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    return a->corner < b->corner ? -1 : a->corner > b->corner;
}

/* Step 4: nb[3t + i] = the triangle across edge i (corner i to i + 1) of t, or NONE. */
static bake_result build_neighbors(uint32_t vertex_count, uint32_t triangle_count,
                                   const uint32_t *w, const uint8_t *flags, uint32_t *nb)
{
    const size_t corners = 3 * (size_t)triangle_count;
    uint32_t *start = bake_alloc_large((size_t)vertex_count + 1, sizeof *start);
    edge_entry *edges = bake_alloc_large(corners, sizeof *edges);
    if (!start || !edges) {
        bake_free(start);
        bake_free(edges);
        return BAKE_ERR_NOMEM;
    }
    /* Counting sort by the lower welded index; scattering in corner order keeps
     * the corners (hence triangles) ascending within a bucket. */
    memset(start, 0, ((size_t)vertex_count + 1) * sizeof *start);
    for (size_t c = 0; c < corners; c++) {
        nb[c] = NONE;
        if (flags[c / 3] & TRI_DEGENERATE)
            continue;
        uint32_t a = w[c], b = w[next3((uint32_t)c)];
        start[(a < b ? a : b) + 1]++;
    }
    for (uint32_t v = 0; v < vertex_count; v++)
        start[v + 1] += start[v];
    for (size_t c = 0; c < corners; c++) {
        if (flags[c / 3] & TRI_DEGENERATE)
            continue;
        uint32_t a = w[c], b = w[next3((uint32_t)c)];
        uint32_t lo = a < b ? a : b;
        edges[start[lo]++] = (edge_entry){a < b ? b : a, (uint32_t)c};
    }
    /* start[v] now ends bucket v, which begins where bucket v - 1 ended. */
    size_t begin = 0;
    for (uint32_t v = 0; v < vertex_count; v++) {
        size_t end = start[v];
        size_t k = end - begin;
        edge_entry *e = &edges[begin];
        if (k > 1 && k <= 24) {
            /* insertion sort: buckets are small (about the vertex valence) */
            for (size_t i = 1; i < k; i++) {
                edge_entry x = e[i];
                size_t j = i;
                while (j > 0 && edge_cmp(&e[j - 1], &x) > 0) {
                    e[j] = e[j - 1];
                    j--;
                }
                e[j] = x;
            }
        } else if (k > 24) {
            qsort(e, k, sizeof *e, edge_cmp); /* keys are unique: deterministic */
        }
        /* Pair up within runs of equal hi, in sorted order. */
        for (size_t i = 0; i < k; i++) {
            uint32_t ca = e[i].corner;
            if (nb[ca] != NONE)
                continue;
            uint32_t a0 = w[ca], a1 = w[next3(ca)];
            for (size_t j = i + 1; j < k && e[j].hi == e[i].hi; j++) {
                uint32_t cb = e[j].corner;
                if (nb[cb] == NONE && w[cb] == a1 && w[next3(cb)] == a0) {
                    nb[ca] = cb / 3;
                    nb[cb] = ca / 3;
                    break;
                }
            }
        }
        begin = end;
    }
    bake_free(start);
    bake_free(edges);
    return BAKE_OK;
}

/* Step 6 for one group (EvalTspace): members are its corners, all at the
 * welded vertex whose normal is n. */
static void eval_tspace(const uint32_t *members, size_t count, vec3 n, const float *positions,
                        const uint32_t *w, const uint8_t *flags, const float *tri_os, float *out)
{
    vec3 sum = {0, 0, 0};
    for (size_t k = 0; k < count; k++) {
        const uint32_t c = members[k], t = c / 3;
        if (flags[t] & TRI_GROUP_WITH_ANY)
            continue;
        const vec3 os = project_normalize(n, load3(&tri_os[3 * (size_t)t]));
        const vec3 p0 = load3(&positions[3 * (size_t)w[prev3(c)]]);
        const vec3 p1 = load3(&positions[3 * (size_t)w[c]]);
        const vec3 p2 = load3(&positions[3 * (size_t)w[next3(c)]]);
        /* the corner's angle between the edges projected on the normal's plane;
         * the reference normalises both edges first, we divide once (same
         * value up to rounding; a zero edge gives cos 0 in both) */
        const vec3 e1 = sub3(p0, p1), e2 = sub3(p2, p1);
        const vec3 v1 = sub3(e1, scale3(dot3(n, e1), n));
        const vec3 v2 = sub3(e2, scale3(dot3(n, e2), n));
        const float den = sqrtf(dot3(v1, v1)) * sqrtf(dot3(v2, v2));
        float cosa = den > 0 ? dot3(v1, v2) / den : 0.0f;
        cosa = cosa > 1 ? 1 : (cosa < -1 ? -1 : cosa);
        const float angle = acosf(cosa);
        sum.x += angle * os.x;
        sum.y += angle * os.y;
        sum.z += angle * os.z;
    }
    sum = normalize_safe(sum);
    out[0] = sum.x;
    out[1] = sum.y;
    out[2] = sum.z;
}

bake_result bake_mikk_corner_frames(uint32_t vertex_count, const float *positions,
                                    const float *normals, const float *uv,
                                    uint32_t triangle_count, const uint32_t *indices,
                                    uint32_t *corner_frame, float **frames_out,
                                    uint32_t *frame_count_out)
{
    *frames_out = NULL;
    *frame_count_out = 0;
    const size_t corners = 3 * (size_t)triangle_count;
    bake_result r = BAKE_ERR_NOMEM;
    uint32_t *rep = bake_alloc_large(vertex_count, sizeof *rep);
    uint32_t *w = bake_alloc_large(corners, sizeof *w);
    uint32_t *nb = bake_alloc_large(corners, sizeof *nb);
    uint8_t *flags = bake_alloc_large(triangle_count, 1);
    float *tri_os = bake_alloc_large(corners, sizeof *tri_os);
    uint32_t *first_good = NULL;
    u32vec members = {0}, stack = {0};
    float *frames = NULL;
    size_t frame_n = 0, frame_cap = 0;
    uint32_t *grp = corner_frame; /* NONE: not (yet) in a group */
    if (!rep || !w || !nb || !flags || !tri_os)
        goto done;

    /* 1. Weld. */
    {
        const bake_tangents_weld_attr key[3] = {{positions, 3}, {normals, 3}, {uv, 2}};
        r = bake_tangents_weld(vertex_count, key, 3, 0, rep);
        if (r != BAKE_OK)
            goto done;
        r = BAKE_ERR_NOMEM;
    }
    for (size_t c = 0; c < corners; c++)
        w[c] = rep[indices[c]];

    /* 2. + 3. Degenerates; derivatives, orientation, group-with-any. */
    size_t degenerate = 0;
    for (uint32_t t = 0; t < triangle_count; t++) {
        const uint32_t *tw = &w[3 * (size_t)t];
        const float *v1 = &positions[3 * (size_t)tw[0]];
        const float *v2 = &positions[3 * (size_t)tw[1]];
        const float *v3 = &positions[3 * (size_t)tw[2]];
        float *os = &tri_os[3 * (size_t)t];
        os[0] = os[1] = os[2] = 0;
        if (veq(v1, v2) || veq(v1, v3) || veq(v2, v3)) {
            flags[t] = TRI_DEGENERATE;
            degenerate++;
            continue;
        }
        const float *t1 = &uv[2 * (size_t)tw[0]];
        const float *t2 = &uv[2 * (size_t)tw[1]];
        const float *t3 = &uv[2 * (size_t)tw[2]];
        /* v negated: glTF's v runs down the image, MikkTSpace as the exporters
         * run it sees v up (Blender hands it 1 - v); see the file comment. */
        float t21x = t2[0] - t1[0], t21y = t1[1] - t2[1];
        float t31x = t3[0] - t1[0], t31y = t1[1] - t3[1];
        float d1[3] = {v2[0] - v1[0], v2[1] - v1[1], v2[2] - v1[2]};
        float d2[3] = {v3[0] - v1[0], v3[1] - v1[1], v3[2] - v1[2]};
        float area2 = t21x * t31y - t21y * t31x;
        /* eq. 18, 19: the derivatives times the signed UV area */
        float vos[3] = {t31y * d1[0] - t21y * d2[0], t31y * d1[1] - t21y * d2[1],
                        t31y * d1[2] - t21y * d2[2]};
        float vot[3] = {-t31x * d1[0] + t21x * d2[0], -t31x * d1[1] + t21x * d2[1],
                        -t31x * d1[2] + t21x * d2[2]};
        uint8_t f = TRI_GROUP_WITH_ANY | (area2 > 0 ? TRI_ORIENT : 0);
        if (not_zero(area2)) {
            float abs_area = fabsf(area2);
            float len_os = sqrtf(vos[0] * vos[0] + vos[1] * vos[1] + vos[2] * vos[2]);
            float len_ot = sqrtf(vot[0] * vot[0] + vot[1] * vot[1] + vot[2] * vot[2]);
            float s = (f & TRI_ORIENT) ? 1.0f : -1.0f;
            if (not_zero(len_os)) {
                float k = s / len_os;
                os[0] = k * vos[0];
                os[1] = k * vos[1];
                os[2] = k * vos[2];
            }
            if (not_zero(len_os / abs_area) && not_zero(len_ot / abs_area))
                f &= (uint8_t)~TRI_GROUP_WITH_ANY;
        }
        flags[t] = f;
    }

    /* 4. Neighbours across shared edges. */
    r = build_neighbors(vertex_count, triangle_count, w, flags, nb);
    if (r != BAKE_OK)
        goto done;
    r = BAKE_ERR_NOMEM;

    /* 5. + 6. Groups, each evaluated as soon as it is complete: evaluation reads
     * only the good triangles' derivatives, which grouping does not change. */
    for (size_t c = 0; c < corners; c++)
        grp[c] = NONE;
    frame_cap = (size_t)vertex_count + 1; /* about one group per vertex */
    frames = bake_alloc_large(frame_cap, 4 * sizeof *frames);
    if (!frames)
        goto done;
    frames[0] = 1, frames[1] = 0, frames[2] = 0, frames[3] = -1; /* the reference's initial space */
    frame_n = 1;
    for (uint32_t f = 0; f < triangle_count; f++) {
        if (flags[f] & (TRI_DEGENERATE | TRI_GROUP_WITH_ANY))
            continue;
        for (uint32_t i = 0; i < 3; i++) {
            const uint32_t c0 = 3 * f + i;
            if (grp[c0] != NONE)
                continue;
            if (frame_n > UINT32_MAX - 1)
                goto done;
            const uint32_t g = (uint32_t)frame_n;
            const uint32_t vrep = w[c0];
            const uint8_t orient = flags[f] & TRI_ORIENT;
            members.n = 0;
            stack.n = 0;
            if (!u32vec_push(&members, c0))
                goto done;
            grp[c0] = g;
            /* AssignRecur as an explicit stack: R pushed first, so L is walked first. */
            if (nb[prev3(c0)] != NONE && !u32vec_push(&stack, nb[prev3(c0)]))
                goto done;
            if (nb[c0] != NONE && !u32vec_push(&stack, nb[c0]))
                goto done;
            while (stack.n > 0) {
                const uint32_t t = stack.v[--stack.n];
                const uint32_t *tw = &w[3 * (size_t)t];
                const uint32_t k = tw[0] == vrep ? 0 : (tw[1] == vrep ? 1 : 2);
                const uint32_t c = 3 * t + k;
                if (grp[c] != NONE)
                    continue; /* ours already, or another group's */
                if ((flags[t] & TRI_GROUP_WITH_ANY) && grp[3 * t] == NONE &&
                    grp[3 * t + 1] == NONE && grp[3 * t + 2] == NONE)
                    flags[t] = (uint8_t)((flags[t] & ~TRI_ORIENT) | orient);
                if ((flags[t] & TRI_ORIENT) != orient)
                    continue;
                if (!u32vec_push(&members, c))
                    goto done;
                grp[c] = g;
                if (nb[prev3(c)] != NONE && !u32vec_push(&stack, nb[prev3(c)]))
                    goto done;
                if (nb[c] != NONE && !u32vec_push(&stack, nb[c]))
                    goto done;
            }
            if (frame_n == frame_cap) {
                size_t cap = 2 * frame_cap;
                float *p = bake_realloc(frames, bake_mul_size(cap, 4 * sizeof *p));
                if (!p)
                    goto done;
                frames = p;
                frame_cap = cap;
            }
            float *out = &frames[4 * frame_n++];
            eval_tspace(members.v, members.n, load3(&normals[3 * (size_t)vrep]), positions, w,
                        flags, tri_os, out);
            out[3] = orient ? 1.0f : -1.0f;
        }
    }

    /* 7. Degenerate corners copy the first good corner at their welded index. */
    if (degenerate) {
        first_good = bake_alloc_large(vertex_count, sizeof *first_good);
        if (!first_good)
            goto done;
        memset(first_good, 0xff, (size_t)vertex_count * sizeof *first_good);
        for (size_t c = 0; c < corners; c++)
            if (!(flags[c / 3] & TRI_DEGENERATE) && first_good[w[c]] == NONE)
                first_good[w[c]] = (uint32_t)c;
        for (size_t c = 0; c < corners; c++)
            if (flags[c / 3] & TRI_DEGENERATE) {
                uint32_t src = first_good[w[c]];
                grp[c] = src == NONE ? NONE : grp[src];
            }
    }
    for (size_t c = 0; c < corners; c++)
        if (grp[c] == NONE)
            grp[c] = 0;

    *frames_out = frames;
    *frame_count_out = (uint32_t)frame_n;
    frames = NULL;
    r = BAKE_OK;
done:
    bake_free(rep);
    bake_free(w);
    bake_free(nb);
    bake_free(flags);
    bake_free(tri_os);
    bake_free(first_good);
    bake_free(members.v);
    bake_free(stack.v);
    bake_free(frames);
    return r;
}
