/* groom.c — a groomed asset's GL side (FORMAT.md "Chunks added in version 2.2: the groom"):
 * the GROM texture and, per vertex, the fur-UV offsets of the unit tangent T and bitangent B,
 * with which the fins take a clump's UV pull to the surface (shells take the same map exactly
 * per triangle from screen derivatives, shell_fs), and the lean at every vertex: where it is
 * linear over the triangles (FURRT_SHAPE_LEAN_VERTEX), the shells trace back per vertex and
 * the fragments interpolate (shaders.c mesh_vs); where over some only, the shells are split
 * (split_shells, draw.c). */
#include "furrt_internal.h"

#include <math.h>
#include <string.h>

/* The lean at fur UV (u, v) as the shaders' fur_lean reads it (glsl_groom.c): GROM's level 0
 * filtered bilinearly (clamped to its edge), each byte b as (b - 128) / 127, a sine above
 * sin 85 degrees scaled back to it. */
static void lean_at(const uint8_t *g, uint32_t w, uint32_t h, double u, double v, double out[2])
{
    double x = u * w - 0.5, y = v * h - 0.5;
    double fx = floor(x), fy = floor(y);
    double ax = x - fx, ay = y - fy;
    long x0 = (long)fx, y0 = (long)fy, x1 = x0 + 1, y1 = y0 + 1;
    x0 = x0 < 0 ? 0 : x0 >= (long)w ? (long)w - 1 : x0;
    x1 = x1 < 0 ? 0 : x1 >= (long)w ? (long)w - 1 : x1;
    y0 = y0 < 0 ? 0 : y0 >= (long)h ? (long)h - 1 : y0;
    y1 = y1 < 0 ? 0 : y1 >= (long)h ? (long)h - 1 : y1;
    for (int c = 0; c < 2; c++) {
        double t00 = g[2 * ((size_t)y0 * w + (size_t)x0) + c], t10 = g[2 * ((size_t)y0 * w + (size_t)x1) + c];
        double t01 = g[2 * ((size_t)y1 * w + (size_t)x0) + c], t11 = g[2 * ((size_t)y1 * w + (size_t)x1) + c];
        double b = (1 - ay) * ((1 - ax) * t00 + ax * t10) + ay * ((1 - ax) * t01 + ax * t11);
        out[c] = (b - 128.0) / 127.0;
    }
    const double smax = 0.99619469809; /* sin 85 degrees */
    double m = out[0] * out[0] + out[1] * out[1];
    if (m > smax * smax) {
        out[0] *= smax / sqrt(m);
        out[1] *= smax / sqrt(m);
    }
}

/* The widest triangle (its fur-UV box, in GROM texels) whose lean is checked for linearity,
 * and the largest difference allowed between the lean interpolated from its corners and the
 * texture's: three GROM steps (1/127 each), a lean at most 1.4 degrees off, well within what
 * the shells' back-trace already takes (the lean at the fragment for the root's). Clumped,
 * the shells then also find the clump per vertex (glsl_groom.c fur_clump_vertex: exact where
 * a triangle holds at most two clumps), so no triangle may be wider than a third of a clump
 * cell either. */
enum { LEAN_MAX_TEXELS = 8, CLUMP_CELL_PARTS = 3 };
static const double LEAN_TOLERANCE = 3.0 / 127.0;

/* The lean at every vertex (2 floats each), and over which triangles it stands for the
 * texture's: pass[t] = 1 where the lean interpolated from t's corners stays within
 * LEAN_TOLERANCE of GROM's, sampled at least once per texel across it (triangles wider than
 * max_span texels are not checked: no). Returns how many pass. */
