// image_bridge.cpp — bake/image.h over OpenImageIO: decodes images held in memory
// (libbake reads the files) other than PNGs (src/io/image_png.c reads and writes
// those). Converts pixels to RGBA8; no other logic. Every exception is caught and
// returned as a result code.
// Built as a module of its own, which src/image_module.c loads on the first
// image call (bake_image_X calls bake_image_bridge_X).
#include "bake/image.h"
#include "core.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

// libbake's error and allocation functions are hidden in its shared library: it
// hands them over when it loads this module (bake__image_bridge_bind, before any
// other call), and the code below calls them by their usual names.
#define BRIDGE_API extern "C" __attribute__((visibility("default")))
typedef bake_result (*error_set_fn)(bake_error *, bake_result, const char *, ...)
    __attribute__((format(printf, 3, 4)));
typedef void *(*malloc_fn)(size_t);
static error_set_fn host_error_set;
static malloc_fn host_malloc;
BRIDGE_API void bake__image_bridge_bind(error_set_fn error_set, malloc_fn alloc)
{
    host_error_set = error_set;
    host_malloc = alloc;
}
#define bake__error_set host_error_set
#define bake__malloc host_malloc

// Images larger than this on either side are refused: a bogus header must not
// make us allocate gigabytes. 16384 is the largest texture GL 3.3 drivers offer.
#define BAKE_MAX_IMAGE_SIDE 16384u

namespace {

bake_result read_rgba(OIIO::ImageInput *in, const char *name, uint32_t *w, uint32_t *h,
                      uint8_t **rgba, bake_error *err)
{
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: image has no pixels", name);
    if ((uint32_t)spec.width > BAKE_MAX_IMAGE_SIDE || (uint32_t)spec.height > BAKE_MAX_IMAGE_SIDE)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: image is %dx%d, larger than %u",
                              name, spec.width, spec.height, BAKE_MAX_IMAGE_SIDE);
    const size_t pixels = (size_t)spec.width * (size_t)spec.height;
    const int nc = spec.nchannels;
    std::vector<uint8_t> raw(pixels * (size_t)nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, raw.data())) {
        std::string msg = in->geterror();
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode image: %s", name,
                              msg.c_str());
    }
    uint8_t *out = (uint8_t *)bake__malloc(pixels * 4);
    if (!out)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    for (size_t i = 0; i < pixels; i++) {
        const uint8_t *s = &raw[i * (size_t)nc];
        uint8_t *d = &out[i * 4];
        if (nc == 1 || nc == 2) {
            d[0] = d[1] = d[2] = s[0];
            d[3] = nc == 2 ? s[1] : 255;
        } else {
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
            d[3] = nc >= 4 ? s[3] : 255;
        }
    }
    *w = (uint32_t)spec.width;
    *h = (uint32_t)spec.height;
    *rgba = out;
    return BAKE_OK;
}

// OIIO picks a reader by file name; for bytes in memory we name the format from its magic.
const char *format_of_bytes(const uint8_t *d, size_t n)
{
    if (n >= 8 && std::memcmp(d, "\x89PNG\r\n\x1a\n", 8) == 0) return "png";
    if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return "jpeg";
    if (n >= 12 && std::memcmp(d, "RIFF", 4) == 0 && std::memcmp(d + 8, "WEBP", 4) == 0) return "webp";
    if (n >= 2 && d[0] == 'B' && d[1] == 'M') return "bmp";
    if (n >= 4 && (std::memcmp(d, "II*\0", 4) == 0 || std::memcmp(d, "MM\0*", 4) == 0)) return "tiff";
    return nullptr;
}

// Formats without a reliable magic (TGA, common for OBJ map_Kd) go by the
// name's extension.
const char *format_of_name(const char *name)
{
    static const char *const known[] = {"tga", "hdr", "exr", "dds", "psd", "gif"};
    const char *dot = name ? std::strrchr(name, '.') : nullptr;
    if (!dot)
        return nullptr;
    char ext[8] = {0};
    for (size_t i = 0; i + 1 < sizeof ext && dot[1 + i]; i++)
        ext[i] = (char)std::tolower((unsigned char)dot[1 + i]);
    if (std::strlen(dot + 1) >= sizeof ext)
        return nullptr;
    for (const char *k : known)
        if (std::strcmp(ext, k) == 0)
            return k;
    return nullptr;
}

} // namespace

BRIDGE_API bake_result bake__image_bridge_load_memory(const void *data, size_t size, const char *name,
                                              uint32_t *width, uint32_t *height, uint8_t **rgba,
                                              bake_error *err)
{
    *rgba = nullptr;
    try {
        const char *fmt = format_of_bytes((const uint8_t *)data, size);
        if (!fmt)
            fmt = format_of_name(name);
        if (!fmt)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: unknown image format", name);
        OIIO::Filesystem::IOMemReader proxy(const_cast<void *>(data), size);
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1); // the file's colours, not times alpha
        auto in = OIIO::ImageInput::create(fmt);
        if (!in || !in->set_ioproxy(&proxy))
            return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: no %s reader", name, fmt);
        OIIO::ImageSpec spec;
        if (!in->open(std::string("memory.") + fmt, spec, config)) {
            std::string msg = in->geterror();
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode %s image: %s", name,
                                  fmt, msg.c_str());
        }
        bake_result r = read_rgba(in.get(), name, width, height, rgba, err);
        in->close();
        return r;
    } catch (const std::exception &e) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed: %s", name, e.what());
    } catch (...) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed", name);
    }
}
