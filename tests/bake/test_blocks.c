/* test_blocks.c — the building blocks of bake/blocks.h on hand-made arrays (no importer,
 * no bake_mesh), interleaved so that no stride is the packed one, against answers known
 * without the code: a cube's 8 corners under its 24 split vertices, edge counts from
 * Euler's formula, the tangent of a planar quad from its UV mapping, the charts of two
 * separate squares, the texels a tiny UV triangle's hairs must land in, and the findings
 * of a UV set made bad on purpose. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bake/blocks.h"

/* One interleaved vertex: a leading float so that no array starts the struct. */
typedef struct vtx {
    float pad;
    float pos[3];
    float nrm[3];
    float uv[2];
} vtx;

static bake_arrays interleaved(const vtx *v, uint32_t nv, const uint32_t *idx, uint32_t nt)
{
    bake_arrays a;
    memset(&a, 0, sizeof a);
    a.name = "hand-made";
    a.vertex_count = nv;
    a.positions = v[0].pos;
    a.position_stride = sizeof *v;
    a.normals = v[0].nrm;
    a.normal_stride = sizeof *v;
    a.uvs = v[0].uv;
    a.uv_stride = sizeof *v;
    a.triangle_count = nt;
    a.indices = idx;
    return a;
}

/* ---- a cube of 24 split vertices (4 per face), outward counter-clockwise faces ---- */

