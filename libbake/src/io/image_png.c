/* image_png.c — PNG in C over libpng (image_png.h). OpenImageIO, with the ~265 libraries it
 * loads, cost every process reading or writing a PNG about 0.4 s of CPU before the first
 * pixel; the PNG path here gives the same pixels without it.
 *
 * Untrusted input: the chunk structure is checked first (lengths, CRCs, IHDR first, IDAT,
 * IEND, no unknown critical chunk), in the words the module used, and only the critical
 * chunks and tRNS reach libpng (colour profiles, text, gamma: not used for the base colour,
 * and libpng would only warn about them). libpng's errors come back through setjmp as a
 * message naming the file; its warnings are dropped; sizes are bounded before a row is
 * allocated. */
#include "image_png.h"
#include "alloc.h"
#include "core.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <zlib.h> /* Z_DEFAULT_STRATEGY: a constant, nothing linked */

/* Images larger than this on either side are refused: a bogus header must not make us
 * allocate gigabytes. 16384 is the largest texture GL 3.3 drivers offer. */
#define PNG_MAX_SIDE 16384u
/* The most libpng may allocate for one chunk (our copy holds PLTE, tRNS and IDAT only). */
#define PNG_CHUNK_MALLOC_MAX ((png_alloc_size_t)64 << 20)

static const uint8_t png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

int bake__png_is(const void *data, size_t size)
{
    return data && size >= 8 && memcmp(data, png_signature, 8) == 0;
}

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* PNG's CRC-32 (PNG spec, annex D), bitwise: chunks are checked once. */
static uint32_t png_crc(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++)
            c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
}

/* A PNG's chunk structure (PNG spec, 5.3: length, type, data, CRC) checked, and a copy with
 * the critical chunks (IHDR, PLTE, IDAT, IEND) and tRNS. NULL with *why set when refused,
 * or with *why NULL when out of memory. */
static uint8_t *png_clean(const uint8_t *d, size_t n, size_t *out_size, const char **why, char *buf,
                          size_t bufsize)
{
    uint8_t *out = bake__malloc(n);
    *why = NULL;
    if (!out)
        return NULL;
    memcpy(out, d, 8);
    size_t at = 8, o = 8;
    int ihdr = 0, idat = 0;
    for (;;) {
        if (n - at < 12) {
            *why = "truncated (no IEND chunk)";
            break;
        }
        const uint32_t len = be32(d + at);
        const uint8_t *type = d + at + 4;
        if (len > 0x7FFFFFFFu || len > n - at - 12) {
            *why = "truncated (a chunk runs past the end)";
            break;
        }
        if (png_crc(type, 4 + (size_t)len) != be32(d + at + 8 + len)) {
            char t[5];
            for (int i = 0; i < 4; i++)
                t[i] = type[i] < 0x20 || type[i] > 0x7e ? '?' : (char)type[i];
            t[4] = 0;
            snprintf(buf, bufsize, "chunk %s: bad CRC", t);
            *why = buf;
            break;
        }
        const int is_ihdr = memcmp(type, "IHDR", 4) == 0, is_idat = memcmp(type, "IDAT", 4) == 0,
                  is_iend = memcmp(type, "IEND", 4) == 0;
        if (at == 8 && !is_ihdr) {
            *why = "the first chunk is not IHDR";
            break;
        }
        const int critical = !(type[0] & 0x20);
        if (critical && !is_ihdr && memcmp(type, "PLTE", 4) != 0 && !is_idat && !is_iend) {
            *why = "an unknown critical chunk";
            break;
        }
        ihdr |= is_ihdr;
        idat |= is_idat;
        if (critical || memcmp(type, "tRNS", 4) == 0) {
            memcpy(out + o, d + at, 12 + (size_t)len);
            o += 12 + (size_t)len;
        }
        at += 12 + (size_t)len;
        if (is_iend) {
            if (!ihdr || !idat)
                *why = "no image data (IDAT)";
            else {
                *out_size = o;
                return out;
            }
            break;
        }
    }
    bake_free(out);
    return NULL;
}

