/* test_render.c — measured properties of rendered fur on llvmpipe (128x128, orthographic,
 * linear float target): fur coverage and reach, gaps between shells, fins in the gaps and
 * absent face-on, Kajiya-Kay brightness against the formula, colour from the base texture. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"

#include <stb_image_write.h>

#define SIZE 128
#define HALF 1.4f /* the ortho view spans [-1.4, 1.4]: the sphere (r 1) with fur up to 0.3 */
#define R_SPHERE 1.0
#define L_HAIR 0.15

/* A close view of the right-hand silhouette, where the gaps between shells show: the view
 * spans 0.6 units (about 4.7 pixels per hair radius, 3 per shell spacing at 10 shells). */
#define ZOOM_CX 1.05f
#define ZOOM_HALF 0.3f
static int zoomed;

static furrt *rt;
static furrt_asset *sphere, *sphere2c, *sphere_white;
static char path1[1024], path2[1024], path3[1024];
/* The two-colour image is red in its top half (image rows 0..31). A mesh's UV (0, 0) is the
 * image's top-left corner (glTF 2.0, 3.8 "texcoord"; the bake reads every image that way), and
 * builtin:sphere has v = 0 at its north pole (+Y; libbake/src/io/primitives.c): the north is red.
 * The expectation comes from those two conventions, not from the asset under test. */
static const int north_is_red = 1;

static double px_per_unit(void) { return SIZE / (2.0 * HALF); }

static double pixel_radius(int i, int j)
{
    double x, y;
    harness_pixel_xy(i, j, zoomed ? ZOOM_HALF : HALF, &x, &y);
    return sqrt(x * x + y * y);
}

static const float *px(const float *img, int i, int j) { return img + 4 * ((size_t)j * SIZE + i); }


static furrt_draw_desc view_desc(void)
{
    furrt_draw_desc d = {.shell_count = 32};
    if (zoomed)
        harness_ortho_at(&d, ZOOM_CX, 0.0f, ZOOM_HALF);
    else
        harness_ortho(&d, HALF);
    return d;
}

/* The base mesh's own silhouette, from a render of it alone. */
static unsigned char *base_mask(void)
{
    furrt_draw_desc d = view_desc();
    d.disable_shells = d.disable_fins = true;
    assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
    unsigned char *m = malloc(SIZE * SIZE);
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++)
            m[j * SIZE + i] = px(H.img, i, j)[3] > 0.5f;
    return m;
}

/* Fraction of pixels in the ring r0 < radius < r1 (world units), outside the base mesh,
 * whose coverage (alpha) is below 0.5. */
static double gap_fraction(const unsigned char *mask, double r0, double r1)
{
    int n = 0, gaps = 0;
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double r = pixel_radius(i, j);
            if (r <= r0 || r >= r1 || mask[j * SIZE + i])
                continue;
            n++;
            gaps += px(H.img, i, j)[3] < 0.5f;
        }
    assert_true(n > 200);
    return (double)gaps / n;
}

static void test_fur_visible(void **state)
{
    (void)state;
    unsigned char *mask = base_mask();
    int base_px = 0;
    for (int k = 0; k < SIZE * SIZE; k++)
        base_px += mask[k];
    /* The base disc is the sphere's: pi r^2 in pixels, within the faceting of 48 segments. */
    double disc = H_PI * pow(R_SPHERE * px_per_unit(), 2);
    print_message("base mesh: %d pixels, disc pi r^2 = %.0f\n", base_px, disc);
    assert_true(fabs(base_px - disc) < 0.03 * disc);

    static const float scales[3] = {0.5f, 1.0f, 2.0f};
    int outside[3];
    for (int s = 0; s < 3; s++) {
        furrt_draw_desc d = view_desc();
        d.disable_fins = true;
        d.length_scale = scales[s];
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        outside[s] = 0;
        double reach = 0;
        for (int j = 0; j < SIZE; j++)
            for (int i = 0; i < SIZE; i++) {
                float a = px(H.img, i, j)[3];
                if (!mask[j * SIZE + i] && a > 0.1f)
                    outside[s]++;
                if (a > 0.02f && pixel_radius(i, j) > reach)
                    reach = pixel_radius(i, j);
            }
        double tip = R_SPHERE + scales[s] * L_HAIR;
        print_message("length x%.1f: %d fur pixels outside the silhouette (ring area %.0f px); "
                      "reach r = %.3f, hair tips at %.3f\n",
                      scales[s], outside[s],
                      H_PI * (tip * tip - R_SPHERE * R_SPHERE) * pow(px_per_unit(), 2), reach, tip);
        /* No fur beyond the longest hair (half a pixel's diagonal of slack), and the longest
         * hairs get close to it (the tapered tips are thin). */
        assert_true(reach <= tip + 0.75 / px_per_unit());
        assert_true(reach >= R_SPHERE + 0.7 * scales[s] * L_HAIR);
    }
    assert_true(outside[0] > 100);
    assert_true(outside[1] > 1.5 * outside[0]);
    assert_true(outside[2] > 1.5 * outside[1]);
    free(mask);
}

