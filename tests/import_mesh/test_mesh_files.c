/* test_mesh_files.c — every mesh in ../shared/data/mesh imports, with counts
 * checked against the test's own small parsers of the files (not against
 * OpenMesh or our importer). */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "bake/bake.h"
#include "testdata.h"

typedef struct counts {
    uint64_t vertices;  /* the file's own vertex count (source_vertex_count) */
    uint64_t triangles; /* sum over faces of (corners - 2) */
} counts;

static char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = 0;
    fclose(f);
    *size = (size_t)n;
    return buf;
}

static const char *ext_of(const char *p)
{
    const char *d = strrchr(p, '.');
    return d ? d + 1 : "";
}

/* OBJ: count `v` lines; each `f` line adds (corners - 2). */
static counts obj_counts(const char *path)
{
    size_t n;
    char *s = slurp(path, &n);
    counts c = {0, 0};
    for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
        while (*line == ' ' || *line == '\t')
            line++;
        if (line[0] == 'v' && (line[1] == ' ' || line[1] == '\t'))
            c.vertices++;
        else if (line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) {
            int corners = 0;
            for (char *p = line + 1; *p;) {
                while (*p && isspace((unsigned char)*p))
                    p++;
                if (!*p)
                    break;
                corners++;
                while (*p && !isspace((unsigned char)*p))
                    p++;
            }
            assert_true(corners >= 3);
            c.triangles += (uint64_t)corners - 2;
        }
    }
    free(s);
    return c;
}

/* PLY (ascii or binary little endian; header lines may end in \n, \r\n or \r). */
typedef struct ply_prop {
    int list;
    int count_size, size; /* bytes of the list count / of a value */
} ply_prop;
typedef struct ply_elem {
    char name[32];
    uint64_t count;
    int nprops;
    ply_prop props[32];
} ply_elem;

static int type_size(const char *t)
{
    if (!strcmp(t, "char") || !strcmp(t, "uchar") || !strcmp(t, "int8") || !strcmp(t, "uint8"))
        return 1;
    if (!strcmp(t, "short") || !strcmp(t, "ushort") || !strcmp(t, "int16") || !strcmp(t, "uint16"))
        return 2;
    if (!strcmp(t, "double") || !strcmp(t, "float64"))
        return 8;
    return 4;
}

static uint64_t read_uint(const unsigned char *p, int size)
{
    uint64_t v = 0;
    for (int i = size - 1; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}

static counts ply_counts(const char *path)
{
    size_t n;
    char *s = slurp(path, &n);
    char *eh = strstr(s, "end_header");
    assert_non_null(eh);
    size_t body = (size_t)(eh - s) + 10;
    if (s[body] == '\r')
        body++;
    if (s[body] == '\n')
        body++;
    char *hdr = strndup(s, (size_t)(eh - s));
    for (char *p = hdr; *p; p++)
        if (*p == '\r')
            *p = '\n';
    ply_elem el[8];
    int ne = 0, binary = 0;
    for (char *line = strtok(hdr, "\n"); line; line = strtok(NULL, "\n")) {
        char a[32], b[32], c[32], d[32];
        if (sscanf(line, "format %31s", a) == 1)
            binary = strcmp(a, "ascii") != 0;
        else if (sscanf(line, "element %31s %31s", a, b) == 2) {
            assert_true(ne < 8);
            memset(&el[ne], 0, sizeof el[ne]);
            strcpy(el[ne].name, a);
            el[ne++].count = strtoull(b, NULL, 10);
        } else if (sscanf(line, "property list %31s %31s %31s", a, b, c) == 3) {
            ply_prop pp = {1, type_size(a), type_size(b)};
            el[ne - 1].props[el[ne - 1].nprops++] = pp;
        } else if (sscanf(line, "property %31s %31s", a, d) == 2) {
            ply_prop pp = {0, 0, type_size(a)};
            el[ne - 1].props[el[ne - 1].nprops++] = pp;
        }
    }
    counts c = {0, 0};
    const unsigned char *p = (const unsigned char *)s + body;
    char *text = s + body;
    for (int e = 0; e < ne; e++) {
        int is_face = !strcmp(el[e].name, "face");
        if (!strcmp(el[e].name, "vertex"))
            c.vertices = el[e].count;
        for (uint64_t r = 0; r < el[e].count; r++) {
            for (int k = 0; k < el[e].nprops; k++) {
                const ply_prop *pp = &el[e].props[k];
                uint64_t items = 1;
                if (binary) {
                    if (pp->list) {
                        items = read_uint(p, pp->count_size);
                        p += pp->count_size;
                    }
                    p += items * (uint64_t)pp->size;
                } else {
                    char *end;
                    if (pp->list) {
                        items = strtoull(text, &end, 10);
                        text = end;
                    }
                    for (uint64_t i = 0; i < items; i++) {
                        strtod(text, &end);
                        text = end;
                    }
                }
                if (is_face && k == 0) {
                    assert_true(items >= 3);
                    c.triangles += items - 2;
                }
            }
        }
        if (is_face)
            break;
    }
    if (binary)
        assert_true(p <= (const unsigned char *)s + n);
    free(hdr);
    free(s);
    return c;
}

/* STL: binary when 84 + 50 * count == size; else count `facet` lines.
 * vertices: 3 per facet (what the file stores). */
static counts stl_counts(const char *path)
{
    size_t n;
    char *s = slurp(path, &n);
    counts c = {0, 0};
    if (n >= 84 && 84 + 50 * read_uint((const unsigned char *)s + 80, 4) == n) {
        c.triangles = read_uint((const unsigned char *)s + 80, 4);
    } else {
        for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
            while (isspace((unsigned char)*line))
                line++;
            if (!strncmp(line, "facet", 5) && isspace((unsigned char)line[5]))
                c.triangles++;
        }
    }
    c.vertices = 3 * c.triangles;
    free(s);
    return c;
}

