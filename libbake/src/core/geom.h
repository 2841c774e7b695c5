/* geom.h — the triangle measures validation and the fur UV layout share, so that both
 * call the same triangles degenerate. Internal to libbake. */
#ifndef BAKE_GEOM_H
#define BAKE_GEOM_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* Degenerate: twice the area at most this fraction of the longest edge squared,
 * i.e. the height over the longest edge is below 1e-6 of that edge (scale-free:
 * the shape decides, not the size). Float data rounds coordinates at about 6e-8
 * relative, so collinear points written as floats land below this; real slivers
 * (1:10^5 aspect) stay above it. */
#define BAKE_DEGENERATE_REL 1e-6

/* Twice the signed area of the 2D triangle a, b, c (> 0: counter-clockwise), in double.
 * With float inputs of moderate range the differences and products are exact and only
 * the final subtraction rounds, so the sign is exact: the overlap tests decide
 * "touching" without an epsilon. */
static inline double bake__orient2(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* Whether twice an area is zero against the squared edge lengths l0, l1, l2 (NaN is). */
static inline int bake__degenerate(double twice, double l0, double l1, double l2)
{
    double m = l0 > l1 ? l0 : l1;
    m = m > l2 ? m : l2;
    return !(fabs(twice) > BAKE_DEGENERATE_REL * m);
}

/* The 3D measure of a triangle, one rule for validation and the fur UV layout: its
 * edges from the first corner (in double), twice its area, and whether it is degenerate
 * (bake__degenerate against its longest edge). A corner that is not finite, or an area
 * that is not, gives twice = 0 and degenerate: no area to carry hair, and sums of areas
 * stay finite. */
typedef struct bake__tri3 {
    double e1[3], e2[3]; /* b - a, d - a */
    double twice;        /* twice the area, 0 when not finite */
    int degenerate;
} bake__tri3;

static inline bake__tri3 bake__tri3_measure(const float *a, const float *b, const float *d)
{
    bake__tri3 m;
    double e3[3];
    for (int k = 0; k < 3; k++) {
        m.e1[k] = (double)b[k] - a[k];
        m.e2[k] = (double)d[k] - a[k];
        e3[k] = m.e2[k] - m.e1[k];
    }
    double x = m.e1[1] * m.e2[2] - m.e1[2] * m.e2[1], y = m.e1[2] * m.e2[0] - m.e1[0] * m.e2[2],
           z = m.e1[0] * m.e2[1] - m.e1[1] * m.e2[0];
    m.twice = sqrt(x * x + y * y + z * z);
    if (!isfinite(m.twice)) {
        m.twice = 0;
        m.degenerate = 1;
        return m;
    }
    m.degenerate = bake__degenerate(m.twice, m.e1[0] * m.e1[0] + m.e1[1] * m.e1[1] + m.e1[2] * m.e1[2],
                                   m.e2[0] * m.e2[0] + m.e2[1] * m.e2[1] + m.e2[2] * m.e2[2],
                                   e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2]);
    return m;
}

/* Whether triangle ix's three corners have finite values in uv (2 floats per vertex): a
 * NaN is "this vertex has no UV" (the glTF importer's fill for a primitive without the set). */
static inline int bake__corner_uvs_finite(const float *uv, const uint32_t *ix)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(uv[2 * (size_t)ix[k]]) || !isfinite(uv[2 * (size_t)ix[k] + 1]))
            return 0;
    return 1;
}

#endif
