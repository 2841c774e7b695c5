/* test_motion.c — the fur's motion (furrt.h "motion"), measured by reading the motion state
 * back: the position pass against the sphere's own parametrisation, the GPU update against a
 * plain C version of it (motion_ref.h), hair under gravity at rest, lag / overshoot / settling
 * of a turn, energy without input, frame-rate independence, the bend limit, fins bending with
 * the state, rendered fur hanging down, a zero state drawn as straight hair, a deforming mesh,
 * and every GL object released. The sphere is `furbake bake builtin:sphere:48` (radius 1,
 * hair 0.15; harness.h). */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"
#include "motion_ref.h"

#include <stb_image_write.h>

#define SIZE 128
#define HALF 1.4f

static furrt *rt;
static furrt_asset *sphere, *striped;
static char sphere_path[1024], striped_path[1024];
static furrt_asset_info info;

/* --- helpers ------------------------------------------------------------ */

static float *read_channel(const furrt_motion *m, furrt_motion_channel ch)
{
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    size_t n = 4 * (size_t)mi.resolution * mi.resolution;
    float *buf = malloc(sizeof(float) * n);
    assert_non_null(buf);
    assert_int_equal(furrt_motion_read(rt, m, ch, buf, n, NULL), FURRT_OK);
    return buf;
}

static furrt_motion *make_motion_for(furrt_asset *a, uint32_t res)
{
    furrt_motion *m = NULL;
    furrt_error err;
    assert_int_equal(furrt_motion_create(rt, a, &(furrt_motion_desc){.resolution = res}, &m, &err),
                     FURRT_OK);
    return m;
}

static furrt_motion *make_motion(uint32_t res) { return make_motion_for(sphere, res); }

static void rot_y(double deg, float model[16])
{
    double a = deg * H_PI / 180.0, c = cos(a), s = sin(a);
    float m[16] = {(float)c, 0, (float)-s, 0, 0, 1, 0, 0, (float)s, 0, (float)c, 0, 0, 0, 0, 1};
    memcpy(model, m, sizeof m);
}

static void step(furrt_motion *m, const float model[16], float dt, const furrt_motion_params *p)
{
    furrt_motion_step_desc d = {.dt = dt};
    if (model)
        memcpy(d.model, model, sizeof d.model);
    if (p)
        d.params = *p;
    furrt_error err;
    assert_int_equal(furrt_motion_step(rt, m, &d, &err), FURRT_OK);
}

/* The turn of these tests: about +Y, up to `rate` deg/s at `accel` deg/s^2, an instant stop
 * at `stop` seconds. Angle at time t, integrated exactly. */
typedef struct turn {
    double rate, accel, stop;
} turn;

static double turn_angle(const turn *tr, double t)
{
    double ramp = tr->rate / tr->accel;
    double te = t < tr->stop ? t : tr->stop;
    if (te <= ramp)
        return 0.5 * tr->accel * te * te;
    return 0.5 * tr->accel * ramp * ramp + tr->rate * (te - ramp);
}

/* Mean over the covered texels with |y| < ylim of s . (direction of travel of a point turning
 * about +Y with positive rate: normalize(Y x p)), in the object's frame at angle. */
static double mean_along(const furrt_motion *m, double ylim, double *mean_len)
{
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *disp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    double sum = 0, len = 0;
    int n = 0;
    for (size_t i = 0; i < (size_t)mi.resolution * mi.resolution; i++) {
        const float *p = pos + 4 * i, *s = disp + 4 * i;
        if (p[3] != 1.0f || fabs(p[1]) >= ylim)
            continue;
        double t[3] = {p[2], 0, -p[0]}; /* Y x p */
        double tl = sqrt(t[0] * t[0] + t[2] * t[2]);
        if (tl < 1e-6)
            continue;
        sum += (s[0] * t[0] + s[2] * t[2]) / tl;
        len += sqrt((double)s[0] * s[0] + (double)s[1] * s[1] + (double)s[2] * s[2]);
        n++;
    }
    free(pos);
    free(disp);
    assert_true(n > 100);
    if (mean_len)
        *mean_len = len / n;
    return sum / n;
}

static double mean_energy(const furrt_motion *m)
{
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *disp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    double e = 0;
    int n = 0;
    for (size_t i = 0; i < (size_t)mi.resolution * mi.resolution; i++)
        if (pos[4 * i + 3] == 1.0f) {
            e += disp[4 * i + 3];
            n++;
        }
    free(pos);
    free(disp);
    return e / n;
}

/* --- the position pass --------------------------------------------------- */

/* World position and dP/du, dP/dv at texel centres against the sphere's parametrisation
 * (primitives.c: u = phi / 2 pi, v = theta / pi from +Y, x = sin(theta) cos(phi),
 * z = -sin(theta) sin(phi)). The mesh is faceted (48 x 24): a flat triangle lies within
 * 1 - cos(pi / 24) < 0.009 of the sphere, and its dP/du is the chord's, within the facet's
 * half angle (3.75 deg, 6.5%) of the tangent's direction. The pole fans are left out. */
