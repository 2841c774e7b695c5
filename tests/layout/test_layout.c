/* test_layout.c — the fur UV layout (libbake/src/layout/): charts, packing and
 * the vertex split, on meshes made here and on the shared data's Duck (glTF and
 * Draco), CesiumMilkTruck and bunny.obj (no UVs).
 *
 * Every layout is checked twice, by independent means: by the validator on the
 * mesh after bake_layout_apply (its overlap test is exact; outside, gutter,
 * flipped, texel density), and here by brute force: every pair of triangles of
 * different charts whose boxes come within the gutter is measured (segment to
 * segment, or 0 when one holds a corner of the other), every triangle is at
 * least the gutter from the border, and the UV area is summed again for the
 * efficiency. */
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
#include "geom.h"
#include "layout.h"
#include "testdata.h"
#include "topology.h"

#define TEX 2048u
#define GUTTER 4.0

/* --- meshes ------------------------------------------------------------- */

static bake_mesh *new_mesh(uint32_t nv, uint32_t nt, uint32_t uv_sets)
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
static bake_mesh *grid_mesh(int nx, int ny, int uv)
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

/* A cube of 8 shared vertices, 12 outward triangles, no UVs. */
static bake_mesh *cube_mesh(void)
{
    bake_mesh *m = new_mesh(8, 12, 0);
    for (uint32_t v = 0; v < 8; v++) {
        m->positions[3 * v] = (v & 1) ? 1.0f : -1.0f;
        m->positions[3 * v + 1] = (v & 2) ? 1.0f : -1.0f;
        m->positions[3 * v + 2] = (v & 4) ? 1.0f : -1.0f;
    }
    const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; f++) {
        uint32_t *I = &m->indices[6 * f];
        I[0] = q[f][0], I[1] = q[f][1], I[2] = q[f][2];
        I[3] = q[f][0], I[4] = q[f][2], I[5] = q[f][3];
    }
    return m;
}

typedef struct topo {
    bake_weld weld;
    bake_edges edges;
} topo;

static void topo_build(const bake_mesh *m, topo *t)
{
    memset(t, 0, sizeof *t);
    assert_int_equal(bake_weld_positions(m->positions, m->vertex_count, 0, &t->weld), BAKE_OK);
    assert_int_equal(bake_edges_build(m->indices, m->triangle_count, &t->weld, NULL, &t->edges), BAKE_OK);
}

static void topo_free(topo *t)
{
    bake_weld_free(&t->weld);
    bake_edges_free(&t->edges);
}

