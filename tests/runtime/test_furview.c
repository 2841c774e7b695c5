/* test_furview.c — furview --headless end to end: a PNG of the right size with fur in it,
 * a numbered sequence with --out-dir, usage errors, and a corrupt asset refused with the
 * formats reader's message and exit status 3. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stb_image.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

static const char *furview, *furbake, *work;
static char asset[1024];

static int run(const char *args)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "'%s' %s >%s/stdout.txt 2>%s/stderr.txt", furview, args, work, work);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* Fraction of pixels that differ from the background (0.03 linear: 48 in sRGB). */
static double lit_fraction(const char *path, int *w, int *h)
{
    int n;
    unsigned char *px = stbi_load(path, w, h, &n, 3);
    assert_non_null(px);
    int lit = 0;
    for (int i = 0; i < *w * *h; i++)
        lit += abs(px[3 * i] - 48) > 12 || abs(px[3 * i + 1] - 48) > 12;
    stbi_image_free(px);
    return (double)lit / (*w * *h);
}

static void test_headless_png(void **state)
{
    (void)state;
    char args[4096], png[1024];
    snprintf(png, sizeof png, "%s/frame.png", work);
    snprintf(args, sizeof args, "'%s' --headless --size 160x120 --shells 24 --out '%s'", asset, png);
    assert_int_equal(run(args), 0);
    int w, h;
    double lit = lit_fraction(png, &w, &h);
    assert_int_equal(w, 160);
    assert_int_equal(h, 120);
    /* The default camera fits the bounding sphere of [-1,1]^3 plus the hair (sqrt 3 + 0.15)
     * with 15% margin into a 35-degree view: the unit sphere's disc, and the fur around it. */
    double fov = 35.0 * 3.14159265358979 / 180.0, d = 1.15 * (sqrt(3.0) + 0.15) / sin(fov / 2);
    double r_px = 1.0 / d / tan(fov / 2) * h / 2.0;
    double disc = 3.14159265358979 * r_px * r_px / (w * h), fur = disc * 1.15 * 1.15;
    print_message("frame.png: %.3f of the pixels show the furry sphere (disc %.3f, with fur %.3f)\n",
                  lit, disc, fur);
    assert_true(lit > disc && lit < fur * 1.1); /* antialiased edges spill a little */
}

static void test_headless_sequence(void **state)
{
    (void)state;
    char args[4096], dir[1024];
    snprintf(dir, sizeof dir, "%s/seq", work);
    snprintf(args, sizeof args, "'%s' --headless --size 64x64 --frames 3 --out-dir '%s' --no-fins --msaa 4 --a2c",
             asset, dir);
    assert_int_equal(run(args), 0);
    for (int f = 0; f < 3; f++) {
        char png[1100];
        snprintf(png, sizeof png, "%s/frame_%04d.png", dir, f);
        struct stat st;
        assert_int_equal(stat(png, &st), 0);
    }
}

static void test_errors(void **state)
{
    (void)state;
    char args[4096], bad[1024];
    assert_int_equal(run("--headless"), 2);
    assert_int_equal(run("x.fur --headless --size 0x5 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --shells 999 --out y.png"), 2);
    snprintf(bad, sizeof bad, "%s/bad.fur", work);
    FILE *in = fopen(asset, "rb"), *out = fopen(bad, "wb");
    assert_non_null(in);
    assert_non_null(out);
    int c;
    long i = 0;
    while ((c = fgetc(in)) != EOF) {
        fputc(i == 4000 ? c ^ 1 : c, out);
        i++;
    }
    fclose(in);
    fclose(out);
    snprintf(args, sizeof args, "'%s' --headless --out '%s/bad.png'", bad, work);
    assert_int_equal(run(args), 3);
    const char *err = slurp("stderr.txt");
    assert_non_null(err);
    print_message("corrupt asset: %s", err);
    assert_non_null(strstr(err, "bad.fur"));
    assert_non_null(strstr(err, "checksum"));
    assert_non_null(strstr(err, "ASSET_OPEN"));
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_furview FURVIEW FURBAKE WORKDIR\n");
        return 1;
    }
    furview = argv[1];
    furbake = argv[2];
    work = argv[3];
    mkdir(work, 0777);
    snprintf(asset, sizeof asset, "%s/sphere.fur", work);
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "'%s' bake builtin:sphere:32 -o '%s' --length 0.15 --hair-radius 0.02 "
             "--hair-size 256 --base-size 64 --color '#966038' -q",
             furbake, asset);
    if (system(cmd) != 0) {
        fprintf(stderr, "%s failed\n", cmd);
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_headless_png),
        cmocka_unit_test(test_headless_sequence),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
