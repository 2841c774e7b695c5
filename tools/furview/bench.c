#define _POSIX_C_SOURCE 200809L
/* bench.c — furview ASSET --headless --bench: what a shell and the fins cost, against one
 * base-mesh draw, at 512x512 (or --size), on an asset furbake baked (./dev bench bakes
 * builtin:sphere:316, 100k triangles).
 *
 * Each frame is bracketed by glFinish, so a measured time is the whole frame's GPU (on
 * llvmpipe: CPU) work. base = t(base only) - t(clear only); a shell = (t(N shells) -
 * t(base only)) / N; fins = t(N shells + fins) - t(N shells). Targets: a shell at most
 * 1.1 base draws, all fins at most two shells. Motion: one furrt_motion_step at 256^2 (the
 * position pass, dilation, the update with the sub-steps of a 1/60 s frame) against one
 * 32-shell frame with fins, target under 10%; and the same frame drawn with the motion state
 * (back-traced shells, bent fin strips) against it without. The figures are rows of
 * ./dev bench's table on stdout (tools/bench/bench_util.h); the rest goes to stderr.
 *
 * A skinned asset (./dev bench bakes the shared Fox) measures skinning instead: a 32-shell
 * frame with fins at the rest pose, against the same frame with the clip sampled, the skin
 * updated (furrt_skin_update) and drawn on the skin; target: skinning adds under 20%. And the
 * same pair with a motion step each frame (the position pass then reads the skin too). */
#include "offscreen.h"
#include "view.h"

#include "bench_util.h" /* tools/bench: the row format of ./dev bench's table */

#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { WARMUP = 3, MAX_RUNS = 201 };
static int RUNS = 21; /* --frames N overrides */

static double now_ms(void) { return 1e3 * bench_now(); }

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* One frame, bracketed by glFinish; draw NULL: clear only. Returns ms. */
static double frame_ms(furrt *rt, furrt_asset *asset, const furrt_draw_desc *draw, int *failed)
{
    glFinish();
    double t0 = now_ms();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (draw && furrt_draw(rt, asset, draw, NULL))
        *failed = 1;
    glFinish();
    return now_ms() - t0;
}

/* The skinning rows (a skinned asset): see the header. */
static int bench_skin(furrt *rt, furrt_asset *asset, view_player *pl, const furrt_draw_desc *base,
                      const view_options *opt)
{
    int failed = 0;
    furrt_draw_desc plain = *base, skinned = *base;
    plain.shell_count = skinned.shell_count = 32;
    skinned.skin = pl->skin;
    furrt_motion *motion = NULL;
    furrt_error err;
    if (furrt_motion_create(rt, asset, NULL, &motion, &err))
        return -1;
    furrt_motion_step_desc msd = {.dt = 1.0f / 60.0f};
    view_model_matrix(opt, 0.0f, msd.model);
    static double s[4][MAX_RUNS];
    for (int r = 0; r < WARMUP + RUNS; r++) {
        double t[4];
        /* a: the frame unskinned; b: clip + skin + the frame on the skin */
        t[0] = frame_ms(rt, asset, &plain, &failed);
        glFinish();
        double t0 = now_ms();
        if (view_player_pose(pl, 1.0 / 60.0))
            failed = 1;
        double ms = frame_ms(rt, asset, &skinned, &failed);
        (void)ms;
        t[1] = now_ms() - t0; /* the pose (clip and skin) and the frame */
        /* c, d: the same with a motion step each */
        furrt_draw_desc pm = plain, sm = skinned;
        pm.motion = sm.motion = motion;
        msd.skin = NULL;
        glFinish();
        t0 = now_ms();
        if (furrt_motion_step(rt, motion, &msd, &err))
            failed = 1;
        frame_ms(rt, asset, &pm, &failed);
        t[2] = now_ms() - t0;
        t0 = now_ms();
        if (view_player_pose(pl, 1.0 / 60.0))
            failed = 1;
        msd.skin = pl->skin;
        if (furrt_motion_step(rt, motion, &msd, &err))
            failed = 1;
        frame_ms(rt, asset, &sm, &failed);
        t[3] = now_ms() - t0;
        if (r >= WARMUP)
            for (int c = 0; c < 4; c++)
                s[c][r - WARMUP] = t[c];
    }
    furrt_motion_destroy(rt, motion);
    char fig[160];
    snprintf(fig, sizeof fig, "furview: skinned 32-shell frame (%u joints, clip, skin, draw)",
             pl->view->joint_count);
    bench_row_runs(fig, s[1], RUNS, 1, "ms", "the frame unskinned", s[0], RUNS, BENCH_RATIO_AT_MOST, 1.2);
    bench_row_runs("furview: the same with a motion step (position pass on the skin)", s[3], RUNS, 1, "ms",
                   "unskinned with motion", s[2], RUNS, BENCH_RATIO_AT_MOST, 1.2);
    return failed ? -1 : 0;
}

