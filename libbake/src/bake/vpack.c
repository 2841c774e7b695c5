/* vpack.c — the compact vertex chunks of format 2.3 (FORMAT.md "Compact vertex chunks"): normals
 * and tangent directions as octahedral snorm16 pairs, 4 bytes instead of 12; the tangent's sign as
 * an i16. Each pair is the rounding of the four around the exact point that decodes nearest. */
#include "bake_internal.h"

#include "alloc.h"

#include <math.h>
#include <string.h>

/* The reader's decode (formats/src/fur_vertex.c), to pick the best rounding. */
static void oct_decode(int a, int b, double out[3])
{
    double x = fmax(a / 32767.0, -1.0), y = fmax(b / 32767.0, -1.0), z = 1.0 - fabs(x) - fabs(y);
    if (z < 0) {
        double fx = (1.0 - fabs(y)) * (x < 0 ? -1.0 : 1.0), fy = (1.0 - fabs(x)) * (y < 0 ? -1.0 : 1.0);
        x = fx;
        y = fy;
    }
    double len = sqrt(x * x + y * y + z * z);
    out[0] = x / len;
    out[1] = y / len;
    out[2] = z / len;
}

static void oct_encode(const float n[3], int16_t out[2])
{
    double x = n[0], y = n[1], z = n[2], s = fabs(x) + fabs(y) + fabs(z);
    if (!(s > 0) || !isfinite(s)) {
        out[0] = out[1] = 0; /* (0, 0, 1); the bake's vectors are unit already */
        return;
    }
    x /= s;
    y /= s;
    if (z / s < 0) {
        double fx = (1.0 - fabs(y)) * (x < 0 ? -1.0 : 1.0), fy = (1.0 - fabs(x)) * (y < 0 ? -1.0 : 1.0);
        x = fx;
        y = fy;
    }
    const double l = sqrt(n[0] * (double)n[0] + n[1] * (double)n[1] + n[2] * (double)n[2]);
    int bx = (int)floor(x * 32767.0), by = (int)floor(y * 32767.0);
    double best = -2;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            int cx = bx + i, cy = by + j;
            cx = cx > 32767 ? 32767 : cx < -32767 ? -32767 : cx;
            cy = cy > 32767 ? 32767 : cy < -32767 ? -32767 : cy;
            double d[3];
            oct_decode(cx, cy, d);
            double c = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / l;
            if (c > best) {
                best = c;
                out[0] = (int16_t)cx;
                out[1] = (int16_t)cy;
            }
        }
}

typedef struct pack_ctx {
    const bake_mesh *m;
    int16_t *normals, *tangents;
} pack_ctx;

/* One half of the vertices (core.h's parts): each vertex's records depend on it alone. */
static void pack_part(void *pc, uint32_t part)
{
    const pack_ctx *x = pc;
    const size_t V = x->m->vertex_count;
    for (size_t i = bake__part_begin(V, part), e = bake__part_end(V, part); i < e; i++) {
        oct_encode(&x->m->normals[3 * i], &x->normals[2 * i]);
        int16_t *t = &x->tangents[4 * i];
        oct_encode(&x->m->tangents[4 * i], t);
        t[2] = x->m->tangents[4 * i + 3] < 0 ? -1 : 1;
        t[3] = 0;
    }
}

bake_result bake__vertices_pack(const bake_mesh *m, int16_t **normals, int16_t **tangents, bake_error *err)
{
    const size_t V = m->vertex_count;
    *normals = bake__alloc_large(V ? V : 1, 4);
    *tangents = bake__alloc_large(V ? V : 1, 8);
    if (!*normals || !*tangents) {
        bake_free(*normals);
        bake_free(*tangents);
        *normals = *tangents = NULL;
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: compact vertices: out of memory", m->source);
    }
    pack_ctx x = {m, *normals, *tangents};
    bake__run2(pack_part, &x, V >= BAKE_THREAD_MIN ? 2 : 1);
    return BAKE_OK;
}
