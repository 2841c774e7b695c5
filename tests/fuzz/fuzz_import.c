/* fuzz_import.c — libFuzzer target: bake_import_memory() on arbitrary bytes,
 * as one file kind (FUZZ_EXT, e.g. ".glb": the name's extension picks the
 * reader). No file is written or read: without a resolver every reference
 * (glTF buffers and images, OBJ mtllib) answers as missing. Any result is fine
 * except a crash, a hang or a sanitizer report; a mesh that imports is walked
 * whole. */
#include "bake/import.h"

#include <stdint.h>
#include <stdlib.h>

#ifndef FUZZ_EXT
#define FUZZ_EXT ".glb"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    bake_mesh *m = NULL;
    bake_error err;
    bake_import_desc desc = {0};
    if (bake_import_memory(data, size, "input" FUZZ_EXT, &desc, NULL, &m, &err) == BAKE_OK) {
        float acc = 0;
        for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
            acc += m->positions[3 * (uint64_t)m->indices[i]];
        for (uint32_t s = 0; s < m->uv_set_count; s++)
            acc += m->uv[s][2 * (uint64_t)(m->vertex_count - 1)];
        for (uint32_t i = 0; i < m->image_count; i++)
            if (m->images[i].rgba)
                acc += m->images[i].rgba[(uint64_t)m->images[i].width * m->images[i].height * 4 - 1];
        sink += acc;
        bake_mesh_free(m);
    }
    return 0;
}
