/* test_furview.c — furview --headless end to end: a PNG of the right size with fur in it,
 * numbered sequences with --out-dir whose frames turn the way the object does (a striped
 * sphere followed frame by frame), usage errors, a corrupt asset refused with the
 * formats reader's message and exit status 3, and a skinned asset's clips (the shared Fox):
 * --clip by name and index, --clip-time, looping, errors. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stb_image.h>
#include <stb_image_write.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

static const char *furview, *furbake, *work, *data;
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

/* furview's framing of the unit sphere with hair of this length (radius R = 1 + length, hair
 * straight): the camera at distance D sees the sphere's outline under a half-angle asin(R / D),
 * and frames it to 0.9 of the 35-degree view's half-height (the square or landscape frames
 * here): tan(asin(R / D)) = 0.9 tan(17.5 deg), so D = R / sin(atan(0.9 tan(17.5 deg))). */
static double unit_distance(double length)
{
    return (1.0 + length) / sin(atan(0.9 * tan(35.0 * 3.14159265358979 / 360.0)));
}

static double unit_radius_px(int size, double length)
{
    return 1.0 / unit_distance(length) / tan(35.0 * 3.14159265358979 / 360.0) * size / 2.0;
}

/* Mean absolute difference (0..255, over the 3 channels) between two PNGs of one size, over the
 * pixels either shows the object in (off the background by more than lit_fraction's margin). */
static double object_error(const char *a, const char *b)
{
    int w1, h1, w2, h2, n;
    unsigned char *p = stbi_load(a, &w1, &h1, &n, 3), *q = stbi_load(b, &w2, &h2, &n, 3);
    assert_non_null(p);
    assert_non_null(q);
    assert_int_equal(w1, w2);
    assert_int_equal(h1, h2);
    double sum = 0;
    int count = 0;
    for (int i = 0; i < w1 * h1; i++) {
        int lit_p = abs(p[3 * i] - 48) > 12 || abs(p[3 * i + 1] - 48) > 12;
        int lit_q = abs(q[3 * i] - 48) > 12 || abs(q[3 * i + 1] - 48) > 12;
        if (!lit_p && !lit_q)
            continue;
        for (int k = 0; k < 3; k++)
            sum += abs(p[3 * i + k] - q[3 * i + k]);
        count += 3;
    }
    stbi_image_free(p);
    stbi_image_free(q);
    return count ? sum / count : 0;
}

/* Block-compressed textures, the bake's default (HAIR RGTC2, BASE BC1), draw what the same bake
 * uncompressed (RG8, RGBA8) draws on a fixed camera: a mean per-pixel error over the object of at
 * most 2/255, and the hair's coverage (the fur alone, --no-base) within 1%. The base colour is a
 * patchwork with grain (BC1 has detail and edges to lose), the hair the default soft silhouette
 * on the map the bake sizes for it (512^2). */