static void test_position_pass(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(128);
    step(m, NULL, 1.0f / 60.0f, NULL);
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *tu = read_channel(m, FURRT_MOTION_BASIS_U),
          *tv = read_channel(m, FURRT_MOTION_BASIS_V);
    int covered = 0, dilated = 0, checked = 0;
    double max_perr = 0, sum_terr = 0, max_terr = 0;
    for (int j = 0; j < 128; j++)
        for (int i = 0; i < 128; i++) {
            size_t k = 4 * ((size_t)j * 128 + i);
            covered += pos[k + 3] == 1.0f;
            dilated += pos[k + 3] == 0.5f;
            double u = (i + 0.5) / 128.0, v = (j + 0.5) / 128.0;
            if (pos[k + 3] != 1.0f || v < 1.5 / 24 || v > 1 - 1.5 / 24)
                continue;
            double th = H_PI * v, ph = 2 * H_PI * u;
            double P[3] = {sin(th) * cos(ph), cos(th), -sin(th) * sin(ph)};
            double U[3] = {-2 * H_PI * sin(th) * sin(ph), 0, -2 * H_PI * sin(th) * cos(ph)};
            double V[3] = {H_PI * cos(th) * cos(ph), -H_PI * sin(th), -H_PI * cos(th) * sin(ph)};
            double pe = 0, ue = 0, ve = 0, ul = 0, vl = 0;
            for (int c = 0; c < 3; c++) {
                pe += (pos[k + c] - P[c]) * (pos[k + c] - P[c]);
                ue += (tu[k + c] - U[c]) * (tu[k + c] - U[c]);
                ve += (tv[k + c] - V[c]) * (tv[k + c] - V[c]);
                ul += U[c] * U[c];
                vl += V[c] * V[c];
            }
            /* dP/du of a flat triangle is its chord's, taken on one of the two rings it spans:
             * besides the facet angle its length is off by up to |cot(theta)| dtheta; dP/dv
             * is taken on one of the two meridians, whose horizontal part (pi |cos(theta)|
             * of pi) points up to dphi = 2 pi / 48 away. */
            double bu = 0.07 + fabs(cos(th) / sin(th)) * H_PI / 24;
            double bv = 0.07 + fabs(cos(th)) * 2 * H_PI / 48;
            double te = fmax(sqrt(ue / ul) / bu, sqrt(ve / vl) / bv);
            max_perr = fmax(max_perr, sqrt(pe));
            max_terr = fmax(max_terr, te);
            sum_terr += fmax(sqrt(ue / ul), sqrt(ve / vl));
            checked++;
        }
    print_message("position pass 128^2: %d covered, %d gutter texels filled; %d checked: position "
                  "within %.4f of the sphere, dP/du, dP/dv within %.2f of their bounds (mean "
                  "relative error %.4f)\n",
                  covered, dilated, checked, max_perr, max_terr, sum_terr / checked);
    assert_true(checked > 10000);
    assert_true(max_perr < 0.012);
    assert_true(max_terr < 1.0);
    assert_true(sum_terr / checked < 0.1);
    /* Every texel within the dilation radius (3) of a covered one holds a value. */
    int holes = 0;
    for (int j = 0; j < 128; j++)
        for (int i = 0; i < 128; i++) {
            if (pos[4 * ((size_t)j * 128 + i) + 3] != 0.0f)
                continue;
            for (int dj = -3; dj <= 3; dj++)
                for (int di = -3; di <= 3; di++) {
                    int a = i + di, b = j + dj;
                    if (a >= 0 && a < 128 && b >= 0 && b < 128 && di * di + dj * dj <= 9 &&
                        pos[4 * ((size_t)b * 128 + a) + 3] == 1.0f)
                        holes++;
                }
        }
    assert_int_equal(holes, 0);
    free(pos);
    free(tu);
    free(tv);
    furrt_motion_destroy(rt, m);
}

/* --- the update against the plain C version ------------------------------ */

static void test_update_matches_cpu(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    /* A turn speeding up and a sideways sway (translation), unequal frame steps, wind. */
    furrt_motion_params p = {.wind = {1.5f, 0.0f, 2.0f}, .drag = 1.5f};
    float model[16];
    double t = 0;
    const int frames = 12;
    float *in = NULL, *p1 = NULL, *p2 = NULL, *pu = NULL, *pv = NULL;
    float dt = 0;
    for (int f = 0; f < frames; f++) {
        dt = f % 2 ? 1.0f / 45.0f : 1.0f / 60.0f;
        t += dt;
        rot_y(0.5 * 300.0 * t * t, model);
        model[12] = (float)(0.3 * sin(3.0 * t));
        if (f == frames - 1) {
            in = read_channel(m, FURRT_MOTION_STATE);
            p1 = read_channel(m, FURRT_MOTION_POSITION);
            p2 = read_channel(m, FURRT_MOTION_PREV_POSITION);
            pu = read_channel(m, FURRT_MOTION_BASIS_U);
            pv = read_channel(m, FURRT_MOTION_BASIS_V);
        }
        step(m, model, dt, &p);
    }
    float *p0 = read_channel(m, FURRT_MOTION_POSITION), *tu = read_channel(m, FURRT_MOTION_BASIS_U),
          *tv = read_channel(m, FURRT_MOTION_BASIS_V), *gpu = read_channel(m, FURRT_MOTION_STATE),
          *gdisp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    motion_ref_params q = {.dt0 = dt, .dt1 = dt == 1.0f / 45.0f ? 1.0f / 60.0f : 1.0f / 45.0f,
                           .history = 3, .gravity = {0, -9.81, 0}, .wind = {1.5, 0, 2.0},
                           .drag = 1.5, .k = mi.stiffness, .zeta = mi.damping,
                           .smax = sin(mi.bend_limit), .L = mi.hair_length, .h = 1.0 / 240.0,
                           .substeps = (int)mi.last_substeps};
    assert_true(mi.last_substeps >= 3 && mi.last_substeps <= 6);
    double max_s = 0, max_v = 0, err_s = 0, err_v = 0, err_d = 0, max_d = 0;
    int n = 0;
    for (size_t i = 0; i < 64 * 64; i++) {
        if (p0[4 * i + 3] == 0.0f)
            continue;
        double a[3], b[3], c[3], U[3], V[3], PU[3], PV[3], sin_[4], out[4], disp[4];
        for (int k = 0; k < 3; k++) {
            a[k] = p0[4 * i + k], b[k] = p1[4 * i + k], c[k] = p2[4 * i + k];
            U[k] = tu[4 * i + k], V[k] = tv[4 * i + k];
            PU[k] = pu[4 * i + k], PV[k] = pv[4 * i + k];
        }
        for (int k = 0; k < 4; k++)
            sin_[k] = in[4 * i + k];
        motion_ref_texel(&q, a, b, c, U, V, PU, PV, sin_, out, disp);
        for (int k = 0; k < 2; k++) {
            max_s = fmax(max_s, fabs(out[k]));
            max_v = fmax(max_v, fabs(out[2 + k]));
            err_s = fmax(err_s, fabs(out[k] - gpu[4 * i + k]));
            err_v = fmax(err_v, fabs(out[2 + k] - gpu[4 * i + 2 + k]));
        }
        for (int k = 0; k < 3; k++) {
            max_d = fmax(max_d, fabs(disp[k]));
            err_d = fmax(err_d, fabs(disp[k] - gdisp[4 * i + k]));
        }
        n++;
    }
    print_message("GPU vs C update on %d texels: state within %.2e of %.3f, velocity within %.2e "
                  "of %.3f, world displacement within %.2e of %.3f\n",
                  n, err_s, max_s, err_v, max_v, err_d, max_d);
    /* Float against double: the second difference of positions of size 1 over steps of 1/60 s
     * loses about 2^-24 * 4 / (1/60)^2 ~ 1e-3 units/s^2 against forces of ~10 (1e-4), and the
     * dual basis at stretched texels adds a few times that: 1e-3 of the largest value. */
    assert_true(n > 2000);
    assert_true(max_s > 0.01 && max_v > 0.01);
    assert_true(err_s <= 1e-3 * max_s);
    assert_true(err_v <= 1e-3 * max_v);
    assert_true(err_d <= 1e-3 * max_d);
    free(in), free(p1), free(p2), free(pu), free(pv), free(p0), free(tu), free(tv), free(gpu), free(gdisp);
    furrt_motion_destroy(rt, m);
}