static uint32_t vertex_lean(const fur_view *v, float *lean, double max_span, uint8_t *pass)
{
    const fur_params *p = v->params;
    const uint8_t *g = v->groom.level_data[0];
    uint32_t w = v->groom.width, h = v->groom.height;
    const float *uv = v->fur_uv;
    for (uint32_t i = 0; i < p->vertex_count; i++) {
        double l[2];
        lean_at(g, w, h, uv[2 * (size_t)i], uv[2 * (size_t)i + 1], l);
        lean[2 * (size_t)i] = (float)l[0];
        lean[2 * (size_t)i + 1] = (float)l[1];
    }
    uint32_t passed = 0;
    for (uint32_t t = 0; t < p->triangle_count; t++) {
        const uint32_t *ix = v->triangles + 3 * (size_t)t;
        const float *u[3] = {uv + 2 * (size_t)ix[0], uv + 2 * (size_t)ix[1], uv + 2 * (size_t)ix[2]};
        pass[t] = 0;
        double lo[2] = {u[0][0], u[0][1]}, hi[2] = {u[0][0], u[0][1]};
        for (int c = 1; c < 3; c++)
            for (int k = 0; k < 2; k++) {
                lo[k] = fmin(lo[k], u[c][k]);
                hi[k] = fmax(hi[k], u[c][k]);
            }
        double span = fmax((hi[0] - lo[0]) * w, (hi[1] - lo[1]) * h);
        if (!(span <= max_span))
            continue;
        int n = (int)ceil(span) + 1; /* barycentric steps: at most a texel apart */
        int linear = 1;
        for (int a = 0; linear && a <= n; a++)
            for (int b = 0; linear && a + b <= n; b++) {
                double wa = (double)a / n, wb = (double)b / n, wc = 1.0 - wa - wb;
                double su = wa * u[0][0] + wb * u[1][0] + wc * u[2][0];
                double sv = wa * u[0][1] + wb * u[1][1] + wc * u[2][1];
                double ref[2];
                lean_at(g, w, h, su, sv, ref);
                for (int k = 0; k < 2; k++) {
                    double lin = wa * lean[2 * (size_t)ix[0] + k] + wb * lean[2 * (size_t)ix[1] + k] +
                                 wc * lean[2 * (size_t)ix[2] + k];
                    if (!(fabs(lin - ref[k]) <= LEAN_TOLERANCE))
                        linear = 0;
                }
            }
        pass[t] = (uint8_t)linear;
        passed += (uint32_t)linear;
    }
    return passed;
}

/* Where only some triangles pass vertex_lean: the shells' own index buffer, those first
 * (a->shell_split of them), then the rest (draw.c draws the two parts shell by shell). */
static void split_shells(furrt_asset *a, const fur_view *v, const uint8_t *pass, uint32_t passed,
                         uint32_t *idx)
{
    uint32_t nt = v->params->triangle_count, at[2] = {0, passed};
    for (uint32_t t = 0; t < nt; t++)
        memcpy(idx + 3 * (size_t)at[!pass[t]]++, v->triangles + 3 * (size_t)t, 12);
    glGenBuffers(1, &a->buffers[FURRT_BUF_SHELL_IDX]);
    /* filled through the array binding: the element binding belongs to a vertex array */
    glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_SHELL_IDX]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(12 * (size_t)nt), idx, GL_STATIC_DRAW);
    a->shell_split = passed;
}

/* Per vertex: the UV offsets of moving by the unit T and the unit B along the surface (u, v
 * of each: 4 floats). Per triangle the layout is affine: dP = Pu du + Pv dv, and a tangent
 * vector f has the UV offset (ju . f, jv . f), ju, jv the dual basis of Pu, Pv. The duals are
 * averaged over the vertex's triangles weighted by their world area (a fur UV layout splits
 * its vertices at chart borders, so no average mixes two charts), then applied to the
 * vertex's own T and B (B = w cross(N, T), FORMAT.md "GROM"). */
