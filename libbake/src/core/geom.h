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
static inline double bake_orient2(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* Whether twice an area is zero against the squared edge lengths l0, l1, l2 (NaN is). */
static inline int bake_degenerate(double twice, double l0, double l1, double l2)
{
    double m = l0 > l1 ? l0 : l1;
    m = m > l2 ? m : l2;
    return !(fabs(twice) > BAKE_DEGENERATE_REL * m);
}

/* Whether triangle ix's three corners have finite values in uv (2 floats per vertex): a
 * NaN is "this vertex has no UV" (the glTF importer's fill for a primitive without the set). */
static inline int bake_corner_uvs_finite(const float *uv, const uint32_t *ix)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(uv[2 * (size_t)ix[k]]) || !isfinite(uv[2 * (size_t)ix[k] + 1]))
            return 0;
    return 1;
}

#endif
