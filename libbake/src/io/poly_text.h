/* poly_text.h — the text functions the OBJ/PLY/OFF/STL C side shares (poly_text.c):
 * lines, words, a reference joined to a folder. Private to libbake. */
#ifndef BAKE_IO_POLY_TEXT_H
#define BAKE_IO_POLY_TEXT_H

#include <stddef.h>

typedef struct poly_line_reader {
    const char *p, *end;
} poly_line_reader;

/* Next line without its terminator (\n, \r\n or \r); 0 at the end. */
int poly_next_line(poly_line_reader *lr, const char **s, size_t *n);
/* Splits off the first whitespace-separated word; the rest is trimmed. */
void poly_first_word(const char *s, size_t n, const char **w, size_t *wn, const char **rest,
                     size_t *rn);
/* Whether w[0..n) is kw. */
int poly_word_is(const char *w, size_t n, const char *kw);
/* base + ref, ref made to use '/' (references written on Windows use '\'); an
 * absolute ref without base. bake__malloc'ed, NULL when out of memory. */
char *poly_join_path(const char *base, const char *ref);

#endif
