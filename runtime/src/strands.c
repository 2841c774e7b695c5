/* strands.c — the asset's hairs as explicit strands (furrt.h furrt_draw_desc.strands): the
 * reference that shells and fins approximate. At load, the roots are found in HAIR's level 0
 * (each hair is a disc of texels around its root: the root is the texel where G is a local
 * minimum, R > 0) and placed on the mesh (the triangle holding the root's fur UV, with its
 * barycentrics and the layout's dP/du, dP/dv there); the draw makes each hair a camera-facing
 * ribbon along the centreline of FORMAT.md "The groomed hair" (shaders.c strand_vs). */
#include "furrt_internal.h"

#include <math.h>
#include <string.h>

/* One root: what strand_vs reads per instance (FURRT_STRAND_* attributes). */
typedef struct strand_root {
    uint32_t tri;
    float b1, b2;     /* barycentrics of the triangle's 2nd and 3rd vertex */
    float uv[2];      /* the root's fur UV */
    float len;        /* R / 255: the hair's length per hair length L */
    float pu[3], pv[3]; /* dP/du, dP/dv of the layout over the triangle (object units per UV) */
} strand_root;
_Static_assert(sizeof(strand_root) == 48, "a root is 48 bytes");

#define GRID 64 /* UV buckets per side for the root-in-triangle lookup */

/* Is texel (x, y) its hair's root: R > 0, G within half a radius, and no neighbour of the
 * same hair (the same R) nearer the axis (ties: the first in scan order wins). */
int furrt__hair_is_root(const uint8_t *t, int w, int h, int x, int y)
{
    const uint8_t *c = t + 2 * ((size_t)y * w + x);
    if (c[0] == 0 || c[1] > 127)
        return 0;
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
            int nx = x + dx, ny = y + dy;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h)
                continue;
            const uint8_t *n = t + 2 * ((size_t)ny * w + nx);
            if (n[0] != c[0])
                continue;
            if (n[1] < c[1] || (n[1] == c[1] && (dy < 0 || (dy == 0 && dx < 0))))
                return 0;
        }
    return 1;
}

/* The triangle holding uv (barycentrics within -tol) among those in its bucket: the one whose
 * smallest barycentric is largest. Returns 0 when none. */
static int locate(const fur_view *v, const uint32_t *start, const uint32_t *list, const float uv[2],
                  strand_root *r)
{
    int gx = (int)(uv[0] * GRID), gy = (int)(uv[1] * GRID);
    gx = gx < 0 ? 0 : gx >= GRID ? GRID - 1 : gx;
    gy = gy < 0 ? 0 : gy >= GRID ? GRID - 1 : gy;
    uint32_t cell = (uint32_t)(gy * GRID + gx);
    double best = -0.05;
    int found = 0;
    for (uint32_t k = start[cell]; k < start[cell + 1]; k++) {
        uint32_t t = list[k];
        const uint32_t *ix = v->triangles + 3 * (size_t)t;
        const float *a = v->fur_uv + 2 * (size_t)ix[0], *b = v->fur_uv + 2 * (size_t)ix[1],
                    *c = v->fur_uv + 2 * (size_t)ix[2];
        double d1x = b[0] - a[0], d1y = b[1] - a[1], d2x = c[0] - a[0], d2y = c[1] - a[1];
        double det = d1x * d2y - d1y * d2x;
        if (!(fabs(det) > 1e-20))
            continue;
        double px = uv[0] - a[0], py = uv[1] - a[1];
        double b1 = (px * d2y - py * d2x) / det, b2 = (d1x * py - d1y * px) / det;
        double m = fmin(fmin(b1, b2), 1.0 - b1 - b2);
        if (m <= best)
            continue;
        best = m;
        found = 1;
        r->tri = t;
        r->b1 = (float)b1;
        r->b2 = (float)b2;
        const float *p0 = v->positions + 3 * (size_t)ix[0], *p1 = v->positions + 3 * (size_t)ix[1],
                    *p2 = v->positions + 3 * (size_t)ix[2];
        for (int i = 0; i < 3; i++) {
            double e1 = (double)p1[i] - p0[i], e2 = (double)p2[i] - p0[i];
            r->pu[i] = (float)((e1 * d2y - e2 * d1y) / det);
            r->pv[i] = (float)((e2 * d1x - e1 * d2x) / det);
        }
    }
    return found;
}