static void build(const bake_mesh *m, const topo *tp, int use_uv, bake_layout *L)
{
    bake_layout_desc d = {0};
    d.uv = use_uv && m->uv_set_count ? m->uv[0] : NULL;
    d.texture_size = TEX;
    d.gutter_texels = GUTTER;
    bake_error err = {0};
    bake_result r = bake_layout_build(m, &tp->weld, &tp->edges, &d, L, &err);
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
static void brute(const bake_layout *L, double *gap, double *border, double *area)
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
static void check_layout(bake_mesh *m, const bake_layout *L, const char *name)
{
    double gap, border, area;
    brute(L, &gap, &border, &area);
    uint32_t set = 0, *split = NULL, nsplit = 0;
    bake_error err = {0};
    assert_int_equal(bake_layout_apply(m, L, &set, &split, &nsplit, &err), BAKE_OK);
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

/* --- synthetic ------------------------------------------------------------ */

static void test_mirror_two_charts(void **state)
{
    (void)state;
    bake_mesh *m = grid_mesh(8, 4, 1);
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 1, &L);
    /* the two halves share one UV square wound oppositely: two charts, from the UVs */
    assert_int_equal(L.chart_count, 2);
    assert_int_equal(L.charts_from_uv, 2);
    assert_int_equal(L.charts_grown, 0);
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *p = &m->positions[3 * m->indices[3 * t]], *q = &m->positions[3 * m->indices[3 * t + 1]],
                    *s = &m->positions[3 * m->indices[3 * t + 2]];
        int left = p[0] + q[0] + s[0] < 0;
        assert_int_equal(L.triangle_chart[t], L.triangle_chart[left ? 0 : m->triangle_count - 1]);
    }
    assert_true(L.triangle_chart[0] != L.triangle_chart[m->triangle_count - 1]);
    check_layout(m, &L, "mirrored grid");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* a strip whose UVs wind 1.5 times round a thin annulus, conformally (no
     * squashing, 2% density spread), the same winding throughout: the second lap
     * overlaps the first, so two charts, cut where the first lap closes */
    m = grid_mesh(60, 1, 2);
    const float k = 3 * 3.14159265f / 2; /* angle k x over x in [-1, 1]: 540 degrees */
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float x = m->positions[3 * v], y = m->positions[3 * v + 1] * 0.01f;
        m->positions[3 * v + 1] = y;
        m->uv[0][2 * v] = 0.5f + 0.3f * expf(k * y) * cosf(k * x);
        m->uv[0][2 * v + 1] = 0.5f + 0.3f * expf(k * y) * sinf(k * x);
    }
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 2);
    assert_int_equal(L.charts_from_uv, 2);
    /* the first lap (two thirds of the strip, from x = -1) is chart 0 */
    uint32_t lap1 = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++)
        lap1 += L.triangle_chart[t] == L.triangle_chart[0];
    printf("wound strip: %u of %u triangles in the first lap's chart\n", lap1, m->triangle_count);
    assert_true(lap1 >= 78 && lap1 <= 82); /* 120 * 2/3, give or take the triangles at the cut */
    check_layout(m, &L, "wound strip");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* the same grid with one plain UV map stays one chart */
    m = grid_mesh(8, 4, 2);
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 1);
    assert_int_equal(L.charts_from_uv, 1);
    check_layout(m, &L, "plain grid");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_apply_split(void **state)
{
    (void)state;
    /* 2 x 1 quads, u = |x|: the two halves become two charts, cut along x = 0,
     * where two vertices (1 and 4) are shared: 6 + 2 vertices */
    bake_mesh *m = bake_mesh_create("synthetic", 6, 4, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS, 2, 1, 0, 0);
    assert_non_null(m);
    bake_mesh *g = grid_mesh(2, 1, 1);
    memcpy(m->positions, g->positions, 18 * sizeof(float));
    memcpy(m->indices, g->indices, 12 * sizeof(uint32_t));
    memcpy(m->uv[0], g->uv[0], 12 * sizeof(float));
    bake_mesh_free(g);
    m->joints = bake_malloc(6 * 4 * sizeof *m->joints);
    m->weights = bake_malloc(6 * 4 * sizeof *m->weights);
    for (uint32_t v = 0; v < 6; v++) {
        for (int k = 0; k < 3; k++)
            m->normals[3 * v + k] = (float)(10 * v + k);
        for (int k = 0; k < 4; k++) {
            m->tangents[4 * v + k] = (float)(100 * v + k);
            m->joints[4 * v + k] = (uint16_t)(v + k);
            m->weights[4 * v + k] = (float)v / 8 + (float)k / 64;
        }
        m->uv[1][2 * v] = 7.0f * v;
        m->uv[1][2 * v + 1] = -3.0f * v;
    }
    topo tp;
    topo_build(m, &tp);
    const uint32_t edges0 = tp.edges.edge_count;
    bake_layout L;
    build(m, &tp, 1, &L);
    assert_int_equal(L.chart_count, 2);
    uint32_t set = 9, *split = NULL, nsplit = 0;
    bake_error err = {0};
    assert_int_equal(bake_layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_OK);
    assert_int_equal(set, 2);
    assert_int_equal(m->uv_set_count, 3);
    assert_int_equal(nsplit, 2);
    assert_int_equal(m->vertex_count, 8);
    assert_non_null(split);
    /* the copies are of the seam vertices 1 and 4, in corner order */
    assert_int_equal(split[0] + split[1], 5);
    assert_true(split[0] == 1 || split[0] == 4);
    for (uint32_t i = 0; i < 2; i++) {
        uint32_t k = 6 + i, s = split[i];
        assert_memory_equal(&m->positions[3 * k], &m->positions[3 * s], 3 * sizeof(float));
        assert_memory_equal(&m->normals[3 * k], &m->normals[3 * s], 3 * sizeof(float));
        assert_memory_equal(&m->tangents[4 * k], &m->tangents[4 * s], 4 * sizeof(float));
        assert_memory_equal(&m->joints[4 * k], &m->joints[4 * s], 4 * sizeof *m->joints);
        assert_memory_equal(&m->weights[4 * k], &m->weights[4 * s], 4 * sizeof(float));
        assert_memory_equal(&m->uv[0][2 * k], &m->uv[0][2 * s], 2 * sizeof(float));
        assert_memory_equal(&m->uv[1][2 * k], &m->uv[1][2 * s], 2 * sizeof(float));
    }
    /* every corner reads its fur UV through the new set */
    for (uint32_t c = 0; c < 12; c++)
        assert_memory_equal(&m->uv[2][2 * m->indices[c]], &L.corner_uv[2 * c], 2 * sizeof(float));
    /* the welded topology is unchanged: the same edges through weld + extend */
    assert_int_equal(bake_weld_extend(&tp.weld, m->vertex_count, split), BAKE_OK);
    bake_edges e2 = {0};
    assert_int_equal(bake_edges_build(m->indices, m->triangle_count, &tp.weld, NULL, &e2), BAKE_OK);
    assert_int_equal(e2.edge_count, edges0);
    assert_memory_equal(e2.he_edge, tp.edges.he_edge, 12 * sizeof(uint32_t));
    bake_edges_free(&e2);
    bake_free(split);
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* a cube without UVs: six faces, six grown charts; each of the 8 corners is
     * on three faces, so 8 * 3 vertices */
    m = cube_mesh();
    topo_build(m, &tp);
    const uint32_t ecube = tp.edges.edge_count;
    build(m, &tp, 0, &L);
    assert_int_equal(L.chart_count, 6);
    assert_int_equal(L.charts_grown, 6);
    assert_int_equal(bake_layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, 24);
    assert_int_equal(nsplit, 16);
    assert_int_equal(bake_weld_extend(&tp.weld, m->vertex_count, split), BAKE_OK);
    assert_int_equal(bake_edges_build(m->indices, m->triangle_count, &tp.weld, NULL, &e2), BAKE_OK);
    assert_int_equal(e2.edge_count, ecube);
    bake_edges_free(&e2);
    bake_free(split);
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);

    /* no room for another UV set */
    m = grid_mesh(2, 1, 1);
    topo_build(m, &tp);
    build(m, &tp, 1, &L);
    m->uv_set_count = BAKE_MAX_UV_SETS; /* the extra sets stay NULL: not read before the refusal */
    assert_int_equal(bake_layout_apply(m, &L, &set, &split, &nsplit, &err), BAKE_ERR_UNSUPPORTED);
    m->uv_set_count = 1;
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* Mesh UVs the fur cannot use go back to the surface: a grid mapped
 * conformally (no squashing) but at a scale growing 1.8x across (texel density
 * varies), one squashed 2:1 (uniform density, but circles become ellipses),
 * and one whose UVs are NaN. */
