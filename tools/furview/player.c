#define _POSIX_C_SOURCE 200809L
/* player.c — furview's asset loading and clip playback: the formats reader reads and checks
 * the file once; the runtime uploads from it (furrt_asset_desc.asset), the framing reads its
 * vertices, and the loaded asset keeps a skinned asset's skin and clips, which the clip
 * sampler (furrt/clip.h) reads from it (furrt_asset_skeleton).
 * Per frame, view_player_pose() samples the chosen clip at the player's time (looping)
 * into the skin (furrt_skin_update), which the motion step and the draw then read. */
#include "view.h"

#include <stdlib.h>
#include <string.h>

/* The rest of view_player_open, with the file's view fv (for the framing: the drawn vertices). */
static int player_open(view_player *p, furrt *rt, const view_options *opt, furrt_asset **asset,
                       furrt_error *err, fur_asset *file)
{
    const fur_view *fv = fur_asset_view(file);
    /* uploaded from the reader's asset: the file is read and checked once */
    if (furrt_asset_load(rt, &(furrt_asset_desc){.asset = file}, asset, err))
        return -1;
    furrt_asset_info info;
    furrt_asset_get_info(*asset, &info);
    if (view_scale_check(opt, &info))
        return -2;
    if (info.joint_count == 0) {
        if (view_frame_collect(p, fv, opt, info.hair_length)) {
            fprintf(stderr, "furview: out of memory\n");
            return -1;
        }
        if (opt->clip) {
            fprintf(stderr, "furview: --clip: %s has no skin and no clips\n", opt->asset);
            return -2;
        }
        return 0;
    }
    /* the skin and clips the asset kept */
    p->view = furrt_asset_skeleton(*asset);
    if (!p->view) {
        fprintf(stderr, "furview: %s: the skin is missing\n", opt->asset);
        return -1;
    }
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
        if (view_frame_collect(p, fv, opt, info.hair_length)) {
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
    if (view_frame_collect(p, fv, opt, info.hair_length)) {
        fprintf(stderr, "furview: out of memory\n");
        return -1;
    }
    return 0;
}

int view_player_open(view_player *p, furrt *rt, const view_options *opt, furrt_asset **asset,
                     furrt_error *err)
{
    memset(p, 0, sizeof *p);
    p->clip = -1;
    p->rt = rt;
    memset(err, 0, sizeof *err);
    /* A regular file, read once and checked by the formats reader; the runtime uploads from
     * it, the framing reads its vertices; the clips stay with the loaded asset. */
    fur_asset *file = NULL;
    fur_error fe;
    memset(&fe, 0, sizeof fe);
    if (fur_open_file(opt->asset, &file, &fe) != FUR_OK) {
        view_log(NULL, FURRT_LOG_ERROR, FURRT_LOGID_ASSET_OPEN, fe.message);
        err->code = FURRT_ERR_ASSET;
        return -1;
    }
    int r = player_open(p, rt, opt, asset, err, file);
    fur_close(file);
    return r;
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
    free(p->local);
    free(p->world);
    free(p->matrices);
    free(p->frame_points);
    memset(p, 0, sizeof *p);
}
