/* test_png.c — PNG in C (libbake/src/io/image_png.c) against the OpenImageIO module that
 * decoded every PNG before: PNGs of each kind (gray, gray+alpha, RGB, RGBA, palette; 1 to 16
 * bits; with and without tRNS; plain and interlaced) written here with libpng, decoded by
 * bake_image_load_memory and by the module's own entry point, must give the same RGBA8
 * bytes. The PNG writer's output decodes, through the module, to the pixels written. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dlfcn.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "alloc.h"
#include "bake/bake.h"
#include "bake/image.h"
#include "core.h"

#ifndef IMAGE_MODULE_PATH
#error "IMAGE_MODULE_PATH: the OpenImageIO module (tests/import_mesh/CMakeLists.txt)"
#endif

typedef bake_result (*load_memory_fn)(const void *, size_t, const char *, uint32_t *, uint32_t *,
                                      uint8_t **, bake_error *);
static load_memory_fn oiio_load;

static int setup(void **state)
{
    (void)state;
    void *h = dlopen(IMAGE_MODULE_PATH, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "%s\n", dlerror());
        return -1;
    }
    void *bind = dlsym(h, "bake__image_bridge_bind"), *load = dlsym(h, "bake__image_bridge_load_memory");
    if (!bind || !load)
        return -1;
    void (*bind_fn)(bake_result (*)(bake_error *, bake_result, const char *, ...), void *(*)(size_t));
    memcpy(&bind_fn, &bind, sizeof bind);
    bind_fn(bake__error_set, bake__malloc);
    memcpy(&oiio_load, &load, sizeof load);
    return 0;
}

/* A PNG in memory, by libpng's writer. */
struct sink {
    uint8_t *data;
    size_t size;
};

static void sink_write(png_structp png, png_bytep p, size_t n)
{
    struct sink *s = png_get_io_ptr(png);
    s->data = realloc(s->data, s->size + n);
    memcpy(s->data + s->size, p, n);
    s->size += n;
}

static void sink_flush(png_structp png)
{
    (void)png;
}

