/* export_glb.c — bake_export_glb(): a bake_mesh as binary glTF 2.0.
 *
 * Layout (glTF 2.0 §4, GLB file format): 12-byte header, JSON chunk (space-padded), BIN
 * chunk (zero-padded). Each bake_primitive becomes a glTF primitive with its
 * own compacted vertices, so importing the file gives back the same vertices
 * and triangles in the same order (a UV set none of a primitive's vertices has,
 * all NaN, is not written for it: reimported, those vertices get NaN again).
 * Every accessor has its own tightly packed
 * bufferView; all elements are 4-byte types, so everything stays aligned.
 */
#define _POSIX_C_SOURCE 200809L /* getpid */
#include "bake/export.h"
#include "core.h"
#include "fur/fur.h"

#include <cJSON.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct group {
    int32_t material;
    uint32_t tri_count, vert_count;
    uint32_t *tris;   /* triangle indices into the mesh */
    uint32_t *verts;  /* used mesh vertices, ascending */
} group;

/* Whether some vertex of gr has a finite (u, v) in uv. */
static int any_finite_uv(const float *uv, const group *gr)
{
    for (uint32_t k = 0; k < gr->vert_count; k++)
        if (isfinite(uv[2 * (size_t)gr->verts[k]]) && isfinite(uv[2 * (size_t)gr->verts[k] + 1]))
            return 1;
    return 0;
}

typedef struct bin {
    uint8_t *data;
    size_t size, cap;
} bin;

static int bin_add(bin *b, const void *src, size_t n, size_t *offset)
{
    if (n > SIZE_MAX - b->size)
        return 0;
    if (b->size + n > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->size + n)
            cap = cap > SIZE_MAX / 2 ? SIZE_MAX : cap * 2;
        uint8_t *d = bake__realloc(b->data, cap);
        if (!d)
            return 0;
        b->data = d;
        b->cap = cap;
    }
    *offset = b->size;
    memcpy(b->data + b->size, src, n);
    b->size += n;
    return 1;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* Adds a bufferView + accessor for count elements of type ("VEC3", ...) and
 * componentType; returns the accessor index or -1. */
static int add_accessor(cJSON *views, cJSON *accessors, bin *b, const void *data, size_t bytes,
                        uint32_t count, const char *type, int component_type, int target)
{
    size_t off;
    if (!bin_add(b, data, bytes, &off))
        return -1;
    cJSON *v = cJSON_CreateObject();
    cJSON *a = cJSON_CreateObject();
    if (!v || !a) {
        cJSON_Delete(v);
        cJSON_Delete(a);
        return -1;
    }
    cJSON_AddItemToArray(views, v);
    cJSON_AddNumberToObject(v, "buffer", 0);
    cJSON_AddNumberToObject(v, "byteOffset", (double)off);
    cJSON_AddNumberToObject(v, "byteLength", (double)bytes);
    cJSON_AddNumberToObject(v, "target", target);
    cJSON_AddItemToArray(accessors, a);
    cJSON_AddNumberToObject(a, "bufferView", cJSON_GetArraySize(views) - 1);
    cJSON_AddNumberToObject(a, "componentType", component_type);
    cJSON_AddNumberToObject(a, "count", count);
    cJSON_AddStringToObject(a, "type", type);
    return cJSON_GetArraySize(accessors) - 1;
}

static void groups_free(group *g, uint32_t n)
{
    for (uint32_t i = 0; g && i < n; i++) {
        bake_free(g[i].tris);
        bake_free(g[i].verts);
    }
    bake_free(g);
}

