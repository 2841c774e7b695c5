/* test_cli_codes.c — exit codes as the README gives them (0 ok, 1 the input's
 * content, 2 a parameter this mesh cannot take, 3 unreadable) where bake and
 * validate must agree, and the uv.low_coverage warning. Meshes are written
 * here. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <cmocka.h>
#include <cJSON.h>

#include "testutil.h"

static const char *furbake_exe;
static const char *work;
static const char *bake_library; /* libfurbake_bake's file */

static int run(const char *args)
{
    char cmd[8192];
    if (snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s 2>stderr.txt", work, furbake_exe, args) >= (int)sizeof cmd)
        return -1;
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void stderr_has(const char *what)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    char *t = (char *)test_slurp(path, NULL);
    assert_non_null(t);
    if (!strstr(t, what))
        fail_msg("stderr should say '%s': %s", what, t);
    free(t);
}

static FILE *open_in_work(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    return f;
}

/* The finding with this code in a validate --json report, or NULL. */
static cJSON *report_finding(cJSON *rep, const char *code)
{
    cJSON *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(rep, "findings"))
    {
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(f, "code");
        if (cJSON_IsString(c) && strcmp(c->valuestring, code) == 0)
            return f;
    }
    return NULL;
}

static cJSON *load(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    char *t = (char *)test_slurp(path, NULL);
    assert_non_null(t);
    cJSON *j = cJSON_Parse(t);
    free(t);
    assert_non_null(j);
    return j;
}

/* 200 separate unit triangles: a new layout has 200 charts, and with 256-texel
 * gutters at 2048 at most (2048 / 256)^2 = 64 fit, whatever their scale: the
 * gutter is a parameter this mesh cannot take (2), not a fault of it. */
static void test_gutter_too_wide(void **state)
{
    (void)state;
    FILE *f = open_in_work("soup.obj");
    for (int t = 0; t < 200; t++)
        fprintf(f, "v %d 0 0\nv %d 0 0\nv %d 1 0\n", 3 * t, 3 * t + 1, 3 * t);
    for (int t = 0; t < 200; t++)
        fprintf(f, "f %d %d %d\n", 3 * t + 1, 3 * t + 2, 3 * t + 3);
    fclose(f);
    assert_int_equal(run("bake soup.obj -o soup.fur --fur-uv repack --gutter 256 --length 0.5 --hair-size 256"), 2);
    stderr_has("200 charts do not fit");
    stderr_has("--gutter");
    /* the same soup with the default gutter fits */
    assert_int_equal(run("bake soup.obj -o soup.fur --fur-uv repack --length 0.5 --hair-size 256"), 0);
}

/* Two triangles on one point: the content is at fault, for bake (with or
 * without parameters, and with a weld epsilon) as for validate. */
static void test_point_mesh(void **state)
{
    (void)state;
    FILE *f = open_in_work("point.obj");
    fputs("v 1 1 1\nv 1 1 1\nv 1 1 1\nv 1 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
          "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n",
          f);
    fclose(f);
    assert_int_equal(run("validate point.obj"), 1);
    assert_int_equal(run("bake point.obj -o point.fur"), 1);
    assert_int_equal(run("bake point.obj -o point.fur --force"), 1);
    stderr_has("no extent");
    assert_int_equal(run("bake point.obj -o point.fur --length 1 --density 10 --hair-radius 0.1"), 1);
    assert_int_equal(run("bake point.obj -o point.fur --weld-epsilon 0.001"), 1);
    stderr_has("no extent");
    struct stat st;
    char path[1024];
    snprintf(path, sizeof path, "%s/point.fur", work);
    assert_int_not_equal(stat(path, &st), 0);
}

/* One quad whose UVs span [0, w] x [0, 0.1]: coverage 0.1 w. Under 1%
 * (w = 0.05: 0.5%) uv.low_coverage warns; at 2% (w = 0.2) it does not. */
static void write_quad(const char *name, double w)
{
    FILE *f = open_in_work(name);
    fprintf(f, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt %g 0\nvt %g 0.1\nvt 0 0.1\nf 1/1 2/2 3/3 4/4\n", w, w);
    fclose(f);
}

static void test_low_coverage(void **state)
{
    (void)state;
    write_quad("small.obj", 0.05);
    assert_int_equal(run("validate small.obj --json small.json"), 0);
    cJSON *j = load("small.json");
    cJSON *lc = report_finding(j, "uv.low_coverage");
    assert_non_null(lc);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(lc, "severity")->valuestring, "warning");
    assert_non_null(strstr(cJSON_GetObjectItemCaseSensitive(lc, "message")->valuestring, "0.5%"));
    cJSON_Delete(j);

    write_quad("fine.obj", 0.2);
    assert_int_equal(run("validate fine.obj --json fine.json"), 0);
    j = load("fine.json");
    assert_null(report_finding(j, "uv.low_coverage"));
    cJSON_Delete(j);

    /* a 5000:1 strip, laid out anew: one chart scaled to fit [0,1] covers
     * at most 1/5000 of it; validating the asset warns */
    FILE *f = open_in_work("strip.obj");
    const int n = 2000;
    for (int i = 0; i <= n; i++)
        fprintf(f, "v %g 0 0\nv %g 1 0\n", 5000.0 * i / n, 5000.0 * i / n);
    for (int i = 0; i < n; i++)
        fprintf(f, "f %d %d %d %d\n", 2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2);
    fclose(f);
    assert_int_equal(run("bake strip.obj -o strip.fur --fur-uv repack --hair-size 1024"), 0);
    assert_int_equal(run("validate strip.fur --json strip.json"), 0);
    j = load("strip.json");
    lc = report_finding(j, "uv.low_coverage");
    assert_non_null(lc);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(lc, "severity")->valuestring, "warning");
    cJSON_Delete(j);
}