struct png_src {
    const uint8_t *data;
    size_t size, at;
    char message[200]; /* libpng's error */
    /* what the decode allocates, here (libpng holds this struct's address) so that it is
     * freed after a longjmp too */
    uint8_t *rows, *rgba;
    png_bytep *rowp;
};

static void png_on_error(png_structp png, png_const_charp msg)
{
    struct png_src *src = png_get_error_ptr(png);
    snprintf(src->message, sizeof src->message, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static void png_on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static void png_on_read(png_structp png, png_bytep out, size_t n)
{
    struct png_src *src = png_get_io_ptr(png);
    if (n > src->size - src->at)
        png_error(png, "file ends early");
    memcpy(out, src->data + src->at, n);
    src->at += n;
}

/* The decoded rows (1-4 channels of 8 or 16 bits, big-endian) to RGBA8, as the module did
 * (OpenImageIO's 16 to 8 bits: round(v * 255 / 65535)). */
static void to_rgba(const uint8_t *row, uint32_t w, int nc, int depth16, uint8_t *d)
{
    for (uint32_t x = 0; x < w; x++, d += 4) {
        uint8_t s[4];
        for (int c = 0; c < nc; c++) {
            if (depth16) {
                const unsigned v = (unsigned)row[((size_t)x * nc + c) * 2] << 8 | row[((size_t)x * nc + c) * 2 + 1];
                s[c] = (uint8_t)((v + 128) / 257);
            } else
                s[c] = row[(size_t)x * nc + c];
        }
        if (nc <= 2) {
            d[0] = d[1] = d[2] = s[0];
            d[3] = nc == 2 ? s[1] : 255;
        } else {
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
            d[3] = nc >= 4 ? s[3] : 255;
        }
    }
}

/* libpng's part; what it allocates is freed by the caller after a longjmp. */
static bake_result png_read_all(png_structp png, png_infop info, struct png_src *src, const char *name,
                                uint32_t *width, uint32_t *height, bake_error *err)
{
    png_read_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const int color = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
    if (w == 0 || h == 0)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: image has no pixels", name);
    if (color == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (color == PNG_COLOR_TYPE_GRAY && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const int nc = png_get_channels(png, info), depth16 = png_get_bit_depth(png, info) == 16;
    const size_t rowbytes = png_get_rowbytes(png, info);
    if (nc < 1 || nc > 4 || rowbytes != (size_t)w * (size_t)nc * (depth16 ? 2u : 1u))
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode png image: unexpected layout", name);
    src->rows = bake__malloc(rowbytes * h);
    src->rowp = bake__malloc(sizeof *src->rowp * h);
    src->rgba = bake__malloc((size_t)w * h * 4);
    if (!src->rows || !src->rowp || !src->rgba)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    for (png_uint_32 y = 0; y < h; y++)
        src->rowp[y] = src->rows + rowbytes * y;
    png_read_image(png, src->rowp);
    png_read_end(png, NULL);
    for (png_uint_32 y = 0; y < h; y++)
        to_rgba(src->rowp[y], w, nc, depth16, src->rgba + (size_t)w * 4 * y);
    *width = w;
    *height = h;
    return BAKE_OK;
}

/* libpng over the checked copy; setjmp here, alone, for libpng's errors. */
static bake_result png_read_clean(struct png_src *src, const char *name, uint32_t *width, uint32_t *height,
                                  bake_error *err)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, src, png_on_error, png_on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }
    bake_result r;
    if (setjmp(png_jmpbuf(png))) {
        r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode png image: %s", name, src->message);
    } else {
        png_set_read_fn(png, src, png_on_read);
        png_set_user_limits(png, PNG_MAX_SIDE, PNG_MAX_SIDE);
        png_set_chunk_cache_max(png, 16);
        png_set_chunk_malloc_max(png, PNG_CHUNK_MALLOC_MAX);
        png_set_crc_action(png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
        r = png_read_all(png, info, src, name, width, height, err);
    }
    png_destroy_read_struct(&png, &info, NULL);
    return r;
}

bake_result bake__png_decode(const void *data, size_t size, const char *name, uint32_t *width,
                             uint32_t *height, uint8_t **rgba, bake_error *err)
{
    *rgba = NULL;
    char buf[64];
    const char *why;
    size_t clean_size = 0;
    uint8_t *clean = png_clean(data, size, &clean_size, &why, buf, sizeof buf);
    if (!clean)
        return why ? bake__error_set(err, BAKE_ERR_FORMAT, "%s: PNG %s", name, why)
                   : bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    /* IHDR's size before libpng allocates anything for it (PNG spec, 11.2.2) */
    const uint32_t hw = be32(clean + 16), hh = be32(clean + 20);
    if (be32(clean + 8) == 13 && hw <= 0x7FFFFFFFu && hh <= 0x7FFFFFFFu &&
        (hw > PNG_MAX_SIDE || hh > PNG_MAX_SIDE)) {
        bake_free(clean);
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: image is %ux%u, larger than %u", name, hw, hh,
                               PNG_MAX_SIDE);
    }
    struct png_src src = {.data = clean, .size = clean_size};
    bake_result r = png_read_clean(&src, name, width, height, err);
    bake_free(src.rows);
    bake_free(src.rowp);
    bake_free(clean);
    if (r == BAKE_OK)
        *rgba = src.rgba;
    else
        bake_free(src.rgba);
    return r;
}

struct png_sink {
    uint8_t *data;
    size_t size, cap;
    int nomem;
    char message[200];
};

static void png_on_write(png_structp png, png_bytep in, size_t n)
{
    struct png_sink *s = png_get_io_ptr(png);
    if (n > s->cap - s->size) {
        size_t cap = s->cap ? s->cap : 4096;
        while (cap - s->size < n)
            cap *= 2;
        uint8_t *p = bake__realloc(s->data, cap);
        if (!p) {
            s->nomem = 1;
            png_error(png, "out of memory");
        }
        s->data = p;
        s->cap = cap;
    }
    memcpy(s->data + s->size, in, n);
    s->size += n;
}

static void png_on_flush(png_structp png)
{
    (void)png;
}

static void png_on_write_error(png_structp png, png_const_charp msg)
{
    struct png_sink *s = png_get_error_ptr(png);
    snprintf(s->message, sizeof s->message, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

bake_result bake__png_encode(uint32_t width, uint32_t height, const uint8_t *rgba, uint8_t **out,
                             size_t *out_size, bake_error *err)
{
    if (!rgba || !out || !out_size || width == 0 || height == 0)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_write_png: bad arguments");
    *out = NULL;
    *out_size = 0;
    if (width > 0x7FFFFFFFu / 4 || height > 0x7FFFFFFFu)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_write_png: %ux%u is too large for a PNG",
                               width, height);
    struct png_sink sink = {0};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_on_write_error, png_on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return bake__error_set(err, BAKE_ERR_NOMEM, "out of memory");
    }
    bake_result r = BAKE_OK;
    if (setjmp(png_jmpbuf(png))) {
        r = sink.nomem ? bake__error_set(err, BAKE_ERR_NOMEM, "out of memory")
                       : bake__error_set(err, BAKE_ERR_INTERNAL, "cannot encode a PNG: %s", sink.message);
    } else {
        png_set_write_fn(png, &sink, png_on_write, png_on_flush);
        png_set_user_limits(png, 0x7FFFFFFFu, 0x7FFFFFFFu);
        /* as OpenImageIO's writer: level 6, zlib's default strategy over libpng's adaptive filters
         * (libpng's own Z_FILTERED made the hair maps of --write-maps about 40% larger) */
        png_set_compression_level(png, 6);
        png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
        png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_write_info(png, info);
        for (uint32_t y = 0; y < height; y++)
            png_write_row(png, rgba + (size_t)width * 4 * y);
        png_write_end(png, NULL);
    }
    png_destroy_write_struct(&png, &info);
    if (r != BAKE_OK) {
        bake_free(sink.data);
        return r;
    }
    *out = sink.data;
    *out_size = sink.size;
    return BAKE_OK;
}
