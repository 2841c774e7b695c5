/* basecolor.c — the base colour texture, resampled into the fur UV layout.
 *
 * Every triangle is rasterised in fur-UV space; at each covered texel centre
 * the triangle's material colour is looked up: its base colour texture read
 * through the material's own UV set (bilinear, REPEAT, as glTF samples by
 * default), times its base colour factor, in linear light. The fur layout may
 * be the mesh's UVs, their tile-shifted copy, or a layout the bake made (charts
 * moved and turned): the colour always comes through the material's UVs; a
 * triangle without finite ones there (its primitive had no TEXCOORD_n) takes
 * the material's factor alone. Texels no triangle
 * covers are filled from their covered neighbours (a few rings, so mip levels
 * do not bleed background into the fur at UV seams), the rest with the mean.
 * Mips average 2x2 in linear light. Rows run from v = 0 up (GL order).
 */
#include "bake_internal.h"
#include "geom.h"
#include "seams.h"

#include <math.h>
#include <string.h>

static float srgb_to_linear(float c)
{
    return c <= 0.04045f ? c / 12.92f : powf((c + 0.055f) / 1.055f, 2.4f);
}

/* Linear -> sRGB8 through a table over 4096 steps of linear light: exact to the
 * 8-bit output everywhere but in the darkest few values, where it stays within 1. */
#define SRGB_LUT_SIZE 4096
static void srgb_encode_table(uint8_t lut[SRGB_LUT_SIZE + 1])
{
    for (int i = 0; i <= SRGB_LUT_SIZE; i++) {
        float c = (float)i / SRGB_LUT_SIZE;
        float s = c <= 0.0031308f ? c * 12.92f : 1.055f * powf(c, 1.0f / 2.4f) - 0.055f;
        lut[i] = (uint8_t)(s * 255.0f + 0.5f);
    }
}

static uint8_t linear_to_srgb8(const uint8_t lut[SRGB_LUT_SIZE + 1], float c)
{
    c = c < 0 ? 0 : c > 1 ? 1 : c;
    return lut[(int)(c * SRGB_LUT_SIZE + 0.5f)];
}

typedef struct image_ref {
    const uint8_t *rgba;
    uint32_t w, h;
} image_ref;

/* Bilinear, REPEAT, in linear light; uv in glTF convention (v = 0 at the image's first row). */
static void sample(const image_ref *img, const float lut[256], double u, double v, float out[4])
{
    double x = u * img->w - 0.5, y = v * img->h - 0.5;
    double fx = floor(x), fy = floor(y);
    float ax = (float)(x - fx), ay = (float)(y - fy);
    long x0 = (long)fx, y0 = (long)fy;
    float acc[4] = {0, 0, 0, 0};
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            long xi = (x0 + i) % (long)img->w, yi = (y0 + j) % (long)img->h;
            if (xi < 0) xi += img->w;
            if (yi < 0) yi += img->h;
            const uint8_t *p = &img->rgba[((size_t)yi * img->w + (size_t)xi) * 4];
            float wgt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            for (int k = 0; k < 3; k++)
                acc[k] += wgt * lut[p[k]];
            acc[3] += wgt * (p[3] / 255.0f);
        }
    memcpy(out, acc, sizeof acc);
}

/* The colour factor triangle t is drawn with (its material's, or the flat colour), its
 * image (NULL for none) and, when material is not NULL, its material (NULL for none). */
static const bake_image *triangle_paint(const bake_mesh *m, uint32_t t, const float *flat_color, float factor[4],
                                        const bake_material **material_out)
{
    uint32_t prim = m->triangle_primitive ? m->triangle_primitive[t] : 0;
    int32_t mat = prim < m->primitive_count ? m->primitives[prim].material : -1;
    const bake_material *material = mat >= 0 && (uint32_t)mat < m->material_count ? &m->materials[mat] : NULL;
    if (material_out)
        *material_out = material;
    factor[0] = factor[1] = factor[2] = factor[3] = 1;
    if (flat_color)
        memcpy(factor, flat_color, 4 * sizeof *factor);
    else if (material)
        memcpy(factor, material->base_color, 4 * sizeof *factor);
    if (!flat_color && material && material->base_color_image >= 0 &&
        (uint32_t)material->base_color_image < m->image_count && m->images[material->base_color_image].rgba)
        return &m->images[material->base_color_image];
    return NULL;
}

