/* test_bake.c — bake_asset(): round trip against the generator's formula, base colour
 * orientation, determinism, refusal, fix-tiles, corruption, the image library loaded only
 * when an image is read or written. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <link.h>
#include <sys/stat.h>

#include "bake/bake.h"
#include "bake/import.h"
#include "bake/asset.h"
#include "bake/image.h"
#include "fur/fur.h"
#include "testdata.h"
#include "testutil.h"

#include <stb_image.h>
#include <stb_image_write.h>

#define PI 3.14159265358979323846

static char work[1024];

static const char *path_in(const char *name) { return test_path_in(work, name); }

static bake_mesh *sphere(uint32_t segments)
{
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = segments};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    return m;
}

static bake_desc small_desc(void)
{
    bake_desc d = {0};
    d.hair.size = 128;
    d.hair.seed = 7;
    d.hair.taper = 0.5;
    return d;
}

/* The position-welded edges of a reference mesh, found here by brute force (exact position
 * equality, as the bake welds by default): each edge once, with its faces. */
typedef struct ref_edge {
    uint32_t a, b;   /* welded position ids, a < b */
    uint32_t f[3];   /* up to three faces */
    uint32_t faces;
    uint32_t fins;   /* FINS records found on it */
} ref_edge;

static uint32_t *weld_ids(const bake_mesh *m, uint32_t *count)
{
    uint32_t *id = malloc(sizeof *id * m->vertex_count), n = 0;
    for (uint32_t i = 0; i < m->vertex_count; i++) {
        id[i] = UINT32_MAX;
        for (uint32_t j = 0; j < i && id[i] == UINT32_MAX; j++)
            if (memcmp(&m->positions[3 * j], &m->positions[3 * i], 12) == 0)
                id[i] = id[j];
        if (id[i] == UINT32_MAX)
            id[i] = n++;
    }
    *count = n;
    return id;
}

static ref_edge *ref_edges(const bake_mesh *m, const uint32_t *id, uint32_t *count)
{
    ref_edge *e = calloc(3ull * m->triangle_count, sizeof *e);
    uint32_t n = 0;
    for (uint32_t t = 0; t < m->triangle_count; t++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = id[m->indices[3 * t + k]], b = id[m->indices[3 * t + (k + 1) % 3]];
            if (a > b) {
                uint32_t s = a;
                a = b;
                b = s;
            }
            uint32_t i = 0;
            while (i < n && !(e[i].a == a && e[i].b == b))
                i++;
            if (i == n)
                e[n++] = (ref_edge){.a = a, .b = b};
            if (e[i].faces < 3)
                e[i].f[e[i].faces] = t;
            e[i].faces++;
        }
    *count = n;
    return e;
}

/* Bake a generated mesh and read the file back against what the generator's formula says
 * (libbake/src/primitives.c: a latitude/longitude grid with a duplicated seam column, the
 * sphere's poles one vertex per segment) and a second, untouched copy of the mesh: the
 * mesh given to the bake is not looked at again. */
