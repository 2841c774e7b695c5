/* clip.c — the clip sampler of furrt/clip.h: keyframes to joint matrices, on the CPU. */
#include "furrt/clip.h"

#include <math.h>
#include <string.h>

int furrt_clip_find(const fur_view *v, const char *name)
{
    if (!v || !name)
        return -1;
    const size_t n = strlen(name);
    for (uint32_t i = 0; i < v->clip_count; i++)
        if (v->clips[i].name_size == n && memcmp(v->clips[i].name, name, n) == 0)
            return (int)i;
    return -1;
}

float furrt_clip_time(const fur_view *v, uint32_t clip, float time, furrt_clip_wrap wrap)
{
    if (!v || clip >= v->clip_count)
        return 0.0f;
    const float d = v->clips[clip].duration;
    if (!isfinite(time) || !(d > 0.0f))
        return 0.0f;
    if (wrap == FURRT_CLIP_CLAMP)
        return time < 0.0f ? 0.0f : time > d ? d : time;
    float t = fmodf(time, d);
    if (t < 0.0f)
        t += d;
    return t >= d ? 0.0f : t; /* rounding in the add can reach d */
}

static void quat_normalize(float *q)
{
    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    if (l > 1e-12) {
        const double inv = 1.0 / l; /* in double: the same floats as dividing, but one division */
        for (int k = 0; k < 4; k++)
            q[k] = (float)(q[k] * inv);
    } else {
        q[0] = q[1] = q[2] = 0.0f;
        q[3] = 1.0f;
    }
}

/* Spherical linear interpolation along the shorter arc, normalised. */
static void slerp(const float *a, const float *b0, float u, float *out)
{
    float b[4];
    double dot = 0;
    for (int k = 0; k < 4; k++)
        dot += (double)a[k] * b0[k];
    const float sign = dot < 0 ? -1.0f : 1.0f; /* q and -q are the same rotation: take the near one */
    for (int k = 0; k < 4; k++)
        b[k] = sign * b0[k];
    dot = fabs(dot);
    double wa, wb;
    if (dot > 0.9995) { /* nearly parallel: lerp (then normalised) is exact enough */
        wa = 1.0 - u;
        wb = u;
    } else {
        const double th = acos(dot), s = sin(th);
        wa = sin((1.0 - u) * th) / s;
        wb = sin(u * th) / s;
    }
    for (int k = 0; k < 4; k++)
        out[k] = (float)(wa * a[k] + wb * b[k]);
    quat_normalize(out);
}

/* One channel at time t into out (3 or 4 floats). *hint: the key the previous channel
 * found (the channels of a clip mostly share their key times), taken where it brackets t,
 * and set to the key found. */
static void sample_channel(const fur_channel *ch, float t, float *out, uint32_t *hint)
{
    const uint32_t C = ch->path == FUR_ANIM_ROTATION ? 4 : 3;
    const int cubic = ch->interpolation == FUR_INTERP_CUBICSPLINE;
    const uint32_t stride = cubic ? 3 * C : C, first = cubic ? C : 0; /* cubic keys: in, value, out */
    const uint32_t n = ch->key_count;
    const float *val = ch->values;
    if (n == 1 || t <= ch->times[0]) {
        memcpy(out, val + first, C * sizeof *out);
        return;
    }
    if (t >= ch->times[n - 1]) {
        memcpy(out, val + (size_t)(n - 1) * stride + first, C * sizeof *out);
        return;
    }
    /* the key k with times[k] <= t < times[k + 1] (one: the times increase strictly) */
    uint32_t lo = *hint;
    if (!(lo + 1 < n && ch->times[lo] <= t && t < ch->times[lo + 1])) {
        uint32_t hi = n - 1;
        lo = 0;
        while (hi - lo > 1) {
            const uint32_t mid = lo + (hi - lo) / 2;
            if (ch->times[mid] <= t)
                lo = mid;
            else
                hi = mid;
        }
        *hint = lo;
    }
    const float t0 = ch->times[lo], t1 = ch->times[lo + 1];
    const float dt = t1 - t0, u = (t - t0) / dt;
    const float *v0 = val + (size_t)lo * stride + first, *v1 = val + (size_t)(lo + 1) * stride + first;
    if (ch->interpolation == FUR_INTERP_STEP) {
        memcpy(out, v0, C * sizeof *out);
    } else if (!cubic) {
        if (C == 4) {
            slerp(v0, v1, u, out);
        } else {
            for (uint32_t k = 0; k < C; k++)
                out[k] = v0[k] + u * (v1[k] - v0[k]);
        }
    } else {
        /* glTF 2.0 Appendix C: p(u) = (2u^3 - 3u^2 + 1) v_k + dt (u^3 - 2u^2 + u) b_k
         *                            + (-2u^3 + 3u^2) v_k+1 + dt (u^3 - u^2) a_k+1,
         * b_k the out-tangent of key k, a_k+1 the in-tangent of key k+1. */
        const float *b0 = v0 + C, *a1 = v1 - C;
        const double u2 = (double)u * u, u3 = u2 * u;
        const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        for (uint32_t k = 0; k < C; k++)
            out[k] = (float)(h00 * v0[k] + dt * h10 * b0[k] + h01 * v1[k] + dt * h11 * a1[k]);
        if (C == 4)
            quat_normalize(out);
    }
}