/* The ring just outside the silhouette, in the close view: from one pixel out to 60% of the
 * hair length. */
static double ring_r0(void) { return R_SPHERE + 2.0 * ZOOM_HALF / SIZE; }
static double ring_r1(void) { return R_SPHERE + 0.6 * L_HAIR; }

static void test_more_shells_fewer_gaps(void **state)
{
    (void)state;
    zoomed = 1;
    unsigned char *mask = base_mask();
    static const uint32_t counts[] = {10, 25, 100};
    double g[3];
    for (int k = 0; k < 3; k++) {
        furrt_draw_desc d = view_desc();
        d.disable_fins = true;
        d.shell_count = counts[k];
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        g[k] = gap_fraction(mask, ring_r0(), ring_r1());
        print_message("%3u shells: %.3f of the ring outside the silhouette are gaps\n", counts[k],
                      g[k]);
    }
    assert_true(g[1] < g[0]);
    assert_true(g[2] < g[1]);
    assert_true(g[2] < 0.75 * g[0]);
    free(mask);
    zoomed = 0;
}

static void test_fins_fill_silhouette_gaps(void **state)
{
    (void)state;
    zoomed = 1;
    unsigned char *mask = base_mask();
    double g[2];
    for (int fins = 0; fins < 2; fins++) {
        furrt_draw_desc d = view_desc();
        d.shell_count = 16;
        d.disable_fins = !fins;
        furrt_draw_stats st;
        assert_int_equal(harness_render(rt, sphere, &d, &st), FURRT_OK);
        /* Of the 48 x 24 sphere's 3312 fins (3 T / 2 edges) only clusters near the
         * silhouette are submitted. */
        if (fins)
            assert_true(st.fins > 0 && st.fins < 3312);
        else
            assert_int_equal(st.fins, 0);
        if (fins)
            print_message("16 shells: %u of 3312 fins submitted\n", st.fins);
        g[fins] = gap_fraction(mask, ring_r0(), ring_r1());
    }
    print_message("16 shells: gaps in the ring %.3f without fins, %.3f with (factor %.1f)\n", g[0],
                  g[1], g[0] / (g[1] > 0 ? g[1] : 1e-9));
    assert_true(g[0] > 0.05); /* there are gaps to fill */
    assert_true(g[1] * 4.0 < g[0]);
    free(mask);
    zoomed = 0;
}

/* Face-on, inside 80% of the radius, fins change nothing: every fin there has faded out.
 * A wide fade shows they would be visible there, so the comparison can fail. The shells
 * stay off: they are drawn over the fins and would hide what a fin adds. */
static void test_fins_fade_face_on(void **state)
{
    (void)state;
    float *img[3];
    static const float fades[3] = {0.0f, 0.0f, 40.0f};
    for (int k = 0; k < 3; k++) {
        furrt_draw_desc d = view_desc();
        d.disable_shells = true;
        d.disable_fins = k == 0;
        d.fin_fade = fades[k];
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        img[k] = harness_copy();
    }
    int changed[2] = {0, 0}, n = 0;
    double maxdiff[2] = {0, 0};
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            if (pixel_radius(i, j) > 0.8 * R_SPHERE)
                continue;
            n++;
            for (int k = 0; k < 2; k++) {
                double dmax = 0;
                for (int c = 0; c < 4; c++)
                    dmax = fmax(dmax, fabs(px(img[k + 1], i, j)[c] - px(img[0], i, j)[c]));
                changed[k] += dmax > 1e-4;
                maxdiff[k] = fmax(maxdiff[k], dmax);
            }
        }
    print_message("face-on centre (%d px): fins change %d px (max %.2g) with the default fade, "
                  "%d px (max %.2g) with fade 40\n",
                  n, changed[0], maxdiff[0], changed[1], maxdiff[1]);
    assert_int_equal(changed[0], 0);
    assert_true(changed[1] > n / 50);
    for (int k = 0; k < 3; k++)
        free(img[k]);
}

