/* import_poly.c — OBJ, PLY, OFF and STL into a bake_mesh, over the OpenMesh
 * bridge (polymesh.h: the file's polygons on the file's vertices).
 *
 * What each format gives:
 *   OBJ  positions; per-corner normals (vn) and texcoords (vt); polygons
 *        triangulated; usemtl groups become primitives, their .mtl materials
 *        (newmtl, Kd, d/Tr, map_Kd) materials, map_Kd the base colour image.
 *        OpenMesh's OBJ reader removes a face's repeated vertices and skips faces
 *        left with fewer than 3; we follow it. It exposes no material name per
 *        face, so we read the usemtl/mtllib lines and the .mtl files ourselves
 *        and check that our face count matches OpenMesh's.
 *   PLY  positions; vertex normals (nx ny nz); vertex texcoords (u v / s t) or
 *        per-face "texcoord" lists (one (u, v) per corner). Header counts are
 *        checked against what was read (OpenMesh's ascii reader stops early on a
 *        short file without failing). Lone-CR (old Mac) header line ends are
 *        read as line ends; OpenMesh itself would refuse such a header.
 *   OFF  positions, vertex normals, vertex texcoords (NOFF/STOFF); '#' comments.
 *        Checked in full before OpenMesh reads it (see check_off()).
 *   STL  positions only. OpenMesh welds STL corners by exact position and skips
 *        facets whose corners weld together; facet normals are face data, not
 *        vertex normals, so they are not kept. source_vertex_count for STL is the
 *        number of vertex records the file stores: 3 per facet.
 * Texcoords are stored with v flipped (v' = 1 - v): OBJ/PLY/OFF put v = 0 at the
 * bottom of the image, the bake mesh (glTF convention) at the top.
 * Vertex indices in messages are as the file writes them (OBJ 1-based, PLY/OFF
 * 0-based); face numbers count the file's faces from 0.
 */
#include "asset_ref.h"
#include "import_internal.h"
#include "mesh_build.h"
#include "polymesh.h"

#include "bake/image.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- small text helpers -------------------------------------------------- */

typedef struct line_reader {
    const char *p, *end;
} line_reader;

/* Next line without its terminator (\n, \r\n or \r); 0 at the end. */
static int next_line(line_reader *lr, const char **s, size_t *n)
{
    if (lr->p >= lr->end)
        return 0;
    const char *b = lr->p, *e = b;
    while (e < lr->end && *e != '\n' && *e != '\r')
        e++;
    *s = b;
    *n = (size_t)(e - b);
    if (e < lr->end && *e == '\r')
        e++;
    if (e < lr->end && *e == '\n')
        e++;
    lr->p = e;
    return 1;
}

static void trim(const char **s, size_t *n)
{
    while (*n && isspace((unsigned char)**s))
        (*s)++, (*n)--;
    while (*n && isspace((unsigned char)(*s)[*n - 1]))
        (*n)--;
}

/* Splits off the first whitespace-separated word; the rest is trimmed. */
static void first_word(const char *s, size_t n, const char **w, size_t *wn, const char **rest,
                       size_t *rn)
{
    trim(&s, &n);
    size_t i = 0;
    while (i < n && !isspace((unsigned char)s[i]))
        i++;
    *w = s;
    *wn = i;
    *rest = s + i;
    *rn = n - i;
    trim(rest, rn);
}

static int word_is(const char *w, size_t n, const char *kw)
{
    return strlen(kw) == n && memcmp(w, kw, n) == 0;
}

static int word_is_nocase(const char *w, size_t n, const char *kw)
{
    if (strlen(kw) != n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (tolower((unsigned char)w[i]) != kw[i])
            return 0;
    return 1;
}

static char *dup_n(const char *s, size_t n)
{
    char *d = bake_malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = 0;
    }
    return d;
}

/* dir of path (with trailing '/'), or "" */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return dup_n(path, slash ? (size_t)(slash - path + 1) : 0);
}

/* base + ref, ref made to use '/' (references written on Windows use '\'). */
static char *join_path(const char *base, const char *ref)
{
    size_t bn = ref[0] == '/' ? 0 : strlen(base), rn = strlen(ref);
    char *p = bake_malloc(bn + rn + 1);
    if (!p)
        return NULL;
    memcpy(p, base, bn);
    for (size_t i = 0; i <= rn; i++)
        p[bn + i] = ref[i] == '\\' ? '/' : ref[i];
    return p;
}

/* ---- OBJ materials ------------------------------------------------------- */

typedef struct obj_material {
    char *name;
    float color[4];
    char *map_kd;      /* as written, or NULL */
    char *map_kd_path; /* joined to the .mtl's folder (identifies the image) */
    char *map_kd_dir;  /* the .mtl's folder, as the path was given */
    char *map_kd_mtl;  /* the .mtl's name, for messages */
} obj_material;

typedef struct obj_materials {
    obj_material *items;
    uint32_t count, cap;
    uint32_t *face_material; /* per face OpenMesh kept: material index, or UINT32_MAX */
    uint64_t faces;          /* faces our scan expects OpenMesh to have kept */
    int any_usemtl;
    char *mtl_files[16];     /* the .mtl files read (for depfiles) */
    uint32_t mtl_count;
    const bake_refs *refs;   /* what references may read */
} obj_materials;

static void obj_materials_free(obj_materials *om)
{
    for (uint32_t i = 0; i < om->count; i++) {
        bake_free(om->items[i].name);
        bake_free(om->items[i].map_kd);
        bake_free(om->items[i].map_kd_path);
        bake_free(om->items[i].map_kd_dir);
        bake_free(om->items[i].map_kd_mtl);
    }
    bake_free(om->items);
    bake_free(om->face_material);
    for (uint32_t i = 0; i < om->mtl_count; i++)
        bake_free(om->mtl_files[i]);
    memset(om, 0, sizeof *om);
}

static uint32_t find_material(const obj_materials *om, const char *s, size_t n)
{
    for (uint32_t i = 0; i < om->count; i++)
        if (strlen(om->items[i].name) == n && memcmp(om->items[i].name, s, n) == 0)
            return i;
    return UINT32_MAX;
}

/* Returns the index of material `name`, adding it with defaults when new. */
static bake_result add_material(obj_materials *om, const char *s, size_t n, uint32_t *index)
{
    uint32_t i = find_material(om, s, n);
    if (i != UINT32_MAX) {
        *index = i;
        return BAKE_OK;
    }
    if (om->count == om->cap) {
        if (om->cap > UINT32_MAX / 4)
            return BAKE_ERR_NOMEM;
        uint32_t cap = om->cap ? om->cap * 2 : 8;
        obj_material *items = bake_realloc(om->items, bake_mul_size(cap, sizeof *items));
        if (!items)
            return BAKE_ERR_NOMEM;
        om->items = items;
        om->cap = cap;
    }
    obj_material *m = &om->items[om->count];
    memset(m, 0, sizeof *m);
    m->color[0] = m->color[1] = m->color[2] = m->color[3] = 1.0f;
    if (!(m->name = dup_n(s, n)))
        return BAKE_ERR_NOMEM;
    *index = om->count++;
    return BAKE_OK;
}

