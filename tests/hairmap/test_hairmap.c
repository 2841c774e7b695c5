/* test_hairmap.c — the hair-height texture (bake/hairmap.h, FORMAT.md "HAIR").
 *
 * Every expectation comes from the test meshes' own geometry (their UV
 * stretch, their areas) or from the texel rules in FORMAT.md, never from a
 * previous run: hairs are found in the texture as connected components of
 * R > 0 texels and measured there.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bake/bake.h"

#define PI 3.14159265358979323846

/* A 2 x 1 world plane (z = 0) cut at x = 1 into two halves of equal world
 * area; the left half maps to u in [0, split], the right to [split, 1], v = y.
 * nq x nq quads per half. split = 1/9 stretches the halves 1:8 against each other. */
static bake_mesh *make_plane(double split, uint32_t nq)
{
    uint32_t nx = 2 * nq, ny = nq;
    bake_mesh *m = bake_mesh_create("test:plane", (nx + 1) * (ny + 1), 2 * nx * ny, BAKE_MESH_NORMALS,
                                    1, 1, 1, 0);
    assert_non_null(m);
    for (uint32_t j = 0; j <= ny; j++)
        for (uint32_t i = 0; i <= nx; i++) {
            uint32_t v = j * (nx + 1) + i;
            double x = 2.0 * i / nx, y = (double)j / ny;
            double u = x <= 1 ? x * split : split + (x - 1) * (1 - split);
            m->positions[3 * v] = (float)x;
            m->positions[3 * v + 1] = (float)y;
            m->positions[3 * v + 2] = 0;
            m->normals[3 * v + 2] = 1;
            m->uv[0][2 * v] = (float)u;
            m->uv[0][2 * v + 1] = (float)y;
        }
    uint32_t *t = m->indices;
    for (uint32_t j = 0; j < ny; j++)
        for (uint32_t i = 0; i < nx; i++) {
            uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
            t += 6;
        }
    m->primitives[0].triangle_count = m->triangle_count;
    return m;
}

/* u texels per world unit in each half, v texels per world unit: from the plane's layout. */
static double texels_per_x(double split, uint32_t size, int right)
{
    return size * (right ? 1 - split : split);
}

/* ---- connected components of R > 0 (4-neighbourhood) ---------------------- */

typedef struct blob {
    uint32_t n;
    double sx, sy, sxx, syy, sxy; /* sums over texel centres */
    uint32_t x0, x1, y0, y1;
    int single_r;                 /* all texels one R (one hair, when heights vary) */
    uint8_t r, centre_r, min_g, max_g;
    uint32_t first;               /* a texel of it, for revisiting */
} blob;

typedef struct blobs {
    blob *b;
    uint32_t count;
    int32_t *label; /* per texel, -1 = no hair */
} blobs;

static void find_blobs(const uint8_t *tex, uint32_t size, blobs *out)
{
    size_t n = (size_t)size * size;
    out->label = malloc(n * sizeof *out->label);
    uint32_t *stack = malloc(n * sizeof *stack);
    uint32_t cap = 1024;
    out->b = malloc(cap * sizeof *out->b);
    out->count = 0;
    assert_non_null(out->label);
    assert_non_null(stack);
    assert_non_null(out->b);
    for (size_t i = 0; i < n; i++)
        out->label[i] = -1;
    for (uint32_t s = 0; s < n; s++) {
        if (!tex[2 * s] || out->label[s] >= 0)
            continue;
        if (out->count == cap) {
            cap *= 2;
            out->b = realloc(out->b, cap * sizeof *out->b);
            assert_non_null(out->b);
        }
        blob *b = &out->b[out->count];
        memset(b, 0, sizeof *b);
        b->x0 = b->y0 = UINT32_MAX;
        b->single_r = 1;
        b->r = tex[2 * s];
        b->min_g = 255;
        b->first = s;
        size_t top = 0;
        stack[top++] = s;
        out->label[s] = (int32_t)out->count;
        while (top) {
            uint32_t p = stack[--top], x = p % size, y = p / size;
            const uint8_t *t = &tex[2 * p];
            double cx = x + 0.5, cy = y + 0.5;
            b->n++;
            b->sx += cx, b->sy += cy, b->sxx += cx * cx, b->syy += cy * cy, b->sxy += cx * cy;
            b->x0 = x < b->x0 ? x : b->x0, b->x1 = x > b->x1 ? x : b->x1;
            b->y0 = y < b->y0 ? y : b->y0, b->y1 = y > b->y1 ? y : b->y1;
            if (t[0] != b->r)
                b->single_r = 0;
            if (t[1] < b->min_g)
                b->min_g = t[1], b->centre_r = t[0];
            if (t[1] > b->max_g)
                b->max_g = t[1];
            uint32_t nb[4];
            int k = 0;
            if (x > 0) nb[k++] = p - 1;
            if (x + 1 < size) nb[k++] = p + 1;
            if (y > 0) nb[k++] = p - size;
            if (y + 1 < size) nb[k++] = p + size;
            for (int i = 0; i < k; i++)
                if (tex[2 * nb[i]] && out->label[nb[i]] < 0) {
                    out->label[nb[i]] = (int32_t)out->count;
                    stack[top++] = nb[i];
                }
        }
        out->count++;
    }
    free(stack);
}

