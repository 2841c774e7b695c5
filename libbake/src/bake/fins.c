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

#include <math.h>
#include <string.h>

static void face_normal(const bake_mesh *m, uint32_t t, float out[3])
{
    const uint32_t *ix = &m->indices[3 * (size_t)t];
    const float *a = &m->positions[3 * (size_t)ix[0]], *b = &m->positions[3 * (size_t)ix[1]],
                *c = &m->positions[3 * (size_t)ix[2]];
    double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double e2[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0) || !isfinite(len)) {
        /* A degenerate face: its vertices' normals stand in. */
        double s[3] = {0, 0, 0};
        for (int k = 0; m->normals && k < 3; k++)
            for (int j = 0; j < 3; j++)
                s[j] += m->normals[3 * (size_t)ix[k] + j];
        len = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        if (!(len > 0) || !isfinite(len)) {
            out[0] = out[1] = 0.0f;
            out[2] = 1.0f;
            return;
        }
        memcpy(n, s, sizeof n);
    }
    for (int j = 0; j < 3; j++)
        out[j] = (float)(n[j] / len);
}

void bake_fins_count(const bake_edges *edges, int keep_nonmanifold, bake_fin_set *c)
{
    memset(c, 0, sizeof *c);
    c->edge_count = edges->edge_count;
    for (uint32_t e = 0; e < edges->edge_count; e++) {
        const uint32_t nf = bake_edge_faces(edges, e);
        c->boundary_edges += nf == 1;
        c->nonmanifold_edges += nf > 2;
    }
    c->fin_count = c->edge_count - (keep_nonmanifold ? 0 : c->nonmanifold_edges);
}

uint32_t bake_fins_emit(const bake_mesh *m, uint32_t uv_set, const bake_weld *weld,
                        const bake_edges *edges, int keep_nonmanifold, uint32_t first, uint32_t n,
                        fur_edge *edge_out, fur_fin *fin_out)
{
    const float *uv = m->uv[uv_set];
    uint32_t F = 0;
    for (uint32_t e = first; e < first + n; e++) {
        const uint32_t nf = bake_edge_faces(edges, e);
        const uint32_t h0 = edges->he[edges->first[e]];
        const uint32_t t0 = h0 / 3, t1 = nf >= 2 ? edges->he[edges->first[e] + 1] / 3 : FUR_NO_FACE;
        const uint32_t v0 = edges->verts[2 * e];
        if (edge_out)
            edge_out[e - first] = (fur_edge){v0, edges->verts[2 * e + 1], t0, t1};
        if (!fin_out || (nf > 2 && !keep_nonmanifold))
            continue;
        fur_fin *f = &fin_out[F++];
        memset(f, 0, sizeof *f);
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
        face_normal(m, t0, f->n0);
        if (t1 != FUR_NO_FACE)
            face_normal(m, t1, f->n1);
        else
            memcpy(f->n1, f->n0, sizeof f->n1);
        const float *pa = &m->positions[3 * (size_t)a], *pb = &m->positions[3 * (size_t)b];
        double d[3] = {(double)pb[0] - pa[0], (double)pb[1] - pa[1], (double)pb[2] - pa[2]};
        f->length = (float)sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        f->uva[0] = uv[2 * (size_t)a];
        f->uva[1] = uv[2 * (size_t)a + 1];
        f->uvb[0] = uv[2 * (size_t)b];
        f->uvb[1] = uv[2 * (size_t)b + 1];
    }
    return F;
}

bake_result bake_fins_build(const bake_mesh *m, uint32_t uv_set, const bake_weld *weld,
                            const bake_edges *edges, int keep_nonmanifold, bake_fin_set *out,
                            bake_error *err)
{
    bake_fins_count(edges, keep_nonmanifold, out);
    const uint32_t E = out->edge_count;
    out->edges = bake_alloc_large(E, sizeof *out->edges);
    out->fins = bake_alloc_large(E, sizeof *out->fins);
    if (!out->edges || !out->fins) {
        bake_fin_set_free(out);
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: fins: out of memory (%u edges)", m->source, E);
    }
    out->fin_count = bake_fins_emit(m, uv_set, weld, edges, keep_nonmanifold, 0, E, out->edges, out->fins);
    return BAKE_OK;
}

void bake_fin_set_free(bake_fin_set *s)
{
    bake_free(s->edges);
    bake_free(s->fins);
    memset(s, 0, sizeof *s);
}