static bake_mesh *import_ok(const char *path)
{
    bake_mesh *m = NULL;
    bake_error e = {0};
    bake_result r = bake_import(path, NULL, &m, &e);
    if (r != BAKE_OK)
        fail_msg("%s: %s: %s", path, bake_result_name(r), e.message);
    assert_non_null(m);
    for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
        assert_true(m->indices[i] < m->vertex_count);
    uint64_t covered = 0;
    for (uint32_t p = 0; p < m->primitive_count; p++) {
        assert_int_equal(m->primitives[p].first_triangle, covered);
        covered += m->primitives[p].triangle_count;
    }
    assert_int_equal(covered, m->triangle_count);
    return m;
}

static void path_in(char *buf, size_t n, const char *dir, const char *file)
{
    snprintf(buf, n, "%s/mesh/%s", dir, file);
}

/* 1. every file in mesh/ imports with the counts its own text declares */
static void test_every_file_counts(void **state)
{
    const char *dir = *state;
    char mdir[1024];
    snprintf(mdir, sizeof mdir, "%s/mesh", dir);
    DIR *d = opendir(mdir);
    assert_non_null(d);
    int checked = 0, drc = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        if (de->d_name[0] == '.')
            continue;
        char path[1400];
        path_in(path, sizeof path, dir, de->d_name);
        const char *ext = ext_of(de->d_name);
        bake_mesh *m = import_ok(path);
        counts want = {0, 0};
        int have = 1;
        if (!strcasecmp(ext, "obj"))
            want = obj_counts(path);
        else if (!strcasecmp(ext, "ply"))
            want = ply_counts(path);
        else if (!strcasecmp(ext, "stl"))
            want = stl_counts(path);
        else {
            have = 0; /* .drc: compared against its twin below */
            drc++;
            assert_true(m->triangle_count > 0);
            assert_true(m->source_vertex_count > 0);
        }
        if (have) {
            printf("  %-28s v=%llu (file %llu)  tris=%u (file %llu)\n", de->d_name,
                   (unsigned long long)m->source_vertex_count, (unsigned long long)want.vertices,
                   m->triangle_count, (unsigned long long)want.triangles);
            assert_int_equal(m->source_vertex_count, want.vertices);
            assert_int_equal(m->triangle_count, want.triangles);
            checked++;
        }
        bake_mesh_free(m);
    }
    closedir(d);
    assert_true(checked >= 14);
    assert_int_equal(drc, 2);
}

