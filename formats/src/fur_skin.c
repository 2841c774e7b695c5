/* fur_skin.c — 2.1's skin and clips (FORMAT.md "Chunks added in version 2.1"): VJNT, VWGT,
 * SKIN and ANIM checked, the view's skin pointed into them and the clips laid out. */
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_json.h"
#include "fur_read_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int unit_quat(const float *q)
{
    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return fabs(l - 1.0) <= 0.01;
}

static int all_finite(const float *f, uint64_t n)
{
    for (uint64_t i = 0; i < n; i++)
        if (!isfinite(f[i]))
            return 0;
    return 1;
}

static uint32_t rd32(const uint8_t *p)
{
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}

/* One pass over ANIM: checks everything; with clips/channels set it also fills them. */
static fur_result walk_anim(const char *name, const uint8_t *d, uint64_t size, uint32_t J, uint32_t *clip_count,
                            uint64_t *channel_total, fur_clip *clips, fur_channel *channels, fur_error *err)
{
    if (size < 16 || rd32(d + 4) || rd32(d + 8) || rd32(d + 12))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: header is not 16 bytes with reserved zero", name);
    const uint32_t nclips = rd32(d);
    /* every clip takes at least 16 + 32 bytes: a count the bytes cannot hold is refused here */
    if (nclips == 0 || nclips > (size - 16) / 48)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: %u clips do not fit in %llu bytes", name, nclips,
                             (unsigned long long)size);
    uint64_t o = 16, ch_total = 0;
    for (uint32_t ci = 0; ci < nclips; ci++) {
        if (size - o < 16)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: header past the end", name, ci);
        const uint32_t name_size = rd32(d + o), nch = rd32(d + o + 4), reserved = rd32(d + o + 12);
        float duration;
        memcpy(&duration, d + o + 8, 4);
        if (reserved || name_size > FUR_MAX_CLIP_NAME || nch == 0 || !isfinite(duration) || duration < 0)
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk ANIM: clip %u: bad header (name %u bytes, %u channels, duration %g)", name,
                                 ci, name_size, nch, (double)duration);
        o += 16;
        const uint64_t padded = ((uint64_t)name_size + 3) & ~(uint64_t)3;
        if (size - o < padded)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name past the end", name, ci);
        int name_ok = memchr(d + o, 0, name_size) == NULL;
        for (uint64_t k = 0; name_ok && k < name_size;) {
            size_t n = fur_utf8_len(d + o + k, name_size - k);
            name_ok = n != 0;
            k += n;
        }
        if (!name_ok)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name is not UTF-8 without NUL", name, ci);
        for (uint64_t k = name_size; k < padded; k++)
            if (d[o + k])
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: name padding is not zero", name, ci);
        if (clips) {
            clips[ci].name = (const char *)(d + o);
            clips[ci].name_size = name_size;
            clips[ci].duration = duration;
            clips[ci].channel_count = nch;
            clips[ci].channels = channels + ch_total;
        }
        o += padded;
        if (nch > (size - o) / 32)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u: %u channels do not fit", name, ci, nch);
        for (uint32_t k = 0; k < nch; k++) {
            if (size - o < 16)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u channel %u: past the end", name, ci, k);
            const uint32_t joint = rd32(d + o), path = rd32(d + o + 4), interp = rd32(d + o + 8),
                           keys = rd32(d + o + 12);
            o += 16;
            if (joint >= J || path < FUR_ANIM_TRANSLATION || path > FUR_ANIM_SCALE || interp > FUR_INTERP_CUBICSPLINE ||
                keys == 0)
                return fur_set_error(err, FUR_ERR_LAYOUT,
                                     "%s: chunk ANIM: clip %u channel %u: joint %u of %u, path %u, interpolation %u, "
                                     "%u keys",
                                     name, ci, k, joint, J, path, interp, keys);
            const uint64_t comps = path == FUR_ANIM_ROTATION ? 4 : 3;
            const uint64_t nvals = (uint64_t)keys * comps * (interp == FUR_INTERP_CUBICSPLINE ? 3 : 1);
            const uint64_t need = 4 * ((uint64_t)keys + nvals); /* keys < 2^32: no overflow */
            if (size - o < need)
                return fur_set_error(err, FUR_ERR_LAYOUT,
                                     "%s: chunk ANIM: clip %u channel %u: %u keys need %llu bytes, %llu are left", name,
                                     ci, k, keys, (unsigned long long)need, (unsigned long long)(size - o));
            const float *times = (const float *)(const void *)(d + o);
            const float *values = times + keys;
            for (uint32_t t = 0; t < keys; t++)
                if (!isfinite(times[t]) || (t == 0 && times[0] < 0) || (t > 0 && !(times[t] > times[t - 1])) ||
                    times[t] > duration)
                    return fur_set_error(err, FUR_ERR_LAYOUT,
                                         "%s: chunk ANIM: clip %u channel %u: key time %u (%g) is not finite, "
                                         "negative, not increasing or past the duration",
                                         name, ci, k, t, (double)times[t]);
            if (!all_finite(values, nvals))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: clip %u channel %u: a value is not finite",
                                     name, ci, k);
            if (path == FUR_ANIM_ROTATION) {
                const uint64_t step = interp == FUR_INTERP_CUBICSPLINE ? 12 : 4, first = interp == FUR_INTERP_CUBICSPLINE ? 4 : 0;
                for (uint32_t t = 0; t < keys; t++)
                    if (!unit_quat(values + t * step + first))
                        return fur_set_error(err, FUR_ERR_LAYOUT,
                                             "%s: chunk ANIM: clip %u channel %u: rotation key %u is not a unit quaternion",
                                             name, ci, k, t);
            }
            if (channels) {
                fur_channel *c = &channels[ch_total];
                c->joint = joint;
                c->path = path;
                c->interpolation = interp;
                c->key_count = keys;
                c->times = times;
                c->values = values;
            }
            ch_total++;
            o += need;
        }
    }
    if (o != size)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk ANIM: %llu bytes, the clips take %llu", name,
                             (unsigned long long)size, (unsigned long long)o);
    *clip_count = nclips;
    *channel_total = ch_total;
    return FUR_OK;
}

