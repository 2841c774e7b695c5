/* fins.c — which fins a frame draws.
 *
 * A fin shows only near the silhouette, where its edge normal is within its fade width of
 * perpendicular to the view. The vertex shader drops the others, but on a software GL
 * (llvmpipe) even a dropped fin's 2S + 4 vertex-shader runs cost more than its share: a
 * 100k-triangle mesh has 150k fins, and running the fin shader for all of them costs more
 * than twenty shells. So the fins are grouped into clusters of FURRT_FIN_CLUSTER
 * consecutive records (the bake sorts fins by edge, i.e. by welded vertex: neighbours on
 * the surface), each with a bounding sphere of its edge midpoints and a cone of its edge
 * normals, computed once at load in the same pass that makes the fin records the shader
 * reads (the asset's 16-byte FINS entries with their face normals, length and UVs). Per frame the CPU tests
 * the clusters (a few thousand), and one glMultiDrawArrays draws the runs of clusters that
 * may hold a silhouette fin. The test is conservative: a cluster is skipped only when no fin
 * in it can have a non-zero weight (the fin vertex shader's own test, furrt.h). */
#include "furrt_internal.h"

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

static void v3_normalize_or(float v[3], const float fallback[3])
{
    float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 1e-12f) {
        v[0] /= l, v[1] /= l, v[2] /= l;
    } else {
        memcpy(v, fallback, 3 * sizeof(float));
    }
}

/* A bound on |edge normal . V| for a fin that the shader's test can keep (shaders.c,
 * fin_vs): t = |c0 + c1| / max(|c0 - c1|, m) < fade, with c0 + c1 = (n0 + n1) . V and
 * |c0 - c1| <= |n0 - n1|, gives |ne . V| < fade * max(|n0 - n1|, m) / |n0 + n1|. */
