/* test_mesh_synthetic.c — files the test writes itself: concave polygons,
 * a non-manifold edge, OBJ materials with a map_Kd image, OFF and PLY cases,
 * and malformed files that must fail with a clear error naming the file. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bake/bake.h"

#define PI_ 3.14159265358979323846

typedef struct fixture {
    char dir[256];
    char *files[64];
    int nfiles;
} fixture;

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    snprintf(fx->dir, sizeof fx->dir, "%s/furbake-import-XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(fx->dir))
        return -1;
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < fx->nfiles; i++) {
        unlink(fx->files[i]);
        free(fx->files[i]);
    }
    rmdir(fx->dir);
    free(fx);
    return 0;
}

/* Writes n bytes to dir/name; returns the path (owned by the fixture). */
static const char *put(fixture *fx, const char *name, const void *data, size_t n)
{
    char *path = malloc(strlen(fx->dir) + strlen(name) + 2);
    sprintf(path, "%s/%s", fx->dir, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
    assert_true(fx->nfiles < 64);
    fx->files[fx->nfiles++] = path;
    return path;
}

static const char *put_text(fixture *fx, const char *name, const char *text)
{
    return put(fx, name, text, strlen(text));
}

static bake_mesh *import_ok(const char *path)
{
    bake_mesh *m = NULL;
    bake_error e = {0};
    bake_result r = bake_import(path, NULL, &m, &e);
    if (r != BAKE_OK)
        fail_msg("%s: %s: %s", path, bake_result_name(r), e.message);
    return m;
}

/* Expects failure with code want (or any failure when want is BAKE_OK) and a
 * message naming the file and containing each of the given words. */
static void import_fails(const char *path, bake_result want, const char *w1, const char *w2)
{
    static bake_mesh sentinel;
    bake_mesh *m = &sentinel; /* must be set to NULL */
    bake_error e = {0};
    bake_result r = bake_import(path, NULL, &m, &e);
    printf("  %s -> %s: %s\n", strrchr(path, '/') + 1, bake_result_name(r), e.message);
    assert_int_not_equal(r, BAKE_OK);
    assert_null(m);
    if (want != BAKE_OK)
        assert_int_equal(r, want);
    assert_int_equal(e.code, r);
    assert_non_null(strstr(e.message, strrchr(path, '/') + 1));
    if (w1)
        assert_non_null(strstr(e.message, w1));
    if (w2)
        assert_non_null(strstr(e.message, w2));
}

/* ---- concave polygons ---------------------------------------------------- */

/* A fixed rotation (about x by 30 degrees, then about z by 20) and offset:
 * polygons are not in a coordinate plane. */
static void place(const double p2[2], double out[3])
{
    const double ax = 30 * PI_ / 180, az = 20 * PI_ / 180;
    double x = p2[0], y = p2[1] * cos(ax), z = p2[1] * sin(ax);
    out[0] = x * cos(az) - y * sin(az) + 0.5;
    out[1] = x * sin(az) + y * cos(az) - 1.25;
    out[2] = z + 3.0;
}

static void unplace(const double p[3], double out2[2])
{
    const double ax = 30 * PI_ / 180, az = 20 * PI_ / 180;
    double x0 = p[0] - 0.5, y0 = p[1] + 1.25, z = p[2] - 3.0;
    double x = x0 * cos(az) + y0 * sin(az), y = -x0 * sin(az) + y0 * cos(az);
    out2[0] = x;
    out2[1] = y * cos(ax) + z * sin(ax);
}

/* Crossing-number point-in-polygon (the test's own, in 2D). */
static int inside(const double (*poly)[2], int n, const double q[2])
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++)
        if ((poly[i][1] > q[1]) != (poly[j][1] > q[1]) &&
            q[0] < (poly[j][0] - poly[i][0]) * (q[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                       poly[i][0])
            in = !in;
    return in;
}

/* Writes the polygon (2D, counter-clockwise) placed in 3D as one OBJ face
 * starting at corner `start`, imports it, and checks: n - 2 triangles, all
 * facing the polygon's way, inside it, with total area = the polygon's. */
static void check_polygon(fixture *fx, const char *name, const double (*poly)[2], int n, int start)
{
    char text[4096];
    size_t at = 0;
    for (int i = 0; i < n; i++) {
        double p[3];
        place(poly[i], p);
        at += (size_t)snprintf(text + at, sizeof text - at, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    at += (size_t)snprintf(text + at, sizeof text - at, "f");
    for (int i = 0; i < n; i++)
        at += (size_t)snprintf(text + at, sizeof text - at, " %d", (start + i) % n + 1);
    snprintf(text + at, sizeof text - at, "\n");
    bake_mesh *m = import_ok(put_text(fx, name, text));

    double area = 0; /* shoelace */
    for (int i = 0; i < n; i++)
        area += poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1];
    area /= 2;
    double o[3], ex[3], ey[3], up[3];
    const double z0[2] = {0, 0}, x1[2] = {1, 0}, y1[2] = {0, 1};
    place(z0, o), place(x1, ex), place(y1, ey);
    for (int k = 0; k < 3; k++)
        ex[k] -= o[k], ey[k] -= o[k];
    up[0] = ex[1] * ey[2] - ex[2] * ey[1];
    up[1] = ex[2] * ey[0] - ex[0] * ey[2];
    up[2] = ex[0] * ey[1] - ex[1] * ey[0];

    assert_int_equal(m->triangle_count, (uint32_t)(n - 2));
    assert_int_equal(m->source_vertex_count, (uint64_t)n);
    double sum = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        double p[3][3], c[3] = {0, 0, 0};
        for (int v = 0; v < 3; v++)
            for (int k = 0; k < 3; k++) {
                p[v][k] = m->positions[3 * m->indices[3 * t + (uint32_t)v] + (uint32_t)k];
                c[k] += p[v][k] / 3;
            }
        double u[3], w[3], cr[3];
        for (int k = 0; k < 3; k++)
            u[k] = p[1][k] - p[0][k], w[k] = p[2][k] - p[0][k];
        cr[0] = u[1] * w[2] - u[2] * w[1];
        cr[1] = u[2] * w[0] - u[0] * w[2];
        cr[2] = u[0] * w[1] - u[1] * w[0];
        double facing = cr[0] * up[0] + cr[1] * up[1] + cr[2] * up[2];
        assert_true(facing > 1e-9); /* same winding as the polygon, not degenerate */
        sum += 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        double c2[2];
        unplace(c, c2);
        assert_true(inside(poly, n, c2));
    }
    assert_float_equal(sum, area, 1e-5);
    bake_mesh_free(m);
}

/* 3. an L-shaped hexagon (area 3), listed from a corner a fan would get wrong */
static void test_concave_l(void **state)
{
    static const double L[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    check_polygon(*state, "l_from_0.obj", L, 6, 0);
    check_polygon(*state, "l_from_2.obj", L, 6, 2); /* fan from (2,1) would leave the L */
    check_polygon(*state, "l_from_3.obj", L, 6, 3); /* starts at the reflex corner */
}

/* a four-pointed star (8 corners, 4 reflex) and a comb (many reflex corners) */
static void test_concave_star_comb(void **state)
{
    double star[8][2];
    for (int i = 0; i < 8; i++) {
        double a = i * PI_ / 4, r = (i % 2) ? 0.6 : 2.0;
        star[i][0] = r * cos(a);
        star[i][1] = r * sin(a);
    }
    check_polygon(*state, "star.obj", (const double(*)[2])star, 8, 1);
    static const double comb[12][2] = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1},
                                       {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    check_polygon(*state, "comb.obj", comb, 12, 5);
}

/* ---- topology kept ------------------------------------------------------- */

/* Three triangles on one edge (a non-manifold edge). OpenMesh's ImporterT would
 * give the third face copies of its vertices; the file's topology must stay. */
static void test_nonmanifold_edge(void **state)
{
    const char *path = put_text(*state, "fan3.obj",
                                "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\n"
                                "f 1 2 3\nf 2 1 4\nf 1 2 5\n");
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->source_vertex_count, 5);
    assert_int_equal(m->vertex_count, 5);
    assert_int_equal(m->triangle_count, 3);
    int64_t ia = -1, ib = -1;
    for (uint32_t t = 0; t < 3; t++) {
        int found_a = 0, found_b = 0;
        for (int c = 0; c < 3; c++) {
            uint32_t i = m->indices[3 * t + (uint32_t)c];
            const float *p = &m->positions[3 * i];
            if (p[0] == 0 && p[1] == 0 && p[2] == 0) {
                if (ia < 0)
                    ia = i;
                assert_int_equal(i, ia);
                found_a = 1;
            }
            if (p[0] == 1 && p[1] == 0 && p[2] == 0) {
                if (ib < 0)
                    ib = i;
                assert_int_equal(i, ib);
                found_b = 1;
            }
        }
        assert_true(found_a && found_b);
    }
    bake_mesh_free(m);

    /* the same as PLY (its reader goes through the same bridge), plus a
     * bow-tie: two triangles meeting only at vertex 0 (a complex vertex) */
    path = put_text(*state, "fan3.ply",
                    "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 5\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n-1 1 0\n-1 -1 0\n"
                    "3 0 1 2\n3 1 0 3\n3 0 1 4\n3 0 5 6\n3 0 6 5\n");
    m = import_ok(path);
    assert_int_equal(m->vertex_count, 7);
    assert_int_equal(m->triangle_count, 5);
    static const uint32_t want[15] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 5, 6, 0, 6, 5};
    for (int i = 0; i < 15; i++) {
        const float *p = &m->positions[3 * m->indices[i]];
        static const float v[7][3] = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0},
                                      {0.5f, 0, 1}, {-1, 1, 0}, {-1, -1, 0}};
        assert_memory_equal(p, v[want[i]], sizeof v[0]);
    }
    bake_mesh_free(m);
}

