/* test_tangents.c — MikkTSpace tangent frames on meshes with known answers.
 *
 * The expectations come from geometry, not from our output: on a flat grid
 * the tangent is the direction in which u grows; on a sphere it is the
 * analytic d/dphi; w follows glTF (bitangent = w * cross(n, t) points up the
 * image, i.e. towards -v, because glTF's v runs down).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bake/bake.h"

#define PI 3.14159265358979323846

typedef enum uv_mode {
    UV_RIGHT_UP,   /* u = x / 8, v = 1 - y / 8: u right, image up = +y */
    UV_MIRROR_U,   /* u = 1 - x / 8: mirrored in u */
    UV_V_ALONG_Y,  /* v = y / 8: image up = -y (mirrored in v) */
    UV_MIRROR_SEAM /* u = |x| / 8: the left half mirrors the right one */
} uv_mode;

/* A flat grid in z = 0, normals +z, counter-clockwise from +z, x from x0 to
 * x0 + nx, y from 0 to ny, at integer positions (so UVs in 1/8 steps are exact). */
static bake_mesh *make_grid(int x0, uint32_t nx, uint32_t ny, uv_mode mode, int with_normals,
                            uint32_t uv_sets)
{
    uint32_t nv = (nx + 1) * (ny + 1), nt = 2 * nx * ny;
    bake_mesh *m = bake_mesh_create("test:grid", nv, nt, with_normals ? BAKE_MESH_NORMALS : 0,
                                    uv_sets, 1, 1, 0);
    assert_non_null(m);
    for (uint32_t j = 0; j <= ny; j++)
        for (uint32_t i = 0; i <= nx; i++) {
            uint32_t v = j * (nx + 1) + i;
            float x = (float)(x0 + (int)i), y = (float)j;
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = 0;
            if (with_normals) {
                m->normals[3 * v] = 0;
                m->normals[3 * v + 1] = 0;
                m->normals[3 * v + 2] = 1;
            }
            float u = x / 8, vv = 1 - y / 8;
            switch (mode) {
            case UV_RIGHT_UP: break;
            case UV_MIRROR_U: u = 1 - x / 8; break;
            case UV_V_ALONG_Y: vv = y / 8; break;
            case UV_MIRROR_SEAM: u = fabsf(x) / 8; break;
            }
            m->uv[0][2 * v] = u;
            m->uv[0][2 * v + 1] = vv;
            for (uint32_t s = 1; s < uv_sets; s++) { /* distinct per vertex, to see copies */
                m->uv[s][2 * v] = (float)v + 0.25f * (float)s;
                m->uv[s][2 * v + 1] = -(float)v;
            }
        }
    uint32_t *t = m->indices;
    for (uint32_t j = 0; j < ny; j++)
        for (uint32_t i = 0; i < nx; i++) {
            uint32_t a = j * (nx + 1) + i, b = a + 1, d = a + nx + 1, c = d + 1;
            t[0] = a, t[1] = b, t[2] = c;
            t[3] = a, t[4] = c, t[5] = d;
            t += 6;
        }
    m->primitives[0].triangle_count = nt;
    return m;
}

static void assert_tangent(const bake_mesh *m, uint32_t v, float x, float y, float z, float w)
{
    const float *t = &m->tangents[4 * v];
    if (fabsf(t[0] - x) > 1e-6f || fabsf(t[1] - y) > 1e-6f || fabsf(t[2] - z) > 1e-6f ||
        t[3] != w)
        fail_msg("vertex %u: tangent (%g %g %g %g), expected (%g %g %g %g)", v, t[0], t[1], t[2],
                 t[3], x, y, z, w);
}

static void check_flat_grid(uv_mode mode, float tx, float w)
{
    bake_mesh *m = make_grid(0, 8, 4, mode, 1, 1);
    uint32_t nv = m->vertex_count;
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_non_null(m->tangents);
    assert_int_equal(m->vertex_count, nv); /* nothing to split */
    for (uint32_t v = 0; v < m->vertex_count; v++)
        assert_tangent(m, v, tx, 0, 0, w);
    bake_mesh_free(m);
}

static void test_grid_right_up(void **state)
{
    (void)state;
    check_flat_grid(UV_RIGHT_UP, 1, 1);
}

static void test_grid_mirrored_u(void **state)
{
    (void)state;
    check_flat_grid(UV_MIRROR_U, -1, -1); /* t still along +u, which is -x now */
}