/* --- at rest under gravity ------------------------------------------------ */

static void test_gravity_at_rest(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(128);
    for (int f = 0; f < 240; f++) /* 4 s: the default damping leaves e^-13 of the start */
        step(m, NULL, 1.0f / 60.0f, NULL);
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *disp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    double ang = 0, ratio = 0, pole = 0, equator = 0;
    int ns = 0, np = 0, ne = 0;
    for (size_t i = 0; i < 128 * 128; i++) {
        const float *p = pos + 4 * i, *s = disp + 4 * i;
        if (p[3] != 1.0f)
            continue;
        double l = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
        double n[3] = {p[0] / l, p[1] / l, p[2] / l};
        /* down the slope: gravity's tangent-plane part */
        double gt[3] = {-n[1] * -9.81 * n[0], -9.81 - n[1] * -9.81 * n[1], -n[1] * -9.81 * n[2]};
        double gl = sqrt(gt[0] * gt[0] + gt[1] * gt[1] + gt[2] * gt[2]);
        double sl = sqrt((double)s[0] * s[0] + (double)s[1] * s[1] + (double)s[2] * s[2]);
        if (fabs(n[1]) < 0.7) {
            double c = (s[0] * gt[0] + s[1] * gt[1] + s[2] * gt[2]) / (sl * gl);
            ang += acos(fmin(fmax(c, -1.0), 1.0)) * 180.0 / H_PI;
            /* the spring's rest: |d| = |g_t| / k, so |s| = |g_t| / (k L) */
            ratio += sl / (gl / (mi.stiffness * mi.hair_length));
            ns++;
        }
        if (fabs(n[1]) > 0.995) /* within 5.7 deg of a pole: |g_t| < 0.1 g */
            pole += sl, np++;
        if (fabs(n[1]) < 0.1)
            equator += sl, ne++;
    }
    ang /= ns, ratio /= ns, pole /= np, equator /= ne;
    print_message("gravity at rest (k %.1f /s^2, L %.3f): on the sides the hair points %.2f deg "
                  "off down-slope, |s| = %.4f x |g_t| / (k L); |s| %.4f near the poles, %.4f at "
                  "the equator\n",
                  mi.stiffness, mi.hair_length, ang, ratio, pole, equator);
    assert_true(ns > 3000 && np > 50 && ne > 500);
    assert_true(ang < 10.0);
    assert_true(fabs(ratio - 1.0) < 0.03);
    /* The default stiffness bends the hair by 35% of its length where gravity is tangential. */
    assert_true(fabs(equator - 0.35) < 0.02);
    assert_true(pole < 0.1 * equator);
    free(pos);
    free(disp);
    furrt_motion_destroy(rt, m);
}

/* --- a turn: lag, overshoot, settling, energy ----------------------------- */

static void test_turn_lag_overshoot_settle(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    furrt_motion_params p = {.no_gravity = true};
    turn tr = {.rate = 180, .accel = 360, .stop = 3.0};
    const float dt = 1.0f / 60.0f;
    float model[16];
    double ramp_min = 0, steady = 0, steady_expect = 0, over_max = 0, end_along = 0, end_len = 0, peak_len = 0;
    double e_prev = INFINITY, e_rise = 0, e0 = 0;
    int frames = (int)((tr.stop + 10.0) * 60 + 0.5);
    for (int f = 1; f <= frames; f++) {
        double t = f * (double)dt;
        rot_y(turn_angle(&tr, t), model);
        step(m, model, dt, &p);
        double len, al = mean_along(m, 0.7, &len);
        peak_len = fmax(peak_len, len);
        if (t < 0.5)
            ramp_min = fmin(ramp_min, al);
        if (fabs(t - 2.9) < 1e-6) { /* 2.4 s at the full rate: the swing has died down */
            steady = al;
            /* air drag against v = w rho: the spring holds s = -drag w rho / (k L) */
            furrt_motion_info mi;
            furrt_motion_get_info(m, &mi);
            float *pos = read_channel(m, FURRT_MOTION_POSITION);
            int n = 0;
            for (size_t i = 0; i < 64 * 64; i++)
                if (pos[4 * i + 3] == 1.0f && fabs(pos[4 * i + 1]) < 0.7) {
                    double rho = sqrt((double)pos[4 * i] * pos[4 * i] + (double)pos[4 * i + 2] * pos[4 * i + 2]);
                    if (rho > 1e-6) {
                        steady_expect += -1.0 * H_PI * rho / (mi.stiffness * mi.hair_length);
                        n++;
                    }
                }
            steady_expect /= n;
            free(pos);
        }
        if (t > tr.stop && t < tr.stop + 1.0)
            over_max = fmax(over_max, al);
        if (t >= tr.stop + 3 * dt) { /* no input: the root is at rest */
            double e = mean_energy(m);
            if (e_prev == INFINITY)
                e0 = e;
            if (e > e_prev)
                e_rise = fmax(e_rise, e - e_prev);
            e_prev = e;
        }
        if (fabs(t - (tr.stop + 3.0)) < 1e-6)
            end_along = al, end_len = len;
    }
    print_message("turn 0 -> 180 deg/s at 360 deg/s^2, stop at 3 s: along travel %.4f while "
                  "speeding up, %.4f turning steadily (drag; formula %.4f), up to %+.4f after the "
                  "stop; 3 s later %.5f (mean |s| %.5f of a peak %.4f); energy from %.3g, largest "
                  "rise %.2g\n",
                  ramp_min, steady, steady_expect, over_max, end_along, end_len, peak_len, e0,
                  e_rise);
    assert_true(ramp_min < -0.02);      /* lags against the direction of travel */
    assert_true(fabs(steady - steady_expect) < 0.03 * fabs(steady_expect)); /* trails (drag) */
    assert_true(over_max > 0.02);       /* swings past rest after the stop */
    assert_true(fabs(end_along) < 0.02 * fabs(ramp_min)); /* settled within 3 s */
    assert_true(end_len < 0.02 * peak_len);
    assert_true(e0 > 0);
    assert_true(e_rise <= 1e-6 * e0);   /* energy never grows without input */
    furrt_motion_destroy(rt, m);
}