static void free_blobs(blobs *b)
{
    free(b->b);
    free(b->label);
}

static int blob_inside(const blob *b, uint32_t size)
{
    return b->x0 > 0 && b->y0 > 0 && b->x1 + 1 < size && b->y1 + 1 < size;
}

static bake_hair_map *generate(const bake_mesh *m, const bake_hair_desc *d)
{
    bake_hair_map *map = NULL;
    bake_error err = {0};
    bake_result r = bake_hair_generate(m, d, &map, &err);
    if (r != BAKE_OK)
        fail_msg("bake_hair_generate: %s", err.message);
    assert_non_null(map);
    return map;
}

/* ---- density under UV stretch (the acceptance test) ---------------- */

static void test_density_under_stretch(void **state)
{
    (void)state;
    const double split = 1.0 / 9;
    bake_mesh *m = make_plane(split, 16);
    bake_hair_desc d = {.size = 4096, .density = 300, .length = 1, .radius = 0.004, .seed = 7};
    bake_hair_map *map = generate(m, &d);
    /* floor + Bernoulli per triangle: the count is density * area = 600 give or take
     * the Bernoulli draws (sd ~ 11 over 1024 triangles) */
    assert_in_range(map->hair_count, 560, 640);
    blobs bl;
    find_blobs(map->level[0], map->size, &bl);
    uint32_t count[2] = {0, 0};
    for (uint32_t i = 0; i < bl.count; i++)
        count[bl.b[i].sx / bl.b[i].n / map->size >= split]++;
    /* each half is 1 x 1 world units; its UV area is split or 1 - split */
    double world[2] = {1.0, 1.0};
    double dl = count[0] / world[0], dr = count[1] / world[1];
    print_message("hairs per world unit^2: left %.1f right %.1f (placed %llu, blobs %u, want 300)\n",
                  dl, dr, (unsigned long long)map->hair_count, bl.count);
    assert_true(fabs(dl / dr - 1) < 0.10);
    /* and both near the asked density (a few hairs merge into one blob) */
    assert_true(dl > 0.85 * 300 && dl < 1.05 * 300);
    assert_true(dr > 0.85 * 300 && dr < 1.05 * 300);
    free_blobs(&bl);
    bake_hair_map_free(map);
    bake_mesh_free(m);
}

/* ---- roundness on the surface, G --------------------------------------------- */

/* One hair's footprint: its texel covariance against that of the ellipse the
 * plane's UV stretch predicts (a filled ellipse with semi-axes a, b has
 * variances a^2/4, b^2/4). */