static void check_generated(bake_primitive_kind kind, uint32_t S, uint32_t R)
{
    bake_primitive_desc pd = {.kind = kind, .segments = S, .rings = R};
    bake_mesh *m = NULL, *ref = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    assert_int_equal(bake_primitive_generate(&pd, &ref, NULL), BAKE_OK);
    const int sphere = kind == BAKE_PRIM_SPHERE;
    /* The grid: sphere rings of S+1 vertices and S per pole, 2S(R-1) triangles, its
     * positions S + 2; torus (S+1)(R+1) vertices, 2SR triangles, SR positions. Edges:
     * S per ring of positions, S per column step, one diagonal per quad: sphere
     * S + R S + (R-2) S, torus 3 S R; closed, so every edge has two faces and one fin. */
    const uint32_t V = sphere ? (R - 1) * (S + 1) + 2 * S : (S + 1) * (R + 1);
    const uint32_t T = sphere ? 2 * S * (R - 1) : 2 * S * R;
    const uint32_t W = sphere ? (R - 1) * S + 2 : S * R;
    const uint32_t E = sphere ? (R - 1) * S + R * S + (R - 2) * S : 3 * S * R;
    char name[64];
    snprintf(name, sizeof name, "%s%u.fur", bake_primitive_kind_name(kind), S);
    bake_desc d = small_desc();
    d.hair.length = 0.2;
    d.fin_segments = 5;
    d.has_flat_color = 1;
    const float flat[4] = {0.5f, 0.25f, 0.125f, 1.0f}; /* linear: sRGB 188, 137, 99 */
    memcpy(d.flat_color, flat, sizeof flat);
    d.base_size = 32;
    bake_stats st;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, path_in(name), NULL, &st, &err), BAKE_OK);
    bake_mesh_free(m);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(path_in(name), &a, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    const fur_params *p = v->params;
    print_message("builtin:%s:%u: V %u T %u W %u E %u F %u (expected %u %u %u %u %u)\n",
                  bake_primitive_kind_name(kind), S, p->vertex_count, p->triangle_count,
                  p->welded_count, p->edge_count, p->fin_count, V, T, W, E, E);
    assert_int_equal(p->vertex_count, V);
    assert_int_equal(p->triangle_count, T);
    assert_int_equal(p->welded_count, W);
    assert_int_equal(p->edge_count, E);
    /* FINS empty: a closed manifold has a fin on every edge, which the reader derives from EDGE
     * (FORMAT.md 2.3; the records below are those); and no VUVM: the mesh's UVs are the fur's. */
    assert_int_equal(p->fin_count, p->edge_count);
    for (uint32_t i = 0; i < fur_asset_chunk_count(a); i++) {
        const fur_chunk_info *c = fur_asset_chunk(a, i);
        if (c->type == FUR_CHUNK_FINS)
            assert_int_equal(c->size, 0);
        assert_int_not_equal(c->type, FUR_CHUNK_VUVM);
    }
    assert_null(v->mesh_uv);
    assert_int_equal(p->fin_count, E);
    assert_int_equal(p->fin_segments, 5);
    assert_true(p->hair_length == 0.2f);
    /* Euler characteristic: 2 for the sphere, 0 for the torus. */
    assert_int_equal((int64_t)W - E + T, sphere ? 2 : 0);
    /* The streams are the mesh's as generated (no vertex reordered or split). */
    assert_memory_equal(v->positions, ref->positions, 12ull * V);
    assert_memory_equal(v->normals, ref->normals, 12ull * V);
    assert_memory_equal(v->fur_uv, ref->uv[0], 8ull * V);
    assert_memory_equal(v->triangles, ref->indices, 12ull * T);
    /* The formula itself: on the sphere |p| = 1 and n = p; v = theta / pi; bounds [-1, 1]^3.
     * 1e-6: a few float roundings (2^-24 each) of numbers of size 1. */
    const double r_minor = 1.0 / 3.0;
    for (uint32_t i = 0; i < V; i++) {
        const float *q = &v->positions[3 * i], *n = &v->normals[3 * i];
        if (sphere) {
            assert_true(fabs(sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2]) - 1) < 1e-6);
            for (int c = 0; c < 3; c++)
                assert_true(fabs(q[c] - n[c]) < 1e-6);
            assert_true(fabs(acos(fmax(-1, fmin(1, q[1]))) / PI - v->fur_uv[2 * i + 1]) < 1e-6);
        } else { /* the tube: distance r/3 from the unit circle in the xz plane */
            double ring = sqrt((double)q[0] * q[0] + (double)q[2] * q[2]);
            assert_true(fabs(sqrt((ring - 1) * (ring - 1) + (double)q[1] * q[1]) - r_minor) < 1e-6);
        }
        /* Tangents: unit, perpendicular to n (1e-5: MikkTSpace works in float and
         * normalises, a few roundings of 2^-24 each), along +u (around +y seen from above:
         * the direction (z, 0, -x) for u = phi / 2 pi, x = cos phi, z = -sin phi), sign +-1. */
        const float *t = &v->tangents[4 * i];
        double tl = sqrt((double)t[0] * t[0] + (double)t[1] * t[1] + (double)t[2] * t[2]);
        assert_true(fabs(tl - 1) < 1e-5);
        assert_true(fabs(t[0] * n[0] + t[1] * n[1] + t[2] * n[2]) < 1e-5);
        assert_true(t[3] == 1.0f || t[3] == -1.0f);
        double xz = sqrt((double)q[0] * q[0] + (double)q[2] * q[2]);
        /* The circle's tangent, but at the seam columns, where the faces lie on one side
         * only: there a face's tangent is its chord, pi / S off the circle's tangent. */
        if (xz > 0.2)
            assert_true((t[0] * q[2] - t[2] * q[0]) / xz > cos(PI / S) - 1e-6);
    }
    for (int c = 0; c < 3; c++) {
        double lim = sphere ? 1.0 : c == 1 ? r_minor : 1.0 + r_minor;
        assert_true(fabs(p->bounds_min[c] + lim) < 1e-6 && fabs(p->bounds_max[c] - lim) < 1e-6);
    }
    /* Edges and fins against the untouched mesh's own edges. */
    uint32_t nw, ne;
    uint32_t *id = weld_ids(ref, &nw);
    ref_edge *re = ref_edges(ref, id, &ne);
    assert_int_equal(nw, W);
    assert_int_equal(ne, E);
    /* WELD: two vertices share a welded id exactly when their positions are equal. */
    uint32_t *rep = malloc(sizeof *rep * W), *back = malloc(sizeof *back * W);
    for (uint32_t w = 0; w < W; w++)
        rep[w] = back[w] = UINT32_MAX;
    for (uint32_t i = 0; i < V; i++) {
        assert_true(v->weld[i] < W);
        if (rep[v->weld[i]] == UINT32_MAX)
            rep[v->weld[i]] = i;
        if (back[id[i]] == UINT32_MAX)
            back[id[i]] = v->weld[i];
        assert_int_equal(back[id[i]], v->weld[i]);
    }
    for (uint32_t w = 0; w < W; w++)
        assert_true(rep[w] != UINT32_MAX);
    for (uint32_t e = 0; e < p->edge_count; e++) {
        const fur_edge *fe = &v->edges[e];
        assert_true(fe->v0 < fe->v1 && fe->v1 < W);
        assert_true(fe->f0 < T && fe->f1 < T && fe->f0 != fe->f1);
        /* both faces hold both ends (compared by position) */
        for (int k = 0; k < 2; k++) {
            uint32_t f = k ? fe->f1 : fe->f0;
            int has0 = 0, has1 = 0;
            for (int c = 0; c < 3; c++) {
                const float *q = &ref->positions[3 * ref->indices[3 * f + c]];
                has0 |= memcmp(q, &v->positions[3 * rep[fe->v0]], 12) == 0;
                has1 |= memcmp(q, &v->positions[3 * rep[fe->v1]], 12) == 0;
            }
            assert_true(has0 && has1);
        }
    }
    for (uint32_t i = 0; i < p->fin_count; i++) {
        const fur_fin *f = &v->fins[i];
        assert_true(f->va < V && f->vb < V && f->edge < E);
        assert_int_equal(f->flags, 0); /* closed: no boundary, no non-manifold edge */
        const fur_edge *fe = &v->edges[f->edge];
        uint32_t wa = v->weld[f->va], wb = v->weld[f->vb];
        assert_true((fe->v0 == wa && fe->v1 == wb) || (fe->v0 == wb && fe->v1 == wa));
        uint32_t ia = id[f->va], ib = id[f->vb];
        if (ia > ib) {
            uint32_t s = ia;
            ia = ib;
            ib = s;
        }
        uint32_t k = 0;
        while (k < ne && !(re[k].a == ia && re[k].b == ib))
            k++;
        assert_true(k < ne); /* the fin stands on an edge of the mesh */
        assert_int_equal(re[k].faces, 2);
        re[k].fins++;
    }
    for (uint32_t k = 0; k < ne; k++)
        assert_int_equal(re[k].fins, 1); /* one fin on every edge */
    free(re);
    free(id);
    free(rep);
    free(back);
    /* HAIR: the size asked for, the full chain; R = 255 for the longest hair (FORMAT.md:
     * hair_length is the longest hair's), G = 0 where R = 0; each coarser texel the tallest
     * of its four. */
    assert_int_equal(v->hair.width, 128);
    assert_int_equal(v->hair.height, 128);
    assert_int_equal(v->hair.levels, 8);
    assert_int_equal(v->hair.format, FUR_TEXTURE_RG8);
    int tallest = 0;
    size_t with_hair = 0;
    for (size_t i = 0; i < 128 * 128; i++) {
        const uint8_t *h = &v->hair.level_data[0][2 * i];
        tallest = h[0] > tallest ? h[0] : tallest;
        with_hair += h[0] > 0;
        if (h[0] == 0)
            assert_int_equal(h[1], 0);
    }
    assert_int_equal(tallest, 255);
    assert_true(with_hair > 128 * 128 / 20);
    for (uint32_t l = 1; l < v->hair.levels; l++) {
        uint32_t s = 128 >> l;
        for (uint32_t y = 0; y < s; y++)
            for (uint32_t x = 0; x < s; x++) {
                const uint8_t *up = v->hair.level_data[l - 1];
                int mx = 0;
                for (int k = 0; k < 4; k++) {
                    uint32_t ux = 2 * x + (k & 1), uy = 2 * y + (k >> 1);
                    int hv = up[2 * ((size_t)uy * 2 * s + ux)];
                    mx = hv > mx ? hv : mx;
                }
                assert_int_equal(v->hair.level_data[l][2 * ((size_t)y * s + x)], mx);
            }
    }
    /* BASE: the flat colour everywhere, every level, sRGB-encoded (IEC 61966-2-1), within
     * one level (8-bit rounding). */
    assert_int_equal(v->base.width, 32);
    assert_int_equal(v->base.levels, 6);
    assert_int_equal(v->base.format, FUR_TEXTURE_RGBA8);
    int want[4];
    for (int c = 0; c < 3; c++)
        want[c] = (int)lround(255 * (1.055 * pow(flat[c], 1 / 2.4) - 0.055));
    want[3] = 255;
    for (uint32_t l = 0; l < v->base.levels; l++) {
        uint32_t s = 32 >> l;
        for (size_t i = 0; i < (size_t)s * s; i++)
            for (int c = 0; c < 4; c++)
                assert_true(abs(v->base.level_data[l][4 * i + c] - want[c]) <= 1);
    }
    /* META names the tool and the options. */
    char *meta = strndup(v->meta, v->meta_size);
    assert_non_null(strstr(meta, "\"furbake\""));
    assert_non_null(strstr(meta, "\"fin_segments\":5"));
    free(meta);
    assert_int_equal(st.boundary_edges, 0);
    assert_int_equal(st.nonmanifold_edges, 0);
    fur_close(a);
    bake_mesh_free(ref);
}

