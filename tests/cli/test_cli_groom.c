/* test_cli_groom.c — `furbake bake`'s groom and strand-shape options end to end: each range
 * refused before any work (exit 2, the option named, no asset written), the groom reported in
 * --json and META and written to GROM / GSHP. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fur/fur.h"
#include "testutil.h"

static const char *furbake_exe;
static const char *work;

static int run(const char *args)
{
    char cmd[8192];
    if (snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s 2>stderr.txt", work, furbake_exe, args) >= (int)sizeof cmd)
        return -1;
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    return (char *)test_slurp(path, NULL);
}

static int exists_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    return access(path, F_OK) == 0;
}

/* Every bad groom value: exit 2, stderr naming the option, no output. */
static void test_range_refusals(void **state)
{
    (void)state;
    static const struct { const char *args, *named; } bad[] = {
        {"--comb 0,-1,0 --lean 86", "--lean"},
        {"--comb 0,-1,0 --lean -1", "--lean"},
        {"--lean 30", "--lean"},                /* no direction */
        {"--comb 0,0,0", "--comb"},
        {"--comb 1,2", "--comb"},
        {"--comb 1,2,3,4", "--comb"},
        {"--comb x,0,0", "--comb"},
        {"--comb 1,0,0 --comb-map nowhere.png", "--comb"},
        {"--clump 1.5", "--clump"},
        {"--clump -0.1", "--clump"},
        {"--clump-size -1", "--clump-size"},
        {"--curl 17", "--curl"},
        {"--curl -1", "--curl"},
        {"--curl-radius -0.1", "--curl-radius"},
        {"--length 0.1 --curl-radius 0.2", "--curl-radius"},
        {"--curl-radius 5", "--curl-radius"},   /* past the default length (2% of the diagonal) */
        {"--undercoat 0.5,0.5", "--undercoat"},
        {"--undercoat 17,0.5", "--undercoat"},
        {"--undercoat 2,0", "--undercoat"},
        {"--undercoat 2,1.5", "--undercoat"},
        {"--undercoat 2", "--undercoat"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char args[512];
        snprintf(args, sizeof args, "bake builtin:sphere:16 -o refused.fur --hair-size 64 -q %s", bad[i].args);
        int rc = run(args);
        char *err = slurp_in("stderr.txt");
        if (rc != 2 || !strstr(err, bad[i].named))
            fail_msg("'%s': exit %d, stderr '%s' (want 2 naming %s)", bad[i].args, rc, err, bad[i].named);
        free(err);
        assert_false(exists_in("refused.fur"));
    }
}

static const cJSON *at(const cJSON *j, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, a);
    return b ? cJSON_GetObjectItemCaseSensitive(x, b) : x;
}

/* The groom options reach --json, META and GSHP; a default bake has straight hair. */
static void test_groom_reported(void **state)
{
    (void)state;
    assert_int_equal(run("bake builtin:sphere:16 -o g.fur --hair-size 64 -q --comb 1,0,0 --lean 30 --clump-size 0.05 "
                         "--clump 0.6 --curl 2 --curl-radius 0.01 --undercoat 2,0.5 --json g.json"), 0);
    char *text = slurp_in("g.json");
    cJSON *j = cJSON_Parse(text);
    free(text);
    const cJSON *g = at(j, "groom", NULL);
    assert_string_equal(at(g, "source", NULL)->valuestring, "comb");
    assert_true(at(g, "lean", NULL)->valuedouble == 30);
    assert_true(at(g, "clump", NULL)->valuedouble == 0.6);
    assert_true(at(g, "curl_radius", NULL)->valuedouble == 0.01);
    assert_true(cJSON_GetArrayItem(at(g, "undercoat", NULL), 0)->valuedouble == 2);
    assert_true(cJSON_GetArrayItem(at(g, "comb", NULL), 0)->valuedouble == 1);
    /* 2 bytes per texel of the 64 x 64 hair texture, plus GROM's 48-byte header and GSHP */
    assert_true(at(g, "bytes", NULL)->valuedouble == 64 * 64 * 2 + 48 + 64);
    cJSON_Delete(j);
    char path[1024];
    snprintf(path, sizeof path, "%s/g.fur", work);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_non_null(v->shape);
    assert_true(v->shape->clump_size == 0.05f && v->shape->curl == 2.0f && v->shape->undercoat_length == 0.5f);
    cJSON *meta = cJSON_ParseWithLength(v->meta, v->meta_size);
    const cJSON *mg = at(at(meta, "bake", NULL), "groom", NULL);
    assert_string_equal(at(mg, "source", NULL)->valuestring, "comb");
    assert_true(at(mg, "curl", NULL)->valuedouble == 2);
    cJSON_Delete(meta);
    fur_close(a);

    /* defaults */
    assert_int_equal(run("bake builtin:sphere:16 -o d.fur --hair-size 64 -q --json d.json"), 0);
    snprintf(path, sizeof path, "%s/d.fur", work);
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    v = fur_asset_view(a);
    for (size_t i = 0; i < v->groom.level_size[0]; i++)
        assert_int_equal(v->groom.level_data[0][i], 128);
    fur_close(a);
    text = slurp_in("d.json");
    j = cJSON_Parse(text);
    free(text);
    assert_string_equal(at(at(j, "groom", NULL), "source", NULL)->valuestring, "none");
    cJSON_Delete(j);
    /* --help documents the options and the comb map's convention */
    assert_int_equal(run("bake --help > help.txt"), 0);
    text = slurp_in("help.txt");
    const char *words[] = {"--comb X,Y,Z", "--lean DEG", "--comb-map IMG", "green up", "--clump-size", "--curl-radius",
                           "--undercoat D,L"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (!strstr(text, words[i]))
            fail_msg("--help lacks '%s'", words[i]);
    free(text);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_cli_groom FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    if (system(cmd) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_range_refusals),
        cmocka_unit_test(test_groom_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
