/* test_skin.c — GPU linear blend skinning (furrt.h "skinning") on the shared Fox (24 joints,
 * clips Survey, Walk, Run), baked by furbake:
 *   - the skinned vertices read back against a plain CPU skinning of the baked data with the
 *     same matrices (positions p' = sum w M p; normals through the inverse transpose, computed
 *     here with cglm's inverse, not the shader's cofactors), at the rest pose and at clip times;
 *   - the UV-space position pass of a motion state stepped with the skin against the CPU
 *     skinned triangles, interpolated at each texel's centre;
 *   - base, shells and fins drawn on a skin that moves every joint rigidly equal the asset
 *     drawn unskinned under the same rigid model matrix (so every draw reads the skin);
 *   - hair reacts to the clip: mean displacement during Run well above Survey's, settling
 *     once the clip is paused;
 *   - the skin and clips a loaded asset keeps (furrt_asset_skeleton): the same skinning
 *     matrices, bit for bit, as the formats reader's view of the file at every clip's times,
 *     also once the bytes it was loaded from are overwritten; none for an unskinned asset;
 *   - arguments: unskinned assets, joint counts, non-finite matrices, foreign skins.
 * Skips (77) when ../shared/data is missing. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"
#include "furrt/clip.h"

#include <cglm/cglm.h>

#define SIZE 128

static furrt *rt;
static furrt_asset *fox, *sphere;
static fur_asset *fox_file;
static const fur_view *fv;
static char fox_path[1024], sphere_path[1024];
static const char *data_dir;
static float diag;

/* --- helpers ------------------------------------------------------------ */

/* The clip's skinning matrices at time t (clip < 0: the rest pose), 16 * joint_count floats. */
static float *clip_matrices(int clip, float t)
{
    uint32_t n = fv->joint_count;
    furrt_trs *local = malloc(sizeof *local * n);
    float *world = malloc(sizeof(float) * 16 * n), *skin = malloc(sizeof(float) * 16 * n);
    assert_non_null(local);
    assert_non_null(world);
    assert_non_null(skin);
    assert_int_equal(furrt_clip_skinning(fv, clip, t, FURRT_CLIP_LOOP, local, world, skin),
                     FURRT_CLIP_OK);
    free(local);
    free(world);
    return skin;
}

/* CPU linear blend skinning of the baked rest pose: positions (3 per vertex) and normals. */
static void cpu_skin(const float *mats, float *pos, float *nrm)
{
    for (uint32_t v = 0; v < fv->params->vertex_count; v++) {
        mat4 m = GLM_MAT4_ZERO_INIT;
        for (int k = 0; k < 4; k++) {
            float w = fv->vertex_weights[4 * v + k];
            const float *j = mats + 16 * fv->vertex_joints[4 * v + k];
            for (int e = 0; e < 16; e++)
                m[e / 4][e % 4] += w * j[e];
        }
        vec4 p = {fv->positions[3 * v], fv->positions[3 * v + 1], fv->positions[3 * v + 2], 1};
        vec4 q;
        glm_mat4_mulv(m, p, q);
        memcpy(pos + 3 * v, q, 12);
        mat3 m3, it;
        glm_mat4_pick3(m, m3);
        glm_mat3_inv(m3, it);
        glm_mat3_transpose(it);
        vec3 n = {fv->normals[3 * v], fv->normals[3 * v + 1], fv->normals[3 * v + 2]}, o;
        glm_mat3_mulv(it, n, o);
        glm_vec3_normalize(o);
        memcpy(nrm + 3 * v, o, 12);
    }
}

static furrt_skin *make_skin(void)
{
    furrt_skin *s = NULL;
    furrt_error err;
    assert_int_equal(furrt_skin_create(rt, fox, &s, &err), FURRT_OK);
    return s;
}

static void pose(furrt_skin *s, int clip, float t)
{
    float *m = clip_matrices(clip, t);
    furrt_error err;
    assert_int_equal(furrt_skin_update(rt, s, m, fv->joint_count, &err), FURRT_OK);
    free(m);
}

