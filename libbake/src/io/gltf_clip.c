/* gltf_clip.c — animation clips (glTF 2.0 §3.11) whose channels move the
 * kept skin's joints, into bake_mesh.skin; other channels are counted as left out. */
#include "gltf_import.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Replaces each byte that is not part of a well-formed UTF-8 sequence with '?', in place
 * (clip names go into the asset, whose reader takes UTF-8 only). */
static void utf8_fix(char *t)
{
    unsigned char *p = (unsigned char *)t;
    while (*p) {
        const unsigned char c = *p;
        size_t len = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
        for (size_t i = 1; i < len; i++)
            if ((p[i] & 0xC0) != 0x80) /* also stops at the NUL */
                len = 0;
        if (len > 1 && ((c == 0xE0 && p[1] < 0xA0) || (c == 0xED && p[1] > 0x9F) || (c == 0xF0 && p[1] < 0x90) ||
                        (c == 0xF4 && p[1] > 0x8F)))
            len = 0;
        if (!len) {
            *p++ = '?';
            continue;
        }
        p += len;
    }
}

static const char *anim_label(const bake__gltf_animation *a) { return a->name && a->name[0] ? a->name : "unnamed"; }

/* The clips of the document whose channels move the kept skin's joints. */
bake_result gltf_read_clips(const ctx *c, int64_t si, const skin_state *st, bake_mesh *m)
{
    const bake__gltf_doc *d = c->doc;
    bake_skin *skin = m->skin;
    int32_t *joint_of = bake__malloc(bake__mul_size(d->node_count, sizeof *joint_of));
    if (!joint_of)
        return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    for (uint32_t n = 0; n < d->node_count; n++)
        joint_of[n] = -1;
    for (uint32_t k = 0; k < d->skins[si].joint_count; k++)
        joint_of[d->skins[si].joints[k]] = (int32_t)st->new_index[k];
    bake_result r = BAKE_OK;
    skin->clips = bake__calloc(d->animation_count, sizeof *skin->clips);
    if (!skin->clips) {
        bake_free(joint_of);
        return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    }
    uint64_t total_keys = 0;
    for (uint32_t ai = 0; r == BAKE_OK && ai < d->animation_count; ai++) {
        const bake__gltf_animation *an = &d->animations[ai];
        bake_anim_clip *clip = &skin->clips[skin->clip_count];
        clip->channels = bake__calloc(an->channel_count, sizeof *clip->channels);
        if (!clip->channels || bake_mesh_set_string(&clip->name, an->name ? an->name : "") != BAKE_OK) {
            bake_free(clip->channels);
            clip->channels = NULL;
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            break;
        }
        skin->clip_count++;
        utf8_fix(clip->name);
        for (uint32_t ci = 0; ci < an->channel_count; ci++) {
            const bake__gltf_anim_channel *ch = &an->channels[ci];
            if (ch->sampler < 0 || ch->sampler >= (int64_t)an->sampler_count) {
                r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) channel %u: sampler %lld does not exist",
                                   c->name, ai, anim_label(an), ci, (long long)ch->sampler);
                break;
            }
            if (ch->target_node < -1 || ch->target_node >= (int64_t)d->node_count) {
                r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) channel %u: node %lld does not exist",
                                   c->name, ai, anim_label(an), ci, (long long)ch->target_node);
                break;
            }
            const char *path = ch->path ? ch->path : "";
            uint32_t kind = strcmp(path, "translation") == 0 ? BAKE_ANIM_TRANSLATION
                            : strcmp(path, "rotation") == 0  ? BAKE_ANIM_ROTATION
                            : strcmp(path, "scale") == 0     ? BAKE_ANIM_SCALE
                                                             : 0;
            if (strcmp(path, "weights") == 0) {
                m->left_out.morph_channels++;
                continue;
            }
            if (!kind || ch->target_node < 0 || joint_of[ch->target_node] < 0) {
                m->left_out.other_channels++;
                continue;
            }
            const bake__gltf_anim_sampler *sa = &an->samplers[ch->sampler];
            const char *ip = sa->interpolation ? sa->interpolation : "LINEAR";
            uint32_t interp = strcmp(ip, "LINEAR") == 0 ? BAKE_ANIM_LINEAR
                              : strcmp(ip, "STEP") == 0 ? BAKE_ANIM_STEP
                              : strcmp(ip, "CUBICSPLINE") == 0 ? BAKE_ANIM_CUBICSPLINE : 99;
            if (interp == 99) {
                r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: animation %u (%s) sampler %lld: unknown interpolation '%s'",
                                   c->name, ai, anim_label(an), (long long)ch->sampler, ip);
                break;
            }
            char what[BAKE_ERROR_MESSAGE_MAX / 4];
            snprintf(what, sizeof what, "animation %u (%s) sampler %lld input", ai, anim_label(an),
                     (long long)ch->sampler);
            bake_anim_channel *o = &clip->channels[clip->channel_count];
            uint64_t n = 0, nv = 0;
            r = gltf_read_data(c, what, sa->input, 1, 0, 0, &n, &o->times);
            if (r != BAKE_OK)
                break;
            clip->channel_count++; /* owns times now */
            for (uint64_t k = 0; k < n; k++)
                if ((k == 0 && o->times[0] < 0) || (k > 0 && !(o->times[k] > o->times[k - 1]))) {
                    r = bake__error_set(c->err, BAKE_ERR_DATA,
                                       "%s: %s: accessor %lld: time %llu (%g) is %s", c->name, what,
                                       (long long)sa->input, (unsigned long long)k, (double)o->times[k],
                                       k == 0 ? "negative" : "not greater than the one before (key times must increase)");
                    break;
                }
            if (r != BAKE_OK)
                break;
            const uint32_t comps = kind == BAKE_ANIM_ROTATION ? 4 : 3;
            snprintf(what, sizeof what, "animation %u (%s) sampler %lld output", ai, anim_label(an),
                     (long long)ch->sampler);
            r = gltf_read_data(c, what, sa->output, comps, 0, kind == BAKE_ANIM_ROTATION, &nv, &o->values);
            if (r != BAKE_OK)
                break;
            const uint64_t want = interp == BAKE_ANIM_CUBICSPLINE ? 3 * n : n;
            if (nv != want) {
                r = bake__error_set(c->err, BAKE_ERR_DATA,
                                   "%s: %s: accessor %lld has %llu values, %s needs %llu for %llu keys",
                                   c->name, what, (long long)sa->output, (unsigned long long)nv, ip,
                                   (unsigned long long)want, (unsigned long long)n);
                break;
            }
            if (kind == BAKE_ANIM_ROTATION) {
                /* glTF: rotation values are unit quaternions; rounding and quantisation are
                 * normalised away, a zero one is refused (tangents stay as they are) */
                const uint64_t step = interp == BAKE_ANIM_CUBICSPLINE ? 12 : 4, first = interp == BAKE_ANIM_CUBICSPLINE ? 4 : 0;
                for (uint64_t k = 0; k < n; k++) {
                    float *q = o->values + k * step + first;
                    const double l = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
                    if (!(l > 1e-6)) {
                        r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: %s: accessor %lld: rotation %llu is zero",
                                           c->name, what, (long long)sa->output, (unsigned long long)k);
                        break;
                    }
                    for (int e = 0; e < 4; e++)
                        q[e] = (float)(q[e] / l);
                }
                if (r != BAKE_OK)
                    break;
            }
            total_keys += nv;
            if (total_keys > GLTF_MAX_KEYS) {
                r = bake__error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: the animations hold more than %u keys",
                                   c->name, GLTF_MAX_KEYS);
                break;
            }
            o->joint = (uint32_t)joint_of[ch->target_node];
            o->path = kind;
            o->interpolation = interp;
            o->key_count = (uint32_t)n;
            if (o->times[n - 1] > clip->duration)
                clip->duration = o->times[n - 1];
        }
        if (r == BAKE_OK && clip->channel_count == 0) {
            m->left_out.clips++;
            bake_free(clip->name);
            bake_free(clip->channels);
            memset(clip, 0, sizeof *clip);
            skin->clip_count--;
        }
    }
    bake_free(joint_of);
    return r;
}
