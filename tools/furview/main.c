#define _POSIX_C_SOURCE 200809L
/* main.c — furview: look at a .fur asset in a window, or render it headless to PNG. */
#include "view.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char usage[] =
    "usage: furview ASSET.fur [options]                      a window (GLFW)\n"
    "       furview ASSET.fur --headless [--size 512x512] [--frames N]\n"
    "                         (--out FRAME.png | --out-dir DIR) [options]\n"
    "       furview ASSET.fur --headless --bench [--size 512x512] [--frames N]\n"
    "                         shell, fin and motion costs against a base-mesh draw\n"
    "                         (./dev bench bakes its asset: builtin:sphere:316, 100k triangles)\n"
    "                         [--groomed G.fur]: the same mesh groomed, its frame and motion\n"
    "                         step against the asset's\n"
    "\n"
    "camera:   --yaw DEG  --pitch DEG  --distance D (default: fit)  --fov DEG (35)\n"
    "          --spin DEG  object turn per frame about +Y (default 0; 360/frames with\n"
    "          --out-dir and --no-motion)\n"
    "          --scale S  the object's size: asset units to metres, for the motion's SI\n"
    "          defaults (e.g. 0.01 for a model in centimetres; default 1)\n"
    "clips:    a skinned asset plays a clip, looping: --clip NAME|INDEX (default the first)\n"
    "          --clip-time SECONDS (into the clip at frame 0; then --dt per frame)\n"
    "shells:   --shells N (1..256, default 32)  --length SCALE  --no-shells  --no-base\n"
    "          --lod [FULL_PX]  fewer shells when the object is small on screen\n"
    "fins:     --no-fins  --fin-fade S (3)  --fin-band RADII (3)\n"
    "strands:  --strands  every hair as an explicit tapered strand instead of shells and\n"
    "          fins (the reference they approximate)  --strand-segments N (1..64, 8)\n"
    "light:    --light X,Y,Z  --light-color R,G,B  --ambient A  --specular S\n"
    "          --spec-exp P  --spec-shift S  --tint R,G,B  --root-shade F\n"
    "output:   --msaa N  --a2c (alpha-to-coverage; needs --msaa)  --background R,G,B\n"
    "          -q (quiet)\n"
    "motion:   on unless --no-motion (straight hair, as baked)\n"
    "          --gravity X,Y,Z (world units/s^2, default 0,-9.81,0; 0,0,0 = off)\n"
    "          --wind X,Y,Z (units/s^2)  --gust F (0..1)  --drag D (1/s, default 1)\n"
    "          --stiffness K (1/s^2; default: gravity bends the hair 35%)  --damping Z (ratio, 0.25)\n"
    "          --bend-limit DEG (60)  --curvature K (2)  --motion-model spring|report\n"
    "          --motion-res N (256)  --settle S (seconds at rest before frame 0; default 2)\n"
    "script:   --turn DEG_PER_S (about world +Y; > 0: its front moves right)\n"
    "          --turn-accel DEG_PER_S2\n"
    "          --stop-at SECONDS (brake to rest)  --dt SECONDS (per frame, default 1/60)\n"
    "          --trace FILE.csv (per frame: time, angle, angular velocity, mean and max tip\n"
    "          displacement per hair length, mean displacement along the travel, energy)\n"
    "\n"
    "window keys: drag = orbit, wheel = zoom, space = spin, up/down = shells x2 / /2,\n"
    "             F fins, S shells, B base mesh, R reset, Esc quit;\n"
    "             T turn (accelerate / brake), G gravity, W wind, M motion;\n"
    "             C / shift+C next / previous clip, P pause the clip\n"
    "exit status: 0 success, 1 failure, 2 usage error, 3 the asset cannot be loaded\n";

