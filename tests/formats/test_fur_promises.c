/* test_fur_promises.c — what FORMAT.md promises of the 2.0 chunks, checked by the reader
 * even when every checksum matches: finite positions, unit normals (within 1e-3), unit
 * tangents with w = ±1, finite fur UVs (VUVM may hold NaN), PARM's hair parameters
 * positive or in 0..1, and bounds equal to VPOS's min and max. Each case is written
 * with the formats writer (valid checksums), opened from memory and from a file, and
 * again padded past 8 MiB so the reader checks it on two threads. */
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
#include <sys/stat.h>

#include "fur_sample.h"
#include "testutil.h"

static char work[1024];
static char path[1200];

/* An optional chunk of 9 MiB: the file is over the reader's two-thread threshold (8 MiB). */
static fur_result add_padding(fur_writer *w, void *user)
{
    (void)user;
    const size_t n = 9u << 20;
    char *z = calloc(1, n);
    fur_result r = z ? fur_writer_add(w, FUR_FOURCC('P', 'A', 'D', 'X'), 0, z, n, NULL) : FUR_ERR_NOMEM;
    free(z);
    return r;
}

/* Opens s written small and large, from a file and from memory; every way must agree.
 * The message (of the small file) goes to msg. */
static fur_result open_sample(const fur_sample *s, char *msg, size_t msg_size, int large_too)
{
    fur_result first = FUR_OK;
    for (int large = 0; large < 1 + large_too; large++) {
        snprintf(path, sizeof path, "%s/%s.fur", work, large ? "large" : "small");
        assert_int_equal(fur_sample_write(s, path, 0, large ? add_padding : NULL, NULL), FUR_OK);
        fur_asset *a = NULL;
        fur_error err = {0};
        fur_result r = fur_open_file(path, &a, &err);
        fur_close(a);
        if (!large) {
            first = r;
            snprintf(msg, msg_size, "%s", err.message);
        } else if (r != first) {
            fail_msg("large file: %s, small: %s (%s)", fur_result_name(r), fur_result_name(first), err.message);
        }
        size_t n;
        uint8_t *bytes = test_slurp(path, &n);
        a = NULL;
        fur_result m = fur_open_memory(bytes, n, 0, "mem.fur", &a, &err);
        fur_close(a);
        free(bytes);
        if (m != r)
            fail_msg("memory: %s, file: %s (%s)", fur_result_name(m), fur_result_name(r), err.message);
    }
    return first;
}

/* s must be refused as FUR_ERR_LAYOUT with a message holding want; large: also padded to
 * over 8 MiB (a few cases of each kind, to keep the test fast). */
static void refused_as(const fur_sample *s, const char *want, const char *what, int large)
{
    char msg[512];
    fur_result r = open_sample(s, msg, sizeof msg, large);
    if (r != FUR_ERR_LAYOUT)
        fail_msg("%s: %s, expected FUR_ERR_LAYOUT", what, fur_result_name(r));
    if (!strstr(msg, want))
        fail_msg("%s: message \"%s\" does not name \"%s\"", what, msg, want);
}

static void refused(const fur_sample *s, const char *want, const char *what)
{
    refused_as(s, want, what, 0);
}

static void accepted_as(const fur_sample *s, const char *what, int large)
{
    char msg[512];
    if (open_sample(s, msg, sizeof msg, large) != FUR_OK)
        fail_msg("%s refused: %s", what, msg);
}

static void accepted(const fur_sample *s, const char *what) { accepted_as(s, what, 0); }