static float parse_float(const char **s, const char *end, int *ok)
{
    char buf[64];
    while (*s < end && isspace((unsigned char)**s))
        (*s)++;
    size_t n = 0;
    while (*s + n < end && !isspace((unsigned char)(*s)[n]) && n < sizeof buf - 1)
        n++;
    memcpy(buf, *s, n);
    buf[n] = 0;
    char *e;
    float v = strtof(buf, &e);
    *ok = n > 0 && e == buf + n;
    *s += n;
    return v;
}

/* The largest .mtl read. */
#define OBJ_MAX_MTL_SIZE ((size_t)64 << 20)
/* The largest map_Kd image file read. */
#define OBJ_MAX_IMAGE_FILE ((size_t)1 << 30)

/* Reads one .mtl file (Wavefront MTL: newmtl, Kd, d, Tr, map_Kd), ref as the
 * OBJ's mtllib names it, relative to obj_dir. A missing file is not an error:
 * the materials keep their defaults. One the rule of asset_ref.h refuses (a
 * path outside the asset's folder, a FIFO, a device) is. */
static bake_result read_mtl(const char *obj_name, const char *obj_dir, const char *mtl_ref,
                            obj_materials *om, bake_error *err)
{
    uint8_t *data;
    size_t size;
    bake_error rerr;
    char *mtl_path = NULL;
    bake_result rr = bake_refs_read(om->refs, obj_dir, mtl_ref, obj_name, "mtllib", OBJ_MAX_MTL_SIZE,
                                    &data, &size, &mtl_path, &rerr);
    if (rr == BAKE_ERR_DATA || rr == BAKE_ERR_NOMEM) {
        if (err)
            *err = rerr;
        return rr;
    }
    if (rr != BAKE_OK)
        return BAKE_OK;
    if (om->mtl_count < sizeof om->mtl_files / sizeof om->mtl_files[0] &&
        bake_mesh_set_string(&om->mtl_files[om->mtl_count], mtl_path) == BAKE_OK)
        om->mtl_count++;
    char *dir = dir_of(mtl_path);
    if (!dir) {
        bake_free(data);
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mtl_path);
    }
    line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint32_t cur = UINT32_MAX;
    bake_result r = BAKE_OK;
    while (r == BAKE_OK && next_line(&lr, &line, &ln)) {
        first_word(line, ln, &w, &wn, &rest, &rn);
        if (word_is(w, wn, "newmtl")) {
            const char *nm, *tail;
            size_t nmn, tn;
            first_word(rest, rn, &nm, &nmn, &tail, &tn);
            r = add_material(om, nm, nmn, &cur);
        } else if (cur == UINT32_MAX) {
            continue;
        } else if (word_is(w, wn, "Kd")) {
            const char *s = rest;
            int ok0, ok1, ok2;
            float c0 = parse_float(&s, rest + rn, &ok0), c1 = parse_float(&s, rest + rn, &ok1),
                  c2 = parse_float(&s, rest + rn, &ok2);
            if (ok0 && ok1 && ok2) {
                om->items[cur].color[0] = c0;
                om->items[cur].color[1] = c1;
                om->items[cur].color[2] = c2;
            }
        } else if (word_is(w, wn, "d") || word_is(w, wn, "Tr")) {
            const char *s = rest;
            int ok;
            float a = parse_float(&s, rest + rn, &ok);
            if (ok)
                om->items[cur].color[3] = word_is(w, wn, "d") ? a : 1.0f - a;
        } else if (word_is(w, wn, "map_Kd") && rn > 0) {
            /* Options (-s 1 1 1, -bm 0.5, ...) come before the file name: then
             * the name is the last word. Without options the whole rest is the
             * name, so names with spaces work. */
            const char *ref = rest;
            size_t refn = rn;
            if (rest[0] == '-') {
                size_t i = rn;
                while (i > 0 && !isspace((unsigned char)rest[i - 1]))
                    i--;
                ref = rest + i;
                refn = rn - i;
            }
            obj_material *m = &om->items[cur];
            bake_free(m->map_kd);
            bake_free(m->map_kd_path);
            bake_free(m->map_kd_dir);
            bake_free(m->map_kd_mtl);
            m->map_kd_path = m->map_kd_dir = m->map_kd_mtl = NULL;
            m->map_kd = dup_n(ref, refn);
            if (!m->map_kd || !(m->map_kd_path = join_path(dir, m->map_kd)) ||
                !(m->map_kd_dir = dup_n(dir, strlen(dir))) ||
                !(m->map_kd_mtl = dup_n(bake_path_basename(mtl_path),
                                        strlen(bake_path_basename(mtl_path)))))
                r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mtl_path);
        }
    }
    if (r == BAKE_ERR_NOMEM && err && err->code != BAKE_ERR_NOMEM)
        bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mtl_path);
    bake_free(dir);
    bake_free(data);
    bake_free(mtl_path);
    return r;
}

/* Whether t[0..n) is a decimal number as C's strtod reads one, without the
 * words strtod also takes (nan, inf, hexadecimal): what OpenMesh's readers
 * (iostream >>) parse. integer: digits only, with an optional sign. */
static int is_number(const char *t, size_t n, int integer)
{
    size_t i = 0, digits = 0;
    if (i < n && (t[i] == '+' || t[i] == '-'))
        i++;
    while (i < n && t[i] >= '0' && t[i] <= '9')
        i++, digits++;
    if (integer)
        return digits > 0 && i == n;
    if (i < n && t[i] == '.') {
        i++;
        while (i < n && t[i] >= '0' && t[i] <= '9')
            i++, digits++;
    }
    if (digits == 0)
        return 0;
    if (i < n && (t[i] == 'e' || t[i] == 'E')) {
        i++;
        if (i < n && (t[i] == '+' || t[i] == '-'))
            i++;
        size_t ed = 0;
        while (i < n && t[i] >= '0' && t[i] <= '9')
            i++, ed++;
        if (ed == 0)
            return 0;
    }
    return i == n;
}

/* An OBJ v/vt/vn line's values: numbers (OpenMesh skips a vertex it cannot
 * parse, and every later index then points at the wrong vertex). */
