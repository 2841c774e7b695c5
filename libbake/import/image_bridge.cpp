// image_bridge.cpp — bake/image.h over OpenImageIO. Converts pixels to RGBA8;
// no other logic. Every exception is caught and returned as a result code.
#include "bake/image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

// Images larger than this on either side are refused: a bogus header must not
// make us allocate gigabytes. 16384 is the largest texture GL 3.3 drivers offer.
#define BAKE_MAX_IMAGE_SIDE 16384u

namespace {

bake_result read_rgba(OIIO::ImageInput *in, const char *name, uint32_t *w, uint32_t *h,
                      uint8_t **rgba, bake_error *err)
{
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: image has no pixels", name);
    if ((uint32_t)spec.width > BAKE_MAX_IMAGE_SIDE || (uint32_t)spec.height > BAKE_MAX_IMAGE_SIDE)
        return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: image is %dx%d, larger than %u",
                              name, spec.width, spec.height, BAKE_MAX_IMAGE_SIDE);
    const size_t pixels = (size_t)spec.width * (size_t)spec.height;
    const int nc = spec.nchannels;
    std::vector<uint8_t> raw(pixels * (size_t)nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, raw.data())) {
        std::string msg = in->geterror();
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode image: %s", name,
                              msg.c_str());
    }
    uint8_t *out = (uint8_t *)bake_malloc(pixels * 4);
    if (!out)
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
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

} // namespace

extern "C" bake_result bake_image_load(const char *path, uint32_t *width, uint32_t *height,
                                       uint8_t **rgba, bake_error *err)
{
    *rgba = nullptr;
    try {
        auto in = OIIO::ImageInput::open(path);
        if (!in) {
            std::string msg = OIIO::geterror();
            return bake_error_set(err, BAKE_ERR_IO, "%s: cannot open image: %s", path,
                                  msg.c_str());
        }
        bake_result r = read_rgba(in.get(), path, width, height, rgba, err);
        in->close();
        return r;
    } catch (const std::exception &e) {
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed: %s", path, e.what());
    } catch (...) {
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed", path);
    }
}

extern "C" bake_result bake_image_load_memory(const void *data, size_t size, const char *name,
                                              uint32_t *width, uint32_t *height, uint8_t **rgba,
                                              bake_error *err)
{
    *rgba = nullptr;
    try {
        const char *fmt = format_of_bytes((const uint8_t *)data, size);
        if (!fmt)
            return bake_error_set(err, BAKE_ERR_FORMAT, "%s: unknown image format", name);
        OIIO::Filesystem::IOMemReader proxy(const_cast<void *>(data), size);
        OIIO::ImageSpec config;
        auto in = OIIO::ImageInput::create(fmt);
        if (!in || !in->set_ioproxy(&proxy))
            return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: no %s reader", name, fmt);
        OIIO::ImageSpec spec;
        if (!in->open(std::string("memory.") + fmt, spec, config)) {
            std::string msg = in->geterror();
            return bake_error_set(err, BAKE_ERR_FORMAT, "%s: cannot decode %s image: %s", name,
                                  fmt, msg.c_str());
        }
        bake_result r = read_rgba(in.get(), name, width, height, rgba, err);
        in->close();
        return r;
    } catch (const std::exception &e) {
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed: %s", name, e.what());
    } catch (...) {
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image reader failed", name);
    }
}

extern "C" bake_result bake_image_write_png(const char *path, uint32_t width, uint32_t height,
                                            const uint8_t *rgba, bake_error *err)
{
    if (!path || !rgba || width == 0 || height == 0)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "bake_image_write_png: bad arguments");
    std::string tmp;
    try {
        std::string p(path);
        size_t slash = p.find_last_of('/');
        std::string dir = slash == std::string::npos ? std::string() : p.substr(0, slash + 1);
        tmp = dir + ".furbake-tmp-" + std::to_string((long)getpid()) + ".png";
        auto out = OIIO::ImageOutput::create("png");
        if (!out)
            return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: no PNG writer", path);
        OIIO::ImageSpec spec((int)width, (int)height, 4, OIIO::TypeDesc::UINT8);
        if (!out->open(tmp, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba) ||
            !out->close()) {
            std::string msg = out->geterror();
            std::remove(tmp.c_str());
            return bake_error_set(err, BAKE_ERR_IO, "%s: cannot write: %s", path, msg.c_str());
        }
        if (std::rename(tmp.c_str(), path) != 0) {
            std::remove(tmp.c_str());
            return bake_error_set(err, BAKE_ERR_IO, "%s: cannot write: %s", path,
                                  std::strerror(errno));
        }
        return BAKE_OK;
    } catch (const std::exception &e) {
        if (!tmp.empty()) std::remove(tmp.c_str());
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image writer failed: %s", path, e.what());
    } catch (...) {
        if (!tmp.empty()) std::remove(tmp.c_str());
        return bake_error_set(err, BAKE_ERR_INTERNAL, "%s: image writer failed", path);
    }
}