static void test_unusable_uvs(void **state)
{
    (void)state;
    for (int kind = 0; kind < 3; kind++) {
        bake_mesh *m = grid_mesh(8, 4, 2);
        for (uint32_t v = 0; v < m->vertex_count; v++) {
            float x = m->positions[3 * v], y = m->positions[3 * v + 1];
            if (kind == 0) { /* u + iv = exp(0.3 (x + iy)) / 2: conformal, its scale 1.8x across */
                m->uv[0][2 * v] = 0.5f * expf(0.3f * x) * cosf(0.3f * y);
                m->uv[0][2 * v + 1] = 0.5f * expf(0.3f * x) * sinf(0.3f * y);
            } else if (kind == 1)
                m->uv[0][2 * v + 1] = y; /* u = (x + 1) / 2, v = y: 2:1 */
            else
                m->uv[0][2 * v] = NAN;
        }
        topo tp;
        topo_build(m, &tp);
        bake_layout L;
        build(m, &tp, 1, &L);
        assert_int_equal(L.charts_from_uv, 0);
        assert_int_equal(L.chart_count, 1); /* a plane: one surface chart */
        assert_int_equal(L.charts_grown, 1);
        check_layout(m, &L, kind == 0 ? "stretched UVs" : kind == 1 ? "squashed UVs" : "NaN UVs");
        bake_layout_free(&L);
        topo_free(&tp);
        bake_mesh_free(m);
    }
}