static void test_vertex_chunks(void **state)
{
    (void)state;
    fur_sample s;
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++)
        for (int c = 0; c < 3; c++) {
            fur_sample_init(&s);
            s.positions[3 * 2 + c] = bad[k];
            refused_as(&s, "VPOS: vertex 2", "a position not finite", c == k);
            fur_sample_init(&s);
            s.tangents[4 * 3 + c] = bad[k];
            refused_as(&s, "VTAN: vertex 3", "a tangent not finite", c == k);
            fur_sample_init(&s);
            s.normals[3 * 1 + c] = bad[k];
            refused_as(&s, "VNRM: vertex 1", "a normal not finite", c == k);
        }
    for (int k = 0; k < 3; k++)
        for (int c = 0; c < 2; c++) {
            fur_sample_init(&s);
            s.uv[2 * 3 + c] = bad[k];
            refused_as(&s, "VUVF: vertex 3", "a fur UV not finite", c == 0);
        }

    /* Normals: unit within 1e-3. Vertex 1's normal is (-1, -1, 1) / sqrt(3). */
    const float scale_bad[] = {0.0f, 0.998f, 1.0011f, 2.0f, 1e30f};
    for (size_t i = 0; i < sizeof scale_bad / sizeof scale_bad[0]; i++) {
        fur_sample_init(&s);
        for (int c = 0; c < 3; c++)
            s.normals[3 + c] *= scale_bad[i];
        refused_as(&s, "VNRM: vertex 1", "a normal not unit", i == 0);
        fur_sample_init(&s); /* the tangent (1, 0, 0) scaled the same */
        s.tangents[4] *= scale_bad[i];
        refused_as(&s, "VTAN: vertex 1", "a tangent not unit", i == 0);
    }
    const float scale_ok[] = {0.9991f, 1.0009f, -1.0f};
    for (size_t i = 0; i < sizeof scale_ok / sizeof scale_ok[0]; i++) {
        fur_sample_init(&s);
        for (int c = 0; c < 3; c++)
            s.normals[3 + c] *= scale_ok[i];
        s.tangents[4] *= scale_ok[i];
        accepted(&s, "a normal and tangent within 1e-3 of unit length");
    }
    /* Tangent w exactly +1 or -1. */
    const float w_bad[] = {0.0f, 0.5f, -0.999f, 1.0001f, 2.0f, NAN};
    for (size_t i = 0; i < sizeof w_bad / sizeof w_bad[0]; i++) {
        fur_sample_init(&s);
        s.tangents[4 * 2 + 3] = w_bad[i];
        refused_as(&s, "VTAN: vertex 2: tangent w", "tangent w not +-1", i == 0);
    }
    fur_sample_init(&s);
    s.tangents[4 * 2 + 3] = -1.0f;
    accepted(&s, "tangent w = -1");
    /* VUVM may hold NaN (vertices without the mesh's own UVs). */
    fur_sample_init(&s);
    s.uv[0] = NAN; /* the sample writes uv as both VUVF and VUVM: move VUVF's NaN away */
    refused(&s, "VUVF: vertex 0", "a fur UV NaN");
}

/* VUVM holding NaN where VUVF is finite: written by hand (the sample writes one array twice). */
static fur_result add_vuvm_nan(fur_writer *w, void *user)
{
    (void)user;
    const float uv[8] = {NAN, NAN, 0.25f, 0.5f, 0.5f, 0.5f, NAN, 0.5f};
    return fur_writer_add(w, FUR_CHUNK_VUVM, 0, uv, sizeof uv, NULL);
}