static bake_result check_obj_values(const char *name, uint64_t line_no, const char *kw,
                                    const char *rest, size_t rn, bake_error *err)
{
    size_t need = strcmp(kw, "vt") == 0 ? 1 : 3, got = 0, i = 0;
    while (i < rn) {
        while (i < rn && isspace((unsigned char)rest[i]))
            i++;
        if (i >= rn || rest[i] == '#')
            break;
        size_t b = i;
        while (i < rn && !isspace((unsigned char)rest[i]))
            i++;
        if (!is_number(rest + b, i - b, 0))
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: '%s' value %llu ('%.*s') is not a number", name,
                                  (unsigned long long)line_no, kw, (unsigned long long)got + 1,
                                  (int)(i - b < 32 ? i - b : 32), rest + b);
        got++;
    }
    if (got < need)
        return bake_error_set(err, BAKE_ERR_FORMAT,
                              "%s: line %llu: '%s' has %llu values, at least %llu expected", name,
                              (unsigned long long)line_no, kw, (unsigned long long)got,
                              (unsigned long long)need);
    return BAKE_OK;
}

/* An OBJ f line's corners: at least one, each v, v/vt, v//vn or v/vt/vn with nonzero
 * integers (OpenMesh's reader asserts on others). */
static bake_result check_obj_face(const char *name, uint64_t line_no, const char *rest, size_t rn,
                                  bake_error *err)
{
    size_t i = 0, corner = 0;
    while (i < rn) {
        while (i < rn && isspace((unsigned char)rest[i]))
            i++;
        if (i >= rn || rest[i] == '#')
            break;
        size_t b = i;
        while (i < rn && !isspace((unsigned char)rest[i]))
            i++;
        corner++;
        /* up to three '/'-separated parts; the first required, the second may be empty */
        size_t p = b;
        int part = 0, ok = 1;
        while (ok) {
            size_t q = p;
            while (q < i && rest[q] != '/')
                q++;
            int empty = q == p;
            if (empty ? !(part == 1 && q < i) : !is_number(rest + p, q - p, 1))
                ok = 0;
            else if (!empty) {
                long long v = strtoll(rest + p, NULL, 10);
                ok = v != 0 && v > -2147483647LL && v < 2147483647LL;
            }
            part++;
            if (q >= i)
                break;
            if (part == 3)
                ok = 0;
            p = q + 1;
            if (p >= i)
                ok = 0; /* a trailing '/' */
        }
        if (!ok)
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face corner %llu ('%.*s') is not v, v/vt, v//vn or "
                                  "v/vt/vn with nonzero indices",
                                  name, (unsigned long long)line_no, (unsigned long long)corner,
                                  (int)(i - b < 32 ? i - b : 32), rest + b);
    }
    /* OpenMesh's reader asserts on a face without corners (found by fuzzing: "f #...") */
    if (corner == 0)
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: face with no corners", name,
                              (unsigned long long)line_no);
    return BAKE_OK;
}

/* The OBJ's mtllib/usemtl lines and the material of each face OpenMesh keeps
 * (a face line with at least 3 distinct vertex indices, as OpenMesh's reader
 * counts them: the number before the first '/', negative = relative). */
static bake_result scan_obj_materials(const char *path, const uint8_t *data, size_t size,
                                      obj_materials *om, bake_error *err)
{
    const char *name = bake_path_basename(path);
    char *dir = dir_of(path);
    if (!dir)
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint64_t positions = 0, cap = 0;
    uint32_t cur = UINT32_MAX;
    long long small[3];
    bake_result r = BAKE_OK;
    uint64_t line_no = 0;
    while (r == BAKE_OK && next_line(&lr, &line, &ln)) {
        line_no++;
        first_word(line, ln, &w, &wn, &rest, &rn);
        if (wn == 0 || w[0] == '#')
            continue;
        if (word_is(w, wn, "v") || word_is(w, wn, "vt") || word_is(w, wn, "vn")) {
            char kw[3] = {w[0], wn > 1 ? w[1] : 0, 0};
            r = check_obj_values(name, line_no, kw, rest, rn, err);
            positions += wn == 1;
        } else if (word_is(w, wn, "mtllib")) {
            /* mtllib names one or more files, separated by spaces. */
            while (rn > 0 && r == BAKE_OK) {
                const char *f, *tail;
                size_t fn, tn;
                first_word(rest, rn, &f, &fn, &tail, &tn);
                char *raw = dup_n(f, fn), *ref = raw ? join_path("", raw) : NULL;
                r = ref ? read_mtl(name, dir, ref, om, err)
                        : bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
                bake_free(raw);
                bake_free(ref);
                rest = tail;
                rn = tn;
            }
        } else if (word_is(w, wn, "usemtl")) {
            const char *nm, *tail;
            size_t nmn, tn;
            first_word(rest, rn, &nm, &nmn, &tail, &tn);
            om->any_usemtl = 1;
            if (nmn == 0)
                cur = UINT32_MAX;
            else if (add_material(om, nm, nmn, &cur) != BAKE_OK)
                r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        } else if (word_is(w, wn, "f")) {
            r = check_obj_face(name, line_no, rest, rn, err);
            if (r != BAKE_OK)
                break;
            /* distinct position indices: OpenMesh keeps the face when there are 3 */
            uint32_t distinct = 0;
            const char *s = rest, *end = rest + rn;
            while (s < end && distinct < 3) {
                while (s < end && isspace((unsigned char)*s))
                    s++;
                if (s >= end)
                    break;
                const char *tok = s;
                while (s < end && !isspace((unsigned char)*s))
                    s++;
                if (*tok == '/')
                    continue;
                char buf[32];
                size_t tn = 0;
                while (tok + tn < s && tok[tn] != '/' && tn < sizeof buf - 1)
                    tn++;
                memcpy(buf, tok, tn);
                buf[tn] = 0;
                char *e;
                long long v = strtoll(buf, &e, 10);
                if (e == buf)
                    continue;
                if (v < 0)
                    v = (long long)positions + v + 1;
                int seen = 0;
                for (uint32_t k = 0; k < distinct; k++)
                    seen |= small[k] == v;
                if (!seen)
                    small[distinct++] = v;
            }
            if (distinct < 3)
                continue;
            if (om->faces == cap) {
                uint64_t ncap = cap ? cap * 2 : 1024;
                uint32_t *fm = bake_realloc(om->face_material, bake_mul_size(ncap, sizeof *fm));
                if (!fm) {
                    r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
                    break;
                }
                om->face_material = fm;
                cap = ncap;
            }
            om->face_material[om->faces++] = cur;
        }
    }
    bake_free(dir);
    return r;
}

/* Makes every mtllib line a comment for OpenMesh ("#tllib ..."). */
static void hide_mtllib(uint8_t *data, size_t size)
{
    line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    while (next_line(&lr, &line, &ln)) {
        first_word(line, ln, &w, &wn, &rest, &rn);
        if (word_is(w, wn, "mtllib"))
            data[w - (const char *)data] = '#';
    }
}

/* ---- file checks before OpenMesh ------------------------------------------ */

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int starts_with_word(const uint8_t *data, size_t size, const char *word)
{
    size_t i = 0, n = strlen(word);
    while (i < size && isspace(data[i]))
        i++;
    if (size - i < n)
        return 0;
    for (size_t k = 0; k < n; k++)
        if (tolower(data[i + k]) != word[k])
            return 0;
    return 1;
}

