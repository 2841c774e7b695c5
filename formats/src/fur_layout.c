/* fur_layout.c — the layouts of the chunks this version knows, once their checksums are proven:
 * sizes from PARM's counts, every index range, the vertex records and bounds (fur_vertex.c),
 * the fins against their edges, texture level tables, the groom and META (fur_json.c); and the
 * view pointed into them. */
#include "fur/fur.h"
#include "fur_internal.h"
#include "fur_json.h"
#include "fur_read_internal.h"
#include "fur_vertex.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static int is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

/* fur_read_internal.h */
fur_result fur__check_texture(const char *name, const char *tag, const uint8_t *d, uint64_t size,
                              uint32_t want_format, uint32_t alt_format, fur_texture *t, fur_error *err)
{
    if (size < 32)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %llu bytes, shorter than its 32-byte header",
                             name, tag, (unsigned long long)size);
    uint32_t w = fur_rd32(d), h = fur_rd32(d + 4), levels = fur_rd32(d + 8), format = fur_rd32(d + 12);
    if (!is_pow2(w) || !is_pow2(h) || w > FUR_MAX_TEXTURE_SIDE || h > FUR_MAX_TEXTURE_SIDE)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: size %ux%u is not a power of two up to %u",
                             name, tag, w, h, FUR_MAX_TEXTURE_SIDE);
    /* alt_format (0: none): the block-compressed format 2.3 allows in the chunk */
    if (format != want_format && (alt_format == 0 || format != alt_format)) {
        if (alt_format)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: format %u, expected %u or %u", name, tag,
                                 format, want_format, alt_format);
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: format %u, expected %u", name, tag,
                             format, want_format);
    }
    uint32_t max_levels = 1;
    for (uint32_t s = w > h ? w : h; s > 1; s >>= 1)
        max_levels++;
    if (levels < 1 || levels > max_levels)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %u mip levels, expected 1..%u", name,
                             tag, levels, max_levels);
    for (int i = 16; i < 32; i++)
        if (d[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: reserved header bytes not zero",
                                 name, tag);
    if (size < 32 + 16ull * levels)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: level table past the chunk's end",
                             name, tag);
    t->width = w;
    t->height = h;
    t->levels = levels;
    t->format = format;
    uint32_t lw = w, lh = h;
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t off = fur_rd64(d + 32 + 16 * l), sz = fur_rd64(d + 40 + 16 * l);
        uint64_t want = fur_texture_level_bytes(format, lw, lh);
        if (sz != want)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: level %u holds %llu bytes, %ux%u needs %llu",
                                 name, tag, l, (unsigned long long)sz, lw, lh, (unsigned long long)want);
        if (off % 16 || off < 32 + 16ull * levels || off > size || sz > size - off)
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk %s: level %u at offset %llu is misaligned or past the chunk's end",
                                 name, tag, l, (unsigned long long)off);
        t->level_data[l] = d + off;
        t->level_size[l] = sz;
        lw = lw > 1 ? lw / 2 : 1;
        lh = lh > 1 ? lh / 2 : 1;
    }
    return FUR_OK;
}

/* 2.2: GROM and GSHP come together (FORMAT.md "Chunks added in version 2.2: the groom"): GROM an
 * RG8 texture of HAIR's level-0 size (or, 2.3, 1x1) with one level, GSHP 64 bytes with every field in range. */
