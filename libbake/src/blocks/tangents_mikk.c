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
 * So steps 4-6 run per welded vertex: its corners (a counting sort of the
 * corners by welded index, ascending within each) are paired across the edges
 * at it, every edge decided from the same sides at both its ends, then walked
 * from in corner order as the reference walks them, over their shares
 * computed beforehand, four corners at a time in SSE2 with the bits of one at
 * a time (tangents_share.c): all of it in a few scratch arrays the size of the
 * vertex's fan, with no table of neighbours over the whole mesh. The weld,
 * steps 3 and 4 run on two threads for large meshes, each on its own range of
 * triangles, vertices or hash-table half, the vertices' steps 4-6 over the two
 * halves of the welded vertex ids. The one thing walks of different vertices
 * share is a GROUP_WITH_ANY triangle, which takes the orientation of the
 * first group to reach it: a mesh with such triangles gets its neighbours per
 * vertex into a table, and is walked once, in corner order, over shares
 * computed beforehand on two threads. Either way the frames are the same, bit
 * for bit, as on one thread (their numbering differs, which nothing
 * downstream reads).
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
 *  - Float detail: fdlibm's acosf (glibc's, our own copy in tangents_share.c)
 *    for (float)acos, the corner angle's cosine from one
 *    division instead of two normalised edges, UV v negated instead of 1 - v:
 *    differences in the last bits only.
 */
#define _POSIX_C_SOURCE 200809L /* pthreads under -std=c11 */
#include "tangents_internal.h"

#include <float.h>
#include <pthread.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

static inline int veq(const float *a, const float *b)
{
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/* A growable array of uint32 (the walk's stack). */
typedef struct u32vec {
    uint32_t *v;
    size_t n, cap;
} u32vec;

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

/* An edge at a welded vertex v as BuildNeighborsFast sorts it (step 4, fan_pair): the
 * other end, the corner the edge starts at (3 * triangle + edge), and which of v's
 * corners it belongs to, leaving v (it starts at that corner) or entering it. */
typedef struct fan_edge {
    uint32_t other;
    uint32_t start;
    uint32_t owner; /* the corner's place in v's list, times 2, plus 1 when entering */
} fan_edge;

static int fan_edge_cmp(const void *pa, const void *pb)
{
    const fan_edge *a = pa, *b = pb;
    if (a->other != b->other)
        return a->other < b->other ? -1 : 1;
    return a->start < b->start ? -1 : a->start > b->start;
}

/* What the parallel parts of bake__mikk_corner_frames share. */
typedef struct mikk_ctx {
    uint32_t vertex_count, triangle_count;
    const float *positions, *normals, *uv;
    const uint32_t *indices, *rep;
    uint32_t *w, *nb, *grp;
    uint8_t *flags;
    float *tri_os;         /* 3 floats per triangle: tri_derivs' dP/du */
    size_t degenerate[2];  /* per part */
    size_t with_any[2];    /* per part: good GROUP_WITH_ANY triangles */
    uint32_t *cnt[2];      /* step 4: per part, corners per welded vertex, then where the part's next goes */
    uint32_t *vc;          /* step 4: the good corners by welded vertex (ascending within each) */
    uint32_t fan_max;      /* step 4: the most corners at one welded vertex */
    float *share;          /* the serial walk's: 3 floats per corner (share_part), or NULL */
} mikk_ctx;

/* Steps 2 and 3 for triangle t over welded ids tw: its flags, and in *os its
 * normalised dP/du with the orientation's sign (zero where it has none). */
static inline uint8_t tri_derivs(const mikk_ctx *x, const uint32_t *tw, vec3 *os)
{
    const float *v1 = &x->positions[3 * (size_t)tw[0]];
    const float *v2 = &x->positions[3 * (size_t)tw[1]];
    const float *v3 = &x->positions[3 * (size_t)tw[2]];
    *os = (vec3){0, 0, 0};
    if (veq(v1, v2) || veq(v1, v3) || veq(v2, v3))
        return TRI_DEGENERATE;
    const float *t1 = &x->uv[2 * (size_t)tw[0]];
    const float *t2 = &x->uv[2 * (size_t)tw[1]];
    const float *t3 = &x->uv[2 * (size_t)tw[2]];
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
            *os = (vec3){k * vos[0], k * vos[1], k * vos[2]};
        }
        if (not_zero(len_os / abs_area) && not_zero(len_ot / abs_area))
            f &= (uint8_t)~TRI_GROUP_WITH_ANY;
    }
    return f;
}

