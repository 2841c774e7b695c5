/* fur_vertex.c — the reader's checks of the per-vertex chunks of version 2.0
 * (FORMAT.md "Chunks of version 2.0"): finite positions and their min/max (which
 * PARM's bounds must equal), unit normals, unit tangents with w = ±1, finite fur UVs.
 *
 * The block checks run inside the checksum pass (fur_read.c), on blocks that the
 * hash has just brought into cache: branch-free accumulation, no early exit, so
 * the compiler can vectorise them. When one fails, fur_vertex_fault() walks the
 * chunk again to name the first vertex at fault.
 */
#include "fur_vertex.h"

#include <math.h>

/* Squared-length window of a unit vector: |v| within FUR_UNIT_TOLERANCE of 1. */
#define UNIT_LO2 ((1.0f - FUR_UNIT_TOLERANCE) * (1.0f - FUR_UNIT_TOLERANCE))
#define UNIT_HI2 ((1.0f + FUR_UNIT_TOLERANCE) * (1.0f + FUR_UNIT_TOLERANCE))

/* x - x is 0 for a finite x and NaN for NaN or ±Inf: a finiteness test without a branch. */
static inline unsigned not_finite(float x) { return !(x - x == 0.0f); }

static inline unsigned not_unit(float x, float y, float z)
{
    const float l2 = x * x + y * y + z * z; /* Inf or NaN fails both comparisons */
    return !(l2 >= UNIT_LO2 && l2 <= UNIT_HI2);
}

int fur_vpos_block(const float *p, uint64_t count, float lo[3], float hi[3])
{
    unsigned bad = 0;
    float l0 = lo[0], l1 = lo[1], l2 = lo[2], h0 = hi[0], h1 = hi[1], h2 = hi[2];
    for (uint64_t i = 0; i < count; i++) {
        const float x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        bad |= not_finite(x) | not_finite(y) | not_finite(z);
        l0 = x < l0 ? x : l0;
        l1 = y < l1 ? y : l1;
        l2 = z < l2 ? z : l2;
        h0 = x > h0 ? x : h0;
        h1 = y > h1 ? y : h1;
        h2 = z > h2 ? z : h2;
    }
    lo[0] = l0, lo[1] = l1, lo[2] = l2, hi[0] = h0, hi[1] = h1, hi[2] = h2;
    return !bad;
}

int fur_vnrm_block(const float *n, uint64_t count)
{
    unsigned bad = 0;
    for (uint64_t i = 0; i < count; i++)
        bad |= not_unit(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
    return !bad;
}

int fur_vtan_block(const float *t, uint64_t count)
{
    unsigned bad = 0;
    for (uint64_t i = 0; i < count; i++) {
        const float w = t[4 * i + 3];
        bad |= not_unit(t[4 * i], t[4 * i + 1], t[4 * i + 2]) | ((w != 1.0f) & (w != -1.0f));
    }
    return !bad;
}

int fur_finite_block(const float *f, uint64_t count)
{
    unsigned bad = 0;
    for (uint64_t i = 0; i < count; i++)
        bad |= not_finite(f[i]);
    return !bad;
}

const char *fur_vertex_fault(uint32_t type, const float *d, uint64_t V, uint64_t *vertex)
{
    for (uint64_t i = 0; i < V; i++) {
        *vertex = i;
        const char *why = NULL;
        if (type == FUR_CHUNK_VPOS) {
            if (!fur_finite_block(d + 3 * i, 3))
                why = "position is not finite";
        } else if (type == FUR_CHUNK_VNRM) {
            if (!fur_vnrm_block(d + 3 * i, 1))
                why = "normal is not unit length (within 1e-3) or not finite";
        } else if (type == FUR_CHUNK_VTAN) {
            const float w = d[4 * i + 3];
            if (w != 1.0f && w != -1.0f)
                why = "tangent w is not +1 or -1";
            else if (!fur_vnrm_block(d + 4 * i, 1))
                why = "tangent xyz is not unit length (within 1e-3) or not finite";
        } else if (type == FUR_CHUNK_VUVF) {
            if (!fur_finite_block(d + 2 * i, 2))
                why = "fur UV is not finite";
        }
        if (why)
            return why;
    }
    return NULL;
}

const char *fur_fins_derive(const fur_edge *edges, uint64_t E, const uint32_t *tidx, const uint32_t *weld,
                            fur_fin *out, uint64_t *edge_at_fault)
{
    for (uint64_t i = 0; i < E; i++) {
        const fur_edge *e = &edges[i];
        const uint32_t *t = &tidx[3 * (uint64_t)e->f0];
        out[i] = (fur_fin){(uint32_t)i, 0, 0, e->f1 == FUR_NO_FACE ? FUR_FIN_BOUNDARY : 0};
        int found = 0;
        for (int c = 0; c < 3 && !found; c++) {
            const uint32_t a = t[c], b = t[(c + 1) % 3];
            if (weld[a] == e->v0 && weld[b] == e->v1) {
                out[i].va = a;
                out[i].vb = b;
                found = 1;
            } else if (weld[a] == e->v1 && weld[b] == e->v0) {
                out[i].va = b;
                out[i].vb = a;
                found = 1;
            }
        }
        if (!found) {
            *edge_at_fault = i;
            return "no side of its face f0 welds to the edge's v0 and v1";
        }
    }
    return NULL;
}

/* Octahedral unit vector from two snorm16 (GL's rule: max(c / 32767, -1)). */
static void oct_decode(int16_t a, int16_t b, float out[3])
{
    float x = (float)a / 32767.0f, y = (float)b / 32767.0f;
    x = x < -1.0f ? -1.0f : x;
    y = y < -1.0f ? -1.0f : y;
    float z = 1.0f - fabsf(x) - fabsf(y);
    if (z < 0.0f) {
        float fx = (1.0f - fabsf(y)) * (x < 0.0f ? -1.0f : 1.0f);
        float fy = (1.0f - fabsf(x)) * (y < 0.0f ? -1.0f : 1.0f);
        x = fx;
        y = fy;
    }
    float len = sqrtf(x * x + y * y + z * z); /* >= 1/sqrt(3): |x| + |y| + |z| = 1 */
    out[0] = x / len;
    out[1] = y / len;
    out[2] = z / len;
}

void fur_vnrm_unpack(const int16_t *in, uint64_t V, float *out)
{
    for (uint64_t i = 0; i < V; i++)
        oct_decode(in[2 * i], in[2 * i + 1], out + 3 * i);
}

const char *fur_vtan_unpack(const int16_t *in, uint64_t V, float *out, uint64_t *vertex)
{
    for (uint64_t i = 0; i < V; i++) {
        const int16_t *t = in + 4 * i;
        if ((t[2] != 1 && t[2] != -1) || t[3] != 0) {
            *vertex = i;
            return t[3] != 0 ? "reserved i16 not zero" : "w is not exactly +1 or -1";
        }
        oct_decode(t[0], t[1], out + 4 * i);
        out[4 * i + 3] = (float)t[2];
    }
    return NULL;
}