/* Binary STL: 80-byte header, uint32 count, 50 bytes per facet. ASCII: "solid".
 * A binary file's size must match its count exactly (that is how OpenMesh tells
 * the two apart; a short binary file would otherwise be parsed as text). */
static bake_result check_stl(const char *name, const uint8_t *data, size_t size,
                             bake_poly_format *fmt, uint64_t *facets, bake_error *err)
{
    if (size >= 84) {
        uint64_t n = le32(data + 80);
        if (84 + 50 * n == size) {
            *fmt = BAKE_POLY_STL_BINARY;
            *facets = n;
            return BAKE_OK;
        }
    }
    if (starts_with_word(data, size, "solid")) {
        *fmt = BAKE_POLY_STL_ASCII;
        line_reader lr = {(const char *)data, (const char *)data + size};
        const char *line, *w, *rest;
        size_t ln, wn, rn;
        uint64_t count = 0;
        while (next_line(&lr, &line, &ln)) {
            first_word(line, ln, &w, &wn, &rest, &rn);
            if (word_is_nocase(w, wn, "facet"))
                count++;
        }
        *facets = count;
        return BAKE_OK;
    }
    if (size < 84)
        return bake_error_set(err, BAKE_ERR_FORMAT,
                              "%s: %zu bytes: too short for a binary STL (84-byte header) and "
                              "not ASCII STL (no 'solid')",
                              name, size);
    uint64_t n = le32(data + 80);
    return bake_error_set(err, BAKE_ERR_FORMAT,
                          "%s: binary STL header declares %llu triangles (%llu bytes) but the "
                          "file has %zu bytes (truncated?)",
                          name, (unsigned long long)n, (unsigned long long)(84 + 50 * n), size);
}

static int next_token(const uint8_t *d, size_t size, size_t *at, const char **tok, size_t *n);
static int token_number(const char *t, size_t n, int integer, unsigned long long *value);

/* PLY (Greg Turk's format: a text header of elements and their properties,
 * then an ascii or binary body). OpenMesh's reader trusts the header: its
 * counts size the arrays it reserves, and its ascii reader carries on with an
 * uninitialised list count after a value it cannot parse. So the whole file
 * is checked first, as for OFF: the header parsed, every count bounded by the
 * bytes left, every value of the body present and (ascii) a number. Headers
 * with lone CR (old Mac) line ends are made LF (same length, so a binary body
 * keeps its offsets). */
#define PLY_MAX_ELEMENTS 64
#define PLY_MAX_PROPERTIES 64

typedef struct ply_prop {
    int size;       /* bytes of a value (binary) */
    int integer;    /* integer type */
    int list;       /* a list: count_size bytes count, then values */
    int count_size;
    char name[32];
} ply_prop;

typedef struct ply_element {
    char name[32];
    unsigned long long count;
    ply_prop props[PLY_MAX_PROPERTIES];
    int prop_count;
} ply_element;

/* A PLY scalar type's size (0: unknown) and whether it is an integer. */
static int ply_type(const char *w, size_t n, int *integer)
{
    static const struct {
        const char *name;
        int size, integer;
    } types[] = {{"char", 1, 1},   {"uchar", 1, 1},   {"short", 2, 1},   {"ushort", 2, 1},
                 {"int", 4, 1},    {"uint", 4, 1},    {"float", 4, 0},   {"double", 8, 0},
                 {"int8", 1, 1},   {"uint8", 1, 1},   {"int16", 2, 1},   {"uint16", 2, 1},
                 {"int32", 4, 1},  {"uint32", 4, 1},  {"float32", 4, 0}, {"float64", 8, 0}};
    for (size_t i = 0; i < sizeof types / sizeof *types; i++)
        if (word_is(w, n, types[i].name)) {
            *integer = types[i].integer;
            return types[i].size;
        }
    return 0;
}

static uint64_t ply_uint(const uint8_t *p, int size, int big)
{
    uint64_t v = 0;
    for (int i = 0; i < size; i++)
        v |= (uint64_t)p[big ? i : size - 1 - i] << (8 * (size - 1 - i));
    return v;
}

