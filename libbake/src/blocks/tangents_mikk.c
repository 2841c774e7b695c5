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
 *     opposite directions) are neighbours; where more than two triangles share
 *     one, its sides are taken in the order of the corners they start at
 *     (3 * triangle + edge), each paired with the first later one of the other
 *     direction, as the reference's sort by (lower index, higher index,
 *     triangle) pairs them.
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
 * Speed: each corner's share of its group's tangent (step 6: its angle times
 * the projected dP/du) depends on the corner alone, and a group holds the
 * corners of one welded vertex only, so the groups of different vertices do
 * not touch and a group's sum can be added up in the walk's order (the same
 * float operations in the same order as evaluating each group afterwards).
 * So steps 4-6 run per welded vertex (tangents_fan.c), in scratch arrays the
 * size of a few fans and no table of neighbours over the whole mesh: the
 * corners (a counting sort by welded index, ascending within each vertex) of
 * a batch of vertices get their shares computed together, eight lanes in AVX
 * or four in SSE2 with the bits of one at a time (tangents_share.c); then
 * each vertex's corners are paired across the edges at it, every edge decided
 * from the same sides at both its ends, and walked from in corner order as
 * the reference walks them (a closed fan of one orientation, which that walk
 * goes round once, summed along its cycle), the groups' frames normalised
 * afterwards, several at once. Steps 2 and 3 take batches of triangles on the
 * same lanes (tangents_share.c). The weld, steps 3 and 4 run on
 * two threads for large meshes, each on its own range of triangles, vertices
 * or hash-table half, the vertices' steps 4-6 over the two halves of the
 * welded vertex ids. The one thing walks of different vertices share is a
 * GROUP_WITH_ANY triangle, which takes the orientation of the first group to
 * reach it: a mesh with such triangles gets its neighbours per vertex into a
 * table, and is walked once, in corner order, over shares computed beforehand
 * on two threads. Either way the frames are the same, bit for bit, as on one
 * thread (their numbering differs, which nothing downstream reads).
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
#define _POSIX_C_SOURCE 200809L /* pthreads under -std=c11 */
#include "tangents_mikk.h"