static void test_compressed_textures(void **state)
{
    (void)state;
    char png[1024], cmd[4096];
    snprintf(png, sizeof png, "%s/noise.png", work);
    static unsigned char img[128 * 64 * 3];
    uint32_t x32 = 12345;
    for (int i = 0; i < 128 * 64; i++) {
        int y = i / 128, x = i % 128;
        x32 = x32 * 1664525u + 1013904223u;
        int grain = (int)(x32 >> 28), band = (x / 8 + y / 8) % 2 ? 60 : 0; /* fur-like grain, patches */
        img[3 * i] = (unsigned char)(90 + x / 2 + band + grain);
        img[3 * i + 1] = (unsigned char)(50 + y + band / 2 + grain);
        img[3 * i + 2] = (unsigned char)(30 + (x + y) / 4 + grain);
    }
    assert_true(stbi_write_png(png, 128, 64, 3, img, 128 * 3));
    const char *formats[2] = {"--hair-format rg8 --base-format rgba8", ""};
    const char *names[2] = {"raw", "packed"};
    double cover[2];
    char shot[2][1100], fur_only[2][1100];
    for (int i = 0; i < 2; i++) {
        char fur[1100];
        snprintf(fur, sizeof fur, "%s/%s.fur", work, names[i]);
        snprintf(cmd, sizeof cmd, "'%s' bake builtin:sphere:24 -o '%s' --length 0.15 --hair-radius 0.02 "
                 "--color '%s' %s -q", furbake, fur, png, formats[i]);
        assert_int_equal(system(cmd), 0);
        snprintf(shot[i], sizeof shot[i], "%s/%s.png", work, names[i]);
        snprintf(fur_only[i], sizeof fur_only[i], "%s/%s-fur.png", work, names[i]);
        snprintf(cmd, sizeof cmd, "'%s' --headless --size 160x160 --no-motion --yaw 30 --pitch 20 --out '%s' -q",
                 fur, shot[i]);
        assert_int_equal(run(cmd), 0);
        snprintf(cmd, sizeof cmd, "'%s' --headless --size 160x160 --no-motion --yaw 30 --pitch 20 --no-base "
                 "--out '%s' -q", fur, fur_only[i]);
        assert_int_equal(run(cmd), 0);
        int w, h;
        cover[i] = lit_fraction(fur_only[i], &w, &h);
    }
    double err = object_error(shot[0], shot[1]), err_fur = object_error(fur_only[0], fur_only[1]);
    double dc = fabs(cover[1] - cover[0]) / cover[0];
    print_message("compressed vs uncompressed: mean error %.3f/255 (fur alone %.3f/255), coverage %.4f vs %.4f "
                  "(%.2f%%)\n", err, err_fur, cover[1], cover[0], 100 * dc);
    assert_true(cover[0] > 0.1);
    assert_true(err <= 2.0 && err_fur <= 2.0);
    assert_true(dc <= 0.01);
}

/* The motion grid at 64^2 (not the default 256^2): the same hairs settle the same way, and the
 * settling before frame 0 costs a quarter as much; a quarter second of it (not the default
 * 2 s): what is checked is the framing of the moving fur's ring, not how far it has settled. */
static void test_headless_png(void **state)
{
    (void)state;
    char args[4096], png[1024];
    snprintf(png, sizeof png, "%s/frame.png", work);
    snprintf(args, sizeof args, "'%s' --headless --size 160x120 --shells 24 --motion-res 64 --settle 0.25 --out '%s'",
             asset, png);
    assert_int_equal(run(args), 0);
    int w, h;
    double lit = lit_fraction(png, &w, &h);
    assert_int_equal(w, 160);
    assert_int_equal(h, 120);
    /* The default camera frames the drawn sphere (radius 1 + 0.15 with its hair) into 0.9 of
     * the 35-degree view's height (unit_distance): the unit sphere's disc, and the fur around it. */
    double fov = 35.0 * 3.14159265358979 / 180.0, d = unit_distance(0.15);
    double r_px = 1.0 / d / tan(fov / 2) * h / 2.0;
    double disc = 3.14159265358979 * r_px * r_px / (w * h), fur = disc * 1.15 * 1.15;
    print_message("frame.png: %.3f of the pixels show the furry sphere (disc %.3f, with fur %.3f)\n",
                  lit, disc, fur);
    /* The fur ring must be there (more than half of it lit), and nothing beyond it but
     * antialiased edges. */
    assert_true(lit > disc + 0.5 * (fur - disc) && lit < fur * 1.1);
    /* --strands: the same hairs as strands, over the same disc and ring */
    snprintf(args, sizeof args, "'%s' --headless --size 160x120 --strands --motion-res 64 --settle 0.25 --out '%s'",
             asset, png);
    assert_int_equal(run(args), 0);
    double lit_s = lit_fraction(png, &w, &h);
    print_message("--strands: %.3f of the pixels\n", lit_s);
    assert_true(lit_s > disc + 0.5 * (fur - disc) && lit_s < fur * 1.1);
}

/* The stripe asset: green, with a red meridian band at u 0.70..0.80 (image columns 45..50
 * of 64), which builtin:sphere puts around phi = 270 deg: x = sin(theta) cos(phi) = 0,
 * z = -sin(theta) sin(phi) > 0, the side that faces a camera on +z (libbake/src/primitives.c). */
static char stripe[1024];

/* Screen x (pixels from the image centre, + right) of the centroid of the red stripe's
 * pixels, and how many there are. */
