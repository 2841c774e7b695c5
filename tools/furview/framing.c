/* framing.c — what the camera fits: the drawn object, not its bounding sphere.
 *
 * The points are every vertex and its hair tip (the vertex pushed out by the hair length
 * along its normal), scaled by --scale; for a skinned asset skinned on the CPU (linear
 * blend, as the runtime's shader) at VIEW_FRAME_CLIP_SAMPLES times evenly over its clip (not
 * where --clip-time starts it: every frame of a clip is framed alike), or in
 * the rest pose without one; when the object turns (--spin, --turn), also at
 * VIEW_FRAME_TURNS angles about +Y. The camera keeps its direction (yaw, pitch) and
 * field of view and takes the nearest distance and the target at which every point
 * projects inside VIEW_FRAME_FILL of the frame's half-width and half-height, centred:
 * the object's larger projected dimension fills that share of the frame, as a model
 * viewer frames what it shows. */
#include "view.h"

#include <cglm/cglm.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VIEW_FRAME_CLIP_SAMPLES 24
#define VIEW_FRAME_TURNS 16
#define VIEW_FRAME_FILL 0.9f
#define VIEW_FRAME_MAX_POINTS (1u << 21) /* beyond, every k-th vertex (24 MB at most) */

/* Appends p and p + len * n (n normalised) to out. */
static void push_pair(float *out, size_t *k, const float p[3], const float n[3], float len, float s)
{
    float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float f = l > 0.0f && isfinite(l) ? len / l : 0.0f;
    for (int i = 0; i < 3; i++) {
        out[*k + i] = s * p[i];
        out[*k + 3 + i] = s * (p[i] + f * n[i]);
    }
    *k += 6;
}

