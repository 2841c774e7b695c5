/* layout_check.c — the layout tests' shared meshes and checks (layout_check.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "layout_check.h"

/* --- meshes ------------------------------------------------------------- */

bake_mesh *new_mesh(uint32_t nv, uint32_t nt, uint32_t uv_sets)
{
    bake_mesh *m = bake_mesh_create("synthetic", nv, nt, 0, uv_sets, 1, 0, 0);
    assert_non_null(m);
    m->primitives[0].material = -1;
    m->primitives[0].triangle_count = nt;
    return m;
}

/* nx * ny quads on z = 0, x in [-1, 1], y in [0, 1]; uv: 0 none, 1 mirrored
 * (u = |x|, v = y: both halves on the same UV square, the seam at x = 0
 * shared), 2 plain (u = (x + 1) / 2, v = y / 2: without distortion). Vertices are shared (one per grid point). */
bake_mesh *grid_mesh(int nx, int ny, int uv)
{
    uint32_t nv = (uint32_t)((nx + 1) * (ny + 1)), nt = (uint32_t)(2 * nx * ny);
    bake_mesh *m = new_mesh(nv, nt, uv ? 1 : 0);
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            uint32_t v = (uint32_t)(j * (nx + 1) + i);
            float x = -1 + 2.0f * i / nx, y = (float)j / ny;
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = 0;
            if (uv) {
                m->uv[0][2 * v] = uv == 1 ? fabsf(x) : (x + 1) / 2;
                m->uv[0][2 * v + 1] = uv == 1 ? y : y / 2;
            }
        }
    uint32_t t = 0;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            uint32_t a = (uint32_t)(j * (nx + 1) + i), b = a + 1, c = a + (uint32_t)nx + 1, d = c + 1;
            uint32_t *I = &m->indices[3 * t];
            I[0] = a, I[1] = b, I[2] = d, I[3] = a, I[4] = d, I[5] = c;
            t += 2;
        }
    return m;
}

void topo_build(const bake_mesh *m, topo *t)
{
    memset(t, 0, sizeof *t);
    assert_int_equal(bake__weld_positions(m->positions, m->vertex_count, 0, &t->weld), BAKE_OK);
    assert_int_equal(bake__edges_build(m->indices, m->triangle_count, &t->weld, NULL, &t->edges), BAKE_OK);
}

void topo_free(topo *t)
{
    bake__weld_free(&t->weld);
    bake__edges_free(&t->edges);
}

void build(const bake_mesh *m, const topo *tp, int use_uv, bake__layout *L)
{
    bake__layout_desc d = {0};
    d.uv = use_uv && m->uv_set_count ? m->uv[0] : NULL;
    d.texture_size = TEX;
    d.gutter_texels = GUTTER;
    bake_error err = {0};
    bake_result r = bake__layout_build(m, &tp->weld, &tp->edges, &d, L, &err);
    if (r != BAKE_OK)
        fail_msg("layout: %s", err.message);
}

/* --- the brute-force checks --------------------------------------------- */

static double seg_d2(const double *a, const double *b, const double *p)
{
    double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
    return ex * ex + ey * ey;
}

