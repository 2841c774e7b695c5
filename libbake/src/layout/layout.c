/* layout.c — bake__layout_build(): the steps in order (areas and usable UVs
 * here, then charts.c, flatten.c, pack.c); bake__layout_apply(): the fur UVs
 * onto the mesh as a new UV set, splitting vertices at the new seams.
 *
 * Not here: welding and adjacency (the caller's, as validation built them;
 * apply's split vertices join their sources' welded ids through
 * bake__weld_extend, so the welded topology and the fins do not change).
 */
#include "layout_internal.h"
#include "split.h"

#include <math.h>
#include <string.h>

static void areas(lay_ctx *c)
{
    const uint32_t *I = c->mesh->indices;
    const float *P = c->mesh->positions, *U = c->uv;
    double total = 0;
    for (uint32_t t = 0; t < c->T; t++) {
        c->world_area[t] = 0;
        c->degenerate[t] = 1;
        c->uv_ok[t] = 0;
        if (lay_skipped(c, t))
            continue;
        const uint32_t *i = &I[3 * (size_t)t];
        const bake__tri3 m = bake__tri3_measure(&P[3 * (size_t)i[0]], &P[3 * (size_t)i[1]], &P[3 * (size_t)i[2]]);
        const double *e1 = m.e1, *e2 = m.e2, twice = m.twice;
        c->world_area[t] = 0.5 * twice;
        total += 0.5 * twice;
        c->degenerate[t] = (uint8_t)m.degenerate;
        if (!U || c->degenerate[t])
            continue;
        const float *p = &U[2 * (size_t)i[0]], *q = &U[2 * (size_t)i[1]], *s = &U[2 * (size_t)i[2]];
        int finite = 1;
        for (int k = 0; k < 2; k++)
            finite &= isfinite(p[k]) && isfinite(q[k]) && isfinite(s[k]) && fabsf(p[k]) < 1e6f &&
                      fabsf(q[k]) < 1e6f && fabsf(s[k]) < 1e6f;
        if (!finite)
            continue;
        double o = bake__orient2(p[0], p[1], q[0], q[1], s[0], s[1]);
        double f1u = (double)q[0] - p[0], f1v = (double)q[1] - p[1];
        double f2u = (double)s[0] - p[0], f2v = (double)s[1] - p[1];
        double f3u = f2u - f1u, f3v = f2v - f1v;
        if (bake__degenerate(o, f1u * f1u + f1v * f1v, f2u * f2u + f2v * f2v, f3u * f3u + f3v * f3v))
            continue;
        /* the map from UV to the triangle's plane, J = E F^-1 (E: the 3D edges in a
         * frame of the plane, F: the UV edges); its singular values s1 >= s2 say how
         * much a UV circle is squashed on the surface */
        double l1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        double ex = (e2[0] * e1[0] + e2[1] * e1[1] + e2[2] * e1[2]) / l1, ey = twice / l1;
        double j00 = (l1 * f2v - ex * f1v) / o, j01 = (-l1 * f2u + ex * f1u) / o;
        double j10 = (-ey * f1v) / o, j11 = (ey * f1u) / o;
        double S = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11, D = fabs(j00 * j11 - j01 * j10);
        double disc = sqrt(fmax(S * S - 4 * D * D, 0));
        double s1 = sqrt(0.5 * (S + disc)), s2 = sqrt(fmax(0.5 * (S - disc), 0));
        c->uv_ok[t] = s2 > 0 && s1 <= LAY_UV_MAX_ANISO * s2;
    }
    c->total_world = total;
}

static void ctx_free(lay_ctx *c)
{
    bake_free(c->world_area);
    bake_free(c->degenerate);
    bake_free(c->uv_ok);
    bake_free(c->loc);
    bake_free(c->charts);
    bake_free(c->order);
    bake_free(c->seg);
    bake_free(c->seg_first);
}