static double stripe_x(const char *png, int *count)
{
    int w, h, n;
    unsigned char *px = stbi_load(png, &w, &h, &n, 3);
    assert_non_null(px);
    double sx = 0;
    int k = 0;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            const unsigned char *q = &px[3 * (j * w + i)];
            if (q[0] > 2 * q[1] && q[0] > 60) {
                sx += i + 0.5 - w / 2.0;
                k++;
            }
        }
    stbi_image_free(px);
    *count = k;
    return k ? sx / k : 0;
}

/* The front of a sphere turned by a degrees about +Y (right-handed: the front moves right,
 * README "turning right") is at x = sin(a) on the unit sphere. Drawn rigid (straight hair),
 * the stripe's centroid moves by r_px sin(a) times the stripe's mean sin(theta) (the pixels
 * near the poles move less), which over the visible band is above 0.5, times the
 * perspective magnification of the near side, at most d / (d - 1): between 0.5 and
 * d / (d - 1) of r_px sin(a) from the first frame, r_px the unit radius in pixels at the
 * centre's depth (plus a pixel: the centroid of a rasterised band). Moving hair lags
 * behind the turn, so there only the direction and the upper bound hold. Every frame the
 * stripe moves right, and consecutive frames differ. Fills xs[frame]. */
static void check_stripe_moves(const char *dir, int frames, double step_deg, int size, double length,
                               int rigid, double *xs)
{
    double d = unit_distance(length), r_px = unit_radius_px(size, length);
    for (int f = 0; f < frames; f++) {
        char png[1100];
        snprintf(png, sizeof png, "%s/frame_%04d.png", dir, f);
        int n;
        double x = stripe_x(png, &n);
        double a = step_deg * f * 3.14159265358979 / 180.0;
        print_message("%s frame %d: stripe of %d px at x %+.2f px (turned %.0f deg; r sin a = %.2f px)\n",
                      dir, f, n, x, step_deg * f, r_px * sin(a));
        assert_true(n > 10);
        xs[f] = x;
        if (f == 0) {
            assert_true(fabs(x) < 1.0); /* facing the camera: centred within a pixel */
            continue;
        }
        assert_true(x > xs[f - 1]); /* moves the way the turn goes, every frame */
        double moved = x - xs[0];
        if (rigid)
            assert_true(moved > 0.5 * r_px * sin(a));
        assert_true(moved < d / (d - 1) * r_px * sin(a) + 1.0);
        char before[1100];
        snprintf(before, sizeof before, "%s/frame_%04d.png", dir, f - 1);
        assert_true(png_diff(before, png) > size * size / 100);
    }
}

static void test_headless_sequence(void **state)
{
    (void)state;
    char args[4096], dir[1024];
    double xs[8], rigid[8];
    /* --spin 15: frames 0, 15, 30, 45 deg, multisampled with alpha-to-coverage (the hair
     * settled for a quarter second: the stripe's motion is checked, not the settle). */
    snprintf(dir, sizeof dir, "%s/seq", work);
    snprintf(args, sizeof args, "'%s' --headless --size 96x96 --frames 4 --out-dir '%s' --yaw 0 --pitch 0 "
             "--spin 15 --no-fins --msaa 4 --a2c --motion-res 64 --settle 0.25 -q", stripe, dir);
    assert_int_equal(run(args), 0);
    check_stripe_moves(dir, 4, 15.0, 96, 0.15, 0, xs);
    /* Without --spin, a still (--no-motion) --out-dir sequence turns by 360 / frames: 45 deg
     * a frame here, the stripe behind the sphere (no red) in frame 4. */
    snprintf(dir, sizeof dir, "%s/seq8", work);
    snprintf(args, sizeof args, "'%s' --headless --size 96x96 --frames 8 --out-dir '%s' --yaw 0 --pitch 0 "
             "--no-motion -q", stripe, dir);
    assert_int_equal(run(args), 0);
    check_stripe_moves(dir, 2, 45.0, 96, 0.15, 1, xs);
    char png[1100];
    snprintf(png, sizeof png, "%s/frame_0004.png", dir);
    int behind;
    stripe_x(png, &behind);
    print_message("%s frame 4 (180 deg): %d red px\n", dir, behind);
    assert_int_equal(behind, 0);
    /* A scripted turn, 600 deg/s from rest at 60 frames a second: 10 deg a frame. The
     * hair's tips keep their world velocity when the turn starts, so the fur's colour trails
     * the same turn drawn rigid (--no-motion --spin 10). Without gravity the hair at rest
     * is straight and settling changes nothing (the same frames byte for byte): --settle 0. */
    snprintf(dir, sizeof dir, "%s/rigid", work);
    snprintf(args, sizeof args, "'%s' --headless --size 96x96 --frames 4 --out-dir '%s' --yaw 0 --pitch 0 "
             "--spin 10 --no-motion -q", stripe, dir);
    assert_int_equal(run(args), 0);
    check_stripe_moves(dir, 4, 10.0, 96, 0.15, 1, rigid);
    snprintf(dir, sizeof dir, "%s/turn", work);
    snprintf(args, sizeof args, "'%s' --headless --size 96x96 --frames 4 --out-dir '%s' --yaw 0 --pitch 0 "
             "--turn 600 --gravity 0,0,0 --motion-res 32 --settle 0 -q", stripe, dir);
    assert_int_equal(run(args), 0);
    check_stripe_moves(dir, 4, 10.0, 96, 0.15, 0, xs);
    for (int f = 1; f < 4; f++)
        assert_true(xs[f] < rigid[f]);
}