static fur_result check_groom(fur_asset *a, const char *name, const fur_chunk_info *gr, const fur_chunk_info *gs,
                              fur_error *err)
{
    if (!gr && !gs)
        return FUR_OK;
    if (!gr || !gs)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s without %s: GROM and GSHP come together", name,
                             gr ? "GROM" : "GSHP", gr ? "GSHP" : "GROM");
    fur_view *v = &a->view;
    fur_texture t;
    memset(&t, 0, sizeof t);
    fur_result r = fur__check_texture(name, "GROM", a->bytes + gr->offset, gr->size, FUR_TEXTURE_RG8, 0, &t, err);
    if (r != FUR_OK)
        return r;
    /* 2.3: a groom the same everywhere may be one texel */
    const int full = t.width == v->hair.width && t.height == v->hair.height;
    if (!(full || (t.width == 1 && t.height == 1)) || t.levels != 1)
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk GROM: %ux%u with %u levels, expected HAIR's level-0 size %ux%u (or 1x1) "
                             "and 1 level",
                             name, t.width, t.height, t.levels, v->hair.width, v->hair.height);
    if (gs->size != sizeof(fur_shape))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: %llu bytes, expected %zu", name,
                             (unsigned long long)gs->size, sizeof(fur_shape));
    const fur_shape *s = (const fur_shape *)(const void *)(a->bytes + gs->offset);
    const float L = v->params->hair_length;
    const struct { const char *field; float x, lo, hi; } f[] = {
        {"clump_size", s->clump_size, 0.0f, INFINITY}, {"clump", s->clump, 0.0f, 1.0f},
        {"curl", s->curl, 0.0f, 16.0f}, {"curl_radius", s->curl_radius, 0.0f, L},
        {"undercoat_density", s->undercoat_density, 0.0f, INFINITY},
        {"undercoat_length", s->undercoat_length, 0.0f, 1.0f},
        {"uv_per_world", s->uv_per_world, 0.0f, INFINITY},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        if (!isfinite(f[i].x) || f[i].x < f[i].lo || f[i].x > f[i].hi)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: %s %g is not finite in %g..%g", name,
                                 f[i].field, (double)f[i].x, (double)f[i].lo, (double)f[i].hi);
    if (!(s->uv_per_world > 0.0f))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: uv_per_world %g is not > 0", name,
                             (double)s->uv_per_world);
    if ((s->undercoat_density > 0.0f) != (s->undercoat_length > 0.0f))
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk GSHP: undercoat_density %g and undercoat_length %g: both 0 or both > 0",
                             name, (double)s->undercoat_density, (double)s->undercoat_length);
    if (s->flags)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: unknown flags 0x%x", name, s->flags);
    for (size_t i = 0; i < sizeof s->reserved; i++)
        if (s->reserved[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk GSHP: reserved byte %zu is not zero", name,
                                 32 + i);
    v->groom = t;
    v->shape = s;
    return FUR_OK;
}

/* PARM's own fields (FORMAT.md "PARM"): counts, hair parameters, bounds, flags, reserved. */
static fur_result check_params(const char *name, const fur_params *p, fur_error *err)
{
    const uint64_t V = p->vertex_count, T = p->triangle_count, W = p->welded_count,
                   E = p->edge_count, F = p->fin_count;
    if (V < 3 || T < 1 || W < 1 || W > V || F > E || p->fin_segments < 1 ||
        p->fin_segments > FUR_MAX_FIN_SEGMENTS)
        return fur_set_error(err, FUR_ERR_LAYOUT,
                             "%s: chunk PARM: inconsistent counts (vertices %llu, triangles %llu, welded %llu, "
                             "edges %llu, fins %llu, fin segments %u)",
                             name, (unsigned long long)V, (unsigned long long)T, (unsigned long long)W,
                             (unsigned long long)E, (unsigned long long)F, p->fin_segments);
    /* FORMAT.md "PARM": hair_length, hair_radius and density positive, length_variation and
     * taper in 0..1, every one finite. */
    static const struct { size_t at; const char *field; int fraction; } hair[] = {
        {offsetof(fur_params, hair_length), "hair_length", 0},
        {offsetof(fur_params, hair_radius), "hair_radius", 0},
        {offsetof(fur_params, density), "density", 0},
        {offsetof(fur_params, length_variation), "length_variation", 1},
        {offsetof(fur_params, taper), "taper", 1},
    };
    for (size_t i = 0; i < sizeof hair / sizeof hair[0]; i++) {
        float x;
        memcpy(&x, (const uint8_t *)p + hair[i].at, sizeof x);
        if (hair[i].fraction ? !(x >= 0.0f && x <= 1.0f) : !(x > 0.0f && isfinite(x)))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: %s %g is not %s", name, hair[i].field,
                                 (double)x, hair[i].fraction ? "in 0..1" : "positive and finite");
    }
    for (int i = 0; i < 3; i++)
        if (!isfinite(p->bounds_min[i]) || !isfinite(p->bounds_max[i]) || p->bounds_min[i] > p->bounds_max[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: bounds are not finite or inverted", name);
    if (p->flags & ~(uint32_t)FUR_PARAMS_NONMANIFOLD_FINS)
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: unknown flags 0x%x", name, p->flags);
    for (size_t i = 0; i < sizeof p->reserved; i++)
        if (p->reserved[i])
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: reserved byte %zu is not zero", name,
                                 76 + i);
    return FUR_OK;
}

