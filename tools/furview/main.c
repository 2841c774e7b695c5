#define _POSIX_C_SOURCE 200809L
/* main.c — furview: look at a .fur asset in a window, or render it headless to PNG. */
#include "view.h"

#include "outputs.h"

#include <errno.h>
#include <float.h>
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
    "camera:   --yaw DEG  --pitch DEG  --distance D  --fov DEG (35); without --distance the\n"
    "          camera frames the drawn object (its hair, its whole clip, its turn) so that\n"
    "          it fills 0.9 of the frame, centred\n"
    "          --spin DEG  object turn per frame about +Y (default 0; 360/frames with\n"
    "          --out-dir and --no-motion)\n"
    "          --scale S  the object's size: asset units to metres, for the motion's SI\n"
    "          defaults (1e-6..1e6, e.g. 0.01 for a model in centimetres; default 1)\n"
    "clips:    a skinned asset plays a clip, looping: --clip NAME|INDEX (default the first)\n"
    "          --clip-time SECONDS (into the clip at frame 0; then --dt per frame)\n"
    "shells:   --shells N (1..256, default 32)  --length SCALE  --no-shells  --no-base\n"
    "          --lod [FULL_PX]  fewer shells when the object is small on screen\n"
    "fins:     --no-fins  --fin-fade S (3)  --fin-band RADII (4.5)\n"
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
    "          --motion-res N (256)  --settle S (seconds at rest before frame 0, 0..30; default 2)\n"
    "script:   --turn DEG_PER_S (about world +Y; > 0: its front moves right)\n"
    "          --turn-accel DEG_PER_S2\n"
    "          --stop-at SECONDS (brake to rest)  --dt SECONDS (per frame, (0, 1], default 1/60)\n"
    "          --trace FILE.csv (per frame: time, angle, angular velocity, mean and max tip\n"
    "          displacement per hair length, mean displacement along the travel, energy)\n"
    "work:     bounded (headless, with motion; more is refused with status 2): a motion step costs\n"
    "          res^2 x (64 + its sub-steps: dt x 240, dt counted at most 1 s), res = --motion-res;\n"
    "          the settle's ceil(settle / dt) steps at most 1.07e9 (twice the default's), the run's\n"
    "          settle and --frames steps together at most 1.72e10 (3735 frames of the defaults)\n"
    "\n"
    "window keys: drag = orbit, wheel = zoom, space = spin, up/down = shells x2 / /2,\n"
    "             F fins, S shells, B base mesh, R reset, Esc quit;\n"
    "             T turn (accelerate / brake), G gravity, W wind, M motion;\n"
    "             C / shift+C next / previous clip, P pause the clip\n"
    "outputs (--out, each --out-dir frame, --trace) are written whole or not at all, and\n"
    "must not be the asset (also through a link), each other, or a FIFO or device: such\n"
    "outputs are refused before any work\n"
    "exit status: 0 success, 1 failure, 2 usage error (outputs refused), 3 the asset cannot\n"
    "             be loaded or an output cannot be written\n";

/* The outputs never destroy the asset, each other or what is not a regular file (a
 * FIFO would block the write): --out, --trace, and each frame --out-dir will write,
 * checked before any work by the rule furbake's outputs follow (tools/common). */
static int check_outputs(const view_options *o)
{
    const char *const ins[] = {o->asset};
    tool_output outs[2] = {{"--trace", o->motion.trace, 0}, {"--out", o->out, 0}};
    int rc = tool_check_outputs("furview", outs, 2, ins, NULL, 1);
    if (rc || !o->out_dir)
        return rc;
    size_t n = strlen(o->out_dir) + 32;
    char *frame = malloc(n);
    if (!frame)
        return TOOL_EXIT_IO;
    /* one frame at a time against the trace and the asset (frame names differ by construction) */
    for (int f = 0; f < o->frames && !rc; f++) {
        snprintf(frame, n, "%s/frame_%04d.png", o->out_dir, f);
        outs[1] = (tool_output){"--out-dir", frame, 0};
        rc = tool_check_outputs("furview", outs, 2, ins, NULL, 1);
    }
    free(frame);
    return rc;
}

