/* skin.c — linear blend skinning on the GPU (furrt.h "skinning"): one vertex pass per
 * frame over the asset's rest pose, captured by transform feedback into the skin's own
 * vertex buffers, which the draws and the position pass then read (furrt__deformed). So a
 * frame skins each vertex once, not once per shell. */
#include "furrt_internal.h"

#include <math.h>
#include <string.h>

furrt_result furrt_skin_create(furrt *rt, const furrt_asset *asset, furrt_skin **out,
                               furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !asset || !out || asset->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_skin_create: needs a runtime, one of its assets and out");
    *out = NULL;
    if (asset->info.joint_count == 0)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_skin_create: the asset has no skin (no VJNT/VWGT/SKIN chunks)");
    furrt_skin *k = furrt__alloc(&rt->allocator, sizeof *k);
    if (!k)
        return furrt__fail(&rt->logger, err, FURRT_ERR_NOMEM, FURRT_LOGID_ALLOC,
                           "furrt_skin_create: out of memory");
    memset(k, 0, sizeof *k);
    k->rt = rt;
    k->asset = asset;
    /* Positions start as the rest pose too: drawing before the first update shows it. */
    furrt__vertices_make(&k->verts, asset, 1);
    GLsizeiptr n = (GLsizeiptr)asset->info.vertex_count;
    glBindBuffer(GL_COPY_READ_BUFFER, asset->buffers[FURRT_BUF_POS]);
    glBindBuffer(GL_COPY_WRITE_BUFFER, k->verts.vbo_pos);
    glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, 12 * n);
    glBindBuffer(GL_COPY_READ_BUFFER, 0);
    glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
    GLint old_tex = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_BUFFER, &old_tex);
    glGenBuffers(1, &k->joints_buf);
    glBindBuffer(GL_TEXTURE_BUFFER, k->joints_buf);
    glBufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)64 * asset->info.joint_count, NULL,
                 GL_STREAM_DRAW);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    glGenTextures(1, &k->joints_tex);
    glBindTexture(GL_TEXTURE_BUFFER, k->joints_tex);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, k->joints_buf);
    glBindTexture(GL_TEXTURE_BUFFER, (GLuint)old_tex);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR) {
        furrt__vertices_release(&k->verts);
        glDeleteBuffers(1, &k->joints_buf);
        glDeleteTextures(1, &k->joints_tex);
        furrt__free(&rt->allocator, k);
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_skin_create: %s while making the skin's buffers",
                           furrt__gl_error_name(e));
    }
    FURRT__LIST_PUSH(rt->skins, k);
    *out = k;
    return FURRT_OK;
}

void furrt_skin_destroy(furrt *rt, furrt_skin *k)
{
    if (!k)
        return;
    if (!rt || k->rt != rt) {
        furrt__log(rt ? &rt->logger : NULL, FURRT_LOG_ERROR, FURRT_LOGID_ARGUMENT,
                   "furrt_skin_destroy: the skin belongs to another runtime");
        return;
    }
    FURRT__LIST_REMOVE(rt->skins, k);
    furrt__vertices_release(&k->verts);
    glDeleteBuffers(1, &k->joints_buf);
    glDeleteTextures(1, &k->joints_tex);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        furrt__log(&rt->logger, FURRT_LOG_ERROR, FURRT_LOGID_GL_ERROR,
                   "furrt_skin_destroy: %s while deleting GL objects", furrt__gl_error_name(e));
    furrt__free(&rt->allocator, k);
}

void furrt__destroy_skins(furrt *rt, const furrt_asset *asset)
{
    uint32_t n = 0;
    for (furrt_skin *k = rt->skins, *next; k; k = next) {
        next = k->next;
        if (asset && k->asset != asset)
            continue;
        furrt_skin_destroy(rt, k);
        n++;
    }
    if (n)
        furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_SKIN_ALIVE,
                   "%s: %u skin(s) not destroyed; freeing them",
                   asset ? "furrt_asset_destroy" : "furrt_destroy", n);
}

furrt_result furrt_skin_update(furrt *rt, furrt_skin *k, const float *matrices,
                               uint32_t joint_count, furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !k || k->rt != rt || !matrices)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_skin_update: needs a runtime, one of its skins and matrices");
    const furrt_asset *a = k->asset;
    if (joint_count != a->info.joint_count)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_skin_update: %u matrices given, the asset's skin has %u joints",
                           joint_count, a->info.joint_count);
    for (size_t i = 0; i < 16u * (size_t)joint_count; i++)
        if (!isfinite(matrices[i]))
            return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                               "furrt_skin_update: joint %zu's matrix holds a non-finite value "
                               "(element %zu)", i / 16, i % 16);
    GLint old_buf = 0, old_tex = 0, old_vao = 0;
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &old_buf);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &old_vao);
    glBindBuffer(GL_TEXTURE_BUFFER, k->joints_buf);
    /* Orphan, then fill: the last frame's pass may still read the old storage. */
    glBufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)64 * joint_count, matrices, GL_STREAM_DRAW);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);

    glUseProgram(rt->programs[FURRT_PROG_SKIN]);
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_BUFFER, &old_tex);
    glBindTexture(GL_TEXTURE_BUFFER, k->joints_tex);
    glBindVertexArray(a->vaos[FURRT_VAO_SKIN]);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, k->verts.vbo_pos);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 1, k->verts.vbo_nrm);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 2, k->verts.vbo_tan);
    glEnable(GL_RASTERIZER_DISCARD);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, (GLsizei)a->info.vertex_count);
    glEndTransformFeedback();
    glDisable(GL_RASTERIZER_DISCARD);
    for (GLuint i = 0; i < 3; i++)
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, i, 0);
    glBindTexture(GL_TEXTURE_BUFFER, (GLuint)old_tex);
    glBindVertexArray((GLuint)old_vao);
    glBindBuffer(GL_ARRAY_BUFFER, (GLuint)old_buf);
    glUseProgram(0);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_skin_update: %s in the skinning pass", furrt__gl_error_name(e));
    return FURRT_OK;
}

/* Reads count floats of buffer buf into out (when out is not NULL). */
static void read_buffer(GLuint buf, size_t count, float *out)
{
    if (!out)
        return;
    glBindBuffer(GL_COPY_READ_BUFFER, buf);
    glGetBufferSubData(GL_COPY_READ_BUFFER, 0, (GLsizeiptr)(count * sizeof(float)), out);
    glBindBuffer(GL_COPY_READ_BUFFER, 0);
}

furrt_result furrt_skin_read(furrt *rt, const furrt_skin *k, float *positions, float *normals,
                             float *tangents, furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !k || k->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_skin_read: needs a runtime and one of its skins");
    size_t n = k->asset->info.vertex_count;
    read_buffer(k->verts.vbo_pos, 3 * n, positions);
    read_buffer(k->verts.vbo_nrm, 3 * n, normals);
    read_buffer(k->verts.vbo_tan, 4 * n, tangents);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_skin_read: %s while reading back", furrt__gl_error_name(e));
    return FURRT_OK;
}