/* VPOS, VNRM, VTAN and VUVF against FORMAT.md, and PARM's bounds against VPOS: the
 * positions' exact min and max (the bake takes them from the same f32 values). A chunk
 * the checksum pass scanned and found right (*_ok) is not walked again. */
/* A lean open's blocks (fur_read_internal.h): vertices or fins checked at a time. */
#define LEAN_BLOCK 2048u

/* Lean: the first vertex at fault in a compact VNRM or VTAN (in: its snorm16 records), unpacked a
 * block at a time into scratch: with unpack_only the unpack's own fault (VTAN's w or zero), else
 * fur_vertex_fault's on the f32 layout, the same faults in the same order as on the whole array. */
static const char *compact_fault(uint32_t type, const int16_t *in, uint64_t V, int unpack_only, uint64_t *vertex)
{
    float buf[4 * LEAN_BLOCK];
    const uint64_t per = type == FUR_CHUNK_VNRM ? 2 : 4; /* snorm16 values a vertex */
    for (uint64_t b = 0; b < V; b += LEAN_BLOCK) {
        const uint64_t n = V - b < LEAN_BLOCK ? V - b : LEAN_BLOCK;
        uint64_t at = 0;
        const char *why = NULL;
        if (type == FUR_CHUNK_VNRM)
            fur_vnrm_unpack(in + per * b, n, buf);
        else
            why = fur_vtan_unpack(in + per * b, n, buf, &at);
        if (!why && !unpack_only)
            why = fur_vertex_fault(type, buf, n, &at);
        if (why) {
            *vertex = b + at;
            return why;
        }
    }
    return NULL;
}

static fur_result check_vertices(const char *name, const fur_view *v, uint64_t V, const fur__chunk_check *pos_check,
                                 int pos_ok, int nrm_ok, int tan_ok, int uvf_ok, int nrm_compact, int tan_compact,
                                 fur_error *err)
{
    /* compact: a lean open's VNRM / VTAN, still snorm16 (unpack_vertices) */
    const struct { uint32_t type; const float *d; int ok, compact; } chunk[] = {
        {FUR_CHUNK_VPOS, v->positions, pos_ok, 0}, {FUR_CHUNK_VNRM, v->normals, nrm_ok, nrm_compact},
        {FUR_CHUNK_VTAN, v->tangents, tan_ok, tan_compact},  {FUR_CHUNK_VUVF, v->fur_uv, uvf_ok, 0},
    };
    char tag[5];
    for (size_t i = 0; i < sizeof chunk / sizeof chunk[0]; i++) {
        uint64_t at = 0;
        const char *why = chunk[i].ok ? NULL
                        : chunk[i].compact ? compact_fault(chunk[i].type, (const int16_t *)(const void *)chunk[i].d,
                                                           V, 0, &at)
                                           : fur_vertex_fault(chunk[i].type, chunk[i].d, V, &at);
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: vertex %llu: %s", name,
                                 fur_fourcc_str(chunk[i].type, tag), (unsigned long long)at, why);
    }
    float lo[3], hi[3];
    if (pos_ok) {
        memcpy(lo, pos_check->lo, sizeof lo);
        memcpy(hi, pos_check->hi, sizeof hi);
    } else {
        for (int k = 0; k < 3; k++) {
            lo[k] = INFINITY;
            hi[k] = -INFINITY;
        }
        fur_vpos_block(v->positions, V, lo, hi);
    }
    const float *bmin = v->params->bounds_min, *bmax = v->params->bounds_max;
    for (int k = 0; k < 3; k++)
        if (bmin[k] != lo[k] || bmax[k] != hi[k])
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk PARM: bounds (%g %g %g) .. (%g %g %g) are not VPOS's min and max "
                                 "(%g %g %g) .. (%g %g %g)",
                                 name, (double)bmin[0], (double)bmin[1], (double)bmin[2], (double)bmax[0],
                                 (double)bmax[1], (double)bmax[2], (double)lo[0], (double)lo[1], (double)lo[2],
                                 (double)hi[0], (double)hi[1], (double)hi[2]);
    return FUR_OK;
}