static void test_grid_v_along_y(void **state)
{
    (void)state;
    check_flat_grid(UV_V_ALONG_Y, 1, -1);
}

/* Smooth normals are generated when the mesh has none. */
static void test_grid_without_normals(void **state)
{
    (void)state;
    bake_mesh *m = make_grid(0, 4, 4, UV_RIGHT_UP, 0, 1);
    bake_error err;
    assert_null(m->normals);
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_non_null(m->normals);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        assert_true(m->normals[3 * v] == 0 && m->normals[3 * v + 1] == 0 &&
                    m->normals[3 * v + 2] == 1);
        assert_tangent(m, v, 1, 0, 0, 1);
    }
    bake_mesh_free(m);
}

/* Two halves share the seam column; the left half's UVs mirror the right's.
 * Exactly the seam vertices split: the left side gets copies with w = -1 (carrying every
 * attribute, skinning joints and weights included). */
static void check_mirror_seam(uint32_t n, uint32_t rows)
{
    bake_mesh *m = make_grid(-(int)n, 2 * n, rows, UV_MIRROR_SEAM, 1, 2);
    const uint32_t nv = m->vertex_count;
    uint32_t *old_idx = malloc(3 * sizeof *old_idx * m->triangle_count);
    memcpy(old_idx, m->indices, 3 * sizeof *old_idx * m->triangle_count);
    float *old_uv1 = malloc(2 * sizeof(float) * nv);
    memcpy(old_uv1, m->uv[1], 2 * sizeof(float) * nv);
    /* skinned: each vertex its own joints and weights, which a copy must carry */
    m->joints = malloc(4 * sizeof *m->joints * nv);
    m->weights = malloc(4 * sizeof *m->weights * nv);
    for (uint32_t v = 0; v < nv; v++)
        for (int k = 0; k < 4; k++) {
            m->joints[4 * v + k] = (uint16_t)(3 * v + (uint32_t)k);
            m->weights[4 * v + k] = (float)(v + 1) / (float)(k + 2);
        }
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, nv + rows + 1);
    uint32_t *copy_of = malloc((rows + 1) * sizeof *copy_of);
    assert_non_null(copy_of);
    memset(copy_of, 0xff, (rows + 1) * sizeof *copy_of);
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        /* the triangle's side: its centroid's x */
        float cx = 0;
        for (int k = 0; k < 3; k++)
            cx += m->positions[3 * m->indices[3 * t + k]];
        int left = cx < 0;
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->indices[3 * t + k], o = old_idx[3 * t + k];
            assert_tangent(m, v, left ? -1.0f : 1.0f, 0, 0, left ? -1.0f : 1.0f);
            if (v != o) {
                /* a copy: of a seam vertex, with all its attributes; one per seam vertex */
                assert_true(v >= nv);
                assert_true(m->positions[3 * o] == 0);
                if (copy_of[v - nv] == UINT32_MAX)
                    copy_of[v - nv] = o;
                assert_int_equal(copy_of[v - nv], o);
                assert_memory_equal(&m->positions[3 * v], &m->positions[3 * o], 3 * sizeof(float));
                assert_memory_equal(&m->normals[3 * v], &m->normals[3 * o], 3 * sizeof(float));
                assert_memory_equal(&m->uv[0][2 * v], &m->uv[0][2 * o], 2 * sizeof(float));
                assert_memory_equal(&m->uv[1][2 * v], &old_uv1[2 * o], 2 * sizeof(float));
                assert_memory_equal(&m->joints[4 * v], &m->joints[4 * o], 4 * sizeof *m->joints);
                assert_memory_equal(&m->weights[4 * v], &m->weights[4 * o], 4 * sizeof *m->weights);
            }
        }
    }
    for (uint32_t k = 0; k < rows + 1; k++) { /* every copy used, of distinct vertices */
        assert_true(copy_of[k] != UINT32_MAX);
        for (uint32_t l = 0; l < k && rows < 64; l++)
            assert_true(copy_of[k] != copy_of[l]);
    }
    if (rows >= 64) { /* distinct, without the square loop: seen once each */
        uint8_t *seen = calloc(nv, 1);
        assert_non_null(seen);
        for (uint32_t k = 0; k < rows + 1; k++) {
            assert_int_equal(seen[copy_of[k]], 0);
            seen[copy_of[k]] = 1;
        }
        free(seen);
    }
    free(copy_of);
    free(old_idx);
    free(old_uv1);
    bake_mesh_free(m);
}