#include <pthread.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int u32vec_grow(u32vec *a)
{
    {
        size_t cap = a->cap ? 2 * a->cap : 64;
        uint32_t *p = bake__realloc(a->v, bake__mul_size(cap, sizeof *p));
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

/* Steps 1 (the welded id of each corner), 2 and 3 for part's triangles, in batches of
 * TRI_BATCH through bake__mikk_tris. */
enum { TRI_BATCH = 64 };

static void tri_part(void *pc, uint32_t part)
{
    mikk_ctx *x = pc;
    size_t degenerate = 0, with_any = 0;
    float col[15 * TRI_BATCH] = {0}, os[3 * TRI_BATCH];
    uint8_t fl[TRI_BATCH + 8];
    for (size_t t0 = bake__part_begin(x->triangle_count, part), te = bake__part_end(x->triangle_count, part);
         t0 < te; t0 += TRI_BATCH) {
        const size_t m = te - t0 < TRI_BATCH ? te - t0 : TRI_BATCH;
        for (size_t i = 0; i < m; i++) {
            uint32_t *tw = &x->w[3 * (t0 + i)];
            for (size_t c = 0; c < 3; c++) {
                tw[c] = x->rep[x->indices[3 * (t0 + i) + c]];
                const float *p = &x->positions[3 * (size_t)tw[c]], *uv = &x->uv[2 * (size_t)tw[c]];
                col[(3 * c) * TRI_BATCH + i] = p[0];
                col[(3 * c + 1) * TRI_BATCH + i] = p[1];
                col[(3 * c + 2) * TRI_BATCH + i] = p[2];
                col[(9 + 2 * c) * TRI_BATCH + i] = uv[0];
                col[(10 + 2 * c) * TRI_BATCH + i] = uv[1];
            }
        }
        bake__mikk_tris(m, col, TRI_BATCH, os, fl, 0);
        for (size_t i = 0; i < m; i++) {
            const size_t t = t0 + i;
            x->flags[t] = fl[i];
            x->tri_os[3 * t + 0] = os[i];
            x->tri_os[3 * t + 1] = os[TRI_BATCH + i];
            x->tri_os[3 * t + 2] = os[2 * TRI_BATCH + i];
            degenerate += fl[i] == TRI_DEGENERATE;
            with_any += (fl[i] & TRI_GROUP_WITH_ANY) != 0; /* a degenerate one has no other flag */
        }
    }
    x->degenerate[part] = degenerate;
    x->with_any[part] = with_any;
}

/* Step 6 for corner i of triangle t (tangents_share.c). */
static inline void corner_share(const mikk_ctx *x, size_t t, int i, float *out)
{
    const uint32_t *tw = &x->w[3 * t];
    bake__mikk_share1(&x->positions[3 * (size_t)tw[i]], &x->normals[3 * (size_t)tw[i]],
                      &x->positions[3 * (size_t)tw[(i + 2) % 3]], &x->positions[3 * (size_t)tw[(i + 1) % 3]],
                      &x->tri_os[3 * t], out);
}

/* Step 6 per corner of part's triangles into x->share (the walk's order-dependent path,
 * below). Degenerate and GROUP_WITH_ANY triangles add nothing to a group: left unset. */
static void share_part(void *pc, uint32_t part)
{
    mikk_ctx *x = pc;
    for (size_t t = bake__part_begin(x->triangle_count, part),
                te = bake__part_end(x->triangle_count, part);
         t < te; t++) {
        if (x->flags[t] & (TRI_DEGENERATE | TRI_GROUP_WITH_ANY))
            continue;
        float *sh = &x->share[9 * t];
        for (int i = 0; i < 3; i++)
            corner_share(x, t, i, &sh[3 * i]);
    }
}

/* A group's frame (step 6's end): its shares' sum normalised, w from its orientation. */
int bake__mikk_group_add(group_list *out, vec3 sum, uint8_t orient)
{
    if (out->n == out->cap) {
        size_t cap = out->cap ? 2 * out->cap : out->first_cap;
        /* a first or a borrowed block's successor on huge pages (core/alloc.c), then
         * grown as any other */
        float *p = out->cap && !out->borrowed ? bake__realloc(out->frames, bake__mul_size(cap, 4 * sizeof *p))
                                              : bake__alloc_large(cap, 4 * sizeof *p);
        if (!p)
            return 0;
        if (out->borrowed && out->n)
            memcpy(p, out->frames, out->n * 4 * sizeof *p);
        out->borrowed = 0;
        out->frames = p;
        out->cap = cap;
    }
    float *o = &out->frames[4 * out->n++];
    o[0] = sum.x;
    o[1] = sum.y;
    o[2] = sum.z;
    o[3] = orient ? 1.0f : -1.0f;
    return 1;
}

/* Steps 5 and 6 over all corners, for a mesh with GROUP_WITH_ANY triangles: from each
 * good corner not yet in a group, in corner order, a group is walked and evaluated as
 * soon as it is complete: its members' shares (share_part) added in the order the walk
 * reaches them (GROUP_WITH_ANY triangles' corners add none), then normalised. Group g is
 * grp[c] = g (1-based in out). A group holds corners of one welded vertex only, but a
 * GROUP_WITH_ANY triangle takes the orientation of the first group that reaches it, so
 * the walks of different vertices depend on each other's order: one walk, in corner order. */
static void walk_groups(const mikk_ctx *x, uint32_t *grp, uint8_t *flags, group_list *out)
{
    const uint32_t *w = x->w, *nb = x->nb;
    const float *share = x->share;
    u32vec *stack = &out->stack;
    for (uint32_t f = 0; f < x->triangle_count; f++) {
        if (flags[f] & (TRI_DEGENERATE | TRI_GROUP_WITH_ANY))
            continue;
        for (uint32_t i = 0; i < 3; i++) {
            const uint32_t c0 = 3 * f + i;
            const uint32_t vrep = w[c0];
            if (grp[c0] != NONE)
                continue;
            if (out->n >= (size_t)UINT32_MAX - 2) /* an id never NONE */
                goto fail;
            const uint32_t g = (uint32_t)out->n + 1;
            const uint8_t orient = flags[f] & TRI_ORIENT;
            stack->n = 0;
            grp[c0] = g;
            vec3 sum = {0, 0, 0}, s0 = load3(&share[3 * (size_t)c0]);
            sum.x += s0.x;
            sum.y += s0.y;
            sum.z += s0.z;
            /* AssignRecur as an explicit stack: R pushed first, so L is walked first. */
            if (nb[prev3(c0)] != NONE && !u32vec_push(stack, nb[prev3(c0)]))
                goto fail;
            if (nb[c0] != NONE && !u32vec_push(stack, nb[c0]))
                goto fail;
            while (stack->n > 0) {
                const uint32_t t = stack->v[--stack->n];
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
                grp[c] = g;
                if (!(flags[t] & TRI_GROUP_WITH_ANY)) {
                    const vec3 sc = load3(&share[3 * (size_t)c]);
                    sum.x += sc.x;
                    sum.y += sc.y;
                    sum.z += sc.z;
                }
                if (nb[prev3(c)] != NONE && !u32vec_push(stack, nb[prev3(c)]))
                    goto fail;
                if (nb[c] != NONE && !u32vec_push(stack, nb[c]))
                    goto fail;
            }
            if (!bake__mikk_group_add(out, sum, orient))
                goto fail;
        }
    }
    return;
fail:
    out->failed = 1;
}

/* The corners' group ids after the walk, over two halves of the corners: the upper
 * vertex half's ids moved up by shift (past the lower half's groups), and with zero set,
 * no group (NONE) made the initial space 0. */
typedef struct renumber_ctx {
    uint32_t *grp;
    const uint32_t *w;
    size_t corners;
    uint32_t upper, shift;
    int zero;
} renumber_ctx;

static void renumber_part(void *pc, uint32_t part)
{
    const renumber_ctx *k = pc;
    uint32_t *grp = k->grp;
    for (size_t c = bake__part_begin(k->corners, part), ce = bake__part_end(k->corners, part); c < ce; c++) {
        const uint32_t g = grp[c];
        if (g == NONE)
            grp[c] = k->zero ? 0 : NONE;
        else if (k->w[c] >= k->upper)
            grp[c] = g + k->shift;
    }
}

bake_result bake__mikk_corner_frames(uint32_t vertex_count, const float *positions,
                                    const float *normals, const float *uv,
                                    uint32_t triangle_count, const uint32_t *indices,
                                    uint32_t *corner_frame, float **frames_out,
                                    uint32_t *frame_count_out)
{
    *frames_out = NULL;
    *frame_count_out = 0;
    const size_t corners = 3 * (size_t)triangle_count;
    /* a second thread pays off from about this size on */
    const int threads = triangle_count >= BAKE_THREAD_MIN ? 2 : 1;
    bake_result r = BAKE_ERR_NOMEM;
    /* Fresh memory costs most as page faults (core/alloc.c): the per-vertex arrays (the
     * weld's representatives, step 4's two counter arrays, step 7's first good corners in
     * the first of those) and the per-triangle flags share one block, whole huge pages
     * where the arrays alone would each be too small for them. */
    uint32_t *small = bake__alloc_large(3 * (size_t)vertex_count + ((size_t)triangle_count + 3) / 4,
                                        sizeof *small);
    uint32_t *rep = small;
    uint32_t *w = bake__alloc_large(corners, sizeof *w);
    uint32_t *vc = bake__alloc_large(corners, sizeof *vc);
    uint8_t *flags = small ? (uint8_t *)(small + 3 * (size_t)vertex_count) : NULL;
    float *tri_os = bake__alloc_large(triangle_count, 3 * sizeof *tri_os);
    uint32_t *nb = NULL;
    float *share = NULL, *block = NULL;
    fan_ctx fk = {0};
    float *frames = NULL;
    size_t frame_n = 0;
    uint32_t *grp = corner_frame; /* NONE: not (yet) in a group */
    if (!small || !w || !vc || !tri_os)
        goto done;

    /* 1. Weld. */
    {
        const bake__weld_attr key[3] = {{positions, 3}, {normals, 3}, {uv, 2}};
        r = bake__weld_keys(vertex_count, key, 3, 0, rep);
        if (r != BAKE_OK)
            goto done;
        r = BAKE_ERR_NOMEM;
    }

    /* 1. (welded ids per corner) + 2. + 3. Degenerates; derivatives, orientation,
     * group-with-any. */
    mikk_ctx x = {.vertex_count = vertex_count, .triangle_count = triangle_count,
                  .positions = positions, .normals = normals, .uv = uv, .indices = indices,
                  .rep = rep, .w = w, .grp = grp, .flags = flags, .tri_os = tri_os, .vc = vc,
                  .cnt = {small + vertex_count, small + 2 * (size_t)vertex_count}};
    bake__run2(tri_part, &x, threads);
    const size_t degenerate = x.degenerate[0] + x.degenerate[1];
    const size_t with_any = x.with_any[0] + x.with_any[1];

    /* 4. The corners of each welded vertex (and every corner in no group yet). */
    bake__mikk_corners_by_vertex(&x, threads);

    /* 4. - 6. Neighbours, groups, frames. Without GROUP_WITH_ANY triangles, per welded
     * vertex, its corners paired and walked (fan_walk) at once, over the two halves of
     * the welded vertices on two threads; with them, the pairs into nb, then one walk in
     * corner order over shares computed beforehand on two threads (walk_groups). */
    fk.x = &x;
    fk.walk = with_any == 0;
    /* One block holds the frames: the reference's initial space, the lower half's groups
     * in place (with room for about one group per welded vertex in all), then the upper
     * half's at its end, moved down after the lower half's once both are done (where they
     * fit; either grows elsewhere as walk_groups sizes it). */
    const size_t cap0 = fk.walk ? bake__part_end(vertex_count, 0) - bake__part_begin(vertex_count, 0) + 1
                                : (size_t)vertex_count + 1;
    const size_t cap1 = fk.walk ? bake__part_end(vertex_count, 1) - bake__part_begin(vertex_count, 1) + 1 : 0;
    const size_t room = 1 + cap0 + cap1;
    block = bake__alloc_large(room + cap1, 4 * sizeof *block);
    if (!block)
        goto done;
    fk.part[0] = (group_list){.frames = block + 4, .cap = cap0 + cap1, .first_cap = cap0, .borrowed = 1};
    if (cap1)
        fk.part[1] = (group_list){.frames = block + 4 * room, .cap = cap1, .first_cap = cap1, .borrowed = 1};
    if (fk.walk) {
        bake__run2(bake__mikk_fan_part, &fk, threads);
    } else {
        nb = bake__alloc_large(corners, sizeof *nb);
        share = bake__alloc_large(corners, 3 * sizeof *share);
        if (!nb || !share)
            goto done;
        x.nb = nb;
        x.share = share;
        bake__run2(bake__mikk_fan_part, &fk, threads);
        if (fk.part[0].failed || fk.part[1].failed)
            goto done;
        bake__run2(share_part, &x, threads);
        walk_groups(&x, grp, flags, &fk.part[0]);
        if (!fk.part[0].failed)
            bake__mikk_normalize(fk.part[0].frames, fk.part[0].n, 0);
    }
    if (fk.part[0].failed || fk.part[1].failed)
        goto done;
    /* the frames: the reference's initial space, the lower half's groups, the upper half's
     * (its ids move up past the lower half's) */
    const size_t n0 = fk.part[0].n, n1 = fk.part[1].n;
    frame_n = 1 + n0 + n1;
    if (frame_n > UINT32_MAX - 1)
        goto done;
    if (fk.part[0].borrowed && frame_n <= room) {
        frames = block; /* the lower half's groups in place */
        block = NULL;
    } else {
        frames = bake__alloc_large(frame_n, 4 * sizeof *frames);
        if (!frames)
            goto done;
        if (n0)
            memcpy(frames + 4, fk.part[0].frames, n0 * 4 * sizeof *frames);
    }
    frames[0] = 1, frames[1] = 0, frames[2] = 0, frames[3] = -1;
    if (n1) /* never overlapping: the upper half's start at room >= frame_n where they came from */
        memmove(frames + 4 * (1 + n0), fk.part[1].frames, n1 * 4 * sizeof *frames);
    /* the upper half's ids moved up, and (without degenerate corners, which step 7 gives
     * their ids first) the corners in no group to 0, in one pass on two threads */
    renumber_ctx rn = {.grp = grp, .w = w, .corners = corners,
                       .upper = n1 ? (uint32_t)bake__part_begin(vertex_count, 1) : NONE,
                       .shift = (uint32_t)n0, .zero = !degenerate};
    if (n1 || !degenerate)
        bake__run2(renumber_part, &rn, threads);

    /* 7. Degenerate corners copy the first good corner at their welded index. */
    if (degenerate) {
        uint32_t *first_good = x.cnt[0]; /* step 4's, done with */
        memset(first_good, 0xff, (size_t)vertex_count * sizeof *first_good);
        for (size_t c = 0; c < corners; c++)
            if (!(flags[c / 3] & TRI_DEGENERATE) && first_good[w[c]] == NONE)
                first_good[w[c]] = (uint32_t)c;
        for (size_t c = 0; c < corners; c++)
            if (flags[c / 3] & TRI_DEGENERATE) {
                uint32_t src = first_good[w[c]];
                grp[c] = src == NONE ? NONE : grp[src];
            }
        for (size_t c = 0; c < corners; c++)
            if (grp[c] == NONE)
                grp[c] = 0;
    }

    *frames_out = frames;
    *frame_count_out = (uint32_t)frame_n;
    frames = NULL;
    r = BAKE_OK;
done:
    bake_free(small);
    bake_free(w);
    bake_free(vc);
    bake_free(nb);
    bake_free(tri_os);
    bake_free(share);
    for (int p = 0; p < 2; p++) {
        if (!fk.part[p].borrowed)
            bake_free(fk.part[p].frames);
        bake_free(fk.part[p].stack.v);
    }
    bake_free(block);
    bake_free(frames);
    return r;
}