/* 2.3: compact VNRM and VTAN (FORMAT.md "Compact vertex chunks") unpacked into arrays the asset
 * owns, which the view then points at; the checks below see the f32 layouts. */
static fur_result unpack_vertices(fur_asset *a, const char *name, uint64_t V, int nrm, int tan, int tan_scanned_ok,
                                  fur_error *err)
{
    fur_view *v = &a->view;
    if (a->lean) {
        /* kept as they are: the unpack's own faults now (unless the checksum pass found none),
         * the f32 checks in check_vertices */
        uint64_t at = 0;
        const char *why = tan && !tan_scanned_ok ? compact_fault(FUR_CHUNK_VTAN, (const int16_t *)(const void *)v->tangents, V, 1, &at)
                              : NULL;
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VTAN: vertex %llu: %s", name,
                                 (unsigned long long)at, why);
        return FUR_OK;
    }
    if (nrm) {
        a->normals = malloc(12 * (V ? V : 1));
        if (!a->normals)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk VNRM: out of memory", name);
        fur_vnrm_unpack((const int16_t *)(const void *)v->normals, V, a->normals);
        v->normals = a->normals;
    }
    if (tan) {
        a->tangents = malloc(16 * (V ? V : 1));
        if (!a->tangents)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk VTAN: out of memory", name);
        uint64_t at = 0;
        const char *why = fur_vtan_unpack((const int16_t *)(const void *)v->tangents, V, a->tangents, &at);
        if (why)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk VTAN: vertex %llu: %s", name,
                                 (unsigned long long)at, why);
        v->tangents = a->tangents;
    }
    return FUR_OK;
}

/* EDGE's order (FORMAT.md "EDGE": sorted by (v0, v1), each once): 0, or the error at the first
 * edge out of order. */
static fur_result check_edge_order(const fur_view *v, const char *name, uint64_t E, fur_error *err)
{
    for (uint64_t i = 1; i < E; i++) {
        const fur_edge *a0 = &v->edges[i - 1], *a1 = &v->edges[i];
        if (a1->v0 < a0->v0 || (a1->v0 == a0->v0 && a1->v1 <= a0->v1))
            return fur_set_error(err, FUR_ERR_LAYOUT,
                                 "%s: chunk EDGE: edge %llu (%u-%u) is not after edge %llu (%u-%u): edges must "
                                 "be sorted by (v0, v1), each once",
                                 name, (unsigned long long)i, a1->v0, a1->v1, (unsigned long long)(i - 1), a0->v0,
                                 a0->v1);
    }
    return FUR_OK;
}

/* A fin against the chunks its geometry comes from (FORMAT.md "FINS entries"): sorted by edge with
 * each edge at most once (prev: the fin before, NULL for the first), its vertices the edge's ends
 * (va at v0's) and corners of face f0, its flags what EDGE and PARM say. Indices are in range by
 * now. NULL, or why it is wrong. */
static const char *fin_fault(const fur_view *v, const fur_fin *f, const fur_fin *prev)
{
    const int nonmanifold_kept = (v->params->flags & FUR_PARAMS_NONMANIFOLD_FINS) != 0;
    const fur_edge *e = &v->edges[f->edge];
    const uint32_t *t = &v->triangles[3 * (uint64_t)e->f0];
    if (prev && f->edge <= prev->edge)
        return "not after the previous fin's edge (fins are sorted by edge, each edge at most once)";
    if (v->weld[f->va] != e->v0 || v->weld[f->vb] != e->v1)
        return "va and vb do not weld to the edge's v0 and v1";
    if ((t[0] != f->va && t[1] != f->va && t[2] != f->va) || (t[0] != f->vb && t[1] != f->vb && t[2] != f->vb))
        return "va and vb are not both corners of the edge's face f0";
    if ((f->flags & (FUR_FIN_BOUNDARY | FUR_FIN_NONMANIFOLD)) == (FUR_FIN_BOUNDARY | FUR_FIN_NONMANIFOLD))
        return "flagged both boundary (one face) and non-manifold (more than two)";
    if (((f->flags & FUR_FIN_BOUNDARY) != 0) != (e->f1 == FUR_NO_FACE))
        return e->f1 == FUR_NO_FACE ? "the edge has one face but the fin is not flagged boundary"
                                    : "flagged boundary but the edge has two faces";
    if ((f->flags & FUR_FIN_NONMANIFOLD) && !nonmanifold_kept)
        return "flagged non-manifold but PARM says fins on non-manifold edges are not kept";
    return NULL;
}

