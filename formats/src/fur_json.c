/* fur_json.c — the reader's check of META (FORMAT.md "META"): one JSON object (RFC 8259) in
 * well-formed UTF-8, nested at most 64 deep; and the UTF-8 sequence check it and the clip
 * names (ANIM) share. A validator only: nothing is parsed into memory. */
#include "fur_json.h"

#include <string.h>

/* Length of the UTF-8 sequence at p (at most n bytes): 1..4, or 0 when it is
 * not well-formed (overlong, a surrogate, above U+10FFFF, cut short). */
size_t fur_utf8_len(const uint8_t *p, size_t n)
{
    uint8_t c = p[0];
    if (c < 0x80)
        return 1;
    size_t len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (!len || len > n)
        return 0;
    for (size_t i = 1; i < len; i++)
        if ((p[i] & 0xC0) != 0x80)
            return 0;
    if ((c == 0xE0 && p[1] < 0xA0) || (c == 0xED && p[1] > 0x9F) || (c == 0xF0 && p[1] < 0x90) ||
        (c == 0xF4 && p[1] > 0x8F))
        return 0;
    return len;
}

typedef struct json_in {
    const uint8_t *p, *end;
} json_in;

#define JSON_MAX_DEPTH 64

static void json_ws(json_in *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r'))
        j->p++;
}

static int json_lit(json_in *j, const char *w)
{
    size_t n = strlen(w);
    if ((size_t)(j->end - j->p) < n || memcmp(j->p, w, n) != 0)
        return 0;
    j->p += n;
    return 1;
}

static int is_digit(uint8_t c) { return c >= '0' && c <= '9'; }
static int is_hex(uint8_t c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

static int json_string(json_in *j)
{
    if (j->p >= j->end || *j->p != '"')
        return 0;
    j->p++;
    while (j->p < j->end) {
        uint8_t c = *j->p;
        if (c == '"') {
            j->p++;
            return 1;
        }
        if (c < 0x20)
            return 0;
        if (c == '\\') {
            if (j->end - j->p < 2)
                return 0;
            uint8_t e = j->p[1];
            if (e == 'u') {
                if (j->end - j->p < 6)
                    return 0;
                for (int k = 2; k < 6; k++)
                    if (!is_hex(j->p[k]))
                        return 0;
                j->p += 6;
            } else if (strchr("\"\\/bfnrt", e) && e) {
                j->p += 2;
            } else {
                return 0;
            }
            continue;
        }
        size_t n = fur_utf8_len(j->p, (size_t)(j->end - j->p));
        if (!n)
            return 0;
        j->p += n;
    }
    return 0;
}

static int json_number(json_in *j)
{
    const uint8_t *p = j->p, *e = j->end;
    if (p < e && *p == '-')
        p++;
    if (p >= e || !is_digit(*p))
        return 0;
    if (*p == '0')
        p++;
    else
        while (p < e && is_digit(*p))
            p++;
    if (p < e && *p == '.') {
        p++;
        if (p >= e || !is_digit(*p))
            return 0;
        while (p < e && is_digit(*p))
            p++;
    }
    if (p < e && (*p == 'e' || *p == 'E')) {
        p++;
        if (p < e && (*p == '+' || *p == '-'))
            p++;
        if (p >= e || !is_digit(*p))
            return 0;
        while (p < e && is_digit(*p))
            p++;
    }
    j->p = p;
    return 1;
}

static int json_value(json_in *j, int depth)
{
    json_ws(j);
    if (j->p >= j->end || depth > JSON_MAX_DEPTH)
        return 0;
    uint8_t c = *j->p;
    if (c == '{' || c == '[') {
        const uint8_t close = c == '{' ? '}' : ']';
        j->p++;
        json_ws(j);
        if (j->p < j->end && *j->p == close) {
            j->p++;
            return 1;
        }
        for (;;) {
            if (c == '{') {
                json_ws(j);
                if (!json_string(j))
                    return 0;
                json_ws(j);
                if (j->p >= j->end || *j->p != ':')
                    return 0;
                j->p++;
            }
            if (!json_value(j, depth + 1))
                return 0;
            json_ws(j);
            if (j->p >= j->end)
                return 0;
            if (*j->p == close) {
                j->p++;
                return 1;
            }
            if (*j->p != ',')
                return 0;
            j->p++;
        }
    }
    if (c == '"')
        return json_string(j);
    if (c == 't')
        return json_lit(j, "true");
    if (c == 'f')
        return json_lit(j, "false");
    if (c == 'n')
        return json_lit(j, "null");
    return json_number(j);
}

/* 1 when [d, d + n) is one JSON object in UTF-8 (whitespace around it allowed). */
int fur_meta_valid(const uint8_t *d, uint64_t n)
{
    json_in j = {d, d + n};
    json_ws(&j);
    if (j.p >= j.end || *j.p != '{' || !json_value(&j, 0))
        return 0;
    json_ws(&j);
    return j.p == j.end;
}