/* Skipped triangles (a bad index) stay out; a triangle without area joins a
 * neighbour's chart (its UV triangle has no interior: it cannot overlap). */
static void test_skip_and_degenerate(void **state)
{
    (void)state;
    bake_mesh *g = grid_mesh(4, 2, 0);
    bake_mesh *m = new_mesh(g->vertex_count, g->triangle_count + 1, 0);
    memcpy(m->positions, g->positions, 3 * (size_t)g->vertex_count * sizeof(float));
    memcpy(m->indices, g->indices, 3 * (size_t)g->triangle_count * sizeof(uint32_t));
    const uint32_t deg = g->triangle_count;
    bake_mesh_free(g);
    /* grid points 0, 1, 2 lie on y = 0: (1, 0, 2) has no area, and runs its edges
     * 1-0 and 2-1 against the grid's triangles 0 and 2 */
    m->indices[3 * deg] = 1, m->indices[3 * deg + 1] = 0, m->indices[3 * deg + 2] = 2;
    /* triangle 0 gets a corner index out of range: skipped by the caller's mask */
    const uint32_t bad = m->vertex_count + 5;
    m->indices[2] = bad;
    uint8_t skip[17] = {1};
    topo tp;
    memset(&tp, 0, sizeof tp);
    assert_int_equal(bake_weld_positions(m->positions, m->vertex_count, 0, &tp.weld), BAKE_OK);
    assert_int_equal(bake_edges_build(m->indices, m->triangle_count, &tp.weld, skip, &tp.edges), BAKE_OK);
    bake_layout_desc d = {.texture_size = TEX, .gutter_texels = GUTTER, .skip = skip};
    bake_layout L;
    bake_error err = {0};
    assert_int_equal(bake_layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_OK);
    assert_int_equal(L.triangle_chart[0], UINT32_MAX);
    for (int k = 0; k < 6; k++)
        assert_true(L.corner_uv[k] == 0);
    for (uint32_t t = 1; t < m->triangle_count; t++)
        assert_true(L.triangle_chart[t] < L.chart_count);
    assert_int_equal(L.chart_count, 1);
    assert_int_equal(L.triangle_chart[deg], L.triangle_chart[2]);
    /* without the mask, the bad index is refused by name */
    d.skip = NULL;
    bake_layout L2;
    assert_int_equal(bake_layout_build(m, &tp.weld, &tp.edges, &d, &L2, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "triangle 0"));
    check_layout(m, &L, "skip + degenerate");
    assert_int_equal(m->indices[2], bad); /* the skipped triangle is left as it was */
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_cube_surface(void **state)
{
    (void)state;
    bake_mesh *m = cube_mesh();
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 0, &L);
    check_layout(m, &L, "cube (no UVs)");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_no_area(void **state)
{
    (void)state;
    bake_mesh *m = grid_mesh(2, 1, 0);
    for (uint32_t v = 0; v < m->vertex_count; v++)
        m->positions[3 * v + 1] = 0; /* every triangle collapses onto the x axis */
    topo tp;
    topo_build(m, &tp);
    bake_layout_desc d = {0};
    bake_layout L;
    bake_error err = {0};
    assert_int_equal(bake_layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "synthetic"));
    assert_int_equal(bake_layout_build(NULL, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_ARGUMENT);
    /* a non-finite position the caller did not skip is refused by name */
    m->positions[1] = 1;
    m->positions[3 * 4] = NAN;
    assert_int_equal(bake_layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "non-finite"));
    topo_free(&tp);
    bake_mesh_free(m);

    /* a soup of 200 separate triangles cannot fit a 64-texel square with
     * 4-texel gutters (at most 64^2 / 5^2 = 163 charts): refused, not tried */
    m = new_mesh(600, 200, 0);
    for (uint32_t t = 0; t < 200; t++)
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t v = 3 * t + k;
            m->positions[3 * v] = (float)(t % 20) * 3 + (k == 1);
            m->positions[3 * v + 1] = (float)(t / 20) * 3 + (k == 2);
            m->indices[v] = v;
        }
    topo_build(m, &tp);
    d.texture_size = 64;
    d.gutter_texels = 4;
    /* a parameter this mesh cannot take (README: exit 2), not the content's fault */
    assert_int_equal(bake_layout_build(m, &tp.weld, &tp.edges, &d, &L, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "200 charts do not fit"));
    assert_non_null(strstr(err.message, "--gutter"));
    topo_free(&tp);
    bake_mesh_free(m);
}