static void test_round_trip(void **state)
{
    (void)state;
    check_generated(BAKE_PRIM_SPHERE, 24, 12);
    check_generated(BAKE_PRIM_TORUS, 20, 8);
}

/* Base colour orientation. The expectation is computed here from the source image and the
 * mesh's own UVs, by the rules the formats and glTF state, not by the bake's code: a mesh UV
 * (0, 0) is the image's first row (glTF 2.0, 3.8 "texcoord"), read bilinear with REPEAT
 * (glTF's default sampler) in linear light; BASE row y holds fur v = (y + 0.5) / size
 * (FORMAT.md: row 0 is v = 0). A baked texel is compared where its centre lies inside exactly
 * one triangle of the fur layout, at the texture UV interpolated there. */
static double srgb_decode(double c)
{
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double srgb_encode(double c)
{
    c = c < 0 ? 0 : c > 1 ? 1 : c;
    return 255.0 * (c <= 0.0031308 ? c * 12.92 : 1.055 * pow(c, 1 / 2.4) - 0.055);
}

static void ref_sample(const uint8_t *rgba, int w, int h, double u, double v, double out[4])
{
    double x = u * w - 0.5, y = v * h - 0.5, fx = floor(x), fy = floor(y);
    double ax = x - fx, ay = y - fy;
    for (int c = 0; c < 4; c++)
        out[c] = 0;
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            long xi = ((long)fx + i) % w, yi = ((long)fy + j) % h;
            xi += xi < 0 ? w : 0;
            yi += yi < 0 ? h : 0;
            const uint8_t *q = &rgba[4 * ((size_t)yi * w + xi)];
            double wt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            for (int c = 0; c < 3; c++)
                out[c] += wt * srgb_decode(q[c]);
            out[3] += wt * q[3] / 255.0;
        }
}

