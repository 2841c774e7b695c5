/* data_checks.c — mesh.index_range, mesh.nonfinite and the triangles without
 * UVs of uv.missing: the data every other check relies on. Triangles with an
 * index out of range are excluded from all later checks; triangles on a
 * non-finite position from all geometric ones, on a non-finite UV of the
 * chosen set from the UV checks.
 *
 * A non-finite UV of the chosen set is "this vertex has no UV" (the glTF
 * importer writes NaN where a primitive lacks a TEXCOORD_n another has): its
 * triangles are counted under uv.missing, a UV finding, which a layout of the
 * bake's own fixes (--fur-uv auto), not under mesh.nonfinite, which nothing
 * fixes. Other UV sets are not read at all: this validation does not use them,
 * and the importer fills them with NaN for the same reason; the base colour
 * stage paints triangles whose material UVs are not finite with the factor. */
#include "validate_internal.h"

bake_result bv_check_indices(bv_ctx *c)
{
    const uint32_t *idx = c->mesh->indices;
    bake_report *r = c->r;
    bv_note *n = &c->note[BAKE_CHECK_INDEX_RANGE];
    uint64_t bad = 0;
    for (uint32_t t = 0; t < c->T; t++) {
        const uint32_t *i = &idx[3 * (size_t)t];
        if (i[0] < c->V && i[1] < c->V && i[2] < c->V)
            continue;
        bad++;
        c->skip_topo[t] = c->skip_uv[t] = BV_SKIP;
        r->triangle_flags[t] |= BAKE_TRI_BAD_INDEX;
        bake_example e = bv_example();
        e.triangle = t;
        e.other = i[0] >= c->V ? i[0] : i[1] >= c->V ? i[1] : i[2];
        e.value = (double)e.other;
        bv_add_example(&n->ex, &e);
    }
    r->bad_index_triangles = bad;
    if (bad)
        bv_note_set(c, BAKE_CHECK_INDEX_RANGE, bad, BAKE_SEVERITY_ERROR,
                    "%llu triangles use vertex indices >= the vertex count %u (excluded from "
                    "all other checks)",
                    (unsigned long long)bad, c->V);
    return BAKE_OK;
}

/* Per-vertex bits of bv_check_nonfinite. */
enum { NF_POS = 1, NF_NORMAL = 2, NF_TANGENT = 4, NF_UV = 8 /* the chosen set */ };
#define NF_DATA (NF_POS | NF_NORMAL | NF_TANGENT)

static uint64_t scan(const float *a, size_t dim, uint32_t V, uint8_t *mask, uint8_t bit)
{
    uint64_t n = 0;
    if (!a)
        return 0;
    for (uint32_t v = 0; v < V; v++) {
        const float *p = &a[dim * v];
        for (size_t k = 0; k < dim; k++)
            if (!isfinite(p[k])) {
                mask[v] |= bit;
                n++;
            }
    }
    return n;
}

/* The first non-finite value among the arrays bits name at vertex v. */
static float first_bad(const bv_ctx *c, uint32_t v, uint8_t bits)
{
    const bake_mesh *m = c->mesh;
    const float *arr[4] = {m->positions, m->normals, m->tangents, c->uv};
    const size_t dim[4] = {3, 3, 4, 2};
    for (int a = 0; a < 4; a++)
        if ((bits & (1u << a)) && arr[a])
            for (size_t k = 0; k < dim[a]; k++)
                if (!isfinite(arr[a][dim[a] * v + k]))
                    return arr[a][dim[a] * v + k];
    return NAN;
}

bake_result bv_check_nonfinite(bv_ctx *c)
{
    const bake_mesh *m = c->mesh;
    bake_report *r = c->r;
    bv_note *note = &c->note[BAKE_CHECK_NONFINITE];
    bv_note *uvnote = &c->note[BAKE_CHECK_UV_MISSING];
    uint8_t *mask = bake__calloc(c->V, 1);
    if (!mask)
        return BAKE_ERR_NOMEM;
    uint64_t npos = scan(m->positions, 3, c->V, mask, NF_POS);
    uint64_t nnor = scan(m->normals, 3, c->V, mask, NF_NORMAL);
    uint64_t ntan = scan(m->tangents, 4, c->V, mask, NF_TANGENT);
    uint64_t nuv = scan(c->uv, 2, c->V, mask, NF_UV);
    uint64_t total = npos + nnor + ntan;
    r->nonfinite_values = total;
    if (total == 0 && nuv == 0) {
        bake_free(mask);
        return BAKE_OK;
    }
    uint64_t tris = 0, verts = 0, no_uv = 0;
    for (uint32_t v = 0; v < c->V; v++)
        verts += (mask[v] & NF_DATA) != 0;
    const uint32_t *idx = m->indices;
    for (uint32_t t = 0; t < c->T; t++) {
        if (r->triangle_flags[t] & BAKE_TRI_BAD_INDEX)
            continue;
        const uint32_t *i = &idx[3 * (size_t)t];
        uint8_t b = mask[i[0]] | mask[i[1]] | mask[i[2]];
        if (!b)
            continue;
        r->triangle_flags[t] |= BAKE_TRI_NONFINITE;
        if (b & NF_POS)
            c->skip_topo[t] = c->skip_uv[t] = BV_SKIP;
        if (b & NF_UV) {
            c->skip_uv[t] = BV_SKIP;
            no_uv++;
            bake_example e = bv_example();
            e.triangle = t;
            e.other = (mask[i[0]] & NF_UV) ? i[0] : (mask[i[1]] & NF_UV) ? i[1] : i[2];
            e.value = first_bad(c, (uint32_t)e.other, NF_UV);
            bv_add_example(&uvnote->ex, &e);
        }
        if (!(b & NF_DATA))
            continue;
        tris++;
        bake_example e = bv_example();
        e.triangle = t;
        e.other = (mask[i[0]] & NF_DATA) ? i[0] : (mask[i[1]] & NF_DATA) ? i[1] : i[2];
        e.value = first_bad(c, (uint32_t)e.other, mask[e.other] & NF_DATA);
        bv_add_example(&note->ex, &e);
    }
    r->nonfinite_triangles = tris;
    r->no_uv_triangles = no_uv;
    if (no_uv)
        bv_note_set(c, BAKE_CHECK_UV_MISSING, no_uv, BAKE_SEVERITY_ERROR,
                    "%llu triangles have no UVs in set %u (their primitive has no TEXCOORD_%u, or "
                    "the values are not finite): the UV checks leave them out",
                    (unsigned long long)no_uv, c->d.uv_set, c->d.uv_set);
    if (total == 0) {
        bake_free(mask);
        return BAKE_OK;
    }
    if (tris == 0) /* only unreferenced vertices: show those */
        for (uint32_t v = 0; v < c->V; v++)
            if (mask[v] & NF_DATA) {
                bake_example e = bv_example();
                e.other = v;
                e.value = first_bad(c, v, mask[v] & NF_DATA);
                bv_add_example(&note->ex, &e);
            }
    bv_note_set(c, BAKE_CHECK_NONFINITE, total, BAKE_SEVERITY_ERROR,
                "%llu NaN/Inf values (positions %llu, normals %llu, tangents %llu) on %llu "
                "vertices, used by %llu triangles",
                (unsigned long long)total, (unsigned long long)npos, (unsigned long long)nnor,
                (unsigned long long)ntan, (unsigned long long)verts, (unsigned long long)tris);
    bake_free(mask);
    return BAKE_OK;
}