/* Splits the triangles by primitive and lists each group's vertices. */
static bake_result make_groups(const bake_mesh *m, group **out, uint32_t *count, bake_error *err)
{
    const uint32_t n = m->primitive_count ? m->primitive_count : 1;
    group *g = bake__calloc(n, sizeof *g);
    uint32_t *stamp = bake__malloc(bake__mul_size(m->vertex_count, sizeof *stamp));
    if (!g || !stamp) {
        bake_free(g);
        bake_free(stamp);
        return bake__error_set(err, BAKE_ERR_NOMEM, "bake_export_glb: out of memory");
    }
    bake_result r = BAKE_OK;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        uint32_t p = m->primitive_count ? m->triangle_primitive[t] : 0;
        if (p >= n) {
            r = bake__error_set(err, BAKE_ERR_ARGUMENT,
                               "bake_export_glb: triangle %u names primitive %u of %u", t, p, n);
            goto fail;
        }
        g[p].tri_count++;
    }
    for (uint32_t p = 0; p < n; p++) {
        g[p].material = m->primitive_count ? m->primitives[p].material : -1;
        g[p].tris = bake__malloc(bake__mul_size(g[p].tri_count, sizeof *g[p].tris));
        g[p].verts = bake__malloc(bake__mul_size(bake__mul_size(g[p].tri_count, 3), sizeof(uint32_t)));
        if (!g[p].tris || !g[p].verts) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "bake_export_glb: out of memory");
            goto fail;
        }
        g[p].tri_count = 0;
    }
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        group *gr = &g[m->primitive_count ? m->triangle_primitive[t] : 0];
        gr->tris[gr->tri_count++] = t;
    }
    for (uint32_t v = 0; v < m->vertex_count; v++)
        stamp[v] = UINT32_MAX;
    for (uint32_t p = 0; p < n; p++) {
        for (uint32_t k = 0; k < g[p].tri_count; k++)
            for (int j = 0; j < 3; j++) {
                uint32_t v = m->indices[3 * (size_t)g[p].tris[k] + j];
                if (stamp[v] != p) {
                    stamp[v] = p;
                    g[p].verts[g[p].vert_count++] = v;
                }
            }
        /* Ascending, so a primitive that uses every vertex keeps their order. */
        qsort(g[p].verts, g[p].vert_count, sizeof(uint32_t), cmp_u32);
    }
    bake_free(stamp);
    *out = g;
    *count = n;
    return BAKE_OK;
fail:
    bake_free(stamp);
    groups_free(g, n);
    return r;
}

/* Gathers attribute values of the group's vertices (comps floats each). */
static float *gather(const float *src, uint32_t comps, const group *g)
{
    float *o = bake__malloc(bake__mul_size(g->vert_count, comps * sizeof(float)));
    if (o)
        for (uint32_t i = 0; i < g->vert_count; i++)
            memcpy(o + (size_t)i * comps, src + (size_t)g->verts[i] * comps, comps * sizeof(float));
    return o;
}

static int add_attribute(cJSON *attrs, const char *name, cJSON *views, cJSON *accessors, bin *b,
                         const float *src, uint32_t comps, const group *g, int bounds)
{
    static const char *const types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    float *vals = gather(src, comps, g);
    if (!vals)
        return 0;
    int ai = add_accessor(views, accessors, b, vals, (size_t)g->vert_count * comps * sizeof(float),
                          g->vert_count, types[comps], 5126, 34962 /* ARRAY_BUFFER */);
    if (ai >= 0 && bounds) {
        /* glTF 2.0 §3.7.2.1: POSITION accessors carry min and max. */
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        int seen[3] = {0, 0, 0};
        for (uint32_t i = 0; i < g->vert_count; i++)
            for (int j = 0; j < 3; j++) {
                float f = vals[3 * (size_t)i + j];
                if (!isfinite(f))
                    continue;
                if (!seen[j] || f < lo[j])
                    lo[j] = f;
                if (!seen[j] || f > hi[j])
                    hi[j] = f;
                seen[j] = 1;
            }
        cJSON *a = cJSON_GetArrayItem(accessors, ai);
        cJSON_AddItemToObject(a, "min", cJSON_CreateDoubleArray(lo, 3));
        cJSON_AddItemToObject(a, "max", cJSON_CreateDoubleArray(hi, 3));
    }
    bake_free(vals);
    if (ai < 0)
        return 0;
    cJSON_AddNumberToObject(attrs, name, ai);
    return 1;
}