/* STL welds corners by position: the vertex count is the number of distinct
 * positions, which the test counts itself from the ASCII file's vertex lines. */
static void test_stl_welded_positions(void **state)
{
    char path[1400];
    path_in(path, sizeof path, *state, "test_sphere_ascii.stl");
    size_t n;
    char *s = slurp(path, &n);
    float (*pos)[3] = malloc(n / 8 * sizeof *pos);
    size_t np = 0, distinct = 0;
    for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
        float x, y, z;
        if (sscanf(line, " vertex %f %f %f", &x, &y, &z) == 3) {
            size_t k = 0;
            while (k < np && !(pos[k][0] == x && pos[k][1] == y && pos[k][2] == z))
                k++;
            if (k == np) {
                pos[np][0] = x, pos[np][1] = y, pos[np][2] = z;
                np++;
                distinct++;
            }
        }
    }
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->vertex_count, distinct);
    assert_null(m->normals);
    assert_int_equal(m->uv_set_count, 0);
    bake_mesh *b = NULL;
    path_in(path, sizeof path, *state, "test_sphere.stl");
    b = import_ok(path);
    assert_int_equal(b->vertex_count, m->vertex_count);
    assert_int_equal(b->triangle_count, m->triangle_count);
    bake_mesh_free(b);
    bake_mesh_free(m);
    free(pos);
    free(s);
}

/* 4. the Stanford bunny: header counts (35947 vertices, 69451 triangles) */
static void test_bun_zipper(void **state)
{
    char path[1400];
    path_in(path, sizeof path, *state, "bun_zipper.ply");
    counts want = ply_counts(path);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->source_vertex_count, want.vertices);
    assert_int_equal(m->triangle_count, want.triangles);
    assert_int_equal(want.triangles, 69451); /* all faces are triangles, as the header's face count */
    assert_true(m->vertex_count <= want.vertices); /* split vertices only for used positions */
    bake_mesh_free(m);
}

/* Triangles as position triples, rotated to start at their smallest corner
 * (winding kept), for order-independent comparison. */
static float *triangle_keys(const bake_mesh *m)
{
    float *k = malloc((size_t)m->triangle_count * 9 * sizeof(float));
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        const float *p[3];
        for (int c = 0; c < 3; c++)
            p[c] = &m->positions[3 * m->indices[3 * t + (uint32_t)c]];
        int s = 0;
        for (int c = 1; c < 3; c++)
            if ((p[c][0] < p[s][0] ||
                 (p[c][0] == p[s][0] && (p[c][1] < p[s][1] || (p[c][1] == p[s][1] && p[c][2] < p[s][2])))))
                s = c;
        for (int c = 0; c < 3; c++)
            memcpy(&k[9 * t + 3 * (uint32_t)c], p[(s + c) % 3], 3 * sizeof(float));
    }
    return k;
}

static void same_triangles(const bake_mesh *a, const bake_mesh *b, float tol)
{
    assert_int_equal(a->triangle_count, b->triangle_count);
    float *ka = triangle_keys(a), *kb = triangle_keys(b);
    char *used = calloc(b->triangle_count, 1);
    for (uint32_t i = 0; i < a->triangle_count; i++) {
        uint32_t j = 0;
        for (; j < b->triangle_count; j++) {
            if (used[j])
                continue;
            int ok = 1;
            for (int c = 0; c < 9 && ok; c++)
                ok = fabsf(ka[9 * i + (uint32_t)c] - kb[9 * j + (uint32_t)c]) <= tol;
            if (ok)
                break;
        }
        if (j == b->triangle_count)
            fail_msg("triangle %u (%g %g %g / %g %g %g / %g %g %g) has no twin", i, ka[9 * i],
                     ka[9 * i + 1], ka[9 * i + 2], ka[9 * i + 3], ka[9 * i + 4], ka[9 * i + 5],
                     ka[9 * i + 6], ka[9 * i + 7], ka[9 * i + 8]);
        used[j] = 1;
    }
    free(used);
    free(ka);
    free(kb);
}

