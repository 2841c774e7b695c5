/* fuzz_import.c — libFuzzer target: bake_import() on arbitrary bytes, as one
 * file kind (FUZZ_EXT, e.g. ".glb"). The importers take paths (glTF resolves
 * buffers and images beside the file), so each input is written to a file
 * with that extension in a private temporary folder first (references that
 * escape it are refused by the importers). Any result is fine except a
 * crash, a hang or a sanitizer report; a mesh that imports is walked whole. */
#define _GNU_SOURCE
#include "bake/import.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef FUZZ_EXT
#define FUZZ_EXT ".glb"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

static char dir[64];

static void remove_dir(void)
{
    rmdir(dir);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/furbake-fuzz-XXXXXX");
        if (!mkdtemp(dir)) {
            dir[0] = 0;
            return 0;
        }
        atexit(remove_dir);
    }
    char path[128];
    snprintf(path, sizeof path, "%s/input-XXXXXX" FUZZ_EXT, dir);
    int fd = mkstemps(path, (int)strlen(FUZZ_EXT));
    if (fd < 0)
        return 0;
    size_t off = 0;
    while (off < size) {
        ssize_t k = write(fd, data + off, size - off);
        if (k <= 0)
            break;
        off += (size_t)k;
    }
    close(fd);
    bake_mesh *m = NULL;
    bake_error err;
    bake_import_desc desc = {0};
    if (bake_import(path, &desc, &m, &err) == BAKE_OK) {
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
    unlink(path);
    return 0;
}