/* Compares BASE level 0 of the file with ref's texture at every texel centre inside exactly
 * one fur-UV triangle; returns the number compared, *worst the largest difference in levels. */
static size_t compare_base(const fur_view *v, const bake_mesh *ref, uint32_t fur_set, uint32_t tex_set,
                           const uint8_t *img, int w, int h, const float factor[4], int *worst)
{
    const uint32_t S = v->base.width;
    uint8_t *hits = calloc((size_t)S * S, 1);
    double *want = calloc((size_t)S * S * 4, sizeof *want);
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t t = 0; t < ref->triangle_count; t++) {
            const uint32_t *ix = &ref->indices[3 * t];
            double px[3], py[3];
            for (int k = 0; k < 3; k++) {
                px[k] = ref->uv[fur_set][2 * ix[k]] * S;
                py[k] = ref->uv[fur_set][2 * ix[k] + 1] * S;
            }
            double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
            if (fabs(area) < 1e-12)
                continue;
            long x0 = (long)floor(fmin(px[0], fmin(px[1], px[2]))), x1 = (long)ceil(fmax(px[0], fmax(px[1], px[2])));
            long y0 = (long)floor(fmin(py[0], fmin(py[1], py[2]))), y1 = (long)ceil(fmax(py[0], fmax(py[1], py[2])));
            for (long y = y0 < 0 ? 0 : y0; y <= y1 && y < (long)S; y++)
                for (long x = x0 < 0 ? 0 : x0; x <= x1 && x < (long)S; x++) {
                    double cx = x + 0.5, cy = y + 0.5;
                    double b0 = ((px[1] - cx) * (py[2] - cy) - (px[2] - cx) * (py[1] - cy)) / area;
                    double b1 = ((px[2] - cx) * (py[0] - cy) - (px[0] - cx) * (py[2] - cy)) / area;
                    double b2 = 1 - b0 - b1;
                    /* the bake's own inclusion rule would be an assumption: count a centre on an
                     * edge as inside both (1e-6 of a texel), and compare it nowhere */
                    if (b0 < -1e-6 || b1 < -1e-6 || b2 < -1e-6)
                        continue;
                    size_t i = (size_t)y * S + (size_t)x;
                    if (pass == 0) {
                        hits[i] = hits[i] < 2 ? hits[i] + 1 : 2;
                        continue;
                    }
                    if (hits[i] != 1)
                        continue;
                    const float *tu = ref->uv[tex_set];
                    double u = b0 * tu[2 * ix[0]] + b1 * tu[2 * ix[1]] + b2 * tu[2 * ix[2]];
                    double vv = b0 * tu[2 * ix[0] + 1] + b1 * tu[2 * ix[1] + 1] + b2 * tu[2 * ix[2] + 1];
                    ref_sample(img, w, h, u, vv, &want[4 * i]);
                }
        }
    size_t n = 0;
    *worst = 0;
    for (size_t i = 0; i < (size_t)S * S; i++) {
        if (hits[i] != 1)
            continue;
        n++;
        for (int c = 0; c < 4; c++) {
            double lin = want[4 * i + c] * factor[c];
            double e = c < 3 ? srgb_encode(lin) : 255.0 * lin;
            int d = abs(v->base.level_data[0][4 * i + c] - (int)lround(e));
            *worst = d > *worst ? d : *worst;
        }
    }
    free(hits);
    free(want);
    return n;
}

