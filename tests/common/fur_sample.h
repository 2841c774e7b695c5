/* fur_sample.h — a small, valid .fur asset written with the formats/ writer,
 * for format, fuzz-seed and runtime tests (a tetrahedron with textures). */
#ifndef FURBAKE_FUR_SAMPLE_H
#define FURBAKE_FUR_SAMPLE_H

#include "fur/fur.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* FINS holds params.fin_count entries (at most 6) of fins[]. */
typedef struct fur_sample {
    fur_params params;
    float positions[4 * 3], normals[4 * 3], tangents[4 * 4], uv[4 * 2];
    uint32_t triangles[4 * 3], weld[4];
    fur_edge edges[6];
    fur_fin fins[6];
    uint8_t hair[8 * 8 * 2 + 4 * 4 * 2 + 2 * 2 * 2 + 2];
    uint8_t base[4 * 4 * 4 + 2 * 2 * 4 + 4];
    const char *meta;
} fur_sample;

static inline void fur_sample_init(fur_sample *s)
{
    memset(s, 0, sizeof *s);
    static const float P[12] = {1, 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1};
    static const uint32_t Tr[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    memcpy(s->positions, P, sizeof P);
    memcpy(s->triangles, Tr, sizeof Tr);
    for (int i = 0; i < 4; i++) {
        for (int k = 0; k < 3; k++)
            s->normals[3 * i + k] = P[3 * i + k] * 0.57735027f;
        s->tangents[4 * i + 0] = 1.0f;
        s->tangents[4 * i + 3] = 1.0f;
        s->uv[2 * i] = 0.25f * (float)i;
        s->uv[2 * i + 1] = 0.5f;
        s->weld[i] = (uint32_t)i;
    }
    static const uint32_t E[6][4] = {{0, 1, 0, 1}, {0, 2, 0, 2}, {0, 3, 1, 2},
                                     {1, 2, 0, 3}, {1, 3, 1, 3}, {2, 3, 2, 3}};
    for (int e = 0; e < 6; e++) {
        s->edges[e] = (fur_edge){E[e][0], E[e][1], E[e][2], E[e][3]};
        s->fins[e].edge = (uint32_t)e;
        s->fins[e].va = E[e][0];
        s->fins[e].vb = E[e][1]; /* a corner of face f0 each; two faces: no flags */
    }
    for (size_t i = 0; i < sizeof s->hair; i++)
        s->hair[i] = (uint8_t)(i * 37u);
    for (size_t i = 0; i < sizeof s->base; i++)
        s->base[i] = (uint8_t)(i * 11u + 3u);
    fur_params *p = &s->params;
    p->vertex_count = 4;
    p->triangle_count = 4;
    p->welded_count = 4;
    p->edge_count = 6;
    p->fin_count = 6;
    p->fin_segments = 4;
    p->hair_length = 0.2f;
    p->hair_radius = 0.01f;
    p->density = 1000.0f;
    p->taper = 0.5f;
    for (int k = 0; k < 3; k++) {
        p->bounds_min[k] = -1.0f;
        p->bounds_max[k] = 1.0f;
    }
    s->meta = "{\"tool\":\"test\"}";
}

/* Writes the sample to path; extra (may be NULL) is called before commit to add chunks.
 * skip: a chunk type to leave out (0 for none). */
static inline fur_result fur_sample_write(const fur_sample *s, const char *path, uint32_t skip,
                                          fur_result (*extra)(fur_writer *, void *), void *user)
{
    fur_writer *w = NULL;
    fur_error err;
    fur_result r = fur_writer_create(path, &w, &err);
    if (r != FUR_OK)
        return r;
    const uint8_t *hair_levels[3] = {s->hair, s->hair + 128, s->hair + 160};
    const uint8_t *base_levels[2] = {s->base, s->base + 64};
    uint64_t hs = fur_texture_encode(8, 8, 3, FUR_TEXTURE_RG8, hair_levels, NULL);
    uint64_t bs = fur_texture_encode(4, 4, 2, FUR_TEXTURE_RGBA8, base_levels, NULL);
    uint8_t *hair = malloc(hs), *base = malloc(bs);
    fur_texture_encode(8, 8, 3, FUR_TEXTURE_RG8, hair_levels, hair);
    fur_texture_encode(4, 4, 2, FUR_TEXTURE_RGBA8, base_levels, base);
    const struct { uint32_t type; const void *data; uint64_t size; } chunks[] = {
        {FUR_CHUNK_PARM, &s->params, sizeof s->params},
        {FUR_CHUNK_VPOS, s->positions, sizeof s->positions},
        {FUR_CHUNK_VNRM, s->normals, sizeof s->normals},
        {FUR_CHUNK_VTAN, s->tangents, sizeof s->tangents},
        {FUR_CHUNK_VUVF, s->uv, sizeof s->uv},
        {FUR_CHUNK_VUVM, s->uv, sizeof s->uv},
        {FUR_CHUNK_TIDX, s->triangles, sizeof s->triangles},
        {FUR_CHUNK_WELD, s->weld, sizeof s->weld},
        {FUR_CHUNK_EDGE, s->edges, sizeof s->edges},
        {FUR_CHUNK_FINS, s->fins, sizeof s->fins[0] * (s->params.fin_count < 6 ? s->params.fin_count : 6)},
        {FUR_CHUNK_HAIR, hair, hs},
        {FUR_CHUNK_BASE, base, bs},
        {FUR_CHUNK_META, s->meta, strlen(s->meta)},
    };
    for (size_t i = 0; r == FUR_OK && i < sizeof chunks / sizeof chunks[0]; i++) {
        if (chunks[i].type == skip)
            continue;
        int req = chunks[i].type != FUR_CHUNK_VUVM && chunks[i].type != FUR_CHUNK_META;
        r = fur_writer_add(w, chunks[i].type, req ? FUR_CHUNK_REQUIRED : 0, chunks[i].data,
                           chunks[i].size, &err);
    }
    if (r == FUR_OK && extra)
        r = extra(w, user);
    free(hair);
    free(base);
    if (r != FUR_OK) {
        fur_writer_abort(w);
        return r;
    }
    return fur_writer_commit(w, &err);
}

/* A skin for the sample (FORMAT.md "Skinning and clips"): 2 joints (1 a child of 0),
 * vertices 0-1 on joint 0, 2 on joint 1, 3 half on each; one clip "Wave" of 1 s
 * with a LINEAR rotation on joint 1 (2 keys) and a CUBICSPLINE translation on
 * joint 0 (2 keys). The chunks are bytes, for tests to break. ANIM offsets:
 * 0 clip count; clip header at 16 (name size, channel count, duration), name at 32;
 * channel 0 at 36 (joint, path, interpolation, key count), times at 52, values at 60;
 * channel 1 at 92, times at 108, values at 116; 188 bytes in all. */
typedef struct fur_sample_skin {
    uint16_t joints[16];
    float weights[16];
    uint8_t skin[16 + 2 * 176];
    uint8_t anim[188];
    int leave_out;              /* a chunk type not to write (0: none) */
} fur_sample_skin;

static inline void fur_sample_put32(uint8_t *d, size_t off, uint32_t v) { memcpy(d + off, &v, 4); }
static inline void fur_sample_putf(uint8_t *d, size_t off, float v) { memcpy(d + off, &v, 4); }

static inline void fur_sample_skin_init(fur_sample_skin *k)
{
    memset(k, 0, sizeof *k);
    static const uint16_t J[16] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    static const float W[16] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0};
    memcpy(k->joints, J, sizeof J);
    memcpy(k->weights, W, sizeof W);
    fur_sample_put32(k->skin, 0, 2);
    for (int j = 0; j < 2; j++) {
        fur_joint jt;
        memset(&jt, 0, sizeof jt);
        jt.parent = j == 0 ? FUR_NO_PARENT : 0;
        jt.translation[1] = j == 0 ? 0.0f : 1.0f;
        jt.rotation[3] = 1;
        jt.scale[0] = jt.scale[1] = jt.scale[2] = 1;
        for (int e = 0; e < 16; e += 5)
            jt.base[e] = jt.inverse_bind[e] = 1;
        jt.inverse_bind[13] = j == 0 ? 0.0f : -1.0f;
        memcpy(k->skin + 16 + 176 * j, &jt, sizeof jt);
    }
    uint8_t *a = k->anim;
    fur_sample_put32(a, 0, 1);
    fur_sample_put32(a, 16, 4);
    fur_sample_put32(a, 20, 2);
    fur_sample_putf(a, 24, 1.0f);
    memcpy(a + 32, "Wave", 4);
    const uint32_t c0[4] = {1, FUR_ANIM_ROTATION, FUR_INTERP_LINEAR, 2};
    const float t0[2] = {0, 1}, v0[8] = {0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f};
    memcpy(a + 36, c0, sizeof c0);
    memcpy(a + 52, t0, sizeof t0);
    memcpy(a + 60, v0, sizeof v0);
    const uint32_t c1[4] = {0, FUR_ANIM_TRANSLATION, FUR_INTERP_CUBICSPLINE, 2};
    const float t1[2] = {0, 0.5f};
    float v1[18] = {0};
    v1[3 + 0] = 0, v1[9 + 3 + 0] = 2; /* values (0,0,0) then (2,0,0); tangents 0 */
    memcpy(a + 92, c1, sizeof c1);
    memcpy(a + 108, t1, sizeof t1);
    memcpy(a + 116, v1, sizeof v1);
}