static bake_result check_ply_in(const char *name, uint8_t *data, size_t size, ply_element *els,
                                bake_error *err)
{
    if (size < 4 || memcmp(data, "ply", 3) != 0 || (data[3] != '\n' && data[3] != '\r'))
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: not a PLY file (no 'ply' line)", name);
    const char *eh = NULL;
    for (size_t i = 0; i + 10 <= size; i++)
        if (memcmp(data + i, "end_header", 10) == 0) {
            eh = (const char *)data + i;
            break;
        }
    if (!eh)
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no end_header", name);
    size_t stop = (size_t)(eh - (const char *)data) + 10;
    for (size_t i = 0; i < stop + 1 && i < size; i++)
        if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
            data[i] = '\n';

    /* the header */
    int nel = 0, format = -1; /* 0 ascii, 1 binary little endian, 2 big endian */
    line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint64_t line_no = 0;
    size_t body = 0;
    while (next_line(&lr, &line, &ln)) {
        line_no++;
        first_word(line, ln, &w, &wn, &rest, &rn);
        if (line_no == 1 || word_is(w, wn, "comment") || word_is(w, wn, "obj_info") || wn == 0)
            continue;
        const char *a, *b, *c, *d;
        size_t an, bn, cn, dn, tn;
        const char *tail;
        first_word(rest, rn, &a, &an, &tail, &tn);
        first_word(tail, tn, &b, &bn, &tail, &tn);
        first_word(tail, tn, &c, &cn, &tail, &tn);
        first_word(tail, tn, &d, &dn, &tail, &tn);
        /* words on the line besides the keyword (OpenMesh's header parser
         * loops on some malformed lines: every line is checked exactly) */
        const int words = (an > 0) + (bn > 0) + (cn > 0) + (dn > 0) + (tn > 0);
        const int want = word_is(w, wn, "end_header") ? 0
                         : word_is(w, wn, "format") || word_is(w, wn, "element") ? 2
                         : word_is(w, wn, "property") ? (word_is(a, an, "list") ? 4 : 2)
                                                      : -1;
        if (want >= 0 && words != want)
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: malformed PLY header line '%.*s'", name,
                                  (unsigned long long)line_no, (int)(ln < 60 ? ln : 60), line);
        if (word_is(w, wn, "end_header")) {
            body = (size_t)(lr.p - (const char *)data);
            break;
        } else if (word_is(w, wn, "format")) {
            if (!word_is(b, bn, "1.0"))
                return bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                                      "%s: line %llu: PLY version '%.*s' (furbake reads 1.0)", name,
                                      (unsigned long long)line_no, (int)(bn < 16 ? bn : 16), b);
            format = word_is(a, an, "ascii")                  ? 0
                     : word_is(a, an, "binary_little_endian") ? 1
                     : word_is(a, an, "binary_big_endian")    ? 2
                                                              : -2;
            if (format < 0)
                return bake_error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: unknown PLY format '%.*s'",
                                      name, (unsigned long long)line_no, (int)(an < 32 ? an : 32), a);
        } else if (word_is(w, wn, "element")) {
            unsigned long long count;
            if (an == 0 || !is_number(b, bn, 1) || b[0] == '-' || b[0] == '+' ||
                !token_number(b, bn, 1, &count))
                return bake_error_set(err, BAKE_ERR_FORMAT,
                                      "%s: line %llu: element needs a name and a count", name,
                                      (unsigned long long)line_no);
            if (nel == PLY_MAX_ELEMENTS)
                return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: more than %d PLY elements",
                                      name, PLY_MAX_ELEMENTS);
            ply_element *e = &els[nel++];
            memset(e, 0, sizeof *e);
            snprintf(e->name, sizeof e->name, "%.*s", (int)(an < 31 ? an : 31), a);
            e->count = count;
        } else if (word_is(w, wn, "property")) {
            if (nel == 0)
                return bake_error_set(err, BAKE_ERR_FORMAT,
                                      "%s: line %llu: a property before any element", name,
                                      (unsigned long long)line_no);
            ply_element *e = &els[nel - 1];
            if (e->prop_count == PLY_MAX_PROPERTIES)
                return bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                                      "%s: element %s has more than %d properties", name, e->name,
                                      PLY_MAX_PROPERTIES);
            ply_prop *pr = &e->props[e->prop_count++];
            memset(pr, 0, sizeof *pr);
            int ci = 0;
            if (word_is(a, an, "list")) {
                pr->list = 1;
                pr->count_size = ply_type(b, bn, &ci);
                pr->size = ply_type(c, cn, &pr->integer);
                if (!pr->count_size || !ci || !pr->size || dn == 0)
                    return bake_error_set(err, BAKE_ERR_FORMAT,
                                          "%s: line %llu: bad list property (expected 'property "
                                          "list COUNT_TYPE TYPE NAME' with an integer count type)",
                                          name, (unsigned long long)line_no);
                snprintf(pr->name, sizeof pr->name, "%.*s", (int)(dn < 31 ? dn : 31), d);
            } else {
                pr->size = ply_type(a, an, &pr->integer);
                if (!pr->size || bn == 0)
                    return bake_error_set(err, BAKE_ERR_FORMAT,
                                          "%s: line %llu: bad property (unknown type '%.*s')", name,
                                          (unsigned long long)line_no, (int)(an < 32 ? an : 32), a);
                snprintf(pr->name, sizeof pr->name, "%.*s", (int)(bn < 31 ? bn : 31), b);
            }
        } else {
            return bake_error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: unknown PLY header line '%.*s'",
                                  name, (unsigned long long)line_no, (int)(wn < 32 ? wn : 32), w);
        }
    }
    if (!body)
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no end_header line", name);
    if (format < 0)
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no format line", name);
    if (nel == 0 || !word_is(els[0].name, strlen(els[0].name), "vertex"))
        return bake_error_set(err, BAKE_ERR_FORMAT,
                              "%s: PLY header's first element is not 'vertex'", name);

    /* counts against the bytes left: an ascii value takes at least 2 bytes
     * ("0 "), a binary one its size; an element without properties none */
    const size_t left = size - body;
    for (int i = 0; i < nel; i++) {
        uint64_t min = 0;
        for (int k = 0; k < els[i].prop_count; k++)
            min += format == 0 ? 2 : (uint64_t)(els[i].props[k].list ? els[i].props[k].count_size
                                                                     : els[i].props[k].size);
        if (min == 0 ? els[i].count > left : els[i].count > left / min)
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: header declares %llu %s elements, more than the %zu bytes "
                                  "after the header can hold",
                                  name, els[i].count, els[i].name, left);
        if (els[i].count > BAKE_MAX_VERTICES)
            return bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                                  "%s: header declares %llu %s elements, more than furbake reads",
                                  name, els[i].count, els[i].name);
    }

    /* the body, value by value */
    size_t at = body;
    line_no++;
    for (int i = 0; i < nel; i++) {
        const ply_element *e = &els[i];
        for (unsigned long long k = 0; k < e->count; k++)
            for (int q = 0; q < e->prop_count; q++) {
                const ply_prop *pr = &e->props[q];
                unsigned long long n = 1;
                if (format != 0) {
                    if (pr->list) {
                        if (size - at < (size_t)pr->count_size)
                            goto short_file;
                        n = ply_uint(data + at, pr->count_size, format == 2);
                        at += (size_t)pr->count_size;
                    }
                    if (n > (size - at) / (size_t)pr->size)
                        goto short_file;
                    at += (size_t)n * (size_t)pr->size;
                    continue;
                }
                for (unsigned long long v = 0; v < n + (unsigned long long)pr->list; v++) {
                    size_t b0 = at;
                    const char *t;
                    size_t tn;
                    if (!next_token(data, size, &at, &t, &tn))
                        goto short_file;
                    for (size_t j = b0; j < (size_t)(t - (const char *)data); j++)
                        line_no += data[j] == '\n';
                    int integer = pr->list && v == 0 ? 1 : pr->integer;
                    if (!is_number(t, tn, integer))
                        return bake_error_set(err, BAKE_ERR_FORMAT,
                                              "%s: line %llu: %s %llu, property %s: '%.*s' is not "
                                              "%s",
                                              name, (unsigned long long)line_no, e->name, k,
                                              pr->name, (int)(tn < 32 ? tn : 32), t,
                                              integer ? "an integer" : "a number");
                    if (pr->list && v == 0) {
                        if (t[0] == '-' || !token_number(t, tn, 1, &n) || n > (size - at) / 2 + 1)
                            return bake_error_set(err, BAKE_ERR_FORMAT,
                                                  "%s: line %llu: %s %llu, property %s: list "
                                                  "count '%.*s' is negative or past the end",
                                                  name, (unsigned long long)line_no, e->name, k,
                                                  pr->name, (int)(tn < 32 ? tn : 32), t);
                    }
                }
                continue;
            short_file:
                return bake_error_set(err, BAKE_ERR_FORMAT,
                                      "%s: truncated: %s %llu of %llu, property %s is missing",
                                      name, e->name, k, e->count, pr->name);
            }
    }
    return BAKE_OK;
}

static bake_result check_ply(const char *name, uint8_t *data, size_t size, bake_error *err)
{
    ply_element *els = bake_calloc(PLY_MAX_ELEMENTS, sizeof *els);
    if (!els)
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    bake_result r = check_ply_in(name, data, size, els, err);
    bake_free(els);
    return r;
}

/* OFF ([ST][C][N]OFF; Princeton shape benchmark / Geomview): OpenMesh's OFF
 * reader knows no comments, trusts the header's face count (its face loop has
 * no end-of-file check, so a short file makes it add faces until memory runs
 * out) and reads a face's corner count without bound. So the C side checks the
 * whole structure first: comments blanked, the header's counts bounded by the
 * file size, every vertex's 3 coordinates and every face's corners present. */