/* DRC: cube_att.drc against its OBJ and PLY twins, same triangles by position. */
static void test_drc_twins(void **state)
{
    char path[1400];
    path_in(path, sizeof path, *state, "cube_att.drc");
    bake_mesh *drc = import_ok(path);
    path_in(path, sizeof path, *state, "cube_att.obj");
    bake_mesh *obj = import_ok(path);
    path_in(path, sizeof path, *state, "cube_att.ply");
    bake_mesh *ply = import_ok(path);
    /* positions are 0/1 corners; Draco's default 11-bit quantisation is far finer than this */
    same_triangles(drc, obj, 1e-3f);
    same_triangles(drc, ply, 1e-3f);
    assert_int_equal(drc->source_vertex_count, obj->source_vertex_count);
    assert_non_null(drc->normals);
    assert_true(drc->uv_set_count >= 1);
    bake_mesh_free(drc);
    bake_mesh_free(obj);
    bake_mesh_free(ply);
}

/* Every small mesh file read from memory (no resolver: no other file read)
 * gives the same geometry as the path import, bit for bit: .drc, .ply, .stl,
 * .obj alike. */
static void test_memory_equals_path(void **state)
{
    const char *dir = *state;
    char mdir[1024];
    snprintf(mdir, sizeof mdir, "%s/mesh", dir);
    DIR *d = opendir(mdir);
    assert_non_null(d);
    int checked = 0, drc = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        char path[1400];
        path_in(path, sizeof path, dir, de->d_name);
        struct stat st;
        if (de->d_name[0] == '.' || stat(path, &st) != 0 || st.st_size > 200000)
            continue;
        bake_mesh *a = import_ok(path);
        size_t n;
        char *bytes = slurp(path, &n);
        bake_mesh *b = NULL;
        bake_error e = {0};
        bake_result r = bake_import_memory(bytes, n, de->d_name, NULL, NULL, &b, &e);
        free(bytes);
        if (r != BAKE_OK)
            fail_msg("%s from memory: %s: %s", de->d_name, bake_result_name(r), e.message);
        assert_int_equal(a->vertex_count, b->vertex_count);
        assert_int_equal(a->triangle_count, b->triangle_count);
        assert_memory_equal(a->positions, b->positions, 12 * (size_t)a->vertex_count);
        assert_memory_equal(a->indices, b->indices, 12 * (size_t)a->triangle_count);
        assert_int_equal(!a->normals, !b->normals);
        if (a->normals)
            assert_memory_equal(a->normals, b->normals, 12 * (size_t)a->vertex_count);
        assert_int_equal(a->uv_set_count, b->uv_set_count);
        for (uint32_t k = 0; k < a->uv_set_count; k++)
            assert_memory_equal(a->uv[k], b->uv[k], 8 * (size_t)a->vertex_count);
        drc += !strcasecmp(ext_of(de->d_name), "drc");
        checked++;
        bake_mesh_free(a);
        bake_mesh_free(b);
    }
    closedir(d);
    assert_true(checked >= 5);
    assert_true(drc >= 1);
}

/* 2. cube.obj keeps each corner's own vt (and position): every corner checked
 * against the test's parse, with v flipped to the bake mesh's v-down convention. */
static void test_cube_obj_corner_uvs(void **state)
{
    char path[1400];
    path_in(path, sizeof path, *state, "cube.obj");
    size_t n;
    char *s = slurp(path, &n);
    float v[64][3], vt[64][2];
    int nv = 0, nvt = 0, face = 0;
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->uv_set_count, 1);
    int distinct_uv_at_shared = 0;
    for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
        if (sscanf(line, "v %f %f %f", &v[nv][0], &v[nv][1], &v[nv][2]) == 3)
            nv++;
        else if (sscanf(line, "vt %f %f", &vt[nvt][0], &vt[nvt][1]) == 2)
            nvt++;
        else if (line[0] == 'f') {
            int pi[3], ti[3], ni[3];
            assert_int_equal(sscanf(line, "f %d/%d/%d %d/%d/%d %d/%d/%d", &pi[0], &ti[0], &ni[0],
                                    &pi[1], &ti[1], &ni[1], &pi[2], &ti[2], &ni[2]),
                             9);
            for (int c = 0; c < 3; c++) {
                uint32_t idx = m->indices[3 * face + c];
                const float *p = &m->positions[3 * idx], *uv = &m->uv[0][2 * idx];
                for (int k = 0; k < 3; k++)
                    assert_float_equal(p[k], v[pi[c] - 1][k], 0);
                assert_float_equal(uv[0], vt[ti[c] - 1][0], 1e-6);
                assert_float_equal(uv[1], 1.0f - vt[ti[c] - 1][1], 1e-6);
            }
            face++;
        }
    }
    /* the corners of position 18 (1-based) use vt 1 and vt 7: two vertices, two UVs */
    for (uint32_t i = 0; i < m->vertex_count; i++)
        if (m->positions[3 * i] == v[17][0] && m->positions[3 * i + 1] == v[17][1] &&
            m->positions[3 * i + 2] == v[17][2])
            distinct_uv_at_shared++;
    assert_true(distinct_uv_at_shared >= 2);
    assert_int_equal(face, 48);
    assert_int_equal(m->triangle_count, 48);
    bake_mesh_free(m);
    free(s);
}

