/* fins.c — edge adjacency records and fins (Lengyel et al. 2001, "Real-Time Fur
 * over Arbitrary Surfaces", section 4: a fin on every edge, faded by the angle
 * between the edge's faces and the view).
 *
 * Input: the welded edges of topology.c (sorted by welded vertex pair, their
 * half-edges in index order). Output: FORMAT.md's EDGE and FINS records. A fin
 * stands on every edge with one face (boundary) or two; edges with more faces
 * (non-manifold) keep their first two faces in EDGE and get a fin only when
 * asked, since no single pair of faces decides their silhouette.
 */
#include "bake_internal.h"

#include <string.h>

bake_result bake_fins_build(const bake_mesh *m, const bake_weld *weld, const bake_edges *edges,
                            int keep_nonmanifold, bake_fin_set *out, bake_error *err)
{
    memset(out, 0, sizeof *out);
    const uint32_t E = edges->edge_count;
    out->edge_count = E;
    out->edges = bake_alloc_large(E, sizeof *out->edges);
    out->fins = bake_alloc_large(E, sizeof *out->fins);
    if (!out->edges || !out->fins) {
        bake_fin_set_free(out);
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: fins: out of memory (%u edges)", m->source, E);
    }
    uint32_t F = 0;
    for (uint32_t e = 0; e < E; e++) {
        const uint32_t nf = bake_edge_faces(edges, e);
        out->boundary_edges += nf == 1;
        out->nonmanifold_edges += nf > 2;
        const uint32_t h0 = edges->he[edges->first[e]];
        const uint32_t t0 = h0 / 3, t1 = nf >= 2 ? edges->he[edges->first[e] + 1] / 3 : FUR_NO_FACE;
        const uint32_t v0 = edges->verts[2 * e];
        out->edges[e] = (fur_edge){v0, edges->verts[2 * e + 1], t0, t1};
        if (nf > 2 && !keep_nonmanifold)
            continue;
        fur_fin *f = &out->fins[F++];
        /* The edge's vertices as face t0 has them, v0's end first. */
        uint32_t a = m->indices[h0], b = m->indices[3 * t0 + (h0 % 3 + 1) % 3];
        if (weld->remap[a] != v0) {
            uint32_t s = a;
            a = b;
            b = s;
        }
        f->edge = e;
        f->va = a;
        f->vb = b;
        f->flags = nf == 1 ? FUR_FIN_BOUNDARY : nf > 2 ? FUR_FIN_NONMANIFOLD : 0;
        /* Its face normals, length and UVs are the reader's to derive (FORMAT.md "FINS entries"). */
    }
    out->fin_count = F;
    return BAKE_OK;
}

void bake_fin_set_free(bake_fin_set *s)
{
    bake_free(s->edges);
    bake_free(s->fins);
    memset(s, 0, sizeof *s);
}

int bake_fins_derivable(const bake_mesh *m, const uint32_t *weld, const bake_fin_set *s)
{
    if (s->fin_count != s->edge_count || s->fin_count == 0)
        return 0;
    fur_fin *d = bake_alloc_large(s->fin_count, sizeof *d);
    if (!d)
        return 0; /* the full chunk then: nothing is lost but bytes */
    uint64_t at = 0;
    int same = fur_fins_derive(s->edges, s->edge_count, m->indices, weld, d, &at) == NULL &&
               memcmp(d, s->fins, sizeof *d * (size_t)s->fin_count) == 0;
    bake_free(d);
    return same;
}