static void test_mirror_seam_splits(void **state)
{
    (void)state;
    check_mirror_seam(4, 3);
}

/* The same at 66,560 triangles, past the size from which the groups are walked on two
 * threads (each half of the vertices on its own): the same answers. */
static void test_mirror_seam_splits_large(void **state)
{
    (void)state;
    check_mirror_seam(128, 130);
}

/* A column of triangles with zero UV area (u does not change across it):
 * they group with their neighbours and take their orientation, so nothing
 * splits and every vertex keeps (1,0,0,+1) (GROUP_WITH_ANY in the reference). */
static void test_zero_uv_area_groups_with_neighbours(void **state)
{
    (void)state;
    bake_mesh *m = make_grid(0, 4, 2, UV_RIGHT_UP, 1, 1);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float x = m->positions[3 * v];
        m->uv[0][2 * v] = x <= 1 ? x / 8 : (x - 1) / 8; /* column 2 repeats column 1's u */
    }
    uint32_t nv = m->vertex_count;
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, nv);
    for (uint32_t v = 0; v < nv; v++)
        assert_tangent(m, v, 1, 0, 0, 1);
    bake_mesh_free(m);
}

/* Degenerate triangles (two corners at one position): their corners copy the
 * frame of a good corner at the same (position, normal, uv), or get the
 * reference's default (1,0,0) w = -1 when there is none. */
static void test_degenerate_triangles(void **state)
{
    (void)state;
    bake_mesh *g = make_grid(0, 2, 2, UV_RIGHT_UP, 1, 1);
    /* 9 grid vertices + a twin of vertex 4 + three stacked lone vertices */
    bake_mesh *m = bake_mesh_create("test:degenerate", 13, g->triangle_count + 2,
                                    BAKE_MESH_NORMALS, 1, 1, 1, 0);
    memcpy(m->positions, g->positions, 9 * 3 * sizeof(float));
    memcpy(m->normals, g->normals, 9 * 3 * sizeof(float));
    memcpy(m->uv[0], g->uv[0], 9 * 2 * sizeof(float));
    memcpy(m->indices, g->indices, 3 * sizeof(uint32_t) * g->triangle_count);
    memcpy(&m->positions[3 * 9], &g->positions[3 * 4], 3 * sizeof(float));
    memcpy(&m->normals[3 * 9], &g->normals[3 * 4], 3 * sizeof(float));
    memcpy(&m->uv[0][2 * 9], &g->uv[0][2 * 4], 2 * sizeof(float));
    for (uint32_t v = 10; v < 13; v++) {
        m->positions[3 * v] = 5, m->positions[3 * v + 1] = 5, m->positions[3 * v + 2] = 0;
        m->normals[3 * v] = 0, m->normals[3 * v + 1] = 0, m->normals[3 * v + 2] = 1;
        m->uv[0][2 * v] = 0.5f + 0.1f * (float)(v - 10), m->uv[0][2 * v + 1] = 0.5f;
    }
    uint32_t *t = &m->indices[3 * g->triangle_count];
    t[0] = 9, t[1] = 4, t[2] = 5;   /* 9 sits on 4: degenerate, all corners have good twins */
    t[3] = 10, t[4] = 11, t[5] = 12; /* a point: no good corner anywhere */
    bake_mesh_free(g);
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, 13); /* the degenerate corners agree: no split */
    for (uint32_t v = 0; v < 10; v++)
        assert_tangent(m, v, 1, 0, 0, 1);
    for (uint32_t v = 10; v < 13; v++)
        assert_tangent(m, v, 1, 0, 0, -1);
    bake_mesh_free(m);
}

static bake_mesh *make_sphere(uint32_t segments)
{
    bake_primitive_desc d = {.kind = BAKE_PRIM_SPHERE, .segments = segments};
    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_primitive_generate(&d, &m, &err), BAKE_OK);
    return m;
}

/* dP/du and dP/dv of triangle t (glTF UVs), in double. */
static void triangle_derivatives(const bake_mesh *m, uint32_t t, double dpdu[3], double dpdv[3])
{
    const uint32_t *tri = &m->indices[3 * t];
    const float *p0 = &m->positions[3 * tri[0]], *p1 = &m->positions[3 * tri[1]],
                *p2 = &m->positions[3 * tri[2]];
    const float *t0 = &m->uv[0][2 * tri[0]], *t1 = &m->uv[0][2 * tri[1]],
                *t2 = &m->uv[0][2 * tri[2]];
    double du1 = t1[0] - t0[0], dv1 = t1[1] - t0[1], du2 = t2[0] - t0[0], dv2 = t2[1] - t0[1];
    double det = du1 * dv2 - du2 * dv1;
    for (int k = 0; k < 3; k++) {
        double e1 = p1[k] - p0[k], e2 = p2[k] - p0[k];
        dpdu[k] = (e1 * dv2 - e2 * dv1) / det;
        dpdv[k] = (-e1 * du2 + e2 * du1) / det;
    }
}