static fur_result fin_error(const char *name, uint64_t i, const fur_fin *f, const char *why, fur_error *err)
{
    return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: fin %llu (edge %u, vertices %u %u): %s", name,
                         (unsigned long long)i, f->edge, f->va, f->vb, why);
}

/* EDGE's order, then each fin (v->fins[0..F)). */
static fur_result check_edge_order_and_fins(const fur_view *v, const char *name, uint64_t E, uint64_t F,
                                            fur_error *err)
{
    fur_result r = check_edge_order(v, name, E, err);
    for (uint64_t i = 0; r == FUR_OK && i < F; i++) {
        const char *why = fin_fault(v, &v->fins[i], i ? &v->fins[i - 1] : NULL);
        if (why)
            r = fin_error(name, i, &v->fins[i], why, err);
    }
    return r;
}

static fur_result derive_error(const char *name, uint64_t at, const char *why, fur_error *err)
{
    return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: empty, and edge %llu has no fin: %s", name,
                         (unsigned long long)at, why);
}

/* Lean, an empty FINS (F == E): the fins derived a block at a time and checked as they come, with
 * the errors in the whole-array order: a fin that cannot be derived, EDGE's order, a fin at fault. */
static fur_result check_derived_fins_lean(const fur_view *v, const char *name, uint64_t E, fur_error *err)
{
    fur_fin buf[LEAN_BLOCK], prev = {0}, bad = {0};
    const char *bad_why = NULL;
    uint64_t bad_at = 0;
    for (uint64_t b = 0; b < E; b += LEAN_BLOCK) {
        const uint64_t n = E - b < LEAN_BLOCK ? E - b : LEAN_BLOCK;
        uint64_t at = 0;
        const char *why = fur_fins_derive(v->edges + b, n, v->triangles, v->weld, buf, &at);
        if (why)
            return derive_error(name, b + at, why, err);
        for (uint64_t j = 0; j < n && !bad_why; j++) {
            buf[j].edge = (uint32_t)(b + j); /* derived fin i is on edge i */
            why = fin_fault(v, &buf[j], b + j ? &prev : NULL);
            if (why) {
                bad_why = why;
                bad_at = b + j;
                bad = buf[j];
            }
            prev = buf[j];
        }
    }
    fur_result r = check_edge_order(v, name, E, err);
    if (r == FUR_OK && bad_why)
        r = fin_error(name, bad_at, &bad, bad_why, err);
    return r;
}