static void test_vuvm_may_hold_nan(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    snprintf(path, sizeof path, "%s/vuvm.fur", work);
    /* skip the sample's VUVM, add one with NaN */
    assert_int_equal(fur_sample_write(&s, path, FUR_CHUNK_VUVM, add_vuvm_nan, NULL), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    assert_true(isnan(fur_asset_view(a)->mesh_uv[0]));
    fur_close(a);
}

static void test_params(void **state)
{
    (void)state;
    fur_sample s;
    const struct { size_t at; const char *name; float value; } bad[] = {
        {offsetof(fur_params, hair_length), "hair_length", 0.0f},
        {offsetof(fur_params, hair_length), "hair_length", -0.0f},
        {offsetof(fur_params, hair_length), "hair_length", -1.0f},
        {offsetof(fur_params, hair_length), "hair_length", NAN},
        {offsetof(fur_params, hair_length), "hair_length", INFINITY},
        {offsetof(fur_params, hair_radius), "hair_radius", 0.0f},
        {offsetof(fur_params, hair_radius), "hair_radius", INFINITY},
        {offsetof(fur_params, density), "density", 0.0f},
        {offsetof(fur_params, density), "density", -5.0f},
        {offsetof(fur_params, density), "density", NAN},
        {offsetof(fur_params, length_variation), "length_variation", -0.1f},
        {offsetof(fur_params, length_variation), "length_variation", 1.5f},
        {offsetof(fur_params, length_variation), "length_variation", NAN},
        {offsetof(fur_params, taper), "taper", -0.5f},
        {offsetof(fur_params, taper), "taper", 1.0001f},
        {offsetof(fur_params, taper), "taper", INFINITY},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fur_sample_init(&s);
        memcpy((uint8_t *)&s.params + bad[i].at, &bad[i].value, sizeof(float));
        char want[64];
        snprintf(want, sizeof want, "PARM: %s", bad[i].name);
        refused_as(&s, want, bad[i].name, i == 0);
    }
    /* the smallest positive values and the ends of 0..1 are fine */
    fur_sample_init(&s);
    s.params.hair_length = s.params.hair_radius = s.params.density = 1e-45f; /* denormal */
    s.params.length_variation = 1.0f;
    s.params.taper = 0.0f;
    accepted(&s, "tiny positive hair parameters");
}

/* Bounds are VPOS's min and max exactly (the bake takes them from the same f32 values). */
static void test_bounds(void **state)
{
    (void)state;
    fur_sample s;
    for (int k = 0; k < 3; k++) {
        fur_sample_init(&s);
        s.params.bounds_max[k] = nextafterf(1.0f, 2.0f); /* contains VPOS, but is not its max */
        refused_as(&s, "bounds", "bounds_max one ulp wide", k == 0);
        fur_sample_init(&s);
        s.params.bounds_min[k] = nextafterf(-1.0f, 0.0f); /* VPOS reaches past it */
        refused(&s, "bounds", "bounds_min one ulp narrow");
        fur_sample_init(&s);
        s.params.bounds_min[k] = -10.0f;
        s.params.bounds_max[k] = 10.0f;
        refused(&s, "not VPOS's min and max", "bounds far wider");
    }
    /* A moved vertex moves the bounds: the sample with vertex 0 at (0.5, 0.25, 2) and
     * bounds computed by hand. Positions: (0.5,.25,2) (-1,-1,1) (-1,1,-1) (1,-1,-1). */
    fur_sample_init(&s);
    s.positions[0] = 0.5f;
    s.positions[1] = 0.25f;
    s.positions[2] = 2.0f;
    refused(&s, "bounds", "bounds stale after a vertex moved");
    const float lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 2};
    memcpy(s.params.bounds_min, lo, sizeof lo);
    memcpy(s.params.bounds_max, hi, sizeof hi);
    accepted_as(&s, "bounds of the moved vertex", 1);
}

static fur_result add_empty_fins(fur_writer *w, void *user)
{
    (void)user;
    static const uint8_t none[1];
    return fur_writer_add(w, FUR_CHUNK_FINS, FUR_CHUNK_REQUIRED, none, 0, NULL);
}

/* 2.3, an empty FINS (FORMAT.md "FINS entries"): the reader derives one fin per edge, the sample's
 * own by hand (fin e on edge e, va = v0 and vb = v1 under the identity weld, no flags); an edge
 * whose face f0 has no side welding to its ends is refused, naming it; fewer fins than edges with
 * an empty FINS is a size error. Red with the derivation's swapped-side case taken as found. */
static void test_fins_derived(void **state)
{
    (void)state;
    fur_sample s;
    fur_sample_init(&s);
    snprintf(path, sizeof path, "%s/derived.fur", work);
    assert_int_equal(fur_sample_write(&s, path, FUR_CHUNK_FINS, add_empty_fins, NULL), FUR_OK);
    fur_asset *a = NULL;
    fur_error err = {0};
    if (fur_open_file(path, &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    assert_memory_equal(fur_asset_view(a)->fins, s.fins, sizeof s.fins);
    fur_close(a);
    s.edges[2].f0 = 0; /* edge 0-3 on face (0, 1, 2): no such side */
    assert_int_equal(fur_sample_write(&s, path, FUR_CHUNK_FINS, add_empty_fins, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path, &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "FINS: empty, and edge 2 has no fin"));
    fur_sample_init(&s);
    s.params.fin_count = 5;
    assert_int_equal(fur_sample_write(&s, path, FUR_CHUNK_FINS, add_empty_fins, NULL), FUR_OK);
    assert_int_equal(fur_open_file(path, &a, &err), FUR_ERR_LAYOUT);
    assert_non_null(strstr(err.message, "FINS"));
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_fur_promises WORKDIR\n");
        return 2;
    }
    snprintf(work, sizeof work, "%s", argv[1]);
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vertex_chunks),
        cmocka_unit_test(test_vuvm_may_hold_nan),
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_fins_derived),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