static int next_token(const uint8_t *d, size_t size, size_t *at, const char **tok, size_t *n)
{
    size_t i = *at;
    while (i < size && isspace(d[i]))
        i++;
    if (i >= size)
        return 0;
    size_t b = i;
    while (i < size && !isspace(d[i]))
        i++;
    *tok = (const char *)d + b;
    *n = i - b;
    *at = i;
    return 1;
}

static int token_number(const char *t, size_t n, int integer, unsigned long long *value)
{
    char buf[64];
    if (n == 0 || n >= sizeof buf)
        return 0;
    memcpy(buf, t, n);
    buf[n] = 0;
    char *e;
    if (integer) {
        if (buf[0] == '-')
            return 0;
        *value = strtoull(buf, &e, 10);
    } else {
        (void)strtod(buf, &e);
    }
    return e == buf + n;
}

static size_t count_lines(const uint8_t *d, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        k += d[i] == '\n' || (d[i] == '\r' && (i + 1 >= n || d[i + 1] != '\n'));
    return k;
}

/* The next non-blank line's values from *at: every one a number (integers
 * only, each <= INT32_MAX, when integers); *count of them (0 at the end). */
static bake_result off_line(const char *name, const uint8_t *d, size_t size, size_t *at,
                            unsigned long long *line_no, int integers,
                            unsigned long long *count, bake_error *err)
{
    size_t i = *at;
    *count = 0;
    for (;;) { /* skip blank lines */
        while (i < size && (d[i] == ' ' || d[i] == '\t' || d[i] == '\f' || d[i] == '\v'))
            i++;
        if (i < size && (d[i] == '\n' || d[i] == '\r')) {
            *line_no += d[i] == '\n' || i + 1 >= size || d[i + 1] != '\n';
            i++;
            continue;
        }
        break;
    }
    while (i < size && d[i] != '\n' && d[i] != '\r') {
        if (isspace(d[i])) {
            i++;
            continue;
        }
        size_t b = i;
        while (i < size && !isspace(d[i]))
            i++;
        const char *t = (const char *)d + b;
        size_t tn = i - b;
        unsigned long long v;
        if (!is_number(t, tn, integers) ||
            (integers && (t[0] == '-' || !token_number(t, tn, 1, &v) || v > 0x7fffffffull)))
            return bake_error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: '%.*s' is not %s", name,
                                  *line_no, (int)(tn < 32 ? tn : 32), t,
                                  integers ? "a vertex index or count" : "a number");
        (*count)++;
    }
    *at = i;
    return BAKE_OK;
}

static bake_result check_off(const char *name, uint8_t *data, size_t size, bake_error *err)
{
    /* lone CR (old Mac) line ends made LF: OpenMesh's reader reads lines to
     * LF only, and would see a different file than this check */
    for (size_t i = 0; i < size; i++)
        if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
            data[i] = '\n';
    for (size_t i = 0; i < size; i++)
        if (data[i] == '#')
            while (i < size && data[i] != '\n' && data[i] != '\r')
                data[i++] = ' ';
    line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    if (!next_line(&lr, &line, &ln))
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: no OFF header", name);
    first_word(line, ln, &w, &wn, &rest, &rn);
    size_t k = 0;
    int texcoords = 0, normals = 0;
    if (wn >= k + 2 && w[k] == 'S' && w[k + 1] == 'T')
        k += 2, texcoords = 1;
    int colors = wn > k && w[k] == 'C';
    k += (size_t)colors;
    if (wn > k && w[k] == 'N')
        k++, normals = 1;
    if (wn > k && (w[k] == '4' || w[k] == 'n'))
        return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "%s: %.*s: only 3D OFF is supported",
                              name, (int)wn, w);
    if (!(wn == k + 3 && memcmp(w + k, "OFF", 3) == 0))
        return bake_error_set(err, BAKE_ERR_FORMAT, "%s: not an OFF file (header '%.*s')", name,
                              (int)(wn < 40 ? wn : 40), w);
    if (rn > 0)
        return bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                              "%s: '%.*s' after the OFF keyword (binary OFF, or counts on the "
                              "header line) is not supported",
                              name, (int)(rn < 40 ? rn : 40), rest);
    size_t at = (size_t)(lr.p - (const char *)data);
    const char *t;
    size_t tn;
    unsigned long long cnt[3];
    for (int c = 0; c < 3; c++)
        if (!next_token(data, size, &at, &t, &tn) || !token_number(t, tn, 1, &cnt[c]))
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: OFF header needs vertex, face and edge counts", name);
    /* a vertex takes at least 6 bytes ("0 0 0\n"), a face at least 2 ("0\n") */
    if (cnt[0] > size / 6 + 1 || cnt[1] > size / 2 + 1)
        return bake_error_set(err, BAKE_ERR_FORMAT,
                              "%s: header declares %llu vertices and %llu faces, more than its "
                              "%zu bytes can hold",
                              name, cnt[0], cnt[1], size);
    /* One vertex or face per line, every value a number: OpenMesh reads
     * values from the stream whatever the lines, and one it cannot parse
     * leaves its later counts uninitialised (a face of billions of corners).
     * A vertex line has 3 coordinates, + 3 with N, + 2 with ST, + 3 or 4
     * colour values with C; a face line its corner count and the corners,
     * + colour values with C. */
    const unsigned long long want = 3 + 3ull * (unsigned long long)normals +
                                    2ull * (unsigned long long)texcoords;
    unsigned long long line_no = 1 + (unsigned long long)count_lines(data, at);
    for (unsigned long long v = 0; v < cnt[0]; v++) {
        unsigned long long got;
        bake_result r = off_line(name, data, size, &at, &line_no, 0, &got, err);
        if (r != BAKE_OK)
            return r;
        if (got == 0)
            return bake_error_set(err, BAKE_ERR_FORMAT, "%s: vertex %llu: missing (truncated?)",
                                  name, v);
        if (got != want && !(colors && (got == want + 3 || got == want + 4)))
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: vertex %llu has %llu values, %llu expected", name,
                                  line_no, v, got, want);
    }
    for (unsigned long long f = 0; f < cnt[1]; f++) {
        unsigned long long got, n;
        size_t first = at;
        bake_result r = off_line(name, data, size, &at, &line_no, 1, &got, err);
        if (r != BAKE_OK)
            return r;
        if (got == 0)
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: face %llu: missing (truncated?)", name, f);
        size_t a2 = first;
        next_token(data, size, &a2, &t, &tn);
        if (!token_number(t, tn, 1, &n) || n > 0x7fffffffull)
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face %llu: bad corner count '%.*s'", name,
                                  line_no, f, (int)(tn < 32 ? tn : 32), t);
        if (got < n + 1 || (got != n + 1 && !colors))
            return bake_error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face %llu has %llu corners and %llu values", name,
                                  line_no, f, n, got - 1);
    }
    return BAKE_OK;
}

