/* bake/image.h — image files in and out: PNG (found by its signature) in C with libpng,
 * every other format through OpenImageIO, loaded on the first such image.
 *
 * Everything is 8-bit RGBA in memory: grey images are expanded, alpha is 255
 * where the file has none, 16-bit and float images are converted.
 */
#ifndef BAKE_IMAGE_H
#define BAKE_IMAGE_H

#include "bake/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Decodes the file at path into a malloc'ed RGBA8 buffer (free with bake_free). Only a
 * regular file is read (opened once, without blocking; a FIFO, device or folder is
 * BAKE_ERR_IO), whole, then decoded as bake_image_load_memory() does. */
BAKE_API bake_result bake_image_load(const char *path, uint32_t *width, uint32_t *height, uint8_t **rgba,
                            bake_error *err);

/* Decodes an encoded image (PNG, JPEG, ...) held in memory; name is used in messages. */
BAKE_API bake_result bake_image_load_memory(const void *data, size_t size, const char *name,
                                   uint32_t *width, uint32_t *height, uint8_t **rgba,
                                   bake_error *err);

/* Writes an RGBA8 image as PNG. Writes to a temporary file beside path and
 * renames it, so an interrupted write never leaves a partial file. */
BAKE_API bake_result bake_image_write_png(const char *path, uint32_t width, uint32_t height,
                                 const uint8_t *rgba, bake_error *err);

#ifdef __cplusplus
}
#endif
#endif /* BAKE_IMAGE_H */
