/* synth.c — see synth.h. */
#include "synth.h"

#include "fur/fur.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI_F 3.14159265358979f

typedef struct half_edge {
    uint32_t v0, v1, face;
} half_edge;

static int cmp_half_edge(const void *pa, const void *pb)
{
    const half_edge *a = pa, *b = pb;
    if (a->v0 != b->v0)
        return a->v0 < b->v0 ? -1 : 1;
    if (a->v1 != b->v1)
        return a->v1 < b->v1 ? -1 : 1;
    return a->face < b->face ? -1 : a->face > b->face;
}

/* xorshift32: reproducible from the seed, no global state. */
static float rnd(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return (float)(x >> 8) * (1.0f / 16777216.0f);
}

static void face_normal(const float *P, const uint32_t *t, float n[3])
{
    const float *a = P + 3 * t[0], *b = P + 3 * t[1], *c = P + 3 * t[2];
    float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        n[k] = l > 0 ? n[k] / l : 0;
}

/* Mip levels that keep hairs: each coarser texel takes the tallest of its four. */
static void hair_mips(uint8_t **lv, uint32_t size, uint32_t levels)
{
    for (uint32_t l = 1; l < levels; l++) {
        uint32_t s = size >> l, ps = size >> (l - 1);
        for (uint32_t y = 0; y < s; y++)
            for (uint32_t x = 0; x < s; x++) {
                const uint8_t *best = NULL;
                for (uint32_t k = 0; k < 4; k++) {
                    const uint8_t *t = lv[l - 1] + 2 * ((2 * y + k / 2) * ps + 2 * x + k % 2);
                    if (!best || t[0] > best[0] || (t[0] == best[0] && t[1] < best[1]))
                        best = t;
                }
                memcpy(lv[l] + 2 * (y * s + x), best, 2);
            }
    }
}

static void color_mips(uint8_t **lv, uint32_t size, uint32_t levels)
{
    for (uint32_t l = 1; l < levels; l++) {
        uint32_t s = size >> l, ps = size >> (l - 1);
        for (uint32_t y = 0; y < s; y++)
            for (uint32_t x = 0; x < s; x++)
                for (int c = 0; c < 4; c++) {
                    unsigned sum = 0;
                    for (uint32_t k = 0; k < 4; k++)
                        sum += lv[l - 1][4 * ((2 * y + k / 2) * ps + 2 * x + k % 2) + c];
                    lv[l][4 * (y * s + x) + c] = (uint8_t)((sum + 2) / 4);
                }
    }
}

static uint32_t log2u(uint32_t v)
{
    uint32_t l = 0;
    while ((1u << l) < v)
        l++;
    return l;
}

