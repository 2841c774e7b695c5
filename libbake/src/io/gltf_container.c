/* gltf_container.c — the bytes around a glTF document:
 * splitting a GLB container, and the JSON pre-pass that finds Draco
 * primitives before tinygltf sees the document (see gltf_bridge.cpp for why
 * tinygltf's own Draco path stays off).
 *
 * Why the JSON is parsed twice (cJSON here, then nlohmann inside tinygltf):
 * the pre-pass checks what tinygltf cannot be asked to check and would act on
 * unchecked: duplicate keys (nlohmann keeps the last silently), integers out
 * of int range (tinygltf converts them with undefined behaviour), the byte
 * order mark, the Draco extension's references (its own Draco path trusts
 * them), and images it would fail the whole asset on (rewritten to a marker).
 * Measured (RelWithDebInfo, 2-core VM, 50 runs each): Fox.gltf, a 45 kB
 * document, 0.46 ms of a 2.1 ms import; CesiumMilkTruck.gltf, 13 kB, 0.12 ms
 * of 1.7 ms; a GLB's JSON is a few kB whatever its triangle count. Parsing
 * once would mean giving up these checks or writing our own glTF parser. */
#define _POSIX_C_SOURCE 200809L /* fileno */
#include "asset_ref.h"
#include "gltf_internal.h"

#include <cJSON.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define GLB_MAGIC 0x46546C67u      /* "glTF" */
#define GLB_CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define GLB_CHUNK_BIN 0x004E4942u  /* "BIN\0" */

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void wr32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

int gltf_is_glb(const uint8_t *bytes, size_t size)
{
    return size >= 4 && rd32(bytes) == GLB_MAGIC;
}

/* glTF 2.0 §4 (GLB file format): a 12-byte header (magic, version 2,
 * total length), then chunks of (length, type, data), each 4-byte aligned;
 * the first chunk is JSON, an optional BIN chunk comes second, chunks of other
 * types are skipped. tinygltf 2.7 checks less (its BIN bound ignores the chunk
 * header), so every rule it relies on is checked here first. */
bake_result gltf_glb_split(const char *name, const uint8_t *b, size_t n, gltf_glb *out,
                           bake_error *err)
{
    memset(out, 0, sizeof *out);
    if (n < 12)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB header truncated (%zu bytes)", name,
                              n);
    if (rd32(b) != GLB_MAGIC)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a GLB file (bad magic)", name);
    uint32_t version = rd32(b + 4), length = rd32(b + 8);
    if (version != 2)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: GLB version %u (furbake reads 2)",
                              name, version);
    if (length != n)
        return bake__error_set(err, BAKE_ERR_FORMAT,
                              "%s: GLB header says %u bytes, the file has %zu", name, length, n);
    size_t off = 12;
    unsigned chunk = 0;
    while (off < n) {
        if (n - off < 8)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB chunk %u: header truncated",
                                  name, chunk);
        uint32_t clen = rd32(b + off), ctype = rd32(b + off + 4);
        if (clen % 4 != 0)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: GLB chunk %u: length %u is not a multiple of 4", name,
                                  chunk, clen);
        if (clen > n - off - 8)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: GLB chunk %u: %u bytes run past the end of the file", name,
                                  chunk, clen);
        const uint8_t *data = b + off + 8;
        if (chunk == 0 && ctype != GLB_CHUNK_JSON)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB: the first chunk is not JSON",
                                  name);
        if (ctype == GLB_CHUNK_JSON) {
            if (chunk != 0)
                return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB chunk %u: a second JSON chunk",
                                      name, chunk);
            if (clen == 0)
                return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB: the JSON chunk is empty",
                                      name);
            out->json = data;
            out->json_size = clen;
            /* glTF 2.0 §4.4: JSON padding is spaces; some writers pad with zeros. */
            while (out->json_size > 0 && out->json[out->json_size - 1] == 0)
                out->json_size--;
        } else if (ctype == GLB_CHUNK_BIN) {
            if (chunk != 1)
                return bake__error_set(err, BAKE_ERR_FORMAT,
                                      "%s: GLB chunk %u: a BIN chunk must be the second chunk",
                                      name, chunk);
            out->bin = data;
            out->bin_size = clen;
            out->has_bin = 1;
        }
        off += 8 + (size_t)clen;
        chunk++;
    }
    if (!out->json)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: GLB has no JSON chunk", name);
    return BAKE_OK;
}

