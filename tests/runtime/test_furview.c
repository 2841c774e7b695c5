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

/* Pixels (of 3 channels) that differ by more than 2 levels between two PNGs of one size. */
static int png_diff(const char *a, const char *b)
{
    int w1, h1, w2, h2, n;
    unsigned char *p = stbi_load(a, &w1, &h1, &n, 3), *q = stbi_load(b, &w2, &h2, &n, 3);
    assert_non_null(p);
    assert_non_null(q);
    assert_int_equal(w1, w2);
    assert_int_equal(h1, h2);
    int d = 0;
    for (int i = 0; i < w1 * h1; i++)
        d += abs(p[3 * i] - q[3 * i]) > 2 || abs(p[3 * i + 1] - q[3 * i + 1]) > 2 ||
             abs(p[3 * i + 2] - q[3 * i + 2]) > 2;
    stbi_image_free(p);
    stbi_image_free(q);
    return d;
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
    /* The fur ring must be there (more than half of it lit), and nothing beyond it but
     * antialiased edges. */
    assert_true(lit > disc + 0.5 * (fur - disc) && lit < fur * 1.1);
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
    /* A turning object with moving hair: each frame differs from the first. */
    snprintf(args, sizeof args, "'%s' --headless --size 64x64 --frames 3 --out-dir '%s' --turn 600 "
             "--motion-res 32 -q", asset, dir);
    assert_int_equal(run(args), 0);
    char f0[1100], f2[1100];
    snprintf(f0, sizeof f0, "%s/frame_0000.png", dir);
    snprintf(f2, sizeof f2, "%s/frame_0002.png", dir);
    int changed = png_diff(f0, f2);
    print_message("turning sequence: %d pixels differ between frames 0 and 2\n", changed);
    assert_true(changed > 64 * 64 / 50);
}

/* A scripted turn with --trace: one row a frame, the angle the script says, hair lagging
 * while the turn speeds up, and settling after the stop. */
static void test_motion_trace(void **state)
{
    (void)state;
    char args[4096], csv[1024], png[1024];
    snprintf(csv, sizeof csv, "%s/trace.csv", work);
    snprintf(png, sizeof png, "%s/turn.png", work);
    snprintf(args, sizeof args,
             "'%s' --headless --size 64x64 --frames 300 --turn 180 --turn-accel 360 --stop-at 1.5 "
             "--gravity 0,0,0 --settle 0 --motion-res 64 --trace '%s' --out '%s' -q",
             asset, csv, png);
    assert_int_equal(run(args), 0);
    FILE *f = fopen(csv, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "time,angle_deg,angular_velocity_deg_s,mean_disp,max_disp,"
                              "mean_along_travel,energy\n");
    int rows = 0;
    double ramp_along = 0, stop_angle = 0, last_angle = 0, peak_e = 0, last_e = 0, peak_disp = 0;
    double after_peak = 0;
    while (fgets(line, sizeof line, f)) {
        double t, a, w, md, mx, al, e;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &a, &w, &md, &mx, &al, &e), 7);
        assert_true(fabs(t - rows / 60.0) < 1e-5);
        if (t > 0.1 && t < 0.5)
            ramp_along = fmin(ramp_along, al);
        if (fabs(t - 1.5) < 1e-6)
            stop_angle = a;
        if (t > 1.5 && t < 2.5)
            after_peak = fmax(after_peak, md);
        peak_disp = fmax(peak_disp, md);
        peak_e = fmax(peak_e, e);
        last_angle = a, last_e = e;
        rows++;
    }
    fclose(f);
    print_message("trace: %d rows; angle %.2f deg at the stop (0.5 * 360 * 0.5^2 + 180 * 1 = 225), "
                  "%.2f at the end (+45 braking); along travel %.4f speeding up; mean |s| up to %.4f, %.4f "
                  "swinging after the stop; energy %.4g at the peak, %.4g at the end\n",
                  rows, stop_angle, last_angle, ramp_along, peak_disp, after_peak, peak_e, last_e);
    assert_int_equal(rows, 300);
    assert_true(fabs(stop_angle - 225.0) < 0.05);
    /* it brakes at the same 360 deg/s^2: 0.5 s more, 180^2 / (2 * 360) = 45 deg */
    assert_true(fabs(last_angle - (stop_angle + 45.0)) < 0.05);
    assert_true(ramp_along < -0.02);
    assert_true(after_peak > 0.1);
    assert_true(last_e < 0.01 * peak_e);
}

/* --no-motion draws straight hair: the same as a motion state with no forces (but for a few
 * fin edge pixels, drawn as S-quad strips there); gravity's default changes the picture. */
static void test_no_motion_vs_motion(void **state)
{
    (void)state;
    char args[4096], a[1024], b[1024], c[1024];
    snprintf(a, sizeof a, "%s/straight.png", work);
    snprintf(b, sizeof b, "%s/zero.png", work);
    snprintf(c, sizeof c, "%s/gravity.png", work);
    const char *common = "--headless --size 128x128 --pitch 0 --length 2 --motion-res 64 -q";
    snprintf(args, sizeof args, "'%s' %s --no-motion --out '%s'", asset, common, a);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --gravity 0,0,0 --drag 0 --out '%s'", asset, common, b);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --out '%s'", asset, common, c);
    assert_int_equal(run(args), 0);
    int zero = png_diff(a, b), grav = png_diff(a, c);
    print_message("pixels changed against --no-motion: %d with zero forces, %d with gravity (of %d)\n",
                  zero, grav, 128 * 128);
    assert_true(zero <= 128 * 128 / 200);
    assert_true(grav > 128 * 128 / 20);
}

/* --tint multiplies the base colour: the brown asset (#966038) tinted green shows no red but
 * the specular's (kept tiny here) and the ambient's tint. */
static void test_tint(void **state)
{
    (void)state;
    char args[4096], a[1024], b[1024];
    snprintf(a, sizeof a, "%s/untinted.png", work);
    snprintf(b, sizeof b, "%s/tinted.png", work);
    const char *common = "--headless --size 96x96 --no-motion --specular 0.0001 -q";
    snprintf(args, sizeof args, "'%s' %s --out '%s'", asset, common, a);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --tint 0,1,0 --out '%s'", asset, common, b);
    assert_int_equal(run(args), 0);
    double rg[2];
    for (int k = 0; k < 2; k++) {
        int w, h, n;
        unsigned char *px = stbi_load(k ? b : a, &w, &h, &n, 3);
        assert_non_null(px);
        double r = 0, g = 0;
        for (int i = 0; i < w * h; i++)
            if (abs(px[3 * i] - 48) > 12 || abs(px[3 * i + 1] - 48) > 12) { /* not background */
                r += px[3 * i];
                g += px[3 * i + 1];
            }
        stbi_image_free(px);
        rg[k] = r / g;
    }
    print_message("red / green over the sphere: %.3f untinted, %.3f tinted green\n", rg[0], rg[1]);
    assert_true(rg[0] > 1.2);  /* brown */
    assert_true(rg[1] < 0.15); /* green */
}

static void test_errors(void **state)
{
    (void)state;
    char args[4096], bad[1024];
    assert_int_equal(run("--headless"), 2);
    assert_int_equal(run("x.fur --headless --size 0x5 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --shells 999 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --motion-model spline --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --gravity 1,2 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --dt 0 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --no-motion --trace t.csv --out y.png"), 2);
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
        cmocka_unit_test(test_motion_trace),
        cmocka_unit_test(test_no_motion_vs_motion),
        cmocka_unit_test(test_tint),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