/* Steps 1 (the welded id of each corner), 2 and 3 for part's triangles. */
static void tri_part(void *pc, uint32_t part)
{
    mikk_ctx *x = pc;
    size_t degenerate = 0, with_any = 0;
    for (size_t t = bake__part_begin(x->triangle_count, part),
                te = bake__part_end(x->triangle_count, part);
         t < te; t++) {
        uint32_t *tw = &x->w[3 * t];
        for (size_t i = 0; i < 3; i++)
            tw[i] = x->rep[x->indices[3 * t + i]];
        vec3 os;
        x->flags[t] = tri_derivs(x, tw, &os);
        x->tri_os[3 * t + 0] = os.x;
        x->tri_os[3 * t + 1] = os.y;
        x->tri_os[3 * t + 2] = os.z;
        degenerate += x->flags[t] == TRI_DEGENERATE;
        with_any += (x->flags[t] & TRI_GROUP_WITH_ANY) != 0; /* a degenerate one has no other flag */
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

/* Step 4, first pass: part's corners counted per welded vertex (degenerate triangles'
 * left out); every corner of the part in no group yet (step 5). */
static void count_part(void *pc, uint32_t part)
{
    mikk_ctx *x = pc;
    uint32_t *cnt = x->cnt[part];
    memset(cnt, 0, (size_t)x->vertex_count * sizeof *cnt);
    for (size_t t = bake__part_begin(x->triangle_count, part), te = bake__part_end(x->triangle_count, part);
         t < te; t++) {
        const uint32_t *tw = &x->w[3 * t];
        x->grp[3 * t] = x->grp[3 * t + 1] = x->grp[3 * t + 2] = NONE;
        if (x->flags[t] & TRI_DEGENERATE)
            continue;
        cnt[tw[0]]++;
        cnt[tw[1]]++;
        cnt[tw[2]]++;
    }
}

/* Step 4, second pass: part's corners into their welded vertices' lists, in corner order. */
static void scatter_part(void *pc, uint32_t part)
{
    mikk_ctx *x = pc;
    uint32_t *at = x->cnt[part];
    for (size_t t = bake__part_begin(x->triangle_count, part), te = bake__part_end(x->triangle_count, part);
         t < te; t++) {
        if (x->flags[t] & TRI_DEGENERATE)
            continue;
        for (uint32_t i = 0; i < 3; i++)
            x->vc[at[x->w[3 * t + i]]++] = (uint32_t)(3 * t + i);
    }
}

/* Step 4: the good corners of each welded vertex in ascending order (a counting sort,
 * each part's corners after the previous part's): x->vc, vertex v's from
 * x->cnt[1][v - 1] (0 for v = 0) to x->cnt[1][v]. x->cnt: two arrays of vertex_count
 * counters. */
static void corners_by_vertex(mikk_ctx *x, int threads)
{
    const uint32_t V = x->vertex_count;
    bake__run2(count_part, x, threads);
    /* where each part's corners at vertex v start: part 0's, then part 1's */
    uint32_t at = 0, most = 0;
    for (uint32_t v = 0; v < V; v++) {
        uint32_t n0 = x->cnt[0][v], n1 = x->cnt[1][v];
        x->cnt[0][v] = at;
        x->cnt[1][v] = at + n0;
        at += n0 + n1;
        most = n0 + n1 > most ? n0 + n1 : most;
    }
    x->fan_max = most;
    bake__run2(scatter_part, x, threads);
}

/* A batch of welded vertices' corners as steps 4-6 see them, each by its place in the
 * batch (the vertices' lists one after the other): scratch, one per thread, for up to
 * FAN_BATCH corners or one vertex's, whichever is more. */
enum { FAN_BATCH = 128 };

typedef struct fan {
    uint32_t *in, *out;     /* the welded ids before and after the corner in its triangle */
    uint32_t *left, *right; /* the corner (its place) across the edge leaving / entering it, or NONE */
    uint32_t *group;        /* its group (fan_walk), or NONE */
    uint32_t *stack;        /* fan_walk's: two per corner of a vertex at most */
    size_t stride;          /* the columns' length: the most corners, rounded up to 8 */
    float *cols;            /* step 6's input (bake__mikk_shares): 15 columns */
    float *share;           /* its output: 3 columns (x, y, z) */
    fan_edge *edges;        /* 2 per corner of a vertex: fan_pair's, where it sorts */
    uint8_t *orient;        /* TRI_ORIENT of the corner's triangle */
    void *block;
} fan;

static int fan_alloc(fan *f, size_t fan_max)
{
    const size_t n = (FAN_BATCH + fan_max + 8) & ~(size_t)7;
    /* 7 words per corner: the uint32 arrays; 18: the columns; 6: the edges; then orient */
    char *p = bake__malloc(bake__mul_size(n, 31 * sizeof(uint32_t) + 1));
    f->block = p;
    if (!p)
        return 0;
    memset(p, 0, n * 31 * sizeof(uint32_t)); /* the columns' lanes past a batch compute on zeros */
    uint32_t *u = (uint32_t *)(void *)p;
    f->in = u, f->out = u + n, f->left = u + 2 * n, f->right = u + 3 * n, f->group = u + 4 * n;
    f->stack = u + 5 * n;
    f->stride = n;
    f->cols = (float *)(void *)(u + 7 * n);
    f->share = (float *)(void *)(u + 22 * n);
    f->edges = (fan_edge *)(void *)(u + 25 * n);
    f->orient = (uint8_t *)(u + 31 * n);
    return 1;
}

/* The same scratch from the corner at place at of the batch on (edges and stack shared). */
static fan fan_from(const fan *f, size_t at)
{
    fan s = *f;
    s.in += at, s.out += at, s.left += at, s.right += at, s.group += at, s.orient += at, s.share += at;
    return s;
}

/* Which of the first k <= 16 corners (bits) go towards welded id u (*leaving: out[j] == u)
 * and come from it (*entering: in[j] == u). The arrays hold 16 ids from where they start. */
static inline void same_ids(const fan *f, uint32_t k, uint32_t u, uint32_t *leaving, uint32_t *entering)
{
    const uint32_t keep = (1u << k) - 1;
#if defined(__SSE2__)
    const __m128i uu = _mm_set1_epi32((int)u);
    uint32_t lv = 0, en = 0;
    for (uint32_t j = 0; j < k; j += 4) {
        const __m128i o = _mm_loadu_si128((const __m128i *)(const void *)&f->out[j]);
        const __m128i n = _mm_loadu_si128((const __m128i *)(const void *)&f->in[j]);
        lv |= (uint32_t)_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(o, uu))) << j;
        en |= (uint32_t)_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(n, uu))) << j;
    }
    *leaving = lv & keep;
    *entering = en & keep;
