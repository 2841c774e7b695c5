/* poly_text.c — the text functions the OBJ/PLY/OFF/STL C side shares (obj_mtl.c,
 * poly_check.c, import_poly.c): lines, words, a reference joined to a folder. */
#include "poly_text.h"

#include "core.h"

#include <ctype.h>
#include <string.h>

/* Next line without its terminator (\n, \r\n or \r); 0 at the end. */
int poly_next_line(poly_line_reader *lr, const char **s, size_t *n)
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
void poly_first_word(const char *s, size_t n, const char **w, size_t *wn, const char **rest,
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

int poly_word_is(const char *w, size_t n, const char *kw)
{
    return strlen(kw) == n && memcmp(w, kw, n) == 0;
}

/* base + ref, ref made to use '/' (references written on Windows use '\'). */
char *poly_join_path(const char *base, const char *ref)
{
    size_t bn = ref[0] == '/' ? 0 : strlen(base), rn = strlen(ref);
    char *p = bake__malloc(bn + rn + 1);
    if (!p)
        return NULL;
    memcpy(p, base, bn);
    for (size_t i = 0; i <= rn; i++)
        p[bn + i] = ref[i] == '\\' ? '/' : ref[i];
    return p;
}