/* A scripted turn with --trace: one row a frame, the angle the script says, hair lagging
 * while the turn speeds up, and settling after the stop. The trace is the motion state's,
 * the same at any view size and whatever is drawn (drawing the 300 frames at 64x64 cost five
 * times the run; the same trace, byte for byte, with shells, fins and base drawn at 16x16,
 * cost three times as much under the sanitizers as --no-shells --no-fins --no-base). */
static void test_motion_trace(void **state)
{
    (void)state;
    char args[4096], csv[1024], png[1024];
    snprintf(csv, sizeof csv, "%s/trace.csv", work);
    snprintf(png, sizeof png, "%s/turn.png", work);
    snprintf(args, sizeof args,
             "'%s' --headless --size 16x16 --frames 300 --turn 180 --turn-accel 360 --stop-at 1.5 "
             "--gravity 0,0,0 --settle 0 --motion-res 64 --no-shells --no-fins --no-base --trace '%s' --out '%s' -q",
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
 * fin edge pixels, drawn as S-quad strips there); gravity's default changes the picture. With
 * no forces settling changes nothing (the same frame byte for byte): --settle 0; gravity's
 * half second of settling (not the default 2 s) bends the long hair well past the bound. */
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
    snprintf(args, sizeof args, "'%s' %s --gravity 0,0,0 --drag 0 --settle 0 --out '%s'", asset, common, b);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --settle 0.5 --out '%s'", asset, common, c);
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
    assert_int_equal(run("x.fur --headless --strands --strand-segments 0 --out y.png"), 2);
    assert_int_equal(run("x.fur --headless --strand-segments 65 --out y.png"), 2);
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

/* The shared Fox's clips (Survey 3.41667 s, Walk, Run 1.15833 s: furbake info), the hair
 * straight (--no-motion) so that a frame depends on the pose alone. */
static void test_clips(void **state)
{
    (void)state;
    char fox_src[1024], fox[1100], cmd[4096], args[4096];
    snprintf(fox_src, sizeof fox_src, "%s/gltf/Fox/Fox.gltf", data);
    struct stat st;
    if (stat(fox_src, &st) != 0) {
        print_message("skipped: %s is missing (the shared test data)\n", fox_src);
        skip();
    }
    snprintf(fox, sizeof fox, "%s/fox.fur", work);
    snprintf(cmd, sizeof cmd, "'%s' bake '%s' -o '%s' --hair-size 256 --base-size 128 -q", furbake,
             fox_src, fox);
    assert_int_equal(system(cmd), 0);
    const char *common = "--headless --size 96x64 --yaw 90 --no-motion --scale 0.01 -q";
    char a[1200], b[1200], c[1200], d[1200], e[1200];
    snprintf(a, sizeof a, "%s/run-0.5.png", work);
    snprintf(b, sizeof b, "%s/run-0.3+12.png", work);
    snprintf(c, sizeof c, "%s/run-looped.png", work);
    snprintf(d, sizeof d, "%s/run-0.png", work);
    snprintf(e, sizeof e, "%s/index-2.png", work);
    /* the pose at 0.5 s directly, and 12 frames of 1/60 s after 0.3 s: the same pose */
    snprintf(args, sizeof args, "'%s' %s --clip Run --clip-time 0.5 --out '%s'", fox, common, a);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --clip Run --clip-time 0.3 --frames 13 --dt 0.01666667 "
             "--out '%s'", fox, common, b);
    assert_int_equal(run(args), 0);
    /* one whole clip later: the clip loops */
    snprintf(args, sizeof args, "'%s' %s --clip Run --clip-time %.5f --out '%s'", fox, common,
             0.5 + 1.15833, c);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --clip Run --out '%s'", fox, common, d);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "'%s' %s --clip 2 --clip-time 0.5 --out '%s'", fox, common, e);
    assert_int_equal(run(args), 0);
    int w, h;
    double lit = lit_fraction(a, &w, &h);
    int moved = png_diff(a, d), same = png_diff(a, b), looped = png_diff(a, c), index = png_diff(a, e);
    print_message("Run: %.0f%% lit; 0.5 s against 0 s: %d pixels differ; 0.3 s + 12 frames: %d; "
                  "a clip later: %d; clip index 2: %d\n", 100 * lit, moved, same, looped, index);
    assert_true(lit > 0.05);
    assert_true(moved > 50);  /* the fox is in another pose */
    assert_true(same <= 3);   /* time advances by --dt per frame */
    assert_true(looped <= 3); /* wraps at the clip's duration */
    assert_int_equal(index, 0); /* clip 2 is Run */
    snprintf(args, sizeof args, "'%s' %s --clip Gallop --out '%s'", fox, common, a);
    assert_int_equal(run(args), 2);
    char *err = slurp("stderr.txt");
    assert_non_null(strstr(err, "no clip 'Gallop'"));
    assert_non_null(strstr(err, "'Survey'"));
    snprintf(args, sizeof args, "'%s' %s --clip 3 --out '%s'", fox, common, a);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "'%s' %s --clip Run --out '%s'", asset, common, a);
    assert_int_equal(run(args), 2);
    assert_non_null(strstr(slurp("stderr.txt"), "has no skin"));
}