bake_result bake__layout_build(const bake_mesh *mesh, const bake__weld *weld, const bake__edges *edges,
                              const bake__layout_desc *desc, bake__layout *out, bake_error *err)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (!mesh || !weld || !edges || !desc || !out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_layout_build: NULL argument");
    const char *src = mesh->source ? mesh->source : "(mesh)";
    const uint32_t T = mesh->triangle_count, V = mesh->vertex_count;
    if ((T && (!mesh->indices || !mesh->positions)) || T > UINT32_MAX / 3 || weld->vertex_count != V ||
        edges->triangle_count != T)
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "%s: layout: the weld (%u vertices) or edges (%u triangles) do not match "
                              "the mesh (%u vertices, %u triangles)",
                              src, weld->vertex_count, edges->triangle_count, V, T);
    for (uint32_t t = 0; t < T; t++)
        if (!(desc->skip && desc->skip[t]))
            for (int k = 0; k < 3; k++) {
                uint32_t v = mesh->indices[3 * (size_t)t + k];
                if (v >= V)
                    return bake__error_set(err, BAKE_ERR_DATA,
                                          "%s: layout: triangle %u: vertex index %u out of range (%u "
                                          "vertices) and not skipped",
                                          src, t, v, V);
                const float *p = &mesh->positions[3 * (size_t)v];
                if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
                    return bake__error_set(err, BAKE_ERR_DATA,
                                          "%s: layout: triangle %u: vertex %u has a non-finite position "
                                          "and the triangle is not skipped",
                                          src, t, v);
            }
    lay_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    lay_ctx *c = &ctx;
    c->mesh = mesh;
    c->weld = weld;
    c->edges = edges;
    c->uv = desc->uv;
    c->skip = desc->skip;
    c->T = T;
    c->texture_size = desc->texture_size ? desc->texture_size : 2048;
    c->gutter = desc->gutter_texels > 0 ? desc->gutter_texels : 4;
    if (!isfinite(c->gutter) || c->gutter > c->texture_size / 4.0)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: layout: gutter of %g texels at %u: too wide",
                              src, c->gutter, c->texture_size);
    const size_t T1 = T ? T : 1;
    c->world_area = bake__alloc_large(T1, sizeof *c->world_area);
    c->degenerate = bake__malloc(T1);
    c->uv_ok = bake__malloc(T1);
    c->loc = bake__alloc_large(6 * T1, sizeof *c->loc);
    c->order = bake__alloc_large(T1, sizeof *c->order);
    out->corner_uv = bake__alloc_large(6 * T1, sizeof *out->corner_uv);
    out->triangle_chart = bake__alloc_large(T1, sizeof *out->triangle_chart);
    bake_result r = BAKE_ERR_NOMEM;
    if (!c->world_area || !c->degenerate || !c->uv_ok || !c->loc || !c->order || !out->corner_uv ||
        !out->triangle_chart)
        goto fail;
    c->tri_chart = out->triangle_chart;
    areas(c);
    if (!(c->total_world > 0)) {
        r = BAKE_ERR_DATA;
        bake__error_set(err, r, "%s: layout: no triangle has area (nothing to lay out)", src);
        goto fail_set;
    }
    if ((r = lay_charts(c)) != BAKE_OK || (r = lay_merge(c)) != BAKE_OK || (r = lay_order(c)) != BAKE_OK || (r = lay_normalise(c)) != BAKE_OK ||
        (r = lay_outline(c)) != BAKE_OK)
        goto fail;
    memset(out->corner_uv, 0, 6 * T1 * sizeof *out->corner_uv);
    r = lay_pack(c, out->corner_uv, &out->scale);
    if (r == BAKE_ERR_DATA) {
        /* a parameter this mesh cannot take (README: exit 2): gutters this
         * wide leave no room for this many charts */
        r = BAKE_ERR_ARGUMENT;
        bake__error_set(err, r,
                       "%s: layout: %u charts do not fit in a %u texture with %g-texel gutters: "
                       "give a smaller --gutter (a triangle soup? weld it first)",
                       src, c->chart_count, c->texture_size, c->gutter);
        goto fail_set;
    }
    if (r != BAKE_OK)
        goto fail;
    out->triangle_count = T;
    out->chart_count = c->chart_count;
    out->charts_from_uv = c->charts_from_uv_count;
    out->charts_grown = c->chart_count - c->charts_from_uv_count;
    double eff = 0;
    for (uint32_t t = 0; t < T; t++) {
        if (c->tri_chart[t] == LAY_NONE)
            continue;
        const float *u = &out->corner_uv[6 * (size_t)t];
        eff += 0.5 * fabs(bake__orient2(u[0], u[1], u[2], u[3], u[4], u[5]));
    }
    out->efficiency = eff;
    ctx_free(c);
    return BAKE_OK;

fail:
    bake__error_set(err, r, "%s: layout: %s", src, r == BAKE_ERR_NOMEM ? "out of memory" : bake_result_name(r));
fail_set:
    ctx_free(c);
    bake__layout_free(out);
    return r;
}

