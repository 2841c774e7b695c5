/* fur/message.h — formatting an error message into a fixed buffer, the way every part of
 * furbake does: fur_error (here), bake_error (the bake library and the furbake tool) and
 * furrt_error with its logger (the runtime) are all filled through these.
 *
 * The buffer always ends up a NUL-terminated string. A message longer than the buffer is cut
 * at its last whole UTF-8 character that fits (never inside one: the message stays valid
 * UTF-8 when its arguments are, for the JSON and XML reports that carry it). When the C
 * library cannot format it at all (an encoding error, a text over INT_MAX bytes) the
 * buffer holds FUR_MESSAGE_UNFORMATTABLE instead. Every %s argument must be a string:
 * NULL is not allowed (some C libraries print "(null)", others crash). */
#ifndef FUR_MESSAGE_H
#define FUR_MESSAGE_H

#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FUR_MESSAGE_UNFORMATTABLE "(the message could not be formatted)"

/* The printf-formatted message in buf (cap bytes; nothing is written when cap is 0);
 * returns its length (< cap; 0 when cap is 0). */
size_t fur_message_vformat(char *buf, size_t cap, const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 0)))
#endif
    ;
size_t fur_message_format(char *buf, size_t cap, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* text (a string, not NULL) copied into buf, cut the same way; returns its length. */
size_t fur_message_copy(char *buf, size_t cap, const char *text);

#ifdef __cplusplus
}
#endif
#endif
