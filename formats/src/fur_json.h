/* fur_json.h — META's check and the UTF-8 sequence check (fur_json.c), for the reader. */
#ifndef FUR_JSON_H
#define FUR_JSON_H

#include <stddef.h>
#include <stdint.h>

/* Length of the UTF-8 sequence at p (at most n bytes): 1..4, or 0 when it is
 * not well-formed (overlong, a surrogate, above U+10FFFF, cut short). */
size_t fur_utf8_len(const uint8_t *p, size_t n);

/* 1 when [d, d + n) is one JSON object in UTF-8 (whitespace around it allowed). */
int fur_meta_valid(const uint8_t *d, uint64_t n);

#endif
