/* data_checks.c — mesh.index_range and mesh.nonfinite: the data every other
 * check relies on. Triangles with an index out of range are excluded from all
 * later checks; triangles on a non-finite position from all geometric ones,
 * on a non-finite UV of the chosen set from the UV checks. */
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
enum { NF_POS = 1, NF_NORMAL = 2, NF_TANGENT = 4, NF_UV0 = 8 /* << set */ };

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

static float first_bad(const bake_mesh *m, uint32_t v, uint8_t bits)
{
    const float *arr[3 + BAKE_MAX_UV_SETS] = {m->positions, m->normals, m->tangents};
    const size_t dim[3 + BAKE_MAX_UV_SETS] = {3, 3, 4, 2, 2, 2, 2};
    for (uint32_t s = 0; s < BAKE_MAX_UV_SETS; s++)
        arr[3 + s] = s < m->uv_set_count ? m->uv[s] : NULL;
    for (int a = 0; a < 3 + BAKE_MAX_UV_SETS; a++)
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
    uint8_t *mask = bake_calloc(c->V, 1);
    if (!mask)
        return BAKE_ERR_NOMEM;
    uint64_t npos = scan(m->positions, 3, c->V, mask, NF_POS);
    uint64_t nnor = scan(m->normals, 3, c->V, mask, NF_NORMAL);
    uint64_t ntan = scan(m->tangents, 4, c->V, mask, NF_TANGENT);
    uint64_t nuv = 0;
    for (uint32_t s = 0; s < m->uv_set_count && s < BAKE_MAX_UV_SETS; s++)
        nuv += scan(m->uv[s], 2, c->V, mask, (uint8_t)(NF_UV0 << s));
    uint64_t total = npos + nnor + ntan + nuv;
    r->nonfinite_values = total;
    if (total == 0) {
        bake_free(mask);
        return BAKE_OK;
    }
    const uint8_t uv_bit = c->uv ? (uint8_t)(NF_UV0 << c->d.uv_set) : 0;
    uint64_t tris = 0, verts = 0;
    for (uint32_t v = 0; v < c->V; v++)
        verts += mask[v] != 0;
    const uint32_t *idx = m->indices;
    for (uint32_t t = 0; t < c->T; t++) {
        if (r->triangle_flags[t] & BAKE_TRI_BAD_INDEX)
            continue;
        const uint32_t *i = &idx[3 * (size_t)t];
        uint8_t b = mask[i[0]] | mask[i[1]] | mask[i[2]];
        if (!b)
            continue;
        tris++;
        r->triangle_flags[t] |= BAKE_TRI_NONFINITE;
        if (b & NF_POS)
            c->skip_topo[t] = c->skip_uv[t] = BV_SKIP;
        if (b & uv_bit)
            c->skip_uv[t] = BV_SKIP;
        bake_example e = bv_example();
        e.triangle = t;
        e.other = mask[i[0]] ? i[0] : mask[i[1]] ? i[1] : i[2];
        e.value = first_bad(m, (uint32_t)e.other, mask[e.other]);
        bv_add_example(&note->ex, &e);
    }
    if (tris == 0) /* only unreferenced vertices: show those */
        for (uint32_t v = 0; v < c->V; v++)
            if (mask[v]) {
                bake_example e = bv_example();
                e.other = v;
                e.value = first_bad(m, v, mask[v]);
                bv_add_example(&note->ex, &e);
            }
    r->nonfinite_triangles = tris;
    bv_note_set(c, BAKE_CHECK_NONFINITE, total, BAKE_SEVERITY_ERROR,
                "%llu NaN/Inf values (positions %llu, normals %llu, tangents %llu, UVs %llu) on "
                "%llu vertices, used by %llu triangles",
                (unsigned long long)total, (unsigned long long)npos, (unsigned long long)nnor,
                (unsigned long long)ntan, (unsigned long long)nuv, (unsigned long long)verts,
                (unsigned long long)tris);
    bake_free(mask);
    return BAKE_OK;
}