static void test_roundness(void **state)
{
    (void)state;
    const double split = 1.0 / 9;
    const uint32_t size = 2048;
    const double radius = 0.02;
    bake_mesh *m = make_plane(split, 4);
    bake_hair_desc d = {.size = size, .density = 15, .length = 1, .length_variation = 1,
                        .radius = radius, .seed = 11};
    bake_hair_map *map = generate(m, &d);
    blobs bl;
    find_blobs(map->level[0], size, &bl);
    int measured[2] = {0, 0};
    double aspect_sum[2] = {0, 0};
    for (uint32_t i = 0; i < bl.count; i++) {
        const blob *b = &bl.b[i];
        if (!b->single_r || !blob_inside(b, size))
            continue; /* two hairs merged, or clipped by the border */
        double split_x = split * size;
        int right;
        if (b->x1 + 1.0 < split_x)
            right = 0;
        else if (b->x0 > split_x + 1.0)
            right = 1;
        else
            continue; /* straddles the cut between the two stretches */
        double mx = b->sx / b->n, my = b->sy / b->n;
        double vx = b->sxx / b->n - mx * mx, vy = b->syy / b->n - my * my;
        double cxy = b->sxy / b->n - mx * my;
        double au = radius * texels_per_x(split, size, right), av = radius * size;
        double su = 2 * sqrt(vx), sv = 2 * sqrt(vy);
        assert_true(fabs(su / au - 1) < 0.15);
        assert_true(fabs(sv / av - 1) < 0.15);
        assert_true(fabs((sv / su) / (av / au) - 1) < 0.15);
        assert_true(fabs(cxy) < 0.05 * sqrt(vx * vy));
        /* the disc's area: pi a b texels */
        assert_true(fabs(b->n / (PI * au * av) - 1) < 0.15);
        measured[right]++;
        aspect_sum[right] += sv / su;

        /* G: world distance to the axis / radius * 255, the axis at the blob's centroid */
        uint8_t min_g = 255, max_g = 0;
        double worst = 0;
        for (uint32_t y = b->y0; y <= b->y1; y++)
            for (uint32_t x = b->x0; x <= b->x1; x++) {
                if (bl.label[y * size + x] != (int32_t)i)
                    continue;
                uint8_t g = map->level[0][2 * ((size_t)y * size + x) + 1];
                double wx = (x + 0.5 - mx) / texels_per_x(split, size, right);
                double wy = (y + 0.5 - my) / size;
                double want = 255 * sqrt(wx * wx + wy * wy) / radius;
                double e = fabs(g - (want > 255 ? 255 : want));
                worst = e > worst ? e : worst;
                min_g = g < min_g ? g : min_g;
                max_g = g > max_g ? g : max_g;
            }
        /* the centroid sits within ~0.2 texel of the root: 255 * 0.2 / au at most */
        assert_true(worst < 3 + 255 * 0.25 / au);
        assert_true(min_g <= 255 * 0.75 / au + 1);
        assert_true(max_g >= 255 * (1 - 1.0 / au));
    }
    print_message("round on the surface: %d hairs left, mean aspect v/u %.3f (want 9), "
                  "%d right, %.3f (want 1.125)\n",
                  measured[0], aspect_sum[0] / measured[0], measured[1],
                  aspect_sum[1] / measured[1]);
    assert_true(measured[0] >= 5);
    assert_true(measured[1] >= 5);
    free_blobs(&bl);
    bake_hair_map_free(map);
    bake_mesh_free(m);
}

/* ---- heights ---------------------------------------------------------------- */

static void test_heights(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 8);
    const uint32_t size = 1024;
    bake_hair_desc d = {.size = size, .density = 100, .length = 0.3, .radius = 0.01, .seed = 3};
    bake_hair_map *map = generate(m, &d);
    assert_true(map->hair_length == 0.3);
    size_t hair_texels = 0;
    for (size_t i = 0; i < (size_t)size * size; i++)
        if (map->level[0][2 * i]) {
            assert_int_equal(map->level[0][2 * i], 255);
            hair_texels++;
        }
    assert_true(hair_texels > 0);
    bake_hair_map_free(map);

    /* variation 0.5: length * (1 - 0.5 U), U in [0,1): R uniform over (127.5, 255] */
    d.length_variation = 0.5;
    map = generate(m, &d);
    blobs bl;
    find_blobs(map->level[0], size, &bl);
    uint32_t n = 0;
    double sum = 0, sum2 = 0;
    uint8_t lo = 255, hi = 0;
    for (uint32_t i = 0; i < bl.count; i++) {
        const blob *b = &bl.b[i];
        if (!b->single_r)
            continue;
        lo = b->centre_r < lo ? b->centre_r : lo;
        hi = b->centre_r > hi ? b->centre_r : hi;
        sum += b->centre_r, sum2 += (double)b->centre_r * b->centre_r;
        n++;
    }
    double mean = sum / n, sd = sqrt(sum2 / n - mean * mean);
    print_message("heights at variation 0.5: %u hairs, R %u..%u, mean %.1f sd %.1f "
                  "(uniform 127.5..255: mean 191.25, sd 36.8)\n", n, lo, hi, mean, sd);
    assert_true(n >= 120);
    assert_true(lo >= 127 && lo <= 140);
    assert_true(hi >= 245);
    assert_true(fabs(mean - 191.25) < 10);
    assert_true(fabs(sd / 36.8 - 1) < 0.2);
    free_blobs(&bl);
    bake_hair_map_free(map);
    bake_mesh_free(m);
}

