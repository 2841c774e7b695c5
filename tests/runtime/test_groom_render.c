/* test_groom_render.c — measured properties of fins and groomed fur on llvmpipe (256x256,
 * orthographic, linear float target): shells and fins against explicit strands of the same
 * hairs. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"

#include <stb_image_write.h>

#define SIZE 256
#define R_SPHERE 1.0
#define L_HAIR 0.3

static furrt *rt;
static furrt_asset *dense, *sparse, *combed_t, *combed_b, *unleaned, *plain, *cli_down, *cli_x,
    *clumped, *curled, *sparse_curled, *comb_mapped;
static furrt *rt_fragment; /* FURRT_GROOM_PER_FRAGMENT */
static furrt_asset *deflt, *deflt_combed, *deflt_curled, *deflt_clumped, *fine_x, *fine_x_ref,
    *fine_curled, *fine_curled_ref, *fine_clumped, *fine_clumped_ref, *split, *split_ref,
    *split_clumped, *split_clumped_ref;
static char dense_path[1024], sparse_path[1024], default_path[1024], down_path[1024];
static char fine_x_path[1024];

static const float *px(const float *img, int i, int j) { return img + 4 * ((size_t)j * SIZE + i); }

/* A close view of the right-hand silhouette: x in [1.0, 1.4], y in [-0.2, 0.2]. */
#define SIL_CX 1.2f
#define SIL_HALF 0.2f

/* Coverage (alpha) across the right-hand silhouette, in tenths of the hair length out from
 * the sphere, over the pixels within 0.15 of the equator (where the view is a side view). */
static void silhouette_profile_of(furrt *r, const furrt_asset *a, bool strands, bool no_fins,
                                  double prof[10], double *gaps)
{
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .strands = strands,
                         .disable_fins = no_fins};
    harness_ortho_at(&d, SIL_CX, 0.0f, SIL_HALF);
    assert_int_equal(harness_render(r, a, &d, NULL), FURRT_OK);
    int n[10] = {0}, mid = 0, open = 0;
    for (int k = 0; k < 10; k++)
        prof[k] = 0.0;
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, SIL_HALF, &x, &y);
            double h = (sqrt(x * x + y * y) - R_SPHERE) / L_HAIR;
            if (h < 0.0 || h >= 1.0 || fabs(y) > 0.15)
                continue;
            int k = (int)(h * 10.0);
            float al = px(H.img, i, j)[3];
            prof[k] += al;
            n[k]++;
            if (h >= 0.4 && h < 0.6) {
                mid++;
                open += al < 0.1f;
            }
        }
    for (int k = 0; k < 10; k++)
        prof[k] /= n[k] > 0 ? n[k] : 1;
    *gaps = (double)open / (mid > 0 ? mid : 1);
}
static void silhouette_profile(const furrt_asset *a, bool strands, double prof[10], double *gaps)
{
    silhouette_profile_of(rt, a, strands, false, prof, gaps);
}

/* The two silhouette renders of the last compare_profiles (shells + fins, strands). */
static float *last_shells, *last_strands;

/* Per pixel: the mean, over the fur pixels of the silhouette view (as silhouette_profile
 * picks them), of |coverage of shells + fins - coverage of the strands|, each averaged over
 * the w x w pixels around it. */
static double pixel_difference(int w)
{
    double sum = 0;
    int m = 0;
    for (int j = 0; j + w <= SIZE; j++)
        for (int i = 0; i + w <= SIZE; i++) {
            double x, y;
            harness_pixel_xy(i + w / 2, j + w / 2, SIL_HALF, &x, &y);
            double h = (sqrt(x * x + y * y) - R_SPHERE) / L_HAIR;
            if (h < 0.0 || h >= 1.0 || fabs(y) > 0.15)
                continue;
            double a = 0, b = 0;
            for (int jj = j; jj < j + w; jj++)
                for (int ii = i; ii < i + w; ii++) {
                    a += last_shells[4 * ((size_t)jj * SIZE + ii) + 3];
                    b += last_strands[4 * ((size_t)jj * SIZE + ii) + 3];
                }
            sum += fabs(a - b) / (w * w);
            m++;
        }
    return sum / (m > 0 ? m : 1);
}

/* Both profiles; returns the largest difference. */
static double compare_profiles(const furrt_asset *a, const char *what, double gaps[2])
{
    double ps[10], pr[10];
    silhouette_profile(a, false, ps, &gaps[0]);
    free(last_shells);
    last_shells = harness_copy();
    silhouette_profile(a, true, pr, &gaps[1]);
    free(last_strands);
    last_strands = harness_copy();
    double worst = 0.0;
    print_message("%s: coverage across the silhouette (shells+fins / strands)\n", what);
    for (int k = 0; k < 10; k++) {
        print_message("  %.1f..%.1f L: %.3f / %.3f\n", k / 10.0, (k + 1) / 10.0, ps[k], pr[k]);
        worst = fmax(worst, fabs(ps[k] - pr[k]));
    }
    print_message("  largest difference %.3f (at most 0.15); at 0.4..0.6 L %.3f / %.3f of the "
                  "pixels have alpha < 0.1\n", worst, gaps[0], gaps[1]);
    return worst;
}

/* Shells and fins against the strands of the same hairs: the coverage profile across the
 * silhouette agrees within 0.15 at every tenth of the hair length on the default shape (pointed
 * tips of varied length: soft, with gaps between the hairs from mid-length on), combed and
 * curled, and on dense fur of the pinned shape (solid out to 0.7 of the length: a grazing ray
 * crosses a few hundred hairs). On sparse fur the strands leave gaps at mid-length and
 * shells + fins leave as many (within 0.1 of the pixels); there the profile agrees within 0.2:
 * the fins fade in over the lowest quarter of the hair (so that they draw no line along the
 * silhouette), which thin fur shows at its roots.
 * Per pixel: N shells place a hair's coverage along it in steps of L / N (a shell fragment
 * stands for the hair between it and the next), so below that scale the two renders cannot
 * agree and above it they must as the profile does: coverage averaged over windows of
 * L / N (rounded up to whole pixels: 0.3 / 32 world units are 6 pixels here) differs from the
 * strands' by at most 0.15 on average over the fur. */