/* The fin fade on a fin whose silhouette measure is known: a valley of two faces meeting along
 * the x axis with normals n0, n1 = (0, +-sin a, cos a), a = 45 deg, turned about x by b so that
 * the view (+z) is (0, sin b, cos b) in the mesh's frame. Then c0 + c1 = 2 cos a cos b and
 * c0 - c1 = 2 sin a sin b: s = cot b (furrt.h, fin_fade). The fin's coverage with the default
 * fade (3), over its coverage with fade 10 (weight 1 for s up to 5) at the same view, is the
 * weight 1 - smoothstep(1.5, 3, s): the fin's alpha is its hairs' coverage times the weight,
 * and nothing else changes with the fade. (The valley's border fins have c0 = c1: their s is
 * 2 |c0| / FURRT_FIN_MIN_DIHEDRAL, over 50 here, so neither fade shows them.) */
static void test_fin_fade_weight(void **state)
{
    (void)state;
    char obj[1100], fur[1100], cmd[4096];
    snprintf(obj, sizeof obj, "%s/valley.obj", H.work);
    snprintf(fur, sizeof fur, "%s/valley.fur", H.work);
    FILE *f = fopen(obj, "w");
    assert_non_null(f);
    const double c = sqrt(0.5); /* cos 45 = sin 45 */
    fprintf(f, "v -1 0 0\nv 1 0 0\nv 0 %.9f %.9f\nv 0 %.9f %.9f\n", -c, c, c, c);
    fprintf(f, "vt 0.1 0.5\nvt 0.9 0.5\nvt 0.5 0.1\nvt 0.5 0.9\n");
    fprintf(f, "f 1/1 3/3 2/2\nf 1/1 2/2 4/4\n");
    assert_int_equal(fclose(f), 0);
    snprintf(cmd, sizeof cmd, "'%s' bake '%s' -o '%s' --length 0.3 --hair-radius 0.01 --density 3000 "
             "--hair-size 1024 --base-size 64 --seed 3 -q", harness_furbake, obj, fur);
    assert_int_equal(system(cmd), 0);
    furrt_asset *valley = NULL;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = fur}, &valley, NULL), FURRT_OK);
    static const double sils[] = {1.0, 1.4, 1.8, 2.25, 2.6, 3.0, 4.0};
    for (size_t k = 0; k < sizeof sils / sizeof *sils; k++) {
        const double b = atan(1.0 / sils[k]), cb = cos(b), sb = sin(b);
        double sum[2];
        for (int wide = 0; wide < 2; wide++) {
            furrt_draw_desc d = {.disable_shells = true, .disable_base = true, .fin_fade = wide ? 10.0f : 0.0f};
            harness_ortho(&d, 1.2f);
            const float model[16] = {1, 0, 0, 0, 0, (float)cb, (float)sb, 0, 0, (float)-sb, (float)cb, 0, 0, 0, 0, 1};
            memcpy(d.model, model, sizeof model);
            assert_int_equal(harness_render(rt, valley, &d, NULL), FURRT_OK);
            sum[wide] = 0;
            for (size_t i = 0; i < (size_t)SIZE * SIZE; i++)
                sum[wide] += H.img[4 * i + 3];
        }
        double t = fmin(fmax((sils[k] - 1.5) / 1.5, 0.0), 1.0), want = 1.0 - t * t * (3.0 - 2.0 * t);
        print_message("fin at s = %.2f: coverage %.1f of %.1f under fade 10: weight %.3f (smoothstep: %.3f)\n", sils[k],
                      sum[0], sum[1], sum[0] / sum[1], want);
        assert_true(sum[1] > 50.0); /* the fin shows hairs */
        assert_true(fabs(sum[0] / sum[1] - want) < 0.01);
    }
    furrt_asset_destroy(rt, valley);
}

