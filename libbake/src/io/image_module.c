/* image_module.c — bake/image.h: the OpenImageIO bridge (import/image_bridge.cpp) lives in a
 * module beside this library, loaded on the first image call. Linked in, OpenImageIO and the
 * hundreds of libraries it needs (codecs, OpenCV, ...) were loaded with every program using
 * libbake, before main: over a second and 130 MB for `furbake info` or `validate` on a mesh
 * without images. */
#define _GNU_SOURCE
#include "bake/image.h"
#include "asset_ref.h"
#include "core.h"
#include "fur/fur.h"
#include "image_png.h"

#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#ifndef BAKE_IMAGE_MODULE
#error "BAKE_IMAGE_MODULE: the image module's file name (libbake/CMakeLists.txt)"
#endif

/* The largest image file bake_image_load reads. */
#define IMAGE_MAX_FILE ((size_t)1 << 30)

typedef bake_result (*load_memory_fn)(const void *, size_t, const char *, uint32_t *, uint32_t *,
                                      uint8_t **, bake_error *);

static struct {
    load_memory_fn load_memory;
    char why[PATH_MAX + 256]; /* why the module is not there */
} bridge;
static pthread_once_t bridge_once = PTHREAD_ONCE_INIT;

static void *symbol(void *h, const char *name)
{
    void *p = dlsym(h, name);
    if (!p && !bridge.why[0])
        snprintf(bridge.why, sizeof bridge.why, "%s: no %s", BAKE_IMAGE_MODULE, name);
    return p;
}

static void bridge_load(void)
{
    /* The module lies in this library's folder (build tree and install alike). */
    Dl_info self;
    if (!dladdr((const void *)&bridge, &self) || !self.dli_fname) {
        snprintf(bridge.why, sizeof bridge.why, "cannot find libbake's own path");
        return;
    }
    const char *slash = strrchr(self.dli_fname, '/');
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%.*s%s", slash ? (int)(slash - self.dli_fname + 1) : 0, self.dli_fname,
             BAKE_IMAGE_MODULE);
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(bridge.why, sizeof bridge.why, "%s", e ? e : path);
        return;
    }
    /* The module calls back into this library's hidden error and allocation functions. */
    void *bind = symbol(h, "bake__image_bridge_bind");
    if (!bind)
        return;
    void (*bind_fn)(bake_result (*)(bake_error *, bake_result, const char *, ...), void *(*)(size_t));
    memcpy(&bind_fn, &bind, sizeof bind);
    bind_fn(bake__error_set, bake__malloc);
    void *load_memory = symbol(h, "bake__image_bridge_load_memory");
    if (!load_memory)
        return;
    /* object to function pointer: POSIX allows it */
    memcpy(&bridge.load_memory, &load_memory, sizeof load_memory);
}

static int bridge_ready(const char *what, bake_error *err, bake_result *r)
{
    pthread_once(&bridge_once, bridge_load);
    if (bridge.load_memory)
        return 1;
    *r = bake__error_set(err, BAKE_ERR_INTERNAL, "%s: the image reader cannot be loaded: %s", what, bridge.why);
    return 0;
}

/* PNGs (by their signature) are decoded and encoded in C (image_png.c) and never load the
 * module; every other format goes through it.
 * The file is read here, with the one regular-file open of the project
 * (asset_ref.h: regular files only, opened without blocking, once: OpenImageIO's
 * format probe would block on a FIFO and read a device without end), then
 * decoded from memory. */
bake_result bake_image_load(const char *path, uint32_t *width, uint32_t *height, uint8_t **rgba,
                            bake_error *err)
{
    if (rgba)
        *rgba = NULL;
    if (!path || !width || !height || !rgba)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_load: path and outputs are required");
    uint8_t *bytes;
    size_t size;
    bake_result r = bake__read_regular_file(path, path, IMAGE_MAX_FILE, &bytes, &size, err);
    if (r == BAKE_ERR_EMPTY) /* an image that cannot be read, as before: not a mesh's emptiness */
        return bake__error_set(err, BAKE_ERR_IO, "%s: empty file", path);
    if (r != BAKE_OK)
        return r;
    r = bake_image_load_memory(bytes, size, path, width, height, rgba, err);
    bake_free(bytes);
    return r;
}

bake_result bake_image_load_memory(const void *data, size_t size, const char *name, uint32_t *width,
                                   uint32_t *height, uint8_t **rgba, bake_error *err)
{
    if (rgba)
        *rgba = NULL;
    if (!width || !height || !rgba || (!data && size))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_load_memory: outputs are required");
    if (bake__png_is(data, size))
        return bake__png_decode(data, size, name ? name : "image", width, height, rgba, err);
    bake_result r;
    return bridge_ready(name ? name : "image", err, &r)
               ? bridge.load_memory(data, size, name, width, height, rgba, err)
               : r;
}

/* Encoded in memory (image_png.c), written by the one atomic output file of every tool
 * (fur/fur.h, "Output files"): all of a PNG or none, every write checked. */
bake_result bake_image_write_png(const char *path, uint32_t width, uint32_t height, const uint8_t *rgba,
                                 bake_error *err)
{
    bake_result r;
    if (!path || !*path)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_write_png: no path");
    uint8_t *png = NULL;
    size_t size = 0;
    r = bake__png_encode(width, height, rgba, &png, &size, err);
    if (r != BAKE_OK) {
        char why[sizeof err->message];
        snprintf(why, sizeof why, "%s", err ? err->message : "");
        return bake__error_set(err, r, "%s: %s", path, why);
    }
    fur_error ferr = {0};
    if (fur_outfile_write_all(path, png, size, &ferr) != FUR_OK)
        r = bake__error_set(err, ferr.code == FUR_ERR_NOMEM ? BAKE_ERR_NOMEM : BAKE_ERR_IO, "%s", ferr.message);
    bake_free(png);
    return r;
}