static bake_result write_file(const char *path, const char *json, const bin *b, bake_error *err)
{
    const size_t jl = strlen(json), jpad = (jl + 3) & ~(size_t)3;
    const size_t bpad = (b->size + 3) & ~(size_t)3;
    const uint64_t total = 12 + 8 + (uint64_t)jpad + (b->size ? 8 + (uint64_t)bpad : 0);
    if (total > UINT32_MAX)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: mesh too large for GLB (4 GiB)",
                              path);
    fur_outfile *f = NULL;
    fur_error ferr = {0};
    fur_result fr = fur_outfile_open(path, &f, &ferr);
    uint32_t hdr[5] = {0x46546C67u, 2, (uint32_t)total, (uint32_t)jpad, 0x4E4F534Au};
    static const char spaces[4] = {' ', ' ', ' ', ' '};
    static const uint8_t zeros[4] = {0, 0, 0, 0};
    /* GLB is little-endian; so are the machines furbake builds for. */
    if (fr == FUR_OK)
        fr = fur_outfile_write(f, hdr, sizeof hdr, &ferr);
    if (fr == FUR_OK)
        fr = fur_outfile_write(f, json, jl, &ferr);
    if (fr == FUR_OK)
        fr = fur_outfile_write(f, spaces, jpad - jl, &ferr);
    if (fr == FUR_OK && b->size) {
        uint32_t ch[2] = {(uint32_t)bpad, 0x004E4942u};
        fr = fur_outfile_write(f, ch, sizeof ch, &ferr);
        if (fr == FUR_OK)
            fr = fur_outfile_write(f, b->data, b->size, &ferr);
        if (fr == FUR_OK)
            fr = fur_outfile_write(f, zeros, bpad - b->size, &ferr);
    }
    if (fr == FUR_OK)
        fr = fur_outfile_commit(f, &ferr); /* fsync, rename; frees */
    else
        fur_outfile_abort(f);
    if (fr != FUR_OK)
        return bake__error_set(err, fr == FUR_ERR_NOMEM ? BAKE_ERR_NOMEM : BAKE_ERR_IO, "%s", ferr.message);
    return BAKE_OK;
}

