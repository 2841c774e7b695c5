/* asset.c — loads a .fur through the formats reader and uploads it straight from the
 * bytes read: every buffer and texture level goes to GL as the file holds it. */
#include "furrt_internal.h"

#include <string.h>

/* Pixel-unpack state the uploads depend on; saved and restored around them. */
typedef struct unpack_state {
    GLint alignment, row_length, skip_rows, skip_pixels, image_height, skip_images, pbo;
} unpack_state;

static void unpack_save_and_reset(unpack_state *s)
{
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &s->alignment);
    glGetIntegerv(GL_UNPACK_ROW_LENGTH, &s->row_length);
    glGetIntegerv(GL_UNPACK_SKIP_ROWS, &s->skip_rows);
    glGetIntegerv(GL_UNPACK_SKIP_PIXELS, &s->skip_pixels);
    glGetIntegerv(GL_UNPACK_IMAGE_HEIGHT, &s->image_height);
    glGetIntegerv(GL_UNPACK_SKIP_IMAGES, &s->skip_images);
    glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &s->pbo);
    /* RG8 rows of a 1-texel-wide level are 2 bytes: no row padding. */
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
    glPixelStorei(GL_UNPACK_SKIP_IMAGES, 0);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
}

static void unpack_restore(const unpack_state *s)
{
    glPixelStorei(GL_UNPACK_ALIGNMENT, s->alignment);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, s->row_length);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, s->skip_rows);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, s->skip_pixels);
    glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, s->image_height);
    glPixelStorei(GL_UNPACK_SKIP_IMAGES, s->skip_images);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, (GLuint)s->pbo);
}

/* Block-compressed levels go to GL as they are (compressed is their GL format), except where
 * decode is set: then each is decoded (fur_texture_decode, into scratch) and uploaded as internal. */