static void test_profile_matches_strands(void **state)
{
    (void)state;
    double g[2];
    const int shells = 32; /* silhouette_profile's */
    int win = (int)ceil(L_HAIR / shells / (2.0 * SIL_HALF / SIZE));
    const furrt_asset *shapes[3] = {deflt, deflt_combed, deflt_curled};
    const char *names[3] = {"default shape", "default shape, --comb 0,-1,0",
                            "default shape, --curl 2 --curl-radius 0.03"};
    for (int k = 0; k < 3; k++) {
        double worst = compare_profiles(shapes[k], names[k], g);
        double px = pixel_difference(win), px1 = pixel_difference(1);
        print_message("  per pixel: mean |difference| %.3f over %dx%d windows (at most 0.15), "
                      "%.3f pixel by pixel\n", px, win, win, px1);
        assert_true(worst <= 0.15);
        assert_true(px <= 0.15);
    }
    assert_true(compare_profiles(dense, "dense (pinned shape)", g) <= 0.15);
    assert_true(compare_profiles(sparse, "sparse (pinned shape)", g) <= 0.2);
    assert_true(g[1] > 0.15);             /* the strands have gaps */
    assert_true(fabs(g[0] - g[1]) < 0.1); /* and shells + fins as many */
}

/* Where a silhouette profile first falls to c, in tenths of L: linear between the bins'
 * centres ((k + 0.5) tenths); 10 when it never does. */
static double profile_crossing(const double prof[10], double c)
{
    if (prof[0] <= c)
        return 0.5;
    for (int k = 1; k < 10; k++)
        if (prof[k] <= c)
            return (k - 0.5) + (prof[k - 1] - c) / (prof[k - 1] - prof[k]);
    return 10.0;
}

/* A bake with no shape options has a soft silhouette: the coverage across it falls from 0.9
 * to 0.1 over at least a fifth of the hair length (pointed tips of varied length), in the
 * shells and fins and in the strands of the same hairs; half-tapered hairs of one length (the
 * pinned shape, the defaults before) fall within a tenth. */
static void test_default_silhouette_soft(void **state)
{
    (void)state;
    const furrt_asset *assets[2] = {deflt, dense};
    const char *names[2] = {"default shape", "pinned shape"};
    double span[2][2];
    for (int a = 0; a < 2; a++)
        for (int strands = 0; strands < 2; strands++) {
            double prof[10], gaps;
            silhouette_profile(assets[a], strands, prof, &gaps);
            double h90 = profile_crossing(prof, 0.9) / 10.0, h10 = profile_crossing(prof, 0.1) / 10.0;
            span[a][strands] = h10 - h90;
            print_message("%s, %s: 0.9 at %.2f L, 0.1 at %.2f L: over %.2f L\n", names[a],
                          strands ? "strands" : "shells+fins", h90, h10, h10 - h90);
        }
    assert_true(span[0][0] >= 0.2);
    assert_true(span[0][1] >= 0.2);
    assert_true(span[1][0] < span[0][0]);
}

/* The luminance's structure tensor over the body seen face-on (within 0.7 of the centre):
 * the hairs' direction on screen (degrees, [0, 180): perpendicular to the dominant gradient)
 * and the coherence (l1 - l2) / (l1 + l2), 0 for no preferred direction. */
static double hair_direction_in(const furrt_asset *a, int side, double *coherence);
static double hair_direction(const furrt_asset *a, double *coherence)
{
    return hair_direction_in(a, 0, coherence);
}

/* The same over one half of the body: side -1 the left (x < 0), +1 the right, 0 both. */
static double hair_direction_in(const furrt_asset *a, int side, double *coherence)
{
    furrt_draw_desc d = {.shell_count = 32};
    harness_ortho(&d, 1.4f);
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    double jxx = 0, jyy = 0, jxy = 0;
    for (int j = 1; j + 1 < SIZE; j++)
        for (int i = 1; i + 1 < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, 1.4f, &x, &y);
            if (x * x + y * y > 0.49 || (side < 0 && x > -0.05) || (side > 0 && x < 0.05))
                continue;
#define LUM(ii, jj) (0.2126 * px(H.img, ii, jj)[0] + 0.7152 * px(H.img, ii, jj)[1] + \
                     0.0722 * px(H.img, ii, jj)[2])
            double gx = LUM(i + 1, j) - LUM(i - 1, j);
            double gy = LUM(i, j - 1) - LUM(i, j + 1); /* rows run down, y up */
#undef LUM
            jxx += gx * gx, jyy += gy * gy, jxy += gx * gy;
        }
    double tr = jxx + jyy, disc = sqrt((jxx - jyy) * (jxx - jyy) + 4 * jxy * jxy);
    *coherence = tr > 0 ? disc / tr : 0.0;
    double grad = 0.5 * atan2(2 * jxy, jxx - jyy) * 180.0 / H_PI;
    double dir = fmod(grad + 90.0 + 360.0, 180.0);
    return dir;
}

/* Difference of two directions modulo 180 degrees, in [0, 90]. */
static double angle_diff(double a, double b)
{
    double d = fmod(fabs(a - b), 180.0);
    return d > 90.0 ? 180.0 - d : d;
}

/* The screen directions (orthographic from +z) of T and B at the vertex nearest the view
 * centre, from the asset's own VTAN and VNRM (B = w cross(N, T), FORMAT.md "GROM"). */