void bake__layout_free(bake__layout *layout)
{
    if (!layout)
        return;
    bake_free(layout->corner_uv);
    bake_free(layout->triangle_chart);
    memset(layout, 0, sizeof *layout);
}

/* --- apply -------------------------------------------------------------- */

/* bake__split_corners' comparison: two corners got the same fur UV. */
static int same_uv(const void *ctx, uint32_t a, uint32_t b)
{
    const float *uv = ctx;
    return uv[2 * (size_t)a] == uv[2 * (size_t)b] && uv[2 * (size_t)a + 1] == uv[2 * (size_t)b + 1];
}

bake_result bake__layout_apply(bake_mesh *mesh, const bake__layout *layout, uint32_t *fur_uv_set,
                              uint32_t **split_src, uint32_t *split_count, bake_error *err)
{
    if (split_src)
        *split_src = NULL;
    if (split_count)
        *split_count = 0;
    if (!mesh || !layout || !fur_uv_set || !layout->corner_uv)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_layout_apply: NULL argument");
    const char *src = mesh->source ? mesh->source : "(mesh)";
    if (layout->triangle_count != mesh->triangle_count)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: layout of %u triangles applied to %u", src,
                              layout->triangle_count, mesh->triangle_count);
    if (mesh->uv_set_count >= BAKE_MAX_UV_SETS)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                              "%s: layout: the mesh has %u UV sets already, no room for the fur UVs", src,
                              mesh->uv_set_count);
    const uint32_t V = mesh->vertex_count, T = mesh->triangle_count;
    const size_t corners = 3 * (size_t)T;
    /* Each corner's key is the corner itself (its UV is corner_uv[2c]); skipped triangles
     * keep their vertices (split.h). */
    uint32_t *corner = bake__alloc_large(corners ? corners : 1, sizeof *corner);
    bake__split split = {0};
    float *fur = NULL;
    uint32_t *src_of = NULL;
    bake_result r = BAKE_ERR_NOMEM;
    if (!corner)
        goto fail;
    for (size_t ci = 0; ci < corners; ci++)
        corner[ci] = layout->triangle_chart[ci / 3] == LAY_NONE || mesh->indices[ci] >= V
                         ? BAKE_SPLIT_KEEP
                         : (uint32_t)ci;
    r = bake__split_corners(mesh->indices, corners, V, corner, same_uv, layout->corner_uv, &split);
    if (r != BAKE_OK)
        goto fail;
    r = BAKE_ERR_NOMEM;
    /* everything allocated before the mesh changes, so a failure leaves it as it was */
    const uint32_t NV = split.vertex_count;
    fur = bake__alloc_large(NV ? NV : 1, 2 * sizeof *fur);
    if (!fur)
        goto fail;
    if (NV > V) {
        src_of = bake__malloc(bake__mul_size(NV - V, sizeof *src_of));
        if (!src_of)
            goto fail;
        memcpy(src_of, split.src, (NV - V) * sizeof *src_of);
    }
    if (bake__mesh_append_copies(mesh, split.src, NV - V) != BAKE_OK)
        goto fail; /* the arrays are only larger: the mesh is still valid */
    for (uint32_t k = 0; k < NV; k++) {
        uint32_t key = split.vertex_key[k];
        fur[2 * (size_t)k] = key == BAKE_SPLIT_KEEP ? 0.0f : layout->corner_uv[2 * (size_t)key];
        fur[2 * (size_t)k + 1] = key == BAKE_SPLIT_KEEP ? 0.0f : layout->corner_uv[2 * (size_t)key + 1];
    }
    memcpy(mesh->indices, corner, corners * sizeof *corner);
    *fur_uv_set = mesh->uv_set_count;
    mesh->uv[mesh->uv_set_count++] = fur;
    if (split_src)
        *split_src = src_of;
    else
        bake_free(src_of);
    if (split_count)
        *split_count = NV - V;
    bake__split_free(&split);
    bake_free(corner);
    return BAKE_OK;

fail:
    bake__split_free(&split);
    bake_free(corner);
    bake_free(fur);
    bake_free(src_of);
    if (r == BAKE_ERR_DATA)
        return bake__error_set(err, r, "%s: layout: splitting the fur UV seams needs more than %u vertices",
                              src, BAKE_MAX_VERTICES);
    return bake__error_set(err, r, "%s: layout: out of memory (%u vertices, %u triangles)", src, V, T);
}