/* The sphere's tangent at a point: along u, which runs around the y axis; its sign is read
 * from the asset's VTAN (setup), so the shift test does not assume the builtin's UV
 * direction. */
static double tangent_sign;

static int tangent_convention(const char *path)
{
    fur_asset *fa = NULL;
    fur_error fe;
    if (fur_open_file(path, &fa, &fe) != FUR_OK)
        return -1;
    const fur_view *v = fur_asset_view(fa);
    double sum = 0;
    int n = 0;
    for (uint32_t i = 0; i < v->params->vertex_count; i++) {
        const float *p = v->positions + 3 * i, *t = v->tangents + 4 * i;
        double xz = sqrt(p[0] * p[0] + p[2] * p[2]);
        if (xz < 0.3)
            continue;
        sum += (-p[2] * t[0] + p[0] * t[2]) / xz;
        n++;
    }
    fur_close(fa);
    tangent_sign = sum / n;
    print_message("tangents against (-z, 0, x) / |(x, z)|: mean %.4f\n", tangent_sign);
    if (fabs(fabs(tangent_sign) - 1.0) > 0.01)
        return -1; /* not a tangent around the y axis: the shift test's model would not hold */
    tangent_sign = tangent_sign > 0 ? 1.0 : -1.0;
    return 0;
}

/* Kajiya-Kay as furrt.h states it, computed here independently of the shader. */
typedef struct kk_params {
    double L[3], V[3], ambient, spec, exponent, shift, base;
} kk_params;

static double kk(const kk_params *p, const double N[3])
{
    double tl = N[0] * p->L[0] + N[1] * p->L[1] + N[2] * p->L[2]; /* T = N: straight hair */
    double diffuse = sqrt(fmax(1 - tl * tl, 0));
    double Hv[3] = {p->L[0] + p->V[0], p->L[1] + p->V[1], p->L[2] + p->V[2]};
    double hl = sqrt(Hv[0] * Hv[0] + Hv[1] * Hv[1] + Hv[2] * Hv[2]);
    /* Shifted hair direction for the highlight: T + shift * tangent; the sphere's tangent
     * runs along u, around the y axis: (-z, 0, x) / |(x, z)|. */
    double xz = sqrt(N[0] * N[0] + N[2] * N[2]);
    double sh = p->shift * tangent_sign;
    double Ts[3] = {N[0] - sh * N[2] / xz, N[1], N[2] + sh * N[0] / xz};
    double tsl = sqrt(Ts[0] * Ts[0] + Ts[1] * Ts[1] + Ts[2] * Ts[2]);
    double th = (Ts[0] * Hv[0] + Ts[1] * Hv[1] + Ts[2] * Hv[2]) / (hl * tsl);
    double specular = pow(fmax(1 - th * th, 0), 0.5 * p->exponent);
    double shadow = fmin(fmax(0.5 + 2 * tl, 0), 1);
    return p->base * (p->ambient + diffuse * shadow) + p->spec * specular * shadow;
}

static double lambert(const kk_params *p, const double N[3])
{
    double nl = N[0] * p->L[0] + N[1] * p->L[1] + N[2] * p->L[2];
    return p->base * (p->ambient + fmax(nl, 0));
}

/* Mean and max |measured - model| over the sphere's middle (r < 0.4), the normal taken as
 * the sphere's at the pixel. */
static void compare(const kk_params *p, double (*model)(const kk_params *, const double *),
                    double *mean, double *max)
{
    double sum = 0, mx = 0;
    int n = 0;
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, HALF, &x, &y);
            double r2 = x * x + y * y;
            if (r2 > 0.4 * 0.4)
                continue;
            double N[3] = {x, y, sqrt(1 - r2)};
            double e = fabs(px(H.img, i, j)[1] - model(p, N));
            sum += e;
            mx = fmax(mx, e);
            n++;
        }
    *mean = sum / n;
    *max = mx;
}