/* Energy with gravity on: kinetic + spring - gravity . d falls, after a sideways kick. */
static void test_energy_with_gravity(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    float model[16];
    const float dt = 1.0f / 60.0f;
    double e_prev = INFINITY, e_rise = 0, e_first = 0, e_last = 0;
    for (int f = 0; f < 60 * 11; f++) {
        double t = f * (double)dt;
        /* a 0.2 s shove along x, then nothing for 10 s */
        double x = t < 0.2 ? 0.5 * 10.0 * t * t : 0.2 + 2.0 * (t - 0.2);
        if (t >= 0.2)
            x = 0.2; /* stops dead */
        rot_y(0, model);
        model[12] = (float)x;
        step(m, model, dt, NULL);
        if (t > 0.3) {
            double e = mean_energy(m);
            if (e_prev == INFINITY)
                e_first = e;
            if (e > e_prev)
                e_rise = fmax(e_rise, e - e_prev);
            e_prev = e_last = e;
        }
    }
    print_message("gravity on, after a shove: energy %.5g -> %.5g over 10 s, largest rise %.2g\n",
                  e_first, e_last, e_rise);
    assert_true(e_last < e_first);
    assert_true(e_rise <= 1e-6 * fabs(e_first));
    furrt_motion_destroy(rt, m);
}

/* --- frame-rate independence ---------------------------------------------- */

static float *run_turn_at(double fps, double until, const turn *tr)
{
    furrt_motion *m = make_motion(64);
    furrt_motion_params p = {.no_gravity = true};
    float model[16];
    int frames = (int)(until * fps + 0.5);
    for (int f = 0; f <= frames; f++) { /* the first step sees the object at rest at t = 0 */
        rot_y(turn_angle(tr, f / fps), model);
        step(m, model, (float)(1.0 / fps), &p);
    }
    float *d = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_destroy(rt, m);
    return d;
}

static void test_frame_rate_independent(void **state)
{
    (void)state;
    turn tr = {.rate = 180, .accel = 360, .stop = 1.0};
    /* times that are whole frames at both rates: multiples of 1/6 s */
    const double times[] = {0.5, 0.8333333333, 1.1666666667, 1.5};
    double worst = 0;
    for (size_t k = 0; k < sizeof times / sizeof times[0]; k++) {
        float *a = run_turn_at(30, times[k], &tr), *b = run_turn_at(144, times[k], &tr);
        double num = 0, den = 0;
        for (size_t i = 0; i < 64 * 64; i++)
            for (int c = 0; c < 3; c++) {
                num += (a[4 * i + c] - b[4 * i + c]) * (a[4 * i + c] - b[4 * i + c]);
                den += b[4 * i + c] * b[4 * i + c];
            }
        double rel = sqrt(num / den);
        print_message("t = %.3f s: 30 vs 144 fps displacement fields differ by %.2f%% (rms "
                      "|s| %.4f)\n",
                      times[k], 100 * rel, sqrt(den / (64 * 64)));
        worst = fmax(worst, rel);
        free(a);
        free(b);
    }
    assert_true(worst < 0.05);
}

/* A 0.5 s hitch: one long frame stays finite and within the bend limit. */
static void test_hitch_stable(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    float model[16];
    rot_y(0, model);
    step(m, model, 1.0f / 60.0f, NULL);
    step(m, model, 1.0f / 60.0f, NULL);
    rot_y(60, model); /* the object turned 60 degrees during the hitch */
    step(m, model, 0.5f, NULL);
    rot_y(61, model);
    step(m, model, 1.0f / 60.0f, NULL);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    float *d = read_channel(m, FURRT_MOTION_DISPLACEMENT), *s = read_channel(m, FURRT_MOTION_STATE);
    double mx = 0;
    int bad = 0;
    for (size_t i = 0; i < 64 * 64; i++) {
        for (int c = 0; c < 4; c++)
            bad += !isfinite(d[4 * i + c]) || !isfinite(s[4 * i + c]);
        mx = fmax(mx, sqrt((double)d[4 * i] * d[4 * i] + (double)d[4 * i + 1] * d[4 * i + 1] +
                           (double)d[4 * i + 2] * d[4 * i + 2]));
    }
    print_message("after a 0.5 s hitch: largest |s| %.4f (limit %.4f), %d non-finite\n", mx,
                  sin(mi.bend_limit), bad);
    assert_int_equal(bad, 0);
    assert_true(mx <= sin(mi.bend_limit) * 1.0001);
    free(d);
    free(s);
    furrt_motion_destroy(rt, m);
}

/* --- the bend limit --------------------------------------------------------- */

static void test_bend_limit(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    /* A gale that would bend the hair three times over: every texel stops at its limit. */
    furrt_motion_params p = {.no_gravity = true, .wind = {0, 0, 60.0f}, .bend_limit = 0.8f,
                             .stiffness = 100.0f};
    for (int f = 0; f < 120; f++)
        step(m, NULL, 1.0f / 60.0f, &p);
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *d = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    double mx = 0, at_limit = 0;
    int n = 0;
    for (size_t i = 0; i < 64 * 64; i++) {
        if (pos[4 * i + 3] != 1.0f)
            continue;
        double l = sqrt((double)d[4 * i] * d[4 * i] + (double)d[4 * i + 1] * d[4 * i + 1] +
                        (double)d[4 * i + 2] * d[4 * i + 2]);
        mx = fmax(mx, l);
        /* where the wind is mostly tangential (|z| small), the hair is held at the limit */
        double pl = sqrt((double)pos[4 * i] * pos[4 * i] + (double)pos[4 * i + 1] * pos[4 * i + 1] +
                         (double)pos[4 * i + 2] * pos[4 * i + 2]);
        if (fabs(pos[4 * i + 2] / pl) < 0.5) {
            at_limit += l;
            n++;
        }
    }
    at_limit /= n;
    print_message("bend limit 0.8 rad (|s| <= %.4f): largest |s| %.5f, mean %.5f where the wind "
                  "is tangential\n",
                  sin(0.8), mx, at_limit);
    assert_true(mx <= sin(0.8) * (1 + 1e-5));
    assert_true(at_limit > 0.98 * sin(0.8));
    free(pos);
    free(d);
    furrt_motion_destroy(rt, m);
}

/* --- the report's model ------------------------------------------------------------ */

/* F = F_external + p x alpha, blended with the last frame: at rest it settles where the spring
 * does (|s| = |g_t| / (k L)); it sees the object's rotation but not its translation, which the
 * spring model (driven by each texel's own position history) does. */