/* --- the 3D triangle measure validation shares (geom.h) --------------------- */

/* Twice the area by hand, the degenerate rule at its threshold (height 1e-6 of the
 * longest edge), and corners that are not finite: no area, degenerate. */
static void test_tri3_measure(void **state)
{
    (void)state;
    const float o[3] = {1, 2, 3}, x[3] = {4, 2, 3}, y[3] = {1, 6, 3};
    bake_tri3 m = bake_tri3_measure(o, x, y);
    assert_true(fabs(m.twice - 12.0) < 1e-12); /* legs 3 and 4 */
    assert_false(m.degenerate);
    assert_true(m.e1[0] == 3 && m.e2[1] == 4);
    /* a sliver of height h over a base of 1: degenerate below h = 1e-6 */
    const float b0[3] = {0, 0, 0}, b1[3] = {1, 0, 0}, hi[3] = {0.5f, 4e-6f, 0}, lo[3] = {0.5f, 2.5e-7f, 0};
    assert_false(bake_tri3_measure(b0, b1, hi).degenerate);
    assert_true(bake_tri3_measure(b0, b1, lo).degenerate);
    const float inf[3] = {INFINITY, 0, 0}, nan[3] = {0, NAN, 0};
    m = bake_tri3_measure(o, x, inf);
    assert_true(m.twice == 0 && m.degenerate);
    m = bake_tri3_measure(nan, x, y);
    assert_true(m.twice == 0 && m.degenerate);
}

/* --- merging: fewer charts on noisy surfaces -------------------------------- */

/* Deterministic noise in [-1, 1] (splitmix64 of k). */
static double noise1(uint64_t k)
{
    uint64_t z = k * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / (double)(1ull << 52) - 1;
}

/* A cube of side 2, n x n quads per face, no UVs: every face's own grid (the exact
 * weld joins the edges: their coordinates come from the same integers). Cube:
 * the faces' inner points move along the face's normal by noise of amp edge
 * lengths, so the face normals scatter as a scan's do, while the faces stay 90
 * degrees apart, beyond any chart's cone: six charts is the least by
 * construction. Sphere (a spherified cube of radius 1): every point moves
 * radially by that noise, the same for a point every face shares (its noise
 * is keyed by its integer grid coordinates). */