/* The layouts of the chunks of this version. */
fur_result fur__check_layouts(fur_asset *a, const char *name, const fur_chunk_info *by_known[],
                              const fur__chunk_check *by_known_check[], fur_error *err)
{
    char tag[5];
    for (size_t k = 0; k < FUR__KNOWN_COUNT; k++)
        if (fur__known[k].required && !by_known[k])
            return fur_set_error(err, FUR_ERR_MISSING, "%s: required chunk %s is missing", name,
                                 fur_fourcc_str(fur__known[k].type, tag));
#define DATA(k) (a->bytes + by_known[k]->offset)
#define SIZE(k) (by_known[k]->size)
    /* PARM first: the others' sizes follow from its counts. */
    const int kp = fur__known_index(FUR_CHUNK_PARM);
    if (SIZE(kp) != sizeof(fur_params))
        return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk PARM: %llu bytes, expected %zu", name,
                             (unsigned long long)SIZE(kp), sizeof(fur_params));
    const fur_params *p = (const fur_params *)DATA(kp);
    const uint64_t V = p->vertex_count, T = p->triangle_count, W = p->welded_count,
                   E = p->edge_count, F = p->fin_count;
    fur_result pr = check_params(name, p, err);
    if (pr != FUR_OK)
        return pr;

    static const struct { uint32_t type; uint64_t per; char count; } sized[] = {
        {FUR_CHUNK_VPOS, 12, 'V'}, {FUR_CHUNK_VNRM, 12, 'V'}, {FUR_CHUNK_VTAN, 16, 'V'},
        {FUR_CHUNK_VUVF, 8, 'V'},  {FUR_CHUNK_VUVM, 8, 'V'},  {FUR_CHUNK_TIDX, 12, 'T'},
        {FUR_CHUNK_WELD, 4, 'V'},  {FUR_CHUNK_EDGE, 16, 'E'}, {FUR_CHUNK_FINS, 16, 'F'},
        {FUR_CHUNK_VJNT, 8, 'V'},  {FUR_CHUNK_VWGT, 16, 'V'},
    };
    for (size_t i = 0; i < sizeof sized / sizeof sized[0]; i++) {
        int k = fur__known_index(sized[i].type);
        if (!by_known[k])
            continue;
        uint64_t n = sized[i].count == 'V' ? V : sized[i].count == 'T' ? T : sized[i].count == 'E' ? E : F;
        uint64_t want = n * sized[i].per; /* n < 2^32, per <= 16: no overflow */
        if (sized[i].type == FUR_CHUNK_FINS && SIZE(k) == 0 && F == E)
            continue; /* 2.3: every edge's fin, derived below */
        if ((sized[i].type == FUR_CHUNK_VNRM && SIZE(k) == 4 * V) || (sized[i].type == FUR_CHUNK_VTAN && SIZE(k) == 8 * V))
            continue; /* 2.3: compact, unpacked below */
        if (SIZE(k) != want)
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk %s: %llu bytes, %llu %s need %llu", name,
                                 fur_fourcc_str(sized[i].type, tag), (unsigned long long)SIZE(k),
                                 (unsigned long long)n,
                                 sized[i].count == 'T' ? "triangles" : sized[i].count == 'E' ? "edges"
                                 : sized[i].count == 'F' ? "fins" : "vertices",
                                 (unsigned long long)want);
    }

    fur_view *v = &a->view;
    v->params = p;
    v->positions = (const float *)DATA(fur__known_index(FUR_CHUNK_VPOS));
    v->normals = (const float *)DATA(fur__known_index(FUR_CHUNK_VNRM));
    v->tangents = (const float *)DATA(fur__known_index(FUR_CHUNK_VTAN));
    /* Index ranges and vertex records: done in the checksum pass; the loops below run only
     * when that pass could not scan a chunk or found something, to name the element. */
#define SCANNED_OK(t) (by_known_check[fur__known_index(t)] && by_known_check[fur__known_index(t)]->scanned && \
                       by_known_check[fur__known_index(t)]->scan_ok)
    fur_result ur = unpack_vertices(a, name, V, SIZE(fur__known_index(FUR_CHUNK_VNRM)) == 4 * V,
                                    SIZE(fur__known_index(FUR_CHUNK_VTAN)) == 8 * V, SCANNED_OK(FUR_CHUNK_VTAN), err);
    if (ur != FUR_OK)
        return ur;
    v->fur_uv = (const float *)DATA(fur__known_index(FUR_CHUNK_VUVF));
    int km = fur__known_index(FUR_CHUNK_VUVM);
    v->mesh_uv = by_known[km] ? (const float *)DATA(km) : NULL;
    v->triangles = (const uint32_t *)DATA(fur__known_index(FUR_CHUNK_TIDX));
    v->weld = (const uint32_t *)DATA(fur__known_index(FUR_CHUNK_WELD));
    v->edges = (const fur_edge *)DATA(fur__known_index(FUR_CHUNK_EDGE));
    v->fins = (const fur_fin *)DATA(fur__known_index(FUR_CHUNK_FINS));

    fur_result vr = check_vertices(name, v, V, by_known_check[fur__known_index(FUR_CHUNK_VPOS)],
                                   SCANNED_OK(FUR_CHUNK_VPOS), SCANNED_OK(FUR_CHUNK_VNRM),
                                   SCANNED_OK(FUR_CHUNK_VTAN), SCANNED_OK(FUR_CHUNK_VUVF),
                                   a->lean && SIZE(fur__known_index(FUR_CHUNK_VNRM)) == 4 * V,
                                   a->lean && SIZE(fur__known_index(FUR_CHUNK_VTAN)) == 8 * V, err);
    if (vr != FUR_OK)
        return vr;
    if (!SCANNED_OK(FUR_CHUNK_TIDX))
        for (uint64_t i = 0; i < 3 * T; i++)
            if (v->triangles[i] >= V)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk TIDX: triangle %llu: vertex %u of %llu",
                                     name, (unsigned long long)(i / 3), v->triangles[i], (unsigned long long)V);
    if (!SCANNED_OK(FUR_CHUNK_WELD))
        for (uint64_t i = 0; i < V; i++)
            if (v->weld[i] >= W)
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk WELD: vertex %llu: welded vertex %u of %llu",
                                     name, (unsigned long long)i, v->weld[i], (unsigned long long)W);
    if (!SCANNED_OK(FUR_CHUNK_EDGE))
        for (uint64_t i = 0; i < E; i++) {
            const fur_edge *e = &v->edges[i];
            if (e->v0 >= e->v1 || e->v1 >= W || e->f0 >= T || (e->f1 >= T && e->f1 != FUR_NO_FACE))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk EDGE: edge %llu (%u-%u, faces %u %u) out of range",
                                     name, (unsigned long long)i, e->v0, e->v1, e->f0, e->f1);
        }
    const int derived = F > 0 && SIZE(fur__known_index(FUR_CHUNK_FINS)) == 0;
    if (derived && a->lean) {
        v->fins = NULL; /* checked below a block at a time, not kept */
    } else if (derived) {
        a->fins = malloc(sizeof *a->fins * F);
        if (!a->fins)
            return fur_set_error(err, FUR_ERR_NOMEM, "%s: chunk FINS: out of memory deriving %llu fins", name,
                                 (unsigned long long)F);
        uint64_t at = 0;
        const char *why = fur_fins_derive(v->edges, E, v->triangles, v->weld, a->fins, &at);
        if (why)
            return derive_error(name, at, why, err);
        v->fins = a->fins;
    }
    if (!SCANNED_OK(FUR_CHUNK_FINS) && v->fins) /* derived fins are in range as they are made */
        for (uint64_t i = 0; i < F; i++) {
            const fur_fin *f = &v->fins[i];
            if (f->edge >= E || f->va >= V || f->vb >= V || (f->flags & ~3u))
                return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk FINS: fin %llu (edge %u, vertices %u %u) out of range",
                                     name, (unsigned long long)i, f->edge, f->va, f->vb);
        }