/* Largest distance between GPU and CPU skinned positions and angle (deg) between normals. */
static void compare_skin(furrt_skin *s, int clip, float t, double *max_pos, double *max_deg)
{
    uint32_t n = fv->params->vertex_count;
    float *gp = malloc(12 * (size_t)n), *gn = malloc(12 * (size_t)n);
    float *cp = malloc(12 * (size_t)n), *cn = malloc(12 * (size_t)n);
    assert_true(gp && gn && cp && cn);
    float *m = clip_matrices(clip, t);
    furrt_error err;
    assert_int_equal(furrt_skin_update(rt, s, m, fv->joint_count, &err), FURRT_OK);
    assert_int_equal(furrt_skin_read(rt, s, gp, gn, NULL, &err), FURRT_OK);
    cpu_skin(m, cp, cn);
    *max_pos = *max_deg = 0;
    for (uint32_t v = 0; v < n; v++) {
        double d2 = 0, dot = 0;
        for (int k = 0; k < 3; k++) {
            d2 += (gp[3 * v + k] - cp[3 * v + k]) * (double)(gp[3 * v + k] - cp[3 * v + k]);
            dot += gn[3 * v + k] * (double)cn[3 * v + k];
        }
        double deg = acos(dot > 1 ? 1 : dot < -1 ? -1 : dot) * 180.0 / H_PI;
        *max_pos = sqrt(d2) > *max_pos ? sqrt(d2) : *max_pos;
        *max_deg = deg > *max_deg ? deg : *max_deg;
    }
    free(m);
    free(gp);
    free(gn);
    free(cp);
    free(cn);
}