/* The object's bounding box in a frame: pixels that differ from the background (0.03 linear,
 * 48 in sRGB) by more than 12 levels. Returns how many; box[] = x0, y0, x1, y1 (inclusive). */
static int object_box(const char *png, int *w, int *h, int box[4])
{
    int n, k = 0;
    unsigned char *px = stbi_load(png, w, h, &n, 3);
    assert_non_null(px);
    box[0] = *w;
    box[1] = *h;
    box[2] = box[3] = -1;
    for (int j = 0; j < *h; j++)
        for (int i = 0; i < *w; i++) {
            const unsigned char *q = &px[3 * (j * *w + i)];
            if (abs(q[0] - 48) > 12 || abs(q[1] - 48) > 12 || abs(q[2] - 48) > 12) {
                box[0] = i < box[0] ? i : box[0];
                box[1] = j < box[1] ? j : box[1];
                box[2] = i > box[2] ? i : box[2];
                box[3] = j > box[3] ? j : box[3];
                k++;
            }
        }
    stbi_image_free(px);
    return k;
}

/* How much of the frame the box fills (its larger dimension, each as a share of the frame's),
 * and that it is centred (within 4% of the frame) and clear of the frame's edges. */
static double check_filled(const char *what, const int box[4], int w, int h)
{
    double fx = (box[2] - box[0] + 1.0) / w, fy = (box[3] - box[1] + 1.0) / h, f = fx > fy ? fx : fy;
    double cx = 0.5 * (box[0] + box[2] + 1.0) / w - 0.5, cy = 0.5 * (box[1] + box[3] + 1.0) / h - 0.5;
    print_message("%s: box %d,%d..%d,%d of %dx%d: %.3f x %.3f of the frame, centre off by %+.3f, %+.3f\n", what,
                  box[0], box[1], box[2], box[3], w, h, fx, fy, cx, cy);
    assert_true(box[0] > 0 && box[1] > 0 && box[2] < w - 1 && box[3] < h - 1);
    assert_true(fabs(cx) < 0.04 && fabs(cy) < 0.04);
    return f;
}