static bake_mesh *noisy_cube(int n, double amp, int sphere)
{
    const uint32_t per = (uint32_t)((n + 1) * (n + 1));
    bake_mesh *m = new_mesh(6 * per, (uint32_t)(12 * n * n), 0);
    uint32_t t = 0;
    for (int f = 0; f < 6; f++) {
        const int a = f / 2, u = (a + 1) % 3, w = (a + 2) % 3;
        const double s = f % 2 ? -1 : 1;
        for (int j = 0; j <= n; j++)
            for (int i = 0; i <= n; i++) {
                uint32_t v = (uint32_t)f * per + (uint32_t)(j * (n + 1) + i);
                int g[3];
                g[a] = s > 0 ? n : 0, g[u] = i, g[w] = j;
                double z = noise1((uint64_t)((g[0] * (n + 1) + g[1]) * (n + 1) + g[2]));
                float *p = &m->positions[3 * v];
                if (sphere) {
                    double q[3] = {-1 + 2.0 * g[0] / n, -1 + 2.0 * g[1] / n, -1 + 2.0 * g[2] / n};
                    double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
                    double r = (1 + amp * (1.5707963267948966 / n) * z) / l;
                    for (int k = 0; k < 3; k++)
                        p[k] = (float)(q[k] * r);
                } else {
                    int inner = i > 0 && i < n && j > 0 && j < n;
                    p[a] = (float)(s * (1 + (inner ? amp * (2.0 / n) * z : 0)));
                    p[u] = -1 + 2.0f * (float)i / (float)n;
                    p[w] = -1 + 2.0f * (float)j / (float)n;
                }
            }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                uint32_t q = (uint32_t)f * per + (uint32_t)(j * (n + 1) + i), b = q + 1, c = q + (uint32_t)n + 1,
                         d = c + 1;
                uint32_t *I = &m->indices[3 * t];
                if (s > 0) /* (u, w, a) is right-handed: counter-clockwise in (u, w) faces out */
                    I[0] = q, I[1] = b, I[2] = d, I[3] = q, I[4] = d, I[5] = c;
                else
                    I[0] = q, I[1] = d, I[2] = b, I[3] = q, I[4] = c, I[5] = d;
                t += 2;
            }
    }
    return m;
}

/* The per-triangle texel density sqrt(uv area / world area) of a layout: its CV
 * (standard deviation / mean over the laid-out triangles with area), computed
 * here from the corner UVs and the positions alone. */
static double density_cv(const bake_mesh *m, const bake_layout *L)
{
    double sum = 0, sum2 = 0;
    uint32_t n = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        if (L->triangle_chart[t] == UINT32_MAX)
            continue;
        const float *u = &L->corner_uv[6 * t];
        double ua = 0.5 * fabs(((double)u[2] - u[0]) * ((double)u[5] - u[1]) -
                               ((double)u[3] - u[1]) * ((double)u[4] - u[0]));
        const float *p[3];
        for (int k = 0; k < 3; k++)
            p[k] = &m->positions[3 * m->indices[3 * t + k]];
        double e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)p[1][k] - p[0][k];
            e2[k] = (double)p[2][k] - p[0][k];
        }
        double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2], z = e1[0] * e2[1] - e1[1] * e2[0];
        double wa = 0.5 * sqrt(x * x + y * y + z * z);
        if (!(wa > 0))
            continue;
        double d = sqrt(ua / wa);
        sum += d;
        sum2 += d * d;
        n++;
    }
    double mean = sum / n, var = sum2 / n - mean * mean;
    return sqrt(var > 0 ? var : 0) / mean;
}

/* A noisy cube (3,072 triangles, normals scattered by 0.3 edge lengths of
 * noise): the faces' noisy triangles that no chart's cone takes must join the
 * face around them instead of becoming charts of their own: at most twice the
 * six by construction (before merging: 52), each chart one island, without
 * overlap, at the gutter, and the density as uniform as a grown chart's. */
