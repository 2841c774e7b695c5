/* support.c — what every runtime file calls: result and log-id names, allocation through the
 * caller's allocator, logging, failing with a message, clamping parameters, GL error names.
 * It calls no other runtime file (runtime.c, which creates and destroys the runtime and its
 * objects, is above it). */
#include "furrt_internal.h"
#include "fur/message.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

const char *furrt_result_name(furrt_result r)
{
    static const char *const names[FURRT_RESULT_COUNT_] = {
        "ok", "argument", "nomem", "context", "shader", "asset", "limit", "gl",
    };
    return (unsigned)r < FURRT_RESULT_COUNT_ ? names[r] : "unknown";
}

const char *furrt_log_id_name(furrt_log_id id)
{
    static const char *const names[FURRT_LOGID_COUNT_] = {
        "NONE",         "CONTEXT",       "SHADER_COMPILE", "PROGRAM_LINK",
        "ASSET_OPEN",   "ASSET_LIMIT",   "GL_ERROR",       "PARAM_CLAMPED",
        "ASSETS_ALIVE", "ALLOC",         "ASSET_LOADED",   "ARGUMENT",
        "MOTION_ALIVE", "MOTION_CREATED", "FRAMEBUFFER", "SKIN_ALIVE",
    };
    return (unsigned)id < FURRT_LOGID_COUNT_ ? names[id] : "UNKNOWN";
}

void *furrt__alloc(const furrt_allocator *a, size_t size)
{
    void *p = a->alloc_fn ? a->alloc_fn(size, a->user_data) : malloc(size);
    if (p)
        memset(p, 0, size);
    return p;
}

void furrt__free(const furrt_allocator *a, void *p)
{
    if (!p)
        return;
    if (a->free_fn)
        a->free_fn(p, a->user_data);
    else
        free(p);
}

static void vlog(const furrt_logger *log, furrt_log_level level, furrt_log_id id, char *buf,
                 size_t cap, const char *fmt, va_list ap)
{
    fur_message_vformat(buf, cap, fmt, ap);
    if (log && log->func)
        log->func(log->user_data, level, id, buf);
}

void furrt__log(const furrt_logger *log, furrt_log_level level, furrt_log_id id, const char *fmt,
                ...)
{
    if (!log || !log->func)
        return;
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vlog(log, level, id, buf, sizeof buf, fmt, ap);
    va_end(ap);
}

furrt_result furrt__fail(const furrt_logger *log, furrt_error *err, furrt_result code,
                         furrt_log_id id, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vlog(log, FURRT_LOG_ERROR, id, buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (err) {
        err->code = code;
        /* Cut to err's buffer where it is shorter: the logger got the whole text. */
        fur_message_copy(err->message, sizeof err->message, buf);
    }
    return code;
}

float furrt__clampf(const furrt *rt, const char *call, const char *what, float v, float lo,
                    float hi)
{
    float c = v < lo ? lo : v > hi ? hi : v;
    if (c != v || v != v) {
        if (v != v)
            c = lo;
        furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_PARAM_CLAMPED,
                   "%s: %s %g is out of range, using %g", call, what, (double)v, (double)c);
    }
    return c;
}

GLenum furrt__gl_error(void)
{
    GLenum first = glGetError();
    /* Bounded: a lost context may report errors forever. */
    for (int i = 0; i < 16 && first != GL_NO_ERROR && glGetError() != GL_NO_ERROR; i++) {
    }
    return first;
}

const char *furrt__gl_error_name(GLenum e)
{
    switch (e) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error";
    }
}