/* acc: 7 floats per vertex of scratch (the sums of ju, jv and the area). */
static void vertex_duv(const fur_view *v, float *duv, float *acc)
{
    const fur_params *p = v->params;
    const float *pos = v->positions, *uv = v->fur_uv;
    memset(acc, 0, sizeof(float) * 7 * p->vertex_count);
    for (uint32_t t = 0; t < p->triangle_count; t++) {
        const uint32_t *ix = v->triangles + 3 * (size_t)t;
        const float *p0 = pos + 3 * (size_t)ix[0], *p1 = pos + 3 * (size_t)ix[1],
                    *p2 = pos + 3 * (size_t)ix[2];
        const float *u0 = uv + 2 * (size_t)ix[0], *u1 = uv + 2 * (size_t)ix[1],
                    *u2 = uv + 2 * (size_t)ix[2];
        double e1[3], e2[3], d1[2] = {u1[0] - u0[0], u1[1] - u0[1]},
                             d2[2] = {u2[0] - u0[0], u2[1] - u0[1]};
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)p1[k] - p0[k];
            e2[k] = (double)p2[k] - p0[k];
        }
        double det = d1[0] * d2[1] - d1[1] * d2[0];
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(fabs(det) > 0.0) || !(area > 0.0))
            continue;
        double pu[3], pv[3];
        for (int k = 0; k < 3; k++) {
            pu[k] = (e1[k] * d2[1] - e2[k] * d1[1]) / det;
            pv[k] = (e2[k] * d1[0] - e1[k] * d2[0]) / det;
        }
        double guu = 0, guv = 0, gvv = 0;
        for (int k = 0; k < 3; k++) {
            guu += pu[k] * pu[k];
            guv += pu[k] * pv[k];
            gvv += pv[k] * pv[k];
        }
        double gdet = guu * gvv - guv * guv;
        if (!(gdet > 1e-24 * guu * gvv) || !isfinite(gdet))
            continue;
        for (int c = 0; c < 3; c++) {
            float *o = acc + 7 * (size_t)ix[c];
            o[6] += (float)area;
            for (int k = 0; k < 3; k++) {
                o[k] += (float)(area * (gvv * pu[k] - guv * pv[k]) / gdet);
                o[3 + k] += (float)(area * (guu * pv[k] - guv * pu[k]) / gdet);
            }
        }
    }
    for (uint32_t i = 0; i < p->vertex_count; i++) {
        const float *o = acc + 7 * (size_t)i, *nr = v->normals + 3 * (size_t)i,
                    *tg = v->tangents + 4 * (size_t)i;
        double w = o[6] > 0.0f ? 1.0 / o[6] : 0.0; /* the weights' sum */
        double ju[3] = {o[0] * w, o[1] * w, o[2] * w}, jv[3] = {o[3] * w, o[4] * w, o[5] * w};
        double T[3] = {tg[0], tg[1], tg[2]}, N[3] = {nr[0], nr[1], nr[2]};
        double B[3] = {tg[3] * (N[1] * T[2] - N[2] * T[1]), tg[3] * (N[2] * T[0] - N[0] * T[2]),
                       tg[3] * (N[0] * T[1] - N[1] * T[0])};
        float *d = duv + 4 * (size_t)i;
        d[0] = (float)(ju[0] * T[0] + ju[1] * T[1] + ju[2] * T[2]);
        d[1] = (float)(jv[0] * T[0] + jv[1] * T[1] + jv[2] * T[2]);
        d[2] = (float)(ju[0] * B[0] + ju[1] * B[1] + ju[2] * B[2]);
        d[3] = (float)(jv[0] * B[0] + jv[1] * B[1] + jv[2] * B[2]);
    }
}

void furrt__bind_groom_attribs(const furrt_asset *a)
{
    if (a->buffers[FURRT_BUF_DUV]) {
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_DUV]);
        glVertexAttribPointer(FURRT_ATTR_DUV, 4, GL_FLOAT, GL_FALSE, 16, NULL);
        glEnableVertexAttribArray(FURRT_ATTR_DUV);
    }
    if (a->buffers[FURRT_BUF_LEAN]) {
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_LEAN]);
        glVertexAttribPointer(FURRT_ATTR_LEAN, 2, GL_FLOAT, GL_FALSE, 8, NULL);
        glEnableVertexAttribArray(FURRT_ATTR_LEAN);
    }
}

/* The lean per vertex (into acc, vertex_lean) where it is linear: over every triangle, or over
 * some of them (the shells split: those take it, the others read the texture). */
