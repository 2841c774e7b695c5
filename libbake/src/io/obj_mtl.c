/* obj_mtl.c — an OBJ's materials: its mtllib and usemtl lines, the .mtl files
 * they name (Wavefront MTL: newmtl, Kd, d, Tr, map_Kd; read through the
 * import's resolver, resolve.h), and the material of each face OpenMesh keeps. OpenMesh's OBJ
 * reader exposes no material per face, and would open the mtllib files itself,
 * by name, anywhere: import_poly.c has the lines read here, then hidden from it.
 * The same pass checks each v/vt/vn/f line (poly_check.h).
 */
#include "obj_mtl.h"

#include "paths.h"
#include "poly_check.h"
#include "poly_text.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

/* The largest .mtl read. */
#define OBJ_MAX_MTL_SIZE ((size_t)64 << 20)

static char *dup_n(const char *s, size_t n)
{
    char *d = bake__malloc(n + 1);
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

void obj_materials_free(obj_materials *om)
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
        obj_material *items = bake__realloc(om->items, bake__mul_size(cap, sizeof *items));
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

/* Reads one .mtl file (Wavefront MTL: newmtl, Kd, d, Tr, map_Kd), ref as the
 * OBJ's mtllib names it. A missing file is not an error: the materials keep
 * their defaults. One the resolver refuses (by default: a path outside the
 * asset's folder, a FIFO, a device) is. */
static bake_result read_mtl(const char *obj_name, const char *mtl_ref, obj_materials *om,
                            bake_error *err)
{
    bake_error rerr;
    bake__resolved file;
    const bake_import_ref q = {mtl_ref, "", obj_name, "mtllib", OBJ_MAX_MTL_SIZE, 0};
    bake_result rr = bake__resolve_read(om->res, &q, &file, &rerr);
    if (rr == BAKE_ERR_DATA || rr == BAKE_ERR_NOMEM) {
        if (err)
            *err = rerr;
        return rr;
    }
    if (rr != BAKE_OK)
        return BAKE_OK;
    if (om->mtl_count < sizeof om->mtl_files / sizeof om->mtl_files[0] &&
        bake_mesh_set_string(&om->mtl_files[om->mtl_count], file.dep) == BAKE_OK)
        om->mtl_count++;
    /* the .mtl's place relative to the OBJ's folder: its map_Kd are relative to it */
    char *mtl_path = poly_join_path("", mtl_ref);
    char *dir = mtl_path ? dir_of(mtl_path) : NULL;
    if (!dir) {
        bake__resolve_release(om->res, &file);
        bake_free(mtl_path);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", obj_name);
    }
    poly_line_reader lr = {(const char *)file.data, (const char *)file.data + file.size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint32_t cur = UINT32_MAX;
    bake_result r = BAKE_OK;
    while (r == BAKE_OK && poly_next_line(&lr, &line, &ln)) {
        poly_first_word(line, ln, &w, &wn, &rest, &rn);
        if (poly_word_is(w, wn, "newmtl")) {
            const char *nm, *tail;
            size_t nmn, tn;
            poly_first_word(rest, rn, &nm, &nmn, &tail, &tn);
            r = add_material(om, nm, nmn, &cur);
        } else if (cur == UINT32_MAX) {
            continue;
        } else if (poly_word_is(w, wn, "Kd")) {
            const char *s = rest;
            int ok0, ok1, ok2;
            float c0 = parse_float(&s, rest + rn, &ok0), c1 = parse_float(&s, rest + rn, &ok1),
                  c2 = parse_float(&s, rest + rn, &ok2);
            if (ok0 && ok1 && ok2) {
                om->items[cur].color[0] = c0;
                om->items[cur].color[1] = c1;
                om->items[cur].color[2] = c2;
            }
        } else if (poly_word_is(w, wn, "d") || poly_word_is(w, wn, "Tr")) {
            const char *s = rest;
            int ok;
            float a = parse_float(&s, rest + rn, &ok);
            if (ok)
                om->items[cur].color[3] = poly_word_is(w, wn, "d") ? a : 1.0f - a;
        } else if (poly_word_is(w, wn, "map_Kd") && rn > 0) {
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
            if (!m->map_kd || !(m->map_kd_path = poly_join_path(dir, m->map_kd)) ||
                !(m->map_kd_dir = dup_n(dir, strlen(dir))) ||
                !(m->map_kd_mtl = dup_n(bake__path_basename(mtl_path),
                                        strlen(bake__path_basename(mtl_path)))))
                r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mtl_path);
        }
    }
    if (r == BAKE_ERR_NOMEM && err && err->code != BAKE_ERR_NOMEM)
        bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mtl_path);
    bake_free(dir);
    bake__resolve_release(om->res, &file);
    bake_free(mtl_path);
    return r;
}