/* A unit quad (z = 0, normal +z, UVs [0,1]^2) skinned to one joint whose clip "Slide" moves it
 * from x = 0 to x = 2 over 1 s (LINEAR): the quad at rest covers x 0..1, over the clip 0..3. */
typedef struct slide_bin {
    float pos[4][3], nrm[4][3], uv[4][2];
    uint8_t jnt[4][4];
    float wgt[4][4];
    float times[2], moves[2][3];
    uint16_t idx[6];
} slide_bin;

static void write_slide(const char *gltf, const char *bin_name)
{
    slide_bin b = {
        {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
        {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}},
        {{0, 0}, {1, 0}, {1, 1}, {0, 1}},
        {{0}, {0}, {0}, {0}},
        {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}},
        {0, 1},
        {{0, 0, 0}, {2, 0, 0}},
        {0, 1, 2, 0, 2, 3},
    };
    char path[1100];
    snprintf(path, sizeof path, "%s/%s", work, bin_name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(&b, sizeof b, 1, f), 1);
    assert_int_equal(fclose(f), 0);
    f = fopen(gltf, "w");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
            "\"nodes\":[{\"mesh\":0,\"skin\":0},{\"name\":\"A\"}],\"skins\":[{\"joints\":[1]}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
            "\"TEXCOORD_0\":2,\"JOINTS_0\":3,\"WEIGHTS_0\":4},\"indices\":5}]}],"
            "\"animations\":[{\"name\":\"Slide\",\"samplers\":[{\"input\":6,\"output\":7,\"interpolation\":\"LINEAR\"}],"
            "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}]}],"
            "\"buffers\":[{\"uri\":\"%s\",\"byteLength\":%zu}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":32},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":16},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":64},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":12},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":8},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":24}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[1,1,0]},"
            "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":2,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
            "{\"bufferView\":3,\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":4,\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":5,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"},"
            "{\"bufferView\":6,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"
            "{\"bufferView\":7,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}]}",
            bin_name, sizeof b, offsetof(slide_bin, pos), offsetof(slide_bin, nrm), offsetof(slide_bin, uv),
            offsetof(slide_bin, jnt), offsetof(slide_bin, wgt), offsetof(slide_bin, idx),
            offsetof(slide_bin, times), offsetof(slide_bin, moves));
    assert_int_equal(fclose(f), 0);
}

/* The default camera frames what is drawn, as a model viewer does: the object's larger
 * projected dimension fills 0.8..0.95 of the frame (furview aims at 0.9; the hair's thin
 * tips may not reach the threshold), centred. A still sphere at the default yaw and pitch
 * (the old fit, the bounding sphere of the box with 15% margin, filled 0.45); and a skinned
 * quad whose clip slides it two widths to the right: framed over the whole clip, so its
 * frames together fill the frame and none leaves it (the rest pose's fit would lose the
 * quad past the frame's right edge). */