/* The bounding-box diagonal of the rest pose. */
static float rest_diag(void)
{
    const float *lo = fv->params->bounds_min, *hi = fv->params->bounds_max;
    return sqrtf((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                 (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* --- tests -------------------------------------------------------------- */

/* At the rest pose every skinning matrix is world * inverse(world) = I: the skin gives the
 * baked vertices back. Then three times of Run and of Survey against the CPU. */
static void test_skin_matches_cpu(void **state)
{
    (void)state;
    furrt_skin *s = make_skin();
    double dp, dn;
    compare_skin(s, -1, 0.0f, &dp, &dn);
    uint32_t n = fv->params->vertex_count;
    float *gp = malloc(12 * (size_t)n);
    assert_non_null(gp);
    assert_int_equal(furrt_skin_read(rt, s, gp, NULL, NULL, NULL), FURRT_OK);
    double rest = 0;
    for (uint32_t i = 0; i < 3 * n; i++)
        rest = fmax(rest, fabs(gp[i] - fv->positions[i]));
    free(gp);
    print_message("rest pose: GPU against the baked vertices %.3g (diagonal %.1f)\n", rest,
                  (double)diag);
    /* float matrices that are I up to rounding of the inverse: a few ulp of the extent */
    assert_true(rest < 1e-5 * diag);
    int run = furrt_clip_find(fv, "Run"), survey = furrt_clip_find(fv, "Survey");
    assert_true(run >= 0 && survey >= 0);
    const float times[] = {0.1f, 0.45f, 0.9f};
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < 3; i++) {
            int clip = c ? survey : run;
            compare_skin(s, clip, times[i] * (c ? 3.0f : 1.0f), &dp, &dn);
            print_message("%s at %.2f s: positions within %.3g, normals within %.3g deg\n",
                          c ? "Survey" : "Run", (double)(times[i] * (c ? 3.0f : 1.0f)), dp, dn);
            /* float products of 4 weighted matrices: relative error ~1e-6 of the extent */
            assert_true(dp < 2e-5 * diag);
            assert_true(dn < 0.05);
        }
    furrt_skin_destroy(rt, s);
}

/* The position pass of a motion state stepped with the skin: each texel whose centre lies
 * inside exactly one fur-UV triangle (not near its edges) holds that triangle's CPU-skinned
 * corners interpolated at the centre. */
static void test_position_pass_skinned(void **state)
{
    (void)state;
    const uint32_t R = 256;
    furrt_skin *s = make_skin();
    furrt_motion *m = NULL;
    furrt_error err;
    assert_int_equal(furrt_motion_create(rt, fox, &(furrt_motion_desc){.resolution = R}, &m, &err),
                     FURRT_OK);
    uint32_t nv = fv->params->vertex_count, nt = fv->params->triangle_count;
    float *cp = malloc(12 * (size_t)nv), *cn = malloc(12 * (size_t)nv);
    float *tex = malloc(sizeof(float) * 4 * R * R);
    uint8_t *hits = calloc((size_t)R * R, 1);
    float *expect = calloc((size_t)R * R * 3, sizeof(float));
    assert_true(cp && cn && tex && hits && expect);
    int run = furrt_clip_find(fv, "Run");
    const float times[] = {0.2f, 0.7f};
    for (int ti = 0; ti < 2; ti++) {
        float *mats = clip_matrices(run, times[ti]);
        assert_int_equal(furrt_skin_update(rt, s, mats, fv->joint_count, &err), FURRT_OK);
        furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .skin = s};
        assert_int_equal(furrt_motion_step(rt, m, &sd, &err), FURRT_OK);
        cpu_skin(mats, cp, cn);
        free(mats);
        assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_POSITION, tex, 4 * R * R, &err),
                         FURRT_OK);
        memset(hits, 0, (size_t)R * R);
        /* Rasterise the fur UVs on the CPU: texel (x, y) has its centre at ((x+.5)/R, (y+.5)/R),
         * row 0 at v = 0, as the pass's gl_Position = uv * 2 - 1 puts it. */
        for (uint32_t t = 0; t < nt; t++) {
            const uint32_t *tri = fv->triangles + 3 * t;
            double u[3], v[3];
            for (int k = 0; k < 3; k++) {
                u[k] = fv->fur_uv[2 * tri[k]] * R;
                v[k] = fv->fur_uv[2 * tri[k] + 1] * R;
            }
            double area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
            if (fabs(area) < 1e-9)
                continue;
            int x0 = (int)floor(fmin(u[0], fmin(u[1], u[2]))), x1 = (int)ceil(fmax(u[0], fmax(u[1], u[2])));
            int y0 = (int)floor(fmin(v[0], fmin(v[1], v[2]))), y1 = (int)ceil(fmax(v[0], fmax(v[1], v[2])));
            for (int y = y0 < 0 ? 0 : y0; y <= y1 && y < (int)R; y++)
                for (int x = x0 < 0 ? 0 : x0; x <= x1 && x < (int)R; x++) {
                    double px = x + 0.5, py = y + 0.5, b[3];
                    b[0] = ((u[1] - px) * (v[2] - py) - (u[2] - px) * (v[1] - py)) / area;
                    b[1] = ((u[2] - px) * (v[0] - py) - (u[0] - px) * (v[2] - py)) / area;
                    b[2] = 1 - b[0] - b[1];
                    if (b[0] < -0.02 || b[1] < -0.02 || b[2] < -0.02)
                        continue; /* outside, or too near to tell which triangle covers it */
                    size_t i = (size_t)y * R + (size_t)x;
                    int inner = b[0] > 0.02 && b[1] > 0.02 && b[2] > 0.02;
                    hits[i] = hits[i] ? 255 : inner ? 1 : 255;
                    for (int c = 0; c < 3; c++)
                        expect[3 * i + c] = (float)(b[0] * cp[3 * tri[0] + c] +
                                                    b[1] * cp[3 * tri[1] + c] +
                                                    b[2] * cp[3 * tri[2] + c]);
                }
        }
        double worst = 0;
        uint32_t checked = 0;
        for (size_t i = 0; i < (size_t)R * R; i++) {
            if (hits[i] != 1)
                continue;
            assert_true(tex[4 * i + 3] == 1.0f); /* a covered texel */
            double d2 = 0;
            for (int c = 0; c < 3; c++)
                d2 += (tex[4 * i + c] - expect[3 * i + c]) * (double)(tex[4 * i + c] - expect[3 * i + c]);
            worst = fmax(worst, sqrt(d2));
            checked++;
        }
        print_message("Run at %.1f s: %u texels, position pass within %.3g of the CPU skinning "
                      "(diagonal %.1f)\n", (double)times[ti], checked, worst, (double)diag);
        assert_true(checked > 2000);
        assert_true(worst < 1e-4 * diag);
    }
    furrt_motion_info mi;
    furrt_motion_get_info(m, &mi);
    assert_true(mi.deformed);
    free(cp);
    free(cn);
    free(tex);
    free(hits);
    free(expect);
    furrt_motion_destroy(rt, m);
    furrt_skin_destroy(rt, s);
}

