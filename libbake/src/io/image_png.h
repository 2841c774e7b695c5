/* image_png.h — PNG decode and encode in C over libpng (image_png.c), so that a PNG never
 * loads the OpenImageIO module (image_module.c, every other format). */
#ifndef BAKE_IMAGE_PNG_H
#define BAKE_IMAGE_PNG_H

#include "bake/image.h"

#include <stddef.h>
#include <stdint.h>

/* Whether the bytes begin with PNG's 8-byte signature (PNG spec, 5.2). */
int bake__png_is(const void *data, size_t size);

/* A PNG in memory to RGBA8 (bake__malloc'd), the pixels OpenImageIO's reader gave through
 * the module: palette and tRNS expanded, 1/2/4-bit gray scaled to 8 bits, 16 bits rounded
 * to 8 (v + 128) / 257, gray copied to R, G and B, a missing alpha 255; no gamma applied. */
bake_result bake__png_decode(const void *data, size_t size, const char *name, uint32_t *width,
                             uint32_t *height, uint8_t **rgba, bake_error *err);

/* RGBA8 pixels to a PNG file's bytes (bake__malloc'd). */
bake_result bake__png_encode(uint32_t width, uint32_t height, const uint8_t *rgba, uint8_t **png,
                             size_t *png_size, bake_error *err);

#endif
