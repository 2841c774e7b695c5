/* poly_check.c — OBJ, PLY, OFF and STL files checked before OpenMesh reads
 * them (for import_poly.c). OpenMesh's readers trust what a file says: counts
 * size what they reserve, a value they cannot parse leaves later ones
 * uninitialised, some malformed lines make them assert or loop. So each format
 * is checked here first, and a bad file refused with the line or element at
 * fault; each check's comment says what OpenMesh does without it. A file's
 * lone-CR (old Mac) line ends are made LF where OpenMesh would read it otherwise
 * (PLY's header, OFF).
 */
#include "poly_check.h"

#include "poly_text.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- numbers and tokens, as OpenMesh's readers take them ----------------- */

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

/* The next whitespace-separated token from *at; 0 at the end. */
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

/* Whether t[0..n) is all one strtod number, or (integer) one strtoull number
 * without a '-', put in *value. */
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

/* ---- OBJ: v/vt/vn and f lines, checked as obj_mtl.c's scan meets them ---- */

/* An OBJ v/vt/vn line's values: numbers (OpenMesh skips a vertex it cannot
 * parse, and every later index then points at the wrong vertex). */
bake_result poly_check_obj_values(const char *name, uint64_t line_no, const char *kw,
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
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: '%s' value %llu ('%.*s') is not a number", name,
                                  (unsigned long long)line_no, kw, (unsigned long long)got + 1,
                                  (int)(i - b < 32 ? i - b : 32), rest + b);
        got++;
    }
    if (got < need)
        return bake__error_set(err, BAKE_ERR_FORMAT,
                              "%s: line %llu: '%s' has %llu values, at least %llu expected", name,
                              (unsigned long long)line_no, kw, (unsigned long long)got,
                              (unsigned long long)need);
    return BAKE_OK;
}

/* The integer t[0..n) spells (is_number(t, n, 1) holds), saturated at +-2^62: read within
 * the span, as strtoll would read past it to the end of the file's bytes. */
static long long span_integer(const char *t, size_t n)
{
    size_t i = t[0] == '+' || t[0] == '-';
    long long v = 0;
    for (; i < n && v < (1ll << 62) / 10; i++)
        v = 10 * v + (t[i] - '0');
    if (i < n)
        v = 1ll << 62;
    return t[0] == '-' ? -v : v;
}

/* An OBJ f line's corners: at least one, each v, v/vt, v//vn or v/vt/vn with nonzero
 * integers (OpenMesh's reader asserts on others). */
bake_result poly_check_obj_face(const char *name, uint64_t line_no, const char *rest,
                                size_t rn, bake_error *err)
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
                long long v = span_integer(rest + p, q - p);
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
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face corner %llu ('%.*s') is not v, v/vt, v//vn or "
                                  "v/vt/vn with nonzero indices",
                                  name, (unsigned long long)line_no, (unsigned long long)corner,
                                  (int)(i - b < 32 ? i - b : 32), rest + b);
    }
    /* OpenMesh's reader asserts on a face without corners (found by fuzzing: "f #...") */
    if (corner == 0)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: face with no corners", name,
                              (unsigned long long)line_no);
    return BAKE_OK;
}

/* ---- STL ----------------------------------------------------------------- */

static int word_is_nocase(const char *w, size_t n, const char *kw)
{
    if (strlen(kw) != n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (tolower((unsigned char)w[i]) != kw[i])
            return 0;
    return 1;
}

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
bake_result poly_check_stl(const char *name, const uint8_t *data, size_t size,
                           bake__poly_format *fmt, uint64_t *facets, bake_error *err)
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
        poly_line_reader lr = {(const char *)data, (const char *)data + size};
        const char *line, *w, *rest;
        size_t ln, wn, rn;
        uint64_t count = 0;
        while (poly_next_line(&lr, &line, &ln)) {
            poly_first_word(line, ln, &w, &wn, &rest, &rn);
            if (word_is_nocase(w, wn, "facet"))
                count++;
        }
        *facets = count;
        return BAKE_OK;
    }
    if (size < 84)
        return bake__error_set(err, BAKE_ERR_FORMAT,
                              "%s: %zu bytes: too short for a binary STL (84-byte header) and "
                              "not ASCII STL (no 'solid')",
                              name, size);
    uint64_t n = le32(data + 80);
    return bake__error_set(err, BAKE_ERR_FORMAT,
                          "%s: binary STL header declares %llu triangles (%llu bytes) but the "
                          "file has %zu bytes (truncated?)",
                          name, (unsigned long long)n, (unsigned long long)(84 + 50 * n), size);
}

