/* runtime.c — runtime lifetime, results, logging, allocation, GL object inventory. */
#include "furrt_internal.h"

#include <stdarg.h>
#include <stdio.h>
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
    vsnprintf(buf, cap, fmt, ap);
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
        /* Truncation is intended: the logger got the whole text. */
        size_t n = strlen(buf);
        n = n < sizeof err->message - 1 ? n : sizeof err->message - 1;
        memcpy(err->message, buf, n);
        err->message[n] = '\0';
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

furrt_result furrt_create(const furrt_desc *desc, furrt **out, furrt_error *err)
{
    static const furrt_desc defaults;
    if (err)
        memset(err, 0, sizeof *err);
    if (!out)
        return furrt__fail(desc ? &desc->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT, "furrt_create: out is NULL");
    *out = NULL;
    if (!desc)
        desc = &defaults;
    const furrt_logger *log = &desc->logger;
    if ((desc->allocator.alloc_fn == NULL) != (desc->allocator.free_fn == NULL))
        return furrt__fail(log, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_create: allocator needs both alloc_fn and free_fn");

    /* glGetString is NULL without a current context; desktop GL 3.3 gives us instancing,
     * buffer textures, uniform blocks, integer attributes and GLSL 3.30. */
    if (glGetString(GL_VERSION) == NULL)
        return furrt__fail(log, err, FURRT_ERR_CONTEXT, FURRT_LOGID_CONTEXT,
                           "furrt_create: no current OpenGL context");
    int version = epoxy_gl_version();
    if (!epoxy_is_desktop_gl() || version < 33)
        return furrt__fail(log, err, FURRT_ERR_CONTEXT, FURRT_LOGID_CONTEXT,
                           "furrt_create: needs desktop OpenGL 3.3 core, the context is %s %d.%d",
                           epoxy_is_desktop_gl() ? "OpenGL" : "OpenGL ES", version / 10,
                           version % 10);
    GLenum pending = furrt__gl_error();
    if (pending != GL_NO_ERROR)
        furrt__log(log, FURRT_LOG_WARNING, FURRT_LOGID_GL_ERROR,
                   "furrt_create: %s was pending before the call (not the runtime's)",
                   furrt__gl_error_name(pending));

    furrt *rt = furrt__alloc(&desc->allocator, sizeof *rt);
    if (!rt)
        return furrt__fail(log, err, FURRT_ERR_NOMEM, FURRT_LOGID_ALLOC,
                           "furrt_create: out of memory");
    rt->logger = desc->logger;
    rt->allocator = desc->allocator;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &rt->max_texture_size);
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &rt->max_texture_buffer_texels);
    rt->s3tc_srgb = !(desc->flags & FURRT_DECODE_BC1) && epoxy_has_gl_extension("GL_EXT_texture_compression_s3tc") &&
                    (epoxy_has_gl_extension("GL_EXT_texture_sRGB") ||
                     epoxy_has_gl_extension("GL_EXT_texture_compression_s3tc_srgb"));

    furrt_result r = furrt__build_programs(rt, err);
    if (r == FURRT_OK) {
        glGenBuffers(1, &rt->ubo);
        glBindBuffer(GL_UNIFORM_BUFFER, rt->ubo);
        glBufferData(GL_UNIFORM_BUFFER, sizeof(furrt_frame_ubo), NULL, GL_STREAM_DRAW);
        glBindBuffer(GL_UNIFORM_BUFFER, 0);
        GLenum e = furrt__gl_error();
        if (e != GL_NO_ERROR)
            r = furrt__fail(log, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                            "furrt_create: %s while creating the uniform buffer",
                            furrt__gl_error_name(e));
    }
    if (r != FURRT_OK) {
        furrt_destroy(rt);
        return r;
    }
    *out = rt;
    return FURRT_OK;
}