int synth_sphere_write(const synth_sphere_desc *in, const char *path, char *err, size_t err_size)
{
    synth_sphere_desc d = *in;
    if (!d.segments)
        d.segments = 48;
    if (!d.rings)
        d.rings = d.segments / 2 > 2 ? d.segments / 2 : 3;
    if (d.radius <= 0)
        d.radius = 1;
    if (d.hair_length <= 0)
        d.hair_length = 0.15f * d.radius;
    if (d.hair_radius <= 0)
        d.hair_radius = 0.012f * d.radius;
    if (d.coverage <= 0)
        d.coverage = 0.33f;
    if (d.length_variation <= 0)
        d.length_variation = 0.3f;
    if (d.taper <= 0)
        d.taper = 0.6f;
    if (!d.hair_size)
        d.hair_size = 1024;
    if (!d.fin_segments)
        d.fin_segments = 4;
    static const uint8_t brown[4] = {150, 96, 56, 255}, white[4] = {235, 235, 230, 255};
    if (!d.color_a[3])
        memcpy(d.color_a, brown, 4);
    if (!d.color_b[3])
        memcpy(d.color_b, white, 4);
    if (d.hair_size & (d.hair_size - 1) || d.hair_size > 8192 || d.segments < 3) {
        snprintf(err, err_size, "synth: bad hair size or segment count");
        return -1;
    }

    const uint32_t S = d.segments, R = d.rings;
    const uint32_t V = (R + 1) * (S + 1), T = 2 * S * R - 2 * S, W = 2 + (R - 1) * S;
    float *pos = malloc(12ull * V), *nrm = malloc(12ull * V), *tan = malloc(16ull * V),
          *uv = malloc(8ull * V);
    uint32_t *tri = malloc(12ull * T), *weld = malloc(4ull * V);
    half_edge *he = malloc(sizeof *he * 3ull * T);
    fur_edge *edges = malloc(sizeof *edges * 3ull * T);
    fur_fin *fins = malloc(sizeof *fins * 3ull * T);
    const uint32_t HS = d.hair_size, HL = log2u(HS) + 1;
    const uint32_t BS = 256, BL = log2u(BS) + 1;
    uint8_t *hl[16] = {0}, *bl[16] = {0};
    int ok = pos && nrm && tan && uv && tri && weld && he && edges && fins;
    for (uint32_t l = 0; ok && l < HL; l++)
        ok = (hl[l] = malloc(2ull * (HS >> l) * (HS >> l))) != NULL;
    for (uint32_t l = 0; ok && l < BL; l++)
        ok = (bl[l] = malloc(4ull * (BS >> l) * (BS >> l))) != NULL;
    uint8_t *hair_chunk = NULL, *base_chunk = NULL;
    int rc = -1;
    if (!ok) {
        snprintf(err, err_size, "synth: out of memory");
        goto done;
    }

    /* Vertices: ring i (theta = pi i / R, from the north pole), segment j; u = j / S,
     * v = i / R. The seam column j = S and the poles are separate vertices, welded. */
    for (uint32_t i = 0; i <= R; i++)
        for (uint32_t j = 0; j <= S; j++) {
            uint32_t k = i * (S + 1) + j;
            float th = PI_F * (float)i / (float)R, ph = 2 * PI_F * (float)j / (float)S;
            float n[3] = {sinf(th) * cosf(ph), cosf(th), sinf(th) * sinf(ph)};
            if (i == 0 || i == R)
                n[0] = n[2] = 0, n[1] = i == 0 ? 1.0f : -1.0f;
            for (int c = 0; c < 3; c++) {
                nrm[3 * k + c] = n[c];
                pos[3 * k + c] = d.radius * n[c];
            }
            /* dP/du direction; dP/dv = dP/dtheta = cross(n, t): handedness +1. */
            tan[4 * k + 0] = -sinf(ph);
            tan[4 * k + 1] = 0;
            tan[4 * k + 2] = cosf(ph);
            tan[4 * k + 3] = 1;
            uv[2 * k] = (float)j / (float)S;
            uv[2 * k + 1] = (float)i / (float)R;
            if (i == 0 || i == R) /* pole vertices sit in the middle of their triangle's column */
                uv[2 * k] = ((float)j + 0.5f) / (float)S;
            weld[k] = i == 0 ? 0 : i == R ? W - 1 : 1 + (i - 1) * S + j % S;
        }
    uint32_t t = 0;
    for (uint32_t i = 0; i < R; i++)
        for (uint32_t j = 0; j < S; j++) {
            uint32_t a = i * (S + 1) + j, b = a + 1, c = a + S + 1, e = c + 1;
            if (i != 0) { /* (a, b, c): CCW seen from outside */
                tri[3 * t] = a, tri[3 * t + 1] = b, tri[3 * t + 2] = c;
                t++;
            }
            if (i != R - 1) {
                tri[3 * t] = b, tri[3 * t + 1] = e, tri[3 * t + 2] = c;
                t++;
            }
        }

    /* Welded edges with their faces (FORMAT.md "EDGE"), sorted by (v0, v1). */
    for (uint32_t f = 0; f < T; f++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = weld[tri[3 * f + k]], b = weld[tri[3 * f + (k + 1) % 3]];
            he[3 * f + k] = (half_edge){a < b ? a : b, a < b ? b : a, f};
        }
    qsort(he, 3ull * T, sizeof *he, cmp_half_edge);
    uint32_t E = 0;
    for (uint32_t h = 0; h < 3 * T;) {
        uint32_t g = h;
        while (g < 3 * T && he[g].v0 == he[h].v0 && he[g].v1 == he[h].v1)
            g++;
        fur_edge *ed = &edges[E];
        *ed = (fur_edge){he[h].v0, he[h].v1, he[h].face, g - h > 1 ? he[h + 1].face : FUR_NO_FACE};
        fur_fin *fn = &fins[E];
        memset(fn, 0, sizeof *fn);
        fn->edge = E;
        const uint32_t *f0 = tri + 3 * ed->f0;
        for (int k = 0; k < 3; k++) {
            if (weld[f0[k]] == ed->v0)
                fn->va = f0[k];
            if (weld[f0[k]] == ed->v1)
                fn->vb = f0[k];
        }
        fn->flags = (ed->f1 == FUR_NO_FACE ? FUR_FIN_BOUNDARY : 0) |
                    (g - h > 2 ? FUR_FIN_NONMANIFOLD : 0);
        face_normal(pos, f0, fn->n0);
        if (ed->f1 != FUR_NO_FACE)
            face_normal(pos, tri + 3 * ed->f1, fn->n1);
        else
            memcpy(fn->n1, fn->n0, sizeof fn->n1);
        float dl = 0;
        for (int c = 0; c < 3; c++) {
            float x = pos[3 * fn->va + c] - pos[3 * fn->vb + c];
            dl += x * x;
        }
        fn->length = sqrtf(dl);
        memcpy(fn->uva, uv + 2 * fn->va, 8);
        memcpy(fn->uvb, uv + 2 * fn->vb, 8);
        E++;
        h = g;
    }

    /* Hair-height texture: discs around uniformly placed roots. */
    for (uint64_t i = 0; i < (uint64_t)HS * HS; i++)
        hl[0][2 * i] = 0, hl[0][2 * i + 1] = 255;
    uint32_t seed = d.seed * 2654435761u + 0x9E3779B9u;
    if (!seed)
        seed = 1;
    float r = d.hair_radius;
    uint32_t hairs = (uint32_t)(d.coverage * 4.0f * d.radius * d.radius / (r * r));
    for (uint32_t n = 0; n < hairs; n++) {
        float y = 2 * rnd(&seed) - 1, u0 = rnd(&seed);
        float height = 1.0f - d.length_variation * rnd(&seed);
        float th = acosf(y), st = sinf(th);
        float cx = u0 * (float)HS, cy = th / PI_F * (float)HS;
        float wx = 2 * PI_F * d.radius * (st > 1e-3f ? st : 1e-3f) / (float)HS; /* world per texel */
        float wy = PI_F * d.radius / (float)HS;
        int rx = (int)ceilf(r / wx), ry = (int)ceilf(r / wy);
        if (rx > (int)HS / 2)
            rx = (int)HS / 2;
        uint8_t hr = (uint8_t)lrintf(height * 255.0f);
        hr = hr ? hr : 1;
        for (int ty = (int)floorf(cy) - ry; ty <= (int)floorf(cy) + ry; ty++) {
            if (ty < 0 || ty >= (int)HS)
                continue;
            for (int tx = (int)floorf(cx) - rx; tx <= (int)floorf(cx) + rx; tx++) {
                float dx = ((float)tx + 0.5f - cx) * wx, dy = ((float)ty + 0.5f - cy) * wy;
                float dd = sqrtf(dx * dx + dy * dy) / r;
                if (dd >= 1.0f)
                    continue;
                uint32_t x = (uint32_t)((tx % (int)HS + (int)HS) % (int)HS);
                uint8_t *tx8 = hl[0] + 2 * ((uint64_t)ty * HS + x);
                if (hr > tx8[0]) {
                    tx8[0] = hr;
                    tx8[1] = (uint8_t)lrintf(dd * 255.0f);
                }
            }
        }
    }
    hair_mips(hl, HS, HL);
    for (uint32_t y = 0; y < BS; y++)
        for (uint32_t x = 0; x < BS; x++)
            memcpy(bl[0] + 4 * (y * BS + x), d.two_colors && y >= BS / 2 ? d.color_b : d.color_a, 4);
    color_mips(bl, BS, BL);

    uint64_t hs = fur_texture_encode(HS, HS, HL, FUR_TEXTURE_RG8, (const uint8_t *const *)hl, NULL);
    uint64_t bs = fur_texture_encode(BS, BS, BL, FUR_TEXTURE_RGBA8, (const uint8_t *const *)bl, NULL);
    hair_chunk = malloc(hs);
    base_chunk = malloc(bs);
    if (!hair_chunk || !base_chunk) {
        snprintf(err, err_size, "synth: out of memory");
        goto done;
    }
    fur_texture_encode(HS, HS, HL, FUR_TEXTURE_RG8, (const uint8_t *const *)hl, hair_chunk);
    fur_texture_encode(BS, BS, BL, FUR_TEXTURE_RGBA8, (const uint8_t *const *)bl, base_chunk);

    fur_params p;
    memset(&p, 0, sizeof p);
    p.vertex_count = V;
    p.triangle_count = T;
    p.welded_count = W;
    p.edge_count = E;
    p.fin_count = E;
    p.fin_segments = d.fin_segments;
    p.hair_length = d.hair_length;
    p.hair_radius = d.hair_radius;
    p.density = (float)hairs / (4 * PI_F * d.radius * d.radius);
    p.length_variation = d.length_variation;
    p.taper = d.taper;
    p.seed = d.seed;
    for (int c = 0; c < 3; c++)
        p.bounds_min[c] = -d.radius, p.bounds_max[c] = d.radius;
    char meta[160];
    snprintf(meta, sizeof meta, "{\"tool\":\"furview synth\",\"segments\":%u,\"rings\":%u}", S, R);

    fur_writer *w = NULL;
    fur_error fe;
    if (fur_writer_create(path, &w, &fe) != FUR_OK) {
        snprintf(err, err_size, "%s", fe.message);
        goto done;
    }
    const struct { uint32_t type; const void *data; uint64_t size; } chunks[] = {
        {FUR_CHUNK_PARM, &p, sizeof p},          {FUR_CHUNK_VPOS, pos, 12ull * V},
        {FUR_CHUNK_VNRM, nrm, 12ull * V},        {FUR_CHUNK_VTAN, tan, 16ull * V},
        {FUR_CHUNK_VUVF, uv, 8ull * V},          {FUR_CHUNK_TIDX, tri, 12ull * T},
        {FUR_CHUNK_WELD, weld, 4ull * V},        {FUR_CHUNK_EDGE, edges, 16ull * E},
        {FUR_CHUNK_FINS, fins, 64ull * E},       {FUR_CHUNK_HAIR, hair_chunk, hs},
        {FUR_CHUNK_BASE, base_chunk, bs},        {FUR_CHUNK_META, meta, strlen(meta)},
    };
    for (size_t i = 0; i < sizeof chunks / sizeof chunks[0]; i++) {
        uint32_t flags = chunks[i].type == FUR_CHUNK_META ? 0 : FUR_CHUNK_REQUIRED;
        if (fur_writer_add(w, chunks[i].type, flags, chunks[i].data, chunks[i].size, &fe) != FUR_OK) {
            snprintf(err, err_size, "%s", fe.message);
            fur_writer_abort(w);
            goto done;
        }
    }
    if (fur_writer_commit(w, &fe) != FUR_OK) {
        snprintf(err, err_size, "%s", fe.message);
        goto done;
    }
    rc = 0;
done:
    free(pos), free(nrm), free(tan), free(uv), free(tri), free(weld), free(he), free(edges),
        free(fins), free(hair_chunk), free(base_chunk);
    for (int l = 0; l < 16; l++)
        free(hl[l]), free(bl[l]);
    return rc;
}