static void front_frame(const char *path, double *t_deg, double *b_deg)
{
    fur_asset *fa = NULL;
    assert_int_equal(fur_open_file(path, &fa, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(fa);
    uint32_t best = 0;
    for (uint32_t i = 0; i < v->params->vertex_count; i++)
        if (v->positions[3 * i + 2] > v->positions[3 * best + 2])
            best = i;
    const float *t = v->tangents + 4 * (size_t)best, *n = v->normals + 3 * (size_t)best;
    double bx = t[3] * (n[1] * t[2] - n[2] * t[1]), by = t[3] * (n[2] * t[0] - n[0] * t[2]);
    *t_deg = fmod(atan2(t[1], t[0]) * 180.0 / H_PI + 360.0, 180.0);
    *b_deg = fmod(atan2(by, bx) * 180.0 / H_PI + 360.0, 180.0);
    fur_close(fa);
}

/* A lean of 60 degrees along T (or B) everywhere: face-on, the hairs run along T's (B's)
 * screen direction, coherently; straight hair has no preferred direction. */
static void test_comb_direction(void **state)
{
    (void)state;
    double td, bd, ct, cb, c0, cu;
    front_frame(dense_path, &td, &bd);
    double dt = hair_direction(combed_t, &ct);
    double db = hair_direction(combed_b, &cb);
    hair_direction(dense, &c0);
    hair_direction(unleaned, &cu);
    print_message("T on screen %.1f deg, B %.1f deg; combed along T: hairs at %.1f deg "
                  "(coherence %.2f), along B: %.1f deg (%.2f); straight: coherence %.2f, "
                  "a zero groom %.2f\n", td, bd, dt, ct, db, cb, c0, cu);
    /* The bake's own comb (furbake bake --comb): seen from +z the front's tangent plane is
     * the screen, so --comb 0,-1,0 leans the hair down it (vertical, 90 deg) and --comb 1,0,0
     * along it (horizontal, 0 deg). */
    double cv, ch;
    double dv = hair_direction(cli_down, &cv), dh = hair_direction(cli_x, &ch);
    print_message("--comb 0,-1,0 --lean 60: hairs at %.1f deg (coherence %.2f); --comb 1,0,0: "
                  "%.1f deg (%.2f)\n", dv, cv, dh, ch);
    /* --comb 1,0,0 on a finer sphere, whose shells take the lean from the vertices (groom.c:
     * it is linear over its triangles; test_runtime_api sees the programs built for it). */
    double cf, df = hair_direction(fine_x, &cf);
    print_message("--comb 1,0,0 on builtin:sphere:256, lean from the vertices: %.1f deg (%.2f)\n", df, cf);
    assert_true(angle_diff(dv, 90.0) < 15.0 && cv > 0.3);
    assert_true(angle_diff(dh, 0.0) < 15.0 && ch > 0.3);
    assert_true(angle_diff(df, 0.0) < 15.0 && cf > 0.3);
    assert_true(angle_diff(dt, td) < 15.0);
    assert_true(angle_diff(db, bd) < 15.0);
    assert_true(ct > 0.3 && cb > 0.3);
    assert_true(c0 < 0.15 && cu < 0.15);
}

/* A groom of zero lean, no clumps and no curl draws exactly what the same asset without
 * GROM and GSHP draws, fins, shells and strands. */
static void test_zero_groom_draws_straight(void **state)
{
    (void)state;
    for (int strands = 0; strands < 2; strands++) {
        furrt_draw_desc d = {.shell_count = 32, .strands = strands};
        harness_ortho(&d, 1.4f);
        assert_int_equal(harness_render(rt, plain, &d, NULL), FURRT_OK);
        float *a = harness_copy();
        assert_int_equal(harness_render(rt, unleaned, &d, NULL), FURRT_OK);
        double mx = 0;
        for (int k = 0; k < SIZE * SIZE * 4; k++)
            mx = fmax(mx, fabs(a[k] - H.img[k]));
        print_message("zero groom vs none%s: largest difference %.6f\n",
                      strands ? ", strands" : "", mx);
        assert_true(mx == 0.0);
        free(a);
    }
}

/* Along the right-hand silhouette near the tips (0.75..0.95 of the hair length out), the
 * coverage in bins of 0.02 world units along y (|y| < 0.18): its spread across bins. */
static furrt_motion *at_rest; /* tip_spread and face_cover draw with it when set */

static double tip_spread(const furrt_asset *a, bool strands)
{
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .strands = strands,
                         .motion = at_rest};
    harness_ortho_at(&d, SIL_CX, 0.0f, SIL_HALF);
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    enum { BINS = 18 };
    double sum[BINS] = {0};
    int n[BINS] = {0};
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, SIL_HALF, &x, &y);
            double h = (sqrt(x * x + y * y) - R_SPHERE) / L_HAIR;
            int b = (int)floor((y + 0.18) / 0.02);
            if (h < 0.75 || h > 0.95 || b < 0 || b >= BINS)
                continue;
            sum[b] += px(H.img, i, j)[3];
            n[b]++;
        }
    double m = 0, m2 = 0;
    for (int b = 0; b < BINS; b++) {
        double v = sum[b] / (n[b] ? n[b] : 1);
        m += v / BINS;
        m2 += v * v / BINS;
    }
    return sqrt(fmax(m2 - m * m, 0.0));
}

/* Clumps gather the tips toward their clump's centre: near the tips the silhouette's coverage
 * comes in tufts with gaps between them, so it varies along the silhouette far more than
 * unclumped fur's, in the strands and in shells + fins alike; and across the silhouette shells +
 * fins still follow the strands within 0.15. */
static void test_clumps_leave_gaps(void **state)
{
    (void)state;
    double g[2];
    double wc = compare_profiles(deflt_clumped, "default shape, clumped (--clump-size 0.15 "
                                 "--clump 0.8)", g);
    double s0 = tip_spread(dense, false), s1 = tip_spread(clumped, false);
    double r0 = tip_spread(dense, true), r1 = tip_spread(clumped, true);
    print_message("coverage spread along the silhouette near the tips: unclumped %.3f "
                  "(strands %.3f), clumped %.3f (strands %.3f)\n", s0, r0, s1, r1);
    assert_true(wc <= 0.15);
    assert_true(r1 > 1.5 * r0); /* the strands' tufts */
    assert_true(s1 > 1.3 * s0); /* and the shells' (weaker: 32 shells blur a tuft's edge) */
}

/* Where the lean is linear over every triangle (groom.c), the shells trace back per vertex and
 * the fragments interpolate the root; clumped, where also every triangle is under a third of a
 * clump cell, they find the clump there too (the nearest two centres and the distance to the
 * clump's edge at the vertices; the bisector of the two tested per fragment: exact but for
 * the triangles at a corner of three clumps). On sphere:256 at 512 texels the shells (fins off:
 * they are the same either way) draw what the per-fragment trace (FURRT_GROOM_PER_FRAGMENT, the
 * texture's lean) draws: the silhouette's profile within 0.01 (0.005 curled), its coverage over
 * windows of L / 32 (6 pixels) within 0.02 combed (the vertex lean's own: 0.0145 before the
 * trace moved to the vertices), 0.002 curled, 0.008 clumped and curled, the gaps between the
 * tufts alike; face-on at most 0.5% of the pixels differ by more than 0.25. Seen: combed 0.004,
 * 0.0132, 7 of 21272 pixels; curled 0 (no lean: the same sums); clumped 0.006, 0.0043, 74.
 * Broken, they fail: the trace's sign flipped (combed 0.169, 946 pixels); the curl's basis
 * columns swapped (curled 0.108); the clump without the edge distance (0.011), without the
 * bisector (0.025); the curl's phase a quarter turn off (0.067); the level of detail from the
 * root's derivatives instead of the fragment's own (coarse levels keep their tallest hairs:
 * combed 0.267). */
typedef struct path_difference {
    double profile, windows, gaps[2]; /* largest profile difference, window mean, gaps v / f */
    int off, disc;                    /* face-on: pixels off by more than 0.25, of disc */
} path_difference;

/* The pixels within 0.9 of the centre of an orthographic view of half 1.4 whose coverage
 * differs by more than 0.25 between the image first and the last render (H.img); *disc: those
 * compared. pixels_off: so between a drawn by ra with da and b drawn by rb with db. */
