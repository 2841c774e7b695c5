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
#include "blocks_internal.h"

#include <string.h>

/* The asset's records are the block's (bake/blocks.h), byte for byte. */
_Static_assert(sizeof(fur_edge) == sizeof(bake_edge_record) && sizeof(fur_fin) == sizeof(bake_fin),
               "EDGE and FINS records as the blocks write them");
_Static_assert(FUR_NO_FACE == BAKE_ARRAYS_NO_FACE && (unsigned)FUR_FIN_BOUNDARY == (unsigned)BAKE_ARRAYS_FIN_BOUNDARY &&
               (unsigned)FUR_FIN_NONMANIFOLD == (unsigned)BAKE_ARRAYS_FIN_NONMANIFOLD, "the same face and flag values");

bake_result bake__fins_build(const bake_mesh *m, const bake__weld *weld, const bake__edges *edges,
                            int keep_nonmanifold, bake__fin_set *out, bake_error *err)
{
    memset(out, 0, sizeof *out);
    const uint32_t E = edges->edge_count;
    out->edge_count = E;
    out->edges = bake__alloc_large(E, sizeof *out->edges);
    out->fins = bake__alloc_large(bake_arrays_fins_bound(E), sizeof *out->fins);
    if (!out->edges || !out->fins) {
        bake__fin_set_free(out);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: fins: out of memory (%u edges)", m->source, E);
    }
    /* the public block (blocks/block_topology.c) over the mesh's arrays */
    const bake_arrays a = bake__arrays_of(m, 0);
    const bake_adjacency adj = {E, edges->verts, edges->first, edges->he, edges->he_edge};
    bake_fin_counts n;
    bake_result r = bake_arrays_fins(&a, weld->remap, &adj, keep_nonmanifold, (bake_edge_record *)out->edges,
                                     (bake_fin *)out->fins, &n, err);
    if (r != BAKE_OK) {
        bake__fin_set_free(out);
        return r;
    }
    out->fin_count = n.fins;
    out->boundary_edges = n.boundary_edges;
    out->nonmanifold_edges = n.nonmanifold_edges;
    return BAKE_OK;
}

void bake__fin_set_free(bake__fin_set *s)
{
    bake_free(s->edges);
    bake_free(s->fins);
    memset(s, 0, sizeof *s);
}

int bake__fins_derivable(const bake_mesh *m, const uint32_t *weld, const bake__fin_set *s)
{
    if (s->fin_count != s->edge_count || s->fin_count == 0)
        return 0;
    fur_fin *d = bake__alloc_large(s->fin_count, sizeof *d);
    if (!d)
        return 0; /* the full chunk then: nothing is lost but bytes */
    uint64_t at = 0;
    int same = fur_fins_derive(s->edges, s->edge_count, m->indices, weld, d, &at) == NULL &&
               memcmp(d, s->fins, sizeof *d * (size_t)s->fin_count) == 0;
    bake_free(d);
    return same;
}