static void test_report_model(void **state)
{
    (void)state;
    furrt_motion_params rep = {.model = FURRT_MOTION_REPORT};
    furrt_motion *m = make_motion(64);
    for (int f = 0; f < 120; f++)
        step(m, NULL, 1.0f / 60.0f, &rep);
    double eq_len;
    mean_along(m, 0.1, &eq_len);
    furrt_motion_destroy(rt, m);

    /* a shove along x without gravity: the spring model bends, the report's does not */
    double len[2];
    for (int k = 0; k < 2; k++) {
        furrt_motion_params p = {.model = k ? FURRT_MOTION_REPORT : FURRT_MOTION_SPRING,
                                 .no_gravity = true};
        m = make_motion(64);
        float model[16];
        for (int f = 0; f <= 12; f++) {
            double t = f / 60.0;
            rot_y(0, model);
            model[12] = (float)(0.5 * 20.0 * t * t);
            step(m, model, 1.0f / 60.0f, &p);
        }
        mean_along(m, 0.9, &len[k]);
        furrt_motion_destroy(rt, m);
    }
    /* a turn speeding up: p x alpha makes the report's hair lag too */
    furrt_motion_params p = {.model = FURRT_MOTION_REPORT, .no_gravity = true};
    m = make_motion(64);
    turn tr = {.rate = 180, .accel = 360, .stop = 10};
    float model[16];
    for (int f = 0; f <= 20; f++) {
        rot_y(turn_angle(&tr, f / 60.0), model);
        step(m, model, 1.0f / 60.0f, &p);
    }
    double lag = mean_along(m, 0.7, NULL);
    furrt_motion_destroy(rt, m);
    print_message("report model: |s| %.4f at the equator at rest (spring: 0.35); after a shove "
                  "along x, |s| %.4f (spring %.4f); speeding up a turn, along travel %.4f\n",
                  eq_len, len[1], len[0], lag);
    assert_true(fabs(eq_len - 0.35) < 0.02);
    assert_true(len[0] > 0.05);
    assert_true(len[1] < 1e-4);
    assert_true(lag < -0.01);
}

/* --- rendering ------------------------------------------------------------------ */

static void ortho(furrt_draw_desc *d) { harness_ortho(d, HALF); }

/* The strands' tilt in a region of the last render (under harness_ortho_at(.., half)): the
 * structure tensor of the coverage (alpha) in the frame (r, p = r turned 90 deg
 * counter-clockwise). Strands along r have their coverage gradients along p; strands tilted
 * from r toward p by beta turn the dominant gradient by beta too. Returns beta in degrees. */
static double strand_tilt(float half, double x0, double x1, double y0, double y1, double rx,
                          double ry)
{
    double jrr = 0, jpp = 0, jrp = 0, px = 2.0 * half / SIZE;
    for (int j = 1; j + 1 < SIZE; j++)
        for (int i = 1; i + 1 < SIZE; i++) {
            double x, y;
            harness_pixel_xy(i, j, half, &x, &y);
            if (x < x0 || x > x1 || y < y0 || y > y1)
                continue;
            const float *c = H.img;
            double gx = (c[4 * ((size_t)j * SIZE + i + 1) + 3] - c[4 * ((size_t)j * SIZE + i - 1) + 3]) / (2 * px);
            /* image rows run down, world y up */
            double gy = (c[4 * ((size_t)(j - 1) * SIZE + i) + 3] - c[4 * ((size_t)(j + 1) * SIZE + i) + 3]) / (2 * px);
            double gr = gx * rx + gy * ry, gp = -gx * ry + gy * rx;
            jrr += gr * gr, jpp += gp * gp, jrp += gr * gp;
        }
    double gamma = 0.5 * atan2(2 * jrp, jrr - jpp) * 180.0 / H_PI; /* from r, (-90, 90] */
    double beta = gamma - 90.0;
    if (beta <= -90.0)
        beta += 180.0;
    return beta;
}

/* Fur at the right-hand silhouette of the sphere (from +z) points out along +x; under gravity
 * it hangs: its strands turn toward -Y. */
static void test_render_hangs_down(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(128);
    for (int f = 0; f < 180; f++)
        step(m, NULL, 1.0f / 60.0f, NULL);
    const float half = 0.45f;
    furrt_draw_desc d = {.shell_count = 32, .length_scale = 2.0f};
    harness_ortho_at(&d, 1.15f, 0.0f, half);
    double L = 2.0 * info.hair_length;
    double tilt[2];
    for (int pass = 0; pass < 2; pass++) {
        d.motion = pass ? m : NULL;
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        tilt[pass] = strand_tilt(half, 1.0 + 0.15 * L, 1.0 + 0.85 * L, -0.3, 0.3, 1, 0);
    }
    /* At the equator gravity is all tangential: s = 0.35 down (the default stiffness), c =
     * 0.94; the strand p'(t) = c N + 2 t s turns by atan(2 t 0.35 / 0.94): 20 deg at t = 1/2. */
    print_message("strands at the right silhouette: %.1f deg straight, %.1f deg under gravity "
                  "(expected -20 at mid-length, -37 at the tips)\n",
                  tilt[0], tilt[1]);
    /* The visible strands weigh the tips (the strongest edges) more than t = 1/2: measured
     * between the root's 0 deg and the tip's atan(2 s / c) = 37 deg, give or take. */
    assert_true(fabs(tilt[0]) < 8.0);
    assert_true(tilt[1] < -12.0 && tilt[1] > -60.0);
    furrt_motion_destroy(rt, m);
}

/* A motion state at rest without forces draws what straight hair draws: the base and the
 * shells exactly; the fins are S-quad strips with motion and one quad without (the same
 * plane, rasterised along other diagonals), so a few of their edge pixels round otherwise. */
static void test_zero_motion_draws_straight(void **state)
{
    (void)state;
    furrt_motion *m = make_motion(64);
    furrt_motion_params p = {.no_gravity = true};
    step(m, NULL, 1.0f / 60.0f, &p);
    for (int fins = 0; fins < 2; fins++) {
        furrt_draw_desc d = {.shell_count = 24, .disable_fins = !fins};
        ortho(&d);
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        float *a = harness_copy();
        d.motion = m;
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        double mx = 0;
        int differ = 0;
        for (int k = 0; k < SIZE * SIZE * 4; k++) {
            double e = fabs(a[k] - H.img[k]);
            mx = fmax(mx, e);
            differ += e > 1.0 / 255;
        }
        print_message("zero motion vs straight hair, %s: %d channel values differ by more than "
                      "1/255 (largest %.4f)\n",
                      fins ? "with fins" : "base and shells", differ, mx);
        if (fins)
            assert_true(differ <= SIZE * SIZE * 4 / 500);
        else
            assert_true(mx < 1e-5);
        free(a);
    }
    furrt_motion_destroy(rt, m);
}