static int alpha_off(const float *first, int *disc)
{
    int off = 0;
    *disc = 0;
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, 1.4f, &x, &y);
            if (x * x + y * y > 0.81)
                continue;
            off += fabs(px(first, i, j)[3] - px(H.img, i, j)[3]) > 0.25;
            ++*disc;
        }
    return off;
}
static int pixels_off(furrt *ra, const furrt_asset *a, const furrt_draw_desc *da, furrt *rb,
                      const furrt_asset *b, const furrt_draw_desc *db, int *disc)
{
    assert_int_equal(harness_render(ra, a, da, NULL), FURRT_OK);
    float *first = harness_copy();
    assert_int_equal(harness_render(rb, b, db, NULL), FURRT_OK);
    int off = alpha_off(first, disc);
    free(first);
    return off;
}

/* a's shells drawn by rt (per vertex where groom.c allows) against ref's, the same asset in
 * rt_fragment (the fins are the same either way). */
static path_difference paths_compared(const furrt_asset *a, const furrt_asset *ref, const char *what)
{
    path_difference r = {0};
    double pv[10], pf[10];
    int win = (int)ceil(L_HAIR / 32 / (2.0 * SIL_HALF / SIZE));
    silhouette_profile_of(rt, a, false, true, pv, &r.gaps[0]);
    float *vertex = harness_copy();
    silhouette_profile_of(rt_fragment, ref, false, true, pf, &r.gaps[1]);
    print_message("%s: coverage across the silhouette (per vertex / per fragment)\n", what);
    for (int k = 0; k < 10; k++) {
        print_message("  %.1f..%.1f L: %.3f / %.3f\n", k / 10.0, (k + 1) / 10.0, pv[k], pf[k]);
        r.profile = fmax(r.profile, fabs(pv[k] - pf[k]));
    }
    int n = 0;
    double sum = 0.0;
    for (int j = 0; j + win <= SIZE; j += win)
        for (int i = 0; i + win <= SIZE; i += win) {
            double x = 0.0, y = 0.0;
            for (int v = j; v < j + win; v++)
                for (int u = i; u < i + win; u++) {
                    x += px(vertex, u, v)[3];
                    y += px(H.img, u, v)[3];
                }
            if (x + y > 0.0) {
                sum += fabs(x - y) / (win * win);
                n++;
            }
        }
    free(vertex);
    r.windows = n ? sum / n : 1.0;
    /* face-on */
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .disable_fins = true};
    harness_ortho(&d, 1.4f);
    r.off = pixels_off(rt, a, &d, rt_fragment, ref, &d, &r.disc);
    print_message("  largest difference %.3f, mean |difference| %.4f over %dx%d windows, gaps %.3f / "
                  "%.3f; face-on %d of %d pixels off by more than 0.25\n", r.profile, r.windows, win, win,
                  r.gaps[0], r.gaps[1], r.off, r.disc);
    return r;
}

static void test_per_vertex_trace(void **state)
{
    (void)state;
    path_difference x = paths_compared(fine_x, fine_x_ref, "sphere:256, --comb 1,0,0");
    path_difference u = paths_compared(fine_curled, fine_curled_ref, "sphere:256, default shape, "
                                       "--curl 2 --curl-radius 0.03");
    path_difference c = paths_compared(fine_clumped, fine_clumped_ref, "sphere:256, default shape, "
                                       "--clump-size 0.15 --clump 0.8 --curl 2 --curl-radius 0.03");
    assert_true(x.profile <= 0.01);
    assert_true(x.windows <= 0.02);
    assert_true(x.off <= x.disc / 200);
    assert_true(u.profile <= 0.005);
    assert_true(u.windows <= 0.002);
    assert_true(u.off <= u.disc / 200);
    assert_true(c.profile <= 0.01);
    assert_true(c.windows <= 0.008);
    assert_true(fabs(c.gaps[0] - c.gaps[1]) <= 0.01);
    assert_true(c.off <= c.disc / 200);
}

/* Where the lean is linear over some triangles only (the combed sphere:48: not near its poles,
 * where the comb's projection turns; at 128 texels, its triangles within 8), the shells split
 * (groom.c): those trace back per vertex, the others per fragment, drawn shell by shell (two
 * draw calls a shell). Together they draw what the per-fragment trace draws everywhere, within
 * test_per_vertex_trace's combed limits, and from above the pole, lean alone and clumped and
 * curled (cells of 1.0: the clump found per vertex too), without motion and with a motion state
 * at rest. The split draw leaves the clip distances off and the shared programs at shell 0:
 * fine_x (lean per vertex everywhere, the split's first program) draws the same after it.
 * Seen: lean alone 0.001, 0.0008, 0 and 0 of 21272 pixels, with motion 0; clumped 0.000, 0.0004,
 * 47 and 37, with motion 0. Broken, they fail: the per-fragment part left out (from above 1567
 * pixels off, with motion 1569), every draw at the first shell (0.892), u_shell0 left at the
 * last shell (fine_x then differs in 151992 values), clip distance 0 never disabled. */
static furrt_motion *rest_motion_in(furrt *r, const furrt_asset *a);
static void split_compared(const furrt_asset *a, const furrt_asset *ref, const char *what)
{
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .disable_fins = true};
    harness_ortho(&d, 1.4f);
    furrt_draw_stats st;
    assert_int_equal(harness_render(rt, a, &d, &st), FURRT_OK);
    assert_int_equal(st.draw_calls, 64);
    assert_false(glIsEnabled(GL_CLIP_DISTANCE0) || glIsEnabled(GL_CLIP_DISTANCE1));
    assert_int_equal(harness_render(rt_fragment, ref, &d, &st), FURRT_OK);
    assert_int_equal(st.draw_calls, 1);
    path_difference s = paths_compared(a, ref, what);
    /* from above (+y toward the camera): the pole, where the per-fragment part is */
    const float up[16] = {1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1};
    memcpy(d.model, up, sizeof up);
    int disc, off = pixels_off(rt, a, &d, rt_fragment, ref, &d, &disc);
    /* and so with a motion state at rest (both parts from the motion programs) */
    furrt_motion *m = rest_motion_in(rt, a), *mf = rest_motion_in(rt_fragment, ref);
    furrt_draw_desc dm = d, dmf = d;
    dm.motion = m;
    dmf.motion = mf;
    assert_int_equal(harness_render(rt, a, &dm, &st), FURRT_OK);
    assert_int_equal(st.draw_calls, 64);
    int moff = pixels_off(rt, a, &dm, rt_fragment, ref, &dmf, &disc);
    furrt_motion_destroy(rt, m);
    furrt_motion_destroy(rt_fragment, mf);
    print_message("  from above: %d of %d pixels off by more than 0.25; with motion at rest %d\n", off,
                  disc, moff);
    assert_true(s.profile <= 0.01);
    assert_true(s.windows <= 0.02);
    assert_true(s.off <= s.disc / 200);
    assert_true(off <= disc / 200);
    assert_true(moff <= disc / 200);
}

