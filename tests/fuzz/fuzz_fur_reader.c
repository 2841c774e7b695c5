/* fuzz_fur_reader.c — libFuzzer target: the .fur reader on arbitrary bytes.
 * Whatever the input, the reader must return an error or an asset whose every
 * pointer is inside the input; touching all of it lets ASan prove that. */
#include "fur/fur.h"

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile uint32_t sink;

static void touch(const void *p, uint64_t n)
{
    const uint8_t *b = p;
    uint32_t acc = 0;
    for (uint64_t i = 0; b && i < n; i++)
        acc += b[i];
    sink += acc;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fur_asset *a = NULL;
    fur_error err;
    if (fur_open_memory(data, size, 0, "fuzz", &a, &err) != FUR_OK)
        return 0;
    const fur_view *v = fur_asset_view(a);
    const fur_params *p = v->params;
    touch(p, sizeof *p);
    touch(v->positions, 12ull * p->vertex_count);
    touch(v->normals, 12ull * p->vertex_count);
    touch(v->tangents, 16ull * p->vertex_count);
    touch(v->fur_uv, 8ull * p->vertex_count);
    if (v->mesh_uv)
        touch(v->mesh_uv, 8ull * p->vertex_count);
    touch(v->triangles, 12ull * p->triangle_count);
    touch(v->weld, 4ull * p->vertex_count);
    touch(v->edges, 16ull * p->edge_count);
    touch(v->fins, 16ull * p->fin_count);
    /* What the reader promises: indices in range, so following them stays inside. */
    for (uint64_t i = 0; i < 3ull * p->triangle_count; i++)
        touch(v->positions + 3ull * v->triangles[i], 12);
    for (uint64_t i = 0; i < p->fin_count; i++) {
        const fur_fin *f = &v->fins[i];
        const fur_edge *e = &v->edges[f->edge];
        touch(e, 16);
        touch(v->positions + 3ull * f->va, 12);
        touch(v->positions + 3ull * f->vb, 12);
        touch(v->fur_uv + 2ull * f->va, 8);
        touch(v->triangles + 3ull * e->f0, 12);
        if (e->f1 != FUR_NO_FACE)
            touch(v->triangles + 3ull * e->f1, 12);
    }
    for (uint32_t l = 0; l < v->hair.levels; l++)
        touch(v->hair.level_data[l], v->hair.level_size[l]);
    for (uint32_t l = 0; l < v->base.levels; l++)
        touch(v->base.level_data[l], v->base.level_size[l]);
    touch(v->meta, v->meta_size);
    /* Skinned assets: every joint index and every clip's keys inside. */
    if (v->joints) {
        touch(v->joints, sizeof(fur_joint) * (uint64_t)v->joint_count);
        touch(v->vertex_joints, 8ull * p->vertex_count);
        touch(v->vertex_weights, 16ull * p->vertex_count);
        for (uint64_t i = 0; i < 4ull * p->vertex_count; i++)
            touch(&v->joints[v->vertex_joints[i]], sizeof(fur_joint));
        for (uint32_t j = 0; j < v->joint_count; j++)
            if (v->joints[j].parent >= 0)
                touch(&v->joints[v->joints[j].parent], sizeof(fur_joint));
    }
    for (uint32_t c = 0; c < v->clip_count; c++) {
        const fur_clip *clip = &v->clips[c];
        touch(clip->name, clip->name_size);
        for (uint32_t k = 0; k < clip->channel_count; k++) {
            const fur_channel *ch = &clip->channels[k];
            const uint64_t nv = (uint64_t)ch->key_count * (ch->path == FUR_ANIM_ROTATION ? 4 : 3) *
                                (ch->interpolation == FUR_INTERP_CUBICSPLINE ? 3 : 1);
            touch(ch->times, 4ull * ch->key_count);
            touch(ch->values, 4 * nv);
            touch(&v->joints[ch->joint], sizeof(fur_joint));
        }
    }
    fur_close(a);
    return 0;
}