/* ---- the importer -------------------------------------------------------- */

static float *expand_per_corner(const float *per_vertex, const int64_t *corner_vertex,
                                uint64_t corners, int comps)
{
    float *out = bake_malloc(bake_mul_size(corners, (size_t)comps * sizeof(float)));
    if (!out)
        return NULL;
    for (uint64_t c = 0; c < corners; c++)
        memcpy(&out[c * (uint64_t)comps], &per_vertex[(uint64_t)corner_vertex[c] * (uint64_t)comps],
               (size_t)comps * sizeof(float));
    return out;
}

/* BAKE_ERR_NOMEM, or another code with err set (a refused map_Kd). */
static bake_result fill_materials(bake_mesh *m, const obj_materials *om, const uint32_t *group_mat,
                                  const bake_import_desc *desc, bake_error *err)
{
    for (uint32_t g = 0; g < m->primitive_count; g++)
        m->primitives[g].material = group_mat[g] == UINT32_MAX ? -1 : (int32_t)group_mat[g];
    for (uint32_t i = 0; i < om->mtl_count; i++)
        if (bake_mesh_add_file(m, om->mtl_files[i]) != BAKE_OK)
            return BAKE_ERR_NOMEM;
    uint32_t images = 0;
    for (uint32_t i = 0; i < om->count; i++) {
        const obj_material *src = &om->items[i];
        bake_material *dst = &m->materials[i];
        if (bake_mesh_set_string(&dst->name, src->name) != BAKE_OK)
            return BAKE_ERR_NOMEM;
        memcpy(dst->base_color, src->color, sizeof dst->base_color);
        if (!src->map_kd_path)
            continue;
        /* one image per distinct file */
        uint32_t k = 0;
        for (; k < i; k++)
            if (om->items[k].map_kd_path && strcmp(om->items[k].map_kd_path, src->map_kd_path) == 0)
                break;
        if (k < i) {
            dst->base_color_image = m->materials[k].base_color_image;
            continue;
        }
        bake_image *img = &m->images[images];
        if (bake_mesh_set_string(&img->uri, src->map_kd) != BAKE_OK)
            return BAKE_ERR_NOMEM;
        dst->base_color_image = (int32_t)images;
        char *ref = join_path("", src->map_kd); /* '\\' made '/' */
        if (!ref)
            return BAKE_ERR_NOMEM;
        if (desc->skip_images) {
            /* not read, but a reference the rule refuses is still the asset's fault */
            bake_result r = bake_refs_check_text(om->refs, src->map_kd_dir, ref, src->map_kd_mtl,
                                                 "map_Kd", err);
            bake_free(ref);
            if (r != BAKE_OK)
                return r;
        } else {
            uint32_t w = 0, h = 0;
            uint8_t *rgba = NULL, *bytes = NULL;
            size_t nbytes = 0;
            char *dep = NULL;
            bake_error ierr;
            bake_result r = bake_refs_read(om->refs, src->map_kd_dir, ref, src->map_kd_mtl,
                                           "map_Kd", OBJ_MAX_IMAGE_FILE, &bytes, &nbytes, &dep,
                                           &ierr);
            bake_free(ref);
            if (r == BAKE_ERR_DATA || r == BAKE_ERR_NOMEM) {
                if (err)
                    *err = ierr;
                return r;
            }
            /* A missing or broken image keeps its reference with width 0. */
            if (r == BAKE_OK)
                r = bake_image_load_memory(bytes, nbytes, src->map_kd_path, &w, &h, &rgba, &ierr);
            bake_free(bytes);
            if (r == BAKE_OK) {
                bake_mesh_set_image_pixels(m, images, w, h, rgba);
                r = bake_mesh_add_file(m, dep);
            } else if (ierr.code == BAKE_ERR_NOMEM) {
                r = BAKE_ERR_NOMEM;
            } else {
                r = BAKE_OK;
            }
            bake_free(dep);
            if (r != BAKE_OK)
                return BAKE_ERR_NOMEM;
        }
        images++;
    }
    return BAKE_OK;
}