/* ---- PLY ----------------------------------------------------------------- */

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
        if (poly_word_is(w, n, types[i].name)) {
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
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a PLY file (no 'ply' line)", name);
    const char *eh = NULL;
    for (size_t i = 0; i + 10 <= size; i++)
        if (memcmp(data + i, "end_header", 10) == 0) {
            eh = (const char *)data + i;
            break;
        }
    if (!eh)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no end_header", name);
    size_t stop = (size_t)(eh - (const char *)data) + 10;
    for (size_t i = 0; i < stop + 1 && i < size; i++)
        if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
            data[i] = '\n';

    /* the header */
    int nel = 0, format = -1; /* 0 ascii, 1 binary little endian, 2 big endian */
    poly_line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    uint64_t line_no = 0;
    size_t body = 0;
    while (poly_next_line(&lr, &line, &ln)) {
        line_no++;
        poly_first_word(line, ln, &w, &wn, &rest, &rn);
        if (line_no == 1 || poly_word_is(w, wn, "comment") || poly_word_is(w, wn, "obj_info") ||
            wn == 0)
            continue;
        const char *a, *b, *c, *d;
        size_t an, bn, cn, dn, tn;
        const char *tail;
        poly_first_word(rest, rn, &a, &an, &tail, &tn);
        poly_first_word(tail, tn, &b, &bn, &tail, &tn);
        poly_first_word(tail, tn, &c, &cn, &tail, &tn);
        poly_first_word(tail, tn, &d, &dn, &tail, &tn);
        /* words on the line besides the keyword (OpenMesh's header parser
         * loops on some malformed lines: every line is checked exactly) */
        const int words = (an > 0) + (bn > 0) + (cn > 0) + (dn > 0) + (tn > 0);
        const int want = poly_word_is(w, wn, "end_header") ? 0
                         : poly_word_is(w, wn, "format") || poly_word_is(w, wn, "element") ? 2
                         : poly_word_is(w, wn, "property") ? (poly_word_is(a, an, "list") ? 4 : 2)
                                                           : -1;
        if (want >= 0 && words != want)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: malformed PLY header line '%.*s'", name,
                                  (unsigned long long)line_no, (int)(ln < 60 ? ln : 60), line);
        if (poly_word_is(w, wn, "end_header")) {
            body = (size_t)(lr.p - (const char *)data);
            break;
        } else if (poly_word_is(w, wn, "format")) {
            if (!poly_word_is(b, bn, "1.0"))
                return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                                      "%s: line %llu: PLY version '%.*s' (furbake reads 1.0)", name,
                                      (unsigned long long)line_no, (int)(bn < 16 ? bn : 16), b);
            format = poly_word_is(a, an, "ascii")                  ? 0
                     : poly_word_is(a, an, "binary_little_endian") ? 1
                     : poly_word_is(a, an, "binary_big_endian")    ? 2
                                                                   : -2;
            if (format < 0)
                return bake__error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: unknown PLY format '%.*s'",
                                      name, (unsigned long long)line_no, (int)(an < 32 ? an : 32), a);
        } else if (poly_word_is(w, wn, "element")) {
            unsigned long long count;
            if (an == 0 || !is_number(b, bn, 1) || b[0] == '-' || b[0] == '+' ||
                !token_number(b, bn, 1, &count))
                return bake__error_set(err, BAKE_ERR_FORMAT,
                                      "%s: line %llu: element needs a name and a count", name,
                                      (unsigned long long)line_no);
            if (nel == PLY_MAX_ELEMENTS)
                return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: more than %d PLY elements",
                                      name, PLY_MAX_ELEMENTS);
            ply_element *e = &els[nel++];
            memset(e, 0, sizeof *e);
            snprintf(e->name, sizeof e->name, "%.*s", (int)(an < 31 ? an : 31), a);
            e->count = count;
        } else if (poly_word_is(w, wn, "property")) {
            if (nel == 0)
                return bake__error_set(err, BAKE_ERR_FORMAT,
                                      "%s: line %llu: a property before any element", name,
                                      (unsigned long long)line_no);
            ply_element *e = &els[nel - 1];
            if (e->prop_count == PLY_MAX_PROPERTIES)
                return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                                      "%s: element %s has more than %d properties", name, e->name,
                                      PLY_MAX_PROPERTIES);
            ply_prop *pr = &e->props[e->prop_count++];
            memset(pr, 0, sizeof *pr);
            int ci = 0;
            if (poly_word_is(a, an, "list")) {
                pr->list = 1;
                pr->count_size = ply_type(b, bn, &ci);
                pr->size = ply_type(c, cn, &pr->integer);
                if (!pr->count_size || !ci || !pr->size || dn == 0)
                    return bake__error_set(err, BAKE_ERR_FORMAT,
                                          "%s: line %llu: bad list property (expected 'property "
                                          "list COUNT_TYPE TYPE NAME' with an integer count type)",
                                          name, (unsigned long long)line_no);
                snprintf(pr->name, sizeof pr->name, "%.*s", (int)(dn < 31 ? dn : 31), d);
            } else {
                pr->size = ply_type(a, an, &pr->integer);
                if (!pr->size || bn == 0)
                    return bake__error_set(err, BAKE_ERR_FORMAT,
                                          "%s: line %llu: bad property (unknown type '%.*s')", name,
                                          (unsigned long long)line_no, (int)(an < 32 ? an : 32), a);
                snprintf(pr->name, sizeof pr->name, "%.*s", (int)(bn < 31 ? bn : 31), b);
            }
        } else {
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: unknown PLY header line '%.*s'",
                                  name, (unsigned long long)line_no, (int)(wn < 32 ? wn : 32), w);
        }
    }
    if (!body)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no end_header line", name);
    if (format < 0)
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: PLY header has no format line", name);
    if (nel == 0 || !poly_word_is(els[0].name, strlen(els[0].name), "vertex"))
        return bake__error_set(err, BAKE_ERR_FORMAT,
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
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: header declares %llu %s elements, more than the %zu bytes "
                                  "after the header can hold",
                                  name, els[i].count, els[i].name, left);
        if (els[i].count > BAKE_MAX_VERTICES)
            return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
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
                        return bake__error_set(err, BAKE_ERR_FORMAT,
                                              "%s: line %llu: %s %llu, property %s: '%.*s' is not "
                                              "%s",
                                              name, (unsigned long long)line_no, e->name, k,
                                              pr->name, (int)(tn < 32 ? tn : 32), t,
                                              integer ? "an integer" : "a number");
                    if (pr->list && v == 0) {
                        if (t[0] == '-' || !token_number(t, tn, 1, &n) || n > (size - at) / 2 + 1)
                            return bake__error_set(err, BAKE_ERR_FORMAT,
                                                  "%s: line %llu: %s %llu, property %s: list "
                                                  "count '%.*s' is negative or past the end",
                                                  name, (unsigned long long)line_no, e->name, k,
                                                  pr->name, (int)(tn < 32 ? tn : 32), t);
                    }
                }
                continue;
            short_file:
                return bake__error_set(err, BAKE_ERR_FORMAT,
                                      "%s: truncated: %s %llu of %llu, property %s is missing",
                                      name, e->name, k, e->count, pr->name);
            }
    }
    return BAKE_OK;
}

