/* harness.h — what the runtime tests share: a headless GL context with a linear float
 * target (values measured, not looked at), baked assets, orthographic cameras, pixel
 * geometry. Assets are real bakes: `furbake bake builtin:sphere:48` (the path of furbake
 * is the test's first argument). */
#ifndef FURBAKE_TEST_RUNTIME_HARNESS_H
#define FURBAKE_TEST_RUNTIME_HARNESS_H

#include "furrt/furrt.h"
#include "offscreen.h"
#include "fur/fur.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#define H_PI 3.14159265358979

typedef struct harness {
    offscreen os;
    int w, h;
    const char *work;
    float *img; /* w * h * 4 floats, top row first */
} harness;

static harness H;

static inline int harness_init(const char *work, int size)
{
    char err[256];
    H.work = work;
    H.w = H.h = size;
    mkdir(work, 0777);
    offscreen_desc d = {.width = size, .height = size, .linear_float = 1};
    if (offscreen_create(&H.os, &d, err, sizeof err)) {
        fprintf(stderr, "harness: %s\n", err);
        return -1;
    }
    H.img = malloc(sizeof(float) * 4 * (size_t)size * (size_t)size);
    return H.img ? 0 : -1;
}

static inline void harness_free(void)
{
    free(H.img);
    offscreen_destroy(&H.os);
}

static const char *harness_furbake;

/* The test sphere: radius 1, 48 segments, hairs 0.15 long (0.7..1 of it), radius 0.02,
 * tapering to 40% (taper 0.6), on a 1024^2 hair map. */
#define HARNESS_BAKE_OPTIONS \
    "--length 0.15 --hair-radius 0.02 --length-variation 0.3 --taper 0.6 --seed 7 --base-size 256 -q"

/* Bakes builtin:sphere:48 into WORK/name with the options above plus extra (e.g.
 * "--color '#c8c8c8'"); returns path, or NULL when furbake fails. */
static inline const char *harness_bake(const char *name, const char *extra, char *path, size_t size)
{
    char cmd[4096];
    snprintf(path, size, "%s/%s", H.work, name);
    snprintf(cmd, sizeof cmd, "'%s' bake builtin:sphere:48 -o '%s' " HARNESS_BAKE_OPTIONS " %s",
             harness_furbake, path, extra ? extra : "");
    int st = system(cmd);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "harness: %s failed\n", cmd);
        return NULL;
    }
    return path;
}

/* Orthographic camera on +z looking down -z at (cx, cy); the square view spans
 * [cx - half, cx + half] x [cy - half, cy + half]. */
static float harness_cx, harness_cy;
static inline void harness_ortho_at(furrt_draw_desc *d, float cx, float cy, float half)
{
    harness_cx = cx;
    harness_cy = cy;
    float view[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -cx, -cy, -5, 1};
    float n = 0.1f, f = 10.0f;
    float proj[16] = {1 / half, 0, 0, 0, 0, 1 / half, 0, 0, 0, 0, -2 / (f - n), 0,
                      0, 0, -(f + n) / (f - n), 1};
    memcpy(d->view, view, sizeof view);
    memcpy(d->proj, proj, sizeof proj);
}

static inline void harness_ortho(furrt_draw_desc *d, float half) { harness_ortho_at(d, 0, 0, half); }

/* Clears to transparent black, draws, reads back into H.img. */
static inline furrt_result harness_render(furrt *rt, const furrt_asset *a,
                                          const furrt_draw_desc *d, furrt_draw_stats *stats)
{
    offscreen_begin(&H.os);
    glClearColor(0, 0, 0, 0);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    furrt_result r = furrt_draw(rt, a, d, stats);
    offscreen_read_float(&H.os, H.img);
    return r;
}

/* World x, y of pixel (i, j) (j = 0 at the top) under the last harness_ortho_at(.., half). */
static inline void harness_pixel_xy(int i, int j, float half, double *x, double *y)
{
    *x = harness_cx + ((i + 0.5) / H.w * 2.0 - 1.0) * half;
    *y = harness_cy + (1.0 - (j + 0.5) / H.h * 2.0) * half;
}

static inline float *harness_copy(void)
{
    size_t n = sizeof(float) * 4 * (size_t)H.w * (size_t)H.h;
    float *c = malloc(n);
    if (c)
        memcpy(c, H.img, n);
    return c;
}

static inline double srgb_to_linear(double c)
{
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

#endif
