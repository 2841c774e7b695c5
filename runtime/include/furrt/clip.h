/* furrt/clip.h — a small animation clip sampler for skinned .fur assets (C11, no OpenGL).
 *
 * WHAT IT DOES
 *   Turns an asset's skin (SKIN) and one of its clips (ANIM) at a time into the
 *   matrices skinning needs, for applications without an animation system of their
 *   own (formats/FORMAT.md "Skinning and clips" has the layout):
 *     1. furrt_clip_sample_local(): each joint's local translation, rotation and scale
 *        at the time: the clip's channels, interpolated as glTF 2.0 defines them
 *        (LINEAR: lerp, rotations by slerp along the shortest path; STEP: the key at or
 *        before; CUBICSPLINE: the Hermite spline with its tangents scaled by the key
 *        interval, glTF 2.0 Appendix C); rotations normalised. Joints and properties the
 *        clip does not animate keep their rest values; before the first key a channel
 *        holds its first value, after the last its last.
 *     2. furrt_skin_world(): world matrices, parents first:
 *        world[j] = world[parent] * base[j] * T * R * S (world[parent] = I for a root).
 *     3. furrt_skin_matrices(): skinning matrices world[j] * inverse_bind[j], what a
 *        vertex shader blends with the asset's VJNT/VWGT.
 *   furrt_clip_skinning() does all three. Matrices are column-major float[16] per joint.
 *   They read the skin and clips of a fur_view: the one furrt_asset_skeleton() gives for an
 *   asset the runtime loaded (the file read and checked once, by furrt_asset_load), or a
 *   formats reader's own (fur_asset_view).
 *
 * SAFETY
 *   The reader (fur_open_*) has already refused every hostile skin or clip (indices,
 *   parents, NaN, non-increasing times, counts past the chunk); these functions only
 *   check their own arguments (clip index, NULL, an asset without a skin) and return
 *   FURRT_CLIP_ERR_ARGUMENT for those. No allocation: the caller's arrays hold
 *   joint_count entries each.
 *
 * TIME
 *   FURRT_CLIP_LOOP wraps the time into [0, duration) (negative times too);
 *   FURRT_CLIP_CLAMP clamps it to [0, duration]. A clip of duration 0 is its first keys.
 */
#ifndef FURRT_CLIP_H
#define FURRT_CLIP_H

#include "fur/fur.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum furrt_clip_wrap { FURRT_CLIP_LOOP = 0, FURRT_CLIP_CLAMP = 1 } furrt_clip_wrap;
enum { FURRT_CLIP_OK = 0, FURRT_CLIP_ERR_ARGUMENT = -1 };

/* A joint's local transform: translation, rotation (x, y, z, w, unit), scale. */
typedef struct furrt_trs {
    float t[3], r[4], s[3];
} furrt_trs;

typedef struct furrt_asset furrt_asset; /* furrt/furrt.h */

/* A loaded asset's skin and clips, as the functions here read them: a fur_view holding
 * joint_count, joints, clip_count and clips (everything else zero), copied at load, owned
 * by the asset and valid while it lives (no GL context needed to read it). NULL for an
 * asset without a skin, or NULL. */
const fur_view *furrt_asset_skeleton(const furrt_asset *asset);

/* The index of the clip named name (exact bytes), or -1. */
int furrt_clip_find(const fur_view *v, const char *name);

/* The time a clip is sampled at for a requested time (LOOP / CLAMP, above). */
float furrt_clip_time(const fur_view *v, uint32_t clip, float time, furrt_clip_wrap wrap);

/* local[joint_count]: every joint's TRS at time in clip (clip < 0: the rest pose). */
int furrt_clip_sample_local(const fur_view *v, int clip, float time, furrt_clip_wrap wrap, furrt_trs *local);

/* world[16 * joint_count] from local[joint_count]. */
int furrt_skin_world(const fur_view *v, const furrt_trs *local, float *world);

/* skinning[16 * joint_count] = world * inverse_bind, per joint (skinning may not alias world). */
int furrt_skin_matrices(const fur_view *v, const float *world, float *skinning);

/* All three; local and world are the caller's scratch (joint_count and 16 * joint_count). */
int furrt_clip_skinning(const fur_view *v, int clip, float time, furrt_clip_wrap wrap, furrt_trs *local,
                        float *world, float *skinning);

#ifdef __cplusplus
}
#endif
#endif /* FURRT_CLIP_H */