static int parse_float(const char *s, float *out)
{
    char *end;
    errno = 0;
    float v = strtof(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

static int parse_vec3(const char *s, float out[3])
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", s);
    char *save = NULL, *tok = strtok_r(buf, ",", &save);
    for (int i = 0; i < 3; i++) {
        if (!tok || parse_float(tok, &out[i]))
            return -1;
        tok = strtok_r(NULL, ",", &save);
    }
    return tok ? -1 : 0;
}

static int parse_size(const char *s, int *w, int *h)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s", s);
    char *x = strchr(buf, 'x');
    if (!x)
        return -1;
    *x = 0;
    return parse_int(buf, 1, 16384, w) || parse_int(x + 1, 1, 16384, h) ? -1 : 0;
}

int main(int argc, char **argv)
{
    view_options o;
    memset(&o, 0, sizeof o);
    o.width = o.height = 512;
    o.frames = 1;
    o.spin = NAN;
    o.background[0] = o.background[1] = o.background[2] = 0.03f;
    o.camera.pitch = 15.0f;
    o.camera.yaw = 30.0f;
    o.motion.enabled = 1;
    o.motion.dt = 1.0f / 60.0f;
    o.motion.stop_at = -1.0f;
    o.motion.settle = 2.0f;
    int n;
    float f;
#define NEED_ARG()                                                              \
    do {                                                                        \
        if (i + 1 >= argc) {                                                    \
            fprintf(stderr, "furview: %s needs a value\n\n%s", a, usage);       \
            return EXIT_USAGE;                                                  \
        }                                                                       \
        v = argv[++i];                                                          \
    } while (0)
#define BAD()                                                                   \
    do {                                                                        \
        fprintf(stderr, "furview: bad value '%s' for %s\n", v, a);              \
        return EXIT_USAGE;                                                      \
    } while (0)
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage, stdout);
            return EXIT_OK;
        } else if (!strcmp(a, "--headless")) {
            o.headless = 1;
        } else if (!strcmp(a, "--bench")) {
            o.bench = 1;
        } else if (!strcmp(a, "--groomed")) {
            NEED_ARG();
            o.bench_groomed = v;
        } else if (!strcmp(a, "-q")) {
            o.quiet = 1;
        } else if (!strcmp(a, "--size")) {
            NEED_ARG();
            if (parse_size(v, &o.width, &o.height))
                BAD();
        } else if (!strcmp(a, "--frames")) {
            NEED_ARG();
            if (parse_int(v, 1, 100000, &o.frames))
                BAD();
        } else if (!strcmp(a, "--out")) {
            NEED_ARG();
            o.out = v;
        } else if (!strcmp(a, "--out-dir")) {
            NEED_ARG();
            o.out_dir = v;
        } else if (!strcmp(a, "--msaa")) {
            NEED_ARG();
            if (parse_int(v, 0, 64, &o.samples))
                BAD();
        } else if (!strcmp(a, "--a2c")) {
            o.draw.alpha_to_coverage = true;
        } else if (!strcmp(a, "--yaw") || !strcmp(a, "--pitch") || !strcmp(a, "--distance") ||
                   !strcmp(a, "--fov") || !strcmp(a, "--spin") || !strcmp(a, "--length") ||
                   !strcmp(a, "--fin-fade") || !strcmp(a, "--fin-band") ||
                   !strcmp(a, "--ambient") || !strcmp(a, "--specular") ||
                   !strcmp(a, "--spec-exp") || !strcmp(a, "--spec-shift") ||
                   !strcmp(a, "--root-shade")) {
            NEED_ARG();
            if (parse_float(v, &f))
                BAD();
            if (!strcmp(a, "--yaw")) o.camera.yaw = f;
            else if (!strcmp(a, "--pitch")) o.camera.pitch = f;
            else if (!strcmp(a, "--distance")) { if (f <= 0) BAD(); o.camera.distance = f; }
            else if (!strcmp(a, "--fov")) { if (f <= 1 || f >= 170) BAD(); o.camera.fov = f; }
            else if (!strcmp(a, "--spin")) o.spin = f;
            else if (!strcmp(a, "--length")) { if (f <= 0) BAD(); o.draw.length_scale = f; }
            else if (!strcmp(a, "--fin-fade")) { if (f <= 0) BAD(); o.draw.fin_fade = f; }
            else if (!strcmp(a, "--fin-band")) { if (f <= 0) BAD(); o.draw.fin_band = f; }
            else if (!strcmp(a, "--ambient")) o.draw.ambient = f;
            else if (!strcmp(a, "--specular")) o.draw.specular = f;
            else if (!strcmp(a, "--spec-exp")) o.draw.specular_exponent = f;
            else if (!strcmp(a, "--spec-shift")) o.draw.specular_shift = f;
            else o.draw.root_shade = f;
        } else if (!strcmp(a, "--light") || !strcmp(a, "--light-color") || !strcmp(a, "--tint") ||
                   !strcmp(a, "--background")) {
            NEED_ARG();
            float *dst = !strcmp(a, "--light") ? o.draw.light_dir
                         : !strcmp(a, "--light-color") ? o.draw.light_color
                         : !strcmp(a, "--tint") ? o.draw.tint : o.background;
            if (parse_vec3(v, dst))
                BAD();
        } else if (!strcmp(a, "--clip")) {
            NEED_ARG();
            o.clip = v;
        } else if (!strcmp(a, "--clip-time") || !strcmp(a, "--scale")) {
            NEED_ARG();
            if (parse_float(v, &f))
                BAD();
            if (!strcmp(a, "--scale")) {
                if (!(f > 0 && f < 1e6f))
                    BAD();
                o.scale = f;
            } else {
                o.clip_time = f;
            }
        } else if (!strcmp(a, "--shells")) {
            NEED_ARG();
            if (parse_int(v, 1, (int)FURRT_MAX_SHELLS, &n))
                BAD();
            o.draw.shell_count = (uint32_t)n;
        } else if (!strcmp(a, "--lod")) {
            o.draw.lod.enabled = true;
            if (i + 1 < argc && argv[i + 1][0] != '-' && !parse_float(argv[i + 1], &f) && f > 0) {
                o.draw.lod.full_size_px = f;
                i++;
            }
        } else if (!strcmp(a, "--no-fins")) {
            o.draw.disable_fins = true;
        } else if (!strcmp(a, "--strands")) {
            o.draw.strands = true;
        } else if (!strcmp(a, "--strand-segments")) {
            NEED_ARG();
            int segs = 0;
            if (parse_int(v, 1, 64, &segs))
                BAD();
            o.draw.strand_segments = (uint32_t)segs;
        } else if (!strcmp(a, "--no-shells")) {
            o.draw.disable_shells = true;
        } else if (!strcmp(a, "--no-base")) {
            o.draw.disable_base = true;
        } else if (!strcmp(a, "--no-motion")) {
            o.motion.enabled = 0;
        } else if (!strcmp(a, "--gravity") || !strcmp(a, "--wind")) {
            NEED_ARG();
            float g[3];
            if (parse_vec3(v, g))
                BAD();
            furrt_motion_params *mp = &o.motion.params;
            if (!strcmp(a, "--wind")) {
                memcpy(mp->wind, g, sizeof g);
            } else {
                memcpy(mp->gravity, g, sizeof g);
                mp->no_gravity = g[0] == 0.0f && g[1] == 0.0f && g[2] == 0.0f;
            }
        } else if (!strcmp(a, "--motion-model")) {
            NEED_ARG();
            if (!strcmp(v, "spring"))
                o.motion.params.model = FURRT_MOTION_SPRING;
            else if (!strcmp(v, "report"))
                o.motion.params.model = FURRT_MOTION_REPORT;
            else
                BAD();
        } else if (!strcmp(a, "--motion-res")) {
            NEED_ARG();
            if (parse_int(v, 8, 4096, &n))
                BAD();
            o.motion.resolution = (uint32_t)n;
        } else if (!strcmp(a, "--trace")) {
            NEED_ARG();
            o.motion.trace = v;
        } else if (!strcmp(a, "--turn") || !strcmp(a, "--turn-accel") ||
                   !strcmp(a, "--stop-at") || !strcmp(a, "--dt") || !strcmp(a, "--settle") ||
                   !strcmp(a, "--stiffness") || !strcmp(a, "--damping") ||
                   !strcmp(a, "--gust") || !strcmp(a, "--drag") ||
                   !strcmp(a, "--bend-limit") || !strcmp(a, "--curvature")) {
            NEED_ARG();
            if (parse_float(v, &f))
                BAD();
            furrt_motion_params *mp = &o.motion.params;
            if (!strcmp(a, "--turn")) o.motion.turn = f;
            else if (!strcmp(a, "--turn-accel")) { if (f < 0) BAD(); o.motion.turn_accel = f; }
            else if (!strcmp(a, "--stop-at")) { if (f < 0) BAD(); o.motion.stop_at = f; }
            else if (!strcmp(a, "--dt")) { if (f <= 0 || f > 1) BAD(); o.motion.dt = f; }
            else if (!strcmp(a, "--settle")) { if (f < 0 || f > 600) BAD(); o.motion.settle = f; }
            else if (!strcmp(a, "--stiffness")) { if (f <= 0) BAD(); mp->stiffness = f; }
            else if (!strcmp(a, "--damping")) { if (f <= 0) BAD(); mp->damping = f; }
            else if (!strcmp(a, "--gust")) { if (f < 0 || f > 1) BAD(); mp->wind_gust = f; }
            else if (!strcmp(a, "--drag")) {
                if (f < 0) BAD();
                mp->drag = f;
                mp->no_drag = f == 0.0f;
            }
            else if (!strcmp(a, "--bend-limit")) {
                if (f <= 0 || f > 85) BAD();
                mp->bend_limit = f * 3.14159265f / 180.0f;
            }
            else { if (f < 1 || f > 4) BAD(); mp->curvature = f; }
        } else if (a[0] == '-') {
            fprintf(stderr, "furview: unknown option '%s'\n\n%s", a, usage);
            return EXIT_USAGE;
        } else if (!o.asset) {
            o.asset = a;
        } else {
            fprintf(stderr, "furview: one asset at a time ('%s' and '%s')\n", o.asset, a);
            return EXIT_USAGE;
        }
    }