/* A finite number within float range. A value too small for a float (1e-45, 1e-50) is not
 * an error here: it is that value rounded (a denormal, or 0), which the option's range
 * check then takes or refuses by name. */
static int parse_float(const char *s, float *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end); /* ERANGE with a tiny v is underflow: the rounding below */
    if (end == s || *end || !isfinite(v) || fabs(v) > FLT_MAX)
        return -1;
    *out = (float)v;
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
#define BAD_NUMBER()                                                            \
    do {                                                                        \
        fprintf(stderr, "furview: bad value '%s' for %s: not a finite number of at most "\
                        "3.4e38 in size\n", v, a);                              \
        return EXIT_USAGE;                                                      \
    } while (0)
#define RANGE(ok, range)                                                        \
    do {                                                                        \
        if (!(ok)) {                                                            \
            fprintf(stderr, "furview: %s %s is out of range: %s\n", a, v, range); \
            return EXIT_USAGE;                                                  \
        }                                                                       \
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
                BAD_NUMBER();
            if (!strcmp(a, "--yaw")) o.camera.yaw = f;
            else if (!strcmp(a, "--pitch")) o.camera.pitch = f;
            else if (!strcmp(a, "--distance")) { RANGE(f > 0, "D > 0"); o.camera.distance = f; }
            else if (!strcmp(a, "--fov")) { RANGE(f > 1 && f < 170, "DEG between 1 and 170"); o.camera.fov = f; }
            else if (!strcmp(a, "--spin")) o.spin = f;
            else if (!strcmp(a, "--length")) { RANGE(f > 0, "SCALE > 0"); o.draw.length_scale = f; }
            else if (!strcmp(a, "--fin-fade")) { RANGE(f > 0, "S > 0"); o.draw.fin_fade = f; }
            else if (!strcmp(a, "--fin-band")) { RANGE(f > 0, "RADII > 0"); o.draw.fin_band = f; }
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
                BAD_NUMBER();
            if (!strcmp(a, "--scale")) {
                RANGE(f >= 1e-6f && f <= 1e6f, "S in 1e-6..1e6");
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
                BAD_NUMBER();
            furrt_motion_params *mp = &o.motion.params;
            if (!strcmp(a, "--turn")) o.motion.turn = f;
            else if (!strcmp(a, "--turn-accel")) { RANGE(f >= 0, "DEG_PER_S2 >= 0"); o.motion.turn_accel = f; }
            else if (!strcmp(a, "--stop-at")) { RANGE(f >= 0, "SECONDS >= 0"); o.motion.stop_at = f; }
            else if (!strcmp(a, "--dt")) { RANGE(f > 0 && f <= 1, "SECONDS in (0, 1]"); o.motion.dt = f; }
            else if (!strcmp(a, "--settle")) { RANGE(f >= 0 && f <= VIEW_MAX_SETTLE, "SECONDS in 0..30"); o.motion.settle = f; }
            else if (!strcmp(a, "--stiffness")) { RANGE(f > 0, "K > 0"); mp->stiffness = f; }
            else if (!strcmp(a, "--damping")) { RANGE(f > 0, "Z > 0"); mp->damping = f; }
            else if (!strcmp(a, "--gust")) { RANGE(f >= 0 && f <= 1, "F in 0..1"); mp->wind_gust = f; }
            else if (!strcmp(a, "--drag")) {
                RANGE(f >= 0, "D >= 0");
                mp->drag = f;
                mp->no_drag = f == 0.0f;
            }
            else if (!strcmp(a, "--bend-limit")) {
                RANGE(f > 0 && f <= 85, "DEG in (0, 85]");
                mp->bend_limit = f * 3.14159265f / 180.0f;
            }
            else { RANGE(f >= 1 && f <= 4, "K in 1..4"); mp->curvature = f; }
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
#undef BAD_NUMBER
#undef RANGE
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
    if (view_motion_check(&o))
        return EXIT_USAGE;
    if (o.headless) {
        if (!o.out == !o.out_dir) {
            fprintf(stderr, "furview: --headless needs --out FRAME.png or --out-dir DIR\n");
            return EXIT_USAGE;
        }
        int bad = check_outputs(&o);
        if (bad)
            return bad;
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
