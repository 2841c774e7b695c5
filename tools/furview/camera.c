/* camera.c — the orbit camera and the object's spin. */
#include "view.h"

#include <float.h>

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

void view_camera_fit(view_camera *cam, const furrt_asset_info *info, const view_player *p, float aspect)
{
    if (cam->distance <= 0.0f && p && view_camera_frame(cam, p->frame_points, p->frame_count, aspect) == 0)
        return;
    vec3 ext;
    for (int i = 0; i < 3; i++) {
        cam->target[i] = 0.5f * (info->bounds_min[i] + info->bounds_max[i]);
        ext[i] = info->bounds_max[i] - info->bounds_min[i];
    }
    if (cam->fov <= 0.0f)
        cam->fov = 35.0f;
    if (cam->distance <= 0.0f) {
        float r = 0.5f * glm_vec3_norm(ext) + info->hair_length;
        cam->distance = 1.15f * r / sinf(glm_rad(0.5f * cam->fov));
    }
}

void view_camera_matrices(const view_camera *cam, float aspect, float view[16], float proj[16])
{
    float yaw = glm_rad(cam->yaw), pitch = glm_rad(cam->pitch);
    vec3 target = {cam->target[0], cam->target[1], cam->target[2]};
    vec3 eye = {target[0] + cam->distance * cosf(pitch) * sinf(yaw),
                target[1] + cam->distance * sinf(pitch),
                target[2] + cam->distance * cosf(pitch) * cosf(yaw)};
    vec3 up = {0.0f, 1.0f, 0.0f};
    mat4 v, p;
    glm_lookat(eye, target, up, v);
    float near = cam->distance * 0.05f, far = cam->distance * 4.0f;
    glm_perspective(glm_rad(cam->fov), aspect, near, far, p);
    memcpy(view, v, sizeof v);
    memcpy(proj, p, sizeof p);
}

void view_spin_matrix(float degrees, float model[16])
{
    mat4 m;
    glm_rotate_make(m, glm_rad(degrees), (vec3){0.0f, 1.0f, 0.0f});
    memcpy(model, m, sizeof m);
}

void view_log(void *user, furrt_log_level level, furrt_log_id id, const char *message)
{
    const int *quiet = user;
    if (level == FURRT_LOG_INFO && (!quiet || *quiet))
        return;
    fprintf(stderr, "furview: %s [%s]: %s\n",
            level == FURRT_LOG_ERROR ? "error" : level == FURRT_LOG_WARNING ? "warning" : "info",
            furrt_log_id_name(id), message);
}

void view_model_matrix(const view_options *opt, float degrees, float model[16])
{
    view_spin_matrix(degrees, model);
    float s = opt->scale > 0.0f ? opt->scale : 1.0f;
    for (int i = 0; i < 12; i++)
        model[i] *= s;
}

void view_scaled_info(const view_options *opt, const furrt_asset *asset, furrt_asset_info *info)
{
    furrt_asset_get_info(asset, info);
    float s = opt->scale > 0.0f ? opt->scale : 1.0f;
    for (int i = 0; i < 3; i++) {
        info->bounds_min[i] *= s;
        info->bounds_max[i] *= s;
    }
    info->hair_length *= s;
}

int view_scale_check(const view_options *opt, const furrt_asset_info *info)
{
    const double s = opt->scale > 0.0f ? opt->scale : 1.0;
    const double L = (double)info->hair_length * s;
    double extent = 0.0;
    for (int i = 0; i < 3; i++)
        extent = fmax(extent, fmax(fabs((double)info->bounds_min[i]), fabs((double)info->bounds_max[i])) * s);
    if (L >= FLT_MIN && L <= FLT_MAX && extent <= FLT_MAX)
        return 0;
    fprintf(stderr,
            "furview: --scale %g: %s's hair length %g and extent %g become %g and %g world units, outside "
            "the float range the motion and the draw need (%g..%g)\n",
            s, opt->asset, (double)info->hair_length, extent / s, L, extent, (double)FLT_MIN, (double)FLT_MAX);
    return -1;
}