static void upload_texture(GLuint tex, const fur_texture *t, GLenum internal, GLenum format, GLenum compressed,
                           int decode, uint8_t *scratch, GLenum min_filter)
{
    glBindTexture(GL_TEXTURE_2D, tex);
    uint32_t w = t->width, h = t->height;
    for (uint32_t l = 0; l < t->levels; l++) {
        if (compressed && !decode)
            glCompressedTexImage2D(GL_TEXTURE_2D, (GLint)l, compressed, (GLsizei)w, (GLsizei)h, 0,
                                   (GLsizei)t->level_size[l], t->level_data[l]);
        else if (compressed) {
            fur_texture_decode(t->format, w, h, t->level_data[l], scratch);
            glTexImage2D(GL_TEXTURE_2D, (GLint)l, (GLint)internal, (GLsizei)w, (GLsizei)h, 0, format,
                         GL_UNSIGNED_BYTE, scratch);
        } else
            glTexImage2D(GL_TEXTURE_2D, (GLint)l, (GLint)internal, (GLsizei)w, (GLsizei)h, 0, format,
                         GL_UNSIGNED_BYTE, t->level_data[l]);
        w = w > 1 ? w / 2 : 1;
        h = h > 1 ? h / 2 : 1;
    }
    /* The file may stop the chain early: only the levels present count. */
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, (GLint)t->levels - 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, (GLint)min_filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    /* Clamp, not repeat: UV charts end at the layout's border, nothing wraps around. */
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

static void upload_buffer(GLenum target, GLuint buf, uint64_t size, const void *data)
{
    glBindBuffer(target, buf);
    glBufferData(target, (GLsizeiptr)size, data, GL_STATIC_DRAW);
}

static void buffer_texture(GLuint tex, GLenum format, GLuint buf)
{
    glBindTexture(GL_TEXTURE_BUFFER, tex);
    glTexBuffer(GL_TEXTURE_BUFFER, format, buf);
}

static void asset_release_gl(furrt_asset *a)
{
    glDeleteVertexArrays(FURRT_ASSET_VAOS, a->vaos);
    glDeleteTextures(FURRT_ASSET_TEXTURES, a->textures);
    glDeleteBuffers(FURRT_ASSET_BUFFERS, a->buffers);
    glDeleteBuffers(1, &a->strand_buf);
    glDeleteVertexArrays(1, &a->strand_vao);
    a->strand_buf = a->strand_vao = 0;
    memset(a->vaos, 0, sizeof a->vaos);
    memset(a->textures, 0, sizeof a->textures);
    memset(a->buffers, 0, sizeof a->buffers);
}

static void asset_free_cpu(furrt *rt, furrt_asset *a)
{
    furrt__free(&rt->allocator, a->clusters);
    furrt__free(&rt->allocator, a->run_first);
    furrt__free(&rt->allocator, a->run_count);
    furrt__free(&rt->allocator, a->skeleton_block);
    furrt__free(&rt->allocator, a);
}

static void upload(const furrt *rt, furrt_asset *a, const fur_view *v, uint8_t *scratch)
{
    const fur_params *p = v->params;
    uint64_t nv = p->vertex_count;
    /* The joint and weight buffers and the skinning vertex array: skinned assets only. */
    int skinned = v->vertex_joints != NULL;
    glGenBuffers(skinned ? FURRT_BUF_DUV : FURRT_BUF_JOINTS, a->buffers);
    glGenTextures(FURRT_TEX_GROOM, a->textures); /* the groom's: groom.c */
    glGenVertexArrays(skinned ? FURRT_ASSET_VAOS : FURRT_VAO_SKIN, a->vaos);

    glBindVertexArray(a->vaos[FURRT_VAO_MESH]);
    upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_POS], 12 * nv, v->positions);
    glVertexAttribPointer(FURRT_ATTR_POS, 3, GL_FLOAT, GL_FALSE, 12, NULL);
    upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_NRM], 12 * nv, v->normals);
    glVertexAttribPointer(FURRT_ATTR_NRM, 3, GL_FLOAT, GL_FALSE, 12, NULL);
    upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_TAN], 16 * nv, v->tangents);
    glVertexAttribPointer(FURRT_ATTR_TAN, 4, GL_FLOAT, GL_FALSE, 16, NULL);
    upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_UV], 8 * nv, v->fur_uv);
    glVertexAttribPointer(FURRT_ATTR_UV, 2, GL_FLOAT, GL_FALSE, 8, NULL);
    for (GLuint i = 0; i < 4; i++)
        glEnableVertexAttribArray(i);
    /* The element buffer binding is VAO state: bind it while the mesh VAO is bound. */
    upload_buffer(GL_ELEMENT_ARRAY_BUFFER, a->buffers[FURRT_BUF_IDX],
                  12 * (uint64_t)p->triangle_count, v->triangles);

    /* Fins: the vertex shader reads a record per fin from buffer textures (furrt_fin_record,
     * 4 texels of 16 bytes: u32 edge, va, vb, flags | f32 n0, length | n1, pad | uva, uvb),
     * made at load from the asset's FINS entries and the chunks they name
     * (furrt__build_fin_clusters fills the buffer), and the vertices they name from the
     * vertex buffers themselves. VPOS/VNRM are 12-byte texels, which GL 3.3 buffer textures
     * lack (RGB32F needs 4.0), so they are read as 3 R32F texels each. */
    glBindVertexArray(0);
    upload_buffer(GL_TEXTURE_BUFFER, a->buffers[FURRT_BUF_FINS],
                  p->fin_count > 0 ? sizeof(furrt_fin_record) * (uint64_t)p->fin_count : 64, NULL);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    buffer_texture(a->textures[FURRT_TEX_POS], GL_R32F, a->buffers[FURRT_BUF_POS]);
    buffer_texture(a->textures[FURRT_TEX_NRM], GL_R32F, a->buffers[FURRT_BUF_NRM]);
    buffer_texture(a->textures[FURRT_TEX_TAN], GL_RGBA32F, a->buffers[FURRT_BUF_TAN]);
    buffer_texture(a->textures[FURRT_TEX_FINU], GL_RGBA32UI, a->buffers[FURRT_BUF_FINS]);
    buffer_texture(a->textures[FURRT_TEX_FINF], GL_RGBA32F, a->buffers[FURRT_BUF_FINS]);
    buffer_texture(a->textures[FURRT_TEX_TIDX], GL_R32UI, a->buffers[FURRT_BUF_IDX]);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    /* Core profiles draw only with a vertex array bound: the fins' has no attributes. */
    glBindVertexArray(a->vaos[FURRT_VAO_FINS]);
    glBindVertexArray(0);

    /* Skinned assets: the skinning pass (skin.c) reads the rest pose with its joints (u16 x 4,
     * as integers) and weights (f32 x 4) from a vertex array of its own. */
    if (skinned) {
        glBindVertexArray(a->vaos[FURRT_VAO_SKIN]);
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_POS]);
        glVertexAttribPointer(FURRT_ATTR_POS, 3, GL_FLOAT, GL_FALSE, 12, NULL);
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_NRM]);
        glVertexAttribPointer(FURRT_ATTR_NRM, 3, GL_FLOAT, GL_FALSE, 12, NULL);
        glBindBuffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_TAN]);
        glVertexAttribPointer(FURRT_ATTR_TAN, 4, GL_FLOAT, GL_FALSE, 16, NULL);
        upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_JOINTS], 8 * nv, v->vertex_joints);
        glVertexAttribIPointer(FURRT_ATTR_JOINTS, 4, GL_UNSIGNED_SHORT, 8, NULL);
        upload_buffer(GL_ARRAY_BUFFER, a->buffers[FURRT_BUF_WEIGHTS], 16 * nv, v->vertex_weights);
        glVertexAttribPointer(FURRT_ATTR_WEIGHTS, 4, GL_FLOAT, GL_FALSE, 16, NULL);
        const GLuint attrs[] = {FURRT_ATTR_POS, FURRT_ATTR_NRM, FURRT_ATTR_TAN, FURRT_ATTR_JOINTS,
                                FURRT_ATTR_WEIGHTS};
        for (size_t i = 0; i < sizeof attrs / sizeof attrs[0]; i++)
            glEnableVertexAttribArray(attrs[i]);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
    }

    unpack_state us;
    unpack_save_and_reset(&us);
    /* RGTC2 is core GL 3.0; BC1 needs S3TC with sRGB (rt->s3tc_srgb), else it is decoded here. */
    upload_texture(a->textures[FURRT_TEX_HAIR], &v->hair, GL_RG8, GL_RG,
                   v->hair.format == FUR_TEXTURE_RGTC2 ? GL_COMPRESSED_RG_RGTC2 : 0, 0, NULL,
                   GL_LINEAR_MIPMAP_LINEAR);
    /* BASE is sRGB (FORMAT.md): the sampler returns linear colour. */
    upload_texture(a->textures[FURRT_TEX_BASE], &v->base, GL_SRGB8_ALPHA8, GL_RGBA,
                   v->base.format == FUR_TEXTURE_BC1 ? GL_COMPRESSED_SRGB_S3TC_DXT1_EXT : 0, !rt->s3tc_srgb,
                   scratch, GL_LINEAR_MIPMAP_LINEAR);
    glBindTexture(GL_TEXTURE_2D, 0);
    unpack_restore(&us);
}