/* fur_sample_write's extra: writes VJNT, VWGT, SKIN and ANIM from user (a fur_sample_skin). */
static inline fur_result fur_sample_add_skin(fur_writer *w, void *user)
{
    const fur_sample_skin *k = (const fur_sample_skin *)user;
    const struct { uint32_t type; const void *data; uint64_t size; } c[] = {
        {FUR_CHUNK_VJNT, k->joints, sizeof k->joints},
        {FUR_CHUNK_VWGT, k->weights, sizeof k->weights},
        {FUR_CHUNK_SKIN, k->skin, sizeof k->skin},
        {FUR_CHUNK_ANIM, k->anim, sizeof k->anim},
    };
    fur_result r = FUR_OK;
    for (size_t i = 0; r == FUR_OK && i < sizeof c / sizeof c[0]; i++)
        if ((int)c[i].type != k->leave_out)
            r = fur_writer_add(w, c[i].type, 0, c[i].data, c[i].size, NULL);
    return r;
}

/* A groom for the sample (FORMAT.md "Chunks added in version 2.2"): GROM RG8 8x8 (HAIR's level-0
 * size), one level; GSHP with every field in range. Tests break the fields. */
typedef struct fur_sample_groom {
    uint32_t width, height, levels, format; /* GROM's texture header (8, 8, 1, RG8) */
    uint8_t grom[8 * 8 * 4 * 2];            /* room for an RGBA8 or a second level */
    fur_shape shape;
    uint64_t shape_size;                    /* bytes of GSHP written (64) */
    int leave_out;                          /* a chunk type not to write (0: none) */
} fur_sample_groom;