void furrt_destroy(furrt *rt)
{
    if (!rt)
        return;
    furrt__destroy_motions(rt, NULL);
    furrt__destroy_skins(rt, NULL);
    if (rt->assets) {
        uint32_t n = 0;
        for (furrt_asset *a = rt->assets; a; a = a->next)
            n++;
        furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_ASSETS_ALIVE,
                   "furrt_destroy: %u asset(s) not destroyed; freeing them", n);
        while (rt->assets)
            furrt_asset_destroy(rt, rt->assets);
    }
    furrt__delete_programs(rt);
    if (rt->ubo)
        glDeleteBuffers(1, &rt->ubo);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        furrt__log(&rt->logger, FURRT_LOG_ERROR, FURRT_LOGID_GL_ERROR,
                   "furrt_destroy: %s while deleting GL objects", furrt__gl_error_name(e));
    furrt_allocator a = rt->allocator;
    furrt__free(&a, rt);
}

uint32_t furrt_enumerate_gl_objects(const furrt *rt,
                                    void (*fn)(void *user_data, furrt_gl_kind kind, uint32_t name),
                                    void *user_data)
{
    if (!rt)
        return 0;
    uint32_t n = 0;
#define FURRT_EMIT(kind, name)                  \
    do {                                        \
        if ((name) != 0) {                      \
            n++;                                \
            if (fn)                             \
                fn(user_data, (kind), (name));  \
        }                                       \
    } while (0)
#define FURRT_EMIT_VERTICES(v)                               \
    do {                                                     \
        FURRT_EMIT(FURRT_GL_BUFFER, (v)->vbo_pos);           \
        FURRT_EMIT(FURRT_GL_BUFFER, (v)->vbo_nrm);           \
        FURRT_EMIT(FURRT_GL_BUFFER, (v)->vbo_tan);           \
        FURRT_EMIT(FURRT_GL_TEXTURE, (v)->tex_pos);          \
        FURRT_EMIT(FURRT_GL_TEXTURE, (v)->tex_nrm);          \
        FURRT_EMIT(FURRT_GL_TEXTURE, (v)->tex_tan);          \
        FURRT_EMIT(FURRT_GL_VERTEX_ARRAY, (v)->vao);         \
    } while (0)
    for (int i = 0; i < FURRT_PROG_COUNT; i++)
        FURRT_EMIT(FURRT_GL_PROGRAM, rt->programs[i]);
    FURRT_EMIT(FURRT_GL_BUFFER, rt->ubo);
    for (const furrt_asset *a = rt->assets; a; a = a->next) {
        for (int i = 0; i < FURRT_ASSET_BUFFERS; i++)
            FURRT_EMIT(FURRT_GL_BUFFER, a->buffers[i]);
        for (int i = 0; i < FURRT_ASSET_TEXTURES; i++)
            FURRT_EMIT(FURRT_GL_TEXTURE, a->textures[i]);
        for (int i = 0; i < FURRT_ASSET_VAOS; i++)
            FURRT_EMIT(FURRT_GL_VERTEX_ARRAY, a->vaos[i]);
        FURRT_EMIT(FURRT_GL_BUFFER, a->strand_buf);
        FURRT_EMIT(FURRT_GL_VERTEX_ARRAY, a->strand_vao);
    }
    for (const furrt_motion *m = rt->motions; m; m = m->next) {
        for (int i = 0; i < FURRT_MTEX_COUNT; i++)
            FURRT_EMIT(FURRT_GL_TEXTURE, m->tex[i]);
        for (int i = 0; i < FURRT_MFBO_COUNT; i++)
            FURRT_EMIT(FURRT_GL_FRAMEBUFFER, m->fbo[i]);
        FURRT_EMIT_VERTICES(&m->verts);
        FURRT_EMIT(FURRT_GL_VERTEX_ARRAY, m->vao_empty);
    }
    for (const furrt_skin *k = rt->skins; k; k = k->next) {
        FURRT_EMIT_VERTICES(&k->verts);
        FURRT_EMIT(FURRT_GL_BUFFER, k->joints_buf);
        FURRT_EMIT(FURRT_GL_TEXTURE, k->joints_tex);
    }
#undef FURRT_EMIT_VERTICES
#undef FURRT_EMIT
    return n;
}