static void test_split_shells(void **state)
{
    (void)state;
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .disable_fins = true};
    harness_ortho(&d, 1.4f);
    assert_int_equal(harness_render(rt, fine_x, &d, NULL), FURRT_OK);
    float *before = harness_copy();
    split_compared(split, split_ref, "sphere:48 at 128 texels, --comb 0,-1,0 --lean 60 (split)");
    split_compared(split_clumped, split_clumped_ref, "the same, --clump-size 1 --clump 0.5 --curl 2 "
                                                     "--curl-radius 0.02 (split)");
    assert_int_equal(harness_render(rt, fine_x, &d, NULL), FURRT_OK);
    int changed = 0;
    for (int k = 0; k < SIZE * SIZE * 4; k++)
        changed += before[k] != H.img[k];
    free(before);
    print_message("fine_x before and after: %d values differ\n", changed);
    assert_int_equal(changed, 0);
}

/* Face-on, the mean coverage (alpha, base off) within 0.7 of the centre. */
static double face_cover(const furrt_asset *a, bool strands)
{
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .strands = strands,
                         .motion = at_rest};
    harness_ortho(&d, 1.4f);
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    double sum = 0;
    int n = 0;
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, 1.4f, &x, &y);
            if (x * x + y * y > 0.49)
                continue;
            sum += px(H.img, i, j)[3];
            n++;
        }
    return sum / n;
}

/* Curl (--curl 2 --curl-radius 0.03, twice the hair radius): seen from above, a curled hair
 * circles its straight axis, 0.03 out, so it covers a ring around its root rather than a
 * disc: the coat covers more face-on, in the strands and in shells + fins by about the same
 * factor (within 20% of each other); across the silhouette shells + fins follow the strands
 * within 0.15 (pinned shape; test_profile_matches_strands holds the default shape to it). */
static void test_curl_covers_more(void **state)
{
    (void)state;
    double g[2];
    assert_true(compare_profiles(curled, "curled (--curl 2 --curl-radius 0.03)", g) <= 0.15);
    double s0 = face_cover(sparse, false), s1 = face_cover(sparse_curled, false);
    double r0 = face_cover(sparse, true), r1 = face_cover(sparse_curled, true);
    print_message("face-on coverage of sparse fur: straight %.3f (strands %.3f), curled %.3f "
                  "(strands %.3f): x%.2f (strands x%.2f)\n", s0, r0, s1, r1, s1 / s0, r1 / r0);
    assert_true(r1 > 1.3 * r0 && s1 > 1.3 * s0);
    assert_true(fabs(s1 / s0 - r1 / r0) < 0.2 * (r1 / r0));
}

/* Mean world displacement per hair length (FURRT_MOTION_DISPLACEMENT) over the covered
 * texels of a motion state near the front's equator: its length, its y and its x part. */
static void mean_displacement(furrt_motion *m, double *len, double *down, double *xs)
{
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    size_t n = (size_t)mi.resolution * mi.resolution;
    float *pos = malloc(sizeof(float) * 4 * n), *disp = malloc(sizeof(float) * 4 * n);
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_POSITION, pos, 4 * n, NULL), FURRT_OK);
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_DISPLACEMENT, disp, 4 * n, NULL), FURRT_OK);
    double sl = 0, sd = 0, sx = 0;
    int c = 0;
    for (size_t k = 0; k < n; k++) {
        if (pos[4 * k + 3] != 1.0f)
            continue;
        /* near the equator's front, where B (the +v direction) runs along -y or +y */
        if (fabs(pos[4 * k + 1]) > 0.3 || pos[4 * k + 2] < 0.7)
            continue;
        const float *d = disp + 4 * k;
        sl += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        sd += d[1];
        sx += d[0];
        c++;
    }
    assert_true(c > 10);
    *len = sl / c;
    *down = sd / c;
    *xs = sx / c;
    free(pos);
    free(disp);
}

/* The groom is the spring's rest state: a sphere combed 60 degrees along B, turned about +y
 * and stopped, settles back to its groom (|s| = sin 60 = 0.866 along B), not to the normal
 * (|s| = 0); and it starts there after a reset. */
static void test_motion_settles_to_groom(void **state)
{
    (void)state;
    furrt_motion *m = NULL;
    assert_int_equal(furrt_motion_create(rt, combed_b, &(furrt_motion_desc){.resolution = 64},
                                         &m, NULL), FURRT_OK);
    furrt_motion_params p = {.no_gravity = true};
    double len0, d0, x0, len1, d1, x1 = 0, len2, d2, x2;
    furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .params = p};
    assert_int_equal(furrt_motion_step(rt, m, &sd, NULL), FURRT_OK);
    mean_displacement(m, &len0, &d0, &x0);
    /* a turn about +y at 3 rad/s for half a second, then still */
    double angle = 0.0, turned = 0.0;
    for (int f = 0; f < 30; f++) {
        angle += 3.0 / 60.0;
        float c = (float)cos(angle), s = (float)sin(angle);
        float model[16] = {c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, 0, 0, 0, 1};
        memcpy(sd.model, model, sizeof model);
        assert_int_equal(furrt_motion_step(rt, m, &sd, NULL), FURRT_OK);
        if (f == 3) {
            mean_displacement(m, &len1, &d1, &x1);
            turned = x1;
        }
    }
    for (int f = 0; f < 600; f++)
        assert_int_equal(furrt_motion_step(rt, m, &sd, NULL), FURRT_OK);
    mean_displacement(m, &len2, &d2, &x2);
    double sg = sin(60.0 * H_PI / 180.0);
    print_message("combed 60 deg along B: |s| %.3f at the start (sin 60 = %.3f), %.3f settled; "
                  "its y part %.3f / %.3f; its x part %.3f, %.3f while turning, %.3f settled\n",
                  len0, sg, len2, d0, d2, x0, turned, x2);
    assert_true(fabs(len0 - sg) < 0.05);
    assert_true(fabs(len2 - sg) < 0.05);
    assert_true(fabs(d2 - d0) < 0.05);
    assert_true(fabs(turned - x0) > 0.02); /* the turn did push it */
    assert_true(fabs(x2 - x0) < 0.02);     /* and it came back */
    furrt_motion_destroy(rt, m);
}