/* A sphere whose base colour texture reads a second UV set, the first one swapped and
 * squeezed (tex u = 0.1 + 0.7 fur v, tex v = 0.15 + 0.6 fur u), through a 16 x 8 image with
 * a different colour in every texel: a flip, a swap of the image's axes or the wrong UV set
 * each moves the colours. */
static void test_base_colour_orientation(void **state)
{
    (void)state;
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = 32};
    bake_mesh *ref = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &ref, NULL), BAKE_OK);
    const int IW = 16, IH = 8;
    uint8_t *img = malloc(4 * IW * IH);
    for (int y = 0; y < IH; y++)
        for (int x = 0; x < IW; x++) {
            uint8_t *q = &img[4 * (y * IW + x)];
            q[0] = (uint8_t)(15 * x + 10);
            q[1] = (uint8_t)(250 - 30 * y);
            q[2] = (uint8_t)((x * 7 + y * 13) % 16 * 16);
            q[3] = (uint8_t)(255 - 8 * y);
        }
    bake_mesh *ref2 = bake_mesh_create("two-uv sphere", ref->vertex_count, ref->triangle_count,
                                       BAKE_MESH_NORMALS, 2, 1, 1, 1);
    for (int copy = 0; copy < 2; copy++) { /* ref2: the reference; m: baked */
        bake_mesh *m = copy ? bake_mesh_create("two-uv sphere", ref->vertex_count, ref->triangle_count,
                                               BAKE_MESH_NORMALS, 2, 1, 1, 1)
                            : ref2;
        memcpy(m->positions, ref->positions, 12ull * ref->vertex_count);
        memcpy(m->normals, ref->normals, 12ull * ref->vertex_count);
        memcpy(m->indices, ref->indices, 12ull * ref->triangle_count);
        memcpy(m->uv[0], ref->uv[0], 8ull * ref->vertex_count);
        for (uint32_t i = 0; i < ref->vertex_count; i++) {
            m->uv[1][2 * i] = 0.1f + 0.7f * ref->uv[0][2 * i + 1];
            m->uv[1][2 * i + 1] = 0.15f + 0.6f * ref->uv[0][2 * i];
        }
        m->primitives[0].triangle_count = ref->triangle_count;
        m->primitives[0].material = 0;
        m->materials[0].base_color_image = 0;
        m->materials[0].base_color_uv = 1;
        const float f[4] = {1.0f, 0.5f, 1.0f, 1.0f};
        memcpy(m->materials[0].base_color, f, sizeof f);
        uint8_t *pix = malloc(4 * IW * IH);
        memcpy(pix, img, 4 * IW * IH);
        bake_mesh_set_image_pixels(m, 0, IW, IH, pix);
        m->source_vertex_count = m->vertex_count;
        if (!copy)
            continue;
        bake_desc d = small_desc();
        d.base_size = 64;
        bake_error err = {0};
        assert_int_equal(bake_asset(m, &d, path_in("base2uv.fur"), NULL, NULL, &err), BAKE_OK);
        bake_mesh_free(m);
    }
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(path_in("base2uv.fur"), &a, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->base.width, 64);
    int worst;
    const float f[4] = {1.0f, 0.5f, 1.0f, 1.0f};
    size_t n = compare_base(v, ref2, 0, 1, img, IW, IH, f, &worst);
    print_message("base colour from a second UV set: %zu texels compared, worst %d levels\n", n, worst);
    /* Most of the 64^2 layout (the pole rows are half covered). */
    assert_true(n > 64 * 64 * 3 / 4);
    /* One level: the bake's 8-bit rounding (its sRGB table is exact but in the darkest few
     * values, where it stays within 1); the rest is float against double, far below it. */
    assert_true(worst <= 1);
    fur_close(a);
    /* --color IMG (desc.color_image): the image read through the fur UVs themselves. */
    char png[1200];
    snprintf(png, sizeof png, "%s", path_in("asym.png"));
    assert_true(stbi_write_png(png, IW, IH, 4, img, IW * 4));
    bake_mesh *m = sphere(32);
    bake_desc d = small_desc();
    d.base_size = 64;
    d.color_image = png;
    assert_int_equal(bake_asset(m, &d, path_in("baseimg.fur"), NULL, NULL, NULL), BAKE_OK);
    bake_mesh_free(m);
    assert_int_equal(fur_open_file(path_in("baseimg.fur"), &a, NULL), FUR_OK);
    v = fur_asset_view(a);
    const float one[4] = {1, 1, 1, 1};
    n = compare_base(v, ref, 0, 0, img, IW, IH, one, &worst);
    print_message("base colour from --color IMG: %zu texels compared, worst %d levels\n", n, worst);
    assert_true(n > 64 * 64 * 3 / 4);
    assert_true(worst <= 1);
    fur_close(a);
    free(img);
    bake_mesh_free(ref);
    bake_mesh_free(ref2);
}

