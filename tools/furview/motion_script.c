/* motion_script.c — furview's scripted turn (--turn, --turn-accel, --stop-at), the bound
 * on the motion's work (--dt, --settle, --frames) and the per-frame trace measured from the
 * motion state (--trace). */
#include "view.h"

#include <math.h>
#include <stdlib.h>

/* The work a headless run with motion asks of furrt_motion_step() (view.h), checked before
 * any is done. */
int view_motion_check(const view_options *o)
{
    const view_motion *vm = &o->motion;
    if (!vm->enabled || !o->headless)
        return 0; /* the window steps once per displayed frame, by the clock */
    const double dt = vm->dt, settle = vm->settle, res = vm->resolution ? vm->resolution : 256.0;
    const double texels = res * res;
    const double settle_calls = settle > 1e-9 ? ceil((settle - 1e-9) / dt) : 0.0;
    const double step_time = dt < 1.0 ? dt : 1.0;
    const double settle_work = texels * (VIEW_STEP_WEIGHT * settle_calls +
                                         settle_calls * step_time / VIEW_MOTION_SUBSTEP);
    const double calls = settle_calls + o->frames;
    const double run_work = texels * (VIEW_STEP_WEIGHT * calls + calls * step_time / VIEW_MOTION_SUBSTEP);
    const char *what = NULL;
    double work = 0, limit = 0;
    /* a limit reached exactly (--settle 4 at the default dt, in float) is not over it */
    if (settle_work > VIEW_MAX_SETTLE_WORK * (1 + 1e-6)) {
        what = "before the first frame";
        work = settle_work;
        limit = VIEW_MAX_SETTLE_WORK;
    } else if (run_work > VIEW_MAX_RUN_WORK * (1 + 1e-6)) {
        what = "over the run";
        work = run_work;
        limit = VIEW_MAX_RUN_WORK;
    }
    if (!what)
        return 0;
    fprintf(stderr,
            "furview: --settle %g, --dt %g, --frames %d, --motion-res %.0f: %.3g motion steps and %.3g "
            "sub-steps of 1/%.0f s %s, %.3g texel-steps of work, more than %.3g: give a larger --dt, "
            "a shorter --settle, fewer --frames or a smaller --motion-res (furview --help, \"work:\")\n",
            settle, dt, o->frames, res, what[0] == 'b' ? settle_calls : calls,
            (what[0] == 'b' ? settle_calls : calls) * step_time / VIEW_MOTION_SUBSTEP, 1.0 / VIEW_MOTION_SUBSTEP,
            what, work, limit);
    return -1;
}

float view_turn_rate(const view_motion *vm, double t)
{
    double full = vm->turn, a = vm->turn_accel, w;
    if (a <= 0.0) {
        w = vm->stop_at >= 0.0f && t >= vm->stop_at ? 0.0 : full;
        return (float)w;
    }
    double sign = full < 0.0 ? -1.0 : 1.0;
    if (vm->stop_at < 0.0f || t < vm->stop_at)
        return (float)(sign * fmin(a * t, fabs(full)));
    double at_stop = fmin(a * vm->stop_at, fabs(full));
    return (float)(sign * fmax(at_stop - a * (t - vm->stop_at), 0.0));
}

double view_turn_angle(const view_motion *vm, double t0, double t1)
{
    /* The rate is piecewise linear: the trapezoid rule on 64 pieces is exact but for the
     * pieces holding a kink, whose error is below 1e-4 of the frame's turn. */
    enum { PIECES = 64 };
    double sum = 0.0, h = (t1 - t0) / PIECES;
    for (int i = 0; i < PIECES; i++)
        sum += 0.5 * h * (view_turn_rate(vm, t0 + i * h) + view_turn_rate(vm, t0 + (i + 1) * h));
    return sum;
}

int view_trace_measure(furrt *rt, const furrt_motion *m, float *scratch, view_trace_row *row)
{
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    size_t n = (size_t)mi.resolution * mi.resolution;
    float *pos = scratch, *prev = scratch + 4 * n, *disp = scratch + 8 * n;
    if (furrt_motion_read(rt, m, FURRT_MOTION_POSITION, pos, 4 * n, NULL) ||
        furrt_motion_read(rt, m, FURRT_MOTION_PREV_POSITION, prev, 4 * n, NULL) ||
        furrt_motion_read(rt, m, FURRT_MOTION_DISPLACEMENT, disp, 4 * n, NULL))
        return -1;
    double sum = 0.0, mx = 0.0, along = 0.0, energy = 0.0;
    uint32_t count = 0, moving = 0;
    for (size_t i = 0; i < n; i++) {
        if (pos[4 * i + 3] != 1.0f)
            continue; /* empty or a dilated gutter texel */
        const float *s = disp + 4 * i;
        double len = sqrt((double)s[0] * s[0] + (double)s[1] * s[1] + (double)s[2] * s[2]);
        sum += len;
        mx = len > mx ? len : mx;
        energy += s[3];
        count++;
        if (prev[4 * i + 3] > 0.0f) {
            double v[3] = {pos[4 * i] - prev[4 * i], pos[4 * i + 1] - prev[4 * i + 1],
                           pos[4 * i + 2] - prev[4 * i + 2]};
            double vl = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (vl > 1e-7) {
                along += (s[0] * v[0] + s[1] * v[1] + s[2] * v[2]) / vl;
                moving++;
            }
        }
    }
    row->texels = count;
    row->mean_disp = count ? sum / count : 0.0;
    row->max_disp = mx;
    row->mean_along_travel = moving ? along / moving : 0.0;
    row->energy = count ? energy / count : 0.0;
    return 0;
}
