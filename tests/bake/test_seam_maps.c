/* test_seam_maps.c — the groom and the base colour continue over the chart borders of a fur UV
 * layout the bake made: the shared Duck (../shared/data), combed along its body, baked with
 * --fur-uv repack at 512.
 *
 * The borders are found from the asset itself: every EDGE whose two faces give one of its welded
 * vertices different fur UVs (VUVF) is a cut. At points along each cut, from each side: face a's
 * gutter, GAP texels past the edge (where the runtime's filter and a leaning hair's back-trace
 * read from a), against the other face b as far inside it: the same surface point, unfolded about
 * the edge. The groom is compared as a world vector, a's through a's interpolated VTAN/VNRM at the
 * edge and b's through b's at its point (as the runtime turns a texel read from a face), the base
 * colour as stored; both bilinear between texel centres. They should agree up to how much the
 * field changes over a texel there, measured on each side inside the face (texels the raster
 * drew, no border read): a sample disagrees where the sides differ by more than the quantisation
 * plus three times the larger change. Left out: faces less than 4 texels deep at the point, and
 * points with another chart within GAP + 1.5 texels (a gutter two charts share). Growing a chart
 * into its gutter from its own texels alone disagrees at about 2.5% of the points; continued,
 * under 1%. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bake/bake.h"
#include "fur/fur.h"
#include "testdata.h"
#include "testutil.h"

/* How far past the edge a's gutter is read (texels of the groom's size). */
#define GAP 2.0

static char work[1024];
static const char *data;

/* Bilinear between texel centres (clamped at the texture's edge) of an 8-bit texture with c
 * channels, at texel-space point (x, y) (texel i covers [i, i + 1)). */
static void bilinear(const uint8_t *t, uint32_t W, int c, double x, double y, double *out)
{
    x -= 0.5;
    y -= 0.5;
    x = x < 0 ? 0 : x > W - 1 ? W - 1 : x;
    y = y < 0 ? 0 : y > W - 1 ? W - 1 : y;
    const uint32_t x0 = (uint32_t)x, y0 = (uint32_t)y, x1 = x0 + 1 < W ? x0 + 1 : x0, y1 = y0 + 1 < W ? y0 + 1 : y0;
    const double fx = x - x0, fy = y - y0;
    for (int k = 0; k < c; k++) {
        const double a = t[c * ((size_t)y0 * W + x0) + k], b = t[c * ((size_t)y0 * W + x1) + k];
        const double p = t[c * ((size_t)y1 * W + x0) + k], q = t[c * ((size_t)y1 * W + x1) + k];
        out[k] = (a + (b - a) * fx) * (1 - fy) + (p + (q - p) * fx) * fy;
    }
}

typedef struct side {
    const fur_view *v;
    uint32_t f, c[3]; /* the face; its corners: the edge's two, then the third */
} side;

/* The corner of face f on welded vertex w, or UINT32_MAX. */
static uint32_t corner_on(const fur_view *v, uint32_t f, uint32_t w)
{
    for (int i = 0; i < 3; i++) {
        uint32_t x = v->triangles[3 * (size_t)f + i];
        if (v->weld[x] == w)
            return x;
    }
    return UINT32_MAX;
}

/* The point at parameter s along the edge, d texels of the groom's size into the face (along the
 * edge's perpendicular towards the third corner): its weights and its texel-space positions at
 * sizes W (groom) and Wb (base colour). 0 where the face is not deep enough there. */
