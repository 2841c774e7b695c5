/* tangents_mikk.h — what the parts of MikkTSpace's steps share: tangents_mikk.c (the
 * steps in order, and the walk of meshes with GROUP_WITH_ANY triangles) and
 * tangents_fan.c (steps 4-6 per welded vertex). */
#ifndef BAKE_TANGENTS_MIKK_H
#define BAKE_TANGENTS_MIKK_H

#include "tangents_internal.h"

#define NONE UINT32_MAX

enum {
    TRI_DEGENERATE = 1,     /* MARK_DEGENERATE */
    TRI_GROUP_WITH_ANY = 4, /* GROUP_WITH_ANY */
    TRI_ORIENT = 8          /* ORIENT_PRESERVING */
};

static inline uint32_t next3(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
static inline uint32_t prev3(uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }

/* A growable array of uint32 (the walk's stack). */
typedef struct u32vec {
    uint32_t *v;
    size_t n, cap;
} u32vec;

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

/* The groups one walk makes (walk_groups, fan_walk): their frames, 4 floats each,
 * numbered from 1. */
typedef struct group_list {
    float *frames;
    size_t n, cap;
    size_t first_cap; /* what a first block holds: about one group per welded vertex */
    u32vec stack;
    int failed;   /* out of memory */
    int borrowed; /* frames lie in a block the walk does not own */
} group_list;

/* Steps 4-6 per welded vertex over the lower or the upper half of them. walk: pairs and
 * walks each vertex's corners (fan_walk) into part[p]; otherwise only pairs them, into
 * x->nb (the triangle across each corner's leaving edge: walk_groups'). */
typedef struct fan_ctx {
    const mikk_ctx *x;
    int walk;
    group_list part[2];
} fan_ctx;

/* Steps 2 and 3 for one triangle (tangents_share.c) with corners at v1, v2, v3 and UVs
 * t1, t2, t3: its flags (TRI_*), and in os its normalised dP/du with the orientation's
 * sign (zero where it has none). */
uint8_t bake__mikk_tri1(const float *v1, const float *v2, const float *v3, const float *t1, const float *t2,
                        const float *t3, float *os);

/* bake__mikk_tri1 for k triangles, the same bits, several at a time: in: 15 columns of
 * stride floats (v1's x, y, z, v2's, v3's, t1's u, v, t2's, t3's), os: 3 columns, flags:
 * k + 7 bytes; stride >= k rounded up to 8, the columns' entries from k to there set.
 * lanes as for bake__mikk_shares; returns the lanes it used. */
size_t bake__mikk_tris(size_t k, const float *in, size_t stride, float *os, uint8_t *flags, int lanes);

/* A group's frame (step 6's end) after the groups in out: its shares' sum (normalised
 * afterwards, all of a list's at once: bake__mikk_normalize), w from its orientation;
 * 0 when out of memory. */
int bake__mikk_group_add(group_list *out, vec3 sum, uint8_t orient);

/* Step 4's first half (tangents_fan.c): x->vc and x->cnt[1], x->fan_max. */
void bake__mikk_corners_by_vertex(mikk_ctx *x, int threads);

/* bake__run2's part function of steps 4-6 per welded vertex (a fan_ctx). */
void bake__mikk_fan_part(void *fan_ctx, uint32_t part);

#endif
