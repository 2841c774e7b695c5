/* fur_result.c — the reader's results as text: their names, the error setter (formatting
 * through fur/message.h), and chunk types as four printable characters. */
#include "fur/fur.h"
#include "fur/message.h"
#include "fur_internal.h"

#include <stdarg.h>

static const char *const result_names[FUR_RESULT_COUNT_] = {
    "ok", "io", "truncated", "magic", "version", "header", "table", "checksum",
    "required", "missing", "layout", "nomem", "argument",
};

const char *fur_result_name(fur_result r)
{
    return (unsigned)r < FUR_RESULT_COUNT_ ? result_names[r] : "unknown";
}

fur_result fur_set_error(fur_error *err, fur_result code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        fur_message_vformat(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

const char *fur_fourcc_str(uint32_t type, char buf[5])
{
    for (int i = 0; i < 4; i++) {
        unsigned char c = (unsigned char)(type >> (8 * i));
        buf[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
    }
    buf[4] = 0;
    return buf;
}
