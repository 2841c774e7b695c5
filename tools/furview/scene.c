/* scene.c — the setup the three front ends (window, headless, bench) share: the runtime, the
 * asset and its player, and the camera fitted to what is drawn. */
#include "view.h"

#include <string.h>

int view_scene_open(view_scene *s, const view_options *opt, int quiet, furrt_error *err)
{
    memset(s, 0, sizeof *s);
    s->quiet = quiet;
    if (furrt_create(&(furrt_desc){.logger = {.func = view_log, .user_data = &s->quiet}}, &s->rt, err))
        return EXIT_FAIL;
    int pr = view_player_open(&s->player, s->rt, opt, &s->asset, err);
    if (pr)
        return pr == -2 ? EXIT_USAGE : err->code == FURRT_ERR_ASSET ? EXIT_ASSET : EXIT_FAIL;
    view_scaled_info(opt, s->asset, &s->info);
    s->cam = opt->camera;
    view_camera_fit(&s->cam, &s->info, &s->player, (float)opt->width / (float)opt->height);
    return 0;
}

void view_scene_close(view_scene *s)
{
    view_player_close(&s->player);
    furrt_asset_destroy(s->rt, s->asset);
    furrt_destroy(s->rt);
    memset(s, 0, sizeof *s);
}