static inline void fur_sample_groom_init(fur_sample_groom *g)
{
    memset(g, 0, sizeof *g);
    g->width = g->height = 8;
    g->levels = 1;
    g->format = FUR_TEXTURE_RG8;
    for (size_t i = 0; i < sizeof g->grom; i++)
        g->grom[i] = (uint8_t)(128 + (int)(i % 7) - 3);
    g->shape.clump_size = 0.1f;
    g->shape.clump = 0.5f;
    g->shape.curl = 2.0f;
    g->shape.curl_radius = 0.02f;
    g->shape.undercoat_density = 2.0f;
    g->shape.undercoat_length = 0.5f;
    g->shape.uv_per_world = 0.25f;
    g->shape_size = sizeof g->shape;
}

/* fur_sample_write's extra: writes GROM and GSHP from user (a fur_sample_groom). */
static inline fur_result fur_sample_add_groom(fur_writer *w, void *user)
{
    const fur_sample_groom *g = (const fur_sample_groom *)user;
    const uint64_t bpp = g->format == FUR_TEXTURE_RG8 ? 2 : 4;
    const uint8_t *levels[2] = {g->grom, g->grom + (uint64_t)g->width * g->height * bpp};
    uint64_t n = fur_texture_encode(g->width, g->height, g->levels, g->format, levels, NULL);
    uint8_t *tex = malloc(n);
    if (!tex)
        return FUR_ERR_NOMEM;
    fur_texture_encode(g->width, g->height, g->levels, g->format, levels, tex);
    fur_result r = FUR_OK;
    if (g->leave_out != (int)FUR_CHUNK_GROM)
        r = fur_writer_add(w, FUR_CHUNK_GROM, 0, tex, n, NULL);
    free(tex);
    if (r == FUR_OK && g->leave_out != (int)FUR_CHUNK_GSHP)
        r = fur_writer_add(w, FUR_CHUNK_GSHP, 0, &g->shape, g->shape_size, NULL);
    return r;
}

/* Whether opening path is refused as FUR_ERR_LAYOUT with a message naming both name and
 * what; why (n bytes) says what happened instead when it is not. */
static inline int fur_sample_refused_as_layout(const char *path, const char *name, const char *what, char *why,
                                               size_t n)
{
    fur_asset *a = NULL;
    fur_error err = {0};
    fur_result r = fur_open_file(path, &a, &err);
    fur_close(a);
    int ok = r == FUR_ERR_LAYOUT && strstr(err.message, what) && strstr(err.message, name);
    if (!ok)
        snprintf(why, n, "%s: %s '%s', expected layout naming '%s'", name, fur_result_name(r), err.message, what);
    return ok;
}

#endif