/* The same on real assets, the fur in the UV set the texture reads (MultiUVTest's second
 * set overlaps itself everywhere): MultiUVTest (RGBA) and the Duck (a palette PNG). Neither
 * sets a baseColorFactor: 1. */
static void test_base_colour_gltf(void **state)
{
    (void)state;
    const char *dir = testdata_dir();
    if (!dir) {
        print_message("SKIP: shared test data not found\n");
        skip();
    }
    static const struct {
        const char *mesh, *image;
        uint32_t fur_set, tex_set;
    } cases[] = {{"gltf/MultiUVTest/MultiUVTest.gltf", "gltf/MultiUVTest/uv0.png", 0, 0},
                 {"gltf/Duck/Duck.gltf", "gltf/Duck/DuckCM.png", 0, 0}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char mesh[1200], image[1200];
        snprintf(mesh, sizeof mesh, "%s/%s", dir, cases[k].mesh);
        snprintf(image, sizeof image, "%s/%s", dir, cases[k].image);
        bake_mesh *ref = NULL, *m = NULL;
        bake_error err = {0};
        assert_int_equal(bake_import(mesh, NULL, &ref, &err), BAKE_OK);
        assert_int_equal(bake_import(mesh, NULL, &m, &err), BAKE_OK);
        bake_desc d = small_desc();
        d.uv_set = cases[k].fur_set;
        d.base_size = 256;
        d.force = 1; /* validation findings do not matter here; overlaps are not compared */
        d.fur_uv = BAKE_FUR_UV_MESH; /* the fur in the texture's own UVs (auto would lay it out anew) */
        assert_int_equal(bake_asset(m, &d, path_in("gltf-base.fur"), NULL, NULL, &err), BAKE_OK);
        bake_mesh_free(m);
        int w, h, ch;
        uint8_t *img = stbi_load(image, &w, &h, &ch, 4);
        assert_non_null(img);
        fur_asset *a = NULL;
        assert_int_equal(fur_open_file(path_in("gltf-base.fur"), &a, NULL), FUR_OK);
        const float one[4] = {1, 1, 1, 1};
        int worst;
        size_t n = compare_base(fur_asset_view(a), ref, cases[k].fur_set, cases[k].tex_set, img, w, h,
                                one, &worst);
        print_message("%s: %zu texels compared, worst %d levels\n", cases[k].mesh, n, worst);
        assert_true(n > 1000);
        assert_true(worst <= 1);
        fur_close(a);
        stbi_image_free(img);
        bake_mesh_free(ref);
    }
}