/* ---- OBJ materials -------------------------------------------------------- */

static void test_obj_materials(void **state)
{
    fixture *fx = *state;
    uint8_t px[4 * 2 * 4];
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 4; x++) {
            uint8_t *p = &px[4 * (y * 4 + x)];
            p[0] = (uint8_t)(x * 60), p[1] = (uint8_t)(y * 100), p[2] = 7, p[3] = 255;
        }
    char png[512];
    snprintf(png, sizeof png, "%s/tex.png", fx->dir);
    bake_error e = {0};
    assert_int_equal(bake_image_write_png(png, 4, 2, px, &e), BAKE_OK);
    fx->files[fx->nfiles++] = strdup(png);
    put_text(fx, "m.mtl",
             "# materials\nnewmtl fur\nKd 0.5 0.25 1.0\nmap_Kd tex.png\n\n"
             "newmtl plain\nKd 0.1 0.2 0.3\nd 0.5\n"
             "newmtl ghost\nmap_Kd -s 1 1 1 missing.png\n");
    const char *obj = put_text(fx, "mat.obj",
                               "mtllib m.mtl\n"
                               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 2 1 0\n"
                               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                               "usemtl plain\nf 5/1 6/2 7/3\n"
                               "usemtl fur\nf 1/1 2/2 3/3 4/4\n"
                               "usemtl ghost\nf 5/1 7/3 6/2\n"
                               "usemtl fur\nf 1/1 3/3 2/2\n");
    bake_mesh *m = import_ok(obj);
    assert_int_equal(m->triangle_count, 5);
    assert_int_equal(m->material_count, 3);
    assert_string_equal(m->materials[0].name, "fur");
    assert_string_equal(m->materials[1].name, "plain");
    assert_string_equal(m->materials[2].name, "ghost");
    /* groups in order of first use: plain, fur (3 triangles, two usemtl runs), ghost */
    assert_int_equal(m->primitive_count, 3);
    static const int32_t mat[3] = {1, 0, 2};
    static const uint32_t tris[3] = {1, 3, 1};
    uint32_t first = 0;
    for (int g = 0; g < 3; g++) {
        assert_int_equal(m->primitives[g].material, mat[g]);
        assert_int_equal(m->primitives[g].triangle_count, tris[g]);
        assert_int_equal(m->primitives[g].first_triangle, first);
        for (uint32_t t = first; t < first + tris[g]; t++)
            assert_int_equal(m->triangle_primitive[t], (uint32_t)g);
        first += tris[g];
    }
    const bake_material *fur = &m->materials[0], *plain = &m->materials[1], *ghost = &m->materials[2];
    assert_float_equal(fur->base_color[1], 0.25, 1e-6);
    assert_float_equal(plain->base_color[2], 0.3, 1e-6);
    assert_float_equal(plain->base_color[3], 0.5, 1e-6);
    assert_int_equal(plain->base_color_image, -1);
    assert_int_equal(m->image_count, 2);
    assert_true(fur->base_color_image >= 0 && ghost->base_color_image >= 0);
    const bake_image *img = &m->images[fur->base_color_image];
    assert_string_equal(img->uri, "tex.png");
    assert_int_equal(img->width, 4);
    assert_int_equal(img->height, 2);
    assert_non_null(img->rgba);
    const uint8_t *p = &img->rgba[4 * (1 * 4 + 3)]; /* x 3, y 1 */
    assert_int_equal(p[0], 180);
    assert_int_equal(p[1], 100);
    assert_int_equal(p[2], 7);
    assert_int_equal(p[3], 255);
    const bake_image *missing = &m->images[ghost->base_color_image];
    assert_string_equal(missing->uri, "missing.png");
    assert_int_equal(missing->width, 0);
    assert_null(missing->rgba);
    bake_mesh_free(m);

    bake_import_desc skip = {.skip_images = 1};
    assert_int_equal(bake_import(obj, &skip, &m, &e), BAKE_OK);
    assert_int_equal(m->images[m->materials[0].base_color_image].width, 0);
    assert_string_equal(m->images[m->materials[0].base_color_image].uri, "tex.png");
    bake_mesh_free(m);
}