bake_result bake_export_glb(const bake_mesh *m, const char *path, bake_error *err)
{
    if (!m || !path || !m->positions || !m->indices || m->triangle_count == 0 ||
        m->uv_set_count > BAKE_MAX_UV_SETS)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_export_glb: no mesh or no triangles");
    for (uint64_t i = 0; i < 3ull * m->triangle_count; i++)
        if (m->indices[i] >= m->vertex_count)
            return bake__error_set(err, BAKE_ERR_ARGUMENT,
                                  "bake_export_glb: index %u out of range (%u vertices)",
                                  m->indices[i], m->vertex_count);
    group *g = NULL;
    uint32_t ng = 0;
    bake_result r = make_groups(m, &g, &ng, err);
    if (r != BAKE_OK)
        return r;

    bin b = {0};
    char *json = NULL;
    cJSON *root = cJSON_CreateObject();
    cJSON *asset = cJSON_AddObjectToObject(root, "asset");
    cJSON_AddStringToObject(asset, "version", "2.0");
    cJSON_AddStringToObject(asset, "generator", "furbake");
    cJSON_AddNumberToObject(root, "scene", 0);
    cJSON *scene = cJSON_CreateObject();
    cJSON_AddItemToArray(cJSON_AddArrayToObject(root, "scenes"), scene);
    cJSON_AddItemToArray(cJSON_AddArrayToObject(scene, "nodes"), cJSON_CreateNumber(0));
    cJSON *node = cJSON_CreateObject();
    cJSON_AddItemToArray(cJSON_AddArrayToObject(root, "nodes"), node);
    cJSON_AddNumberToObject(node, "mesh", 0);
    cJSON *mesh = cJSON_CreateObject();
    cJSON_AddItemToArray(cJSON_AddArrayToObject(root, "meshes"), mesh);
    cJSON *prims = cJSON_AddArrayToObject(mesh, "primitives");
    cJSON *accessors = cJSON_AddArrayToObject(root, "accessors");
    cJSON *views = cJSON_AddArrayToObject(root, "bufferViews");
    int ok = root && asset && scene && node && mesh && prims && accessors && views;

    for (uint32_t p = 0; ok && p < ng; p++) {
        const group *gr = &g[p];
        if (gr->tri_count == 0)
            continue; /* glTF accessors need count >= 1 */
        cJSON *prim = cJSON_CreateObject();
        ok = prim != NULL;
        if (!ok)
            break;
        cJSON_AddItemToArray(prims, prim);
        cJSON *attrs = cJSON_AddObjectToObject(prim, "attributes");
        ok = attrs && add_attribute(attrs, "POSITION", views, accessors, &b, m->positions, 3, gr, 1);
        if (ok && m->normals)
            ok = add_attribute(attrs, "NORMAL", views, accessors, &b, m->normals, 3, gr, 0);
        if (ok && m->tangents)
            ok = add_attribute(attrs, "TANGENT", views, accessors, &b, m->tangents, 4, gr, 0);
        for (uint32_t s = 0; ok && s < m->uv_set_count; s++) {
            /* A set none of the group's vertices has (NaN: the importer's "no UV")
             * is left out, and the ones after it (glTF reads leading sets), so the
             * file says "no TEXCOORD_n" instead of listing NaN. */
            if (!m->uv[s] || !any_finite_uv(m->uv[s], gr))
                break;
            char nm[24];
            snprintf(nm, sizeof nm, "TEXCOORD_%u", s);
            ok = m->uv[s] && add_attribute(attrs, nm, views, accessors, &b, m->uv[s], 2, gr, 0);
        }
        if (!ok)
            break;
        /* Indices renumbered into the group's vertices (verts is sorted). */
        uint32_t *idx = bake__malloc(bake__mul_size(gr->tri_count, 3 * sizeof(uint32_t)));
        ok = idx != NULL;
        for (uint32_t k = 0; ok && k < gr->tri_count; k++)
            for (int j = 0; j < 3; j++) {
                uint32_t v = m->indices[3 * (size_t)gr->tris[k] + j];
                const uint32_t *at = bsearch(&v, gr->verts, gr->vert_count, sizeof v, cmp_u32);
                idx[3 * (size_t)k + j] = (uint32_t)(at - gr->verts);
            }
        int ai = ok ? add_accessor(views, accessors, &b, idx,
                                   (size_t)gr->tri_count * 3 * sizeof(uint32_t), gr->tri_count * 3,
                                   "SCALAR", 5125, 34963 /* ELEMENT_ARRAY_BUFFER */)
                    : -1;
        bake_free(idx);
        ok = ai >= 0;
        if (!ok)
            break;
        cJSON_AddNumberToObject(prim, "indices", ai);
        cJSON_AddNumberToObject(prim, "mode", 4);
        if (gr->material >= 0 && (uint32_t)gr->material < m->material_count)
            cJSON_AddNumberToObject(prim, "material", gr->material);
    }
    if (ok && m->material_count) {
        cJSON *mats = cJSON_AddArrayToObject(root, "materials");
        for (uint32_t i = 0; ok && mats && i < m->material_count; i++) {
            const bake_material *bm = &m->materials[i];
            cJSON *mat = cJSON_CreateObject();
            ok = mat != NULL;
            if (!ok)
                break;
            cJSON_AddItemToArray(mats, mat);
            if (bm->name && bm->name[0])
                cJSON_AddStringToObject(mat, "name", bm->name);
            cJSON *pbr = cJSON_AddObjectToObject(mat, "pbrMetallicRoughness");
            double f[4];
            for (int k = 0; k < 4; k++)
                f[k] = isfinite(bm->base_color[k]) ? bm->base_color[k] : 1.0;
            ok = pbr && cJSON_AddItemToObject(pbr, "baseColorFactor", cJSON_CreateDoubleArray(f, 4));
        }
        ok = ok && mats;
    }
    if (ok) {
        cJSON *buf = cJSON_CreateObject();
        ok = buf != NULL;
        if (ok) {
            cJSON_AddItemToArray(cJSON_AddArrayToObject(root, "buffers"), buf);
            cJSON_AddNumberToObject(buf, "byteLength", (double)b.size);
            json = cJSON_PrintUnformatted(root);
            ok = json != NULL;
        }
    }
    if (!ok)
        r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", path);
    else
        r = write_file(path, json, &b, err);
    cJSON_free(json);
    cJSON_Delete(root);
    bake_free(b.data);
    groups_free(g, ng);
    return r;
}