static int point_in(const side *sd, double s, double d, double w[3], double p[2])
{
    const float *uv = sd->v->fur_uv;
    const double W = sd->v->groom.width;
    double P[3][2];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 2; k++)
            P[i][k] = uv[2 * (size_t)sd->c[i] + k] * W;
    const double e[2] = {P[1][0] - P[0][0], P[1][1] - P[0][1]}, len = hypot(e[0], e[1]);
    double n[2] = {-e[1] / len, e[0] / len};
    const double depth = n[0] * (P[2][0] - P[0][0]) + n[1] * (P[2][1] - P[0][1]);
    if (depth < 0)
        n[0] = -n[0], n[1] = -n[1];
    /* the face's depth at s: the third corner's distance from the edge scaled down towards the
     * edge's ends (the triangle narrows to 0 there) */
    const double h = fabs(depth), q = (P[2][0] - P[0][0]) * e[0] / (len * len) + (P[2][1] - P[0][1]) * e[1] / (len * len);
    const double room = s <= q ? (q > 0 ? h * s / q : 0) : (q < 1 ? h * (1 - s) / (1 - q) : 0);
    if (!(room >= 4.0) || !(len >= 4.0))
        return 0;
    p[0] = P[0][0] + s * e[0] + d * n[0];
    p[1] = P[0][1] + s * e[1] + d * n[1];
    const double area = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (P[1][1] - P[0][1]);
    w[1] = ((p[0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (p[1] - P[0][1])) / area;
    w[2] = ((P[1][0] - P[0][0]) * (p[1] - P[0][1]) - (p[0] - P[0][0]) * (P[1][1] - P[0][1])) / area;
    w[0] = 1 - w[1] - w[2];
    return d < 0 || (w[0] >= 0 && w[1] >= 0 && w[2] >= 0);
}

/* The groom's world lean and the base colour at d texels into the face at s. */
static int sample_side(const side *sd, double s, double d, double L[3], double rgb[3])
{
    const fur_view *v = sd->v;
    double w[3], p[2], w0[3], p0[2];
    if (!point_in(sd, s, d, w, p))
        return 0;
    if (d < 0) { /* the gutter, read from the face: the face's frame at the edge */
        point_in(sd, s, 0, w0, p0);
        memcpy(w, w0, sizeof w0);
    }
    double g[2];
    bilinear(v->groom.level_data[0], v->groom.width, 2, p[0], p[1], g);
    g[0] = (g[0] - 128.0) / 127.0;
    g[1] = (g[1] - 128.0) / 127.0;
    double N[3] = {0, 0, 0}, T[3] = {0, 0, 0}, hs = 0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) {
            N[k] += w[i] * v->normals[3 * (size_t)sd->c[i] + k];
            T[k] += w[i] * v->tangents[4 * (size_t)sd->c[i] + k];
        }
        hs += w[i] * v->tangents[4 * (size_t)sd->c[i] + 3];
    }
    double nn = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int k = 0; k < 3; k++)
        N[k] /= nn;
    const double tn = T[0] * N[0] + T[1] * N[1] + T[2] * N[2];
    for (int k = 0; k < 3; k++)
        T[k] -= tn * N[k];
    double tl = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
    if (!(tl > 0) || !(nn > 0))
        return 0;
    for (int k = 0; k < 3; k++)
        T[k] /= tl;
    const double sg = hs < 0 ? -1 : 1;
    const double B[3] = {sg * (N[1] * T[2] - N[2] * T[1]), sg * (N[2] * T[0] - N[0] * T[2]),
                         sg * (N[0] * T[1] - N[1] * T[0])};
    for (int k = 0; k < 3; k++)
        L[k] = g[0] * T[k] + g[1] * B[k];
    const double scale = (double)v->base.width / v->groom.width;
    double rgba[4];
    bilinear(v->base.level_data[0], v->base.width, 4, p[0] * scale, p[1] * scale, rgba);
    memcpy(rgb, rgba, 3 * sizeof *rgb);
    return 1;
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static double cmax3(const double a[3], const double b[3])
{
    double m = 0;
    for (int k = 0; k < 3; k++)
        m = fmax(m, fabs(a[k] - b[k]));
    return m;
}

static double seg_dist(const double p[2], const double A[2], const double B[2])
{
    const double e[2] = {B[0] - A[0], B[1] - A[1]}, l2 = e[0] * e[0] + e[1] * e[1];
    double t = l2 > 0 ? ((p[0] - A[0]) * e[0] + (p[1] - A[1]) * e[1]) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(p[0] - A[0] - t * e[0], p[1] - A[1] - t * e[1]);
}