/* A furbake whose image reader for formats other than PNG (the OpenImageIO module beside
 * libfurbake_bake) cannot be loaded fails a bake textured with a BMP with exit 3, saying so, and
 * writes nothing; it does not bake the mesh without its texture and exit 0. The same mesh bakes
 * with the reader in place. A PNG texture needs no module (PNGs are read in C): the copy bakes
 * it, to the same asset. The copy of the program and library, without the module, runs through
 * LD_LIBRARY_PATH. */
static void test_no_image_reader(void **state)
{
    (void)state;
    static const unsigned char png[] = { /* 2x2 RGB, every texel (200, 100, 50) */
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
        0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x02, 0x00, 0x00, 0x00, 0xfd, 0xd4, 0x9a,
        0x73, 0x00, 0x00, 0x00, 0x10, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x38, 0x91, 0x62, 0x04,
        0x44, 0x0c, 0x10, 0x0a, 0x00, 0x28, 0xae, 0x05, 0x79, 0x42, 0xe1, 0x27, 0xee, 0x00, 0x00, 0x00,
        0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    char path[2048], cmd[8192];
    snprintf(path, sizeof path, "%s/tex.png", work);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(png, 1, sizeof png, f), sizeof png);
    assert_int_equal(fclose(f), 0);
    snprintf(path, sizeof path, "%s/tex.mtl", work);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "newmtl m\nKd 1 1 1\nmap_Kd tex.png\n");
    assert_int_equal(fclose(f), 0);
    /* the same texels as a BMP (2x2, 24 bits, rows bottom-up, BGR, each row padded to 8 bytes) */
    static const unsigned char bmp[70] = {'B', 'M', 70, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0,
                                          2, 0, 0, 0, 2, 0, 0, 0, 1, 0, 24, 0, 0, 0, 0, 0, 16, 0, 0, 0,
                                          0x13, 0x0b, 0, 0, 0x13, 0x0b, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                          50, 100, 200, 50, 100, 200, 0, 0,
                                          50, 100, 200, 50, 100, 200, 0, 0};
    snprintf(path, sizeof path, "%s/tex.bmp", work);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bmp, 1, sizeof bmp, f), sizeof bmp);
    assert_int_equal(fclose(f), 0);
    snprintf(path, sizeof path, "%s/bmp.mtl", work);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "newmtl m\nKd 1 1 1\nmap_Kd tex.bmp\n");
    assert_int_equal(fclose(f), 0);
    static const char *const objs[][2] = {{"tex.obj", "tex.mtl"}, {"bmp.obj", "bmp.mtl"}};
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s", work, objs[i][0]);
        f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "mtllib %s\nusemtl m\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                   "vt 0.1 0.1\nvt 0.9 0.1\nvt 0.9 0.9\nvt 0.1 0.9\nvn 0 0 1\n"
                   "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n", objs[i][1]);
        assert_int_equal(fclose(f), 0);
    }
    assert_int_equal(run("bake tex.obj -o with.fur --hair-size 64 -q"), 0);
    assert_int_equal(run("bake bmp.obj -o with-bmp.fur --hair-size 64 -q"), 0);
    /* the copy: the program and the library (under its soname), no module */
    snprintf(cmd, sizeof cmd,
             "cd '%s' && rm -rf noimg without.fur && mkdir noimg && cp '%s' noimg/furbake && cp '%s' noimg/ && "
             "ln -s \"$(basename '%s')\" noimg/libfurbake_bake.so.0 && "
             "LD_LIBRARY_PATH=noimg noimg/furbake bake tex.obj -o png.fur --hair-size 64 -q 2>stderr.txt",
             work, furbake_exe, bake_library, bake_library);
    int st = system(cmd);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0); /* the PNG needs no module */
    snprintf(cmd, sizeof cmd, "cd '%s' && cmp with.fur png.fur", work);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && LD_LIBRARY_PATH=noimg noimg/furbake bake bmp.obj -o without.fur --hair-size 64 -q 2>stderr.txt",
             work);
    st = system(cmd);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 3);
    stderr_has("the image reader cannot be loaded");
    stderr_has("tex.bmp");
    snprintf(path, sizeof path, "%s/without.fur", work);
    struct stat sb;
    assert_int_not_equal(stat(path, &sb), 0);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s FURBAKE WORKDIR LIBFURBAKE_BAKE\n", argv[0]);
        return 2;
    }
    /* the commands run in WORKDIR: the program's path must not be relative */
    char *exe = realpath(argv[1], NULL);
    furbake_exe = exe ? exe : argv[1];
    work = argv[2];
    char *lib = realpath(argv[3], NULL);
    bake_library = lib ? lib : argv[3];
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gutter_too_wide),
        cmocka_unit_test(test_point_mesh),
        cmocka_unit_test(test_low_coverage),
        cmocka_unit_test(test_no_image_reader),
    };
    int r = cmocka_run_group_tests(tests, NULL, NULL);
    free(exe);
    free(lib);
    return r;
}