/* The OBJ's mtllib/usemtl lines and the material of each face OpenMesh keeps
 * (a face line with at least 3 distinct vertex indices, as OpenMesh's reader
 * counts them: the number before the first '/', negative = relative). */
bake_result obj_scan_materials(const char *path, const uint8_t *data, size_t size,
                               obj_materials *om, bake_error *err)
{
    const char *name = bake__path_basename(path);
    poly_line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint64_t positions = 0, cap = 0;
    uint32_t cur = UINT32_MAX;
    long long small[3];
    bake_result r = BAKE_OK;
    uint64_t line_no = 0;
    while (r == BAKE_OK && poly_next_line(&lr, &line, &ln)) {
        line_no++;
        poly_first_word(line, ln, &w, &wn, &rest, &rn);
        if (wn == 0 || w[0] == '#')
            continue;
        if (poly_word_is(w, wn, "v") || poly_word_is(w, wn, "vt") || poly_word_is(w, wn, "vn")) {
            char kw[3] = {w[0], wn > 1 ? w[1] : 0, 0};
            r = poly_check_obj_values(name, line_no, kw, rest, rn, err);
            positions += wn == 1;
        } else if (poly_word_is(w, wn, "mtllib")) {
            /* mtllib names one or more files, separated by spaces. */
            while (rn > 0 && r == BAKE_OK) {
                const char *f, *tail;
                size_t fn, tn;
                poly_first_word(rest, rn, &f, &fn, &tail, &tn);
                char *raw = dup_n(f, fn), *ref = raw ? poly_join_path("", raw) : NULL;
                r = ref ? read_mtl(name, ref, om, err)
                        : bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
                bake_free(raw);
                bake_free(ref);
                rest = tail;
                rn = tn;
            }
        } else if (poly_word_is(w, wn, "usemtl")) {
            const char *nm, *tail;
            size_t nmn, tn;
            poly_first_word(rest, rn, &nm, &nmn, &tail, &tn);
            om->any_usemtl = 1;
            if (nmn == 0)
                cur = UINT32_MAX;
            else if (add_material(om, nm, nmn, &cur) != BAKE_OK)
                r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        } else if (poly_word_is(w, wn, "f")) {
            r = poly_check_obj_face(name, line_no, rest, rn, err);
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
                uint32_t *fm = bake__realloc(om->face_material, bake__mul_size(ncap, sizeof *fm));
                if (!fm) {
                    r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
                    break;
                }
                om->face_material = fm;
                cap = ncap;
            }
            om->face_material[om->faces++] = cur;
        }
    }
    return r;
}

/* Makes every mtllib line a comment for OpenMesh ("#tllib ..."). */
void obj_hide_mtllib(uint8_t *data, size_t size)
{
    poly_line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    while (poly_next_line(&lr, &line, &ln)) {
        poly_first_word(line, ln, &w, &wn, &rest, &rn);
        if (poly_word_is(w, wn, "mtllib"))
            data[w - (const char *)data] = '#';
    }
}