static void test_kajiya_kay_brightness(void **state)
{
    (void)state;
    static const double dirs[][3] = {{0, 0, 1}, {1, 0, 0.4}, {0, 1, 0.2}, {-0.5, 0.6, 0.62},
                                     {0.3, -0.2, 0.93}};
    double base = srgb_to_linear(200);
    for (int spec = 0; spec < 3; spec++) /* 0: diffuse only, 1: + specular, 2: + shift 0.4 */
        for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) {
            /* A low exponent: the lobe reaches the middle of the sphere, where it is measured. */
            kk_params p = {.V = {0, 0, 1}, .ambient = 0.1, .spec = spec ? 0.5 : 0.0,
                           .exponent = 2, .shift = spec == 2 ? 0.4 : 0.0, .base = base};
            double l = sqrt(dirs[k][0] * dirs[k][0] + dirs[k][1] * dirs[k][1] + dirs[k][2] * dirs[k][2]);
            for (int c = 0; c < 3; c++)
                p.L[c] = dirs[k][c] / l;
            furrt_draw_desc d = view_desc();
            d.shell_count = 32;
            d.disable_fins = true;
            d.root_shade = 1.0f; /* no darkening: every layer has the same brightness */
            /* Short hair: all layers a pixel shows then share the sphere's normal there. */
            d.length_scale = 0.1f;
            d.ambient = 0.1f;
            d.specular = spec ? 0.5f : 1e-12f;
            d.specular_exponent = 2;
            d.specular_shift = (float)p.shift;
            for (int c = 0; c < 3; c++)
                d.light_dir[c] = (float)dirs[k][c];
            assert_int_equal(harness_render(rt, sphere_white, &d, NULL), FURRT_OK);
            double mean, max, lmean, lmax, dmean = 0, dmax;
            compare(&p, kk, &mean, &max);
            compare(&p, lambert, &lmean, &lmax);
            if (spec) { /* the formula without its specular term, or without the shift */
                kk_params q = p;
                if (spec == 1)
                    q.spec = 0;
                else
                    q.shift = 0;
                compare(&q, kk, &dmean, &dmax);
            }
            static const char *const what[3] = {"diffuse ", "+ spec  ", "+ shift "};
            print_message("%s light (%5.2f %5.2f %5.2f): |measured - Kajiya-Kay| mean %.4f "
                          "max %.4f; Lambert's mean %.3f",
                          what[spec], p.L[0], p.L[1], p.L[2], mean, max, lmean);
            if (spec)
                print_message(", the formula without the %s %.4f\n",
                              spec == 1 ? "highlight" : "shift", dmean);
            else
                print_message("\n");
            assert_true(mean < 0.004);
            assert_true(max < 0.015);
            /* The highlight, and its shift, are there as predicted. */
            if (spec && k > 0)
                assert_true(dmean > 8 * mean);
            /* The formula tells the models apart for light from the viewer's side. */
            if (k == 0)
                assert_true(lmean > 0.2);
        }
}

/* Toward the root, darker: the base mesh (h = 0) is root_shade times as bright; of two
 * shells the inner one (h = 0.5, nearly all that shows: hairs are 0.7..1 long, few reach
 * h = 1) is mix(root_shade, 1, 0.5) times. */
static void test_root_darkening(void **state)
{
    (void)state;
    double mean[2][2];
    for (int shells = 0; shells < 2; shells++)
        for (int dark = 0; dark < 2; dark++) {
            furrt_draw_desc d = view_desc();
            d.disable_fins = true;
            d.disable_shells = !shells;
            d.disable_base = shells;
            d.shell_count = 2;
            d.root_shade = dark ? 0.3f : 1.0f;
            d.specular = 1e-12f;
            assert_int_equal(harness_render(rt, sphere_white, &d, NULL), FURRT_OK);
            double s = 0;
            int n = 0;
            /* Blended over transparent black: colour = c * alpha. */
            for (int j = 0; j < SIZE; j++)
                for (int i = 0; i < SIZE; i++)
                    if (pixel_radius(i, j) < 0.5 && px(H.img, i, j)[3] > 0.3f) {
                        s += px(H.img, i, j)[1] / px(H.img, i, j)[3];
                        n++;
                    }
            assert_true(n > 100);
            mean[shells][dark] = s / n;
        }
    print_message("root shade 0.3: base mesh x%.3f (0.3 expected), shell at h = 0.5 x%.3f "
                  "(0.65 expected)\n", mean[0][1] / mean[0][0], mean[1][1] / mean[1][0]);
    assert_true(fabs(mean[0][1] / mean[0][0] - 0.3) < 0.01);
    assert_true(fabs(mean[1][1] / mean[1][0] - 0.65) < 0.02);
}