int gltf_glb_is_canonical(const uint8_t *bytes, size_t size, const gltf_glb *g)
{
    /* What gltf_glb_compose writes for g, byte for byte: the JSON chunk first
     * and unpadded by zeros (json_size a multiple of 4 and the whole chunk),
     * then a non-empty BIN chunk or none, and nothing else (no other chunks,
     * no trailing bytes: the total length would differ). */
    if (g->json != bytes + 20 || g->json_size % 4 != 0 || (g->has_bin && g->bin_size == 0))
        return 0;
    uint64_t total = 20 + (uint64_t)g->json_size + (g->has_bin ? 8 + (uint64_t)g->bin_size : 0);
    return total == size && (!g->has_bin || g->bin == bytes + 28 + g->json_size);
}

bake_result gltf_glb_compose(const char *name, const uint8_t *json, size_t json_size,
                             const uint8_t *bin, size_t bin_size, uint8_t **bytes, size_t *size,
                             bake_error *err)
{
    *bytes = NULL;
    size_t jpad = (json_size + 3) & ~(size_t)3;
    /* tinygltf wants a BIN chunk of at least 4 bytes; an empty one is dropped. */
    size_t bpad = bin_size ? ((bin_size + 3) & ~(size_t)3) : 0;
    uint64_t total = 12 + 8 + (uint64_t)jpad + (bpad ? 8 + (uint64_t)bpad : 0);
    if (total > GLTF_MAX_FILE_SIZE)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: GLB too large", name);
    uint8_t *o = bake__malloc((size_t)total);
    if (!o)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    wr32(o, GLB_MAGIC);
    wr32(o + 4, 2);
    wr32(o + 8, (uint32_t)total);
    wr32(o + 12, (uint32_t)jpad);
    wr32(o + 16, GLB_CHUNK_JSON);
    memcpy(o + 20, json, json_size);
    memset(o + 20 + json_size, ' ', jpad - json_size);
    if (bpad) {
        uint8_t *c = o + 20 + jpad;
        wr32(c, (uint32_t)bpad);
        wr32(c + 4, GLB_CHUNK_BIN);
        memcpy(c + 8, bin, bin_size);
        memset(c + 8 + bin_size, 0, bpad - bin_size);
    }
    *bytes = o;
    *size = (size_t)total;
    return BAKE_OK;
}