static double orient(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static int seg_cross(const double *a, const double *b, const double *c, const double *d)
{
    double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    return ((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0;
}

static int inside(const double *t, const double *p)
{
    double a = orient(&t[0], &t[2], p), b = orient(&t[2], &t[4], p), c = orient(&t[4], &t[0], p);
    return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
}

/* Distance between two triangles (6 doubles each), 0 when they meet. */
static double tri_dist(const double *p, const double *q)
{
    for (int k = 0; k < 3; k++)
        if (inside(p, &q[2 * k]) || inside(q, &p[2 * k]))
            return 0;
    double best = INFINITY;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const double *a = &p[2 * i], *b = &p[2 * ((i + 1) % 3)], *c = &q[2 * j], *d = &q[2 * ((j + 1) % 3)];
            if (seg_cross(a, b, c, d))
                return 0;
            double v[4] = {seg_d2(c, d, a), seg_d2(c, d, b), seg_d2(a, b, c), seg_d2(a, b, d)};
            for (int k = 0; k < 4; k++)
                best = v[k] < best ? v[k] : best;
        }
    return sqrt(best);
}

typedef struct tbox {
    double x0, x1, y0, y1;
    uint32_t t;
} tbox;

static int cmp_box(const void *a, const void *b)
{
    const tbox *p = a, *q = b;
    return (p->x0 > q->x0) - (p->x0 < q->x0);
}

/* The least gap (texels) between triangles of different charts and to the
 * border, and the summed UV area. */
static void brute(const bake__layout *L, double *gap, double *border, double *area)
{
    const uint32_t T = L->triangle_count;
    tbox *b = malloc(T * sizeof *b);
    assert_non_null(b);
    uint32_t n = 0;
    double a = 0, bd = INFINITY;
    for (uint32_t t = 0; t < T; t++) {
        if (L->triangle_chart[t] == UINT32_MAX)
            continue;
        const float *u = &L->corner_uv[6 * t];
        tbox x = {u[0], u[0], u[1], u[1], t};
        for (int k = 1; k < 3; k++) {
            x.x0 = fmin(x.x0, u[2 * k]);
            x.x1 = fmax(x.x1, u[2 * k]);
            x.y0 = fmin(x.y0, u[2 * k + 1]);
            x.y1 = fmax(x.y1, u[2 * k + 1]);
        }
        bd = fmin(bd, fmin(fmin(x.x0, x.y0), fmin(1 - x.x1, 1 - x.y1)));
        a += 0.5 * fabs(((double)u[2] - u[0]) * ((double)u[5] - u[1]) - ((double)u[3] - u[1]) * ((double)u[4] - u[0]));
        b[n++] = x;
    }
    qsort(b, n, sizeof *b, cmp_box);
    const double g = GUTTER / TEX;
    double best = INFINITY;
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = i + 1; j < n && b[j].x0 <= b[i].x1 + g; j++) {
            if (b[j].y0 > b[i].y1 + g || b[i].y0 > b[j].y1 + g)
                continue;
            if (L->triangle_chart[b[i].t] == L->triangle_chart[b[j].t])
                continue;
            double p[6], q[6];
            for (int k = 0; k < 6; k++) {
                p[k] = L->corner_uv[6 * b[i].t + k];
                q[k] = L->corner_uv[6 * b[j].t + k];
            }
            double d = tri_dist(p, q);
            best = d < best ? d : best;
        }
    free(b);
    *gap = best * TEX;
    *border = bd * TEX;
    *area = a;
}

/* Both checks, on a copy of the mesh's data taken by the caller (m is changed). */
void check_layout(bake_mesh *m, const bake__layout *L, const char *name)
{
    double gap, border, area;
    brute(L, &gap, &border, &area);
    uint32_t set = 0, *split = NULL, nsplit = 0;
    bake_error err = {0};
    assert_int_equal(bake__layout_apply(m, L, &set, &split, &nsplit, &err), BAKE_OK);
    bake_validate_desc vd = {0};
    vd.uv_set = set;
    vd.texture_size = TEX;
    vd.min_gutter_texels = GUTTER;
    bake_report *r = NULL;
    assert_int_equal(bake_validate(m, &vd, &r, &err), BAKE_OK);
    printf("%-22s charts %5u (uv %4u, grown %4u)  efficiency %.1f%% (summed %.1f%%)  density cv %.2f%%  "
           "gutter %.2f texels (validator %.2f)  border %.2f  islands %u  split %u\n",
           name, L->chart_count, L->charts_from_uv, L->charts_grown, 100 * L->efficiency, 100 * area,
           100 * r->texel_density.cv, gap, r->min_gutter_texels, border, r->island_count, nsplit);
    assert_int_equal(r->overlap_pairs, 0);
    assert_int_equal(r->outside_triangles, 0);
    assert_int_equal(r->flipped, 0);
    assert_true(r->min_gutter_texels >= GUTTER);
    assert_true(r->texel_density.cv < 0.05);
    assert_true(gap >= GUTTER);
    assert_true(border >= GUTTER);
    assert_true(fabs(area - L->efficiency) < 1e-6);
    /* every chart is one island: the validator's islands are the charts */
    assert_int_equal(r->island_count, L->chart_count);
    bake_report_free(r);
    bake_free(split);
}