/* 1 with the colour in c when every triangle is painted the same colour without an image. */
static int uniform_color(const bake_mesh *m, const uint8_t *override_rgba, const float *flat_color, float c[4])
{
    if (override_rgba || m->triangle_count == 0)
        return 0;
    if (triangle_paint(m, 0, flat_color, c, NULL))
        return 0;
    for (uint32_t t = 1; t < m->triangle_count; t++) {
        float f[4];
        if (triangle_paint(m, t, flat_color, f, NULL) || memcmp(f, c, sizeof f) != 0)
            return 0;
    }
    return 1;
}

static bake_result fill_uniform(const bake_mesh *m, uint32_t size, const uint8_t enc[SRGB_LUT_SIZE + 1],
                                const float c[4], bake__texture *out, bake_error *err)
{
    uint8_t texel[4];
    for (int k = 0; k < 3; k++)
        texel[k] = linear_to_srgb8(enc, c[k]);
    texel[3] = (uint8_t)((c[3] < 0 ? 0 : c[3] > 1 ? 1 : c[3]) * 255.0f + 0.5f);
    out->size = size;
    out->levels = 1;
    for (uint32_t s = size; s > 1; s >>= 1)
        out->levels++;
    uint32_t s = size;
    for (uint32_t l = 0; l < out->levels; l++, s = s > 1 ? s / 2 : 1) {
        out->level[l] = bake__alloc_large((size_t)s * s, 4);
        if (!out->level[l]) {
            bake__texture_free(out);
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: base colour: out of memory", m->source);
        }
        for (size_t i = 0; i < (size_t)s * s; i++)
            memcpy(&out->level[l][4 * i], texel, 4);
    }
    return BAKE_OK;
}

uint32_t bake__base_color_auto_size(const bake_mesh *m, uint32_t override_w, uint32_t override_h,
                                   const float *flat_color, uint32_t cap)
{
    float c[4];
    if (!override_w && uniform_color(m, NULL, flat_color, c))
        return cap < 4 ? cap : 4; /* one colour: one block holds it */
    uint32_t side = override_w > override_h ? override_w : override_h;
    for (uint32_t t = 0; !override_w && t < m->triangle_count; t++) {
        float f[4];
        const bake_image *im = triangle_paint(m, t, flat_color, f, NULL);
        if (im) {
            side = im->width > side ? im->width : side;
            side = im->height > side ? im->height : side;
        }
    }
    if (side == 0)
        return cap; /* several colours, no image: their borders as sharp as the hair map's */
    uint32_t s = 1;
    while (s < side && s < cap)
        s <<= 1;
    return s;
}

bake_result bake__base_color(const bake_mesh *m, uint32_t fur_uv_set, uint32_t color_uv_set, uint32_t size,
                            const uint8_t *override_rgba, uint32_t override_w, uint32_t override_h,
                            const float *flat_color, bake__texture *out, bake_error *err)
{
    return bake__base_color_cut(m, fur_uv_set, color_uv_set, size, override_rgba, override_w, override_h, flat_color,
                               NULL, out, err);
}

