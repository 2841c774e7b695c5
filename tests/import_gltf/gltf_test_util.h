/* gltf_test_util.h — helpers for the glTF tests: files, an independent JSON
 * view of .gltf/.glb (cJSON), base64, temporary folders. */
#ifndef GLTF_TEST_UTIL_H
#define GLTF_TEST_UTIL_H

#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The whole file, NUL-terminated; NULL when it cannot be read. */
static inline uint8_t *tu_read(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = malloc((size_t)(n > 0 ? n : 0) + 1);
    if (b && n > 0 && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[n > 0 ? n : 0] = 0;
        *size = (size_t)(n > 0 ? n : 0);
    }
    return b;
}

static inline int tu_write(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(data, 1, n, f) == n;
    return (fclose(f) == 0) && ok;
}

static inline uint32_t tu_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline uint32_t tu_be32(const uint8_t *p)
{
    return (uint32_t)p[3] | (uint32_t)p[2] << 8 | (uint32_t)p[1] << 16 | (uint32_t)p[0] << 24;
}

/* A file's glTF JSON (a .glb's JSON chunk) parsed with cJSON; *bin gets a
 * GLB's BIN chunk (or NULL). Frees nothing of the caller's. */
static inline cJSON *tu_gltf_json(const char *path, uint8_t **file, const uint8_t **bin,
                                  size_t *bin_size)
{
    size_t n = 0;
    uint8_t *b = tu_read(path, &n);
    *file = b;
    if (bin)
        *bin = NULL;
    if (!b)
        return NULL;
    if (n >= 20 && memcmp(b, "glTF", 4) == 0) {
        uint32_t jl = tu_le32(b + 12);
        if (20ull + jl > n)
            return NULL;
        if (bin && 20ull + jl + 8 <= n) {
            *bin = b + 20 + jl + 8;
            *bin_size = tu_le32(b + 20 + jl);
        }
        return cJSON_ParseWithLength((const char *)b + 20, jl);
    }
    return cJSON_ParseWithLength((const char *)b, n);
}

static inline int tu_int(const cJSON *o, const char *key, int dflt)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? (int)v->valuedouble : dflt;
}

static inline char *tu_base64(const uint8_t *d, size_t n)
{
    static const char t[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char *o = malloc(4 * ((n + 2) / 3) + 1), *p = o;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        *p++ = t[v >> 18 & 63];
        *p++ = t[v >> 12 & 63];
        *p++ = i + 1 < n ? t[v >> 6 & 63] : '=';
        *p++ = i + 2 < n ? t[v & 63] : '=';
    }
    *p = 0;
    return o;
}

/* A fresh folder under $TMPDIR (or /tmp); the caller removes its files. */
static inline char *tu_tempdir(void)
{
    const char *base = getenv("TMPDIR");
    char tmpl[512];
    snprintf(tmpl, sizeof tmpl, "%s/furbake-gltf-XXXXXX", base && *base ? base : "/tmp");
    char *d = mkdtemp(tmpl);
    return d ? strdup(d) : NULL;
}

#endif
