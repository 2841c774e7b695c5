/* test_bake_frames.c — the bake writes normals and tangents as the asset promises them
 * (FORMAT.md "VNRM", "VTAN": unit length within 1e-3, w = ±1) even when the source's
 * are not: zero, unnormalised, w of another value. The source is a flat grid in z = 0
 * made here, with normals (0, 0, 1) and tangents (1, 0, 0, 1) of its own, a few of them
 * broken; the expected repairs are worked out by hand from the grid's plane. Also the
 * hair parameters: a value that is positive in double but not as f32 is refused at
 * bake time, not written as an asset the reader refuses. */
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
#include <sys/stat.h>

#include "bake/asset.h"
#include "bake/mesh.h"
#include "fur/fur.h"

static char work[1024];
static char out[1200];

#define N 8 /* N x N quads, (N + 1)^2 vertices */
#define VERT(i, j) ((uint32_t)((j) * (N + 1) + (i)))

static bake_mesh *grid(void)
{
    bake_mesh *m = bake_mesh_create("grid", (N + 1) * (N + 1), 2 * N * N, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS,
                                    1, 1, 1, 0);
    assert_non_null(m);
    m->uv_set_count = 1;
    for (uint32_t j = 0; j <= N; j++)
        for (uint32_t i = 0; i <= N; i++) {
            const uint32_t v = VERT(i, j);
            const float x = (float)i / N, y = (float)j / N;
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = 0;
            /* every component written: bake_mesh_create's arrays are not zeroed (its comment
             * says they are; under ASan they hold 0xbe bytes) */
            const float n[3] = {0, 0, 1}, t[4] = {1, 0, 0, 1};
            memcpy(&m->normals[3 * v], n, sizeof n);
            memcpy(&m->tangents[4 * v], t, sizeof t);
            m->uv[0][2 * v] = x;
            m->uv[0][2 * v + 1] = y;
        }
    uint32_t t = 0;
    for (uint32_t j = 0; j < N; j++)
        for (uint32_t i = 0; i < N; i++) {
            const uint32_t q[6] = {VERT(i, j), VERT(i + 1, j), VERT(i + 1, j + 1),
                                   VERT(i, j), VERT(i + 1, j + 1), VERT(i, j + 1)};
            memcpy(&m->indices[3 * t], q, sizeof q); /* counter-clockwise seen from +z */
            t += 2;
        }
    return m;
}

static bake_desc desc(void)
{
    bake_desc d = {0};
    d.hair.size = 64;
    d.hair.seed = 3;
    return d;
}

/* The asset's vertex at grid position (i, j), found by its position. */
static uint32_t find(const fur_view *v, uint32_t i, uint32_t j)
{
    for (uint32_t k = 0; k < v->params->vertex_count; k++)
        if (v->positions[3 * k] == (float)i / N && v->positions[3 * k + 1] == (float)j / N)
            return k;
    fail_msg("vertex (%u, %u) not in the asset", i, j);
    return 0;
}

static void near3(const float *got, float x, float y, float z, const char *what)
{
    if (fabsf(got[0] - x) > 1e-6f || fabsf(got[1] - y) > 1e-6f || fabsf(got[2] - z) > 1e-6f)
        fail_msg("%s: (%g %g %g), expected (%g %g %g)", what, (double)got[0], (double)got[1], (double)got[2],
                 (double)x, (double)y, (double)z);
}