static double angle_deg(const double a[3], const double b[3])
{
    double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2],
           cz = a[0] * b[1] - a[1] * b[0];
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) *
           180 / PI;
}

/* Unit tangents orthogonal to the normals, along +u of every adjacent
 * triangle, w from the geometry: returns how many vertices have w = +1. */
static uint32_t check_frames_geometric(const bake_mesh *m)
{
    uint32_t plus = 0;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const float *t = &m->tangents[4 * v], *n = &m->normals[3 * v];
        double len = sqrt((double)t[0] * t[0] + (double)t[1] * t[1] + (double)t[2] * t[2]);
        assert_true(fabs(len - 1) < 1e-5);
        assert_true(fabs((double)t[0] * n[0] + (double)t[1] * n[1] + (double)t[2] * n[2]) < 1e-4);
        assert_true(t[3] == 1.0f || t[3] == -1.0f);
        plus += t[3] == 1.0f;
    }
    for (uint32_t tr = 0; tr < m->triangle_count; tr++) {
        double dpdu[3], dpdv[3];
        triangle_derivatives(m, tr, dpdu, dpdv);
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->indices[3 * tr + k];
            const float *t = &m->tangents[4 * v], *n = &m->normals[3 * v];
            assert_true(t[0] * dpdu[0] + t[1] * dpdu[1] + t[2] * dpdu[2] > 0);
            double b[3] = {(double)n[1] * t[2] - (double)n[2] * t[1],
                           (double)n[2] * t[0] - (double)n[0] * t[2],
                           (double)n[0] * t[1] - (double)n[1] * t[0]};
            double up = -(b[0] * dpdv[0] + b[1] * dpdv[1] + b[2] * dpdv[2]); /* image up = -v */
            assert_true((up > 0 ? 1.0f : -1.0f) == t[3]);
        }
    }
    return plus;
}

/* On the generated sphere: unit tangents, orthogonal to the normals, along +u,
 * w from the geometry (all +1: the layout is not mirrored seen from outside),
 * close to the analytic d/dphi, and no vertex split. */
static void test_sphere(void **state)
{
    (void)state;
    bake_mesh *m = make_sphere(64);
    const uint32_t nv = m->vertex_count;
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, nv);
    /* Away from the UV seam a vertex's fan is symmetric in u and the chords'
     * tilt cancels; on the seam (u = 0 or 1) only one side exists, so the
     * tangent follows the chord to the next column: pi / segments off. */
    double worst_analytic = 0, worst_seam = 0;
    for (uint32_t v = 0; v < nv; v++) {
        const float *t = &m->tangents[4 * v], *p = &m->positions[3 * v];
        if (fabsf(p[1]) < 0.999f) { /* not a pole: the analytic tangent exists */
            double phi = atan2(-(double)p[2], p[0]);
            double want[3] = {-sin(phi), 0, -cos(phi)}, got[3] = {t[0], t[1], t[2]};
            double a = angle_deg(want, got);
            float u = m->uv[0][2 * v];
            double *worst = (u == 0 || u == 1) ? &worst_seam : &worst_analytic;
            if (a > *worst)
                *worst = a;
        }
    }
    print_message("sphere 64: worst angle to the analytic tangent %.4f deg (%.4f on the seam)\n",
                  worst_analytic, worst_seam);
    assert_true(worst_analytic < 0.05);
    assert_true(worst_seam < 180.0 / 64 + 0.05);
    assert_int_equal(check_frames_geometric(m), nv); /* and all w = +1 */
    bake_mesh_free(m);
}

static void test_torus(void **state)
{
    (void)state;
    bake_primitive_desc d = {.kind = BAKE_PRIM_TORUS, .segments = 48};
    bake_mesh *m = NULL;
    bake_error err;
    assert_int_equal(bake_primitive_generate(&d, &m, &err), BAKE_OK);
    uint32_t nv = m->vertex_count;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    assert_int_equal(m->vertex_count, nv);
    uint32_t plus = check_frames_geometric(m);
    assert_true(plus == 0 || plus == nv); /* one handedness: the layout has no mirror */
    bake_mesh_free(m);
}