#undef NEED_ARG
#undef BAD
    if (o.bench) {
        if (!o.headless || !o.asset) {
            fprintf(stderr, "furview: --bench runs headless on an asset: furview ASSET.fur "
                            "--headless --bench\n");
            return EXIT_USAGE;
        }
        return view_bench(&o);
    }
    if (!o.asset) {
        fputs(usage, stderr);
        return EXIT_USAGE;
    }
    if (o.draw.alpha_to_coverage && o.samples == 0 && o.headless) {
        fprintf(stderr, "furview: --a2c needs a multisampled target: add --msaa 4\n");
        return EXIT_USAGE;
    }
    if (o.motion.trace && !o.motion.enabled) {
        fprintf(stderr, "furview: --trace measures the motion: drop --no-motion\n");
        return EXIT_USAGE;
    }
    if (o.headless) {
        if (!o.out == !o.out_dir) {
            fprintf(stderr, "furview: --headless needs --out FRAME.png or --out-dir DIR\n");
            return EXIT_USAGE;
        }
        /* A turntable by default for a still sequence; with motion the script turns it. */
        if (isnan(o.spin))
            o.spin = o.out_dir && o.frames > 1 && !o.motion.enabled ? 360.0f / (float)o.frames
                                                                     : 0.0f;
        return view_headless(&o);
    }
    if (isnan(o.spin))
        o.spin = 0.0f;
    return view_window(&o);
}
