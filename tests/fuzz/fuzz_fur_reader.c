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
    fur_close(a);
    return 0;
}