static furrt_result upload_lean(furrt *rt, furrt_asset *a, const fur_view *v, double max_span,
                                float *acc, int *per_vertex)
{
    *per_vertex = 0;
    if (rt->groom_per_fragment)
        return FURRT_OK;
    uint32_t nt = v->params->triangle_count;
    size_t nv = v->params->vertex_count;
    uint8_t *pass = furrt__alloc(&rt->allocator, nt ? nt : 1);
    if (!pass)
        return FURRT_ERR_NOMEM;
    furrt_result r = FURRT_OK;
    uint32_t passed = vertex_lean(v, acc, max_span, pass);
    if (passed > 0 && passed < nt) {
        uint32_t *idx = furrt__alloc(&rt->allocator, 12 * (size_t)nt);
        if (idx)
            split_shells(a, v, pass, passed, idx);
        else
            r = FURRT_ERR_NOMEM;
        furrt__free(&rt->allocator, idx);
    }
    furrt__free(&rt->allocator, pass);
    if (r == FURRT_OK && passed > 0) {
        glGenBuffers(1, &a->buffers[FURRT_BUF_LEAN]);
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_LEAN]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(8 * (nv ? nv : 1)), acc, GL_STATIC_DRAW);
        *per_vertex = 1;
    }
    return r;
}

furrt_result furrt__upload_groom(furrt *rt, furrt_asset *a, const fur_view *v)
{
    if (!v->shape || v->groom.levels == 0)
        return FURRT_OK;
    /* A groom that leaves every hair straight (every texel (128, 128)), unclumped and uncurled
     * draws what no groom draws: the asset takes the straight-hair programs, at their cost. */
    const fur_shape *sh = v->shape;
    int shaped = (sh->clump_size > 0.0f && sh->clump > 0.0f) || (sh->curl > 0.0f && sh->curl_radius > 0.0f);
    int leans = 0;
    const uint8_t *gt = v->groom.level_data[0];
    for (uint64_t i = 0; !leans && i < 2ull * v->groom.width * v->groom.height; i++)
        leans = gt[i] != 128;
    if (!shaped && !leans)
        return FURRT_OK;
    const fur_params *p = v->params;
    size_t nv = p->vertex_count;
    float *duv = furrt__alloc(&rt->allocator, sizeof(float) * 4 * (nv ? nv : 1));
    float *acc = furrt__alloc(&rt->allocator, sizeof(float) * 7 * (nv ? nv : 1));
    if (!duv || !acc) {
        furrt__free(&rt->allocator, duv);
        furrt__free(&rt->allocator, acc);
        return FURRT_ERR_NOMEM;
    }
    vertex_duv(v, duv, acc);
    /* the scratch (7 floats per vertex) holds the leans (2) */
    double max_span = LEAN_MAX_TEXELS;
    if (sh->clump_size > 0.0f && sh->clump > 0.0f)
        max_span = fmin(max_span, (double)sh->clump_size * sh->uv_per_world *
                                      fmin(v->groom.width, v->groom.height) / CLUMP_CELL_PARTS);
    int lean_per_vertex = 0;
    furrt_result r = upload_lean(rt, a, v, max_span, acc, &lean_per_vertex);
    furrt__free(&rt->allocator, acc);
    if (r != FURRT_OK) {
        furrt__free(&rt->allocator, duv);
        return r;
    }

    glGenBuffers(1, &a->buffers[FURRT_BUF_DUV]);
    glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_DUV]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(16 * (nv ? nv : 1)), duv, GL_STATIC_DRAW);
    furrt__free(&rt->allocator, duv);
    glBindVertexArray(a->vaos[FURRT_VAO_MESH]);
    furrt__bind_groom_attribs(a);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);

    glGenTextures(2, &a->textures[FURRT_TEX_GROOM]);
    glBindTexture(GL_TEXTURE_BUFFER, a->textures[FURRT_TEX_DUV]);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, a->buffers[FURRT_BUF_DUV]);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    /* GROM: one level, bilinear, clamped (the caller set the unpack state). */
    glBindTexture(GL_TEXTURE_2D, a->textures[FURRT_TEX_GROOM]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG8, (GLsizei)v->groom.width, (GLsizei)v->groom.height, 0,
                 GL_RG, GL_UNSIGNED_BYTE, v->groom.level_data[0]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    a->groomed = 1;
    a->shape = *v->shape;
    a->shape_variant = (sh->clump_size > 0.0f && sh->clump > 0.0f ? FURRT_SHAPE_CLUMP : 0) |
                       (sh->curl > 0.0f && sh->curl_radius > 0.0f ? FURRT_SHAPE_CURL : 0) |
                       (lean_per_vertex ? FURRT_SHAPE_LEAN_VERTEX : 0);
    a->seed = p->seed;
    return FURRT_OK;
}