/* Non-manifold input (three triangles on one edge, two fans meeting at a
 * vertex) and NaN coordinates: no crash, every frame finite where the input is. */
static void test_odd_topology(void **state)
{
    (void)state;
    bake_mesh *m = bake_mesh_create("test:odd", 8, 5, BAKE_MESH_NORMALS, 1, 1, 1, 0);
    const float p[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1},
                           {-1, 0, 0}, {-1, -1, 0}, {2, 2, 0}};
    for (uint32_t v = 0; v < 8; v++) {
        memcpy(&m->positions[3 * v], p[v], sizeof p[v]);
        m->normals[3 * v] = 0, m->normals[3 * v + 1] = 0, m->normals[3 * v + 2] = 1;
        m->uv[0][2 * v] = p[v][0] * 0.25f + 0.5f;
        m->uv[0][2 * v + 1] = 0.5f - p[v][1] * 0.25f;
    }
    m->positions[3 * 7] = NAN;
    const uint32_t idx[15] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 5, 6, 5, 7, 6};
    memcpy(m->indices, idx, sizeof idx);
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const float *t = &m->tangents[4 * v];
        assert_true(t[3] == 1.0f || t[3] == -1.0f);
        if (v < 7 && m->positions[3 * v] == m->positions[3 * v]) {
            /* vertices 0, 5 and 6 touch the NaN triangle; their other triangles are fine */
            assert_true(isfinite(t[0]) && isfinite(t[1]) && isfinite(t[2]));
        }
    }
    bake_mesh_free(m);
}

/* Corners with identical attributes are one vertex to MikkTSpace: the sphere
 * with every corner its own vertex gets the same per-corner tangents. */
static void test_unindexed_matches_indexed(void **state)
{
    (void)state;
    bake_mesh *a = make_sphere(32);
    const uint32_t nc = 3 * a->triangle_count;
    bake_mesh *b = bake_mesh_create("test:unindexed", nc, a->triangle_count, BAKE_MESH_NORMALS, 1,
                                    1, 1, 0);
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = a->indices[c];
        memcpy(&b->positions[3 * c], &a->positions[3 * v], 3 * sizeof(float));
        memcpy(&b->normals[3 * c], &a->normals[3 * v], 3 * sizeof(float));
        memcpy(&b->uv[0][2 * c], &a->uv[0][2 * v], 2 * sizeof(float));
        b->indices[c] = c;
    }
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(a, 0, &err), BAKE_OK);
    assert_int_equal(bake_mesh_generate_tangents(b, 0, &err), BAKE_OK);
    assert_int_equal(b->vertex_count, nc);
    for (uint32_t c = 0; c < nc; c++)
        assert_memory_equal(&a->tangents[4 * a->indices[c]], &b->tangents[4 * c], 4 * sizeof(float));
    bake_mesh_free(a);
    bake_mesh_free(b);
}

/* Generated normals on the sphere: smooth across the UV seam and at the poles
 * (the seam's and poles' split vertices share a position). They are what the
 * method says (normals.c: face cross products, area-weighted, summed over the
 * vertices at one position, normalised), computed here again in double: equal
 * within 1e-4 deg (float storage of a unit vector rounds each component by
 * 2^-24, 1e-5 deg). Area weighting tilts the normals of the rings next to the
 * poles (a pole triangle is smaller than a quad) away from the analytic ones,
 * by less than a face spans (pi / rings). */