/* Buckets of triangles by their UV bounding boxes: start[GRID^2 + 1], list (counted first). */
static uint32_t *bucket(furrt *rt, const fur_view *v, uint32_t **list_out)
{
    uint32_t nt = v->params->triangle_count;
    uint32_t *start = furrt__alloc(&rt->allocator, sizeof(uint32_t) * (GRID * GRID + 1));
    if (!start)
        return NULL;
    memset(start, 0, sizeof(uint32_t) * (GRID * GRID + 1));
    uint32_t *list = NULL;
    for (int pass = 0; pass < 2; pass++) {
        for (uint32_t t = 0; t < nt; t++) {
            const uint32_t *ix = v->triangles + 3 * (size_t)t;
            float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
            for (int c = 0; c < 3; c++)
                for (int k = 0; k < 2; k++) {
                    float u = v->fur_uv[2 * (size_t)ix[c] + k];
                    lo[k] = u < lo[k] ? u : lo[k];
                    hi[k] = u > hi[k] ? u : hi[k];
                }
            int x0 = (int)floorf(lo[0] * GRID), x1 = (int)floorf(hi[0] * GRID);
            int y0 = (int)floorf(lo[1] * GRID), y1 = (int)floorf(hi[1] * GRID);
            x0 = x0 < 0 ? 0 : x0;
            y0 = y0 < 0 ? 0 : y0;
            x1 = x1 >= GRID ? GRID - 1 : x1;
            y1 = y1 >= GRID ? GRID - 1 : y1;
            for (int y = y0; y <= y1; y++)
                for (int x = x0; x <= x1; x++) {
                    uint32_t cell = (uint32_t)(y * GRID + x);
                    if (pass == 0)
                        start[cell + 1]++;
                    else
                        list[start[cell]++] = t;
                }
        }
        if (pass == 0) {
            for (int i = 0; i < GRID * GRID; i++)
                start[i + 1] += start[i];
            list = furrt__alloc(&rt->allocator, sizeof(uint32_t) * (start[GRID * GRID] + 1));
            if (!list) {
                furrt__free(&rt->allocator, start);
                return NULL;
            }
        }
    }
    /* The second pass advanced each start to the next cell's: shift back. */
    for (int i = GRID * GRID; i > 0; i--)
        start[i] = start[i - 1];
    start[0] = 0;
    *list_out = list;
    return start;
}

furrt_result furrt__build_strands(furrt *rt, furrt_asset *a, const fur_view *v)
{
    const fur_texture *hair = &v->hair;
    int w = (int)hair->width, h = (int)hair->height;
    const uint8_t *t = hair->level_data[0];
    /* RGTC2: the roots are found in the decoded level (compression may move or split a few) */
    uint8_t *decoded = NULL;
    if (hair->format == FUR_TEXTURE_RGTC2) {
        decoded = furrt__alloc(&rt->allocator, 2ull * (size_t)w * (size_t)h);
        if (!decoded)
            return FURRT_ERR_NOMEM;
        fur_texture_decode(hair->format, hair->width, hair->height, t, decoded);
        t = decoded;
    }
    size_t count = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            count += (size_t)furrt__hair_is_root(t, w, h, x, y);
    strand_root *roots = furrt__alloc(&rt->allocator, sizeof(strand_root) * (count ? count : 1));
    uint32_t *list = NULL;
    uint32_t *start = roots ? bucket(rt, v, &list) : NULL;
    if (!roots || !start) {
        furrt__free(&rt->allocator, roots);
        furrt__free(&rt->allocator, decoded);
        return FURRT_ERR_NOMEM;
    }
    size_t n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!furrt__hair_is_root(t, w, h, x, y))
                continue;
            strand_root *r = &roots[n];
            r->uv[0] = ((float)x + 0.5f) / (float)w;
            r->uv[1] = ((float)y + 0.5f) / (float)h;
            r->len = t[2 * ((size_t)y * w + x)] / 255.0f;
            n += (size_t)locate(v, start, list, r->uv, r);
        }
    furrt__free(&rt->allocator, start);
    furrt__free(&rt->allocator, list);
    furrt__free(&rt->allocator, decoded);

    glGenBuffers(1, &a->strand_buf);
    glGenVertexArrays(1, &a->strand_vao);
    glBindVertexArray(a->strand_vao);
    glBindBuffer(GL_ARRAY_BUFFER, a->strand_buf);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(strand_root) * (n ? n : 1)), roots,
                 GL_STATIC_DRAW);
    furrt__free(&rt->allocator, roots);
    const GLsizei st = sizeof(strand_root);
    glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, st, (void *)offsetof(strand_root, tri));
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, st, (void *)offsetof(strand_root, b1));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, st, (void *)offsetof(strand_root, uv));
    glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, st, (void *)offsetof(strand_root, pu));
    glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, st, (void *)offsetof(strand_root, pv));
    for (GLuint i = 0; i < 5; i++) {
        glEnableVertexAttribArray(i);
        glVertexAttribDivisor(i, 1);
    }
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    a->strand_count = (uint32_t)n;
    return FURRT_OK;
}