/* --- JSON pre-pass ------------------------------------------------------ */

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* glTF 2.0, "JSON Encoding": names within a JSON object MUST be unique.
 * Parsers disagree on duplicates (cJSON keeps the first, tinygltf's the last),
 * so a file with them is refused rather than read two ways. */
static bake_result check_unique_keys(const cJSON *o, const char *name, bake_error *err)
{
    if (cJSON_IsObject(o)) {
        size_t n = 0;
        for (const cJSON *c = o->child; c; c = c->next)
            n++;
        if (n > 1) {
            const char **keys = bake__malloc(bake__mul_size(n, sizeof *keys));
            if (!keys)
                return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            size_t i = 0;
            for (const cJSON *c = o->child; c; c = c->next)
                keys[i++] = c->string ? c->string : "";
            qsort(keys, n, sizeof *keys, cmp_str);
            for (i = 1; i < n; i++)
                if (strcmp(keys[i - 1], keys[i]) == 0) {
                    bake_result r = bake__error_set(err, BAKE_ERR_FORMAT,
                                                   "%s: JSON object has the key \"%.64s\" twice",
                                                   name, keys[i]);
                    bake_free(keys);
                    return r;
                }
            bake_free(keys);
        }
    }
    if (cJSON_IsObject(o) || cJSON_IsArray(o))
        for (const cJSON *c = o->child; c; c = c->next) {
            bake_result r = check_unique_keys(c, name, err);
            if (r != BAKE_OK)
                return r;
        }
    return BAKE_OK;
}

/* A JSON number that is an integer in [lo, hi], as int64. */
static int json_int(const cJSON *v, int64_t lo, int64_t hi, int64_t *out)
{
    if (!cJSON_IsNumber(v))
        return 0;
    double d = v->valuedouble;
    if (!(d >= (double)lo && d <= (double)hi) || d != (double)(int64_t)d)
        return 0;
    *out = (int64_t)d;
    return 1;
}

void gltf_draco_table_free(gltf_draco_table *t)
{
    if (!t->prims)
        return;
    for (uint32_t i = 0; i < t->prim_count; i++) {
        for (uint32_t a = 0; a < t->prims[i].attribute_count; a++)
            bake_free(t->prims[i].attributes[a].name);
        bake_free(t->prims[i].attributes);
    }
    bake_free(t->prims);
    bake_free(t->mesh_first);
    memset(t, 0, sizeof *t);
}

const gltf_draco_prim *gltf_prim_info(const gltf_draco_table *t, uint32_t mesh, uint32_t prim)
{
    if (!t->prims || mesh >= t->mesh_count)
        return NULL;
    uint32_t first = t->mesh_first[mesh], end = t->mesh_first[mesh + 1];
    if (prim >= end - first)
        return NULL;
    return &t->prims[first + prim];
}

/* Records one primitive's KHR_draco_mesh_compression object. */
static bake_result record_draco(const char *name, uint32_t mi, uint32_t pi, const cJSON *ext,
                                gltf_draco_prim *d, bake_error *err)
{
    d->present = 1;
    const cJSON *bv = cJSON_GetObjectItemCaseSensitive(ext, "bufferView");
    if (!json_int(bv, 0, INT32_MAX, &d->view))
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: mesh %u primitive %u: KHR_draco_mesh_compression needs an "
                              "integer bufferView",
                              name, mi, pi);
    const cJSON *attrs = cJSON_GetObjectItemCaseSensitive(ext, "attributes");
    if (!cJSON_IsObject(attrs))
        return bake__error_set(err, BAKE_ERR_DATA,
                              "%s: mesh %u primitive %u: KHR_draco_mesh_compression needs an "
                              "attributes object",
                              name, mi, pi);
    uint32_t n = 0;
    for (const cJSON *c = attrs->child; c; c = c->next)
        n++;
    d->attributes = bake__calloc(n, sizeof *d->attributes);
    if (!d->attributes)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    for (const cJSON *c = attrs->child; c; c = c->next) {
        int64_t id;
        if (!json_int(c, 0, UINT32_MAX, &id))
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: mesh %u primitive %u: Draco attribute \"%.64s\" needs an "
                                  "unsigned integer id",
                                  name, mi, pi, c->string ? c->string : "");
        gltf_draco_attr *a = &d->attributes[d->attribute_count++];
        a->id = (uint32_t)id;
        if (bake_mesh_set_string(&a->name, c->string ? c->string : "") != BAKE_OK)
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }
    return BAKE_OK;
}

/* Records a primitive's indices accessor. tinygltf refuses an indices
 * accessor without a bufferView, which glTF allows (zeros, or sparse data)
 * and which every Draco primitive has (its data is in the compressed
 * stream); such an "indices" is taken out of what tinygltf parses. Returns 1
 * when it was taken out. */
static int record_indices(const char *name, uint32_t mi, uint32_t pi, cJSON *prim,
                          const cJSON *accessors, gltf_draco_prim *d, bake_result *r,
                          bake_error *err)
{
    d->indices = -1;
    *r = BAKE_OK;
    cJSON *idx = cJSON_GetObjectItemCaseSensitive(prim, "indices");
    if (!idx)
        return 0;
    if (!json_int(idx, 0, INT32_MAX, &d->indices)) {
        *r = bake__error_set(err, BAKE_ERR_DATA,
                            "%s: mesh %u primitive %u: indices is not an accessor index", name, mi,
                            pi);
        return 0;
    }
    const cJSON *acc = cJSON_GetArrayItem(accessors, (int)d->indices);
    if (!d->present && cJSON_IsObject(acc) && cJSON_GetObjectItemCaseSensitive(acc, "bufferView"))
        return 0;
    cJSON_DeleteItemFromObjectCaseSensitive(prim, "indices");
    return 1;
}

/* Integer fields. tinygltf reads indices, enums and sparse offsets as int,
 * so 4294967296 becomes 0 and 2147483648 a negative number: every such
 * field must be an integer in 0..INT32_MAX. Byte offsets, lengths, strides
 * and counts it reads as size_t: integers in 0..2^53. Values of an
 * "attributes" object (and of morph "targets") are accessor indices.
 * "extras" is the application's and is not looked at. */
static const char *const index_keys[] = {
    "bufferView", "buffer", "indices", "material", "mesh", "skin", "camera", "children",
    "nodes", "scene", "joints", "skeleton", "inverseBindMatrices", "source", "sampler", "index",
    "texCoord", "node", "input", "output", "mode", "componentType", "target", "magFilter",
    "minFilter", "wrapS", "wrapT", "light"};