/* Whether every face within r texels of texel-space point p (the groom's size) is of chart c:
 * no other chart's texels are read there. */
static int only_chart_near(const fur_view *v, const uint32_t *chart, uint32_t c, const double p[2], double r)
{
    const double W = v->groom.width;
    for (uint32_t f = 0; f < v->params->triangle_count; f++) {
        if (chart[f] == c)
            continue;
        double P[3][2];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 2; k++)
                P[i][k] = v->fur_uv[2 * (size_t)v->triangles[3 * (size_t)f + i] + k] * W;
        double e[3], d = INFINITY;
        for (int i = 0; i < 3; i++) {
            const double *A = P[i], *B = P[(i + 1) % 3];
            e[i] = (B[0] - A[0]) * (p[1] - A[1]) - (B[1] - A[1]) * (p[0] - A[0]);
            d = fmin(d, seg_dist(p, A, B));
        }
        if ((e[0] >= 0 && e[1] >= 0 && e[2] >= 0) || (e[0] <= 0 && e[1] <= 0 && e[2] <= 0) || d < r)
            return 0;
    }
    return 1;
}

static uint32_t find(uint32_t *up, uint32_t x)
{
    while (up[x] != x)
        x = up[x] = up[up[x]];
    return x;
}

/* The chart of each face: faces joined across the edges whose two faces agree on the fur UVs. */
static uint32_t *charts(const fur_view *v)
{
    const uint32_t T = v->params->triangle_count;
    uint32_t *up = malloc(sizeof *up * T);
    assert_non_null(up);
    for (uint32_t f = 0; f < T; f++)
        up[f] = f;
    for (uint64_t e = 0; e < v->params->edge_count; e++) {
        const fur_edge *g = &v->edges[e];
        if (g->f1 >= T)
            continue;
        uint32_t a0 = corner_on(v, g->f0, g->v0), a1 = corner_on(v, g->f0, g->v1);
        uint32_t b0 = corner_on(v, g->f1, g->v0), b1 = corner_on(v, g->f1, g->v1);
        const float *uv = v->fur_uv;
        if (a0 == UINT32_MAX || a1 == UINT32_MAX || b0 == UINT32_MAX || b1 == UINT32_MAX ||
            uv[2 * a0] != uv[2 * b0] || uv[2 * a0 + 1] != uv[2 * b0 + 1] || uv[2 * a1] != uv[2 * b1] ||
            uv[2 * a1 + 1] != uv[2 * b1 + 1])
            continue;
        up[find(up, g->f0)] = find(up, g->f1);
    }
    for (uint32_t f = 0; f < T; f++)
        up[f] = find(up, f);
    return up;
}