/* A side view of the fox (camera on +x, looking down -x), orthographic. */
static void side_view(furrt_draw_desc *d)
{
    const float *lo = fv->params->bounds_min, *hi = fv->params->bounds_max;
    float cy = 0.5f * (lo[1] + hi[1]), cz = 0.5f * (lo[2] + hi[2]), half = 0.6f * diag;
    float view[16] = {0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, cz, -cy, -400, 1};
    float n = 1.0f, f = 800.0f;
    float proj[16] = {1 / half, 0, 0, 0, 0, 1 / half, 0, 0, 0, 0, -2 / (f - n), 0,
                      0, 0, -(f + n) / (f - n), 1};
    memcpy(d->view, view, sizeof view);
    memcpy(d->proj, proj, sizeof proj);
}

/* One rigid matrix on every joint moves the whole mesh rigidly: drawn through the skin with
 * an identity model, base, shells and fins must give the image the unskinned asset gives
 * under that matrix as its model (lighting included: world normals agree). Each part alone,
 * so that a draw still reading the rest pose shows. */
static void test_rigid_skin_equals_model(void **state)
{
    (void)state;
    furrt_skin *s = make_skin();
    mat4 rigid;
    glm_mat4_identity(rigid);
    glm_translate(rigid, (vec3){0.0f, 6.0f, -9.0f});
    glm_rotate(rigid, 0.5f, (vec3){0.3f, 1.0f, 0.2f});
    uint32_t nj = fv->joint_count;
    float *mats = malloc(sizeof(float) * 16 * nj);
    assert_non_null(mats);
    for (uint32_t j = 0; j < nj; j++)
        memcpy(mats + 16 * j, rigid, 64);
    furrt_error err;
    assert_int_equal(furrt_skin_update(rt, s, mats, nj, &err), FURRT_OK);
    free(mats);
    static const char *const part[3] = {"base", "shells", "fins"};
    for (int p = 0; p < 3; p++) {
        furrt_draw_desc d = {.shell_count = 16, .length_scale = 2.0f};
        side_view(&d);
        d.disable_base = p != 0;
        d.disable_shells = p != 1;
        d.disable_fins = p != 2;
        memcpy(d.model, rigid, 64);
        assert_int_equal(harness_render(rt, fox, &d, NULL), FURRT_OK);
        float *ref = harness_copy();
        assert_non_null(ref);
        memset(d.model, 0, sizeof d.model);
        d.skin = s;
        assert_int_equal(harness_render(rt, fox, &d, NULL), FURRT_OK);
        size_t covered = 0, differ = 0;
        double sum = 0;
        for (size_t i = 0; i < (size_t)H.w * H.h; i++) {
            double a = ref[4 * i + 3], b = H.img[4 * i + 3], dmax = 0;
            covered += a > 0.01 || b > 0.01;
            for (int c = 0; c < 4; c++)
                dmax = fmax(dmax, fabs(ref[4 * i + c] - H.img[4 * i + c]));
            sum += dmax;
            differ += dmax > 0.05;
        }
        free(ref);
        print_message("%s: %zu pixels covered, %zu differ by more than 0.05, mean difference "
                      "%.2g\n", part[p], covered, differ, sum / ((double)H.w * H.h));
        assert_true(covered > 200);
        /* rounding of the two matrix paths moves a few edge pixels, no more */
        assert_true(differ <= covered / 50 + 3);
    }
    furrt_skin_destroy(rt, s);
}