fur_result fur__check_skin(fur_asset *a, const char *name, const fur_chunk_info *vj, const fur_chunk_info *vw,
                           const fur_chunk_info *sk, const fur_chunk_info *an, uint64_t V, fur_error *err)
{
    if (!vj && !vw && !sk && !an)
        return FUR_OK;
    if (!vj || !vw || !sk)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunks VJNT, VWGT and SKIN come together (and ANIM only with them)",
                             name);
    const uint8_t *s = a->bytes + sk->offset;
    if (sk->size < 16 || rd32(s + 4) || rd32(s + 8) || rd32(s + 12))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: header is not 16 bytes with reserved zero", name);
    const uint32_t J = rd32(s);
    if (J == 0 || J > FUR_MAX_JOINTS || sk->size != 16 + (uint64_t)J * sizeof(fur_joint))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: %llu bytes for %u joints (1..%u, 176 bytes each)",
                             name, (unsigned long long)sk->size, J, FUR_MAX_JOINTS);
    const fur_joint *joints = (const fur_joint *)(const void *)(s + 16);
    for (uint32_t j = 0; j < J; j++) {
        const fur_joint *jt = &joints[j];
        if (jt->parent < FUR_NO_PARENT || (jt->parent >= 0 && (uint32_t)jt->parent >= j))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk SKIN: joint %u: parent %d does not come before it",
                                 name, j, jt->parent);
        if (jt->reserved || !all_finite(jt->translation, 3 + 4 + 3 + 16 + 16) || !unit_quat(jt->rotation))
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk SKIN: joint %u: reserved not zero, a value not finite or the rotation not "
                                 "a unit quaternion",
                                 name, j);
    }
    const uint16_t *vjs = (const uint16_t *)(const void *)(a->bytes + vj->offset);
    const float *vws = (const float *)(const void *)(a->bytes + vw->offset);
    for (uint64_t v = 0; v < V; v++) {
        double sum = 0;
        for (int k = 0; k < 4; k++) {
            const float w = vws[4 * v + k];
            if (vjs[4 * v + k] >= J)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VJNT: vertex %llu: joint %u of %u", name,
                                     (unsigned long long)v, vjs[4 * v + k], J);
            if (!(w >= 0.0f && w <= 1.0f))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VWGT: vertex %llu: weight %g is not in [0,1]",
                                     name, (unsigned long long)v, (double)w);
            sum += w;
        }
        if (fabs(sum - 1.0) > 1e-3)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VWGT: vertex %llu: weights sum to %g, not 1", name,
                                 (unsigned long long)v, sum);
    }
    fur_view *view = &a->view;
    if (an) {
        const uint8_t *d = a->bytes + an->offset;
        uint32_t nclips = 0;
        uint64_t nch = 0;
        fur_result r = walk_anim(name, d, an->size, J, &nclips, &nch, NULL, NULL, err);
        if (r != FUR_OK)
            return r;
        /* both counts are bounded by the chunk's bytes (checked above) */
        a->clips = calloc(nclips, sizeof *a->clips);
        a->channels = calloc(nch, sizeof *a->channels);
        if (!a->clips || !a->channels)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: out of memory", name);
        r = walk_anim(name, d, an->size, J, &nclips, &nch, a->clips, a->channels, err);
        if (r != FUR_OK)
            return r;
        view->clip_count = nclips;
        view->clips = a->clips;
    }
    view->vertex_joints = vjs;
    view->vertex_weights = vws;
    view->joint_count = J;
    view->joints = joints;
    return FUR_OK;
}