static const char *const size_keys[] = {"byteOffset", "byteLength", "byteStride", "count"};

static int key_in(const char *k, const char *const *set, size_t n)
{
    for (size_t i = 0; k && i < n; i++)
        if (strcmp(k, set[i]) == 0)
            return 1;
    return 0;
}

typedef struct int_walk {
    const char *name;
    bake_error *err;
    char path[256];
} int_walk;

/* kind: 0 an index or enum, 1 a sparse count or offset, 2 a size_t size */
static bake_result check_number(int_walk *w, const cJSON *v, int kind)
{
    static const char *const what[] = {"an index or enum", "a sparse count or byte offset",
                                       "a byte offset, length, stride or count"};
    const double d = v->valuedouble;
    const double hi = kind < 2 ? (double)INT32_MAX : 9007199254740992.0;
    if (d >= 0 && d <= hi && d == (double)(int64_t)d)
        return BAKE_OK;
    return bake__error_set(w->err, BAKE_ERR_DATA, "%s: %s is %.17g, which is not %s (an integer in "
                          "0..%.0f)", w->name, w->path, d, what[kind], hi);
}

/* mode: 0 plain, 1 inside "sparse" (its count and byteOffset are int),
 * 2 the values of an attributes object. */
static bake_result walk_integers(int_walk *w, const cJSON *node, int mode)
{
    const size_t plen = strlen(w->path);
    bake_result r = BAKE_OK;
    unsigned i = 0;
    for (const cJSON *c = node->child; c && r == BAKE_OK; c = c->next, i++) {
        const char *key = cJSON_IsObject(node) ? c->string : NULL;
        if (key && strcmp(key, "extras") == 0)
            continue;
        if (key)
            snprintf(w->path + plen, sizeof w->path - plen, "%s%.40s", plen ? "." : "", key);
        else
            snprintf(w->path + plen, sizeof w->path - plen, "[%u]", i);
        /* an array element checks as its array's key */
        const char *k = key ? key : node->string;
        int child_mode = mode == 2 && !key ? 0 : mode;
        if (key && (strcmp(key, "attributes") == 0 || strcmp(key, "targets") == 0))
            child_mode = 2;
        else if (key && strcmp(key, "sparse") == 0)
            child_mode = 1;
        else if (mode == 2 && key)
            child_mode = 0;
        if (cJSON_IsNumber(c)) {
            const int idx = (mode == 2 && key) ||
                            key_in(k, index_keys, sizeof index_keys / sizeof *index_keys);
            const int sz = key_in(k, size_keys, 4);
            if (idx || sz)
                r = check_number(w, c, idx ? 0 : mode == 1 ? 1 : 2);
        } else if (cJSON_IsArray(c) || cJSON_IsObject(c)) {
            /* targets: an array of attribute objects */
            int m2 = child_mode;
            if (!key && node->string && strcmp(node->string, "targets") == 0)
                m2 = 2;
            r = walk_integers(w, c, m2);
        }
        w->path[plen] = 0;
    }
    return r;
}

/* glTF 2.0 §3.2 (asset): version is "<major>.<minor>"; furbake reads 2.x
 * files that do not require more than 2.0 (minVersion). */
static bake_result check_version(const char *name, const cJSON *root, bake_error *err)
{
    const cJSON *asset = cJSON_GetObjectItemCaseSensitive(root, "asset");
    const cJSON *keys[2] = {cJSON_GetObjectItemCaseSensitive(asset, "version"),
                            cJSON_GetObjectItemCaseSensitive(asset, "minVersion")};
    for (int k = 0; k < 2; k++) {
        if (!keys[k] && k == 1)
            continue;
        const char *v = cJSON_GetStringValue(keys[k]);
        unsigned major = 0, minor = 0;
        int used = 0;
        if (!v || sscanf(v, "%3u.%3u%n", &major, &minor, &used) != 2 || v[used] != 0 ||
            !(v[0] >= '0' && v[0] <= '9'))
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: asset.%s is missing or not \"2.0\"",
                                  name, k ? "minVersion" : "version");
        if (major != 2 || (k == 1 && minor != 0))
            return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                                  "%s: asset.%s is %s (furbake reads glTF 2.0)", name,
                                  k ? "minVersion" : "version", v);
    }
    return BAKE_OK;
}