/* Fins bend with the state: seen from +z, wind along +x bends the fins at the top of the
 * silhouette to the right. Drawn alone, their strands p'(t) = c N + 2 t s (furrt.h, k = 2)
 * turn from the vertical by atan(2 t s / c), with s read back at the top. (Their outline stays
 * round: a ring of hairs all bent along it is a ring again.) */
/* The wind state of these two tests: +x at 5 units/s^2 against stiffness 60, no gravity. */
static furrt_motion *windy(furrt_asset *a, double *sx, double *c)
{
    furrt_motion *m = make_motion_for(a, 128);
    furrt_motion_params p = {.no_gravity = true, .wind = {5.0f, 0, 0}, .stiffness = 60.0f};
    for (int f = 0; f < 240; f++)
        step(m, NULL, 1.0f / 60.0f, &p);
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *disp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    double x = 0, ss = 0;
    int n = 0;
    for (size_t i = 0; i < 128 * 128; i++)
        if (pos[4 * i + 3] == 1.0f && pos[4 * i + 1] > 0.97f && fabs(pos[4 * i + 2]) < 0.2f) {
            x += disp[4 * i];
            ss += disp[4 * i] * disp[4 * i] + disp[4 * i + 1] * disp[4 * i + 1] +
                  disp[4 * i + 2] * disp[4 * i + 2];
            n++;
        }
    assert_true(n > 20);
    *sx = x / n;
    *c = sqrt(1 - ss / n);
    free(pos);
    free(disp);
    return m;
}

/* The mean s_x over the top of the sphere (world y > 0.97, |z| < 0.2): where wind along +x
 * lies in the tangent plane. */
static double top_sx(const furrt_motion *m)
{
    float *pos = read_channel(m, FURRT_MOTION_POSITION), *disp = read_channel(m, FURRT_MOTION_DISPLACEMENT);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    double x = 0;
    int n = 0;
    for (size_t i = 0; i < (size_t)mi.resolution * mi.resolution; i++)
        if (pos[4 * i + 3] == 1.0f && pos[4 * i + 1] > 0.97f && fabs(pos[4 * i + 2]) < 0.2f) {
            x += disp[4 * i];
            n++;
        }
    free(pos);
    free(disp);
    assert_true(n > 5);
    return x / n;
}

/* Gusts: a steady wind holds the hair still once it settles; the same wind with gusts of up
 * to 60% of its strength, once a second, keeps it swinging by a good part of its bend, around
 * about the same mean (the gusts' own mean is zero). */
static void test_wind_gusts(void **state)
{
    (void)state;
    furrt_motion *m[2] = {make_motion(64), make_motion(64)};
    furrt_motion_params p[2] = {
        {.no_gravity = true, .wind = {5.0f, 0, 0}, .stiffness = 60.0f},
        {.no_gravity = true, .wind = {5.0f, 0, 0}, .stiffness = 60.0f, .wind_gust = 0.6f, .wind_gust_hz = 1.0f},
    };
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, mean[2] = {0, 0};
    const int settle = 240, frames = 120; /* 4 s to settle (the spring's time constant is 0.3 s), then 2 s */
    for (int k = 0; k < 2; k++) {
        for (int f = 0; f < settle; f++)
            step(m[k], NULL, 1.0f / 60.0f, &p[k]);
        for (int f = 0; f < frames; f++) {
            step(m[k], NULL, 1.0f / 60.0f, &p[k]);
            double sx = top_sx(m[k]);
            lo[k] = fmin(lo[k], sx);
            hi[k] = fmax(hi[k], sx);
            mean[k] += sx / frames;
        }
        furrt_motion_destroy(rt, m[k]);
    }
    print_message("wind +x at the top: steady s_x %.4f (swing %.2g), gusty mean %.4f, swing %.4f\n", mean[0],
                  hi[0] - lo[0], mean[1], hi[1] - lo[1]);
    assert_true(mean[0] > 0.01);
    assert_true(hi[0] - lo[0] < 0.01 * mean[0]);
    assert_true(hi[1] - lo[1] > 0.3 * mean[0]);
    assert_true(fabs(mean[1] - mean[0]) < 0.35 * mean[0]);
}

/* The top row (world y) of the last render holding coverage above 0.05. */
static double top_of_coverage(float half)
{
    for (int j = 0; j < SIZE; j++)
        for (int i = 0; i < SIZE; i++)
            if (H.img[4 * ((size_t)j * SIZE + i) + 3] > 0.05f) {
                double x, y;
                harness_pixel_xy(i, j, half, &x, &y);
                return y;
            }
    return -INFINITY;
}

/* Seen from +z, wind along +x bends the hair at the top of the silhouette to the right. The
 * bent hair's curve is root + L (c t N + t^2 s) (furrt.h, k = 2): its strands turn from the
 * vertical by atan(2 t s / c), about atan(s / c) over the hair, with s read back at the top;
 * and it keeps its length, so the fur's top falls from 1 + L to about 1 + L c (a ring of hairs
 * all bent along it is a ring again, a little higher: + (L s)^2 / (2 (1 + L c))).
 * Fins drawn alone: their geometry bends. Shells drawn alone: their back-traced hairs. */