int furrt_clip_sample_local(const fur_view *v, int clip, float time, furrt_clip_wrap wrap, furrt_trs *local)
{
    if (!v || !v->joints || !local || (clip >= 0 && (uint32_t)clip >= v->clip_count))
        return FURRT_CLIP_ERR_ARGUMENT;
    for (uint32_t j = 0; j < v->joint_count; j++) {
        memcpy(local[j].t, v->joints[j].translation, sizeof local[j].t);
        memcpy(local[j].r, v->joints[j].rotation, sizeof local[j].r);
        memcpy(local[j].s, v->joints[j].scale, sizeof local[j].s);
    }
    if (clip < 0)
        return FURRT_CLIP_OK;
    const fur_clip *c = &v->clips[clip];
    const float t = furrt_clip_time(v, (uint32_t)clip, time, wrap);
    uint32_t hint = 0;
    for (uint32_t k = 0; k < c->channel_count; k++) {
        const fur_channel *ch = &c->channels[k];
        furrt_trs *o = &local[ch->joint];
        sample_channel(ch, t, ch->path == FUR_ANIM_TRANSLATION ? o->t : ch->path == FUR_ANIM_ROTATION ? o->r : o->s,
                       &hint);
    }
    return FURRT_CLIP_OK;
}

/* out = a * b, column-major 4x4 (out may not alias): each column of out is a's columns
 * weighted by b's column, summed k = 0..3 (whole columns at a time, which the compiler
 * turns into vector operations). */
static void mat_mul(const float *restrict a, const float *restrict b, float *restrict out)
{
    for (int col = 0; col < 4; col++) {
        const float *bc = b + col * 4;
        float c[4];
        for (int row = 0; row < 4; row++)
            c[row] = a[row] * bc[0];
        for (int k = 1; k < 4; k++)
            for (int row = 0; row < 4; row++)
                c[row] += a[k * 4 + row] * bc[k];
        memcpy(out + col * 4, c, sizeof c);
    }
}

static void trs_matrix(const furrt_trs *p, float *m)
{
    const float x = p->r[0], y = p->r[1], z = p->r[2], w = p->r[3];
    const float r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                        2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                        2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int col = 0; col < 3; col++) {
        for (int row = 0; row < 3; row++)
            m[col * 4 + row] = r[col * 3 + row] * p->s[col];
        m[col * 4 + 3] = 0.0f;
    }
    m[12] = p->t[0], m[13] = p->t[1], m[14] = p->t[2], m[15] = 1.0f;
}

int furrt_skin_world(const fur_view *v, const furrt_trs *local, float *world)
{
    if (!v || !v->joints || !local || !world)
        return FURRT_CLIP_ERR_ARGUMENT;
    for (uint32_t j = 0; j < v->joint_count; j++) {
        float trs[16], bt[16];
        trs_matrix(&local[j], trs);
        mat_mul(v->joints[j].base, trs, bt);
        const int32_t p = v->joints[j].parent; /* < j (the reader checked): already computed */
        if (p >= 0)
            mat_mul(world + 16 * (size_t)p, bt, world + 16 * (size_t)j);
        else
            memcpy(world + 16 * (size_t)j, bt, sizeof bt);
    }
    return FURRT_CLIP_OK;
}

int furrt_skin_matrices(const fur_view *v, const float *world, float *skinning)
{
    if (!v || !v->joints || !world || !skinning || world == skinning)
        return FURRT_CLIP_ERR_ARGUMENT;
    for (uint32_t j = 0; j < v->joint_count; j++)
        mat_mul(world + 16 * (size_t)j, v->joints[j].inverse_bind, skinning + 16 * (size_t)j);
    return FURRT_CLIP_OK;
}

int furrt_clip_skinning(const fur_view *v, int clip, float time, furrt_clip_wrap wrap, furrt_trs *local,
                        float *world, float *skinning)
{
    int r = furrt_clip_sample_local(v, clip, time, wrap, local);
    if (r == FURRT_CLIP_OK)
        r = furrt_skin_world(v, local, world);
    if (r == FURRT_CLIP_OK)
        r = furrt_skin_matrices(v, world, skinning);
    return r;
}
