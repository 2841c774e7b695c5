/* gltf_material.c — materials (base colour factor and texture) and images:
 * embedded, in a bufferView, or in a file read through the resolver. */
#include "gltf_import.h"
#include "bake/image.h"

#include <stdio.h>
#include <string.h>

bake_result gltf_copy_materials(const ctx *c, bake_mesh *m)
{
    const bake__gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->material_count; i++) {
        const bake__gltf_material *s = &d->materials[i];
        bake_material *o = &m->materials[i];
        if (bake_mesh_set_string(&o->name, s->name) != BAKE_OK)
            return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        if (s->base_color_len != 4)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  "%s: material %u: baseColorFactor has %u numbers, not 4", c->name,
                                  i, s->base_color_len);
        for (int k = 0; k < 4; k++)
            o->base_color[k] = (float)s->base_color[k];
        o->base_color_image = -1;
        if (s->base_color_texture >= 0) {
            if (s->base_color_texture >= d->texture_count)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      "%s: material %u: texture %lld does not exist", c->name, i,
                                      (long long)s->base_color_texture);
            int64_t img = d->texture_sources[s->base_color_texture];
            if (img < -1 || img >= d->image_count)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      "%s: texture %lld: image %lld does not exist", c->name,
                                      (long long)s->base_color_texture, (long long)img);
            /* No source: the image is in an extension (KTX2, WebP) we do not read. */
            o->base_color_image = (int32_t)img;
        }
        if (s->base_color_texcoord < 0 || s->base_color_texcoord > UINT32_MAX)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  "%s: material %u: invalid baseColorTexture texCoord %lld",
                                  c->name, i, (long long)s->base_color_texcoord);
        o->base_color_uv = (uint32_t)s->base_color_texcoord;
    }
    return BAKE_OK;
}

static int hexval(char ch)
{
    if (ch >= '0' && ch <= '9')
        return ch - '0';
    if (ch >= 'a' && ch <= 'f')
        return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F')
        return ch - 'A' + 10;
    return -1;
}

/* The URI with %XX escapes decoded (RFC 3986 §2.1), or NULL for a %00 or
 * when out of memory. */
static char *decode_uri(const char *uri)
{
    size_t ul = strlen(uri);
    char *o = bake__malloc(ul + 1);
    if (!o)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < ul; i++) {
        int hi, lo;
        if (uri[i] == '%' && i + 2 < ul + 1 && (hi = hexval(uri[i + 1])) >= 0 &&
            (lo = hexval(uri[i + 2])) >= 0) {
            char ch = (char)(hi * 16 + lo);
            if (ch == 0) {
                bake_free(o);
                return NULL;
            }
            o[k++] = ch;
            i += 2;
        } else {
            o[k++] = uri[i];
        }
    }
    o[k] = 0;
    return o;
}

/* The largest external image file read. */
#define GLTF_MAX_IMAGE_FILE ((size_t)1 << 30)

/* Images are optional for the mesh: one that is missing or does not decode
 * keeps its reference with width 0 (validation reports it). */
bake_result gltf_copy_images(const ctx *c, int decode, bake_mesh *m)
{
    const bake__gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->image_count; i++) {
        const bake__gltf_image *s = &d->images[i];
        int data_uri = strncmp(s->uri, "data:", 5) == 0 || strcmp(s->uri, GLTF_UNREADABLE_IMAGE) == 0;
        if (bake_mesh_set_string(&m->images[i].uri, data_uri ? "" : s->uri) != BAKE_OK ||
            bake_mesh_set_string(&m->images[i].name, s->name) != BAKE_OK)
            return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        if (!decode) {
            /* not read, but a reference the rule refuses is still the asset's fault */
            if (!data_uri && s->uri[0]) {
                char *ref = decode_uri(s->uri);
                char what[32];
                snprintf(what, sizeof what, "image %u uri", i);
                const bake_import_ref q = {ref, "", c->name, what, GLTF_MAX_IMAGE_FILE, 1};
                bake_result r = ref ? bake__resolve_check(c->files->res, &q, c->err)
                                    : bake__error_set(c->err, BAKE_ERR_DATA,
                                                     "%s: image %u: uri holds a %%00 (NUL) escape",
                                                     c->name, i);
                bake_free(ref);
                if (r != BAKE_OK)
                    return r;
            }
            continue;
        }
        char label[BAKE_ERROR_MESSAGE_MAX / 2];
        snprintf(label, sizeof label, "%s: image %u", c->name, i);
        bake_error ierr = {0};
        ctx ic = *c; /* a broken image is not the mesh's error: messages go to ierr */
        ic.err = &ierr;
        uint32_t w = 0, h = 0;
        uint8_t *rgba = NULL;
        bake_result r = BAKE_ERR_DATA;
        if (s->view >= 0) {
            const uint8_t *data;
            uint64_t len;
            if (gltf_view_bytes(&ic, label, s->view, &data, &len, NULL) == BAKE_OK)
                r = bake_image_load_memory(data, (size_t)len, label, &w, &h, &rgba, &ierr);
        } else if (s->bytes) {
            r = bake_image_load_memory(s->bytes, s->size, label, &w, &h, &rgba, &ierr);
        } else if (!data_uri && s->uri[0]) {
            char *ref = decode_uri(s->uri);
            if (!ref)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      "%s: image %u: uri holds a %%00 (NUL) escape", c->name, i);
            char what[32];
            snprintf(what, sizeof what, "image %u uri", i);
            const bake_import_ref q = {ref, "", c->name, what, GLTF_MAX_IMAGE_FILE, 0};
            bake__resolved file;
            r = bake__resolve_read(c->files->res, &q, &file, &ierr);
            bake_free(ref);
            if (r == BAKE_ERR_DATA || r == BAKE_ERR_NOMEM) {
                /* refused by the resolver: the asset's fault, not a broken image */
                if (c->err)
                    *c->err = ierr;
                return r;
            }
            if (r == BAKE_OK) {
                r = bake_image_load_memory(file.data, file.size, label, &w, &h, &rgba, &ierr);
                if (r == BAKE_OK && bake__mesh_add_file(m, file.dep) != BAKE_OK) {
                    bake__resolve_release(c->files->res, &file);
                    bake_free(rgba);
                    return BAKE_ERR_NOMEM;
                }
                bake__resolve_release(c->files->res, &file);
            }
        }
        if (r == BAKE_OK) {
            bake_mesh_set_image_pixels(m, i, w, h, rgba);
        } else {
            bake_free(rgba);
            /* no image reader at all is an installation fault, not a broken image: the
             * import fails with the reason instead of dropping every texture */
            if (ierr.code == BAKE_ERR_INTERNAL) {
                if (c->err)
                    *c->err = ierr;
                return BAKE_ERR_INTERNAL;
            }
        }
    }
    return BAKE_OK;
}

/* Required extensions furbake can honour: its own geometry ones, and those
 * that change only materials, textures or lights, which it does not read. */
int gltf_extension_supported(const char *e)
{
    static const char *const ok[] = {"KHR_draco_mesh_compression", "KHR_mesh_quantization",
                                     "KHR_texture_basisu", "EXT_texture_webp",
                                     "KHR_lights_punctual", "KHR_materials_"};
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++) {
        size_t n = strlen(ok[i]);
        if (ok[i][n - 1] == '_' ? strncmp(e, ok[i], n) == 0 : strcmp(e, ok[i]) == 0)
            return 1;
    }
    return 0;
}