static const float cube_corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                        {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
static const int cube_face[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                    {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

/* faces 0..nf-1 of the cube: 4 nf vertices, 2 nf triangles */
static void make_cube(vtx v[24], uint32_t idx[36], int nf)
{
    memset(v, 0, 24 * sizeof *v);
    for (int f = 0; f < nf; f++) {
        for (int k = 0; k < 4; k++) {
            memcpy(v[4 * f + k].pos, cube_corner[cube_face[f][k]], sizeof v->pos);
            v[4 * f + k].uv[0] = (float)(k == 1 || k == 2);
            v[4 * f + k].uv[1] = (float)(k >= 2);
        }
        const uint32_t b = 4 * (uint32_t)f;
        const uint32_t t[6] = {b, b + 1, b + 2, b, b + 2, b + 3};
        memcpy(&idx[6 * f], t, sizeof t);
    }
}

static void test_weld_cube(void **state)
{
    (void)state;
    vtx v[24];
    uint32_t idx[36];
    make_cube(v, idx, 6);
    bake_arrays a = interleaved(v, 24, idx, 12);
    uint32_t remap[24], first[24], count = 0;
    assert_int_equal(bake_arrays_weld_bound(24), 24);
    assert_int_equal(bake_arrays_weld(&a, 0, remap, first, &count, NULL), BAKE_OK);
    assert_int_equal(count, 8);
    /* the expected ids: cube corners numbered by their first split vertex */
    int id_of_corner[8];
    for (int c = 0; c < 8; c++)
        id_of_corner[c] = -1;
    uint32_t next = 0;
    for (int i = 0; i < 24; i++) {
        int c = cube_face[i / 4][i % 4];
        if (id_of_corner[c] < 0) {
            assert_int_equal(first[next], (uint32_t)i);
            id_of_corner[c] = (int)next++;
        }
        assert_int_equal(remap[i], (uint32_t)id_of_corner[c]);
    }
    /* each split vertex moved by its own 1e-5 * (i + 1): exact keeps 24, an epsilon of 1e-3 welds 8 */
    for (int i = 0; i < 24; i++)
        v[i].pos[0] += 1e-5f * (float)(i + 1);
    assert_int_equal(bake_arrays_weld(&a, 0, remap, NULL, &count, NULL), BAKE_OK);
    assert_int_equal(count, 24);
    assert_int_equal(bake_arrays_weld(&a, 1e-3, remap, NULL, &count, NULL), BAKE_OK);
    assert_int_equal(count, 8);
    /* a stride that is no multiple of 4, and a NaN epsilon, are refused by name */
    bake_error err = {0};
    a.position_stride = 14;
    assert_int_equal(bake_arrays_weld(&a, 0, remap, NULL, &count, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "hand-made: positions stride 14"));
    a.position_stride = sizeof *v;
    assert_int_equal(bake_arrays_weld(&a, NAN, remap, NULL, &count, &err), BAKE_ERR_ARGUMENT);
}

/* Weld, adjacency and fins of the cube's first nf faces plus `extra` triangles. */
typedef struct topo {
    uint32_t remap[32], welded;
    bake_adjacency adj;
    uint32_t verts[2 * 3 * 16], efirst[3 * 16 + 1], corners[3 * 16], cedge[3 * 16];
    bake_edge_record edges[3 * 16];
    bake_fin fins[3 * 16];
    bake_fin_counts counts;
} topo;

static void build_topology(const bake_arrays *a, int keep, topo *t)
{
    assert_true(a->triangle_count <= 16);
    assert_int_equal(bake_arrays_adjacency_bound(a->triangle_count), 3 * a->triangle_count);
    assert_int_equal(bake_arrays_weld(a, 0, t->remap, NULL, &t->welded, NULL), BAKE_OK);
    t->adj = (bake_adjacency){0, t->verts, t->efirst, t->corners, t->cedge};
    assert_int_equal(bake_arrays_adjacency(a, t->remap, t->welded, NULL, &t->adj, NULL), BAKE_OK);
    assert_true(bake_arrays_fins_bound(t->adj.edge_count) >= t->adj.edge_count);
    assert_int_equal(bake_arrays_fins(a, t->remap, &t->adj, keep, t->edges, t->fins, &t->counts, NULL), BAKE_OK);
    /* every corner is listed under the edge corner_edge names, and the edge joins its ends */
    for (uint32_t e = 0; e < t->adj.edge_count; e++)
        for (uint32_t i = t->efirst[e]; i < t->efirst[e + 1]; i++) {
            uint32_t h = t->corners[i], tri = h / 3, k = h % 3;
            assert_int_equal(t->cedge[h], e);
            uint32_t p = t->remap[a->indices[3 * tri + k]], q = t->remap[a->indices[3 * tri + (k + 1) % 3]];
            assert_int_equal(p < q ? p : q, t->verts[2 * e]);
            assert_int_equal(p < q ? q : p, t->verts[2 * e + 1]);
        }
    /* a fin's ends are consecutive corners of its edge's first face, va on v0 */
    for (uint32_t i = 0; i < t->counts.fins; i++) {
        const bake_fin *f = &t->fins[i];
        const bake_edge_record *e = &t->edges[f->edge];
        assert_int_equal(t->remap[f->va], e->v0);
        assert_int_equal(t->remap[f->vb], e->v1);
        int found = 0;
        for (int k = 0; k < 3; k++) {
            uint32_t p = a->indices[3 * e->f0 + k], q = a->indices[3 * e->f0 + (k + 1) % 3];
            found |= (p == f->va && q == f->vb) || (p == f->vb && q == f->va);
        }
        assert_true(found);
    }
}

static void test_adjacency_euler(void **state)
{
    (void)state;
    vtx v[25];
    uint32_t idx[39];
    topo *t = calloc(1, sizeof *t);
    /* closed: V - E + F = 2 with V = 8, F = 12: E = 18, no border, a fin on each */
    make_cube(v, idx, 6);
    bake_arrays a = interleaved(v, 24, idx, 12);
    build_topology(&a, 0, t);
    assert_int_equal(t->welded, 8);
    assert_int_equal(t->adj.edge_count, 18);
    assert_int_equal(t->counts.boundary_edges, 0);
    assert_int_equal(t->counts.nonmanifold_edges, 0);
    assert_int_equal(t->counts.fins, 18);
    for (uint32_t e = 0; e < 18; e++)
        assert_int_not_equal(t->edges[e].f1, BAKE_ARRAYS_NO_FACE);
    /* open (the top face gone): a disc, V - E + F = 1 with V = 8, F = 10: E = 17, its rim of 4 a border */
    make_cube(v, idx, 6);
    memmove(&idx[6], &idx[12], 24 * sizeof *idx); /* drop face 1 (z = 1) */
    a.triangle_count = 10;
    build_topology(&a, 0, t);
    assert_int_equal(t->adj.edge_count, 17);
    assert_int_equal(t->counts.boundary_edges, 4);
    assert_int_equal(t->counts.fins, 17);
    uint32_t flagged = 0;
    for (uint32_t i = 0; i < t->counts.fins; i++)
        flagged += (t->fins[i].flags & BAKE_ARRAYS_FIN_BOUNDARY) != 0;
    assert_int_equal(flagged, 4);
    /* closed cube plus a flap on the edge of corners 0 and 1: that edge has three faces, the
     * flap adds two border edges: 20 edges; its fin only when kept */
    make_cube(v, idx, 6);
    v[24] = v[0];
    v[24].pos[0] = 0.5f;
    v[24].pos[1] = -1;
    v[24].pos[2] = 0;
    idx[36] = 8; /* corner 0 (face 2's first vertex) */
    idx[37] = 9; /* corner 1 */
    idx[38] = 24;
    a = interleaved(v, 25, idx, 13);
    build_topology(&a, 0, t);
    assert_int_equal(t->adj.edge_count, 20);
    assert_int_equal(t->counts.nonmanifold_edges, 1);
    assert_int_equal(t->counts.boundary_edges, 2);
    assert_int_equal(t->counts.fins, 19);
    build_topology(&a, 1, t);
    assert_int_equal(t->counts.fins, 20);
    /* a torus grid of 4 x 3 quads (remap given, no weld): V - E + F = 0, V = 12, F = 24: E = 36 */
    uint32_t tor[72], ident[12];
    for (uint32_t i = 0; i < 12; i++)
        ident[i] = i;
    for (uint32_t i = 0, n = 0; i < 4; i++)
        for (uint32_t j = 0; j < 3; j++) {
            uint32_t p = 3 * i + j, q = 3 * ((i + 1) % 4) + j, r = 3 * ((i + 1) % 4) + (j + 1) % 3,
                     s = 3 * i + (j + 1) % 3;
            const uint32_t tt[6] = {p, q, r, p, r, s};
            memcpy(&tor[n], tt, sizeof tt);
            n += 6;
        }
    bake_arrays ta = {.name = "torus", .vertex_count = 12, .triangle_count = 24, .indices = tor};
    uint32_t verts[144], ef[73], co[72], ce[72];
    bake_adjacency adj = {0, verts, ef, co, ce};
    assert_int_equal(bake_arrays_adjacency(&ta, ident, 12, NULL, &adj, NULL), BAKE_OK);
    assert_int_equal(adj.edge_count, 36);
    for (uint32_t e = 0; e < 36; e++)
        assert_int_equal(ef[e + 1] - ef[e], 2);
    /* an index out of range, and a remap past the welded count, are the data's fault */
    bake_error err = {0};
    tor[5] = 12;
    assert_int_equal(bake_arrays_adjacency(&ta, ident, 12, NULL, &adj, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "torus: adjacency: triangle 1"));
    tor[5] = 3;
    assert_int_equal(bake_arrays_adjacency(&ta, ident, 11, NULL, &adj, &err), BAKE_ERR_DATA);
    free(t);
}

/* ---- tangents ---- */

static void set_vtx(vtx *v, float x, float y, float u, float vv)
{
    memset(v, 0, sizeof *v);
    v->pos[0] = x;
    v->pos[1] = y;
    v->nrm[2] = 1;
    v->uv[0] = u;
    v->uv[1] = vv;
}

static void assert_frame(const float *t, float x, float y, float z, float w)
{
    assert_float_equal(t[0], x, 1e-5);
    assert_float_equal(t[1], y, 1e-5);
    assert_float_equal(t[2], z, 1e-5);
    assert_float_equal(t[3], w, 0);
}

static void test_tangents_quad(void **state)
{
    (void)state;
    /* The unit quad in the xy plane, normal +z, u = x, v = 1 - y (glTF's v down): the
     * tangent runs along +u = +x, and the bitangent w * cross(N, T) = w * (0, 1, 0) must
     * point up the image (-v = +y): w = +1. */
    vtx v[6];
    set_vtx(&v[0], 0, 0, 0, 1);
    set_vtx(&v[1], 1, 0, 1, 1);
    set_vtx(&v[2], 1, 1, 1, 0);
    set_vtx(&v[3], 0, 1, 0, 0);
    const uint32_t quad[6] = {0, 1, 2, 0, 2, 3};
    bake_arrays a = interleaved(v, 4, quad, 2);
    const size_t bound = bake_arrays_tangents_bound(4, 2);
    assert_int_equal(bound, 10);
    float tg[4 * 16];
    uint32_t out_idx[18], src[16], nv = 0;
    assert_int_equal(bake_arrays_tangents(&a, tg, out_idx, src, &nv, NULL), BAKE_OK);
    assert_int_equal(nv, 4);
    assert_memory_equal(out_idx, quad, sizeof quad);
    for (int i = 0; i < 4; i++)
        assert_frame(&tg[4 * i], 1, 0, 0, 1);
    /* Mirrored (u = 1 - x): T = -x, and cross(N, -x) = -y points down the image: w = -1. */
    for (int i = 0; i < 4; i++)
        v[i].uv[0] = 1 - v[i].uv[0];
    assert_int_equal(bake_arrays_tangents(&a, tg, out_idx, src, &nv, NULL), BAKE_OK);
    for (int i = 0; i < 4; i++)
        assert_frame(&tg[4 * i], -1, 0, 0, -1);
    /* Two quads mirrored about x = 1 (u = x, then u = 2 - x): the vertices on x = 1 carry
     * both frames and split; the first met (the left quad's) keep their number, the right
     * quad's corners get copies 6 (of 2) and 7 (of 3). */
    set_vtx(&v[0], 0, 0, 0, 1);
    set_vtx(&v[1], 0, 1, 0, 0);
    set_vtx(&v[2], 1, 0, 1, 1);
    set_vtx(&v[3], 1, 1, 1, 0);
    set_vtx(&v[4], 2, 0, 0, 1);
    set_vtx(&v[5], 2, 1, 0, 0);
    const uint32_t strip[12] = {0, 2, 3, 0, 3, 1, 2, 4, 5, 2, 5, 3};
    a = interleaved(v, 6, strip, 4);
    assert_int_equal(bake_arrays_tangents(&a, tg, out_idx, src, &nv, NULL), BAKE_OK);
    assert_int_equal(nv, 8);
    assert_int_equal(src[0], 2);
    assert_int_equal(src[1], 3);
    const uint32_t want[12] = {0, 2, 3, 0, 3, 1, 6, 4, 5, 6, 5, 7};
    assert_memory_equal(out_idx, want, sizeof want);
    for (int i = 0; i < 4; i++)
        assert_frame(&tg[4 * i], 1, 0, 0, 1);
    for (int i = 4; i < 8; i++)
        assert_frame(&tg[4 * i], -1, 0, 0, -1);
    /* without normals: refused, naming what is missing */
    bake_error err = {0};
    a.normals = NULL;
    assert_int_equal(bake_arrays_tangents(&a, tg, out_idx, src, &nv, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "normals"));
}

/* ---- fur UV layout ---- */

static double tri_uv_area(const float *c)
{
    return 0.5 * fabs((double)(c[2] - c[0]) * (c[5] - c[1]) - (double)(c[4] - c[0]) * (c[3] - c[1]));
}

static void test_fur_layout_two_squares(void **state)
{
    (void)state;
    /* Two separate squares, 1x1 and 2x2 in the world, whose UVs are two equal squares: two
     * UV islands, so two charts; one texel density over the surface makes the second
     * chart's UV area 4 times the first's, scale^2 times the world area each; the
     * gutter (4 texels at 256) keeps the charts and the border 1/64 apart. */
    vtx v[8];
    set_vtx(&v[0], 0, 0, 0.1f, 0.3f);
    set_vtx(&v[1], 1, 0, 0.3f, 0.3f);
    set_vtx(&v[2], 1, 1, 0.3f, 0.1f);
    set_vtx(&v[3], 0, 1, 0.1f, 0.1f);
    set_vtx(&v[4], 5, 0, 0.6f, 0.8f);
    set_vtx(&v[5], 7, 0, 0.8f, 0.8f);
    set_vtx(&v[6], 7, 2, 0.8f, 0.6f);
    set_vtx(&v[7], 5, 2, 0.6f, 0.6f);
    const uint32_t idx[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    bake_arrays a = interleaved(v, 8, idx, 4);
    topo *t = calloc(1, sizeof *t);
    build_topology(&a, 0, t);
    assert_int_equal(bake_arrays_fur_layout_bound(4), 24);
    float cuv[24];
    uint32_t chart[4];
    bake_fur_layout_desc d = {256, 4};
    bake_fur_layout_info info;
    bake_error err = {0};
    assert_int_equal(bake_arrays_fur_layout(&a, t->remap, t->welded, &t->adj, NULL, &d, cuv, chart, &info, &err),
                     BAKE_OK);
    assert_int_equal(info.chart_count, 2);
    assert_int_equal(info.charts_from_uv, 2);
    assert_int_equal(info.charts_grown, 0);
    assert_int_equal(chart[0], chart[1]);
    assert_int_equal(chart[2], chart[3]);
    assert_int_not_equal(chart[0], chart[2]);
    const double g = 4.0 / 256;
    for (int i = 0; i < 24; i++) {
        assert_true(cuv[i] >= g - 1e-6);
        assert_true(cuv[i] <= 1 - g + 1e-6);
    }
    double area_a = tri_uv_area(&cuv[0]) + tri_uv_area(&cuv[6]);
    double area_b = tri_uv_area(&cuv[12]) + tri_uv_area(&cuv[18]);
    assert_float_equal(area_b / area_a, 4.0, 1e-3);
    assert_float_equal(area_a, info.scale * info.scale * 1.0, 1e-4 * area_a);
    assert_float_equal(info.efficiency, area_a + area_b, 1e-6);
    /* the charts' boxes lie at least the gutter apart (along u or v) */
    float lo[2][2] = {{2, 2}, {2, 2}}, hi[2][2] = {{-1, -1}, {-1, -1}};
    for (int c = 0; c < 12; c++) {
        int s = c >= 6;
        for (int k = 0; k < 2; k++) {
            lo[s][k] = fminf(lo[s][k], cuv[2 * c + k]);
            hi[s][k] = fmaxf(hi[s][k], cuv[2 * c + k]);
        }
    }
    double gap = 0;
    for (int k = 0; k < 2; k++)
        gap = fmax(gap, fmax(lo[1][k] - hi[0][k], lo[0][k] - hi[1][k]));
    assert_true(gap >= g - 1e-6);
    /* without UVs every chart is grown from the surface */
    a.uvs = NULL;
    assert_int_equal(bake_arrays_fur_layout(&a, t->remap, t->welded, &t->adj, NULL, &d, cuv, chart, &info, &err),
                     BAKE_OK);
    assert_int_equal(info.charts_from_uv, 0);
    assert_true(info.charts_grown >= 2 && info.charts_grown == info.chart_count);
    free(t);
}

/* ---- hair-height map ---- */

/* Two world triangles of area 1/2 each whose UV triangles lie inside single texels of a
 * 16x16 map: texel (5, 9) and texel (12, 2) (x = u * 16, y = v * 16, rows from v = 0). */
static void hair_arrays(vtx v[6])
{
    set_vtx(&v[0], 0, 0, 5.2f / 16, 9.2f / 16);
    set_vtx(&v[1], 1, 0, 5.8f / 16, 9.2f / 16);
    set_vtx(&v[2], 1, 1, 5.2f / 16, 9.8f / 16);
    set_vtx(&v[3], 0, 0, 12.2f / 16, 2.2f / 16);
    set_vtx(&v[4], 1, 1, 12.8f / 16, 2.2f / 16);
    set_vtx(&v[5], 0, 1, 12.8f / 16, 2.8f / 16);
}

static void test_hair_map_known_texels(void **state)
{
    (void)state;
    vtx v[6];
    hair_arrays(v);
    const uint32_t idx[6] = {0, 1, 2, 3, 4, 5};
    bake_arrays a = interleaved(v, 6, idx, 2);
    /* density 8 on area 1/2: exactly 4 hairs per triangle (no fractional draw); radius far
     * below a texel: each hair marks its root's texel only. A length map of 128 around
     * texel (12, 2) (its bilinear taps all 128) and 255 elsewhere: R = 128 there, 255 at (5, 9). */
    uint8_t lmap[16 * 16 * 4];
    for (int y = 0; y < 16; y++)
        for (int x = 0; x < 16; x++) {
            uint8_t *p = &lmap[4 * (16 * y + x)];
            p[0] = p[1] = p[2] = (x >= 11 && x <= 13 && y >= 1 && y <= 3) ? 128 : 255;
            p[3] = 255;
        }
    bake_hair_desc d = {0};
    d.size = 16;
    d.density = 8;
    d.length = 1;
    d.radius = 1e-4;
    d.seed = 7;
    d.length_map = lmap;
    d.length_map_w = d.length_map_h = 16;
    assert_int_equal(bake_arrays_hair_map_bound(16), 2 * (256 + 64 + 16 + 4 + 1));
    assert_int_equal(bake_arrays_hair_map_bound(12), 0);
    bake_hair_plan plan;
    assert_int_equal(bake_arrays_hair_plan(&a, NULL, 0, &d, &plan, NULL), BAKE_OK);
    assert_int_equal(plan.size, 16);
    assert_float_equal(plan.expected_hairs, 8.0, 1e-9);
    const size_t bytes = bake_arrays_hair_map_bound(16);
    uint8_t *tex = malloc(bytes);
    bake_hair_info info;
    bake_error err = {0};
    assert_int_equal(bake_arrays_hair_map(&a, NULL, 0, &plan, tex, bytes, &info, &err), BAKE_OK);
    assert_int_equal(info.size, 16);
    assert_int_equal(info.levels, 5);
    assert_int_equal(info.hair_count, 8);
    for (int y = 0; y < 16; y++)
        for (int x = 0; x < 16; x++) {
            uint8_t r = tex[2 * (16 * y + x)];
            if (x == 5 && y == 9)
                assert_int_equal(r, 255);
            else if (x == 12 && y == 2)
                assert_int_equal(r, 128);
            else
                assert_int_equal(r, 0);
        }
    /* each coarser level: the winner of its four (taller, then nearer the axis: smaller G) */
    size_t at = 0;
    for (uint32_t s = 16; s > 1; s /= 2) {
        const uint8_t *src = tex + at, *dst = tex + at + 2 * (size_t)s * s;
        for (uint32_t y = 0; y < s / 2; y++)
            for (uint32_t x = 0; x < s / 2; x++) {
                uint32_t best = 0;
                for (int k = 0; k < 4; k++) {
                    const uint8_t *c = src + 2 * ((2 * y + (k >> 1)) * s + 2 * x + (k & 1));
                    uint32_t key = c[0] ? ((uint32_t)c[0] << 8) | (255u - c[1]) : 0;
                    best = key > best ? key : best;
                }
                const uint8_t *o = dst + 2 * (y * (s / 2) + x);
                assert_int_equal(o[0], best >> 8);
                if (best)
                    assert_int_equal(o[1], 255 - (best & 255));
            }
        at += 2 * (size_t)s * s;
    }
    /* the maps read through their own UVs: map UVs all at the 128 block: both texels 128 */
    float muv[6][3];
    for (int i = 0; i < 6; i++) {
        muv[i][0] = 12.5f / 16;
        muv[i][1] = 2.5f / 16;
        muv[i][2] = -1;
    }
    bake_hair_plan mplan;
    assert_int_equal(bake_arrays_hair_plan(&a, &muv[0][0], sizeof muv[0], &d, &mplan, NULL), BAKE_OK);
    assert_int_equal(bake_arrays_hair_map(&a, &muv[0][0], sizeof muv[0], &mplan, tex, bytes, &info, &err), BAKE_OK);
    assert_int_equal(tex[2 * (16 * 9 + 5)], 128);
    assert_int_equal(tex[2 * (16 * 2 + 12)], 128);
    /* too small a buffer is refused, with the size it needs */
    assert_int_equal(bake_arrays_hair_map(&a, NULL, 0, &plan, tex, bytes - 1, &info, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "682 bytes"));
    free(tex);
}

/* ---- validation ---- */

static void test_validate_bad_uvs(void **state)
{
    (void)state;
    /* Five separate triangles, CCW in the world: A, B share one UV triangle (overlap);
     * C lies one tile right of [0,1] (a whole-tile shift fixes it); D's UVs are collinear
     * (degenerate); E's UVs wind clockwise (flipped against the others). */
    vtx v[15];
    const float uvs[15][2] = {{0.1f, 0.1f}, {0.4f, 0.1f}, {0.1f, 0.4f}, {0.1f, 0.1f}, {0.4f, 0.1f},
                              {0.1f, 0.4f}, {1.6f, 0.6f}, {1.9f, 0.6f}, {1.6f, 0.9f}, {0.5f, 0.5f},
                              {0.6f, 0.6f}, {0.7f, 0.7f}, {0.6f, 0.1f}, {0.6f, 0.3f}, {0.9f, 0.1f}};
    uint32_t idx[15];
    for (int i = 0; i < 15; i++) {
        int t = i / 3, k = i % 3;
        set_vtx(&v[i], 2.0f * (float)t + (k == 1), (float)(k == 2), uvs[i][0], uvs[i][1]);
        idx[i] = (uint32_t)i;
    }
    v[13].nrm[1] = NAN; /* and one of E's normals is NaN: mesh.nonfinite, one value */
    bake_arrays a = interleaved(v, 15, idx, 5);
    bake_report *r = NULL;
    bake_error err = {0};
    assert_int_equal(bake_arrays_validate(&a, NULL, &r, &err), BAKE_OK);
    assert_true(r->failed);
    assert_string_equal(r->source, "hand-made");
    assert_int_equal(r->overlap_pairs, 1);
    const bake_finding *f = bake_report_finding(r, BAKE_CHECK_UV_OVERLAP);
    assert_non_null(f);
    assert_int_equal(f->severity, BAKE_SEVERITY_ERROR);
    assert_int_equal(r->fixable_islands, 1);
    assert_non_null(bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_FIXABLE));
    assert_null(bake_report_finding(r, BAKE_CHECK_UV_OUTSIDE_UNFIXABLE));
    assert_int_equal(r->degenerate_uv, 1);
    assert_int_equal(r->flipped, 1);
    assert_true(r->triangle_flags[0] & BAKE_TRI_OVERLAP);
    assert_true(r->triangle_flags[1] & BAKE_TRI_OVERLAP);
    assert_true(r->triangle_flags[2] & BAKE_TRI_OUTSIDE_FIXABLE);
    assert_true(r->triangle_flags[3] & BAKE_TRI_DEGENERATE_UV);
    assert_true(r->triangle_flags[4] & BAKE_TRI_FLIPPED);
    assert_int_equal(r->nonfinite_values, 1);
    assert_true(r->triangle_flags[4] & BAKE_TRI_NONFINITE);
    for (int t = 0; t < 4; t++)
        assert_false(r->triangle_flags[t] & BAKE_TRI_NONFINITE);
    assert_non_null(bake_report_finding(r, BAKE_CHECK_NONFINITE));
    /* topology of five loose triangles: 15 border edges, 5 components */
    assert_int_equal(r->edges, 15);
    assert_int_equal(r->boundary_edges, 15);
    assert_int_equal(r->components, 5);
    bake_report_free(r);
    /* no UVs: uv.missing, an error */
    a.uvs = NULL;
    assert_int_equal(bake_arrays_validate(&a, NULL, &r, &err), BAKE_OK);
    f = bake_report_finding(r, BAKE_CHECK_UV_MISSING);
    assert_non_null(f);
    assert_true(r->failed);
    bake_report_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_weld_cube),
        cmocka_unit_test(test_adjacency_euler),
        cmocka_unit_test(test_tangents_quad),
        cmocka_unit_test(test_fur_layout_two_squares),
        cmocka_unit_test(test_hair_map_known_texels),
        cmocka_unit_test(test_validate_bad_uvs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