bake_result bake_import_poly(const char *path, const bake_import_desc *desc, bake_mesh **out,
                             bake_error *err)
{
    *out = NULL;
    const char *name = bake_path_basename(path);
    const char *dot = strrchr(name, '.');
    bake_poly_format fmt;
    if (dot && tolower((unsigned char)dot[1]) == 'o' && tolower((unsigned char)dot[2]) == 'b')
        fmt = BAKE_POLY_OBJ;
    else if (dot && tolower((unsigned char)dot[1]) == 'p')
        fmt = BAKE_POLY_PLY;
    else if (dot && tolower((unsigned char)dot[1]) == 'o')
        fmt = BAKE_POLY_OFF;
    else
        fmt = BAKE_POLY_STL_ASCII;

    uint8_t *data;
    size_t size;
    bake_result r = bake_read_file(path, &data, &size, err);
    if (r != BAKE_OK)
        return r;

    uint64_t stl_facets = 0;
    if (fmt == BAKE_POLY_STL_ASCII)
        r = check_stl(name, data, size, &fmt, &stl_facets, err);
    else if (fmt == BAKE_POLY_PLY)
        r = check_ply(name, data, size, err);
    else if (fmt == BAKE_POLY_OFF)
        r = check_off(name, data, size, err);

    bake_polymesh pm;
    memset(&pm, 0, sizeof pm);
    obj_materials om;
    memset(&om, 0, sizeof om);
    float *normals = NULL, *uvs = NULL;
    uint32_t *face_group = NULL, *group_mat = NULL;
    bake_mesh *m = NULL;

    bake_refs refs;
    memset(&refs, 0, sizeof refs);
    if (r == BAKE_OK && fmt == BAKE_POLY_OBJ) {
        /* before OpenMesh: it would open the mtllib files itself, by name,
         * anywhere (and block on a FIFO); we read them under the rule of
         * asset_ref.h, then hide the lines from it */
        /* lone CR line ends made LF: OpenMesh reads lines to LF only */
        for (size_t i = 0; i < size; i++)
            if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
                data[i] = '\n';
        r = bake_refs_init(&refs, path, desc, err);
        om.refs = &refs;
        if (r == BAKE_OK)
            r = scan_obj_materials(path, data, size, &om, err);
        if (r == BAKE_OK)
            hide_mtllib(data, size);
    }
    if (r == BAKE_OK)
        r = bake_polymesh_read(path, name, data, size, fmt, &pm, err);
    bake_free(data);
    if (r != BAKE_OK)
        goto done;

    /* What the file promised against what was read. */
    if (fmt == BAKE_POLY_PLY && pm.has_declared &&
        (pm.vertex_count < pm.declared_vertices || pm.face_count < pm.declared_faces)) {
        r = bake_error_set(err, BAKE_ERR_FORMAT,
                           "%s: truncated: header declares %llu vertices and %llu faces, file "
                           "holds %llu and %llu",
                           name, (unsigned long long)pm.declared_vertices,
                           (unsigned long long)pm.declared_faces, (unsigned long long)pm.vertex_count,
                           (unsigned long long)pm.face_count);
        goto done;
    }
    if (fmt == BAKE_POLY_PLY && pm.stream_failed) {
        r = bake_error_set(err, BAKE_ERR_FORMAT, "%s: truncated or malformed PLY data: a value cannot be read",
                           name);
        goto done;
    }
    if (pm.face_count == 0) {
        r = bake_error_set(err, pm.vertex_count ? BAKE_ERR_EMPTY : BAKE_ERR_FORMAT,
                           pm.vertex_count ? "%s: no faces (%llu vertices, a point cloud?)"
                                           : "%s: no vertices and no faces",
                           name, (unsigned long long)pm.vertex_count);
        goto done;
    }
    for (uint64_t f = 0; f < pm.face_count; f++)
        for (uint64_t c = pm.face_first[f]; c < pm.face_first[f + 1]; c++)
            if (pm.corner_vertex[c] < 0 || (uint64_t)pm.corner_vertex[c] >= pm.vertex_count) {
                long long shown = (long long)pm.corner_vertex[c] + (fmt == BAKE_POLY_OBJ);
                r = bake_error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: vertex index %lld out of range (%llu vertices)",
                                   name, (unsigned long long)f, shown,
                                   (unsigned long long)pm.vertex_count);
                goto done;
            }

    /* Normals and texcoords per corner. */
    const uint64_t corners = pm.corner_count;
    const float *corner_normals = NULL;
    if (fmt == BAKE_POLY_OBJ)
        corner_normals = pm.corner_normals;
    else if ((fmt == BAKE_POLY_PLY || fmt == BAKE_POLY_OFF) && pm.vertex_normals) {
        if (!(normals = expand_per_corner(pm.vertex_normals, pm.corner_vertex, corners, 3))) {
            r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        corner_normals = normals;
    }
    if (pm.corner_uvs && pm.face_uv_count) {
        for (uint64_t f = 0; f < pm.face_count; f++) {
            uint64_t n = pm.face_first[f + 1] - pm.face_first[f];
            uint32_t given = pm.face_uv_count[f];
            if (given == BAKE_POLY_UV_COUNT_ODD) {
                r = bake_error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: texcoord list has an odd number of values",
                                   name, (unsigned long long)f);
                goto done;
            }
            if (given != 0 && given != n) {
                r = bake_error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: %u texture coordinates for %llu corners (a corner "
                                   "without one, or a texcoord index out of range)",
                                   name, (unsigned long long)f, given, (unsigned long long)n);
                goto done;
            }
        }
        uvs = bake_malloc(bake_mul_size(corners, 2 * sizeof(float)));
        if (uvs)
            memcpy(uvs, pm.corner_uvs, corners * 2 * sizeof(float));
    } else if (pm.vertex_uvs && fmt != BAKE_POLY_OBJ) {
        uvs = expand_per_corner(pm.vertex_uvs, pm.corner_vertex, corners, 2);
    }
    if ((pm.corner_uvs || (pm.vertex_uvs && fmt != BAKE_POLY_OBJ)) && !uvs) {
        r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        goto done;
    }
    if (uvs)
        for (uint64_t c = 0; c < corners; c++)
            uvs[2 * c + 1] = 1.0f - uvs[2 * c + 1]; /* NaN stays NaN */

    /* Groups: OBJ usemtl materials in order of first use; else one group. */
    uint32_t groups = 1;
    if (fmt == BAKE_POLY_OBJ && om.any_usemtl) {
        if (om.faces != pm.face_count) {
            r = bake_error_set(err, BAKE_ERR_FORMAT,
                               "%s: cannot match usemtl groups to faces: %llu face lines with 3 "
                               "or more vertices, OpenMesh read %llu faces",
                               name, (unsigned long long)om.faces, (unsigned long long)pm.face_count);
            goto done;
        }
        face_group = bake_malloc(bake_mul_size(pm.face_count, sizeof *face_group));
        group_mat = bake_malloc(bake_mul_size((size_t)om.count + 1, sizeof *group_mat));
        uint32_t *mat_group = bake_malloc(bake_mul_size((size_t)om.count + 1, sizeof *mat_group));
        if (!face_group || !group_mat || !mat_group) {
            bake_free(mat_group);
            r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        for (uint32_t i = 0; i <= om.count; i++)
            mat_group[i] = UINT32_MAX;
        groups = 0;
        for (uint64_t f = 0; f < pm.face_count; f++) {
            uint32_t mi = om.face_material[f];
            uint32_t slot = mi == UINT32_MAX ? om.count : mi;
            if (mat_group[slot] == UINT32_MAX) {
                group_mat[groups] = mi;
                mat_group[slot] = groups++;
            }
            face_group[f] = mat_group[slot];
        }
        bake_free(mat_group);
    } else {
        group_mat = bake_malloc(sizeof *group_mat);
        if (!group_mat) {
            r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        group_mat[0] = UINT32_MAX;
    }

    bake_corner_input in;
    memset(&in, 0, sizeof in);
    in.name = name;
    in.source = path;
    in.one_based = fmt == BAKE_POLY_OBJ;
    in.position_count = pm.vertex_count;
    in.positions = pm.positions;
    in.face_count = pm.face_count;
    in.face_first = pm.face_first;
    in.corner_position = pm.corner_vertex;
    in.corner_normals = corner_normals;
    in.uv_sets = uvs ? 1 : 0;
    in.corner_uvs[0] = uvs;
    in.face_group = face_group;
    in.group_count = groups;
    in.source_vertex_count =
        (fmt == BAKE_POLY_STL_ASCII || fmt == BAKE_POLY_STL_BINARY) ? 3 * stl_facets : pm.vertex_count;

    uint32_t image_slots = 0; /* distinct map_Kd files, as fill_materials() numbers them */
    for (uint32_t i = 0; i < om.count; i++) {
        if (!om.items[i].map_kd_path)
            continue;
        uint32_t k = 0;
        while (k < i && !(om.items[k].map_kd_path &&
                          strcmp(om.items[k].map_kd_path, om.items[i].map_kd_path) == 0))
            k++;
        image_slots += k == i;
    }
    r = bake_build_from_corners(&in, om.count, image_slots, &m, err);
    if (r == BAKE_OK) {
        r = fill_materials(m, &om, group_mat, desc, err);
        if (r == BAKE_ERR_NOMEM)
            bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }

done:
    if (r != BAKE_OK) {
        bake_mesh_free(m);
        m = NULL;
    }
    bake_refs_free(&refs);
    bake_polymesh_free(&pm);
    obj_materials_free(&om);
    bake_free(normals);
    bake_free(uvs);
    bake_free(face_group);
    bake_free(group_mat);
    *out = m;
    return r;
}