static float fin_dihedral(const furrt_fin_record *f)
{
    float d[3] = {f->n0[0] - f->n1[0], f->n0[1] - f->n1[1], f->n0[2] - f->n1[2]};
    float s[3] = {f->n0[0] + f->n1[0], f->n0[1] + f->n1[1], f->n0[2] + f->n1[2]};
    float l = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    float ls = sqrtf(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    l = l > FURRT_FIN_MIN_DIHEDRAL ? l : FURRT_FIN_MIN_DIHEDRAL;
    return ls > 1e-3f ? l / ls : 1e3f; /* a knife edge is always a silhouette */
}

/* FORMAT.md "FINS entries": the unit normal of face t, in double precision; a face of zero
 * area takes its corners' normals, and (0, 0, 1) when they cancel. */
static void face_normal(const fur_view *v, uint32_t t, float out[3])
{
    const uint32_t *ix = &v->triangles[3 * (size_t)t];
    const float *a = &v->positions[3 * (size_t)ix[0]], *b = &v->positions[3 * (size_t)ix[1]],
                *c = &v->positions[3 * (size_t)ix[2]];
    double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double e2[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0) || !isfinite(len)) {
        double s[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++)
                s[j] += v->normals[3 * (size_t)ix[k] + j];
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

void furrt__fin_record(const fur_view *v, uint32_t i, furrt_fin_record *r)
{
    const fur_fin *f = &v->fins[i];
    const fur_edge *e = &v->edges[f->edge];
    memset(r, 0, sizeof *r);
    r->face0 = e->f0;
    r->face1 = e->f1 != FUR_NO_FACE ? e->f1 : e->f0;
    r->va = f->va;
    r->vb = f->vb;
    r->flags = f->flags;
    face_normal(v, e->f0, r->n0);
    if (e->f1 != FUR_NO_FACE)
        face_normal(v, e->f1, r->n1);
    else
        memcpy(r->n1, r->n0, sizeof r->n1);
    const float *pa = &v->positions[3 * (size_t)f->va], *pb = &v->positions[3 * (size_t)f->vb];
    double d[3] = {(double)pb[0] - pa[0], (double)pb[1] - pa[1], (double)pb[2] - pa[2]};
    r->length = (float)sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    memcpy(r->uva, &v->fur_uv[2 * (size_t)f->va], sizeof r->uva);
    memcpy(r->uvb, &v->fur_uv[2 * (size_t)f->vb], sizeof r->uvb);
}

/* Fin records are made and uploaded this many at a time (a multiple of the cluster size). */
#define FIN_BLOCK (256u * FURRT_FIN_CLUSTER)

furrt_result furrt__build_fin_clusters(furrt *rt, furrt_asset *a, const fur_view *v)
{
    uint32_t nf = v->params->fin_count;
    uint32_t nc = (nf + FURRT_FIN_CLUSTER - 1) / FURRT_FIN_CLUSTER;
    a->cluster_count = nc;
    if (nc == 0)
        return FURRT_OK;
    a->clusters = furrt__alloc(&rt->allocator, sizeof *a->clusters * nc);
    a->run_first = furrt__alloc(&rt->allocator, sizeof *a->run_first * nc);
    a->run_count = furrt__alloc(&rt->allocator, sizeof *a->run_count * nc);
    const uint32_t block_fins = nf < FIN_BLOCK ? nf : FIN_BLOCK;
    furrt_fin_record *rec = furrt__alloc(&rt->allocator, sizeof *rec * block_fins);
    if (!a->clusters || !a->run_first || !a->run_count || !rec) {
        furrt__free(&rt->allocator, rec);
        return FURRT_ERR_NOMEM;
    }
    const float *P = v->positions;
    static const float up[3] = {0.0f, 0.0f, 1.0f};
    uint32_t block_first = 0;
    glBindBuffer(GL_TEXTURE_BUFFER, a->buffers[FURRT_BUF_FINS]);
    for (uint32_t c = 0; c < nc; c++) {
        furrt_fin_cluster *cl = &a->clusters[c];
        uint32_t f0 = c * FURRT_FIN_CLUSTER, f1 = f0 + FURRT_FIN_CLUSTER;
        f1 = f1 < nf ? f1 : nf;
        if (f0 % FIN_BLOCK == 0) {
            /* The next block of records: made, uploaded, then read by its clusters. */
            block_first = f0;
            uint32_t n = nf - f0 < FIN_BLOCK ? nf - f0 : FIN_BLOCK;
            for (uint32_t i = 0; i < n; i++)
                furrt__fin_record(v, f0 + i, &rec[i]);
            glBufferSubData(GL_TEXTURE_BUFFER, (GLintptr)(sizeof *rec * f0), (GLsizeiptr)(sizeof *rec * n), rec);
        }
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        float sum[3] = {0, 0, 0}, dmax = 0;
        for (uint32_t i = f0; i < f1; i++) {
            const furrt_fin_record *f = &rec[i - block_first];
            float ne[3] = {f->n0[0] + f->n1[0], f->n0[1] + f->n1[1], f->n0[2] + f->n1[2]};
            v3_normalize_or(ne, f->n0);
            for (int k = 0; k < 3; k++) {
                float m = 0.5f * (P[3 * f->va + k] + P[3 * f->vb + k]);
                lo[k] = m < lo[k] ? m : lo[k];
                hi[k] = m > hi[k] ? m : hi[k];
                sum[k] += ne[k];
            }
            float dh = fin_dihedral(f);
            dmax = dh > dmax ? dh : dmax;
        }
        float axis[3] = {sum[0], sum[1], sum[2]};
        v3_normalize_or(axis, up);
        float min_cos = 1.0f, r2 = 0.0f;
        for (int k = 0; k < 3; k++)
            cl->center[k] = 0.5f * (lo[k] + hi[k]);
        for (uint32_t i = f0; i < f1; i++) {
            const furrt_fin_record *f = &rec[i - block_first];
            float ne[3] = {f->n0[0] + f->n1[0], f->n0[1] + f->n1[1], f->n0[2] + f->n1[2]};
            v3_normalize_or(ne, f->n0);
            float cs = ne[0] * axis[0] + ne[1] * axis[1] + ne[2] * axis[2];
            min_cos = cs < min_cos ? cs : min_cos;
            float d2 = 0;
            for (int k = 0; k < 3; k++) {
                float m = 0.5f * (P[3 * f->va + k] + P[3 * f->vb + k]) - cl->center[k];
                d2 += m * m;
            }
            r2 = d2 > r2 ? d2 : r2;
        }
        memcpy(cl->axis, axis, sizeof cl->axis);
        /* Half-angle of the cone, a little wider for float rounding; a knife edge (ne = 0)
         * fell back to n0, which is a direction like any other. */
        cl->cone = acosf(min_cos < -1.0f ? -1.0f : min_cos > 1.0f ? 1.0f : min_cos) + 1e-3f;
        cl->radius = sqrtf(r2) * 1.0001f + 1e-6f;
        cl->dihedral = dmax;
    }
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    furrt__free(&rt->allocator, rec);
    return FURRT_OK;
}

uint32_t furrt__select_fins(const furrt_asset *a, const float model[16], const float eye_world[3],
                            const float toward_viewer[3], int ortho, float fade, GLsizei per_fin,
                            uint32_t *runs)
{
    /* Work in object space: the silhouette condition n . (eye - p) = 0 holds there too
     * (normals go by the inverse transpose). Non-uniform scale changes |n . V|, so the fade
     * width is widened by the scale's anisotropy to stay conservative. */
    mat4 m, inv;
    memcpy(m, model, sizeof m);
    glm_mat4_inv(m, inv);
    float smin = INFINITY, smax = 0;
    for (int i = 0; i < 3; i++) {
        float l = glm_vec3_norm(m[i]);
        smin = l < smin ? l : smin;
        smax = l > smax ? l : smax;
    }
    float aniso = smin > 0 ? smax / smin : 1e6f;
    vec4 e = {eye_world[0], eye_world[1], eye_world[2], 1.0f}, eo;
    vec4 dw = {toward_viewer[0], toward_viewer[1], toward_viewer[2], 0.0f}, dob;
    glm_mat4_mulv(inv, e, eo);
    glm_mat4_mulv(inv, dw, dob);
    glm_vec3_normalize(dob);

    uint32_t n = 0, fins = 0;
    const GLint per = per_fin;
    for (uint32_t c = 0; c < a->cluster_count; c++) {
        const furrt_fin_cluster *cl = &a->clusters[c];
        float V[3], beta = 0.0f;
        if (ortho) {
            memcpy(V, dob, sizeof V);
        } else {
            for (int k = 0; k < 3; k++)
                V[k] = eo[k] - cl->center[k];
            float d = sqrtf(V[0] * V[0] + V[1] * V[1] + V[2] * V[2]);
            if (d <= cl->radius) {
                beta = (float)GLM_PI; /* the eye is among the fins: anything goes */
            } else {
                for (int k = 0; k < 3; k++)
                    V[k] /= d;
                beta = asinf(cl->radius / d);
            }
        }
        int keep = 1;
        if (beta < (float)GLM_PI) {
            float w = fade * cl->dihedral * aniso;
            float band = asinf(w < 1.0f ? w : 1.0f) + cl->cone + beta;
            float cosv = cl->axis[0] * V[0] + cl->axis[1] * V[1] + cl->axis[2] * V[2];
            float theta = acosf(cosv < -1.0f ? -1.0f : cosv > 1.0f ? 1.0f : cosv);
            keep = fabsf(theta - 0.5f * (float)GLM_PI) <= band;
        }
        if (!keep)
            continue;
        uint32_t first = c * FURRT_FIN_CLUSTER;
        uint32_t count = a->info.fin_count - first;
        count = count < FURRT_FIN_CLUSTER ? count : FURRT_FIN_CLUSTER;
        fins += count;
        /* Neighbouring clusters join into one run: one strip, fewer draws. */
        if (n > 0 && a->run_first[n - 1] + a->run_count[n - 1] == (GLint)first * per) {
            a->run_count[n - 1] += (GLsizei)count * per;
        } else {
            a->run_first[n] = (GLint)first * per;
            a->run_count[n] = (GLsizei)count * per;
            n++;
        }
    }
    *runs = n;
    return fins;
}
