/* skeleton.c — a loaded asset keeps its skin and clips (SKIN, ANIM) for the clip sampler
 * (furrt/clip.h: furrt_asset_skeleton), so that an application samples them from the
 * furrt_asset instead of opening the file a second time. The reader's arrays point into
 * the file's bytes, which the load does not keep; they are copied into one block: the
 * joints, the clips, their channels, then every channel's key times and values, then the
 * clip names. */
#include "furrt_internal.h"
#include "furrt/clip.h"

#include <string.h>

/* Values per key of a channel (FORMAT.md "ANIM"): 3 or 4 floats, three times for cubic. */
static size_t channel_floats(const fur_channel *ch)
{
    const size_t c = ch->path == FUR_ANIM_ROTATION ? 4 : 3;
    return (ch->interpolation == FUR_INTERP_CUBICSPLINE ? 3 * c : c) * ch->key_count;
}

static size_t align8(size_t n) { return (n + 7) & ~(size_t)7; }

furrt_result furrt__keep_skeleton(furrt *rt, furrt_asset *a, const fur_view *v)
{
    memset(&a->skeleton, 0, sizeof a->skeleton);
    a->skeleton_block = NULL;
    if (!v->joints || v->joint_count == 0)
        return FURRT_OK;
    /* sizes first (the reader bounded every count by the chunk's size: no overflow) */
    size_t channels = 0, floats = 0, names = 0;
    for (uint32_t c = 0; c < v->clip_count; c++) {
        channels += v->clips[c].channel_count;
        names += v->clips[c].name_size;
        for (uint32_t k = 0; k < v->clips[c].channel_count; k++)
            floats += v->clips[c].channels[k].key_count + channel_floats(&v->clips[c].channels[k]);
    }
    const size_t joints_at = 0, clips_at = align8(joints_at + v->joint_count * sizeof(fur_joint));
    const size_t channels_at = align8(clips_at + v->clip_count * sizeof(fur_clip));
    const size_t floats_at = align8(channels_at + channels * sizeof(fur_channel));
    const size_t names_at = floats_at + floats * sizeof(float), size = names_at + names;
    unsigned char *block = furrt__alloc(&rt->allocator, size);
    if (!block)
        return FURRT_ERR_NOMEM;
    fur_joint *joints = (fur_joint *)(void *)(block + joints_at);
    fur_clip *clips = (fur_clip *)(void *)(block + clips_at);
    fur_channel *ch = (fur_channel *)(void *)(block + channels_at);
    float *f = (float *)(void *)(block + floats_at);
    char *name = (char *)(block + names_at);
    memcpy(joints, v->joints, v->joint_count * sizeof *joints);
    for (uint32_t c = 0; c < v->clip_count; c++) {
        const fur_clip *src = &v->clips[c];
        clips[c] = *src;
        clips[c].name = name;
        clips[c].channels = ch;
        memcpy(name, src->name, src->name_size);
        name += src->name_size;
        for (uint32_t k = 0; k < src->channel_count; k++, ch++) {
            *ch = src->channels[k];
            memcpy(f, ch->times, ch->key_count * sizeof *f);
            ch->times = f;
            f += ch->key_count;
            const size_t n = channel_floats(ch);
            memcpy(f, ch->values, n * sizeof *f);
            ch->values = f;
            f += n;
        }
    }
    a->skeleton_block = block;
    a->skeleton.joint_count = v->joint_count;
    a->skeleton.joints = joints;
    a->skeleton.clip_count = v->clip_count;
    a->skeleton.clips = clips;
    return FURRT_OK;
}

const fur_view *furrt_asset_skeleton(const furrt_asset *asset)
{
    return asset && asset->skeleton_block ? &asset->skeleton : NULL;
}