bake_result bake__base_color_cut(const bake_mesh *m, uint32_t fur_uv_set, uint32_t color_uv_set, uint32_t size,
                                const uint8_t *override_rgba, uint32_t override_w, uint32_t override_h,
                                const float *flat_color, const bake__seam_cuts *cuts, bake__texture *out,
                                bake_error *err)
{
    memset(out, 0, sizeof *out);
    if (size < 1 || size > FUR_MAX_TEXTURE_SIDE || (size & (size - 1)))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "%s: base colour size %u is not a power of two",
                              m->source, size);
    float lut[256];
    for (int i = 0; i < 256; i++)
        lut[i] = srgb_to_linear(i / 255.0f);
    uint8_t enc[SRGB_LUT_SIZE + 1];
    srgb_encode_table(enc);
    const size_t texels = (size_t)size * size;
    /* One colour for the whole mesh (no image, one base colour factor or a flat
     * colour): every texel and every level is that colour, so nothing needs to be
     * drawn. On a 1M-triangle mesh at 2048^2 that is most of this stage's time. */
    float uniform[4];
    if (uniform_color(m, override_rgba, flat_color, uniform))
        return fill_uniform(m, size, enc, uniform, out, err);
    float *lin = bake__alloc_large(texels, 4 * sizeof(float));
    uint8_t *covered = bake__alloc_large(texels, 1);
    if (lin)
        memset(lin, 0, texels * 4 * sizeof(float));
    if (covered)
        memset(covered, 0, texels);
    if (!lin || !covered) {
        bake_free(lin);
        bake_free(covered);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: base colour: out of memory", m->source);
    }
    const float *fuv = m->uv[fur_uv_set];
    const float *cuv = color_uv_set < m->uv_set_count && color_uv_set < BAKE_MAX_UV_SETS && m->uv[color_uv_set]
                           ? m->uv[color_uv_set] : fuv;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        float factor[4];
        const bake_material *material;
        const bake_image *im = triangle_paint(m, t, flat_color, factor, &material);
        image_ref img = {0};
        const float *tuv = fuv;
        if (override_rgba) {
            img = (image_ref){override_rgba, override_w, override_h};
            tuv = cuv;
        } else if (im && material->base_color_uv < m->uv_set_count && m->uv[material->base_color_uv]) {
            /* Only through the texture's own UVs: a mesh without them (its fur laid
             * out by the bake) gets the factor alone, never the image read through
             * a layout it was not painted in. */
            img = (image_ref){im->rgba, im->width, im->height};
            tuv = m->uv[material->base_color_uv];
        }
        const uint32_t *ix = &m->indices[3 * (size_t)t];
        /* No UV here (NaN where the importer found no TEXCOORD_n for this
         * triangle's primitive, or a broken value): the factor alone, never
         * the image read at NaN. */
        if (img.rgba && !bake__corner_uvs_finite(tuv, ix))
            img.rgba = NULL;
        double px[3], py[3];
        for (int k = 0; k < 3; k++) {
            px[k] = fuv[2 * (size_t)ix[k]] * size;
            py[k] = fuv[2 * (size_t)ix[k] + 1] * size;
        }
        double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
        if (!(fabs(area) > 0) || !isfinite(area))
            continue;
        long x0 = (long)floor(fmin(px[0], fmin(px[1], px[2]))), x1 = (long)ceil(fmax(px[0], fmax(px[1], px[2])));
        long y0 = (long)floor(fmin(py[0], fmin(py[1], py[2]))), y1 = (long)ceil(fmax(py[0], fmax(py[1], py[2])));
        if (x0 < 0) x0 = 0;
        if (y0 < 0) y0 = 0;
        if (x1 > (long)size - 1) x1 = (long)size - 1;
        if (y1 > (long)size - 1) y1 = (long)size - 1;
        for (long y = y0; y <= y1; y++)
            for (long x = x0; x <= x1; x++) {
                double cx = x + 0.5, cy = y + 0.5;
                double w0 = ((px[1] - cx) * (py[2] - cy) - (px[2] - cx) * (py[1] - cy)) / area;
                double w1 = ((px[2] - cx) * (py[0] - cy) - (px[0] - cx) * (py[2] - cy)) / area;
                double w2 = 1.0 - w0 - w1;
                const double eps = -1e-9;
                if (w0 < eps || w1 < eps || w2 < eps)
                    continue;
                float c[4] = {1, 1, 1, 1};
                if (img.rgba) {
                    double u = w0 * tuv[2 * (size_t)ix[0]] + w1 * tuv[2 * (size_t)ix[1]] + w2 * tuv[2 * (size_t)ix[2]];
                    double v = w0 * tuv[2 * (size_t)ix[0] + 1] + w1 * tuv[2 * (size_t)ix[1] + 1] +
                               w2 * tuv[2 * (size_t)ix[2] + 1];
                    sample(&img, lut, u, v, c);
                }
                float *d = &lin[4 * ((size_t)y * size + (size_t)x)];
                for (int k = 0; k < 4; k++)
                    d[k] = c[k] * factor[k];
                covered[(size_t)y * size + (size_t)x] = 1;
            }
    }
    /* A layout of the bake's own: the far chart's colour over each cut first (seams.h). */
    if (cuts) {
        bake_result r = bake__seams_color(m, cuts, size, lin, covered, err);
        if (r != BAKE_OK) {
            bake_free(lin);
            bake_free(covered);
            return r;
        }
    }
    /* Fill uncovered texels from covered neighbours, ring by ring: each ring
     * visits only the texels next to the last one (a frontier list). */
    uint32_t *front = NULL, *next = NULL;
    size_t nfront = 0;
    {
        size_t cap = 0;
        for (uint32_t y = 0; y < size; y++)
            for (uint32_t x = 0; x < size; x++) {
                size_t i = (size_t)y * size + x;
                if (covered[i])
                    continue;
                int near = 0;
                for (int dy = -1; dy <= 1 && !near; dy++)
                    for (int dx = -1; dx <= 1 && !near; dx++) {
                        long nx = (long)x + dx, ny = (long)y + dy;
                        near = nx >= 0 && ny >= 0 && nx < (long)size && ny < (long)size &&
                               covered[(size_t)ny * size + (size_t)nx] == 1;
                    }
                if (!near)
                    continue;
                if (nfront == cap) {
                    cap = cap ? 2 * cap : 4096;
                    uint32_t *g = bake__realloc(front, cap * sizeof *g);
                    if (!g)
                        break;
                    front = g;
                }
                front[nfront++] = (uint32_t)i;
                covered[i] = 3; /* queued */
            }
    }
    for (int ring = 0; ring < 8 && nfront; ring++) {
        for (size_t f = 0; f < nfront; f++) {
            size_t i = front[f];
            uint32_t x = (uint32_t)(i % size), y = (uint32_t)(i / size);
            float acc[4] = {0, 0, 0, 0};
            int n = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    long nx = (long)x + dx, ny = (long)y + dy;
                    if (nx < 0 || ny < 0 || nx >= (long)size || ny >= (long)size)
                        continue;
                    size_t j = (size_t)ny * size + (size_t)nx;
                    if (covered[j] == 1) {
                        for (int k = 0; k < 4; k++)
                            acc[k] += lin[4 * j + k];
                        n++;
                    }
                }
            for (int k = 0; k < 4; k++)
                lin[4 * i + k] = n ? acc[k] / (float)n : 0.0f;
        }
        /* The ring becomes a source; its uncovered neighbours form the next. */
        size_t nnext = 0, cap = nfront * 2 + 16;
        bake_free(next);
        next = bake__malloc(cap * sizeof *next);
        for (size_t f = 0; f < nfront; f++)
            covered[front[f]] = 1;
        for (size_t f = 0; next && f < nfront; f++) {
            size_t i = front[f];
            uint32_t x = (uint32_t)(i % size), y = (uint32_t)(i / size);
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    long nx = (long)x + dx, ny = (long)y + dy;
                    if (nx < 0 || ny < 0 || nx >= (long)size || ny >= (long)size)
                        continue;
                    size_t j = (size_t)ny * size + (size_t)nx;
                    if (covered[j])
                        continue;
                    if (nnext == cap) {
                        cap *= 2;
                        uint32_t *g = bake__realloc(next, cap * sizeof *g);
                        if (!g)
                            break;
                        next = g;
                    }
                    covered[j] = 3;
                    next[nnext++] = (uint32_t)j;
                }
        }
        uint32_t *t = front;
        front = next;
        next = t;
        nfront = next ? nnext : 0;
    }
    for (size_t f = 0; f < nfront; f++)
        covered[front[f]] = 0; /* queued but never filled */
    bake_free(front);
    bake_free(next);
    double mean[4] = {0, 0, 0, 0};
    size_t ncov = 0;
    for (size_t i = 0; i < texels; i++)
        if (covered[i]) {
            for (int k = 0; k < 4; k++)
                mean[k] += lin[4 * i + k];
            ncov++;
        }
    for (size_t i = 0; i < texels; i++)
        if (!covered[i])
            for (int k = 0; k < 4; k++)
                lin[4 * i + k] = ncov ? (float)(mean[k] / (double)ncov) : 1.0f;

    /* Levels, averaged in linear light, encoded to sRGB8. */
    out->size = size;
    uint32_t levels = 1;
    for (uint32_t s = size; s > 1; s >>= 1)
        levels++;
    out->levels = levels;
    uint32_t s = size;
    bake_result r = BAKE_OK;
    for (uint32_t l = 0; l < levels; l++) {
        out->level[l] = bake__alloc_large((size_t)s * s, 4);
        if (!out->level[l]) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: base colour: out of memory", m->source);
            break;
        }
        for (size_t i = 0; i < (size_t)s * s; i++) {
            for (int k = 0; k < 3; k++)
                out->level[l][4 * i + k] = linear_to_srgb8(enc, lin[4 * i + k]);
            float a = lin[4 * i + 3];
            out->level[l][4 * i + 3] = (uint8_t)((a < 0 ? 0 : a > 1 ? 1 : a) * 255.0f + 0.5f);
        }
        if (s == 1)
            break;
        uint32_t n = s / 2;
        for (uint32_t y = 0; y < n; y++)
            for (uint32_t x = 0; x < n; x++)
                for (int k = 0; k < 4; k++) {
                    const float *a = &lin[4 * ((size_t)(2 * y) * s + 2 * x) + k];
                    const float *b = &lin[4 * ((size_t)(2 * y + 1) * s + 2 * x) + k];
                    lin[4 * ((size_t)y * n + x) + k] = 0.25f * (a[0] + a[4] + b[0] + b[4]);
                }
        s = n;
    }
    bake_free(lin);
    bake_free(covered);
    if (r != BAKE_OK)
        bake__texture_free(out);
    return r;
}

void bake__texture_free(bake__texture *t)
{
    for (int l = 0; l < 16; l++)
        bake_free(t->level[l]);
    memset(t, 0, sizeof *t);
}
