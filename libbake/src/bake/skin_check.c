/* skin_check.c — the skin as the asset will hold it (FORMAT.md "SKIN", "ANIM")
 * checked against every rule the formats reader applies (formats/src/fur_read.c
 * check_skin, walk_anim), before anything is written: the bake never writes an
 * asset its own reader refuses. The importers name the file's element at fault
 * first; this is the last word for any mesh that reaches the bake. */
#include "bake_internal.h"

#include <math.h>

static int finite_all(const float *f, uint64_t n)
{
    for (uint64_t i = 0; i < n; i++)
        if (!isfinite(f[i]))
            return 0;
    return 1;
}

static int unit_quat(const float *q)
{
    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return fabs(l - 1.0) <= 0.01;
}

bake_result bake__skin_check(const bake_mesh *mesh, bake_error *err)
{
    const bake_skin *s = mesh->skin;
    if (!s)
        return BAKE_OK;
    const char *src = mesh->source ? mesh->source : "mesh";
    const uint32_t J = s->joint_count;
    if (J == 0 || J > FUR_MAX_JOINTS)
        return bake__error_set(err, BAKE_ERR_DATA, "%s: the skin has %u joints (1..%u)", src, J, FUR_MAX_JOINTS);
    for (uint32_t j = 0; j < J; j++) {
        const bake_joint *b = &s->joints[j];
        if (b->parent < -1 || (b->parent >= 0 && (uint32_t)b->parent >= j))
            return bake__error_set(err, BAKE_ERR_DATA, "%s: skin joint %u: parent %d does not come before it", src,
                                  j, b->parent);
        if (!finite_all(b->translation, 3) || !finite_all(b->rotation, 4) || !finite_all(b->scale, 3) ||
            !finite_all(b->base, 16) || !finite_all(b->inverse_bind, 16) || !unit_quat(b->rotation))
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: skin joint %u: a rest transform, base or inverse bind matrix is not finite "
                                  "in 32-bit floats, or the rotation not a unit quaternion",
                                  src, j);
    }
    for (uint32_t c = 0; c < s->clip_count; c++) {
        const bake_anim_clip *clip = &s->clips[c];
        if (clip->channel_count == 0 || !isfinite(clip->duration) || clip->duration < 0)
            return bake__error_set(err, BAKE_ERR_DATA, "%s: clip %u: %u channels, duration %g", src, c,
                                  clip->channel_count, (double)clip->duration);
        for (uint32_t k = 0; k < clip->channel_count; k++) {
            const bake_anim_channel *a = &clip->channels[k];
            const int rot = a->path == BAKE_ANIM_ROTATION, cubic = a->interpolation == BAKE_ANIM_CUBICSPLINE;
            if (a->joint >= J || a->path < BAKE_ANIM_TRANSLATION || a->path > BAKE_ANIM_SCALE ||
                a->interpolation > BAKE_ANIM_CUBICSPLINE || a->key_count == 0)
                return bake__error_set(err, BAKE_ERR_DATA, "%s: clip %u channel %u: joint %u of %u, path %u, "
                                      "interpolation %u, %u keys", src, c, k, a->joint, J, a->path,
                                      a->interpolation, a->key_count);
            for (uint32_t t = 0; t < a->key_count; t++)
                if (!isfinite(a->times[t]) || (t == 0 && a->times[0] < 0) ||
                    (t > 0 && !(a->times[t] > a->times[t - 1])) || a->times[t] > clip->duration)
                    return bake__error_set(err, BAKE_ERR_DATA,
                                          "%s: clip %u channel %u: key time %u (%g) is not finite, negative, "
                                          "not increasing or past the duration",
                                          src, c, k, t, (double)a->times[t]);
            const uint64_t step = (rot ? 4 : 3) * (cubic ? 3 : 1);
            if (!finite_all(a->values, step * a->key_count))
                return bake__error_set(err, BAKE_ERR_DATA, "%s: clip %u channel %u: a value is not finite", src, c, k);
            for (uint32_t t = 0; rot && t < a->key_count; t++)
                if (!unit_quat(a->values + t * step + (cubic ? 4 : 0)))
                    return bake__error_set(err, BAKE_ERR_DATA,
                                          "%s: clip %u channel %u: rotation key %u is not a unit quaternion", src, c,
                                          k, t);
        }
    }
    return BAKE_OK;
}