static void test_groom_and_colour_over_cuts(void **state)
{
    (void)state;
    char mesh[1200], out[1200];
    snprintf(mesh, sizeof mesh, "%s/gltf/Duck/Duck.glb", data);
    snprintf(out, sizeof out, "%s/duck_maps.fur", work);
    bake_mesh *m = NULL;
    bake_error err = {0};
    if (bake_import(mesh, NULL, &m, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    bake_desc d = {0};
    d.hair.size = 512;
    d.hair.seed = 3;
    d.base_size = 512;
    d.fur_uv = BAKE_FUR_UV_REPACK;
    d.groom.has_comb = 1;
    d.groom.comb[0] = 1; /* along the body: leans that turn with the surface */
    d.groom.has_lean = 1;
    d.groom.lean_deg = 50;
    if (bake_asset(m, &d, out, NULL, NULL, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    bake_mesh_free(m);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(out, &a, &ferr) != FUR_OK)
        fail_msg("%s", ferr.message);
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->base.format, FUR_TEXTURE_RGBA8);
    assert_true(v->groom.width == 512 && v->base.width == 512);
    /* the quantisation: half a step of the groom's 8 bits per component (two components), the
     * colour's one step */
    const double gq = sqrt(2.0) * 0.5 / 127.0 * 2, cq = 1.0;
    int cuts = 0, samples = 0, groom_bad = 0, color_bad = 0;
    uint32_t *chart = charts(v);
    double gsum = 0, csum = 0;
    for (uint64_t e = 0; e < v->params->edge_count; e++) {
        const fur_edge *g = &v->edges[e];
        if (g->f1 >= v->params->triangle_count)
            continue;
        side sa = {v, g->f0, {corner_on(v, g->f0, g->v0), corner_on(v, g->f0, g->v1), 0}};
        side sb = {v, g->f1, {corner_on(v, g->f1, g->v0), corner_on(v, g->f1, g->v1), 0}};
        if (sa.c[0] == UINT32_MAX || sa.c[1] == UINT32_MAX || sb.c[0] == UINT32_MAX || sb.c[1] == UINT32_MAX)
            continue;
        const float *uv = v->fur_uv;
        if (uv[2 * sa.c[0]] == uv[2 * sb.c[0]] && uv[2 * sa.c[0] + 1] == uv[2 * sb.c[0] + 1] &&
            uv[2 * sa.c[1]] == uv[2 * sb.c[1]] && uv[2 * sa.c[1] + 1] == uv[2 * sb.c[1] + 1])
            continue; /* inside a chart */
        cuts++;
        for (int i = 0; i < 3; i++) {
            uint32_t x = v->triangles[3 * (size_t)g->f0 + i], y = v->triangles[3 * (size_t)g->f1 + i];
            if (x != sa.c[0] && x != sa.c[1])
                sa.c[2] = x;
            if (y != sb.c[0] && y != sb.c[1])
                sb.c[2] = y;
        }
        for (int k = 1; k < 8; k++)
            for (int o = 0; o < 2; o++) {
                const side *na = o ? &sb : &sa, *fa = o ? &sa : &sb;
                const double s = k / 8.0;
                /* na's gutter GAP texels past the edge against fa's inside as far from it, and
                 * how much each side's field changes over a texel further inside */
                double La[3], Lb[3], Ca[3], Cb[3], La1[3], La2[3], Lb1[3], Lb2[3], Ca1[3], Ca2[3], Cb1[3], Cb2[3];
                if (!sample_side(na, s, -GAP, La, Ca) || !sample_side(fa, s, GAP, Lb, Cb) ||
                    !sample_side(na, s, 1.0, La1, Ca1) || !sample_side(na, s, 2.0, La2, Ca2) ||
                    !sample_side(fa, s, GAP, Lb1, Cb1) || !sample_side(fa, s, GAP + 1, Lb2, Cb2))
                    continue;
                double w[3], p[2];
                point_in(na, s, -GAP, w, p);
                if (!only_chart_near(v, chart, chart[na->f], p, GAP + 1.5))
                    continue; /* another chart's gutter, or the chart itself, packed there */
                samples++;
                const double gchange = fmax(dist3(La1, La2), dist3(Lb1, Lb2));
                const double cchange = fmax(cmax3(Ca1, Ca2), cmax3(Cb1, Cb2));
                const double gd = dist3(La, Lb), cd = cmax3(Ca, Cb);
                groom_bad += gd > gq + 3 * gchange;
                color_bad += cd > cq + 3 * cchange;
                gsum += gd;
                csum += cd;
            }
    }
    print_message("%d cut edges, %d samples: the groom disagrees at %d (%.4f, mean difference %.4f), the colour "
                  "at %d (%.4f, mean difference %.2f)\n",
                  cuts, samples, groom_bad, (double)groom_bad / samples, gsum / samples, color_bad,
                  (double)color_bad / samples, csum / samples);
    free(chart);
    assert_true(cuts > 100);
    assert_true(samples > 500);
    assert_true(groom_bad <= samples / 100);
    assert_true(color_bad <= samples / 100);
    fur_close(a);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_seam_maps WORKDIR\n");
        return 1;
    }
    TESTDATA_REQUIRE(dir);
    data = dir;
    snprintf(work, sizeof work, "%s", argv[1]);
    if (test_fresh_dir(work))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_groom_and_colour_over_cuts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