/* Mean |s| (tip displacement per hair length) over covered texels. */
static double mean_displacement(furrt_motion *m, uint32_t R, float *buf)
{
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_DISPLACEMENT, buf, 4 * R * R, NULL),
                     FURRT_OK);
    float *pos = buf + 4 * R * R;
    assert_int_equal(furrt_motion_read(rt, m, FURRT_MOTION_POSITION, pos, 4 * R * R, NULL),
                     FURRT_OK);
    double sum = 0;
    uint32_t n = 0;
    for (size_t i = 0; i < (size_t)R * R; i++) {
        if (pos[4 * i + 3] != 1.0f)
            continue;
        sum += sqrt(buf[4 * i] * buf[4 * i] + buf[4 * i + 1] * buf[4 * i + 1] +
                    buf[4 * i + 2] * buf[4 * i + 2]);
        n++;
    }
    return n ? sum / n : 0;
}

/* Plays a clip from its start for `seconds` at 60 steps/s, no gravity (so every displacement
 * is the clip's doing), and returns the mean displacement over the second half; then holds
 * the last pose for `hold` seconds and returns the displacement at the end in *held. The fox
 * is modelled in centimetres (79 units tall): the model matrix scales it to metres, so that
 * the motion's defaults (SI units: a spring that standard gravity bends by 35%) apply. */
#define FOX_SCALE 0.01f
static double play(int clip, float seconds, float hold, double *held)
{
    const uint32_t R = 128;
    furrt_skin *s = make_skin();
    furrt_motion *m = NULL;
    furrt_error err;
    assert_int_equal(furrt_motion_create(rt, fox, &(furrt_motion_desc){.resolution = R}, &m, &err),
                     FURRT_OK);
    float *buf = malloc(sizeof(float) * 8 * R * R);
    assert_non_null(buf);
    furrt_motion_step_desc sd = {.dt = 1.0f / 60.0f, .skin = s};
    sd.params.no_gravity = true;
    sd.model[0] = sd.model[5] = sd.model[10] = FOX_SCALE;
    sd.model[15] = 1.0f;
    int frames = (int)(seconds * 60.0f), samples = 0;
    double sum = 0;
    float t = 0;
    for (int f = 0; f <= frames; f++) {
        t = (float)f / 60.0f;
        pose(s, clip, t);
        assert_int_equal(furrt_motion_step(rt, m, &sd, &err), FURRT_OK);
        if (f > frames / 2 && f % 6 == 0) {
            sum += mean_displacement(m, R, buf);
            samples++;
        }
    }
    for (int f = 0; f < (int)(hold * 60.0f); f++) {
        assert_int_equal(furrt_motion_step(rt, m, &sd, &err), FURRT_OK); /* the pose stays */
        if (getenv("SKIN_TRACE") && f % 6 == 0)
            printf("hold %.2f s: %.4f\n", f / 60.0, mean_displacement(m, R, buf));
    }
    *held = mean_displacement(m, R, buf);
    free(buf);
    furrt_motion_destroy(rt, m);
    furrt_skin_destroy(rt, s);
    return sum / samples;
}

