/* uv_stats.c — per-triangle areas and what follows from them alone:
 * uv.degenerate, mesh.degenerate, uv.flipped, uv.stretch, uv.texel_density. */
#include "validate_internal.h"

#include <string.h>

static void uv_centroid(const bv_ctx *c, uint32_t t, bake_example *e)
{
    if (!c->uv || c->skip_uv[t])
        return;
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    e->u = ((double)c->uv[2 * (size_t)i[0]] + c->uv[2 * (size_t)i[1]] + c->uv[2 * (size_t)i[2]]) / 3;
    e->v = ((double)c->uv[2 * (size_t)i[0] + 1] + c->uv[2 * (size_t)i[1] + 1] +
            c->uv[2 * (size_t)i[2] + 1]) / 3;
}

bake_result bv_areas(bv_ctx *c)
{
    bake_report *r = c->r;
    const uint32_t *idx = c->mesh->indices;
    const float *P = c->pos, *U = c->uv;
    uint64_t deg3 = 0, deguv = 0;
    double world = 0, uvsum = 0, pos = 0, neg = 0;
    for (uint32_t t = 0; t < c->T; t++) {
        c->uv_area[t] = c->world_area[t] = 0;
        if (c->skip_topo[t])
            continue;
        const uint32_t *i = &idx[3 * (size_t)t];
        const bake__tri3 m = bake__tri3_measure(&P[3 * (size_t)i[0]], &P[3 * (size_t)i[1]], &P[3 * (size_t)i[2]]);
        const double twice = m.twice;
        c->world_area[t] = 0.5 * twice;
        world += 0.5 * twice;
        if (m.degenerate) {
            deg3++;
            r->triangle_flags[t] |= BAKE_TRI_DEGENERATE_3D;
            bake_example e = bv_example();
            e.triangle = t;
            e.value = 0.5 * twice;
            uv_centroid(c, t, &e);
            bv_add_example(&c->note[BAKE_CHECK_MESH_DEGENERATE].ex, &e);
        }
        if (c->skip_uv[t])
            continue;
        const float *p = &U[2 * (size_t)i[0]], *q = &U[2 * (size_t)i[1]], *s = &U[2 * (size_t)i[2]];
        double o = bake__orient2(p[0], p[1], q[0], q[1], s[0], s[1]);
        double f1u = (double)q[0] - p[0], f1v = (double)q[1] - p[1];
        double f2u = (double)s[0] - p[0], f2v = (double)s[1] - p[1];
        double f3u = f2u - f1u, f3v = f2v - f1v;
        c->uv_area[t] = 0.5 * o;
        uvsum += 0.5 * fabs(o);
        if (bake__degenerate(o, f1u * f1u + f1v * f1v, f2u * f2u + f2v * f2v, f3u * f3u + f3v * f3v)) {
            deguv++;
            r->triangle_flags[t] |= BAKE_TRI_DEGENERATE_UV;
            bake_example e = bv_example();
            e.triangle = t;
            e.value = 0.5 * fabs(o);
            uv_centroid(c, t, &e);
            bv_add_example(&c->note[BAKE_CHECK_UV_DEGENERATE].ex, &e);
        } else if (o > 0) {
            pos += 0.5 * o;
        } else {
            neg -= 0.5 * o;
        }
    }
    /* A hair needs a triangle with surface (to stand on) and UV area (to be drawn in). */
    if (c->uv && c->T > 0) {
        uint64_t carriers = 0;
        for (uint32_t t = 0; t < c->T && !carriers; t++)
            carriers += !c->skip_topo[t] && !c->skip_uv[t] &&
                        !(r->triangle_flags[t] & (BAKE_TRI_DEGENERATE_3D | BAKE_TRI_DEGENERATE_UV));
        if (!carriers)
            bv_note_set(c, BAKE_CHECK_NO_HAIR_AREA, c->T, BAKE_SEVERITY_ERROR,
                        "none of the %u triangles has area both in 3D and in UV set %u: nothing can carry "
                        "a hair", c->T, c->d.uv_set);
    }
    r->world_area = world;
    r->uv_area = uvsum;
    r->degenerate_3d = deg3;
    r->degenerate_uv = deguv;
    c->uv_area_pos = pos;
    c->uv_area_neg = neg;
    if (deg3)
        bv_note_set(c, BAKE_CHECK_MESH_DEGENERATE, deg3, BAKE_SEVERITY_WARNING,
                    "%llu triangles have zero area in 3D (height below %g of their longest edge)",
                    (unsigned long long)deg3, BAKE_DEGENERATE_REL);
    if (deguv)
        bv_note_set(c, BAKE_CHECK_UV_DEGENERATE, deguv, BAKE_SEVERITY_WARNING,
                    "%llu triangles have zero area in UV set %u (height below %g of their "
                    "longest edge)",
                    (unsigned long long)deguv, c->d.uv_set, BAKE_DEGENERATE_REL);
    return BAKE_OK;
}