/* ---- mips ------------------------------------------------------------------- */

static uint32_t key(const uint8_t *t)
{
    return t[0] ? (uint32_t)t[0] * 256 + (255u - t[1]) : 0;
}

static void test_mips(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.3, 8);
    const uint32_t size = 256;
    bake_hair_desc d = {.size = size, .density = 2000, .length = 1, .length_variation = 0.8,
                        .radius = 0.01, .seed = 5};
    bake_hair_map *map = generate(m, &d);
    assert_int_equal(map->levels, 9); /* log2(256) + 1 */
    for (uint32_t l = 1, s = size / 2; l < map->levels; l++, s /= 2) {
        const uint8_t *c = map->level[l - 1], *p = map->level[l];
        for (uint32_t y = 0; y < s; y++)
            for (uint32_t x = 0; x < s; x++) {
                const uint8_t *k[4] = {&c[2 * ((2 * y) * 2 * s + 2 * x)],
                                       &c[2 * ((2 * y) * 2 * s + 2 * x + 1)],
                                       &c[2 * ((2 * y + 1) * 2 * s + 2 * x)],
                                       &c[2 * ((2 * y + 1) * 2 * s + 2 * x + 1)]};
                uint8_t r = 0;
                for (int i = 0; i < 4; i++)
                    r = k[i][0] > r ? k[i][0] : r;
                uint8_t g = 0;
                if (r) { /* the tallest; of equally tall ones the nearest its axis */
                    g = 255;
                    for (int i = 0; i < 4; i++)
                        if (k[i][0] == r && k[i][1] < g)
                            g = k[i][1];
                }
                const uint8_t *t = &p[2 * (y * s + x)];
                if (t[0] != r || t[1] != g)
                    fail_msg("level %u texel %u,%u: %u,%u, want %u,%u", l, x, y, t[0], t[1], r, g);
            }
    }
    /* the 1x1 level is the tallest hair of the whole map */
    uint32_t best = 0;
    for (size_t i = 0; i < (size_t)size * size; i++)
        best = key(&map->level[0][2 * i]) > best ? key(&map->level[0][2 * i]) : best;
    assert_true(best > 0);
    assert_int_equal(key(map->level[map->levels - 1]), best);
    /* of ~4000 hairs some ~10 draw U < 0.5/(255*0.8), which rounds to full height */
    assert_int_equal(map->level[map->levels - 1][0], 255);
    bake_hair_map_free(map);
    bake_mesh_free(m);
}

/* ---- determinism ------------------------------------------------------------ */

static int maps_equal(const bake_hair_map *a, const bake_hair_map *b)
{
    if (a->size != b->size || a->levels != b->levels || a->hair_count != b->hair_count)
        return 0;
    for (uint32_t l = 0, s = a->size; l < a->levels; l++, s /= 2)
        if (memcmp(a->level[l], b->level[l], (size_t)s * s * 2) != 0)
            return 0;
    return 1;
}

static void test_determinism(void **state)
{
    (void)state;
    bake_primitive_desc pd = {.kind = BAKE_PRIM_TORUS, .segments = 48};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    bake_hair_desc d = {.size = 512, .length_variation = 0.3, .seed = 42};
    bake_hair_map *a = generate(m, &d), *b = generate(m, &d);
    assert_true(a->hair_count > 1000);
    assert_true(maps_equal(a, b));
    d.seed = 43;
    bake_hair_map *c = generate(m, &d);
    assert_false(maps_equal(a, c));
    assert_true(memcmp(a->level[0], c->level[0], 512 * 512 * 2) != 0);
    bake_hair_map_free(a);
    bake_hair_map_free(b);
    bake_hair_map_free(c);
    bake_mesh_free(m);
}

/* ---- length and density maps ---------------------------------------------------- */

static uint8_t *grey_map(uint32_t w, uint32_t h, uint8_t left, uint8_t right)
{
    uint8_t *img = malloc((size_t)w * h * 4);
    assert_non_null(img);
    for (uint32_t y = 0; y < h; y++)
        for (uint32_t x = 0; x < w; x++) {
            uint8_t *p = &img[4 * ((size_t)y * w + x)];
            p[0] = x < w / 2 ? left : right;
            p[1] = 17, p[2] = 99, p[3] = 255; /* only R counts */
        }
    return img;
}