static void test_framing(void **state)
{
    (void)state;
    char png[1200], args[4096], cmd[4096], gltf[1100], fur[1100], dir[1100];
    int w, h, box[4];
    snprintf(png, sizeof png, "%s/framed.png", work);
    snprintf(args, sizeof args, "'%s' --headless --size 160x120 --no-motion --out '%s' -q", asset, png);
    assert_int_equal(run(args), 0);
    assert_true(object_box(png, &w, &h, box) > 100);
    double f = check_filled("sphere, default camera", box, w, h);
    assert_true(f >= 0.8 && f <= 0.95);

    snprintf(gltf, sizeof gltf, "%s/slide.gltf", work);
    snprintf(fur, sizeof fur, "%s/slide.fur", work);
    write_slide(gltf, "slide.bin");
    snprintf(cmd, sizeof cmd, "'%s' bake '%s' -o '%s' --hair-size 64 --base-size 16 --length 0.05 "
             "--color '#c08040' -q", furbake, gltf, fur);
    assert_int_equal(system(cmd), 0);
    /* frames at clip times 0, 0.2475, ..., 0.99 s: the quad at x 0..1 up to 1.98..2.98 */
    snprintf(dir, sizeof dir, "%s/slide", work);
    snprintf(args, sizeof args, "'%s' --headless --size 160x120 --no-motion --yaw 0 --pitch 0 --spin 0 "
             "--clip Slide --frames 5 --dt 0.2475 --out-dir '%s' -q", fur, dir);
    assert_int_equal(run(args), 0);
    int all[4] = {1 << 30, 1 << 30, -1, -1}, first_x1 = 0;
    for (int k = 0; k < 5; k++) {
        snprintf(png, sizeof png, "%s/frame_%04d.png", dir, k);
        assert_true(object_box(png, &w, &h, box) > 50);
        char what[64];
        snprintf(what, sizeof what, "slide frame %d", k);
        print_message("%s: x %d..%d\n", what, box[0], box[2]);
        assert_true(box[0] > 0 && box[1] > 0 && box[2] < w - 1 && box[3] < h - 1);
        if (k == 0)
            first_x1 = box[2];
        else
            assert_true(box[0] > all[0]); /* it slides right */
        all[0] = box[0] < all[0] ? box[0] : all[0];
        all[1] = box[1] < all[1] ? box[1] : all[1];
        all[2] = box[2] > all[2] ? box[2] : all[2];
        all[3] = box[3] > all[3] ? box[3] : all[3];
    }
    f = check_filled("slide, all frames", all, w, h);
    assert_true(f >= 0.8 && f <= 0.95);
    /* the first frame's quad is a third of the clip's sweep (1 of 2.98 units, less perspective) */
    double third = (double)(first_x1 - all[0] + 1) / (all[2] - all[0] + 1);
    print_message("slide: the first frame's quad is %.3f of the sweep\n", third);
    assert_true(third > 0.25 && third < 0.42);
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: test_furview FURVIEW FURBAKE WORKDIR DATADIR\n");
        return 1;
    }
    furview = argv[1];
    furbake = argv[2];
    work = argv[3];
    data = argv[4];
    mkdir(work, 0777);
    snprintf(asset, sizeof asset, "%s/sphere.fur", work);
    char cmd[4096];
    /* The hair as baked before the soft-silhouette defaults (taper 0.5, one length): the
     * pictures compared below count fin-edge pixels, which pointed, varied tips multiply. */
    snprintf(cmd, sizeof cmd,
             "'%s' bake builtin:sphere:32 -o '%s' --length 0.15 --hair-radius 0.02 "
             "--taper 0.5 --length-variation 0 --hair-size 256 --base-size 64 --color '#966038' -q",
             furbake, asset);
    if (system(cmd) != 0) {
        fprintf(stderr, "%s failed\n", cmd);
        return 1;
    }
    char png[1100];
    snprintf(png, sizeof png, "%s/stripe.png", work);
    static unsigned char img[64 * 32 * 3];
    for (int y = 0; y < 32; y++)
        for (int x = 0; x < 64; x++) {
            unsigned char *q = &img[3 * (y * 64 + x)];
            int red = x >= 45 && x <= 50;
            q[0] = red ? 230 : 20;
            q[1] = red ? 20 : 160;
            q[2] = 20;
        }
    snprintf(stripe, sizeof stripe, "%s/stripe.fur", work);
    snprintf(cmd, sizeof cmd,
             "'%s' bake builtin:sphere:32 -o '%s' --length 0.15 --hair-radius 0.02 "
             "--taper 0.5 --length-variation 0 --hair-size 256 --base-size 64 --color '%s' -q",
             furbake, stripe, png);
    if (!stbi_write_png(png, 64, 32, 3, img, 64 * 3) || system(cmd) != 0) {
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
        cmocka_unit_test(test_clips),
        cmocka_unit_test(test_framing),
        cmocka_unit_test(test_compressed_textures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