#else
    uint32_t lv = 0, en = 0;
    for (uint32_t j = 0; j < k; j++) {
        lv |= (uint32_t)(f->out[j] == u) << j;
        en |= (uint32_t)(f->in[j] == u) << j;
    }
    *leaving = lv & keep;
    *entering = en & keep;
#endif
}

/* Step 4 (BuildNeighborsFast) at one welded vertex v, over its k corners (ascending):
 * left[i] = j where corner j's triangle lies across the edge leaving corner i, and then
 * right[j] = i. An edge v-u joins a corner leaving v towards u with one entering v from u;
 * where more than two triangles share it, the reference's order: its sides sorted by the
 * corners they start at, each joined to the first later one of the other direction not
 * yet joined. Every edge at v is decided here as at its other end, from the same sides. */
static void fan_pair(fan *f, const uint32_t *corner, uint32_t k)
{
    for (uint32_t i = 0; i < k; i++)
        f->left[i] = f->right[i] = NONE;
    if (k <= 16) {
        /* the usual case: one corner leaving towards u, one entering from it, or none */
        uint32_t i = 0;
        for (; i < k; i++) {
            uint32_t leaving, entering;
            same_ids(f, k, f->out[i], &leaving, &entering);
            if (entering == 0)
                continue;
            if (leaving != 1u << i || (entering & (entering - 1)))
                break;
            const uint32_t from = (uint32_t)__builtin_ctz(entering);
            f->left[i] = from;
            f->right[from] = i;
        }
        if (i == k)
            return;
        for (i = 0; i < k; i++)
            f->left[i] = f->right[i] = NONE;
    }
    fan_edge *e = f->edges;
    const size_t n = 2 * (size_t)k;
    for (uint32_t i = 0; i < k; i++) {
        e[2 * i] = (fan_edge){f->out[i], corner[i], 2 * i};
        e[2 * i + 1] = (fan_edge){f->in[i], prev3(corner[i]), 2 * i + 1};
    }
    if (n <= 32) {
        for (size_t i = 1; i < n; i++) {
            fan_edge y = e[i];
            size_t j = i;
            while (j > 0 && fan_edge_cmp(&e[j - 1], &y) > 0) {
                e[j] = e[j - 1];
                j--;
            }
            e[j] = y;
        }
    } else {
        qsort(e, n, sizeof *e, fan_edge_cmp); /* keys are unique: deterministic */
    }
    for (size_t a = 0; a < n; a++) {
        const uint32_t oa = e[a].owner;
        if (((oa & 1) ? f->right : f->left)[oa >> 1] != NONE)
            continue;
        for (size_t b = a + 1; b < n && e[b].other == e[a].other; b++) {
            const uint32_t ob = e[b].owner;
            if ((ob & 1) == (oa & 1) || ((ob & 1) ? f->right : f->left)[ob >> 1] != NONE)
                continue;
            const uint32_t lv = (oa & 1) ? ob >> 1 : oa >> 1, en = (oa & 1) ? oa >> 1 : ob >> 1;
            f->left[lv] = en;
            f->right[en] = lv;
            break;
        }
    }
}

