/* fur_message.c — the one formatter of furbake's error messages (fur/message.h): printf into
 * a fixed buffer, cut at a whole UTF-8 character. */
#include "fur/message.h"

#include <stdio.h>
#include <string.h>

/* The length to keep of the first n bytes of a longer text: n, less a UTF-8 sequence that
 * starts among them and would end after them. Only the kept bytes are looked at (vsnprintf
 * keeps no more): the last lead byte within 3 bytes of the end says how long its sequence
 * is. Bytes that are no UTF-8 (a lone continuation byte, Latin-1) are kept as they are. */
static size_t utf8_cut(const char *s, size_t n)
{
    for (size_t back = 1; back <= 4 && back <= n; back++) {
        unsigned char c = (unsigned char)s[n - back];
        if ((c & 0xC0u) == 0x80u)
            continue; /* a continuation byte: its lead is further back */
        size_t len = c < 0x80u ? 1 : (c & 0xE0u) == 0xC0u ? 2 : (c & 0xF0u) == 0xE0u ? 3
                   : (c & 0xF8u) == 0xF0u ? 4 : 1;
        return len > back ? n - back : n;
    }
    return n;
}

size_t fur_message_vformat(char *buf, size_t cap, const char *fmt, va_list ap)
{
    if (cap == 0)
        return 0;
    int full = vsnprintf(buf, cap, fmt, ap);
    if (full < 0)
        return fur_message_copy(buf, cap, FUR_MESSAGE_UNFORMATTABLE);
    size_t n = (size_t)full;
    if (n >= cap)
        n = utf8_cut(buf, cap - 1);
    buf[n] = '\0';
    return n;
}

size_t fur_message_format(char *buf, size_t cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    size_t n = fur_message_vformat(buf, cap, fmt, ap);
    va_end(ap);
    return n;
}

size_t fur_message_copy(char *buf, size_t cap, const char *text)
{
    if (cap == 0)
        return 0;
    size_t n = strlen(text);
    if (n >= cap)
        n = utf8_cut(text, cap - 1);
    memmove(buf, text, n);
    buf[n] = '\0';
    return n;
}