static void test_deterministic(void **state)
{
    (void)state;
    for (int run = 0; run < 2; run++) {
        bake_mesh *m = sphere(20);
        bake_desc d = small_desc();
        assert_int_equal(bake_asset(m, &d, path_in(run ? "det2.fur" : "det1.fur"), NULL, NULL, NULL), BAKE_OK);
        bake_mesh_free(m);
    }
    size_t n1 = 0, n2 = 0;
    uint8_t *a = test_slurp(path_in("det1.fur"), &n1), *b = test_slurp(path_in("det2.fur"), &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    free(a);
    free(b);
    /* another seed: another hair texture */
    bake_mesh *m = sphere(20);
    bake_desc d = small_desc();
    d.hair.seed = 8;
    assert_int_equal(bake_asset(m, &d, path_in("det3.fur"), NULL, NULL, NULL), BAKE_OK);
    bake_mesh_free(m);
    a = test_slurp(path_in("det1.fur"), &n1);
    b = test_slurp(path_in("det3.fur"), &n2);
    assert_true(n1 != n2 || memcmp(a, b, n1) != 0);
    free(a);
    free(b);
}

/* Two UV quads that overlap: refused with the report, no file written, the old one kept. */
static bake_mesh *overlapping_quads(void)
{
    bake_mesh *m = bake_mesh_create("overlap", 8, 4, BAKE_MESH_NORMALS, 1, 1, 1, 0);
    for (int q = 0; q < 2; q++)
        for (int i = 0; i < 4; i++) {
            int v = 4 * q + i;
            float x = (float)(i == 1 || i == 2), y = (float)(i >= 2);
            m->positions[3 * v] = x;
            m->positions[3 * v + 1] = y;
            m->positions[3 * v + 2] = (float)q;
            m->normals[3 * v] = m->normals[3 * v + 1] = 0;
            m->normals[3 * v + 2] = 1;
            m->uv[0][2 * v] = 0.5f * x + 0.25f * (float)q;
            m->uv[0][2 * v + 1] = 0.5f * y + 0.125f * (float)q;
        }
    const uint32_t I[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    memcpy(m->indices, I, sizeof I);
    m->primitives[0].triangle_count = 4;
    return m;
}

static void test_refuses_invalid(void **state)
{
    (void)state;
    const char *out = path_in("refused.fur");
    FILE *f = fopen(out, "wb");
    fputs("previous", f);
    fclose(f);
    bake_mesh *m = overlapping_quads();
    bake_desc d = small_desc();
    d.fur_uv = BAKE_FUR_UV_MESH; /* the mesh's UVs or nothing (auto would lay the fur out anew) */
    bake_report *rep = NULL;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, out, &rep, NULL, &err), BAKE_ERR_VALIDATION);
    assert_non_null(rep);
    assert_true(rep->failed);
    assert_non_null(bake_report_finding(rep, BAKE_CHECK_UV_OVERLAP));
    assert_non_null(strstr(err.message, "--force"));
    size_t n;
    uint8_t *d0 = test_slurp(out, &n);
    assert_int_equal(n, 8);
    assert_memory_equal(d0, "previous", 8);
    free(d0);
    bake_report_free(rep);
    /* --force bakes it anyway, and META says so. */
    d.force = 1;
    assert_int_equal(bake_asset(m, &d, out, NULL, NULL, &err), BAKE_OK);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(out, &a, NULL), FUR_OK);
    char *meta = strndup(fur_asset_view(a)->meta, fur_asset_view(a)->meta_size);
    assert_non_null(strstr(meta, "\"forced\":true"));
    free(meta);
    fur_close(a);
    bake_mesh_free(m);
}

/* A NaN position leaves its triangles out of the weld and the edges: even --force
 * refuses it (BAKE_ERR_DATA, naming the first such triangle), and writes nothing. */
static void test_refuses_nonfinite_even_forced(void **state)
{
    (void)state;
    const char *out = path_in("nan.fur");
    remove(out);
    bake_mesh *m = sphere(16);
    /* the first triangle that uses vertex 40 is the one named */
    uint32_t first = UINT32_MAX;
    for (uint32_t t = 0; t < m->triangle_count && first == UINT32_MAX; t++)
        for (int k = 0; k < 3; k++)
            if (m->indices[3 * (size_t)t + k] == 40)
                first = t;
    assert_int_not_equal(first, UINT32_MAX);
    m->positions[3 * 40 + 1] = NAN;
    bake_desc d = small_desc();
    d.force = 1;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, out, NULL, NULL, &err), BAKE_ERR_DATA);
    char want[64];
    snprintf(want, sizeof want, "triangle %u:", first);
    assert_non_null(strstr(err.message, want));
    assert_null(fopen(out, "rb"));
    bake_mesh_free(m);
}

/* A sphere whose UVs sit one tile right and two up: --fix-tiles brings them home,
 * the mesh's own UVs stay in VUVM as read. */
static void test_fix_tiles(void **state)
{
    (void)state;
    bake_mesh *m = sphere(16);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        m->uv[0][2 * v] += 1.0f;
        m->uv[0][2 * v + 1] += 2.0f;
    }
    bake_desc d = small_desc();
    d.fix_tiles = 1;
    bake_stats st;
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, path_in("tiles.fur"), NULL, &st, &err), BAKE_OK);
    assert_int_equal(st.fixed_islands, 1);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(path_in("tiles.fur"), &a, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_non_null(v->mesh_uv); /* the UVs differ: VUVM is written */
    for (uint32_t i = 0; i < v->params->vertex_count; i++) {
        assert_true(v->fur_uv[2 * i] >= 0.0f && v->fur_uv[2 * i] <= 1.0f);
        assert_true(v->fur_uv[2 * i + 1] >= 0.0f && v->fur_uv[2 * i + 1] <= 1.0f);
        assert_true(fabsf(v->mesh_uv[2 * i] - v->fur_uv[2 * i] - 1.0f) < 1e-6f);
        assert_true(fabsf(v->mesh_uv[2 * i + 1] - v->fur_uv[2 * i + 1] - 2.0f) < 1e-6f);
    }
    fur_close(a);
    bake_mesh_free(m);
}

