/* view.h — furview's shared pieces: options, the orbit camera, the modes. */
#ifndef FURVIEW_VIEW_H
#define FURVIEW_VIEW_H

#include "furrt/clip.h"
#include "furrt/furrt.h"

#include <stdio.h>

/* 3: the asset cannot be read, or an output cannot be written (the furbake tools' rule). */
enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_ASSET = 3, EXIT_IO = 3 };

typedef struct view_camera {
    float yaw, pitch;  /* degrees: orbit around the target */
    float distance;    /* 0: fit the object */
    float fov;         /* vertical, degrees */
    float target[3];
} view_camera;

/* The scripted motion of furview: the object turns about world +Y (ramping up at turn_accel
 * to turn, braking from stop_at), the motion state steps once per frame of dt. */
typedef struct view_motion {
    int enabled;           /* 1 unless --no-motion */
    furrt_motion_params params;
    uint32_t resolution;   /* motion texture side (0 = the runtime's default) */
    float turn;            /* deg/s */
    float turn_accel;      /* deg/s^2; 0 = at full rate at once (and stops at once) */
    float stop_at;         /* seconds; < 0: never */
    float dt;              /* seconds per frame */
    float settle;          /* seconds simulated at rest before the first frame */
    const char *trace;     /* CSV, a row per frame */
} view_motion;

/* The motion's work in a headless run, bounded before any is done (motion_script.c). Each
 * furrt_motion_step() call runs the motion's passes once over motion-res^2 texels, about the
 * cost of VIEW_STEP_WEIGHT sub-steps (measured on llvmpipe), plus whole sub-steps of
 * VIEW_MOTION_SUBSTEP (furrt's default, which furview keeps) for the time it covers (at most
 * 1 s, furrt's max_frame_time). The settle takes ceil(settle / dt) calls before frame 0, each
 * frame one more. Work = motion-res^2 x (VIEW_STEP_WEIGHT x calls + sub-steps):
 *   before frame 0 at most VIEW_MAX_SETTLE_WORK, twice the default settle's (2 s at 1/60 s
 *   per step on 256^2 texels: 120 calls, 480 sub-steps);
 *   over the whole run at most VIEW_MAX_RUN_WORK (256^2 x 2^18: the default settle and 3735 frames). */
#define VIEW_MOTION_SUBSTEP (1.0 / 240.0)
#define VIEW_STEP_WEIGHT 64.0
#define VIEW_MAX_SETTLE 30
#define VIEW_MAX_SETTLE_WORK (2.0 * 65536.0 * (VIEW_STEP_WEIGHT * 120.0 + 480.0))
#define VIEW_MAX_RUN_WORK (65536.0 * 262144.0)

/* Angular velocity of the script at time t (deg/s), and the angle turned from t0 to t1. */
float view_turn_rate(const view_motion *vm, double t);
double view_turn_angle(const view_motion *vm, double t0, double t1);

/* One trace row, measured from the motion state read back (covered texels only). */
typedef struct view_trace_row {
    double mean_disp, max_disp; /* |s|: tip displacement per hair length */
    double mean_along_travel;   /* mean s . (direction of the texel's travel), moving texels */
    double energy;              /* mean energy per unit mass (furrt.h DISPLACEMENT w) */
    uint32_t texels;
} view_trace_row;
/* scratch: 12 * resolution^2 floats. Returns 0 or -1. */
int view_trace_measure(furrt *rt, const furrt_motion *m, float *scratch, view_trace_row *row);

typedef struct view_options {
    const char *asset;
    int headless, bench;
    const char *bench_groomed; /* --bench --groomed G.fur: the same mesh groomed, measured
                                  against the asset */
    int width, height;
    int frames;          /* headless: frames rendered (the last is written with --out) */
    const char *out, *out_dir;
    int samples;         /* MSAA samples (0: none) */
    float spin;          /* degrees the object turns per frame; NaN: 360 / frames with --out-dir */
    float background[3]; /* linear */
    view_camera camera;
    furrt_draw_desc draw;
    view_motion motion;
    float scale;         /* the model's scale: asset units to metres, for the motion's SI
                            defaults (gravity, stiffness); 0 = 1 */
    const char *clip;    /* skinned assets: the clip to play, by name or index (NULL: the first) */
    float clip_time;     /* seconds into the clip at frame 0 */
    int quiet;
} view_options;

