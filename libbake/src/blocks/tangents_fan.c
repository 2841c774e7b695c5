/* tangents_fan.c — MikkTSpace's steps 4-6 (tangents_mikk.c) per welded vertex: its
 * corners in a list (a counting sort of all corners by welded index), paired across the
 * edges at it as BuildNeighborsFast pairs them, their shares computed (tangents_share.c),
 * and walked as AssignRecur walks them, in scratch arrays the size of a few fans. */
#include "tangents_mikk.h"

#include <stdlib.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
void bake__mikk_corners_by_vertex(mikk_ctx *x, int threads)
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
            if (!bake__mikk_group_add(out, sum, orient[0]))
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
        if (!bake__mikk_group_add(out, sum, o))
            return 0;
    }
    for (uint32_t i = 0; i < k; i++)
        x->grp[corner[i]] = group[i];
    return 1;
}

void bake__mikk_fan_part(void *pc, uint32_t part)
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
            size_t i = 0;
            for (size_t u = v; u < vb; u++) {
                const float *p = &x->positions[3 * u], *n = &x->normals[3 * u];
                for (const size_t e = end_of[u] - begin; i < e; i++) {
                    const uint32_t t = corner[i] / 3;
                    const float *a = &x->positions[3 * (size_t)f.in[i]];
                    const float *b = &x->positions[3 * (size_t)f.out[i]];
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
    bake__mikk_normalize(out->frames, out->n, 0);
    bake_free(f.block);
}