/* The vertices and tips of one pose: mats NULL for the unskinned positions. */
static void pose_points(const fur_view *v, const float *mats, float len, float s, uint32_t stride, float *out,
                        size_t *k)
{
    uint32_t nv = v->params->vertex_count;
    for (uint32_t i = 0; i < nv; i += stride) {
        const float *p = v->positions + 3 * (size_t)i, *n = v->normals + 3 * (size_t)i;
        if (!mats) {
            push_pair(out, k, p, n, len, s);
            continue;
        }
        float sp[3] = {0, 0, 0}, sn[3] = {0, 0, 0};
        for (int j = 0; j < 4; j++) {
            float w = v->vertex_weights[4 * (size_t)i + j];
            if (w == 0.0f)
                continue;
            const float *m = mats + 16 * (size_t)v->vertex_joints[4 * (size_t)i + j];
            for (int r = 0; r < 3; r++) {
                sp[r] += w * (m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
                sn[r] += w * (m[r] * n[0] + m[4 + r] * n[1] + m[8 + r] * n[2]);
            }
        }
        push_pair(out, k, sp, sn, len, s);
    }
}

int view_frame_collect(view_player *p, const fur_view *v, const view_options *opt, float hair_length)
{
    free(p->frame_points);
    p->frame_points = NULL;
    p->frame_count = 0;
    uint32_t nv = v->params->vertex_count;
    if (nv == 0)
        return 0;
    int skinned = p->skin != NULL && v->joint_count > 0;
    int poses = skinned && p->clip >= 0 ? VIEW_FRAME_CLIP_SAMPLES : 1;
    int turns = opt->spin != 0.0f || opt->motion.turn != 0.0f ? VIEW_FRAME_TURNS : 1;
    uint64_t want = 2ull * nv * (uint64_t)poses * (uint64_t)turns;
    uint32_t stride = want > VIEW_FRAME_MAX_POINTS ? (uint32_t)((want + VIEW_FRAME_MAX_POINTS - 1) / VIEW_FRAME_MAX_POINTS) : 1;
    size_t per_pose = 2 * (((size_t)nv + stride - 1) / stride);
    float *pts = malloc(sizeof(float) * 3 * per_pose * (size_t)poses * (size_t)turns);
    if (!pts)
        return -1;
    size_t k = 0;
    float s = opt->scale > 0.0f ? opt->scale : 1.0f;
    for (int q = 0; q < poses; q++) {
        if (!skinned) {
            pose_points(v, NULL, hair_length, s, stride, pts, &k);
            continue;
        }
        /* the whole clip, its first and last keys included: the framing does not depend on
         * --clip-time, so every frame of a clip is framed alike */
        float t = p->clip >= 0 ? v->clips[p->clip].duration * (float)q / (float)(VIEW_FRAME_CLIP_SAMPLES - 1) : 0.0f;
        if (furrt_clip_skinning(v, p->clip, t, FURRT_CLIP_CLAMP, p->local, p->world, p->matrices) != FURRT_CLIP_OK) {
            free(pts);
            return -1;
        }
        pose_points(v, p->matrices, hair_length, s, stride, pts, &k);
    }
    size_t base = k / 3;
    for (int r = 1; r < turns; r++) {
        float a = 2.0f * GLM_PIf * (float)r / (float)turns, c = cosf(a), sn = sinf(a);
        for (size_t i = 0; i < base; i++) {
            const float *q = pts + 3 * i;
            float *o = pts + k;
            o[0] = c * q[0] + sn * q[2]; /* a turn about +Y, as view_spin_matrix */
            o[1] = q[1];
            o[2] = -sn * q[0] + c * q[2];
            k += 3;
        }
    }
    p->frame_points = pts;
    p->frame_count = k / 3;
    return 0;
}

/* Whether every point fits at distance D along one screen axis (coordinates a, depths z
 * towards the eye, half-extent tangent t); *lo..*hi: the target offsets that fit them. */
static int fits(const float *a, const float *z, size_t n, double D, double t, double *lo, double *hi)
{
    double l = -INFINITY, h = INFINITY;
    for (size_t i = 0; i < n; i++) {
        double half = t * (D - z[i]);
        l = fmax(l, a[i] - half);
        h = fmin(h, a[i] + half);
    }
    *lo = l;
    *hi = h;
    return l <= h;
}

int view_camera_frame(view_camera *cam, const float *pts, size_t n, float aspect)
{
    if (cam->fov <= 0.0f)
        cam->fov = 35.0f;
    if (cam->distance > 0.0f || n == 0 || !(aspect > 0.0f))
        return -1;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fminf(lo[k], pts[3 * i + k]);
            hi[k] = fmaxf(hi[k], pts[3 * i + k]);
        }
    vec3 c = {0.5f * (lo[0] + hi[0]), 0.5f * (lo[1] + hi[1]), 0.5f * (lo[2] + hi[2])};
    float yaw = glm_rad(cam->yaw), pitch = glm_rad(cam->pitch);
    vec3 b = {cosf(pitch) * sinf(yaw), sinf(pitch), cosf(pitch) * cosf(yaw)}; /* target to eye */
    vec3 f = {-b[0], -b[1], -b[2]}, up = {0.0f, 1.0f, 0.0f}, r, u;
    glm_vec3_crossn(f, up, r); /* as glm_lookat */
    glm_vec3_cross(r, f, u);
    float *x = malloc(sizeof(float) * 3 * n);
    if (!x)
        return -1;
    float *y = x + n, *z = y + n;
    double zmax = -INFINITY, span = 0.0;
    for (size_t i = 0; i < n; i++) {
        vec3 q = {pts[3 * i] - c[0], pts[3 * i + 1] - c[1], pts[3 * i + 2] - c[2]};
        x[i] = glm_vec3_dot(q, r);
        y[i] = glm_vec3_dot(q, u);
        z[i] = glm_vec3_dot(q, b);
        zmax = fmax(zmax, z[i]);
        span = fmax(span, glm_vec3_norm(q));
    }
    if (!(span > 0.0) || !isfinite(span) || !isfinite(zmax)) {
        free(x); /* a single point, or a pose out of float range: the bounding sphere's fit */
        return -1;
    }
    double ty = tan(0.5 * (double)glm_rad(cam->fov)) * VIEW_FRAME_FILL, tx = ty * aspect;
    /* Every point in front of the near plane (at 0.05 D, view_camera_matrices). */
    /* ... and in front of the far plane (4 D): D - z <= D + span <= 4 D. */
    double dlo = fmax(fmax(zmax / 0.9, span / 3.0), 1e-30), dhi = fmax(2.0 * dlo, span / ty + span);
    double xl, xh, yl, yh;
    for (int i = 0; i < 60 && !(fits(x, z, n, dhi, tx, &xl, &xh) && fits(y, z, n, dhi, ty, &yl, &yh)); i++)
        dhi *= 2.0;
    for (int i = 0; i < 48; i++) {
        double mid = 0.5 * (dlo + dhi);
        if (fits(x, z, n, mid, tx, &xl, &xh) && fits(y, z, n, mid, ty, &yl, &yh))
            dhi = mid;
        else
            dlo = mid;
    }
    fits(x, z, n, dhi, tx, &xl, &xh);
    fits(y, z, n, dhi, ty, &yl, &yh);
    free(x);
    double cx = 0.5 * (xl + xh), cy = 0.5 * (yl + yh);
    for (int k = 0; k < 3; k++)
        cam->target[k] = c[k] + (float)(cx * r[k] + cy * u[k]);
    cam->distance = (float)dhi;
    return 0;
}
