/* view.h — furview's shared pieces: options, the orbit camera, the modes. */
#ifndef FURVIEW_VIEW_H
#define FURVIEW_VIEW_H

#include "furrt/furrt.h"

#include <stdio.h>

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_ASSET = 3 };

typedef struct view_camera {
    float yaw, pitch;  /* degrees: orbit around the target */
    float distance;    /* 0: fit the object */
    float fov;         /* vertical, degrees */
    float target[3];
} view_camera;

typedef struct view_options {
    const char *asset;
    int headless, bench;
    int width, height;
    int frames;          /* headless: frames rendered (the last is written with --out) */
    const char *out, *out_dir;
    int samples;         /* MSAA samples (0: none) */
    float spin;          /* degrees the object turns per frame; NaN: 360 / frames with --out-dir */
    float background[3]; /* linear */
    view_camera camera;
    furrt_draw_desc draw;
    int quiet;
} view_options;

/* Fits the camera's distance to the asset when it is 0, targets its centre. */
void view_camera_fit(view_camera *cam, const furrt_asset_info *info);
/* Fills view and proj for an aspect ratio (width / height). */
void view_camera_matrices(const view_camera *cam, float aspect, float view[16], float proj[16]);
/* A rotation of the object about the world y axis by degrees, as a column-major matrix. */
void view_spin_matrix(float degrees, float model[16]);

/* A logger that prints warnings and errors to stderr with their message ids. */
void view_log(void *user, furrt_log_level level, furrt_log_id id, const char *message);

int view_headless(const view_options *opt);
int view_window(const view_options *opt);
int view_bench(const view_options *opt);

#endif