static void test_density_map(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 8); /* u = x / 2 */
    const uint32_t size = 512;
    uint8_t *img = grey_map(8, 8, 0, 255);
    bake_hair_desc d = {.size = size, .density = 200, .length = 1, .radius = 0.01, .seed = 9,
                        .density_map = img, .density_map_w = 8, .density_map_h = 8};
    bake_hair_map *map = generate(m, &d);
    /* the map ramps from 0 to 1 between texel centres 3.5/8 and 4.5/8; a hair
     * rooted right of that spills radius/2 in u at most (u = x / 2) */
    double bald = 3.5 / 8 - 0.01 / 2 - 1.0 / size;
    size_t right = 0;
    for (uint32_t y = 0; y < size; y++)
        for (uint32_t x = 0; x < size; x++)
            if (map->level[0][2 * (y * size + x)]) {
                assert_true((x + 0.5) / size >= bald);
                right++;
            }
    /* expected acceptance integrated over u: 0 left, 1 right, 1/2 on the ramp = half of 400 */
    print_message("density map left black: %llu hairs (want ~200), none left of u %.3f\n",
                  (unsigned long long)map->hair_count, bald);
    assert_true(right > 0);
    assert_in_range(map->hair_count, 160, 240);
    bake_hair_map_free(map);

    /* image row 0 is v = 0 and so is texel row 0: a map black in its top rows
     * leaves the first texel rows bare (radius 0.01 is 0.01 in v) */
    for (uint32_t y = 0; y < 8; y++)
        for (uint32_t x = 0; x < 8; x++)
            img[4 * (y * 8 + x)] = y < 4 ? 0 : 255;
    map = generate(m, &d);
    bald = 3.5 / 8 - 0.01 - 1.0 / size;
    for (uint32_t y = 0; y < size; y++)
        for (uint32_t x = 0; x < size; x++)
            if (map->level[0][2 * (y * size + x)])
                assert_true((y + 0.5) / size >= bald);
    assert_in_range(map->hair_count, 160, 240);
    bake_hair_map_free(map);
    free(img);

    /* a uniform 50% map thins to half */
    img = grey_map(4, 4, 128, 128);
    d.density = 1000;
    d.density_map = img, d.density_map_w = d.density_map_h = 4;
    map = generate(m, &d);
    double want = 2000 * 128 / 255.0;
    print_message("density map 50%%: %llu hairs (want %.0f)\n", (unsigned long long)map->hair_count,
                  want);
    assert_true(fabs(map->hair_count / want - 1) < 0.07);
    bake_hair_map_free(map);
    free(img);
    bake_mesh_free(m);
}

static void test_length_map(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 8);
    const uint32_t size = 512;
    bake_hair_desc d = {.size = size, .density = 300, .length = 1, .radius = 0.01, .seed = 21};
    bake_hair_map *plain = generate(m, &d);
    uint8_t *img = grey_map(16, 16, 128, 128);
    d.length_map = img, d.length_map_w = d.length_map_h = 16;
    bake_hair_map *half = generate(m, &d);
    assert_int_equal(half->hair_count, plain->hair_count);
    /* the same hairs in the same places, half as tall: 255 * 128/255 -> 127.5 +- 1 */
    for (size_t i = 0; i < (size_t)size * size; i++) {
        const uint8_t *a = &plain->level[0][2 * i], *b = &half->level[0][2 * i];
        assert_int_equal(a[0] != 0, b[0] != 0);
        if (a[0]) {
            assert_int_equal(a[0], 255);
            assert_true(fabs(b[0] - 127.5) <= 1);
        }
    }
    bake_hair_map_free(plain);
    bake_hair_map_free(half);
    free(img);
    bake_mesh_free(m);
}

/* ---- auto size ----------------------------------------------------------------- */

/* On a latitude/longitude sphere of radius R (u = phi / 2pi, v = theta / pi) the
 * texel density is size * sqrt(uv_area / world_area) = size / (pi R sqrt(2 sin theta)).
 * World area is uniform in cos theta, so half the area has sin theta >= sqrt(3)/2:
 * the area-weighted median is size / (pi R 3^(1/4)). The documented rule wants
 * size / (pi R 3^(1/4)) * radius >= 1.5, so size >= 1.5 pi R 3^(1/4) / radius. */
static uint32_t expected_auto(double R, double radius)
{
    double need = 1.5 * PI * R * pow(3, 0.25) / radius;
    uint32_t s = 64;
    while (s < 4096 && s < need)
        s *= 2;
    return s;
}