/* The strands' cost against the 32-shell frame with fins, and with --groomed G.fur (the same
 * mesh groomed: clumped, curled), G's frame and motion step against the asset's. The frames
 * take turns round by round like the other configurations, then the two steps. */
static int bench_groom(furrt *rt, furrt_asset *asset, const furrt_draw_desc *full,
                       const view_options *opt)
{
    furrt_asset *groomed = NULL;
    furrt_error err;
    if (opt->bench_groomed &&
        furrt_asset_load(rt, &(furrt_asset_desc){.path = opt->bench_groomed}, &groomed, &err)) {
        fprintf(stderr, "furview bench: %s\n", err.message);
        return -1;
    }
    furrt_motion *m[2] = {NULL, NULL};
    int failed = 0;
    if (furrt_motion_create(rt, asset, NULL, &m[0], &err) ||
        (groomed && furrt_motion_create(rt, groomed, NULL, &m[1], &err)))
        failed = 1;
    furrt_draw_desc strands = *full;
    strands.strands = true;
    static double t[5][MAX_RUNS];
    furrt_motion_step_desc msd = {.dt = 1.0f / 60.0f};
    for (int r = 0; !failed && r < WARMUP + RUNS; r++) {
        double v[5] = {0, 0, 0, 0, 0};
        v[0] = frame_ms(rt, asset, full, &failed);
        v[1] = frame_ms(rt, asset, &strands, &failed);
        if (groomed)
            v[2] = frame_ms(rt, groomed, full, &failed);
        /* The two steps back to back after the frames, taking turns at going first: a step
         * right after a frame pays for part of that frame's memory traffic, and the groomed
         * frame costs more than the others. */
        view_spin_matrix(2.0f * (float)r, msd.model);
        for (int i = 0; i < (groomed ? 2 : 1); i++) {
            int g = groomed ? (i + r) % 2 : 0;
            glFinish();
            double t0 = now_ms();
            if (furrt_motion_step(rt, m[g], &msd, &err))
                failed = 1;
            glFinish();
            v[3 + g] = now_ms() - t0;
        }
        if (r >= WARMUP)
            for (int c = 0; c < 5; c++)
                t[c][r - WARMUP] = v[c];
    }
    if (!failed) {
        bench_row_runs("furview: --strands frame (8 segments per hair)", t[1], RUNS, 1, "ms",
                       "32 shells+fins frame", t[0], RUNS, BENCH_INFO, 0);
        if (groomed) {
            bench_row_runs("furview: groomed 32 shells+fins frame (--groomed)", t[2], RUNS, 1, "ms",
                           "the plain frame", t[0], RUNS, BENCH_RATIO_AT_MOST, 1.15);
            bench_row_runs("furview: a motion step with the groom (256^2)", t[4], RUNS, 1, "ms", "without",
                           t[3], RUNS, BENCH_RATIO_AT_MOST, 1.05);
        }
    }
    furrt_motion_destroy(rt, m[0]);
    furrt_motion_destroy(rt, m[1]);
    furrt_asset_destroy(rt, groomed);
    return failed ? -1 : 0;
}