static double tri_area(const float *a, const float *b, const float *c)
{
    double u[3], w[3];
    for (int k = 0; k < 3; k++)
        u[k] = (double)b[k] - a[k], w[k] = (double)c[k] - a[k];
    double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* cube_quads.obj: 2 triangles per quad, covering the quad's area (Newell) exactly. */
static void test_cube_quads(void **state)
{
    char path[1400];
    path_in(path, sizeof path, *state, "cube_quads.obj");
    size_t n;
    char *s = slurp(path, &n);
    float v[16][3];
    int nv = 0, quads = 0;
    bake_mesh *m = import_ok(path);
    for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
        if (sscanf(line, "v %f %f %f", &v[nv][0], &v[nv][1], &v[nv][2]) == 3)
            nv++;
        else if (line[0] == 'f') {
            int pi[4], ti, ni;
            assert_int_equal(sscanf(line, "f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d", &pi[0], &ti, &ni,
                                    &pi[1], &ti, &ni, &pi[2], &ti, &ni, &pi[3], &ti, &ni),
                             12);
            double nx = 0, ny = 0, nz = 0; /* Newell: |sum| / 2 is the polygon's area */
            for (int i = 0; i < 4; i++) {
                const float *a = v[pi[i] - 1], *b = v[pi[(i + 1) % 4] - 1];
                nx += ((double)a[1] - b[1]) * ((double)a[2] + b[2]);
                ny += ((double)a[2] - b[2]) * ((double)a[0] + b[0]);
                nz += ((double)a[0] - b[0]) * ((double)a[1] + b[1]);
            }
            double quad_area = 0.5 * sqrt(nx * nx + ny * ny + nz * nz), got = 0;
            for (int t = 2 * quads; t < 2 * quads + 2; t++) {
                const float *p[3];
                for (int c = 0; c < 3; c++) {
                    p[c] = &m->positions[3 * m->indices[3 * t + c]];
                    int from_quad = 0;
                    for (int i = 0; i < 4; i++)
                        from_quad |= !memcmp(p[c], v[pi[i] - 1], sizeof v[0]);
                    assert_true(from_quad);
                }
                got += tri_area(p[0], p[1], p[2]);
            }
            assert_float_equal(got, quad_area, 1e-6);
            quads++;
        }
    }
    assert_int_equal(quads, 6);
    assert_int_equal(m->triangle_count, 2 * quads);
    bake_mesh_free(m);
    free(s);
}

int main(void)
{
    TESTDATA_REQUIRE(dir);
    static char dirbuf[1024];
    snprintf(dirbuf, sizeof dirbuf, "%s", dir);
    void *st = dirbuf;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_prestate(test_every_file_counts, st),
        cmocka_unit_test_prestate(test_stl_welded_positions, st),
        cmocka_unit_test_prestate(test_bun_zipper, st),
        cmocka_unit_test_prestate(test_drc_twins, st),
        cmocka_unit_test_prestate(test_cube_obj_corner_uvs, st),
        cmocka_unit_test_prestate(test_cube_quads, st),
        cmocka_unit_test_prestate(test_memory_equals_path, st),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
