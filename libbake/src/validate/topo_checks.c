/* topo_checks.c — the topology checks on the position-welded mesh:
 * topo.boundary_edges, topo.nonmanifold_edges, topo.nonmanifold_vertices,
 * topo.components (algorithms in weld.c and topology.c).
 *
 * Triangles with an index out of range or a non-finite position take no
 * part. Collapsed triangles (two corners welded together) have no edges and
 * no fans but do join components. Runs on its own thread beside the UV checks:
 * it reads only what the data checks wrote before it started and writes only
 * its own report fields, notes and seconds. */
#include "validate_internal.h"

#include <stdio.h>
#include <string.h>

/* The UV midpoint of half-edge h, for the overlay (when the triangle has UVs). */
static void edge_uv(const bv_ctx *c, uint32_t h, bake_example *e)
{
    uint32_t t = h / 3, k = h % 3;
    if (!c->uv || c->skip_uv[t])
        return;
    const uint32_t *i = &c->mesh->indices[3 * (size_t)t];
    const float *a = &c->uv[2 * (size_t)i[k]], *b = &c->uv[2 * (size_t)i[(k + 1) % 3]];
    e->u = 0.5 * ((double)a[0] + b[0]);
    e->v = 0.5 * ((double)a[1] + b[1]);
}

bake_result bv_topology(bv_ctx *c)
{
    bake_report *r = c->r;
    const uint32_t *idx = c->mesh->indices;
    double t0 = bv_now();
    bake__weld own_weld = {0};
    bake__edges own_edges = {0};
    uint32_t *fans = NULL, *comp = NULL, *comp_tris = NULL;
    bake_result res = BAKE_OK;
    const int given = c->topo && c->topo->weld.remap;
    if (given) {
        /* Built by the caller with the same rule; a different mask is our bug. */
        if (c->topo->weld.vertex_count != c->V || c->topo->edges.triangle_count != c->T ||
            c->topo->epsilon != c->d.weld_epsilon ||
            (c->T && memcmp(c->topo->skip, c->skip_topo, c->T) != 0))
            return BAKE_ERR_INTERNAL;
    } else {
        res = bake__weld_positions(c->pos, c->V, c->d.weld_epsilon, &own_weld);
        if (res != BAKE_OK)
            return res;
        double tw = bv_now();
        res = bake__edges_build(idx, c->T, &own_weld, c->skip_topo, &own_edges);
        if (res != BAKE_OK) {
            bake__weld_free(&own_weld);
            return res;
        }
        if (c->topo) {
            /* Handed out: the caller's stages reuse them (see bv_ctx.topo). */
            c->topo->skip = bake__malloc(c->T ? c->T : 1);
            if (!c->topo->skip) {
                bake__weld_free(&own_weld);
                bake__edges_free(&own_edges);
                return BAKE_ERR_NOMEM;
            }
            if (c->T)
                memcpy(c->topo->skip, c->skip_topo, c->T);
            c->topo->epsilon = c->d.weld_epsilon;
            c->topo->weld = own_weld;
            c->topo->edges = own_edges;
            c->topo->weld_seconds = tw - t0;
            c->topo->edges_seconds = bv_now() - tw;
            memset(&own_weld, 0, sizeof own_weld);
            memset(&own_edges, 0, sizeof own_edges);
        }
    }
    const bake__weld w = c->topo ? c->topo->weld : own_weld;
    const bake__edges E = c->topo ? c->topo->edges : own_edges;
    r->welded_vertices = w.welded_count;
    r->edges = E.edge_count;
    double t1 = bv_now();
    r->seconds[BAKE_CHECK_TOPO_BOUNDARY] = t1 - t0;

    uint64_t boundary = 0, nonmanifold = 0;
    for (uint32_t e = 0; e < E.edge_count; e++) {
        uint32_t f = bake__edge_faces(&E, e);
        if (f == 2)
            continue;
        bv_note *n = &c->note[f == 1 ? BAKE_CHECK_TOPO_BOUNDARY : BAKE_CHECK_TOPO_NONMANIFOLD_EDGE];
        if (f == 1)
            boundary++;
        else
            nonmanifold++;
        uint32_t h = E.he[E.first[e]];
        bake_example ex = bv_example();
        ex.triangle = h / 3;
        ex.other = idx[h];
        ex.value = f;
        edge_uv(c, h, &ex);
        bv_add_example(&n->ex, &ex);
    }
    r->boundary_edges = boundary;
    r->nonmanifold_edges = nonmanifold;
    const char *weld_rule = c->d.weld_epsilon > 0 ? "within the weld epsilon" : "bit-exactly";
    if (boundary)
        bv_note_set(c, BAKE_CHECK_TOPO_BOUNDARY, boundary, BAKE_SEVERITY_INFO,
                    "%llu of %llu edges have one triangle (holes or open borders; positions "
                    "welded %s)",
                    (unsigned long long)boundary, (unsigned long long)E.edge_count, weld_rule);
    if (nonmanifold)
        bv_note_set(c, BAKE_CHECK_TOPO_NONMANIFOLD_EDGE, nonmanifold, BAKE_SEVERITY_WARNING,
                    "%llu edges have more than two triangles (positions welded %s)",
                    (unsigned long long)nonmanifold, weld_rule);
    double t2 = bv_now();
    r->seconds[BAKE_CHECK_TOPO_NONMANIFOLD_EDGE] = t2 - t1;

    fans = bake__malloc(bake__mul_size(w.welded_count ? w.welded_count : 1, sizeof *fans));
    res = fans ? bake__vertex_fans(idx, &w, &E, fans) : BAKE_ERR_NOMEM;
    if (res != BAKE_OK)
        goto done;
    uint32_t nmv = 0;
    for (uint32_t v = 0; v < w.welded_count; v++)
        nmv += fans[v] > 1;
    r->nonmanifold_vertices = nmv;
    if (nmv) {
        bv_examples *ex = &c->note[BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX].ex;
        /* the first corners on such vertices, one example per vertex */
        for (uint32_t h = 0; h < 3 * c->T && ex->count < ex->cap && ex->count < nmv; h++) {
            if (E.he_edge[h] == BAKE_NO_EDGE)
                continue;
            uint32_t v = w.remap[idx[h]];
            if (fans[v] <= 1)
                continue;
            int seen = 0;
            for (uint32_t i = 0; i < ex->count && !seen; i++)
                seen = w.remap[ex->items[i].other] == v;
            if (seen)
                continue;
            bake_example e = bv_example();
            e.triangle = h / 3;
            e.other = idx[h];
            e.value = fans[v];
            if (c->uv && !c->skip_uv[h / 3]) {
                e.u = c->uv[2 * (size_t)idx[h]];
                e.v = c->uv[2 * (size_t)idx[h] + 1];
            }
            bv_add_example(ex, &e);
        }
        bv_note_set(c, BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX, nmv, BAKE_SEVERITY_WARNING,
                    "%u vertices join triangle fans that share no edge (bowties; positions "
                    "welded %s)",
                    nmv, weld_rule);
    }
    double t3 = bv_now();
    r->seconds[BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX] = t3 - t2;

    comp = bake__malloc(bake__mul_size(c->T ? c->T : 1, sizeof *comp));
    uint32_t ncomp = 0;
    res = comp ? bake__components(idx, c->T, &w, c->skip_topo, comp, &ncomp) : BAKE_ERR_NOMEM;
    if (res != BAKE_OK)
        goto done;
    r->components = ncomp;
    if (ncomp) {
        bv_examples *ex = &c->note[BAKE_CHECK_TOPO_COMPONENTS].ex;
        uint32_t k = ncomp < ex->cap ? ncomp : ex->cap;
        comp_tris = bake__calloc(k ? k : 1, sizeof *comp_tris);
        if (!comp_tris) {
            res = BAKE_ERR_NOMEM;
            goto done;
        }
        for (uint32_t t = 0; t < c->T; t++)
            if (comp[t] < k) {
                if (comp_tris[comp[t]]++ == 0) { /* components are numbered by first triangle */
                    bake_example e = bv_example();
                    e.triangle = t;
                    bv_add_example(ex, &e);
                }
            }
        for (uint32_t i = 0; i < ex->count; i++)
            ex->items[i].value = comp_tris[i];
        bv_note_set(c, BAKE_CHECK_TOPO_COMPONENTS, ncomp, BAKE_SEVERITY_INFO,
                    "%u connected components (positions welded %s; examples: first triangle, "
                    "triangle count)",
                    ncomp, weld_rule);
    }
    r->seconds[BAKE_CHECK_TOPO_COMPONENTS] = bv_now() - t3;
done:
    bake_free(fans);
    bake_free(comp);
    bake_free(comp_tris);
    bake__edges_free(&own_edges);
    bake__weld_free(&own_weld);
    return res;
}