int view_bench(const view_options *opt)
{
    char msg[256];
    if (opt->frames > 1)
        RUNS = opt->frames < MAX_RUNS ? opt->frames : MAX_RUNS;
    offscreen os;
    offscreen_desc od = {.width = opt->width, .height = opt->height, .samples = opt->samples};
    if (offscreen_create(&os, &od, msg, sizeof msg)) {
        fprintf(stderr, "furview: %s\n", msg);
        return EXIT_FAIL;
    }
    int rc = EXIT_FAIL, failed = 0;
    furrt *rt = NULL;
    furrt_asset *asset = NULL;
    furrt_error err;
    view_scene sc;
    int sr = view_scene_open(&sc, opt, 1, &err);
    rt = sc.rt;
    asset = sc.asset;
    if (sr) {
        rc = sr;
        goto done;
    }
    const furrt_asset_info info = sc.info;
    view_camera cam = sc.cam;
    furrt_draw_desc base = opt->draw;
    view_camera_matrices(&cam, (float)opt->width / (float)opt->height, base.view, base.proj);
    glClearColor(0.03f, 0.03f, 0.03f, 1.0f);

    fprintf(stderr, "furview bench: %s, %u triangles, %u fins x %u segments, %dx%d%s, %s\n", opt->asset,
            info.triangle_count, info.fin_count, info.fin_segments, opt->width, opt->height,
            opt->samples ? " MSAA" : "", (const char *)glGetString(GL_RENDERER));
    fprintf(stderr, "median of %d frames per configuration, each bracketed by glFinish\n", RUNS);
    if (sc.player.skin) {
        rc = bench_skin(rt, asset, &sc.player, &base, opt) ? EXIT_FAIL : EXIT_OK;
        goto done;
    }
    /* The configurations take turns frame by frame, so that load from other processes on
     * the machine falls on all of them alike; each one's median is taken afterwards. */
    enum { CONFIGS = 9 };
    static const uint32_t counts[] = {0, 16, 32, 64};
    furrt_draw_desc cfg[CONFIGS - 1];
    for (int i = 0; i < 4; i++)
        for (int fins = 0; fins < 2; fins++) {
            furrt_draw_desc *d = &cfg[2 * i + fins];
            *d = base;
            d->shell_count = counts[i] ? counts[i] : 1;
            d->disable_shells = counts[i] == 0;
            d->disable_fins = !fins;
        }
    static double samples[CONFIGS][MAX_RUNS];
    for (int r = 0; r < WARMUP + RUNS; r++)
        for (int c = 0; c < CONFIGS; c++) {
            double ms = frame_ms(rt, asset, c == 0 ? NULL : &cfg[c - 1], &failed);
            if (r >= WARMUP)
                samples[c][r - WARMUP] = ms;
        }
    /* The derived figures from paired differences, round by round (before the sort). */
    static double d_base[MAX_RUNS], d_shell[4][MAX_RUNS], d_fins[4][MAX_RUNS];
    for (int r = 0; r < RUNS; r++) {
        d_base[r] = samples[1][r] - samples[0][r];
        for (int i = 1; i < 4; i++) {
            d_shell[i][r] = (samples[1 + 2 * i][r] - samples[1][r]) / counts[i];
            d_fins[i][r] = samples[2 + 2 * i][r] - samples[1 + 2 * i][r];
        }
    }
    bench_stat clear = bench_stats(samples[0], RUNS, 1);
    double med[CONFIGS], lo[CONFIGS];
    for (int c = 0; c < CONFIGS; c++) {
        qsort(samples[c], (size_t)RUNS, sizeof(double), cmp_double);
        med[c] = samples[c][RUNS / 2];
        lo[c] = samples[c][0];
    }
    furrt_draw_stats st = {0};
    furrt_draw(rt, asset, &cfg[1], &st);
    double t[4][2];
    fprintf(stderr, "%8s %22s %22s\n", "shells", "no fins: median (min)", "fins: median (min)");
    for (int i = 0; i < 4; i++) {
        t[i][0] = med[1 + 2 * i];
        t[i][1] = med[2 + 2 * i];
        fprintf(stderr, "%8u %13.3f (%6.3f) %13.3f (%6.3f) ms\n", counts[i], t[i][0], lo[1 + 2 * i], t[i][1],
                lo[2 + 2 * i]);
    }
    double base_ms = bench_median(d_base, RUNS);
    char fig[128];
    bench_row_stat("furview: clear only", clear, "ms", NULL, bench_exact(NAN), BENCH_INFO, 0);
    bench_row_diff("furview: one base-mesh draw", d_base, RUNS, "ms", NULL, NAN, BENCH_INFO, 0);
    /* judged at 64 shells, where the per-shell figure is least noisy */
    for (int i = 1; i < 4; i++) {
        double shell = bench_median(d_shell[i], RUNS);
        bench_target kind = counts[i] == 64 ? BENCH_RATIO_AT_MOST : BENCH_INFO;
        snprintf(fig, sizeof fig, "furview: a shell (of %u)", counts[i]);
        bench_row_diff(fig, d_shell[i], RUNS, "ms", "base draw", base_ms, kind, 1.1);
        snprintf(fig, sizeof fig, "furview: all fins (with %u shells)", counts[i]);
        bench_row_diff(fig, d_fins[i], RUNS, "ms", "a shell", shell, kind, 2.0);
    }
    snprintf(fig, sizeof fig, "furview: fins submitted after the cluster test (of %u)", info.fin_count);
    bench_row(fig, st.fins, "fins", "all", info.fin_count, BENCH_INFO, 0);

    /* --- motion --- */
    furrt_motion *motion = NULL;
    if (furrt_motion_create(rt, asset, NULL, &motion, &err))
        goto done;
    furrt_draw_desc full = cfg[2 * 2 + 1], moving = full; /* 32 shells + fins */
    moving.motion = motion;
    furrt_motion_step_desc msd = {.dt = 1.0f / 60.0f};
    static double msamples[3][MAX_RUNS];
    for (int r = 0; r < WARMUP + RUNS; r++) {
        view_spin_matrix(2.0f * (float)r, msd.model); /* turning: every pass has work */
        glFinish();
        double t0 = now_ms();
        if (furrt_motion_step(rt, motion, &msd, &err))
            failed = 1;
        glFinish();
        double t1 = now_ms();
        double tf = frame_ms(rt, asset, &full, &failed);
        double tm = frame_ms(rt, asset, &moving, &failed);
        if (r >= WARMUP) {
            msamples[0][r - WARMUP] = t1 - t0;
            msamples[1][r - WARMUP] = tf;
            msamples[2][r - WARMUP] = tm;
        }
    }
    furrt_motion_info mi;
    furrt_motion_get_info(motion, &mi);
    fprintf(stderr, "motion %ux%u, %u sub-steps per 1/60 s frame\n", mi.resolution, mi.resolution,
            mi.last_substeps);
    bench_row_runs("furview: a motion step (256^2)", msamples[0], RUNS, 1, "ms", "32 shells+fins frame",
                   msamples[1], RUNS, BENCH_RATIO_AT_MOST, 0.10);
    bench_row_runs("furview: that frame drawn with the motion state", msamples[2], RUNS, 1, "ms", "without",
                   msamples[1], RUNS, BENCH_INFO, 0);
    furrt_motion_destroy(rt, motion);
    if (bench_groom(rt, asset, &full, opt))
        failed = 1;
    rc = failed ? EXIT_FAIL : EXIT_OK;
done:
    view_scene_close(&sc);
    offscreen_destroy(&os);
    return rc;
}