static void test_run_moves_hair_more_than_survey(void **state)
{
    (void)state;
    double run_held, survey_held;
    const float hold = 1.5f;
    double run = play(furrt_clip_find(fv, "Run"), 2.0f, hold, &run_held);
    double survey = play(furrt_clip_find(fv, "Survey"), 2.0f, hold, &survey_held);
    print_message("mean tip displacement per hair length: Run %.4f, Survey %.4f (ratio %.2f); "
                  "after %.1f s paused: Run %.2g, Survey %.2g\n",
                  run, survey, run / survey, (double)hold, run_held, survey_held);
    assert_true(run > 0.05);         /* the fur visibly reacts to a run */
    assert_true(run > 3.0 * survey); /* a run shakes it clearly more than looking around */
    /* Paused, the spring (the defaults: damping ratio z = 0.25, stiffness k = 9.81 / (0.35 L))
     * rings down: the amplitude from any start (at most sin(bend limit) = sin 60 deg) falls
     * within the envelope sin60 exp(-z sqrt(k) t) / sqrt(1 - z^2); drag only adds damping. */
    furrt_asset_info ai;
    furrt_asset_get_info(fox, &ai);
    double k = 9.81 / (0.35 * ai.hair_length * FOX_SCALE), z = 0.25;
    double bound = sin(H_PI / 3) * exp(-z * sqrt(k) * hold) / sqrt(1 - z * z);
    print_message("ring-down bound after %.1f s: %.3g\n", (double)hold, bound);
    assert_true(run_held < bound);
    assert_true(survey_held < bound);
}

/* Every clip (and the rest pose) sampled at n times from view into out: 16 * joints floats
 * per sample. */
static void sample_all(const fur_view *view, float *out, int n)
{
    uint32_t nj = view->joint_count;
    furrt_trs *local = malloc(sizeof *local * nj);
    float *world = malloc(sizeof(float) * 16 * nj);
    assert_non_null(local);
    assert_non_null(world);
    for (int c = -1; c < (int)view->clip_count; c++)
        for (int i = 0; i < n; i++, out += 16 * nj)
            assert_int_equal(furrt_clip_skinning(view, c, 0.173f * (float)i, FURRT_CLIP_LOOP, local, world, out),
                             FURRT_CLIP_OK);
    free(local);
    free(world);
}

static void test_skeleton_kept_by_the_asset(void **state)
{
    (void)state;
    const int n = 23;
    const size_t floats = (size_t)16 * fv->joint_count * n * (fv->clip_count + 1);
    float *want = malloc(floats * sizeof *want), *got = malloc(floats * sizeof *got);
    assert_non_null(want);
    assert_non_null(got);
    sample_all(fv, want, n);
    const fur_view *sk = furrt_asset_skeleton(fox);
    assert_non_null(sk);
    assert_int_equal(sk->joint_count, fv->joint_count);
    assert_int_equal(sk->clip_count, fv->clip_count);
    for (uint32_t c = 0; c < fv->clip_count; c++) {
        assert_int_equal(sk->clips[c].name_size, fv->clips[c].name_size);
        assert_memory_equal(sk->clips[c].name, fv->clips[c].name, fv->clips[c].name_size);
    }
    assert_int_equal(furrt_clip_find(sk, "Run"), furrt_clip_find(fv, "Run"));
    sample_all(sk, got, n);
    assert_memory_equal(got, want, floats * sizeof *got);
    /* loaded from memory that is then overwritten: the asset's copy is its own */
    uint64_t size = 0;
    const uint8_t *bytes = fur_asset_bytes(fox_file, &size);
    uint8_t *copy = malloc((size_t)size);
    assert_non_null(copy);
    memcpy(copy, bytes, (size_t)size);
    furrt_asset *again = NULL;
    furrt_error err;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.data = copy, .size = (size_t)size}, &again, &err),
                     FURRT_OK);
    memset(copy, 0x55, (size_t)size);
    free(copy);
    memset(got, 0, floats * sizeof *got);
    sample_all(furrt_asset_skeleton(again), got, n);
    assert_memory_equal(got, want, floats * sizeof *got);
    furrt_asset_destroy(rt, again);
    assert_null(furrt_asset_skeleton(sphere));
    assert_null(furrt_asset_skeleton(NULL));
    free(want);
    free(got);
}