static void test_merge_noisy_cube(void **state)
{
    (void)state;
    bake_mesh *m = noisy_cube(16, 0.3, 0);
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 0, &L);
    printf("noisy cube: %u charts, efficiency %.1f%%\n", L.chart_count, 100 * L.efficiency);
    assert_true(L.chart_count >= 6);
    assert_true(L.chart_count <= 12);
    assert_true(density_cv(m, &L) <= 0.05);
    check_layout(m, &L, "noisy cube");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A torus (radii 2 and 1, 96 x 32 quads, 6,144 triangles, no UVs) whose points
 * move along the tube's normal by noise of 0.15 edge lengths, scan-like: half
 * the charts the cones alone cut (273 before merging), a density CV of at most
 * 5%, packed as the shared data are (a ring's charts pack to about 64%). */
static void test_merge_noisy_torus(void **state)
{
    (void)state;
    const uint32_t nu = 96, nv = 32;
    bake_mesh *m = new_mesh(nu * nv, 2 * nu * nv, 0);
    const double pi2 = 6.283185307179586, edge = pi2 / nv;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t v = j * nu + i;
            double a = pi2 * i / nu, b = pi2 * j / nv, r = 1 + 0.15 * edge * noise1(v);
            m->positions[3 * v] = (float)((2 + r * cos(b)) * cos(a));
            m->positions[3 * v + 1] = (float)((2 + r * cos(b)) * sin(a));
            m->positions[3 * v + 2] = (float)(r * sin(b));
        }
    uint32_t t = 0;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t q = j * nu + i, b = j * nu + (i + 1) % nu, c = ((j + 1) % nv) * nu + i,
                     d = ((j + 1) % nv) * nu + (i + 1) % nu;
            uint32_t *I = &m->indices[3 * t];
            I[0] = q, I[1] = b, I[2] = d, I[3] = q, I[4] = d, I[5] = c;
            t += 2;
        }
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 0, &L);
    double cv = density_cv(m, &L);
    printf("noisy torus: %u charts, efficiency %.1f%%, density cv %.2f%%\n", L.chart_count, 100 * L.efficiency,
           100 * cv);
    assert_true(L.chart_count <= 140);
    assert_true(cv <= 0.05);
    assert_true(L.efficiency >= 0.6);
    check_layout(m, &L, "noisy torus");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A flat 4 x 4 grid (no UVs) with one face folded down 90 degrees on a border
 * edge, a flap: no plane takes both within a cone, but the flap unfolds about its
 * edge without distortion, so the layout is one chart (two before hinging),
 * one island, and every face keeps the same density exactly. */
static void test_merge_hinged_flap(void **state)
{
    (void)state;
    bake_mesh *g = grid_mesh(4, 4, 0);
    bake_mesh *m = new_mesh(g->vertex_count + 1, g->triangle_count + 1, 0);
    memcpy(m->positions, g->positions, 3 * sizeof(float) * g->vertex_count);
    memcpy(m->indices, g->indices, 3 * sizeof(uint32_t) * g->triangle_count);
    /* the grid's first triangle runs (-1,0) -> (-0.5,0) along y = 0: the flap the other way */
    const uint32_t x = g->vertex_count, a = 0, b = 1;
    m->positions[3 * x] = -0.75f;
    m->positions[3 * x + 1] = 0;
    m->positions[3 * x + 2] = -0.5f;
    uint32_t *I = &m->indices[3 * g->triangle_count];
    I[0] = b, I[1] = a, I[2] = x;
    bake_mesh_free(g);
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 0, &L);
    assert_int_equal(L.chart_count, 1);
    /* uv area / world area one constant: the grid's faces 0.5 x 0.25 / 2, the flap 0.5 x 0.5 / 2 */
    double ratio = NAN;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *u = &L.corner_uv[6 * t];
        double ua = 0.5 * fabs(((double)u[2] - u[0]) * ((double)u[5] - u[1]) - ((double)u[3] - u[1]) * ((double)u[4] - u[0]));
        double wa = t == m->triangle_count - 1 ? 0.125 : 0.0625;
        if (t == 0)
            ratio = ua / wa;
        assert_true(fabs(ua / wa / ratio - 1) < 1e-4);
    }
    check_layout(m, &L, "hinged flap");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* A noisy sphere (a spherified cube, 24 x 24 quads per face, 6,912 triangles, no
 * UVs; radial noise of 0.15 edge lengths): packed at least 65% full with a
 * density CV of at most 5%, in few charts. */