static uint32_t rng_state;
static uint32_t rnd(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

/* w x h pixels of the kind, values pseudo-random (16-bit gray: every value once when
 * w * h is 65536), with a tRNS chunk when trns, Adam7 when interlaced. */
static struct sink make_png(uint32_t w, uint32_t h, int color, int depth, int trns, int interlaced)
{
    struct sink s = {0};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    assert_non_null(info);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("libpng could not write the test PNG");
    png_set_write_fn(png, &s, sink_write, sink_flush);
    png_set_IHDR(png, info, w, h, depth, color, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    const int maxv = (1 << depth) - 1;
    if (color == PNG_COLOR_TYPE_PALETTE) {
        png_color pal[256];
        png_byte alpha[256];
        for (int i = 0; i < 256; i++) {
            pal[i].red = (png_byte)rnd();
            pal[i].green = (png_byte)rnd();
            pal[i].blue = (png_byte)rnd();
            alpha[i] = (png_byte)rnd();
        }
        png_set_PLTE(png, info, pal, maxv + 1);
        if (trns) /* fewer entries than the palette: the rest opaque */
            png_set_tRNS(png, info, alpha, (maxv + 1) / 2 + 1, NULL);
    } else if (trns) {
        png_color_16 key = {0};
        key.gray = (png_uint_16)(maxv / 3);
        key.red = (png_uint_16)(maxv / 3);
        key.green = (png_uint_16)(maxv / 5);
        key.blue = (png_uint_16)(maxv / 7);
        png_set_tRNS(png, info, NULL, 0, &key);
    }
    png_write_info(png, info);
    const int nc = color == PNG_COLOR_TYPE_RGB ? 3 : color == PNG_COLOR_TYPE_RGBA ? 4 : color == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
    const size_t rowbytes = png_get_rowbytes(png, info);
    uint8_t *img = calloc(rowbytes * h, 1);
    png_bytep *rows = malloc(sizeof *rows * h);
    uint32_t k = 0;
    for (uint32_t y = 0; y < h; y++) {
        rows[y] = img + rowbytes * y;
        for (uint32_t x = 0; x < w; x++)
            for (int c = 0; c < nc; c++, k++) {
                /* every 16-bit value once for one-channel 256x256; a tRNS key now and then */
                unsigned v = depth == 16 && nc == 1 && w * h == 65536 ? k : rnd() & (unsigned)maxv;
                if (trns && color != PNG_COLOR_TYPE_PALETTE && (x + y) % 5 == 0)
                    v = c == 0 ? (unsigned)maxv / 3 : c == 1 ? (unsigned)maxv / 5 : (unsigned)maxv / 7;
                if (depth == 16) {
                    rows[y][((size_t)x * nc + c) * 2] = (uint8_t)(v >> 8);
                    rows[y][((size_t)x * nc + c) * 2 + 1] = (uint8_t)v;
                } else if (depth == 8) {
                    rows[y][(size_t)x * nc + c] = (uint8_t)v;
                } else { /* packed, most significant bits first */
                    const size_t bit = (size_t)x * (size_t)depth;
                    rows[y][bit / 8] |= (uint8_t)(v << (8 - depth - bit % 8));
                }
            }
    }
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    free(img);
    return s;
}

static void same_pixels(const struct sink *s, const char *what)
{
    uint32_t w1 = 0, h1 = 0, w2 = 0, h2 = 0;
    uint8_t *a = NULL, *b = NULL;
    bake_error e = {0};
    if (bake_image_load_memory(s->data, s->size, what, &w1, &h1, &a, &e) != BAKE_OK)
        fail_msg("%s: %s", what, e.message);
    if (oiio_load(s->data, s->size, what, &w2, &h2, &b, &e) != BAKE_OK)
        fail_msg("%s (OpenImageIO): %s", what, e.message);
    assert_int_equal(w1, w2);
    assert_int_equal(h1, h2);
    for (size_t i = 0; i < (size_t)w1 * h1 * 4; i++)
        if (a[i] != b[i])
            fail_msg("%s: byte %zu (pixel %zu, channel %zu): %u here, %u by OpenImageIO", what, i, i / 4,
                     i % 4, a[i], b[i]);
    bake_free(a);
    bake_free(b);
}

static void test_every_kind_as_openimageio(void **state)
{
    (void)state;
    static const struct {
        int color, depths[5], ndepths;
        const char *name;
    } kinds[] = {
        {PNG_COLOR_TYPE_GRAY, {1, 2, 4, 8, 16}, 5, "gray"},
        {PNG_COLOR_TYPE_GRAY_ALPHA, {8, 16}, 2, "gray+alpha"},
        {PNG_COLOR_TYPE_RGB, {8, 16}, 2, "RGB"},
        {PNG_COLOR_TYPE_RGBA, {8, 16}, 2, "RGBA"},
        {PNG_COLOR_TYPE_PALETTE, {1, 2, 4, 8}, 4, "palette"},
    };
    int n = 0;
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        for (int d = 0; d < kinds[i].ndepths; d++)
            for (int trns = 0; trns < 2; trns++)
                for (int lace = 0; lace < 2; lace++) {
                    const int color = kinds[i].color, depth = kinds[i].depths[d];
                    if (trns && (color & PNG_COLOR_MASK_ALPHA))
                        continue; /* no tRNS with an alpha channel (PNG spec, 11.3.2.1) */
                    char what[96];
                    snprintf(what, sizeof what, "%s %d-bit%s%s", kinds[i].name, depth, trns ? " tRNS" : "",
                             lace ? " interlaced" : "");
                    rng_state = (uint32_t)(n * 7919 + 1);
                    struct sink s = make_png(13, 7, color, depth, trns, lace);
                    same_pixels(&s, what);
                    free(s.data);
                    n++;
                }
    assert_int_equal(n, 52); /* 15 kinds without tRNS and 11 with it, each plain and interlaced */
    /* every 16-bit value through the 16 to 8 bits rounding */
    struct sink s = make_png(256, 256, PNG_COLOR_TYPE_GRAY, 16, 0, 0);
    same_pixels(&s, "gray 16-bit, every value");
    free(s.data);
}

/* bake_image_write_png's PNG, read back by OpenImageIO: the pixels written. */
static void test_written_png_reads_back(void **state)
{
    (void)state;
    enum { W = 37, H = 11 };
    uint8_t px[W * H * 4];
    rng_state = 5;
    for (size_t i = 0; i < sizeof px; i++)
        px[i] = (uint8_t)rnd();
    char path[256];
    snprintf(path, sizeof path, "%s/furbake-png-%d.png", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (int)getpid());
    bake_error e = {0};
    assert_int_equal(bake_image_write_png(path, W, H, px, &e), BAKE_OK);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static uint8_t bytes[1 << 16];
    const size_t n = fread(bytes, 1, sizeof bytes, f);
    fclose(f);
    remove(path);
    uint32_t w = 0, h = 0;
    uint8_t *back = NULL;
    if (oiio_load(bytes, n, path, &w, &h, &back, &e) != BAKE_OK)
        fail_msg("%s", e.message);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_memory_equal(back, px, sizeof px);
    bake_free(back);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_kind_as_openimageio),
        cmocka_unit_test(test_written_png_reads_back),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