/* One hemisphere red, the other green (which one: north_is_red, from the glTF and
 * generator conventions above): fur outside the silhouette takes the colour of its root. */
static void test_two_colour_fur(void **state)
{
    (void)state;
    unsigned char *mask = base_mask();
    furrt_draw_desc d = view_desc();
    d.disable_fins = true;
    d.length_scale = 2.0f;
    d.light_dir[2] = 1.0f;
    d.ambient = 0.5f;
    assert_int_equal(harness_render(rt, sphere2c, &d, NULL), FURRT_OK);
    int n[2] = {0, 0}, right[2] = {0, 0};
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, HALF, &x, &y);
            const float *p = px(H.img, i, j);
            if (mask[j * SIZE + i] || p[3] < 0.5f || fabs(y) < 0.3)
                continue;
            int north = y > 0, red = north == north_is_red;
            n[north]++;
            right[north] += red ? p[0] > 3 * p[1] : p[1] > 3 * p[0];
        }
    print_message("fur outside the silhouette: north %d/%d %s, south %d/%d %s\n", right[1], n[1],
                  north_is_red ? "red" : "green", right[0], n[0], north_is_red ? "green" : "red");
    assert_true(n[0] > 100 && n[1] > 100);
    assert_true(right[1] > 0.97 * n[1]);
    assert_true(right[0] > 0.97 * n[0]);
    free(mask);
}

static int reset_view(void **state)
{
    (void)state;
    zoomed = 0;
    return 0;
}

static int setup(void **state)
{
    (void)state;
    char img[1100], extra[1200];
    snprintf(img, sizeof img, "%s/two_colours.png", H.work);
    static uint8_t px[64 * 64 * 3];
    for (int y = 0; y < 64; y++)
        for (int x = 0; x < 64; x++) {
            uint8_t *p = px + 3 * (y * 64 + x);
            p[0] = y < 32 ? 220 : 30;
            p[1] = y < 32 ? 30 : 200;
            p[2] = y < 32 ? 25 : 40;
        }
    if (!stbi_write_png(img, 64, 64, 3, px, 64 * 3))
        return -1;
    snprintf(extra, sizeof extra, "--hair-size 1024 --color '%s'", img);
    if (!harness_bake("sphere.fur", "--hair-size 1024 --color '#966038'", path1, sizeof path1) ||
        !harness_bake("sphere2c.fur", extra, path2, sizeof path2) ||
        !harness_bake("sphere_white.fur", "--hair-size 1024 --color '#c8c8c8'", path3, sizeof path3))
        return -1;
    if (furrt_create(NULL, &rt, NULL) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = path1}, &sphere, NULL) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = path2}, &sphere2c, NULL) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = path3}, &sphere_white, NULL))
        return -1;
    return tangent_convention(path3);
}

static int teardown(void **state)
{
    (void)state;
    furrt_destroy(rt); /* frees the assets too */
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_render FURBAKE WORKDIR\n");
        return 1;
    }
    harness_furbake = argv[1];
    if (harness_init(argv[2], SIZE))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_fur_visible, reset_view),
        cmocka_unit_test_setup(test_more_shells_fewer_gaps, reset_view),
        cmocka_unit_test_setup(test_fins_fill_silhouette_gaps, reset_view),
        cmocka_unit_test_setup(test_fins_fade_face_on, reset_view),
        cmocka_unit_test_setup(test_fin_fade_weight, reset_view),
        cmocka_unit_test_setup(test_kajiya_kay_brightness, reset_view),
        cmocka_unit_test_setup(test_root_darkening, reset_view),
        cmocka_unit_test_setup(test_two_colour_fur, reset_view),
    };
    int rc = cmocka_run_group_tests(tests, setup, teardown);
    harness_free();
    return rc;
}