static void test_merge_noisy_sphere(void **state)
{
    (void)state;
    bake_mesh *m = noisy_cube(24, 0.15, 1);
    topo tp;
    topo_build(m, &tp);
    bake_layout L;
    build(m, &tp, 0, &L);
    double cv = density_cv(m, &L);
    printf("noisy sphere: %u charts, efficiency %.1f%%, density cv %.2f%%\n", L.chart_count, 100 * L.efficiency,
           100 * cv);
    assert_true(L.chart_count <= 60);
    assert_true(cv <= 0.05);
    assert_true(L.efficiency >= 0.65);
    check_layout(m, &L, "noisy sphere");
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

/* --- the shared data ------------------------------------------------------ */

static const char *data_dir;

static void check_file(const char *rel, double min_eff)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", data_dir, rel);
    bake_mesh *m = NULL;
    bake_error err = {0};
    bake_import_desc id = {.skip_images = 1};
    if (bake_import(path, &id, &m, &err) != BAKE_OK)
        fail_msg("%s: %s", path, err.message);
    topo tp;
    topo_build(m, &tp);
    bake_layout L, L2;
    build(m, &tp, 1, &L);
    /* determinism: the same input, the same bytes */
    build(m, &tp, 1, &L2);
    assert_int_equal(L.chart_count, L2.chart_count);
    assert_memory_equal(L.corner_uv, L2.corner_uv, 6 * (size_t)m->triangle_count * sizeof(float));
    bake_layout_free(&L2);
    check_layout(m, &L, strrchr(rel, '/') + 1);
    assert_true(L.efficiency >= min_eff);
    bake_layout_free(&L);
    topo_free(&tp);
    bake_mesh_free(m);
}

static void test_duck(void **state)
{
    (void)state;
    check_file("gltf/Duck/Duck.glb", 0.6);
}

static void test_duck_draco(void **state)
{
    (void)state;
    check_file("gltf/Duck/Duck_draco.glb", 0.6);
}

static void test_truck(void **state)
{
    (void)state;
    check_file("gltf/CesiumMilkTruck/CesiumMilkTruck.gltf", 0.6);
}

static void test_bunny(void **state)
{
    (void)state;
    check_file("mesh/bunny.obj", 0.6);
}

int main(void)
{
    const struct CMUnitTest synthetic[] = {
        cmocka_unit_test(test_mirror_two_charts),
        cmocka_unit_test(test_apply_split),
        cmocka_unit_test(test_unusable_uvs),
        cmocka_unit_test(test_skip_and_degenerate),
        cmocka_unit_test(test_cube_surface),
        cmocka_unit_test(test_no_area),
        cmocka_unit_test(test_tri3_measure),
        cmocka_unit_test(test_merge_noisy_cube),
        cmocka_unit_test(test_merge_hinged_flap),
        cmocka_unit_test(test_merge_noisy_torus),
        cmocka_unit_test(test_merge_noisy_sphere),
    };
    int fails = cmocka_run_group_tests_name("layout (synthetic)", synthetic, NULL, NULL);
    data_dir = testdata_dir();
    if (!data_dir) {
        fprintf(stderr, "SKIP: shared test data not found (FURBAKE_DATA_DIR=%s): the asset layouts were not "
                        "checked\n",
                getenv("FURBAKE_DATA_DIR") ? getenv("FURBAKE_DATA_DIR") : "(unset)");
        return fails ? 1 : 77;
    }
    const struct CMUnitTest data[] = {
        cmocka_unit_test(test_duck),
        cmocka_unit_test(test_duck_draco),
        cmocka_unit_test(test_truck),
        cmocka_unit_test(test_bunny),
    };
    fails += cmocka_run_group_tests_name("layout (shared data)", data, NULL, NULL);
    return fails ? 1 : 0;
}
