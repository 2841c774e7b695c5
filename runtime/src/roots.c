/* roots.c — the root map: for every HAIR texel of every level, the level-0 texel of its hair's
 * root (RG16UI, 0xFFFF: no hair), so that a fin finds where each hair it crosses stands and
 * draws it at its true width, as the strands do (strands.c finds the same roots).
 *
 * Level 0: a breadth-first flood from the roots (strands.c furrt__hair_is_root) through the
 * 4-neighbours that hold the same R (one hair's texels), each texel taking the root that
 * reaches it first. A coarser texel holds the hair of the first of its four children whose
 * (R, G) it kept (the bake's mip filter keeps one child's texel whole, FORMAT.md "Textures"),
 * and takes that child's root. */
#include "furrt_internal.h"

#include <stdlib.h>
#include <string.h>

#define NO_ROOT 0xFFFFu

static void flood_level0(const uint8_t *t, int w, int h, uint16_t *root, uint32_t *queue)
{
    size_t head = 0, tail = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            if (furrt__hair_is_root(t, w, h, x, y)) {
                root[2 * i] = (uint16_t)x;
                root[2 * i + 1] = (uint16_t)y;
                queue[tail++] = (uint32_t)i;
            } else {
                root[2 * i] = root[2 * i + 1] = NO_ROOT;
            }
        }
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    while (head < tail) {
        uint32_t i = queue[head++];
        int x = (int)(i % (uint32_t)w), y = (int)(i / (uint32_t)w);
        for (int k = 0; k < 4; k++) {
            int nx = x + dx[k], ny = y + dy[k];
            if (nx < 0 || ny < 0 || nx >= w || ny >= h)
                continue;
            size_t j = (size_t)ny * w + nx;
            if (root[2 * j] != NO_ROOT || t[2 * j] != t[2 * (size_t)i])
                continue;
            root[2 * j] = root[2 * (size_t)i];
            root[2 * j + 1] = root[2 * (size_t)i + 1];
            queue[tail++] = (uint32_t)j;
        }
    }
}

/* One level down: dst (w x h) from src (2w x 2h, or 1 wide/high where the level above is).
 * Stored RG8 levels keep one child's texel whole, so a coarse texel takes the root of the first
 * child equal to it. Decoded RGTC2 levels are near their children, not equal: a coarse texel
 * takes the root of the child nearest to it (the same height first, then the nearest distance;
 * the first of equals), among the children that have a root. */
static void mip_level(const uint8_t *ts, const uint16_t *rs, int sw, int sh, const uint8_t *td,
                      uint16_t *rd, int w, int h, int exact)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t d = (size_t)y * w + x;
            rd[2 * d] = rd[2 * d + 1] = NO_ROOT;
            if (td[2 * d] == 0)
                continue;
            int best = exact ? 1 : 1 << 30;
            for (int c = 0; c < 4; c++) {
                int cx = 2 * x + (c & 1), cy = 2 * y + (c >> 1);
                cx = cx < sw ? cx : sw - 1;
                cy = cy < sh ? cy : sh - 1;
                size_t s = (size_t)cy * sw + cx;
                if (ts[2 * s] == 0 || (!exact && rs[2 * s] == NO_ROOT))
                    continue;
                int cost = 256 * abs(ts[2 * s] - td[2 * d]) + abs(ts[2 * s + 1] - td[2 * d + 1]);
                if (cost < best) {
                    best = cost;
                    rd[2 * d] = rs[2 * s];
                    rd[2 * d + 1] = rs[2 * s + 1];
                    if (cost == 0)
                        break;
                }
            }
        }
}

/* The HAIR levels as RG8 texels in lv[]: the stored levels, or (RGTC2) all of them decoded into
 * one block, returned for the caller to free; compression may move a root, and the strands find
 * theirs in the decoded levels too. *failed on want of memory. */
static uint8_t *rg8_levels(furrt *rt, const fur_texture *hair, const uint8_t **lv, int *failed)
{
    *failed = 0;
    if (hair->format != FUR_TEXTURE_RGTC2) {
        for (uint32_t l = 0; l < hair->levels; l++)
            lv[l] = hair->level_data[l];
        return NULL;
    }
    size_t total = 0;
    for (uint32_t l = 0, w = hair->width, h = hair->height; l < hair->levels; l++) {
        total += 2 * (size_t)w * h;
        w = w > 1 ? w / 2 : 1;
        h = h > 1 ? h / 2 : 1;
    }
    uint8_t *block = furrt__alloc(&rt->allocator, total);
    if (!block) {
        *failed = 1;
        return NULL;
    }
    size_t at = 0;
    for (uint32_t l = 0, w = hair->width, h = hair->height; l < hair->levels; l++) {
        fur_texture_decode(hair->format, w, h, hair->level_data[l], block + at);
        lv[l] = block + at;
        at += 2 * (size_t)w * h;
        w = w > 1 ? w / 2 : 1;
        h = h > 1 ? h / 2 : 1;
    }
    return block;
}

furrt_result furrt__upload_roots(furrt *rt, furrt_asset *a, const fur_view *v)
{
    const fur_texture *hair = &v->hair;
    int w = (int)hair->width, h = (int)hair->height;
    size_t n = (size_t)w * h;
    const uint8_t *lv[FUR_MAX_LEVELS];
    int failed;
    uint8_t *decoded = rg8_levels(rt, hair, lv, &failed);
    if (failed)
        return FURRT_ERR_NOMEM;
    uint16_t *cur = furrt__alloc(&rt->allocator, sizeof(uint16_t) * 2 * n);
    uint32_t *queue = furrt__alloc(&rt->allocator, sizeof(uint32_t) * n);
    /* A level is at most half the one above, and not less than one texel a side: at most
     * half of level 0 (a texture one texel wide halves in height only). */
    uint16_t *next = furrt__alloc(&rt->allocator, sizeof(uint16_t) * 2 * (n / 2 + 1));
    if (!cur || !queue || !next) {
        furrt__free(&rt->allocator, cur);
        furrt__free(&rt->allocator, queue);
        furrt__free(&rt->allocator, next);
        furrt__free(&rt->allocator, decoded);
        return FURRT_ERR_NOMEM;
    }
    flood_level0(lv[0], w, h, cur, queue);
    furrt__free(&rt->allocator, queue);

    glGenTextures(1, &a->textures[FURRT_TEX_ROOT]);
    glBindTexture(GL_TEXTURE_2D, a->textures[FURRT_TEX_ROOT]);
    GLint align = 4;
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &align);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4); /* rows of 4-byte texels */
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG16UI, w, h, 0, GL_RG_INTEGER, GL_UNSIGNED_SHORT, cur);
    int lw = w, lh = h;
    for (uint32_t l = 1; l < hair->levels; l++) {
        int nw = lw > 1 ? lw / 2 : 1, nh = lh > 1 ? lh / 2 : 1;
        mip_level(lv[l - 1], cur, lw, lh, lv[l], next, nw, nh, decoded == NULL);
        glTexImage2D(GL_TEXTURE_2D, (GLint)l, GL_RG16UI, nw, nh, 0, GL_RG_INTEGER,
                     GL_UNSIGNED_SHORT, next);
        uint16_t *t = cur;
        cur = next;
        next = t;
        lw = nw;
        lh = nh;
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, align);
    a->hair_levels = hair->levels;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, (GLint)hair->levels - 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    furrt__free(&rt->allocator, cur);
    furrt__free(&rt->allocator, next);
    furrt__free(&rt->allocator, decoded);
    return FURRT_OK;
}