/* ---- OFF, PLY per-face texcoords, OBJ details ---------------------------- */

static void test_off_polygons(void **state)
{
    const char *path = put_text(*state, "mixed.off",
                                "OFF\n# a quad, a triangle and a pentagon\n9 3 0\n"
                                "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0 0\n3 1 0\n2.5 1.5 0\n2 1 0\n"
                                "4 0 1 2 3\n3 1 4 8\n5 4 5 6 7 8\n");
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->triangle_count, 2 + 1 + 3);
    assert_int_equal(m->source_vertex_count, 9);
    assert_int_equal(m->vertex_count, 9);
    bake_mesh_free(m);
    /* NOFF: a normal per vertex */
    m = import_ok(put_text(*state, "normals.off",
                           "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0.6 0 0.8\n3 0 1 2\n"));
    assert_non_null(m->normals);
    for (int c = 0; c < 3; c++) {
        uint32_t v = m->indices[c];
        float want = m->positions[3 * v + 1] == 1 ? 0.8f : 1.0f;
        assert_float_equal(m->normals[3 * v + 2], want, 1e-6);
    }
    bake_mesh_free(m);
    import_fails(put_text(*state, "bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                 BAKE_ERR_DATA, "face 0", "vertex index 7");
}

static void test_ply_face_texcoords(void **state)
{
    const char *path = put_text(*state, "quad_uv.ply",
                                "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 1\n"
                                "property list uchar int vertex_indices\n"
                                "property list uchar float texcoord\nend_header\n"
                                "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 8 0.1 0.2 0.9 0.2 0.9 0.8 0.1 0.8\n");
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->triangle_count, 2);
    assert_int_equal(m->uv_set_count, 1);
    for (int i = 0; i < 6; i++) {
        uint32_t v = m->indices[i];
        float x = m->positions[3 * v], y = m->positions[3 * v + 1];
        /* corner k of the quad sits at position k and has texcoord k */
        assert_float_equal(m->uv[0][2 * v], x > 0.5f ? 0.9f : 0.1f, 1e-6);
        assert_float_equal(m->uv[0][2 * v + 1], 1.0f - (y > 0.5f ? 0.8f : 0.2f), 1e-6);
    }
    bake_mesh_free(m);
}

