#define _POSIX_C_SOURCE 200809L
/* player.c — furview's asset loading and clip playback: the formats reader opens the file
 * once; the GL upload and, for a skinned asset, the clip sampler (furrt/clip.h) read the
 * same bytes.
 * Per frame, view_player_pose() samples the chosen clip at the player's time (looping)
 * into the skin (furrt_skin_update), which the motion step and the draw then read. */
#include "view.h"

#include <stdlib.h>
#include <string.h>

int view_player_open(view_player *p, furrt *rt, const view_options *opt, furrt_asset **asset,
                     furrt_error *err)
{
    memset(p, 0, sizeof *p);
    p->clip = -1;
    p->rt = rt;
    memset(err, 0, sizeof *err);
    /* The formats reader opens it (a regular file, read once, checked); the upload reads
     * those bytes in place. */
    fur_error fe;
    memset(&fe, 0, sizeof fe);
    if (fur_open_file(opt->asset, &p->file, &fe) != FUR_OK) {
        view_log(NULL, FURRT_LOG_ERROR, FURRT_LOGID_ASSET_OPEN, fe.message);
        err->code = FURRT_ERR_ASSET;
        return -1;
    }
    uint64_t size = 0;
    const uint8_t *bytes = fur_asset_bytes(p->file, &size);
    if (furrt_asset_load(rt, &(furrt_asset_desc){.data = bytes, .size = (size_t)size, .name = opt->asset},
                         asset, err))
        return -1;
    furrt_asset_info info;
    furrt_asset_get_info(*asset, &info);
    if (view_scale_check(opt, &info))
        return -2;
    if (info.joint_count == 0) {
        if (view_frame_collect(p, fur_asset_view(p->file), opt, info.hair_length)) {
            fprintf(stderr, "furview: out of memory\n");
            return -1;
        }
        fur_close(p->file); /* everything lives in GL now */
        p->file = NULL;
        if (opt->clip) {
            fprintf(stderr, "furview: --clip: %s has no skin and no clips\n", opt->asset);
            return -2;
        }
        return 0;
    }
    /* A skinned asset's reader stays open for the clips. */
    p->view = fur_asset_view(p->file);
    uint32_t nj = p->view->joint_count;
    p->local = malloc(sizeof *p->local * nj);
    p->world = malloc(sizeof(float) * 16 * nj);
    p->matrices = malloc(sizeof(float) * 16 * nj);
    if (!p->local || !p->world || !p->matrices) {
        fprintf(stderr, "furview: out of memory\n");
        return -1;
    }
    if (furrt_skin_create(rt, *asset, &p->skin, err))
        return -1;
    if (p->view->clip_count == 0) {
        if (opt->clip) {
            fprintf(stderr, "furview: --clip: %s has a skin but no clips\n", opt->asset);
            return -2;
        }
        if (view_frame_collect(p, p->view, opt, info.hair_length)) {
            fprintf(stderr, "furview: out of memory\n");
            return -1;
        }
        return view_player_pose(p, 0.0) ? -1 : 0; /* the rest pose */
    }
    p->clip = 0;
    if (opt->clip) {
        p->clip = furrt_clip_find(p->view, opt->clip);
        char *end;
        long i = strtol(opt->clip, &end, 10);
        if (p->clip < 0 && *opt->clip && !*end && i >= 0 && i < (long)p->view->clip_count)
            p->clip = (int)i;
        if (p->clip < 0) {
            fprintf(stderr, "furview: --clip: %s has no clip '%s'; its clips:", opt->asset,
                    opt->clip);
            for (uint32_t c = 0; c < p->view->clip_count; c++)
                fprintf(stderr, " %u '%.*s'", c, (int)p->view->clips[c].name_size,
                        p->view->clips[c].name);
            fputc('\n', stderr);
            return -2;
        }
    }
    p->time = opt->clip_time;
    if (view_frame_collect(p, p->view, opt, info.hair_length)) {
        fprintf(stderr, "furview: out of memory\n");
        return -1;
    }
    return 0;
}

const char *view_player_clip_name(const view_player *p, int *length)
{
    if (p->clip < 0) {
        *length = 4;
        return "none";
    }
    const fur_clip *c = &p->view->clips[p->clip];
    *length = (int)c->name_size;
    return c->name;
}

void view_player_next(view_player *p, int step)
{
    if (p->clip < 0)
        return;
    int n = (int)p->view->clip_count;
    p->clip = ((p->clip + step) % n + n) % n;
    p->time = 0.0;
}

int view_player_pose(view_player *p, double dt)
{
    if (!p->skin)
        return 0;
    if (!p->paused)
        p->time += dt;
    float t = p->clip >= 0 ? furrt_clip_time(p->view, (uint32_t)p->clip, (float)p->time,
                                             FURRT_CLIP_LOOP)
                           : 0.0f;
    if (furrt_clip_skinning(p->view, p->clip, t, FURRT_CLIP_LOOP, p->local, p->world,
                            p->matrices) != FURRT_CLIP_OK) {
        fprintf(stderr, "furview: cannot sample clip %d\n", p->clip);
        return -1;
    }
    furrt_error err;
    if (furrt_skin_update(p->rt, p->skin, p->matrices, p->view->joint_count, &err)) {
        fprintf(stderr, "furview: %s\n", err.message);
        return -1;
    }
    return 0;
}

void view_player_close(view_player *p)
{
    furrt_skin_destroy(p->rt, p->skin);
    fur_close(p->file);
    free(p->local);
    free(p->world);
    free(p->matrices);
    free(p->frame_points);
    memset(p, 0, sizeof *p);
}
