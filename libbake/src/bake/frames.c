/* frames.c — normals and tangents as the asset promises them (FORMAT.md "VNRM",
 * "VTAN"): unit length within FUR_UNIT_TOLERANCE, tangent w exactly ±1.
 *
 * A file's own normals and tangents are written as they are when they keep that
 * promise, with a margin (length within 0.9 FUR_UNIT_TOLERANCE of 1; the asset stays
 * byte-identical to what the file gave). Those that do not
 * are repaired: a vector of other length is normalised (in double); a zero or
 * non-finite normal takes the area-weighted sum of its vertex's face normals, and
 * (0, 0, 1) when that is zero too; a zero or non-finite tangent becomes a unit
 * vector perpendicular to the normal, built from the axis the normal leans on
 * least; a w other than ±1 takes its sign (+1 when it has none).
 */
#include "bake_internal.h"

#include "alloc.h"

#include <math.h>
#include <string.h>

/* |v| within 0.9 FUR_UNIT_TOLERANCE of 1: inside the reader's window with a margin for
 * its float arithmetic (this is double). */
static int is_unit(double l2)
{
    const double lo = 1.0 - 0.9 * FUR_UNIT_TOLERANCE, hi = 1.0 + 0.9 * FUR_UNIT_TOLERANCE;
    return l2 >= lo * lo && l2 <= hi * hi;
}

static double len2(const float *v) { return (double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]; }

/* Normalises v in place when it has a finite, nonzero length; 0 when it has none. */
static int normalise(float *v, double l2)
{
    if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
        return 0; /* no direction (fmax below would pass a NaN over) */
    if (!(l2 > 0) || !isfinite(l2)) {
        /* a vector whose squared length overflows (or underflows) may still have a
         * direction: scale it by its largest component first */
        double m = fmax(fabs((double)v[0]), fmax(fabs((double)v[1]), fabs((double)v[2])));
        if (!(m > 0) || !isfinite(m))
            return 0;
        double s[3] = {v[0] / m, v[1] / m, v[2] / m};
        double l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        for (int k = 0; k < 3; k++)
            v[k] = (float)(s[k] / l);
        return 1;
    }
    double l = sqrt(l2);
    for (int k = 0; k < 3; k++)
        v[k] = (float)(v[k] / l);
    return 1;
}

/* Normals that have no direction of their own (zero or not finite; marked NaN by the
 * caller) take the area-weighted sum of their vertex's face normals: one pass over the
 * triangles for all of them, (0, 0, 1) where the sum is zero or memory is short. */
static void face_normals(bake_mesh *m)
{
    const size_t V = m->vertex_count;
    double *s = bake__alloc_large(V, 3 * sizeof *s);
    if (s) {
        memset(s, 0, V * 3 * sizeof *s);
        for (size_t t = 0; t < m->triangle_count; t++) {
            const uint32_t *c = &m->indices[3 * t];
            if (c[0] >= V || c[1] >= V || c[2] >= V)
                continue;
            const float *p0 = &m->positions[3 * (size_t)c[0]], *p1 = &m->positions[3 * (size_t)c[1]],
                        *p2 = &m->positions[3 * (size_t)c[2]];
            double a[3], b[3];
            for (int k = 0; k < 3; k++) {
                a[k] = (double)p1[k] - p0[k];
                b[k] = (double)p2[k] - p0[k];
            }
            const double f[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
            for (int j = 0; j < 3; j++)
                if (isnan(m->normals[3 * (size_t)c[j]]))
                    for (int k = 0; k < 3; k++)
                        s[3 * (size_t)c[j] + k] += f[k];
        }
    }
    for (size_t v = 0; v < V; v++) {
        float *n = &m->normals[3 * v];
        if (!isnan(n[0]))
            continue;
        const double *a = s ? &s[3 * v] : NULL;
        const double l = a ? sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) : 0.0;
        if (l > 0 && isfinite(l)) {
            for (int k = 0; k < 3; k++)
                n[k] = (float)(a[k] / l);
        } else {
            n[0] = n[1] = 0.0f;
            n[2] = 1.0f;
        }
    }
    bake_free(s);
}

uint32_t bake__normals_conform(bake_mesh *m)
{
    uint32_t fixed = 0, lost = 0;
    if (!m->normals)
        return 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float *n = &m->normals[3 * (size_t)v];
        const double l2 = len2(n);
        if (is_unit(l2))
            continue;
        fixed++;
        if (!normalise(n, l2)) {
            n[0] = n[1] = n[2] = NAN; /* face_normals fills it */
            lost++;
        }
    }
    if (lost)
        face_normals(m);
    return fixed;
}

/* A unit vector perpendicular to unit n. */
static void perpendicular(const float *n, float *t)
{
    int axis = 0; /* the axis n leans on least */
    for (int k = 1; k < 3; k++)
        if (fabsf(n[k]) < fabsf(n[axis]))
            axis = k;
    double e[3] = {0, 0, 0};
    e[axis] = 1.0;
    const double d = n[axis];
    double p[3] = {e[0] - d * n[0], e[1] - d * n[1], e[2] - d * n[2]};
    double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); /* >= sqrt(2/3) for unit n */
    for (int k = 0; k < 3; k++)
        t[k] = (float)(p[k] / l);
}

uint32_t bake__tangents_conform(bake_mesh *m)
{
    uint32_t fixed = 0;
    if (!m->tangents)
        return 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float *t = &m->tangents[4 * (size_t)v];
        const double l2 = len2(t);
        const int w_ok = t[3] == 1.0f || t[3] == -1.0f;
        if (is_unit(l2) && w_ok)
            continue;
        fixed++;
        if (!w_ok)
            t[3] = t[3] < 0 ? -1.0f : 1.0f;
        if (!is_unit(l2) && !normalise(t, l2)) {
            static const float up[3] = {0, 0, 1};
            perpendicular(m->normals ? &m->normals[3 * (size_t)v] : up, t);
        }
    }
    return fixed;
}