static void bent_strands(int fins, double *tilt0, double *tilt1, double *expect, double *top0,
                         double *top1, double *top_expect, double *straight_top, double *curve)
{
    double sx, c;
    furrt_motion *m = windy(sphere, &sx, &c);
    double L = 2.0 * info.hair_length; /* drawn at length x2 */
    const float half = 0.5f;
    furrt_draw_desc d = {.disable_base = true, .disable_shells = !!fins, .disable_fins = !fins,
                         .shell_count = 64, .length_scale = 2.0f};
    harness_ortho_at(&d, 0.0f, 1.15f, half);
    double tilt[2], top[2];
    for (int pass = 0; pass < 2; pass++) {
        d.motion = pass ? m : NULL;
        assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
        tilt[pass] = strand_tilt(half, -0.25, 0.25, 1.0 + 0.2 * L * c, 1.0 + 0.8 * L * c, 0, 1);
        top[pass] = top_of_coverage(half);
    }
    /* the curve: lower down the strands lean less (atan(2 t s / c) at t = 0.3 and 0.7) */
    double lo = strand_tilt(half, -0.25, 0.25, 1.0 + 0.15 * L * c, 1.0 + 0.45 * L * c, 0, 1);
    double hi = strand_tilt(half, -0.25, 0.25, 1.0 + 0.55 * L * c, 1.0 + 0.85 * L * c, 0, 1);
    print_message("%s: strands lean %.1f deg at t 0.15..0.45, %.1f at 0.55..0.85 (expected "
                  "about %.1f and %.1f)\n",
                  fins ? "fins" : "shells", lo, hi, -atan(0.6 * sx / c) * 180 / H_PI,
                  -atan(1.4 * sx / c) * 180 / H_PI);
    *curve = lo - hi;
    /* strands tilted right (toward +x = -p for r = up) have negative beta */
    *tilt0 = tilt[0], *tilt1 = tilt[1];
    *expect = -atan(sx / c) * 180.0 / H_PI;
    *top0 = top[0], *top1 = top[1];
    *top_expect = 1 + L * c + (L * sx) * (L * sx) / (2 * (1 + L * c));
    *straight_top = 1 + L;
    print_message("%s, wind +x: s_x %.3f, c %.3f at the top; strands %.1f deg straight, %.1f deg "
                  "bent (expected about %.1f); top of the fur %.3f straight (1 + L = %.3f), %.3f "
                  "bent (expected %.3f)\n",
                  fins ? "fins" : "shells", sx, c, tilt[0], tilt[1], *expect, top[0], 1 + L,
                  top[1], *top_expect);
    assert_true(sx > 0.3);
    furrt_motion_destroy(rt, m);
}

static void test_fins_follow_state(void **state)
{
    (void)state;
    double t0, t1, e, top0, top1, te, ts, curve, px = 1.0 / SIZE; /* half 0.5: 1/128 a pixel */
    bent_strands(1, &t0, &t1, &e, &top0, &top1, &te, &ts, &curve);
    assert_true(curve > 10.0); /* expected about 21 deg more lean at the tips: k = 2 */
    assert_true(fabs(t0) < 10.0);
    assert_true(fabs(t1 - e) < 0.35 * fabs(e));
    assert_true(fabs(top0 - ts) < 3 * px);
    assert_true(fabs(top1 - te) < 3 * px);
}

/* The shells back-trace: at height h a shell shows the hair rooted at UV - L (a, b) t^2, t =
 * h / c, in the colour of the base texture at that root. Face-on, where wind +x lies in the
 * tangent plane, a sphere baked with stripes along u shows them shifted toward +x: every
 * hair's colour comes from its root, up to L s_x to the left (the outer shells, drawn last,
 * weigh most). At the top of the silhouette the shells stop at 1 + L c: the shell at height h
 * shows hair only where h <= c. */
static void test_shells_back_trace(void **state)
{
    (void)state;
    double sx, c;
    furrt_motion *m = windy(striped, &sx, &c);
    double L = 2.0 * info.hair_length;
    const float half = 0.5f;
    furrt_draw_desc d = {.disable_base = true, .disable_fins = true, .shell_count = 64,
                         .length_scale = 2.0f};
    harness_ortho_at(&d, 0.0f, 0.0f, half);
    assert_int_equal(harness_render(rt, striped, &d, NULL), FURRT_OK);
    float *straight = harness_copy();
    d.motion = m;
    assert_int_equal(harness_render(rt, striped, &d, NULL), FURRT_OK);
    /* the shift of the red-minus-green signal that matches best */
    enum { W = 24, MAXS = 30 };
    int best = 0;
    double best_score = -INFINITY;
    for (int sh = -MAXS; sh <= MAXS; sh++) {
        double score = 0;
        for (int j = SIZE / 2 - W; j < SIZE / 2 + W; j++)
            for (int i = SIZE / 2 - W; i < SIZE / 2 + W; i++) {
                const float *b = H.img + 4 * ((size_t)j * SIZE + i + sh);
                const float *a = straight + 4 * ((size_t)j * SIZE + i);
                score += (b[0] - b[1]) * (a[0] - a[1]);
            }
        if (score > best_score)
            best_score = score, best = sh;
    }
    double shift = best * (2.0 * half / SIZE), tip = L * sx;
    harness_ortho_at(&d, 0.0f, 1.15f, half);
    d.motion = NULL;
    assert_int_equal(harness_render(rt, striped, &d, NULL), FURRT_OK);
    double top0 = top_of_coverage(half);
    d.motion = m;
    assert_int_equal(harness_render(rt, striped, &d, NULL), FURRT_OK);
    double top1 = top_of_coverage(half);
    print_message("shells, wind +x: face-on the stripes move %+.4f (the tip's L s_x = %.4f); top "
                  "of the fur %.3f straight (1 + L = %.3f), %.3f bent (1 + L c = %.3f)\n",
                  shift, tip, top0, 1 + L, top1, 1 + L * c);
    assert_true(shift > 0.2 * tip && shift < 1.05 * tip);
    double px = 2.0 * half / SIZE;
    assert_true(fabs(top0 - (1 + L)) < 3 * px);
    assert_true(fabs(top1 - (1 + L * c)) < 3 * px + 0.1 * L * (1 - c));
    free(straight);
    furrt_motion_destroy(rt, m);
}

/* A sphere squashed and released through furrt_motion_set_vertices, no rigid motion: the
 * hair moves; unsquashed, it stays straight. */