/* The groups one walk makes (below): their frames, 4 floats each, numbered from 1. */
typedef struct group_list {
    float *frames;
    size_t n, cap;
    size_t first_cap; /* what a first block holds: about one group per welded vertex */
    u32vec stack;
    int failed;   /* out of memory */
    int borrowed; /* frames lie in a block the walk does not own */
} group_list;

/* A group's frame (step 6's end): its shares' sum normalised, w from its orientation. */
static int group_add(group_list *out, vec3 sum, uint8_t orient)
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
    sum = normalize_safe(sum);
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
            if (!group_add(out, sum, orient))
                goto fail;
        }
    }
    return;
fail:
    out->failed = 1;
}

/* Steps 5 and 6 at one welded vertex, for a mesh without GROUP_WITH_ANY triangles (its
 * groups depend on its own corners alone): walk_groups' walks from its corners, in
 * corner order, the same visits in the same order, over fan_pair's neighbours and the
 * shares computed beforehand; each corner's group id into x->grp. */
static int fan_walk(const mikk_ctx *x, fan *f, const uint32_t *corner, uint32_t k, group_list *out)
{
    uint32_t *group = f->group, *stack = f->stack;
    const uint32_t *left = f->left, *right = f->right;
    const uint8_t *orient = f->orient;
    const float *sx = f->share, *sy = sx + f->stride, *sz = sy + f->stride;
    if (k > 0 && out->n < (size_t)UINT32_MAX - 2) {
        /* The usual case, a closed fan of one orientation: the walk from corner 0 follows
         * the edges leaving each corner around the fan back to 0 (what it pushes across
         * the entering edges it has met already), so the group is the whole fan, summed
         * in the order of that cycle. */
        vec3 sum = {0, 0, 0};
        sum.x += sx[0];
        sum.y += sy[0];
        sum.z += sz[0];
        uint32_t j = left[0], steps = 1;
        uint8_t same = 0;
        while (j != NONE && j != 0 && steps < k) {
            same |= orient[j] ^ orient[0];
            sum.x += sx[j];
            sum.y += sy[j];
            sum.z += sz[j];
            j = left[j];
            steps++;
        }
        if (j == 0 && steps == k && !same) {
            if (!group_add(out, sum, orient[0]))
                return 0;
            const uint32_t g = (uint32_t)out->n;
            for (uint32_t i = 0; i < k; i++)
                x->grp[corner[i]] = g;
            return 1;
        }
    }
    for (uint32_t i = 0; i < k; i++)
        group[i] = NONE;
    for (uint32_t i = 0; i < k; i++) {
        if (group[i] != NONE)
            continue;
        if (out->n >= (size_t)UINT32_MAX - 2) /* an id never NONE */
            return 0;
        const uint32_t g = (uint32_t)out->n + 1;
        const uint8_t o = orient[i];
        uint32_t sp = 0;
        group[i] = g;
        vec3 sum = {0, 0, 0};
        sum.x += sx[i];
        sum.y += sy[i];
        sum.z += sz[i];
        if (right[i] != NONE)
            stack[sp++] = right[i];
        if (left[i] != NONE)
            stack[sp++] = left[i];
        while (sp > 0) {
            const uint32_t j = stack[--sp];
            if (group[j] != NONE || orient[j] != o)
                continue;
            group[j] = g;
            sum.x += sx[j];
            sum.y += sy[j];
            sum.z += sz[j];
            if (right[j] != NONE)
                stack[sp++] = right[j];
            if (left[j] != NONE)
                stack[sp++] = left[j];
        }
        if (!group_add(out, sum, o))
            return 0;
    }
    for (uint32_t i = 0; i < k; i++)
        x->grp[corner[i]] = group[i];
    return 1;
}