/* The loaded asset and, when it is skinned, its clip playback (player.c). */
typedef struct view_player {
    furrt *rt;
    const fur_view *view; /* a skinned asset's skin and clips (furrt_asset_skeleton) */
    furrt_skin *skin;    /* NULL: not skinned */
    int clip;            /* -1: none (the rest pose) */
    int paused;
    double time;         /* seconds into the clip (wrapped when sampled) */
    furrt_trs *local;
    float *world, *matrices;
    float *frame_points; /* what the camera fits (framing.c): frame_count points, x y z */
    size_t frame_count;
} view_player;

/* Loads opt->asset (read and checked once, by the runtime), uploads it (*asset) and, for a skinned asset, makes the skin and
 * picks opt->clip. Returns 0, -1 (err says why when err->code is set), or -2 for a --clip the
 * asset cannot play (message printed). */
int view_player_open(view_player *p, furrt *rt, const view_options *opt, furrt_asset **asset,
                     furrt_error *err);
/* Advances the clip by dt (unless paused) and skins the asset at the new time; a no-op for
 * an unskinned asset. Returns 0 or -1. */
int view_player_pose(view_player *p, double dt);
/* Steps to the next (step 1) or previous (-1) clip, from its start. */
void view_player_next(view_player *p, int step);
/* The current clip's name (not NUL-terminated: *length bytes). */
const char *view_player_clip_name(const view_player *p, int *length);
void view_player_close(view_player *p);

/* The model matrix of a frame: the turn about +Y times the uniform scale opt->scale. */
void view_model_matrix(const view_options *opt, float degrees, float model[16]);
/* The asset's info with its bounds scaled by opt->scale (for fitting the camera). */
void view_scaled_info(const view_options *opt, const furrt_asset *asset, furrt_asset_info *info);
/* 0 when --scale keeps the asset's hair length and extent within float range (a normal,
 * positive hair length), else -1 with a message naming --scale (a usage error). */
int view_scale_check(const view_options *opt, const furrt_asset_info *info);

/* Fits the camera to the asset when its distance is 0: framed on the player's points at this
 * aspect (width / height), or, without them, the bounding sphere. A given distance keeps the
 * camera there, aimed at the bounds' centre. */
void view_camera_fit(view_camera *cam, const furrt_asset_info *info, const view_player *p, float aspect);
/* framing.c: the points the drawn object reaches (vertices and hair tips, over the clip and
 * the turn; view_player_open calls it), and the nearest camera along cam's direction that
 * frames them (0, or -1 leaving cam alone when its distance is set or there are none). */
int view_frame_collect(view_player *p, const fur_view *v, const view_options *opt, float hair_length);
int view_camera_frame(view_camera *cam, const float *pts, size_t n, float aspect);
/* Fills view and proj for an aspect ratio (width / height). */
void view_camera_matrices(const view_camera *cam, float aspect, float view[16], float proj[16]);
/* A rotation of the object about the world y axis by degrees, as a column-major matrix. */
void view_spin_matrix(float degrees, float model[16]);

/* scene.c: what every front end sets up on the current GL context, in this order: the
 * runtime (logging through view_log unless quiet), the asset and its player
 * (view_player_open), the asset's scaled info and opt->camera fitted to it at the output's
 * aspect. quiet lives here because the logger points at it: keep s in place while open. */
typedef struct view_scene {
    int quiet;
    furrt *rt;
    furrt_asset *asset;
    view_player player;
    furrt_asset_info info;
    view_camera cam;
} view_scene;
/* 0, or the exit code: EXIT_USAGE (a --clip the asset cannot play), EXIT_ASSET (err: the file
 * at fault), EXIT_FAIL. Call view_scene_close either way. */
int view_scene_open(view_scene *s, const view_options *opt, int quiet, furrt_error *err);
/* Closes the player, destroys the asset and the runtime; zeroed s: a no-op. */
void view_scene_close(view_scene *s);

/* A logger that prints warnings and errors to stderr with their message ids. */
void view_log(void *user, furrt_log_level level, furrt_log_id id, const char *message);

/* 0 when the motion's work is within the bounds above, else -1 with a message (exit 2). */
int view_motion_check(const view_options *opt);
int view_headless(const view_options *opt);
int view_window(const view_options *opt);
int view_bench(const view_options *opt);

#endif