static void test_deforming_mesh(void **state)
{
    (void)state;
    fur_asset *fa = NULL;
    assert_int_equal(fur_open_file(sphere_path, &fa, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(fa);
    uint32_t nv = v->params->vertex_count;
    float *pos = malloc(12 * (size_t)nv);
    furrt_motion *m = make_motion(64), *still = make_motion(64);
    furrt_motion_params p = {.no_gravity = true};
    double peak = 0;
    for (int f = 1; f <= 45; f++) {
        double t = f / 60.0, sq = 1.0 - 0.3 * sin(2 * H_PI * 2.0 * t); /* 2 Hz squash in y */
        for (uint32_t i = 0; i < nv; i++) {
            double r = 1.0 / sqrt(sq); /* keep the volume */
            pos[3 * i] = (float)(v->positions[3 * i] * r);
            pos[3 * i + 1] = (float)(v->positions[3 * i + 1] * sq);
            pos[3 * i + 2] = (float)(v->positions[3 * i + 2] * r);
        }
        assert_int_equal(furrt_motion_set_vertices(rt, m, pos, v->normals, nv, NULL), FURRT_OK);
        step(m, NULL, 1.0f / 60.0f, &p);
        step(still, NULL, 1.0f / 60.0f, &p);
        double len;
        mean_along(m, 0.9, &len);
        peak = fmax(peak, len);
    }
    double still_len;
    mean_along(still, 0.9, &still_len);
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    /* the deformed instance draws */
    furrt_draw_desc d = {.shell_count = 16, .motion = m};
    ortho(&d);
    assert_int_equal(harness_render(rt, sphere, &d, NULL), FURRT_OK);
    int lit = 0;
    for (int k = 0; k < SIZE * SIZE; k++)
        lit += H.img[4 * k + 3] > 0.5f;
    print_message("squashed at 2 Hz: mean |s| up to %.4f; the still one %.6f; drawn: %d pixels\n",
                  peak, still_len, lit);
    assert_true(mi.deformed);
    assert_true(peak > 0.02);
    assert_true(still_len < 1e-4);
    assert_true(lit > SIZE * SIZE / 4);
    free(pos);
    fur_close(fa);
    furrt_motion_destroy(rt, m);
    furrt_motion_destroy(rt, still);
}

/* --- objects and arguments -------------------------------------------------------- */

static void count_obj(void *user, furrt_gl_kind kind, uint32_t name)
{
    (void)kind;
    (void)name;
    (*(int *)user)++;
}

static void test_objects_and_arguments(void **state)
{
    (void)state;
    int before = 0, during = 0, after = 0;
    furrt_enumerate_gl_objects(rt, count_obj, &before);
    furrt_motion *m = make_motion(32);
    float pos[3] = {0};
    assert_int_equal(furrt_motion_set_vertices(rt, m, pos, NULL, 1, NULL), FURRT_ERR_ARGUMENT);
    furrt_motion_step_desc bad = {.dt = 0};
    assert_int_equal(furrt_motion_step(rt, m, &bad, NULL), FURRT_ERR_ARGUMENT);
    bad.dt = NAN;
    assert_int_equal(furrt_motion_step(rt, m, &bad, NULL), FURRT_ERR_ARGUMENT);
    furrt_motion *x = NULL;
    assert_int_equal(furrt_motion_create(rt, sphere, &(furrt_motion_desc){.resolution = 5}, &x, NULL),
                     FURRT_ERR_ARGUMENT);
    assert_null(x);
    for (int f = 0; f < 10; f++)
        step(m, NULL, 1.0f / 60.0f, NULL);
    /* reset: straight hair, no history, no time */
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    assert_int_equal(mi.steps, 10);
    furrt_motion_reset(rt, m);
    furrt_motion_get_info(m, &mi);
    assert_int_equal(mi.steps, 0);
    assert_true(mi.time == 0.0);
    float *st = read_channel(m, FURRT_MOTION_STATE), *pp = read_channel(m, FURRT_MOTION_PREV_POSITION);
    double mx = 0;
    for (int i = 0; i < 4 * 32 * 32; i++)
        mx = fmax(mx, fabs(st[i]) + fabs(pp[i]));
    assert_true(mx == 0.0);
    free(st);
    free(pp);
    step(m, NULL, 1.0f / 60.0f, NULL);
    furrt_enumerate_gl_objects(rt, count_obj, &during);
    furrt_motion_destroy(rt, m);
    furrt_enumerate_gl_objects(rt, count_obj, &after);
    print_message("GL objects: %d before, %d with a motion state, %d after\n", before, during, after);
    assert_true(during > before);
    assert_int_equal(after, before);
    assert_int_equal(glGetError(), GL_NO_ERROR);
}

static int setup(void **state)
{
    (void)state;
    if (harness_init(H.work, SIZE))
        return -1;
    /* RG8 hair and f32 frames: test_zero_motion_draws_straight compares the straight and the
     * back-traced shell paths to 1e-5; llvmpipe filters an RGTC2 texture 2e-4 apart between them,
     * and the two paths round octahedral-decoded frames 1e-4 apart */
    if (!harness_bake("sphere.fur", "--color '#c8c8c8' --hair-format rg8 --vertex-format f32", sphere_path,
                      sizeof sphere_path))
        return -1;
    /* 16 stripes along u, red and green: the base colour shows where a hair's root is */
    enum { SW = 256, SH = 16 };
    static unsigned char img[SW * SH * 3];
    for (int j = 0; j < SH; j++)
        for (int i = 0; i < SW; i++) {
            unsigned char *q = img + 3 * (j * SW + i);
            int red = (i / (SW / 16)) % 2 == 0;
            q[0] = red ? 220 : 30, q[1] = red ? 30 : 220, q[2] = 30;
        }
    char png[1100], opt[1300];
    snprintf(png, sizeof png, "%s/stripes.png", H.work);
    if (!stbi_write_png(png, SW, SH, 3, img, SW * 3))
        return -1;
    snprintf(opt, sizeof opt, "--color '%s'", png);
    if (!harness_bake("striped.fur", opt, striped_path, sizeof striped_path))
        return -1;
    furrt_error err;
    if (furrt_create(NULL, &rt, &err) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &sphere, &err) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = striped_path}, &striped, &err)) {
        fprintf(stderr, "setup: %s\n", err.message);
        return -1;
    }
    furrt_asset_get_info(sphere, &info);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    furrt_asset_destroy(rt, sphere);
    furrt_asset_destroy(rt, striped);
    furrt_destroy(rt);
    harness_free();
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_motion FURBAKE WORKDIR\n");
        return 1;
    }
    harness_furbake = argv[1];
    H.work = argv[2];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_position_pass),
        cmocka_unit_test(test_update_matches_cpu),
        cmocka_unit_test(test_gravity_at_rest),
        cmocka_unit_test(test_turn_lag_overshoot_settle),
        cmocka_unit_test(test_energy_with_gravity),
        cmocka_unit_test(test_frame_rate_independent),
        cmocka_unit_test(test_hitch_stable),
        cmocka_unit_test(test_bend_limit),
        cmocka_unit_test(test_report_model),
        cmocka_unit_test(test_render_hangs_down),
        cmocka_unit_test(test_zero_motion_draws_straight),
        cmocka_unit_test(test_fins_follow_state),
        cmocka_unit_test(test_wind_gusts),
        cmocka_unit_test(test_shells_back_trace),
        cmocka_unit_test(test_deforming_mesh),
        cmocka_unit_test(test_objects_and_arguments),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