/* The lean of a motion state at rest (its first step: the displacement is the groom's lean
 * vector, the hair length's world part), model c R + t and the mesh's vertices times k:
 * against sin 60 times the comb (0, -1, 0) projected onto the sphere's tangent plane, turned by
 * R. Returns the mean and the largest difference over the covered texels within 30 degrees of
 * the equator. */
static void lean_error(const float rot[9], float c, const fur_view *v, float k, double *mean,
                       double *worst)
{
    furrt_motion *m = NULL;
    assert_int_equal(furrt_motion_create(rt, cli_down, &(furrt_motion_desc){.resolution = 64},
                                         &m, NULL), FURRT_OK);
    uint32_t nv = v->params->vertex_count;
    float *vp = malloc(12 * (size_t)nv);
    for (uint32_t i = 0; i < 3 * nv; i++)
        vp[i] = v->positions[i] * k;
    if (k != 1.0f)
        assert_int_equal(furrt_motion_set_vertices(rt, m, vp, v->normals, nv, NULL), FURRT_OK);
    static const float t[3] = {0.5f, -1.0f, 2.0f};
    furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .params = {.no_gravity = true}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            sd.model[4 * j + i] = c * rot[3 * i + j];
    memcpy(sd.model + 12, t, sizeof t);
    sd.model[15] = 1.0f;
    assert_int_equal(furrt_motion_step(rt, m, &sd, NULL), FURRT_OK);
    size_t n = 64 * 64;
    float *pos = malloc(sizeof(float) * 4 * n), *disp = malloc(sizeof(float) * 4 * n);
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_POSITION, pos, 4 * n, NULL), FURRT_OK);
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_DISPLACEMENT, disp, 4 * n, NULL), FURRT_OK);
    double sum = 0, top = 0, s60 = sin(60.0 * H_PI / 180.0);
    int count = 0;
    for (size_t q = 0; q < n; q++) {
        if (pos[4 * q + 3] != 1.0f)
            continue;
        double w[3], o[3], r = 0;
        for (int i = 0; i < 3; i++)
            w[i] = pos[4 * q + i] - t[i];
        for (int j = 0; j < 3; j++) { /* object position: R^T (P - t) / c */
            o[j] = (rot[j] * w[0] + rot[3 + j] * w[1] + rot[6 + j] * w[2]) / c;
            r += o[j] * o[j];
        }
        r = sqrt(r);
        double ny = o[1] / r;
        if (fabs(ny) > 0.5)
            continue;
        double e[3] = {ny * o[0] / r, -1.0 + ny * ny, ny * o[2] / r}; /* c - n (n . c) */
        double el = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), d2 = 0;
        for (int i = 0; i < 3; i++) {
            double ew = s60 * (rot[3 * i] * e[0] + rot[3 * i + 1] * e[1] + rot[3 * i + 2] * e[2]) / el;
            d2 += (disp[4 * q + i] - ew) * (disp[4 * q + i] - ew);
        }
        sum += sqrt(d2);
        top = sqrt(d2) > top ? sqrt(d2) : top;
        count++;
    }
    assert_true(count > 500);
    *mean = sum / count;
    *worst = top;
    free(pos);
    free(disp);
    free(vp);
    furrt_motion_destroy(rt, m);
}

/* The groom's rest state follows the model and the mesh: a rigid turn with a uniform scale
 * (made once, in object space), and the vertices deformed (made in the frame's pass). */