/* tinygltf's DecodeDataURI: the media types it knows, and data it decodes
 * to at least one byte (two leading base64 characters). */
static int tinygltf_decodes(const char *uri)
{
    static const char *const prefixes[] = {
        "data:application/octet-stream;base64,", "data:image/jpeg;base64,",
        "data:image/png;base64,", "data:image/bmp;base64,", "data:image/gif;base64,",
        "data:text/plain;base64,", "data:application/gltf-buffer;base64,"};
    for (size_t i = 0; i < sizeof prefixes / sizeof *prefixes; i++) {
        size_t n = strlen(prefixes[i]);
        if (strncmp(uri, prefixes[i], n) == 0) {
            const char *d = uri + n;
            int ok = 1;
            for (int k = 0; k < 2; k++)
                ok = ok && ((d[k] >= 'A' && d[k] <= 'Z') || (d[k] >= 'a' && d[k] <= 'z') ||
                            (d[k] >= '0' && d[k] <= '9') || d[k] == '+' || d[k] == '/');
            return ok;
        }
    }
    return 0;
}

/* An image tinygltf would fail the whole file on (a data: URI it cannot
 * decode, a bufferView that does not exist, both or neither of uri and
 * bufferView) gets GLTF_UNREADABLE_IMAGE as its uri instead: images are
 * optional for the mesh, so such an image ends up undecoded (width 0).
 * Returns 1 when the JSON changed. */
static int neutralize_images(cJSON *root)
{
    const cJSON *views = cJSON_GetObjectItemCaseSensitive(root, "bufferViews");
    const cJSON *buffers = cJSON_GetObjectItemCaseSensitive(root, "buffers");
    const int64_t nviews = cJSON_GetArraySize(views), nbuffers = cJSON_GetArraySize(buffers);
    int changed = 0;
    cJSON *img;
    cJSON_ArrayForEach(img, cJSON_GetObjectItemCaseSensitive(root, "images"))
    {
        if (!cJSON_IsObject(img))
            continue; /* tinygltf refuses the file: malformed JSON, not a bad image */
        const cJSON *uri = cJSON_GetObjectItemCaseSensitive(img, "uri");
        const cJSON *bv = cJSON_GetObjectItemCaseSensitive(img, "bufferView");
        int64_t v, b;
        int ok;
        if (bv && !uri)
            ok = json_int(bv, 0, nviews - 1, &v) &&
                 json_int(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(views, (int)v),
                                                           "buffer"),
                          0, nbuffers - 1, &b);
        else if (uri && !bv)
            ok = cJSON_IsString(uri) &&
                 (strncmp(uri->valuestring, "data:", 5) != 0 || tinygltf_decodes(uri->valuestring));
        else
            ok = 0;
        if (ok)
            continue;
        cJSON_DeleteItemFromObjectCaseSensitive(img, "bufferView");
        cJSON_DeleteItemFromObjectCaseSensitive(img, "uri");
        cJSON_AddStringToObject(img, "uri", GLTF_UNREADABLE_IMAGE);
        changed = 1;
    }
    return changed;
}

/* glb_bin: the buffers in the BIN chunk (no uri) get GLTF_GLB_BIN_URI.
 * Returns whether one did, or -1 when out of memory. */
static int mark_bin_buffers(cJSON *root)
{
    cJSON *buffers = cJSON_GetObjectItemCaseSensitive(root, "buffers"), *b;
    int changed = 0;
    if (!cJSON_IsArray(buffers))
        return 0;
    cJSON_ArrayForEach(b, buffers)
    {
        const cJSON *len = cJSON_IsObject(b) ? cJSON_GetObjectItemCaseSensitive(b, "byteLength")
                                             : NULL;
        /* walk_integers made a byteLength that is a number a size in 0..2^53 */
        if (!cJSON_IsNumber(len) || cJSON_GetObjectItemCaseSensitive(b, "uri"))
            continue;
        char uri[sizeof GLTF_GLB_BIN_URI + 24];
        snprintf(uri, sizeof uri, GLTF_GLB_BIN_URI "%llu", (unsigned long long)len->valuedouble);
        if (!cJSON_AddStringToObject(b, "uri", uri))
            return -1;
        changed = 1;
    }
    return changed;
}