bake_result bv_flipped(bv_ctx *c)
{
    bake_report *r = c->r;
    /* glTF's v-down convention (and mirrored exports) make the sign of a whole
     * layout arbitrary; what is wrong is a triangle wound against the rest. */
    const int dominant = c->uv_area_pos >= c->uv_area_neg ? 1 : -1;
    uint64_t n = 0;
    double area = 0;
    for (uint32_t t = 0; t < c->T; t++) {
        if (c->skip_uv[t] || (r->triangle_flags[t] & BAKE_TRI_DEGENERATE_UV))
            continue;
        double a = c->uv_area[t];
        if ((dominant > 0 && a < 0) || (dominant < 0 && a > 0)) {
            n++;
            area += fabs(a);
            r->triangle_flags[t] |= BAKE_TRI_FLIPPED;
            bake_example e = bv_example();
            e.triangle = t;
            e.value = a;
            uv_centroid(c, t, &e);
            bv_add_example(&c->note[BAKE_CHECK_UV_FLIPPED].ex, &e);
        }
    }
    r->flipped = n;
    if (n)
        bv_note_set(c, BAKE_CHECK_UV_FLIPPED, n, BAKE_SEVERITY_WARNING,
                    "%llu triangles (%.4g%% of the UV area) are mirrored: wound %s, against the "
                    "layout's dominant winding",
                    (unsigned long long)n, r->uv_area > 0 ? 100 * area / r->uv_area : 0.0,
                    dominant > 0 ? "clockwise (signed area < 0)" : "counter-clockwise (signed area > 0)");
    return BAKE_OK;
}

/* --- selection --------------------------------------------------------- */

/* Puts the k-th smallest of v[0..n) at v[k], smaller ones before it, larger
 * after (Hoare partition quickselect, median-of-three pivot; equal keys stop
 * both scans, so runs of duplicates split evenly). */
static void select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (hi > lo) {
        size_t mid = lo + (hi - lo) / 2;
        /* median of three into v[mid] */
        if (v[mid] < v[lo]) { double x = v[mid]; v[mid] = v[lo]; v[lo] = x; }
        if (v[hi] < v[lo]) { double x = v[hi]; v[hi] = v[lo]; v[lo] = x; }
        if (v[hi] < v[mid]) { double x = v[hi]; v[hi] = v[mid]; v[mid] = x; }
        double pivot = v[mid];
        size_t i = lo, j = hi;
        for (;;) {
            while (v[i] < pivot)
                i++;
            while (pivot < v[j])
                j--;
            if (i >= j)
                break;
            double x = v[i];
            v[i] = v[j];
            v[j] = x;
            i++;
            j--;
        }
        /* now v[lo..j] <= pivot <= v[j+1..hi] */
        if (k <= j)
            hi = j;
        else
            lo = j + 1;
    }
}

static double min_of(const double *v, size_t n)
{
    double m = v[0];
    for (size_t i = 1; i < n; i++)
        m = v[i] < m ? v[i] : m;
    return m;
}

/* Percentile p of v[0..n) (linear between ranks floor(p (n-1)) and the next).
 * v must already be partitioned so that v[lo..hi) holds exactly the ranks
 * lo..hi-1 (in any order) and that rank lies in [lo, hi): only that part is
 * searched. The next rank is then the minimum of everything after it. */
static double percentile(double *v, size_t n, size_t lo, size_t hi, double p)
{
    double pos = p * (double)(n - 1);
    size_t k = (size_t)floor(pos);
    double frac = pos - (double)k;
    select_kth(v + lo, hi - lo, k - lo);
    double x = v[k];
    if (frac > 0 && k + 1 < n)
        x += frac * (min_of(v + k + 1, n - k - 1) - x);
    return x;
}

