#define _POSIX_C_SOURCE 200809L
/* headless.c — furview --headless: render frames offscreen (EGL surfaceless) to PNG. */
#include "offscreen.h"
#include "view.h"

#include "fur/fur.h"

#include <stb_image_write.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct png_bytes {
    uint8_t *data;
    size_t size, cap;
    int failed;
} png_bytes;

static void png_append(void *user, void *data, int size)
{
    png_bytes *b = user;
    if (b->failed || size <= 0)
        return;
    if (b->size + (size_t)size > b->cap) {
        size_t cap = b->cap ? b->cap : 65536;
        while (cap < b->size + (size_t)size)
            cap *= 2;
        uint8_t *d = realloc(b->data, cap);
        if (!d) {
            b->failed = 1;
            return;
        }
        b->data = d;
        b->cap = cap;
    }
    memcpy(b->data + b->size, data, (size_t)size);
    b->size += (size_t)size;
}

/* Encoded in memory, then written whole through the one atomic output file of the
 * tools (fur/fur.h, "Output files"): all of a PNG under path or none, every write
 * checked. 0, or -1 after saying why (naming path). */
static int write_png(const char *path, const uint8_t *rgba, int w, int h)
{
    uint8_t *rgb = malloc((size_t)w * (size_t)h * 3);
    png_bytes b = {0};
    int ok = rgb != NULL;
    if (ok) {
        for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
            memcpy(rgb + 3 * i, rgba + 4 * i, 3);
        ok = stbi_write_png_to_func(png_append, &b, w, h, 3, rgb, w * 3) && !b.failed;
    }
    free(rgb);
    fur_error err = {0};
    if (!ok)
        fprintf(stderr, "furview: %s: cannot encode the PNG: out of memory\n", path);
    else if (fur_outfile_write_all(path, b.data, b.size, &err) != FUR_OK) {
        fprintf(stderr, "furview: %s\n", err.message);
        ok = 0;
    }
    free(b.data);
    return ok ? 0 : -1;
}

int view_headless(const view_options *opt)
{
    char msg[256];
    offscreen os;
    offscreen_desc od = {.width = opt->width, .height = opt->height, .samples = opt->samples};
    if (offscreen_create(&os, &od, msg, sizeof msg)) {
        fprintf(stderr, "furview: %s\n", msg);
        return EXIT_FAIL;
    }
    int rc = EXIT_FAIL;
    furrt *rt = NULL;
    furrt_asset *asset = NULL;
    furrt_error err;
    uint8_t *pixels = NULL;
    float *scratch = NULL;
    furrt_motion *motion = NULL;
    FILE *trace = NULL;
    fur_outfile *trace_file = NULL;
    const view_motion *vm = &opt->motion;
    view_scene sc;
    int sr = view_scene_open(&sc, opt, opt->quiet, &err);
    rt = sc.rt;
    asset = sc.asset;
    if (sr) {
        rc = sr;
        goto done;
    }
    if (opt->out_dir && mkdir(opt->out_dir, 0777) != 0) {
        struct stat st;
        if (stat(opt->out_dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
            fprintf(stderr, "furview: cannot create directory %s\n", opt->out_dir);
            goto done;
        }
    }
    view_camera cam = sc.cam;
    furrt_draw_desc d = opt->draw;
    view_camera_matrices(&cam, (float)opt->width / (float)opt->height, d.view, d.proj);
    pixels = malloc((size_t)opt->width * (size_t)opt->height * 4);
    if (!pixels)
        goto done;
    furrt_motion_step_desc step = {.dt = vm->dt, .params = vm->params, .skin = sc.player.skin};
    /* Frame 0 shows the clip at --clip-time; the hair settles in that pose. */
    if (view_player_pose(&sc.player, 0.0))
        goto done;
    if (vm->enabled) {
        if (furrt_motion_create(rt, asset, &(furrt_motion_desc){.resolution = vm->resolution},
                                &motion, &err))
            goto done;
        /* The hair settles under gravity (and wind) before the script starts. */
        view_model_matrix(opt, 0.0f, step.model);
        for (double t = 0.0; t < vm->settle - 1e-9; t += vm->dt)
            if (furrt_motion_step(rt, motion, &step, &err))
                goto done;
        furrt_motion_info mi;
        furrt_motion_get_info(motion, &mi);
        scratch = malloc(sizeof(float) * 12 * mi.resolution * mi.resolution);
        if (!scratch)
            goto done;
        if (vm->trace) {
            fur_error ferr = {0};
            if (fur_outfile_open(vm->trace, &trace_file, &ferr) != FUR_OK ||
                !(trace = fur_outfile_stream(trace_file))) {
                fprintf(stderr, "furview: %s\n", ferr.message[0] ? ferr.message : "out of memory");
                rc = EXIT_IO;
                goto done;
            }
            fprintf(trace, "time,angle_deg,angular_velocity_deg_s,mean_disp,max_disp,"
                           "mean_along_travel,energy\n");
        }
    }
    d.motion = motion;
    d.skin = sc.player.skin;
    double angle = 0.0;
    for (int f = 0; f < opt->frames; f++) {
        double t = f * (double)vm->dt;
        if (f > 0) {
            angle += view_turn_angle(vm, t - vm->dt, t);
            if (view_player_pose(&sc.player, vm->dt))
                goto done;
        }
        view_model_matrix(opt, (float)angle + opt->spin * (float)f, d.model);
        if (motion) {
            memcpy(step.model, d.model, sizeof step.model);
            if (furrt_motion_step(rt, motion, &step, &err))
                goto done;
            if (trace) {
                view_trace_row row;
                if (view_trace_measure(rt, motion, scratch, &row))
                    goto done;
                fprintf(trace, "%.6f,%.4f,%.4f,%.6f,%.6f,%.6f,%.8g\n", t, angle,
                        (double)view_turn_rate(vm, t), row.mean_disp, row.max_disp,
                        row.mean_along_travel, row.energy);
            }
        }
        offscreen_begin(&os);
        glClearColor(opt->background[0], opt->background[1], opt->background[2], 1.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        furrt_draw_stats stats;
        if (furrt_draw(rt, asset, &d, &stats))
            goto done;
        if (opt->out_dir || f == opt->frames - 1) {
            char path[4096];
            if (opt->out_dir)
                snprintf(path, sizeof path, "%s/frame_%04d.png", opt->out_dir, f);
            else
                snprintf(path, sizeof path, "%s", opt->out);
            offscreen_read_rgba8(&os, pixels);
            if (write_png(path, pixels, opt->width, opt->height)) {
                rc = EXIT_IO;
                goto done;
            }
            if (!opt->quiet)
                fprintf(stderr, "furview: %s (%u shells, %u fins)\n", path, stats.shells,
                        stats.fins);
        }
    }
    rc = EXIT_OK;
done:
    /* The trace is renamed into place only when the whole run succeeded. */
    if (trace_file && rc == EXIT_OK) {
        fur_error ferr = {0};
        if (fur_outfile_commit(trace_file, &ferr) != FUR_OK) {
            fprintf(stderr, "furview: %s\n", ferr.message);
            rc = EXIT_IO;
        }
    } else {
        fur_outfile_abort(trace_file);
    }
    free(scratch);
    free(pixels);
    furrt_motion_destroy(rt, motion);
    view_scene_close(&sc);
    offscreen_destroy(&os);
    return rc;
}
