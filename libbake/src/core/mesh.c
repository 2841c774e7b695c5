/* mesh.c — the bake_mesh allocation tree, result names, errors. */
#include "bake/mesh.h"
#include "core.h"
#include "fur/message.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef FURBAKE_VERSION
#define FURBAKE_VERSION "0.0.0"
#endif

const char *bake_version(void) { return FURBAKE_VERSION; }

const char *bake_result_name(bake_result r)
{
    static const char *const names[BAKE_RESULT_COUNT_] = {
        "ok", "io", "format", "data", "unsupported", "empty", "nomem", "argument", "internal",
        "validation",
    };
    return (unsigned)r < BAKE_RESULT_COUNT_ ? names[r] : "unknown";
}

bake_result bake__error_set(bake_error *err, bake_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        fur_message_vformat(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

bake_result bake_mesh_set_string(char **dst, const char *s)
{
    size_t n = strlen(s ? s : "");
    char *copy = bake__malloc(n + 1);
    if (!copy)
        return BAKE_ERR_NOMEM;
    memcpy(copy, s ? s : "", n + 1);
    bake_free(*dst);
    *dst = copy;
    return BAKE_OK;
}

bake_mesh *bake_mesh_create(const char *source, uint32_t vertex_count, uint32_t triangle_count,
                            unsigned flags, uint32_t uv_sets, uint32_t primitive_count,
                            uint32_t material_count, uint32_t image_count)
{
    if (vertex_count > BAKE_MAX_VERTICES || uv_sets > BAKE_MAX_UV_SETS ||
        triangle_count > UINT32_MAX / 3)
        return NULL;
    bake_mesh *m = bake__calloc(1, sizeof *m);
    if (!m)
        return NULL;
    int ok = bake_mesh_set_string(&m->source, source) == BAKE_OK;
    m->vertex_count = vertex_count;
    m->triangle_count = triangle_count;
    m->uv_set_count = uv_sets;
    m->primitive_count = primitive_count;
    m->material_count = material_count;
    m->image_count = image_count;
    ok = ok && (m->positions = bake__malloc(bake__mul_size(vertex_count, 3 * sizeof(float))));
    if (flags & BAKE_MESH_NORMALS)
        ok = ok && (m->normals = bake__malloc(bake__mul_size(vertex_count, 3 * sizeof(float))));
    if (flags & BAKE_MESH_TANGENTS)
        ok = ok && (m->tangents = bake__malloc(bake__mul_size(vertex_count, 4 * sizeof(float))));
    for (uint32_t s = 0; s < uv_sets; s++)
        ok = ok && (m->uv[s] = bake__malloc(bake__mul_size(vertex_count, 2 * sizeof(float))));
    ok = ok && (m->indices = bake__malloc(bake__mul_size(triangle_count, 3 * sizeof(uint32_t))));
    ok = ok && (m->triangle_primitive = bake__calloc(triangle_count, sizeof(uint32_t)));
    ok = ok && (m->primitives = bake__calloc(primitive_count, sizeof *m->primitives));
    ok = ok && (m->materials = bake__calloc(material_count, sizeof *m->materials));
    ok = ok && (m->images = bake__calloc(image_count, sizeof *m->images));
    for (uint32_t i = 0; ok && i < material_count; i++) {
        bake_material *mat = &m->materials[i];
        mat->base_color[0] = mat->base_color[1] = mat->base_color[2] = mat->base_color[3] = 1.0f;
        mat->base_color_image = -1;
        ok = bake_mesh_set_string(&mat->name, "") == BAKE_OK;
    }
    for (uint32_t i = 0; ok && i < primitive_count; i++) {
        m->primitives[i].mesh = m->primitives[i].primitive = -1;
        m->primitives[i].node = m->primitives[i].material = -1;
    }
    for (uint32_t i = 0; ok && i < image_count; i++)
        ok = bake_mesh_set_string(&m->images[i].uri, "") == BAKE_OK &&
             bake_mesh_set_string(&m->images[i].name, "") == BAKE_OK;
    if (!ok) {
        bake_mesh_free(m);
        return NULL;
    }
    return m;
}

bake_result bake__mesh_add_file(bake_mesh *mesh, const char *path)
{
    for (uint32_t i = 0; i < mesh->file_count; i++)
        if (strcmp(mesh->files[i], path) == 0)
            return BAKE_OK;
    char **files = bake__realloc(mesh->files, (mesh->file_count + 1) * sizeof *files);
    if (!files)
        return BAKE_ERR_NOMEM;
    mesh->files = files;
    files[mesh->file_count] = NULL;
    if (bake_mesh_set_string(&files[mesh->file_count], path) != BAKE_OK)
        return BAKE_ERR_NOMEM;
    mesh->file_count++;
    return BAKE_OK;
}

void bake_mesh_set_image_pixels(bake_mesh *mesh, uint32_t i, uint32_t width, uint32_t height,
                                uint8_t *rgba)
{
    bake_image *img = &mesh->images[i];
    bake_free(img->rgba);
    img->width = width;
    img->height = height;
    img->rgba = rgba;
}

void bake__skin_free(bake_skin *s)
{
    if (!s)
        return;
    for (uint32_t i = 0; s->clips && i < s->clip_count; i++) {
        bake_anim_clip *c = &s->clips[i];
        bake_free(c->name);
        for (uint32_t k = 0; c->channels && k < c->channel_count; k++) {
            bake_free(c->channels[k].times);
            bake_free(c->channels[k].values);
        }
        bake_free(c->channels);
    }
    bake_free(s->clips);
    bake_free(s->joints);
    bake_free(s);
}

void bake_mesh_free(bake_mesh *m)
{
    if (!m)
        return;
    bake_free(m->source);
    bake_free(m->positions);
    bake_free(m->normals);
    bake_free(m->tangents);
    for (uint32_t s = 0; s < BAKE_MAX_UV_SETS; s++)
        bake_free(m->uv[s]);
    bake_free(m->joints);
    bake_free(m->weights);
    bake_free(m->comb);
    bake__skin_free(m->skin);
    bake_free(m->indices);
    bake_free(m->triangle_primitive);
    bake_free(m->primitives);
    if (m->materials)
        for (uint32_t i = 0; i < m->material_count; i++)
            bake_free(m->materials[i].name);
    bake_free(m->materials);
    if (m->images)
        for (uint32_t i = 0; i < m->image_count; i++) {
            bake_free(m->images[i].uri);
            bake_free(m->images[i].name);
            bake_free(m->images[i].rgba);
        }
    bake_free(m->images);
    for (uint32_t i = 0; i < m->file_count; i++)
        bake_free(m->files[i]);
    bake_free(m->files);
    bake_free(m);
}

double bake__mesh_diagonal(const bake_mesh *mesh)
{
    if (!mesh || !mesh->positions || mesh->vertex_count == 0)
        return 0.0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < mesh->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            double p = mesh->positions[3 * (size_t)v + k];
            lo[k] = p < lo[k] ? p : lo[k];
            hi[k] = p > hi[k] ? p : hi[k];
        }
    double d2 = 0;
    for (int k = 0; k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(d2);
}
