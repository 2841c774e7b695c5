/* runtime.c — the runtime's lifetime (create, destroy with the objects it still owns) and its
 * GL object inventory. */
#include "furrt_internal.h"

#include <string.h>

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
    rt->groom_per_fragment = (desc->flags & FURRT_GROOM_PER_FRAGMENT) != 0;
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
    for (int i = 0; i < FURRT_PROG_COUNT; i++) {
        FURRT_EMIT(FURRT_GL_PROGRAM, rt->programs[i]);
        for (int v = 0; v < FURRT_SHAPE_VARIANTS - 1; v++)
            FURRT_EMIT(FURRT_GL_PROGRAM, rt->shaped[v][i]);
    }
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
        FURRT_EMIT(FURRT_GL_TEXTURE, m->rest);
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