static void test_motion_groom_follows_model(void **state)
{
    (void)state;
    fur_asset *fa = NULL;
    assert_int_equal(fur_open_file(down_path, &fa, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(fa);
    double a = 0.6, ca = cos(a), sa = sin(a);
    const float id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const float rx[9] = {1, 0, 0, 0, (float)ca, (float)-sa, 0, (float)sa, (float)ca};
    static const struct { int turned; float c, k; } cases[] = {
        {0, 1.0f, 1.0f}, {1, 2.0f, 1.0f}, {1, 0.5f, 1.0f}, {1, 2.0f, 1.5f}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double mean, worst;
        lean_error(cases[i].turned ? rx : id, cases[i].c, v, cases[i].k, &mean, &worst);
        print_message("lean at rest, model %s x %.1f, vertices x %.1f: |difference| mean %.4f, "
                      "largest %.4f\n", cases[i].turned ? "turned" : "identity",
                      (double)cases[i].c, (double)cases[i].k, mean, worst);
        /* the lean is made per vertex and interpolated: off by up to half a segment's turn
         * (builtin:sphere:48, 7.5 degrees: sin 60 sin 3.75 = 0.057) and an RG8 step */
        assert_true(mean < 0.04);
        assert_true(worst < 0.07);
    }
    fur_close(fa);
}

/* A comb map (furbake bake --comb-map, R along +u) painted over the band u 0.55..0.75 of
 * builtin:sphere, neutral (128, 128) elsewhere: u 0.75 is the meridian facing +z and u < 0.75 lies
 * toward -x there (phi = 360 u, x = sin(theta) cos(phi); libbake/src/io/primitives.c), so
 * face-on the left half of the body is combed and the right half is not. */
static void test_comb_map_only_where_painted(void **state)
{
    (void)state;
    double cl, cr;
    hair_direction_in(comb_mapped, -1, &cl);
    hair_direction_in(comb_mapped, 1, &cr);
    print_message("comb map on u 0.55..0.75: coherence %.2f on the left (painted), %.2f on the "
                  "right\n", cl, cr);
    assert_true(cl > 0.3);
    assert_true(cr < 0.15);
}

/* A motion state for a, settled at rest without gravity (3 steps): the groom's rest shape. */
static furrt_motion *rest_motion_in(furrt *r, const furrt_asset *a)
{
    furrt_motion *m = NULL;
    assert_int_equal(furrt_motion_create(r, a, &(furrt_motion_desc){.resolution = 128}, &m, NULL),
                     FURRT_OK);
    furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .params = {.no_gravity = true}};
    for (int f = 0; f < 3; f++)
        assert_int_equal(furrt_motion_step(r, m, &sd, NULL), FURRT_OK);
    return m;
}
static furrt_motion *rest_motion(const furrt_asset *a) { return rest_motion_in(rt, a); }

/* Deformed vertices (furrt_motion_set_vertices, skinning) are drawn from a vertex array of
 * their own; an asset with the lean per vertex (fine_x) keeps it there: its rest positions set
 * as deformed vertices draw its shells as its own vertices do (face-on, a motion state at
 * rest), at most 0.5% of the pixels off by more than 0.25. */
static void test_lean_vertex_deformed(void **state)
{
    (void)state;
    fur_asset *fa = NULL;
    assert_int_equal(fur_open_file(fine_x_path, &fa, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(fa);
    furrt_motion *m = rest_motion(fine_x);
    furrt_draw_desc d = {.shell_count = 32, .disable_base = true, .disable_fins = true, .motion = m};
    harness_ortho(&d, 1.4f);
    assert_int_equal(harness_render(rt, fine_x, &d, NULL), FURRT_OK);
    float *own = harness_copy();
    assert_int_equal(furrt_motion_set_vertices(rt, m, v->positions, v->normals, v->params->vertex_count,
                                               NULL), FURRT_OK);
    furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .params = {.no_gravity = true}};
    assert_int_equal(furrt_motion_step(rt, m, &sd, NULL), FURRT_OK);
    assert_int_equal(harness_render(rt, fine_x, &d, NULL), FURRT_OK);
    int disc, off = alpha_off(own, &disc);
    print_message("deformed vertices at rest: %d of %d pixels off by more than 0.25\n", off, disc);
    assert_true(off <= disc / 200);
    free(own);
    furrt_motion_destroy(rt, m);
    fur_close(fa);
}

/* Clumps and curl are drawn with motion too (the spring's rest shape is the groomed one):
 * drawn with a motion state at rest, clumped fur keeps its tufts near the tips (the spread of
 * coverage along the silhouette as in test_clumps_leave_gaps, in shells + fins and in the
 * strands) and curled fur covers more face-on as in test_curl_covers_more. */
static void test_clumps_and_curl_with_motion(void **state)
{
    (void)state;
    double sp[2][2], cv[2][2];
    const furrt_asset *spread_of[2] = {dense, clumped}, *cover_of[2] = {sparse, sparse_curled};
    for (int k = 0; k < 2; k++)
        for (int strands = 0; strands < 2; strands++) {
            at_rest = rest_motion(spread_of[k]);
            sp[k][strands] = tip_spread(spread_of[k], strands);
            furrt_motion_destroy(rt, at_rest);
            at_rest = rest_motion(cover_of[k]);
            cv[k][strands] = face_cover(cover_of[k], strands);
            furrt_motion_destroy(rt, at_rest);
            at_rest = NULL;
        }
    print_message("with motion at rest: tip spread unclumped %.3f (strands %.3f), clumped %.3f "
                  "(strands %.3f); face-on cover straight %.3f (strands %.3f), curled %.3f "
                  "(strands %.3f)\n", sp[0][0], sp[0][1], sp[1][0], sp[1][1], cv[0][0], cv[0][1],
                  cv[1][0], cv[1][1]);
    assert_true(sp[1][1] > 1.5 * sp[0][1] && sp[1][0] > 1.3 * sp[0][0]);
    assert_true(cv[1][1] > 1.3 * cv[0][1] && cv[1][0] > 1.3 * cv[0][0]);
}

/* A copy of the asset at src with its groom replaced (shape NULL: no groom, a 2.1 asset's
 * chunks) (FORMAT.md "Chunks added in version 2.2"):
 * the lean g = (gx, gy) (T, B coordinates) in every texel, and the shape. The chunks are
 * written through the formats writer, so the reader checks them as it checks a bake's. */
static const char *add_groom(const char *src, const char *name, float gx, float gy,
                             const fur_shape *shape)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", H.work, name);
    fur_asset *in = NULL;
    fur_writer *w = NULL;
    if (fur_open_file(src, &in, NULL) != FUR_OK || fur_writer_create(path, &w, NULL) != FUR_OK)
        return NULL;
    uint64_t size = 0;
    const uint8_t *bytes = fur_asset_bytes(in, &size);
    fur_result r = FUR_OK;
    for (uint32_t i = 0; r == FUR_OK && i < fur_asset_chunk_count(in); i++) {
        const fur_chunk_info *c = fur_asset_chunk(in, i);
        if (c->type != FUR_CHUNK_GROM && c->type != FUR_CHUNK_GSHP) /* the bake's own groom */
            r = fur_writer_add(w, c->type, c->flags, bytes + c->offset, c->size, NULL);
    }
    const fur_texture *hair = &fur_asset_view(in)->hair;
    size_t n = (size_t)hair->width * hair->height;
    uint8_t *g = malloc(2 * n);
    for (size_t k = 0; k < n; k++) {
        g[2 * k] = (uint8_t)lrintf(128.0f + 127.0f * gx);
        g[2 * k + 1] = (uint8_t)lrintf(128.0f + 127.0f * gy);
    }
    const uint8_t *levels[1] = {g};
    uint64_t tn = fur_texture_encode(hair->width, hair->height, 1, FUR_TEXTURE_RG8, levels, NULL);
    uint8_t *tex = malloc(tn);
    fur_texture_encode(hair->width, hair->height, 1, FUR_TEXTURE_RG8, levels, tex);
    if (r == FUR_OK && shape)
        r = fur_writer_add(w, FUR_CHUNK_GROM, 0, tex, tn, NULL);
    if (r == FUR_OK && shape)
        r = fur_writer_add(w, FUR_CHUNK_GSHP, 0, shape, sizeof *shape, NULL);
    free(tex);
    free(g);
    fur_close(in);
    if (r != FUR_OK) {
        fur_writer_abort(w);
        return NULL;
    }
    return fur_writer_commit(w, NULL) == FUR_OK ? path : NULL;
}

static furrt_asset *load(const char *path)
{
    furrt_asset *a = NULL;
    furrt_error err;
    if (!path || furrt_asset_load(rt, &(furrt_asset_desc){.path = path}, &a, &err)) {
        fprintf(stderr, "load %s: %s\n", path ? path : "(none)", path ? err.message : "");
        return NULL;
    }
    return a;
}

/* Bakes builtin:sphere:48 (hairs 0.3 long) into WORK/name with extra options; the path.
 * The strand shape is pinned (half-tapered hairs of one length, the bake's defaults until
 * pointed tips and varied lengths became them), so these tests see the groom alone;
 * test_default_silhouette_soft bakes with the defaults. */
#define PINNED_SHAPE "--taper 0.5 --length-variation 0 "
static const char *bake_mesh(const char *mesh, const char *name, const char *extra, char *path, size_t size)
{
    char cmd[4096];
    snprintf(path, size, "%s/%s", H.work, name);
    snprintf(cmd, sizeof cmd,
             "'%s' bake %s -o '%s' --length 0.3 --seed 7 --base-size 64 -q %s",
             harness_furbake, mesh, path, extra);
    int sys = system(cmd);
    return WIFEXITED(sys) && WEXITSTATUS(sys) == 0 ? path : NULL;
}
static const char *bake(const char *name, const char *extra, char *path, size_t size)
{
    return bake_mesh("builtin:sphere:48", name, extra, path, size);
}


static int setup(void **state)
{
    (void)state;
    if (furrt_create(NULL, &rt, NULL) ||
        furrt_create(&(furrt_desc){.flags = FURRT_GROOM_PER_FRAGMENT}, &rt_fragment, NULL))
        return -1;
    dense = load(bake("dense.fur", PINNED_SHAPE, dense_path, sizeof dense_path));
    deflt = load(bake("default.fur", "", default_path, sizeof default_path));
    sparse = load(bake("sparse.fur", PINNED_SHAPE "--density 40", sparse_path, sizeof sparse_path));
    char q1[1024], q2[1024], q3[1024];
    deflt_combed = load(bake("default_combed.fur", "--comb 0,-1,0", q1, sizeof q1));
    deflt_curled = load(bake("default_curled.fur", "--curl 2 --curl-radius 0.03", q2, sizeof q2));
    deflt_clumped = load(bake("default_clumped.fur", "--clump-size 0.15 --clump 0.8", q3, sizeof q3));
    if (!dense || !sparse || !deflt || !deflt_combed || !deflt_curled || !deflt_clumped)
        return -1;
    fur_shape flat = {.uv_per_world = 0.1f};
    float s60 = (float)sin(60.0 * H_PI / 180.0);
    combed_t = load(add_groom(dense_path, "comb_t.fur", s60, 0.0f, &flat));
    combed_b = load(add_groom(dense_path, "comb_b.fur", 0.0f, s60, &flat));
    unleaned = load(add_groom(dense_path, "unleaned.fur", 0.0f, 0.0f, &flat));
    plain = load(add_groom(dense_path, "plain.fur", 0.0f, 0.0f, NULL));
    char p2[1024];
    cli_down = load(bake("comb_down.fur", PINNED_SHAPE "--comb 0,-1,0 --lean 60", down_path,
                         sizeof down_path));
    cli_x = load(bake("comb_x.fur", PINNED_SHAPE "--comb 1,0,0", p2, sizeof p2));
    char *pf = fine_x_path;
    fine_x = load(bake_mesh("builtin:sphere:256", "fine_x.fur",
                            PINNED_SHAPE "--hair-size 512 --comb 1,0,0", pf, sizeof fine_x_path));
    char p3[1024], pf2[1024], pf3[1024];
    clumped = load(bake("clumped.fur", PINNED_SHAPE "--clump-size 0.15 --clump 0.8", p3, sizeof p3));
    fine_clumped = load(bake_mesh("builtin:sphere:256", "fine_clumped.fur",
                                  "--hair-size 512 --clump-size 0.15 --clump 0.8 --curl 2 --curl-radius 0.03",
                                  pf2, sizeof pf2));
    fine_curled = load(bake_mesh("builtin:sphere:256", "fine_curled.fur",
                                 "--hair-size 512 --curl 2 --curl-radius 0.03", pf3, sizeof pf3));
    if (!fine_x || !fine_clumped || !fine_curled ||
        furrt_asset_load(rt_fragment, &(furrt_asset_desc){.path = pf}, &fine_x_ref, NULL) ||
        furrt_asset_load(rt_fragment, &(furrt_asset_desc){.path = pf3}, &fine_curled_ref, NULL) ||
        furrt_asset_load(rt_fragment, &(furrt_asset_desc){.path = pf2}, &fine_clumped_ref, NULL))
        return -1;
    char ps[1024], pc[1024];
    split = load(bake("split.fur", PINNED_SHAPE "--hair-size 128 --comb 0,-1,0 --lean 60", ps, sizeof ps));
    split_clumped = load(bake("split_clumped.fur", PINNED_SHAPE "--hair-size 128 --comb 0,-1,0 --lean 60 "
                              "--clump-size 1 --clump 0.5 --curl 2 --curl-radius 0.02", pc, sizeof pc));
    if (!split || !split_clumped ||
        furrt_asset_load(rt_fragment, &(furrt_asset_desc){.path = ps}, &split_ref, NULL) ||
        furrt_asset_load(rt_fragment, &(furrt_asset_desc){.path = pc}, &split_clumped_ref, NULL))
        return -1;
    char p4[1024], p5[1024];
    curled = load(bake("curled.fur", PINNED_SHAPE "--curl 2 --curl-radius 0.03", p4, sizeof p4));
    sparse_curled = load(bake("sparse_curled.fur", PINNED_SHAPE "--density 40 --curl 2 --curl-radius 0.03", p5,
                              sizeof p5));
    /* the comb map: 64 x 32, R = 255 (along +u) in columns 35..47 (u 0.55..0.75) */
    char img[1100], extra[1200], p6[1024];
    snprintf(img, sizeof img, "%s/comb_map.png", H.work);
    static uint8_t cm[64 * 32 * 3];
    for (int y = 0; y < 32; y++)
        for (int x = 0; x < 64; x++) {
            uint8_t *q = cm + 3 * (y * 64 + x);
            q[0] = x >= 35 && x < 48 ? 255 : 128;
            q[1] = 128;
            q[2] = 0;
        }
    if (!stbi_write_png(img, 64, 32, 3, cm, 64 * 3))
        return -1;
    snprintf(extra, sizeof extra, PINNED_SHAPE "--comb-map '%s' --lean 60", img);
    comb_mapped = load(bake("comb_map.fur", extra, p6, sizeof p6));
    if (!cli_down || !cli_x || !fine_x || !clumped || !curled || !sparse_curled || !comb_mapped ||
        !fine_clumped)
        return -1;
    return combed_t && combed_b && unleaned && plain ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    free(last_shells);
    free(last_strands);
    furrt_destroy(rt_fragment);
    furrt_destroy(rt);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_groom_render FURBAKE WORKDIR\n");
        return 1;
    }
    harness_furbake = argv[1];
    if (harness_init(argv[2], SIZE))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_profile_matches_strands),
        cmocka_unit_test(test_default_silhouette_soft),
        cmocka_unit_test(test_comb_direction),
        cmocka_unit_test(test_comb_map_only_where_painted),
        cmocka_unit_test(test_zero_groom_draws_straight),
        cmocka_unit_test(test_motion_settles_to_groom),
        cmocka_unit_test(test_motion_groom_follows_model),
        cmocka_unit_test(test_clumps_leave_gaps),
        cmocka_unit_test(test_per_vertex_trace),
        cmocka_unit_test(test_split_shells),
        cmocka_unit_test(test_curl_covers_more),
        cmocka_unit_test(test_clumps_and_curl_with_motion),
        cmocka_unit_test(test_lean_vertex_deformed),
    };
    int rc = cmocka_run_group_tests(tests, setup, teardown);
    harness_free();
    return rc;
}