bake_summary bv_summarize(double *v, size_t n)
{
    bake_summary s;
    if (n == 0) {
        s.min = s.max = s.p05 = s.p50 = s.p95 = s.mean = s.cv = NAN;
        return s;
    }
    double sum = 0, mn = v[0], mx = v[0];
    for (size_t i = 0; i < n; i++) {
        sum += v[i];
        mn = v[i] < mn ? v[i] : mn;
        mx = v[i] > mx ? v[i] : mx;
    }
    double mean = sum / (double)n, var = 0;
    for (size_t i = 0; i < n; i++)
        var += (v[i] - mean) * (v[i] - mean);
    var /= (double)n;
    s.min = mn;
    s.max = mx;
    s.mean = mean;
    s.cv = mean != 0 ? sqrt(var) / fabs(mean) : 0;
    /* The median over everything splits the array; p95 then searches the
     * upper part only and p05 the lower part (three selections, O(n)). */
    const size_t k50 = (size_t)floor(0.5 * (double)(n - 1));
    const size_t k95 = (size_t)floor(0.95 * (double)(n - 1));
    s.p50 = percentile(v, n, 0, n, 0.5);
    int split = k95 > k50;
    s.p95 = percentile(v, n, split ? k50 + 1 : 0, n, 0.95);
    s.p05 = percentile(v, n, 0, split ? k50 + 1 : n, 0.05);
    return s;
}

/* --- stretch ----------------------------------------------------------- */

bake_result bv_stretch(bv_ctx *c)
{
    bake_report *r = c->r;
    double *v = bake__malloc(bake__mul_size(c->T ? c->T : 1, sizeof *v));
    if (!v)
        return BAKE_ERR_NOMEM;
    size_t n = 0;
    uint32_t tmin = 0, tmax = 0;
    double smin = INFINITY, smax = -INFINITY;
    const uint8_t skipflags = BAKE_TRI_DEGENERATE_UV | BAKE_TRI_DEGENERATE_3D;
    for (uint32_t t = 0; t < c->T; t++) {
        double ua = fabs(c->uv_area[t]), wa = c->world_area[t];
        if (c->skip_uv[t] || (r->triangle_flags[t] & skipflags) || !(ua > 0) || !(wa > 0)) {
            r->triangle_stretch[t] = 0;
            continue;
        }
        double s = wa / ua;
        r->triangle_stretch[t] = (float)s;
        v[n++] = s;
        if (s < smin) {
            smin = s;
            tmin = t;
        }
        if (s > smax) {
            smax = s;
            tmax = t;
        }
    }
    r->stretch = bv_summarize(v, n);
    /* texel density from the same triangles (texture_size * sqrt(uv / world)),
     * in the same buffer */
    const double ts = c->d.texture_size;
    size_t k = 0;
    for (uint32_t t = 0; t < c->T; t++)
        if (r->triangle_stretch[t] != 0)
            v[k++] = ts * sqrt(fabs(c->uv_area[t]) / c->world_area[t]);
    r->texel_density = bv_summarize(v, k);
    bake_free(v);
    if (n) {
        bake_example e = bv_example();
        e.triangle = tmin;
        e.value = smin;
        uv_centroid(c, tmin, &e);
        bv_add_example(&c->note[BAKE_CHECK_UV_STRETCH].ex, &e);
        e = bv_example();
        e.triangle = tmax;
        e.value = smax;
        uv_centroid(c, tmax, &e);
        bv_add_example(&c->note[BAKE_CHECK_UV_STRETCH].ex, &e);
        const bake_summary *s = &r->stretch;
        bv_note_set(c, BAKE_CHECK_UV_STRETCH, n, BAKE_SEVERITY_INFO,
                    "world area / UV area over %zu triangles: min %.4g, p05 %.4g, median %.4g, "
                    "p95 %.4g, max %.4g (coefficient of variation %.3g)",
                    n, s->min, s->p05, s->p50, s->p95, s->max, s->cv);
        const bake_summary *d = &r->texel_density;
        bake_example de = bv_example();
        de.triangle = tmax; /* the most stretched triangle has the lowest density */
        de.value = ts / sqrt(smax);
        uv_centroid(c, tmax, &de);
        bv_add_example(&c->note[BAKE_CHECK_UV_TEXEL_DENSITY].ex, &de);
        de = bv_example();
        de.triangle = tmin;
        de.value = ts / sqrt(smin);
        uv_centroid(c, tmin, &de);
        bv_add_example(&c->note[BAKE_CHECK_UV_TEXEL_DENSITY].ex, &de);
        bv_note_set(c, BAKE_CHECK_UV_TEXEL_DENSITY, n, BAKE_SEVERITY_INFO,
                    "texels per world unit at %u: median %.4g (p05 %.4g, p95 %.4g, min %.4g, "
                    "max %.4g)",
                    c->d.texture_size, d->p50, d->p05, d->p95, d->min, d->max);
    }
    return BAKE_OK;
}
