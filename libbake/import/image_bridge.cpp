// image_bridge.cpp — bake/image.h over OpenImageIO: decodes images held in memory
// (libbake reads the files) and encodes PNGs. Converts pixels to RGBA8; no other
// logic. Every exception is caught and returned as a result code.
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

uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

struct crc_table {
    uint32_t v[256];
    crc_table()
    {
        for (uint32_t i = 0; i < 256; i++) {
            uint32_t c = i;
            for (int k = 0; k < 8; k++)
                c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            v[i] = c;
        }
    }
};

uint32_t crc32_png(const uint8_t *p, size_t n)
{
    static const crc_table table; // C++11: initialised once, before any thread reads it
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++)
        c = table.v[(c ^ p[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

// A PNG's chunk structure (PNG spec, 5.3: length, type, data, CRC), checked
// before libpng sees it, and a copy with the critical chunks only (IHDR,
// PLTE, IDAT, IEND) and tRNS. OpenImageIO creates libpng's reader with its
// default handlers, which print to stderr ("libpng error: ...", "libpng
// warning: iCCP: ..."), and its read callback leaks a message when a file
// ends early (libpng longjmps over it): a truncated file or a bad CRC is
// refused here in our words, and ancillary chunks (colour profiles, text,
// gamma: not used for the base colour) never reach libpng.
bool png_clean(const uint8_t *d, size_t n, std::vector<uint8_t> &out, std::string &why)
{
    size_t at = 8;
    bool ihdr = false, idat = false;
    out.assign(d, d + 8);
    while (true) {
        if (n - at < 12) {
            why = "truncated (no IEND chunk)";
            return false;
        }
        const uint32_t len = be32(d + at);
        const uint8_t *type = d + at + 4;
        if (len > 0x7FFFFFFFu || len > n - at - 12) {
            why = "truncated (a chunk runs past the end)";
            return false;
        }
        if (crc32_png(type, 4 + (size_t)len) != be32(d + at + 8 + len)) {
            why = std::string("chunk ") + std::string((const char *)type, 4) + ": bad CRC";
            for (char &c : why)
                if ((unsigned char)c < 0x20 || (unsigned char)c > 0x7e)
                    c = '?';
            return false;
        }
        const bool is_ihdr = std::memcmp(type, "IHDR", 4) == 0;
        if (at == 8 && !is_ihdr) {
            why = "the first chunk is not IHDR";
            return false;
        }
        const bool critical = !(type[0] & 0x20);
        const bool keep = critical || std::memcmp(type, "tRNS", 4) == 0;
        if (critical && !is_ihdr && std::memcmp(type, "PLTE", 4) != 0 &&
            std::memcmp(type, "IDAT", 4) != 0 && std::memcmp(type, "IEND", 4) != 0) {
            why = "an unknown critical chunk";
            return false;
        }
        ihdr |= is_ihdr;
        idat |= std::memcmp(type, "IDAT", 4) == 0;
        if (keep)
            out.insert(out.end(), d + at, d + at + 12 + len);
        at += 12 + (size_t)len;
        if (std::memcmp(type, "IEND", 4) == 0)
            break;
    }
    if (!ihdr || !idat) {
        why = "no image data (IDAT)";
        return false;
    }
    return true;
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
        std::vector<uint8_t> png;
        if (std::strcmp(fmt, "png") == 0) {
            std::string why;
            if (!png_clean((const uint8_t *)data, size, png, why))
                return bake__error_set(err, BAKE_ERR_FORMAT, "%s: PNG %s", name, why.c_str());
            data = png.data();
            size = png.size();
        }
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

/* The PNG file's bytes in memory (bake__malloc'd): the library writes them through the
 * one atomic output file (formats, fur_outfile). */
BRIDGE_API bake_result bake__image_bridge_encode_png(uint32_t width, uint32_t height, const uint8_t *rgba,
                                                    uint8_t **png, size_t *png_size, bake_error *err)
{
    if (!rgba || !png || !png_size || width == 0 || height == 0)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_image_write_png: bad arguments");
    *png = nullptr;
    *png_size = 0;
    try {
        std::vector<unsigned char> bytes;
        OIIO::Filesystem::IOVecOutput proxy(bytes);
        auto out = OIIO::ImageOutput::create("png");
        if (!out)
            return bake__error_set(err, BAKE_ERR_INTERNAL, "no PNG writer");
        OIIO::ImageSpec spec((int)width, (int)height, 4, OIIO::TypeDesc::UINT8);
        if (!out->set_ioproxy(&proxy) || !out->open("memory.png", spec) ||
            !out->write_image(OIIO::TypeDesc::UINT8, rgba) || !out->close()) {
            std::string msg = out->geterror();
            return bake__error_set(err, BAKE_ERR_INTERNAL, "cannot encode a PNG: %s", msg.c_str());
        }
        uint8_t *copy = static_cast<uint8_t *>(bake__malloc(bytes.size() ? bytes.size() : 1));
        if (!copy)
            return bake__error_set(err, BAKE_ERR_NOMEM, "out of memory");
        if (!bytes.empty())
            std::memcpy(copy, bytes.data(), bytes.size());
        *png = copy;
        *png_size = bytes.size();
        return BAKE_OK;
    } catch (const std::exception &e) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "image writer failed: %s", e.what());
    } catch (...) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "image writer failed");
    }
}