bake_result gltf_json_prepass(const char *name, const uint8_t *json, size_t size, int glb_bin,
                              gltf_draco_table *table, char **rewritten, size_t *rewritten_size,
                              bake_error *err)
{
    memset(table, 0, sizeof *table);
    *rewritten = NULL;
    *rewritten_size = 0;
    /* glTF 2.0, "JSON Encoding": UTF-8 without a byte order mark. */
    if (size >= 3 && json[0] == 0xEF && json[1] == 0xBB && json[2] == 0xBF)
        return bake__error_set(err, BAKE_ERR_FORMAT,
                              "%s: JSON starts with a byte order mark (glTF forbids it)", name);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts((const char *)json, size, &end, 0);
    if (!root) {
        size_t at = end && end >= (const char *)json ? (size_t)(end - (const char *)json) : 0;
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: invalid JSON near byte %zu", name, at);
    }
    bake_result r = BAKE_OK;
    if (!cJSON_IsObject(root)) {
        r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: the JSON is not an object", name);
        goto done;
    }
    r = check_unique_keys(root, name, err);
    if (r == BAKE_OK)
        r = check_version(name, root, err);
    if (r == BAKE_OK) {
        int_walk w = {name, err, {0}};
        r = walk_integers(&w, root, 0);
    }
    if (r != BAKE_OK)
        goto done;
    const cJSON *accessors = cJSON_GetObjectItemCaseSensitive(root, "accessors");

    const cJSON *meshes = cJSON_GetObjectItemCaseSensitive(root, "meshes");
    uint32_t mesh_count = cJSON_IsArray(meshes) ? (uint32_t)cJSON_GetArraySize(meshes) : 0;
    uint64_t prims = 0;
    int any = 0;
    const cJSON *m;
    if (mesh_count) {
        table->mesh_first = bake__calloc((size_t)mesh_count + 1, sizeof *table->mesh_first);
        if (!table->mesh_first) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        table->mesh_count = mesh_count;
        uint32_t mi = 0;
        cJSON_ArrayForEach(m, meshes)
        {
            table->mesh_first[mi++] = (uint32_t)prims;
            const cJSON *ps = cJSON_IsObject(m) ? cJSON_GetObjectItemCaseSensitive(m, "primitives")
                                                : NULL;
            if (cJSON_IsArray(ps))
                prims += (uint64_t)cJSON_GetArraySize(ps);
            if (prims > UINT32_MAX / 2) {
                r = bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: too many primitives", name);
                goto done;
            }
        }
        table->mesh_first[mesh_count] = (uint32_t)prims;
        table->prims = bake__calloc(prims, sizeof *table->prims);
        if (!table->prims) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        table->prim_count = (uint32_t)prims;
        mi = 0;
        cJSON_ArrayForEach(m, meshes)
        {
            const cJSON *ps = cJSON_IsObject(m) ? cJSON_GetObjectItemCaseSensitive(m, "primitives")
                                                : NULL;
            uint32_t pi = 0;
            cJSON *p;
            if (cJSON_IsArray(ps))
                cJSON_ArrayForEach(p, ps)
                {
                    const cJSON *exts = cJSON_IsObject(p)
                                            ? cJSON_GetObjectItemCaseSensitive(p, "extensions")
                                            : NULL;
                    const cJSON *ext = cJSON_IsObject(exts) ? cJSON_GetObjectItemCaseSensitive(
                                                                  exts, "KHR_draco_mesh_compression")
                                                            : NULL;
                    gltf_draco_prim *d = &table->prims[table->mesh_first[mi] + pi];
                    if (ext) {
                        r = record_draco(name, mi, pi, ext, d, err);
                        if (r != BAKE_OK)
                            goto done;
                    }
                    if (cJSON_IsObject(p)) {
                        any |= record_indices(name, mi, pi, p, accessors, d, &r, err);
                        if (r != BAKE_OK)
                            goto done;
                    } else {
                        d->indices = -1;
                    }
                    pi++;
                }
            mi++;
        }
    }
    any |= neutralize_images(root);
    if (glb_bin) {
        int marked = mark_bin_buffers(root);
        if (marked < 0) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        any |= marked;
    }
    if (any) {
        char *s = cJSON_PrintUnformatted(root);
        if (!s) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        size_t len = strlen(s);
        *rewritten = bake__malloc(len + 1);
        if (!*rewritten) {
            cJSON_free(s);
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        memcpy(*rewritten, s, len + 1);
        *rewritten_size = len;
        cJSON_free(s);
    }
done:
    cJSON_Delete(root);
    if (r != BAKE_OK)
        gltf_draco_table_free(table);
    return r;
}