/* Steps 4-6 per welded vertex over the lower or the upper half of them. walk: pairs and
 * walks each vertex's corners (fan_walk) into part[p]; otherwise only pairs them, into
 * x->nb (the triangle across each corner's leaving edge: walk_groups'). */
typedef struct fan_ctx {
    const mikk_ctx *x;
    int walk;
    group_list part[2];
} fan_ctx;

static void fan_part(void *pc, uint32_t part)
{
    fan_ctx *k = pc;
    const mikk_ctx *x = k->x;
    const uint32_t *w = x->w, *end_of = x->cnt[1];
    group_list *out = &k->part[part];
    fan f;
    if (!fan_alloc(&f, x->fan_max)) {
        out->failed = 1;
        return;
    }
    size_t v = bake__part_begin(x->vertex_count, part), ve = bake__part_end(x->vertex_count, part);
    size_t begin = v == 0 ? 0 : end_of[v - 1];
    while (v < ve) {
        /* a batch: vertices v .. vb - 1, FAN_BATCH corners at most unless v has more */
        size_t vb = v + 1;
        while (vb < ve && end_of[vb] - begin <= FAN_BATCH)
            vb++;
        const uint32_t *corner = &x->vc[begin];
        const size_t m = end_of[vb - 1] - begin, st = f.stride;
        for (size_t i = 0; i < m; i++) {
            f.in[i] = w[prev3(corner[i])];
            f.out[i] = w[next3(corner[i])];
        }
        if (k->walk) {
            float *col = f.cols;
            for (size_t i = 0; i < m; i++) {
                const uint32_t c = corner[i], t = c / 3;
                const float *p = &x->positions[3 * (size_t)w[c]], *n = &x->normals[3 * (size_t)w[c]];
                const float *a = &x->positions[3 * (size_t)f.in[i]], *b = &x->positions[3 * (size_t)f.out[i]];
                const float *os = &x->tri_os[3 * (size_t)t];
                f.orient[i] = x->flags[t] & TRI_ORIENT;
                for (int d = 0; d < 3; d++) {
                    col[d * st + i] = p[d];
                    col[(3 + d) * st + i] = n[d];
                    col[(6 + d) * st + i] = a[d];
                    col[(9 + d) * st + i] = b[d];
                    col[(12 + d) * st + i] = os[d];
                }
            }
            bake__mikk_shares(m, col, st, f.share, 0);
        }
        for (size_t at = 0; v < vb; v++) {
            const uint32_t n = (uint32_t)(end_of[v] - begin - at);
            fan s = fan_from(&f, at);
            fan_pair(&s, corner + at, n);
            if (!k->walk) {
                for (uint32_t i = 0; i < n; i++)
                    x->nb[corner[at + i]] = s.left[i] == NONE ? NONE : corner[at + s.left[i]] / 3;
            } else if (!fan_walk(x, &s, corner + at, n, out)) {
                out->failed = 1;
                bake_free(f.block);
                return;
            }
            at += n;
        }
        begin = end_of[vb - 1];
    }
    bake_free(f.block);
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
    corners_by_vertex(&x, threads);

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
        bake__run2(fan_part, &fk, threads);
    } else {
        nb = bake__alloc_large(corners, sizeof *nb);
        share = bake__alloc_large(corners, 3 * sizeof *share);
        if (!nb || !share)
            goto done;
        x.nb = nb;
        x.share = share;
        bake__run2(fan_part, &fk, threads);
        if (fk.part[0].failed || fk.part[1].failed)
            goto done;
        bake__run2(share_part, &x, threads);
        walk_groups(&x, grp, flags, &fk.part[0]);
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