static void test_arguments(void **state)
{
    (void)state;
    furrt_skin *s = NULL;
    furrt_error err;
    assert_int_equal(furrt_skin_create(rt, sphere, &s, &err), FURRT_ERR_ARGUMENT);
    assert_null(s);
    assert_non_null(strstr(err.message, "no skin"));
    s = make_skin();
    uint32_t nj = fv->joint_count;
    float *mats = clip_matrices(-1, 0);
    assert_int_equal(furrt_skin_update(rt, s, mats, nj - 1, &err), FURRT_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "joints"));
    mats[16 * 3 + 5] = NAN;
    assert_int_equal(furrt_skin_update(rt, s, mats, nj, &err), FURRT_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "joint 3"));
    free(mats);
    furrt_draw_desc d = {.skin = s};
    side_view(&d);
    assert_int_equal(furrt_draw(rt, sphere, &d, NULL), FURRT_ERR_ARGUMENT);
    furrt_motion *m = NULL;
    assert_int_equal(furrt_motion_create(rt, sphere, NULL, &m, &err), FURRT_OK);
    furrt_motion_step_desc sd = {.dt = 0.01f, .skin = s};
    assert_int_equal(furrt_motion_step(rt, m, &sd, &err), FURRT_ERR_ARGUMENT);
    furrt_motion_destroy(rt, m);
    furrt_asset_info ai;
    furrt_asset_get_info(fox, &ai);
    assert_int_equal(ai.joint_count, 24);
    furrt_asset_get_info(sphere, &ai);
    assert_int_equal(ai.joint_count, 0);
    furrt_skin_destroy(rt, s);
    assert_int_equal(glGetError(), GL_NO_ERROR);
}

/* --- setup -------------------------------------------------------------- */

static int setup(void **state)
{
    (void)state;
    if (harness_init(H.work, SIZE))
        return -1;
    char cmd[4096];
    snprintf(fox_path, sizeof fox_path, "%s/fox.fur", H.work);
    snprintf(cmd, sizeof cmd, "'%s' bake '%s/gltf/Fox/Fox.gltf' -o '%s' --hair-size 512 "
             "--base-size 256 -q", harness_furbake, data_dir, fox_path);
    int st = system(cmd);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "test_skin: %s failed\n", cmd);
        return -1;
    }
    if (!harness_bake("sphere.fur", NULL, sphere_path, sizeof sphere_path))
        return -1;
    furrt_error err;
    if (furrt_create(NULL, &rt, &err) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = fox_path}, &fox, &err) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &sphere, &err)) {
        fprintf(stderr, "test_skin: %s\n", err.message);
        return -1;
    }
    fur_error fe;
    if (fur_open_file(fox_path, &fox_file, &fe) != FUR_OK) {
        fprintf(stderr, "test_skin: %s\n", fe.message);
        return -1;
    }
    fv = fur_asset_view(fox_file);
    if (!fv->joint_count) {
        fprintf(stderr, "test_skin: the baked Fox has no skin\n");
        return -1;
    }
    diag = rest_diag();
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    fur_close(fox_file);
    furrt_destroy(rt);
    harness_free();
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_skin FURBAKE WORKDIR DATADIR\n");
        return 1;
    }
    harness_furbake = argv[1];
    H.work = argv[2];
    data_dir = argv[3];
    char probe[1200];
    snprintf(probe, sizeof probe, "%s/gltf/Fox/Fox.gltf", data_dir);
    struct stat st;
    if (stat(probe, &st) != 0) {
        printf("test_skin: skipped: %s is missing (the shared test data)\n", probe);
        return 77;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_skin_matches_cpu),
        cmocka_unit_test(test_position_pass_skinned),
        cmocka_unit_test(test_rigid_skin_equals_model),
        cmocka_unit_test(test_run_moves_hair_more_than_survey),
        cmocka_unit_test(test_skeleton_kept_by_the_asset),
        cmocka_unit_test(test_arguments),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