static void test_sphere_generated_normals(void **state)
{
    (void)state;
    bake_mesh *m = make_sphere(64);
    bake_free(m->normals);
    m->normals = NULL;
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_OK);
    const uint32_t V = m->vertex_count;
    uint32_t *rep = malloc(sizeof *rep * V);
    double *acc = calloc(3 * (size_t)V, sizeof *acc);
    for (uint32_t v = 0; v < V; v++) {
        rep[v] = v;
        for (uint32_t u = 0; u < v; u++)
            if (memcmp(&m->positions[3 * u], &m->positions[3 * v], 12) == 0) {
                rep[v] = rep[u];
                break;
            }
    }
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *a = &m->positions[3 * m->indices[3 * t]], *b = &m->positions[3 * m->indices[3 * t + 1]],
                    *c = &m->positions[3 * m->indices[3 * t + 2]];
        double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
        double e2[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++)
            for (int c2 = 0; c2 < 3; c2++)
                acc[3 * (size_t)rep[m->indices[3 * t + k]] + c2] += n[c2];
    }
    double worst = 0, worst_method = 0;
    for (uint32_t v = 0; v < V; v++) {
        double want[3] = {m->positions[3 * v], m->positions[3 * v + 1], m->positions[3 * v + 2]};
        double got[3] = {m->normals[3 * v], m->normals[3 * v + 1], m->normals[3 * v + 2]};
        const double *mine = &acc[3 * (size_t)rep[v]];
        double a = angle_deg(want, got), b = angle_deg(mine, got);
        worst = a > worst ? a : worst;
        worst_method = b > worst_method ? b : worst_method;
        assert_true(fabs(sqrt(got[0] * got[0] + got[1] * got[1] + got[2] * got[2]) - 1) < 1e-5);
    }
    print_message("sphere 64: generated normals within %.2g deg of area weighting done here, worst "
                  "%.4f deg from analytic (a face spans %.2f)\n", worst_method, worst, 180.0 / 32);
    assert_true(worst_method < 1e-4);
    assert_true(worst < 180.0 / 32);
    free(rep);
    free(acc);
    bake_mesh_free(m);
}

static void test_deterministic(void **state)
{
    (void)state;
    bake_mesh *a = make_grid(-4, 8, 3, UV_MIRROR_SEAM, 1, 1), *b = make_grid(-4, 8, 3, UV_MIRROR_SEAM, 1, 1);
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(a, 0, &err), BAKE_OK);
    assert_int_equal(bake_mesh_generate_tangents(b, 0, &err), BAKE_OK);
    assert_int_equal(a->vertex_count, b->vertex_count);
    assert_memory_equal(a->tangents, b->tangents, 4 * sizeof(float) * a->vertex_count);
    assert_memory_equal(a->indices, b->indices, 3 * sizeof(uint32_t) * a->triangle_count);
    /* running again on the split mesh changes nothing */
    uint32_t nv = a->vertex_count;
    assert_int_equal(bake_mesh_generate_tangents(a, 0, &err), BAKE_OK);
    assert_int_equal(a->vertex_count, nv);
    assert_memory_equal(a->tangents, b->tangents, 4 * sizeof(float) * nv);
    bake_mesh_free(a);
    bake_mesh_free(b);
}

static void test_errors(void **state)
{
    (void)state;
    bake_mesh *m = make_grid(0, 2, 2, UV_RIGHT_UP, 1, 1);
    bake_error err;
    assert_int_equal(bake_mesh_generate_tangents(m, 1, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "test:grid"));
    assert_non_null(strstr(err.message, "UV set 1"));
    m->indices[4] = 99;
    assert_int_equal(bake_mesh_generate_tangents(m, 0, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "triangle 1"));
    assert_non_null(strstr(err.message, "99"));
    assert_null(m->tangents);
    assert_int_equal(m->vertex_count, 9);
    assert_int_equal(bake_mesh_generate_tangents(NULL, 0, &err), BAKE_ERR_ARGUMENT);
    bake_mesh_free(m);
}

static void test_compare(void **state)
{
    (void)state;
    const float a[] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 0, 0, 2, 1};
    const float b[] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 1};
    double mean = -1, max = -1;
    /* v0: 0; v1: 90 deg; v2, v3: a zero tangent, skipped; v4: 180 deg (unnormalised input) */
    assert_int_equal(bake_tangents_compare(a, b, 5, &mean, &max), 3);
    assert_true(fabs(mean - PI / 2) < 1e-9);
    assert_true(fabs(max - PI) < 1e-9);
    assert_int_equal(bake_tangents_compare(a, b, 0, &mean, &max), 0);
    assert_true(mean == 0 && max == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_right_up),
        cmocka_unit_test(test_grid_mirrored_u),
        cmocka_unit_test(test_grid_v_along_y),
        cmocka_unit_test(test_grid_without_normals),
        cmocka_unit_test(test_mirror_seam_splits),
        cmocka_unit_test(test_mirror_seam_splits_large),
        cmocka_unit_test(test_zero_uv_area_groups_with_neighbours),
        cmocka_unit_test(test_degenerate_triangles),
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_odd_topology),
        cmocka_unit_test(test_unindexed_matches_indexed),
        cmocka_unit_test(test_sphere_generated_normals),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_compare),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
