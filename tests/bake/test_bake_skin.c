/* test_bake_skin.c — bake_asset() of a skinned mesh made here: a skin the
 * formats reader would refuse (a joint matrix or key that is not finite, a
 * rotation that is not a unit quaternion, a parent after its child) is refused
 * before anything is written; the same skin made valid is written and read
 * back by the reader. */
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
#include "bake/bake.h"
#include "fur/fur.h"

static char work[1024];

/* A 16-segment sphere skinned to joint 0 of a two-joint skin (identity rest
 * transforms) with one clip rotating joint 1 over two keys. */
static bake_mesh *skinned_sphere(void)
{
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = 16};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    const uint32_t V = m->vertex_count;
    m->joints = calloc(4 * (size_t)V, sizeof *m->joints);
    m->weights = calloc(4 * (size_t)V, sizeof *m->weights);
    assert_non_null(m->joints);
    assert_non_null(m->weights);
    for (uint32_t v = 0; v < V; v++)
        m->weights[4 * v] = 1;
    bake_skin *s = calloc(1, sizeof *s);
    assert_non_null(s);
    s->joint_count = 2;
    s->joints = calloc(2, sizeof *s->joints);
    assert_non_null(s->joints);
    for (int j = 0; j < 2; j++) {
        bake_joint *b = &s->joints[j];
        b->parent = j - 1;
        b->rotation[3] = 1;
        for (int k = 0; k < 3; k++)
            b->scale[k] = 1;
        for (int e = 0; e < 16; e += 5)
            b->base[e] = b->inverse_bind[e] = 1;
    }
    s->clip_count = 1;
    s->clips = calloc(1, sizeof *s->clips);
    assert_non_null(s->clips);
    bake_anim_clip *c = &s->clips[0];
    c->name = calloc(5, 1);
    assert_non_null(c->name);
    memcpy(c->name, "turn", 4);
    c->duration = 1;
    c->channel_count = 1;
    c->channels = calloc(1, sizeof *c->channels);
    assert_non_null(c->channels);
    bake_anim_channel *a = &c->channels[0];
    a->joint = 1;
    a->path = BAKE_ANIM_ROTATION;
    a->interpolation = BAKE_ANIM_LINEAR;
    a->key_count = 2;
    a->times = calloc(2, sizeof *a->times);
    a->values = calloc(8, sizeof *a->values);
    assert_non_null(a->times);
    assert_non_null(a->values);
    a->times[1] = 1;
    a->values[3] = 1;                         /* identity */
    a->values[6] = a->values[7] = 0.70710678f; /* 90 degrees about z */
    m->skin = s;
    return m;
}

static bake_result bake_to(bake_mesh *m, const char *name, bake_error *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", work, name);
    bake_desc d = {0};
    d.hair.size = 128;
    d.hair.seed = 7;
    return bake_asset(m, &d, path, NULL, NULL, err);
}

static int exists(const char *name)
{
    char path[1200];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", work, name);
    return stat(path, &st) == 0;
}

typedef void (*spoil_fn)(bake_skin *s);
static void inf_inverse_bind(bake_skin *s) { s->joints[1].inverse_bind[0] = INFINITY; }
static void nan_base(bake_skin *s) { s->joints[0].base[13] = NAN; }
static void long_rotation(bake_skin *s) { s->joints[1].rotation[3] = 2; }
static void late_parent(bake_skin *s) { s->joints[0].parent = 1; }
static void inf_key(bake_skin *s) { s->clips[0].channels[0].values[6] = INFINITY; }
static void long_key(bake_skin *s) { s->clips[0].channels[0].values[3] = 1.5f; }
static void key_past_duration(bake_skin *s) { s->clips[0].duration = 0.5f; }

static void test_refuses_what_the_reader_refuses(void **state)
{
    (void)state;
    static const struct {
        spoil_fn spoil;
        const char *what;
    } cases[] = {
        {inf_inverse_bind, "skin joint 1"}, {nan_base, "skin joint 0"},   {long_rotation, "skin joint 1"},
        {late_parent, "skin joint 0: parent 1"}, {inf_key, "clip 0 channel 0"}, {long_key, "rotation key 0"},
        {key_past_duration, "key time 1"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        bake_mesh *m = skinned_sphere();
        cases[i].spoil(m->skin);
        char name[64];
        snprintf(name, sizeof name, "spoilt%zu.fur", i);
        bake_error err = {0};
        assert_int_equal(bake_to(m, name, &err), BAKE_ERR_DATA);
        if (!strstr(err.message, cases[i].what))
            fail_msg("case %zu: '%s' should name '%s'", i, err.message, cases[i].what);
        assert_false(exists(name));
        bake_mesh_free(m);
    }
}

static void test_valid_skin_reads_back(void **state)
{
    (void)state;
    bake_mesh *m = skinned_sphere();
    bake_error err = {0};
    if (bake_to(m, "skin.fur", &err) != BAKE_OK)
        fail_msg("%s", err.message);
    char path[1200];
    snprintf(path, sizeof path, "%s/skin.fur", work);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(path, &a, &ferr) != FUR_OK)
        fail_msg("%s", ferr.message);
    fur_close(a);
    bake_mesh_free(m);
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    snprintf(work, sizeof work, "%s", argv[1]);
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refuses_what_the_reader_refuses),
        cmocka_unit_test(test_valid_skin_reads_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