static void test_repairs(void **state)
{
    (void)state;
    bake_mesh *m = grid();
    float *n = m->normals, *t = m->tangents;
    memset(&n[3 * VERT(3, 3)], 0, 3 * sizeof *n);         /* zero: the plane's normal, +z */
    n[3 * VERT(4, 4) + 2] = 5.0f;                          /* (0, 0, 5) */
    n[3 * VERT(2, 5) + 1] = 0.66f;                         /* (0, .66, .88) = 1.1 (0, .6, .8) */
    n[3 * VERT(2, 5) + 2] = 0.88f;
    n[3 * VERT(5, 2) + 2] = 1.0015f;                       /* just outside 1e-3 */
    memset(&t[4 * VERT(1, 1)], 0, 3 * sizeof *t);         /* zero xyz: perpendicular to +z */
    t[4 * VERT(6, 6) + 3] = 0.3f;                          /* w: its sign */
    t[4 * VERT(6, 5) + 3] = -7.0f;
    t[4 * VERT(6, 4) + 3] = 0.0f;                          /* w without a sign: +1 */
    t[4 * VERT(5, 5)] = 2.0f;                              /* (2, 0, 0) */
    n[3 * VERT(0, 0) + 2] = 1.0005f;                       /* within 1e-3: written as it is */
    snprintf(out, sizeof out, "%s/repaired.fur", work);
    bake_desc d = desc();
    bake_error err = {0};
    if (bake_asset(m, &d, out, NULL, NULL, &err) != BAKE_OK)
        fail_msg("bake: %s", err.message);
    bake_mesh_free(m);

    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(out, &a, &ferr) != FUR_OK)
        fail_msg("the baked asset does not open: %s", ferr.message);
    const fur_view *v = fur_asset_view(a);
    near3(&v->normals[3 * find(v, 3, 3)], 0, 0, 1, "zero normal");
    near3(&v->normals[3 * find(v, 4, 4)], 0, 0, 1, "normal (0, 0, 5)");
    near3(&v->normals[3 * find(v, 2, 5)], 0, 0.6f, 0.8f, "normal 1.1 (0, .6, .8)");
    near3(&v->normals[3 * find(v, 5, 2)], 0, 0, 1, "normal (0, 0, 1.0015)");
    assert_true(v->normals[3 * find(v, 0, 0) + 2] == 1.0005f);
    assert_true(v->normals[3 * find(v, 7, 7) + 2] == 1.0f);
    const float *tz = &v->tangents[4 * find(v, 1, 1)];
    near3(tz, 1, 0, 0, "zero tangent"); /* e_x less its +z part: x is the first axis +z leans on least */
    assert_true(tz[3] == 1.0f);
    assert_true(v->tangents[4 * find(v, 6, 6) + 3] == 1.0f);
    assert_true(v->tangents[4 * find(v, 6, 5) + 3] == -1.0f);
    assert_true(v->tangents[4 * find(v, 6, 4) + 3] == 1.0f);
    near3(&v->tangents[4 * find(v, 5, 5)], 1, 0, 0, "tangent (2, 0, 0)");
    fur_close(a);
}

/* Positive in double, but 0 or infinite as the asset's f32: refused before anything is written. */
static void test_hair_parameters_fit_f32(void **state)
{
    (void)state;
    const struct { double length, radius, density; } bad[] = {
        {1e39, 0, 0}, {0.1, 1e-50, 100}, {0.1, 0.01, 1e-50}, {0.1, 0.01, 1e40},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        bake_mesh *m = grid();
        bake_desc d = desc();
        d.hair.length = bad[i].length;
        d.hair.radius = bad[i].radius;
        d.hair.density = bad[i].density;
        snprintf(out, sizeof out, "%s/f32-%zu.fur", work, i);
        remove(out);
        bake_error err = {0};
        bake_result r = bake_asset(m, &d, out, NULL, NULL, &err);
        bake_mesh_free(m);
        if (r != BAKE_ERR_ARGUMENT)
            fail_msg("case %zu: result %d (%s), expected BAKE_ERR_ARGUMENT", i, (int)r, err.message);
        struct stat sb;
        assert_int_not_equal(stat(out, &sb), 0);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_bake_frames WORKDIR\n");
        return 2;
    }
    snprintf(work, sizeof work, "%s", argv[1]);
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repairs),
        cmocka_unit_test(test_hair_parameters_fit_f32),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