bake_result poly_check_ply(const char *name, uint8_t *data, size_t size, bake_error *err)
{
    ply_element *els = bake__calloc(PLY_MAX_ELEMENTS, sizeof *els);
    if (!els)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    bake_result r = check_ply_in(name, data, size, els, err);
    bake_free(els);
    return r;
}

/* ---- OFF ----------------------------------------------------------------- */

/* OFF ([ST][C][N]OFF; Princeton shape benchmark / Geomview): OpenMesh's OFF
 * reader knows no comments, trusts the header's face count (its face loop has
 * no end-of-file check, so a short file makes it add faces until memory runs
 * out) and reads a face's corner count without bound. So the C side checks the
 * whole structure first: comments blanked, the header's counts bounded by the
 * file size, every vertex's 3 coordinates and every face's corners present. */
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
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: line %llu: '%.*s' is not %s", name,
                                  *line_no, (int)(tn < 32 ? tn : 32), t,
                                  integers ? "a vertex index or count" : "a number");
        (*count)++;
    }
    *at = i;
    return BAKE_OK;
}

bake_result poly_check_off(const char *name, uint8_t *data, size_t size, bake_error *err)
{
    /* lone CR (old Mac) line ends made LF: OpenMesh's reader reads lines to
     * LF only, and would see a different file than this check */
    for (size_t i = 0; i < size; i++)
        if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
            data[i] = '\n';
    /* OpenMesh reads a file as binary OFF when its first line holds "BINARY" anywhere, a
     * comment included: this check reads text only, so such a header is refused before the
     * comments are blanked (a binary body's counts would go unchecked to OpenMesh). */
    size_t header_end = 0;
    while (header_end < size && data[header_end] != '\n')
        header_end++;
    int binary = 0;
    for (size_t i = 0; i + 6 <= header_end && !binary; i++)
        binary = memcmp(data + i, "BINARY", 6) == 0;
    if (binary)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: binary OFF (\"BINARY\" in the header line) is not supported",
                              name);
    for (size_t i = 0; i < size; i++)
        if (data[i] == '#')
            while (i < size && data[i] != '\n' && data[i] != '\r')
                data[i++] = ' ';
    poly_line_reader lr = {(const char *)data, (const char *)data + size};
    const char *line, *w, *rest;
    size_t ln, wn, rn;
    if (!poly_next_line(&lr, &line, &ln))
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: no OFF header", name);
    poly_first_word(line, ln, &w, &wn, &rest, &rn);
    size_t k = 0;
    int texcoords = 0, normals = 0;
    if (wn >= k + 2 && w[k] == 'S' && w[k + 1] == 'T')
        k += 2, texcoords = 1;
    int colors = wn > k && w[k] == 'C';
    k += (size_t)colors;
    if (wn > k && w[k] == 'N')
        k++, normals = 1;
    if (wn > k && (w[k] == '4' || w[k] == 'n'))
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: %.*s: only 3D OFF is supported",
                              name, (int)wn, w);
    if (!(wn == k + 3 && memcmp(w + k, "OFF", 3) == 0))
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not an OFF file (header '%.*s')", name,
                              (int)(wn < 40 ? wn : 40), w);
    if (rn > 0)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                              "%s: '%.*s' after the OFF keyword (binary OFF, or counts on the "
                              "header line) is not supported",
                              name, (int)(rn < 40 ? rn : 40), rest);
    size_t at = (size_t)(lr.p - (const char *)data);
    const char *t;
    size_t tn;
    unsigned long long cnt[3];
    for (int c = 0; c < 3; c++)
        if (!next_token(data, size, &at, &t, &tn) || !token_number(t, tn, 1, &cnt[c]))
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: OFF header needs vertex, face and edge counts", name);
    /* a vertex takes at least 6 bytes ("0 0 0\n"), a face at least 2 ("0\n") */
    if (cnt[0] > size / 6 + 1 || cnt[1] > size / 2 + 1)
        return bake__error_set(err, BAKE_ERR_FORMAT,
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
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: vertex %llu: missing (truncated?)",
                                  name, v);
        if (got != want && !(colors && (got == want + 3 || got == want + 4)))
            return bake__error_set(err, BAKE_ERR_FORMAT,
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
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: face %llu: missing (truncated?)", name, f);
        size_t a2 = first;
        next_token(data, size, &a2, &t, &tn);
        if (!token_number(t, tn, 1, &n) || n > 0x7fffffffull)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face %llu: bad corner count '%.*s'", name,
                                  line_no, f, (int)(tn < 32 ? tn : 32), t);
        if (got < n + 1 || (got != n + 1 && !colors))
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: line %llu: face %llu has %llu corners and %llu values", name,
                                  line_no, f, n, got - 1);
    }
    return BAKE_OK;
}