/* A real baked asset: truncation, a flipped bit in a chunk, a newer major: each its own error. */
static void test_corrupted_asset(void **state)
{
    (void)state;
    size_t n;
    uint8_t *d = test_slurp(path_in("det1.fur"), &n);

    fur_asset *a = NULL;
    assert_int_equal(fur_open_memory(d, n / 2, 0, "half", &a, NULL), FUR_ERR_TRUNCATED);
    assert_int_equal(fur_open_memory(d, n, 0, "whole", &a, NULL), FUR_OK);
    uint64_t off = fur_asset_chunk(a, 1)->offset; /* VPOS */
    fur_close(a);
    d[off + 5] ^= 0x10;
    fur_error err = {0};
    assert_int_equal(fur_open_memory(d, n, 0, "flip", &a, &err), FUR_ERR_CHECKSUM);
    assert_non_null(strstr(err.message, "VPOS"));
    d[off + 5] ^= 0x10;
    assert_int_equal(d[8], 2);
    d[8] = 3;
    uint64_t c = fur_checksum(d, 56);
    memcpy(d + 56, &c, 8);
    assert_int_equal(fur_open_memory(d, n, 0, "v3", &a, NULL), FUR_ERR_VERSION);
    free(d);
}

static int find_oiio(struct dl_phdr_info *info, size_t size, void *found)
{
    (void)size;
    if (info->dlpi_name && strstr(info->dlpi_name, "libOpenImageIO"))
        *(int *)found = 1;
    return 0;
}

static int oiio_loaded(void)
{
    int found = 0;
    dl_iterate_phdr(find_oiio, &found);
    return found;
}

/* OpenImageIO (and what it loads) is not part of a process until an image other than a PNG is
 * read: a bake without images leaves it out, and so do --write-maps (PNGs are written in C) and
 * reading its PNGs back; a BMP brings it in. Runs first: nothing in this process has touched an
 * image yet. */
static void test_image_library_on_first_use(void **state)
{
    (void)state;
    assert_false(oiio_loaded());
    bake_mesh *m = sphere(12);
    bake_desc d = small_desc();
    assert_int_equal(bake_asset(m, &d, path_in("noimage.fur"), NULL, NULL, NULL), BAKE_OK);
    assert_false(oiio_loaded());
    mkdir(path_in("maps"), 0755);
    d.write_maps_dir = path_in("maps");
    bake_error err = {0};
    assert_int_equal(bake_asset(m, &d, path_in("maps.fur"), NULL, NULL, &err), BAKE_OK);
    assert_false(oiio_loaded());
    uint32_t w = 0, h = 0;
    uint8_t *rgba = NULL;
    assert_int_equal(bake_image_load(path_in("maps/base.png"), &w, &h, &rgba, &err), BAKE_OK);
    /* one flat colour: one 4x4 block holds it (bake_desc.base_size 0 follows the input) */
    assert_int_equal(w, 4);
    assert_int_equal(h, 4);
    bake_free(rgba);
    assert_false(oiio_loaded());
    /* a 1x1 BMP (24 bits, BGR, the row padded to 4 bytes): (200, 100, 50) */
    static const unsigned char bmp[58] = {'B', 'M', 58, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0,
                                          1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 24, 0, 0, 0, 0, 0, 4, 0, 0, 0,
                                          0x13, 0x0b, 0, 0, 0x13, 0x0b, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                          50, 100, 200, 0};
    assert_int_equal(bake_image_load_memory(bmp, sizeof bmp, "tiny.bmp", &w, &h, &rgba, &err), BAKE_OK);
    assert_true(oiio_loaded());
    assert_int_equal(w, 1);
    assert_int_equal(h, 1);
    assert_int_equal(rgba[0], 200);
    assert_int_equal(rgba[1], 100);
    assert_int_equal(rgba[2], 50);
    assert_int_equal(rgba[3], 255);
    bake_free(rgba);
    bake_mesh_free(m);
}

int main(int argc, char **argv)
{
    snprintf(work, sizeof work, "%s", argc > 1 ? argv[1] : "bake-work");
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_image_library_on_first_use),
        cmocka_unit_test(test_round_trip),      cmocka_unit_test(test_base_colour_orientation),
        cmocka_unit_test(test_base_colour_gltf), cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_refuses_invalid), cmocka_unit_test(test_fix_tiles),
        cmocka_unit_test(test_corrupted_asset), cmocka_unit_test(test_refuses_nonfinite_even_forced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
