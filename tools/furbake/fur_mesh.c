/* fur_mesh.c — a baked .fur asset as a bake_mesh, so that `furbake validate` checks
 * its fur UV layout with the very checks, report and overlay a mesh gets.
 *
 * What it does: recognises an asset by its magic bytes (FORMAT.md: 89 46 55 52 0D
 * 0A 1A 0A), whatever the file is called; opens it with the formats reader
 * (fur_open_file: every checksum, size and index range checked, so the bytes
 * below are trusted only after that); copies VPOS, VNRM, VTAN, TIDX into a
 * bake_mesh with VUVF as UV set 0 and, when present, VUVM (the mesh's own UVs)
 * as UV set 1: one primitive, no material.
 * What it does not: rebuild fins or textures; the asset's EDGE/WELD records are
 * not used: validation welds the positions itself, as for any mesh.
 */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "fur/fur.h"

#include <stdio.h>
#include <string.h>

static const unsigned char fur_magic[8] = {0x89, 'F', 'U', 'R', 0x0D, 0x0A, 0x1A, 0x0A};

int cli_is_fur_file(const char *path)
{
    if (cli_is_builtin(path))
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char head[8];
    size_t n = fread(head, 1, sizeof head, f);
    fclose(f);
    return n == sizeof head && memcmp(head, fur_magic, sizeof head) == 0;
}

bake_result cli_load_fur(const char *path, bake_mesh **out, bake_error *err)
{
    *out = NULL;
    fur_asset *a = NULL;
    fur_error ferr = {0};
    fur_result fr = fur_open_file(path, &a, &ferr);
    if (fr != FUR_OK)
    {
        const bake_result code = fr == FUR_ERR_IO ? BAKE_ERR_IO : fr == FUR_ERR_NOMEM ? BAKE_ERR_NOMEM
                                                                                  : BAKE_ERR_FORMAT;
        /* The reader's message names the file and the chunk or field at fault. */
        if (ferr.message[0])
            return cli_error(err, code, "%s (not a readable .fur asset: %s)", ferr.message, fur_result_name(fr));
        return cli_error(err, code, "%s: not a readable .fur asset: %s", path, fur_result_name(fr));
    }
    const fur_view *v = fur_asset_view(a);
    const uint32_t V = v->params->vertex_count, T = v->params->triangle_count;
    if (T == 0) {
        fur_close(a);
        return cli_error(err, BAKE_ERR_EMPTY, "%s: the asset holds no triangles", path);
    }
    const uint32_t uv_sets = v->mesh_uv ? 2 : 1;
    bake_mesh *m = bake_mesh_create(path, V, T, BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS, uv_sets, 1, 0, 0);
    if (!m) {
        fur_close(a);
        return cli_error(err, BAKE_ERR_NOMEM, "%s: out of memory", path);
    }
    memcpy(m->positions, v->positions, (size_t)V * 3 * sizeof(float));
    memcpy(m->normals, v->normals, (size_t)V * 3 * sizeof(float));
    memcpy(m->tangents, v->tangents, (size_t)V * 4 * sizeof(float));
    memcpy(m->uv[0], v->fur_uv, (size_t)V * 2 * sizeof(float));
    if (v->mesh_uv)
        memcpy(m->uv[1], v->mesh_uv, (size_t)V * 2 * sizeof(float));
    memcpy(m->indices, v->triangles, (size_t)T * 3 * sizeof(uint32_t));
    m->primitives[0] = (bake_primitive){-1, -1, -1, -1, 0, T};
    m->source_vertex_count = V;
    fur_close(a);
    *out = m;
    return BAKE_OK;
}