/* Closes the reader's asset the load opened (not one the caller handed in). */
static void fur_done(const furrt_asset_desc *desc, fur_asset *fa)
{
    if (!desc->asset)
        fur_close(fa);
}

furrt_result furrt_asset_load(furrt *rt, const furrt_asset_desc *desc, furrt_asset **out,
                              furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    const int sources = (desc && desc->path) + (desc && desc->data) + (desc && desc->asset);
    if (!rt || !desc || !out || sources != 1)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_asset_load: needs a runtime, out, and one of path, data or asset");
    *out = NULL;
    const furrt_logger *log = &rt->logger;
    const char *name = desc->path ? desc->path : desc->name ? desc->name : "memory";

    /* the caller's reader asset is used as it is (and not closed here: fur_done) */
    fur_asset *fa = desc->asset ? desc->asset : NULL;
    fur_error fe;
    memset(&fe, 0, sizeof fe);
    fur_result fr = desc->asset  ? FUR_OK
                    : desc->path ? fur_open_file(desc->path, &fa, &fe)
                                 : fur_open_memory(desc->data, desc->size, FUR_OPEN_NO_COPY, name, &fa, &fe);
    if (fr != FUR_OK) {
        furrt_result r = furrt__fail(log, err, FURRT_ERR_ASSET, FURRT_LOGID_ASSET_OPEN, "%s",
                                     fe.message[0] ? fe.message : fur_result_name(fr));
        if (err)
            err->fur_code = (int)fr;
        return r;
    }
    const fur_view *v = fur_asset_view(fa);
    const fur_params *p = v->params;

    /* Limits of this GL, checked before anything is made. */
    const fur_texture *texs[2] = {&v->hair, &v->base};
    for (int i = 0; i < 2; i++) {
        if (texs[i]->width > (uint32_t)rt->max_texture_size ||
            texs[i]->height > (uint32_t)rt->max_texture_size) {
            fur_done(desc, fa);
            return furrt__fail(log, err, FURRT_ERR_LIMIT, FURRT_LOGID_ASSET_LIMIT,
                               "%s: %s texture %ux%u exceeds GL_MAX_TEXTURE_SIZE %d", name,
                               i == 0 ? "HAIR" : "BASE", texs[i]->width, texs[i]->height,
                               rt->max_texture_size);
        }
    }
    uint64_t texels = 3ull * p->vertex_count > 4ull * p->fin_count ? 3ull * p->vertex_count
                                                                       : 4ull * p->fin_count;
    texels = texels > 3ull * p->triangle_count ? texels : 3ull * p->triangle_count;
    /* One draw covers all fins: its vertex count must fit a GLsizei. */
    uint64_t fin_vertices = (uint64_t)p->fin_count * (2ull * p->fin_segments + 4);
    if (texels > (uint64_t)rt->max_texture_buffer_texels || fin_vertices > 0x7FFFFFFFull) {
        fur_done(desc, fa);
        return furrt__fail(log, err, FURRT_ERR_LIMIT, FURRT_LOGID_ASSET_LIMIT,
                           "%s: %u vertices and %u fins need %llu buffer-texture texels "
                           "(GL_MAX_TEXTURE_BUFFER_SIZE is %d) and %llu fin vertices",
                           name, p->vertex_count, p->fin_count, (unsigned long long)texels,
                           rt->max_texture_buffer_texels, (unsigned long long)fin_vertices);
    }

    furrt_asset *a = furrt__alloc(&rt->allocator, sizeof *a);
    /* a BC1 base colour this GL cannot take is decoded level by level into scratch */
    const int decode = v->base.format == FUR_TEXTURE_BC1 && !rt->s3tc_srgb;
    uint8_t *scratch = decode ? furrt__alloc(&rt->allocator, 4ull * v->base.width * v->base.height) : NULL;
    if (!a || (decode && !scratch)) {
        furrt__free(&rt->allocator, a);
        furrt__free(&rt->allocator, scratch);
        fur_done(desc, fa);
        return furrt__fail(log, err, FURRT_ERR_NOMEM, FURRT_LOGID_ALLOC,
                           "%s: out of memory", name);
    }
    GLenum pending = furrt__gl_error();
    if (pending != GL_NO_ERROR)
        furrt__log(log, FURRT_LOG_WARNING, FURRT_LOGID_GL_ERROR,
                   "furrt_asset_load: %s was pending before the call (not the runtime's)",
                   furrt__gl_error_name(pending));
    upload(rt, a, v, scratch);
    furrt__free(&rt->allocator, scratch);

    furrt_asset_info *info = &a->info;
    info->vertex_count = p->vertex_count;
    info->triangle_count = p->triangle_count;
    info->fin_count = p->fin_count;
    info->fin_segments = p->fin_segments;
    info->hair_length = p->hair_length;
    info->hair_radius = p->hair_radius;
    info->taper = p->taper;
    memcpy(info->bounds_min, p->bounds_min, sizeof info->bounds_min);
    memcpy(info->bounds_max, p->bounds_max, sizeof info->bounds_max);
    info->hair_size[0] = v->hair.width;
    info->hair_size[1] = v->hair.height;
    info->base_size[0] = v->base.width;
    info->base_size[1] = v->base.height;
    info->joint_count = v->vertex_joints ? v->joint_count : 0;
    a->index_count = 3 * p->triangle_count;
    furrt_result cr = furrt__build_fin_clusters(rt, a, v);
    if (cr == FURRT_OK) {
        unpack_state us;
        unpack_save_and_reset(&us);
        cr = furrt__upload_groom(rt, a, v);
        if (cr == FURRT_OK)
            cr = furrt__upload_roots(rt, a, v);
        unpack_restore(&us);
    }
    if (cr == FURRT_OK)
        cr = furrt__build_strands(rt, a, v);
    if (cr == FURRT_OK)
        cr = furrt__keep_skeleton(rt, a, v); /* for the clip sampler: the file is not kept */
    GLenum e = furrt__gl_error();
    fur_done(desc, fa); /* everything lives in GL now */

    if (e != GL_NO_ERROR || cr != FURRT_OK) {
        asset_release_gl(a);
        asset_free_cpu(rt, a);
        if (cr != FURRT_OK)
            return furrt__fail(log, err, FURRT_ERR_NOMEM, FURRT_LOGID_ALLOC,
                               "%s: out of memory", name);
        return furrt__fail(log, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "%s: %s while uploading the asset", name, furrt__gl_error_name(e));
    }
    /* The groomed programs with this shape's clump and curl compiled in (shaders.c): built
     * by the first asset that needs them, kept by the runtime. */
    furrt_result sr = a->groomed ? furrt__build_shape_programs(rt, a->shape_variant, err) : FURRT_OK;
    if (sr == FURRT_OK && a->shell_split) /* and the other part's shells (groom.c) */
        sr = furrt__build_shape_programs(rt, a->shape_variant & ~FURRT_SHAPE_LEAN_VERTEX, err);
    if (sr != FURRT_OK) {
        asset_release_gl(a);
        asset_free_cpu(rt, a);
        return sr;
    }
    a->rt = rt;
    FURRT__LIST_PUSH(rt->assets, a);
    furrt__log(log, FURRT_LOG_INFO, FURRT_LOGID_ASSET_LOADED,
               "%s: %u vertices, %u triangles, %u fins x %u segments, hair %ux%u, base %ux%u",
               name, info->vertex_count, info->triangle_count, info->fin_count,
               info->fin_segments, info->hair_size[0], info->hair_size[1], info->base_size[0],
               info->base_size[1]);
    *out = a;
    return FURRT_OK;
}

void furrt_asset_destroy(furrt *rt, furrt_asset *a)
{
    if (!a)
        return;
    if (!rt || a->rt != rt) {
        furrt__log(rt ? &rt->logger : NULL, FURRT_LOG_ERROR, FURRT_LOGID_ARGUMENT,
                   "furrt_asset_destroy: the asset belongs to another runtime");
        return;
    }
    furrt__destroy_motions(rt, a);
    furrt__destroy_skins(rt, a);
    FURRT__LIST_REMOVE(rt->assets, a);
    asset_release_gl(a);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        furrt__log(&rt->logger, FURRT_LOG_ERROR, FURRT_LOGID_GL_ERROR,
                   "furrt_asset_destroy: %s while deleting GL objects", furrt__gl_error_name(e));
    asset_free_cpu(rt, a);
}

void furrt_asset_get_info(const furrt_asset *asset, furrt_asset_info *info)
{
    if (!info)
        return;
    if (!asset) {
        memset(info, 0, sizeof *info);
        return;
    }
    *info = asset->info;
}