#undef SCANNED_OK
    fur_result fr = derived && a->lean ? check_derived_fins_lean(v, name, E, err)
                                       : check_edge_order_and_fins(v, name, E, F, err);
    if (fr != FUR_OK)
        return fr;
    int kh = fur__known_index(FUR_CHUNK_HAIR), kb = fur__known_index(FUR_CHUNK_BASE);
    fur_result r = fur__check_texture(name, "HAIR", DATA(kh), SIZE(kh), FUR_TEXTURE_RG8, FUR_TEXTURE_RGTC2, &v->hair, err);
    if (r == FUR_OK)
        r = fur__check_texture(name, "BASE", DATA(kb), SIZE(kb), FUR_TEXTURE_RGBA8, FUR_TEXTURE_BC1, &v->base, err);
    if (r != FUR_OK)
        return r;
    r = fur__check_skin(a, name, by_known[fur__known_index(FUR_CHUNK_VJNT)], by_known[fur__known_index(FUR_CHUNK_VWGT)],
                   by_known[fur__known_index(FUR_CHUNK_SKIN)], by_known[fur__known_index(FUR_CHUNK_ANIM)], V, err);
    if (r != FUR_OK)
        return r;
    r = check_groom(a, name, by_known[fur__known_index(FUR_CHUNK_GROM)], by_known[fur__known_index(FUR_CHUNK_GSHP)], err);
    if (r != FUR_OK)
        return r;
    int kt = fur__known_index(FUR_CHUNK_META);
    if (by_known[kt]) {
        if (!fur_meta_valid(DATA(kt), SIZE(kt)))
            return fur_set_error(err, FUR_ERR_LAYOUT, "%s: chunk META: not a UTF-8 JSON object", name);
        v->meta = (const char *)DATA(kt);
        v->meta_size = SIZE(kt);
    }
    if (a->lean) { /* checked, not held (fur_read_internal.h) */
        v->positions = v->normals = v->tangents = v->fur_uv = NULL;
        fur_texture *t[3] = {&v->hair, &v->base, &v->groom};
        for (int i = 0; i < 3; i++)
            memset(t[i]->level_data, 0, sizeof t[i]->level_data);
    }
#undef DATA
#undef SIZE
    return FUR_OK;
}
