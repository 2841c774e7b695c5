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