static void test_auto_size(void **state)
{
    (void)state;
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE, .segments = 128, .radius = 2};
    bake_mesh *m = NULL;
    assert_int_equal(bake_primitive_generate(&pd, &m, NULL), BAKE_OK);
    /* radii putting the need at 1.4 x a power of two, well inside an octave */
    for (uint32_t l = 6; l < 12; l++) {
        double radius = 1.5 * PI * 2 * pow(3, 0.25) / (1.4 * (1u << l));
        bake_hair_desc d = {.radius = radius, .density = 1, .length = 0.1};
        bake_hair_map *map = generate(m, &d);
        assert_int_equal(expected_auto(2, radius), 2u << l);
        assert_int_equal(map->size, 2u << l);
        assert_int_equal(map->levels, l + 2);
        bake_hair_map_free(map);
    }
    /* all defaults: length 2% of the diagonal 4 sqrt(3), radius length / 20 */
    bake_hair_desc d = {0};
    bake_hair_map *map = generate(m, &d);
    double radius = 0.02 * 4 * sqrt(3) / 20;
    assert_true(fabs(map->hair_radius / radius - 1) < 1e-5);
    assert_int_equal(map->size, expected_auto(2, radius));
    assert_int_equal(map->size, 2048);
    /* a hair so thin it wants more than 4096: 4096 */
    bake_hair_map_free(map);
    d = (bake_hair_desc){.radius = 1e-4, .density = 1, .length = 0.1};
    map = generate(m, &d);
    assert_int_equal(map->size, 4096);
    bake_hair_map_free(map);
    bake_mesh_free(m);
}

/* ---- defaults and errors ---------------------------------------------------------- */

static void test_defaults(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 1);
    bake_hair_desc d = {0};
    bake_hair_defaults(m, &d);
    double len = 0.02 * sqrt(5.0), r = len / 20;
    assert_true(fabs(d.length / len - 1) < 1e-6);
    assert_true(fabs(d.radius / r - 1) < 1e-6);
    assert_true(fabs(d.density * PI * r * r - 0.33) < 1e-6);
    assert_int_equal(d.size, 0);
    d = (bake_hair_desc){.length = 0.5, .density = 7};
    bake_hair_defaults(m, &d);
    assert_true(d.length == 0.5 && d.radius == 0.025 && d.density == 7);
    bake_mesh_free(m);
}

/* The smallest textures: every hair lands in the one texel, mip chain of 1 and 2. */
static void test_tiny_sizes(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 2);
    for (uint32_t size = 1; size <= 2; size++) {
        bake_hair_desc d = {.size = size, .density = 50, .radius = 0.01, .length = 1};
        bake_hair_map *map = generate(m, &d);
        assert_int_equal(map->levels, size);
        assert_true(map->hair_count > 50);
        assert_int_equal(map->level[map->levels - 1][0], 255);
        bake_hair_map_free(map);
    }
    bake_mesh_free(m);
}

static void test_errors(void **state)
{
    (void)state;
    bake_mesh *m = make_plane(0.5, 2);
    bake_hair_map *map = (bake_hair_map *)&map;
    bake_error err = {0};
    bake_hair_desc d = {.size = 3};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    assert_null(map);
    assert_non_null(strstr(err.message, "size 3"));
    d = (bake_hair_desc){.uv_set = 1};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    d = (bake_hair_desc){.density = -1};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    d = (bake_hair_desc){.length_variation = 1.5};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    uint8_t px[4] = {255, 255, 255, 255};
    d = (bake_hair_desc){.length_map = px, .length_map_w = 0, .length_map_h = 1};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    d = (bake_hair_desc){.size = 64, .density = 1e12};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "more than"));
    m->indices[5] = m->vertex_count;
    d = (bake_hair_desc){.size = 64};
    assert_int_equal(bake_hair_generate(m, &d, &map, &err), BAKE_ERR_DATA);
    assert_non_null(strstr(err.message, "triangle 1"));
    assert_null(map);
    bake_mesh_free(m);
    bake_hair_map_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_density_under_stretch),
        cmocka_unit_test(test_roundness),
        cmocka_unit_test(test_heights),
        cmocka_unit_test(test_mips),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_density_map),
        cmocka_unit_test(test_length_map),
        cmocka_unit_test(test_auto_size),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_tiny_sizes),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