static void test_obj_negative_indices_and_normals(void **state)
{
    const char *path = put_text(*state, "neg.obj",
                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\n"
                                "f -3//1 -2//1 -1//1\nf 1//2 3//2 2//2\n");
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->triangle_count, 2);
    assert_non_null(m->normals);
    assert_int_equal(m->vertex_count, 6); /* each position with two normals */
    for (int c = 0; c < 3; c++) {
        assert_float_equal(m->normals[3 * m->indices[c] + 2], 1, 0);
        assert_float_equal(m->normals[3 * m->indices[3 + c] + 2], -1, 0);
    }
    bake_mesh_free(m);
}

/* ---- malformed files ------------------------------------------------------ */

static void test_malformed(void **state)
{
    fixture *fx = *state;
    import_fails(put_text(fx, "bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 40\n"),
                 BAKE_ERR_DATA, "face 1", "vertex index 40");
    import_fails(put_text(fx, "uv_missing.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nf 1/1 2/2 3\n"),
                 BAKE_ERR_DATA, "face 0", "texture coordinates");
    import_fails(put_text(fx, "bad_index.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                 BAKE_ERR_DATA, "face 0", "vertex index 3");
    import_fails(put_text(fx, "short.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 2\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 BAKE_ERR_FORMAT, "truncated", NULL);
    import_fails(put_text(fx, "words.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
                 BAKE_ERR_FORMAT, NULL, NULL);

    import_fails(put_text(fx, "short.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 BAKE_ERR_FORMAT, "face 1", NULL);
    import_fails(put_text(fx, "huge.off", "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 BAKE_ERR_FORMAT, "4000000000 faces", NULL);
    import_fails(put_text(fx, "short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n400000 0 1 2\n"),
                 BAKE_ERR_FORMAT, "face 0", NULL);

    /* binary PLY: 4 vertices, 2 triangles; then cut inside the faces */
    char bin[512];
    const char *hdr = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 2\n"
                      "property list uchar int vertex_indices\nend_header\n";
    size_t n = strlen(hdr);
    memcpy(bin, hdr, n);
    const float v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    memcpy(bin + n, v, sizeof v);
    n += sizeof v;
    const int32_t f[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (int i = 0; i < 2; i++) {
        bin[n++] = 3;
        memcpy(bin + n, f[i], sizeof f[i]);
        n += sizeof f[i];
    }
    bake_mesh *m = import_ok(put(fx, "whole.ply", bin, n)); /* the uncut file is fine */
    assert_int_equal(m->triangle_count, 2);
    bake_mesh_free(m);
    import_fails(put(fx, "cut_faces.ply", bin, n - 7), BAKE_ERR_FORMAT, NULL, NULL);
    import_fails(put(fx, "cut_vertices.ply", bin, strlen(hdr) + 20), BAKE_ERR_FORMAT, NULL, NULL);

    /* binary STL declaring 10 triangles, holding 3 */
    uint8_t stl[84 + 3 * 50];
    memset(stl, 0, sizeof stl);
    stl[80] = 10;
    import_fails(put(fx, "cut.stl", stl, sizeof stl), BAKE_ERR_FORMAT, "10 triangles", NULL);
    import_fails(put(fx, "tiny.stl", stl, 40), BAKE_ERR_FORMAT, NULL, NULL);

    /* empty files of every kind */
    static const char *const kinds[] = {"obj", "ply", "off", "stl", "drc"};
    for (int k = 0; k < 5; k++) {
        char name[32];
        snprintf(name, sizeof name, "empty.%s", kinds[k]);
        import_fails(put(fx, name, "", 0), BAKE_ERR_EMPTY, NULL, NULL);
    }
    /* garbage of every kind (a fixed pseudo-random byte string) */
    uint8_t junk[4096];
    uint32_t s = 12345;
    for (size_t i = 0; i < sizeof junk; i++) {
        s = s * 1103515245u + 12345u;
        junk[i] = (uint8_t)(s >> 16);
    }
    for (int k = 0; k < 5; k++) {
        char name[32];
        snprintf(name, sizeof name, "junk.%s", kinds[k]);
        import_fails(put(fx, name, junk, sizeof junk), BAKE_OK, NULL, NULL);
    }
    import_fails(put_text(fx, "points.obj", "v 0 0 0\nv 1 0 0\n"), BAKE_ERR_EMPTY, NULL, NULL);

    char none[512];
    snprintf(none, sizeof none, "%s/does_not_exist.obj", fx->dir);
    import_fails(none, BAKE_ERR_IO, NULL, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_concave_l),
        cmocka_unit_test(test_concave_star_comb),
        cmocka_unit_test(test_nonmanifold_edge),
        cmocka_unit_test(test_obj_materials),
        cmocka_unit_test(test_off_polygons),
        cmocka_unit_test(test_ply_face_texcoords),
        cmocka_unit_test(test_obj_negative_indices_and_normals),
        cmocka_unit_test(test_malformed),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
