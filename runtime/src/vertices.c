/* vertices.c — a drawn instance's own vertex streams (furrt_internal.h furrt_vertices): the
 * one place that builds the vertex array over deformed positions and normals, for a motion
 * state's furrt_motion_set_vertices and for a skin's output alike. */
#include "furrt_internal.h"

#include <string.h>

/* A buffer of bytes, filled with a copy of src (or left undefined when src is 0). */
static GLuint copy_buffer(GLuint src, GLsizeiptr bytes, GLenum usage)
{
    GLuint b = 0;
    glGenBuffers(1, &b);
    glBindBuffer(GL_COPY_WRITE_BUFFER, b);
    glBufferData(GL_COPY_WRITE_BUFFER, bytes, NULL, usage);
    if (src) {
        glBindBuffer(GL_COPY_READ_BUFFER, src);
        glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, bytes);
        glBindBuffer(GL_COPY_READ_BUFFER, 0);
    }
    glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
    return b;
}

static GLuint buffer_texture(GLenum format, GLuint buf)
{
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_BUFFER, t);
    glTexBuffer(GL_TEXTURE_BUFFER, format, buf);
    return t;
}

void furrt__vertices_make(furrt_vertices *v, const furrt_asset *a, int own_tangents)
{
    memset(v, 0, sizeof *v);
    GLsizeiptr n = (GLsizeiptr)a->info.vertex_count;
    GLint old_vao = 0, old_buf = 0, old_tex = 0;
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &old_vao);
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &old_buf);
    glGetIntegerv(GL_TEXTURE_BINDING_BUFFER, &old_tex);
    v->vbo_pos = copy_buffer(0, 12 * n, GL_DYNAMIC_DRAW);
    v->vbo_nrm = copy_buffer(a->buffers[FURRT_BUF_NRM], 12 * n, GL_DYNAMIC_DRAW);
    if (own_tangents)
        v->vbo_tan = copy_buffer(a->buffers[FURRT_BUF_TAN], 16 * n, GL_DYNAMIC_DRAW);

    glGenVertexArrays(1, &v->vao);
    glBindVertexArray(v->vao);
    glBindBuffer(GL_ARRAY_BUFFER, v->vbo_pos);
    glVertexAttribPointer(FURRT_ATTR_POS, 3, GL_FLOAT, GL_FALSE, 12, NULL);
    glBindBuffer(GL_ARRAY_BUFFER, v->vbo_nrm);
    glVertexAttribPointer(FURRT_ATTR_NRM, 3, GL_FLOAT, GL_FALSE, 12, NULL);
    glBindBuffer(GL_ARRAY_BUFFER, v->vbo_tan ? v->vbo_tan : a->buffers[FURRT_BUF_TAN]);
    glVertexAttribPointer(FURRT_ATTR_TAN, 4, GL_FLOAT, GL_FALSE, 16, NULL);
    glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_UV]);
    glVertexAttribPointer(FURRT_ATTR_UV, 2, GL_FLOAT, GL_FALSE, 8, NULL);
    for (GLuint i = 0; i < 4; i++)
        glEnableVertexAttribArray(i);
    furrt__bind_groom_attribs(a); /* groomed: the UV map moves with the vertices' frames */
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, a->buffers[FURRT_BUF_IDX]);
    glBindVertexArray((GLuint)old_vao);
    glBindBuffer(GL_ARRAY_BUFFER, (GLuint)old_buf);

    /* The fins read vertices through buffer textures (fin_vs): VPOS/VNRM as 3 R32F texels
     * each (GL 3.3 has no RGB32F buffer textures). */
    v->tex_pos = buffer_texture(GL_R32F, v->vbo_pos);
    v->tex_nrm = buffer_texture(GL_R32F, v->vbo_nrm);
    if (v->vbo_tan)
        v->tex_tan = buffer_texture(GL_RGBA32F, v->vbo_tan);
    glBindTexture(GL_TEXTURE_BUFFER, (GLuint)old_tex);
}

void furrt__vertices_release(furrt_vertices *v)
{
    GLuint bufs[3] = {v->vbo_pos, v->vbo_nrm, v->vbo_tan};
    GLuint texs[3] = {v->tex_pos, v->tex_nrm, v->tex_tan};
    glDeleteBuffers(3, bufs);
    glDeleteTextures(3, texs);
    glDeleteVertexArrays(1, &v->vao);
    memset(v, 0, sizeof *v);
}

const furrt_vertices *furrt__deformed(const furrt_skin *skin, const furrt_motion *motion)
{
    if (skin)
        return &skin->verts;
    if (motion && motion->deformed)
        return &motion->verts;
    return NULL;
}
