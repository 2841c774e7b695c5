/* motion.c — a drawn instance's moving fur (furrt.h "motion"): the UV-space position pass,
 * gutter dilation and the per-texel hair update, all on the GPU in float render targets.
 *
 * The technique follows the report's "Physikalisch plausible Bewegung" (shared/reference):
 * world positions rasterised into the UV layout, a motion vector per texel in tangent space,
 * back-tracing in the shells. Where it goes further: the driving force comes from each texel's
 * own position history (so rotation, translation, centrifugal terms and deformation all
 * count), the hair is a damped spring with a bend limit integrated in fixed sub-steps, and the
 * fins bend with it. */
#include "furrt_internal.h"

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

enum { MOTION_MIN_RES = 8, MOTION_MAX_RES = 4096, MOTION_MAX_DILATE = 8 };

static void float_texture(GLuint tex, uint32_t res)
{
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, (GLsizei)res, (GLsizei)res, 0, GL_RGBA, GL_FLOAT,
                 NULL);
    /* Shells and fins sample between texels; the passes read texels exactly. */
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

/* Binds fbo with the given colour attachments (count of them) and checks it once. */
static GLenum attach(GLuint fbo, const GLuint *tex, int count)
{
    static const GLenum bufs[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                   GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    for (int i = 0; i < 4; i++)
        glFramebufferTexture2D(GL_FRAMEBUFFER, bufs[i], GL_TEXTURE_2D, i < count ? tex[i] : 0, 0);
    glDrawBuffers(count, bufs);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER);
}

static void clear_state(furrt_motion *m)
{
    static const float zero[4] = {0, 0, 0, 0};
    const int cleared[] = {FURRT_MTEX_POS0, FURRT_MTEX_POS1,   FURRT_MTEX_POS2,
                           FURRT_MTEX_TU0,  FURRT_MTEX_TU1,    FURRT_MTEX_TV0,
                           FURRT_MTEX_TV1,  FURRT_MTEX_STATE0, FURRT_MTEX_STATE1,
                           FURRT_MTEX_DISP};
    for (size_t i = 0; i < sizeof cleared / sizeof cleared[0]; i++) {
        attach(m->fbo[FURRT_MFBO_UPDATE], &m->tex[cleared[i]], 1);
        glClearBufferfv(GL_COLOR, 0, zero);
    }
    m->ring = 0;
    m->history = 0;
    m->basis = 0;
    m->state = 0;
    m->time = m->carry = 0.0;
    m->dt_prev = 0.0f;
    m->steps = m->last_substeps = 0;
    memset(m->rot, 0, sizeof m->rot);
    memset(m->omega_prev, 0, sizeof m->omega_prev);
}

static void release(furrt_motion *m)
{
    glDeleteTextures(FURRT_MTEX_COUNT, m->tex);
    if (m->rest)
        glDeleteTextures(1, &m->rest);
    glDeleteFramebuffers(FURRT_MFBO_COUNT, m->fbo);
    glDeleteVertexArrays(1, &m->vao_empty);
    if (m->verts.vao)
        furrt__vertices_release(&m->verts);
}

furrt_result furrt_motion_create(furrt *rt, const furrt_asset *asset,
                                 const furrt_motion_desc *desc, furrt_motion **out,
                                 furrt_error *err)
{
    static const furrt_motion_desc defaults;
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !asset || !out || asset->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_motion_create: needs a runtime, one of its assets and out");
    *out = NULL;
    if (!desc)
        desc = &defaults;
    uint32_t res = desc->resolution ? desc->resolution : 256;
    uint32_t dil = desc->dilate ? desc->dilate : 3;
    if (res < MOTION_MIN_RES || res > MOTION_MAX_RES || dil > MOTION_MAX_DILATE ||
        res > (uint32_t)rt->max_texture_size)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_create: resolution %u (%u..%u, at most "
                           "GL_MAX_TEXTURE_SIZE %d) or dilate %u (0..%u) out of range",
                           res, MOTION_MIN_RES, MOTION_MAX_RES, rt->max_texture_size, dil,
                           MOTION_MAX_DILATE);
    furrt_motion *m = furrt__alloc(&rt->allocator, sizeof *m);
    if (!m)
        return furrt__fail(&rt->logger, err, FURRT_ERR_NOMEM, FURRT_LOGID_ALLOC,
                           "furrt_motion_create: out of memory");
    m->rt = rt;
    m->asset = asset;
    m->res = res;
    m->dilate = dil;
    GLint old_fbo = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    glGenTextures(FURRT_MTEX_COUNT, m->tex);
    glGenFramebuffers(FURRT_MFBO_COUNT, m->fbo);
    glGenVertexArrays(1, &m->vao_empty);
    for (int i = 0; i < FURRT_MTEX_COUNT; i++)
        float_texture(m->tex[i], res);
    if (asset->groomed) {
        glGenTextures(1, &m->rest);
        glBindTexture(GL_TEXTURE_2D, m->rest);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, (GLsizei)res, (GLsizei)res, 0, GL_RG, GL_FLOAT,
                     NULL);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    /* RGBA32F and RG32F are colour-renderable in GL 3.3 core; check the layouts anyway. */
    GLuint raw[4] = {m->tex[FURRT_MTEX_RAW_POS], m->tex[FURRT_MTEX_RAW_TU],
                     m->tex[FURRT_MTEX_RAW_TV], m->rest};
    GLenum st = attach(m->fbo[FURRT_MFBO_RAW], raw, m->rest ? 4 : 3);
    if (st == GL_FRAMEBUFFER_COMPLETE)
        st = attach(m->fbo[FURRT_MFBO_DILATE], &m->tex[FURRT_MTEX_POS0], 1);
    if (st == GL_FRAMEBUFFER_COMPLETE)
        st = attach(m->fbo[FURRT_MFBO_UPDATE], &m->tex[FURRT_MTEX_STATE0], 2);
    if (st == GL_FRAMEBUFFER_COMPLETE)
        clear_state(m);
    glBindFramebuffer(GL_FRAMEBUFFER, (GLuint)old_fbo);
    GLenum e = furrt__gl_error();
    if (st != GL_FRAMEBUFFER_COMPLETE || e != GL_NO_ERROR) {
        release(m);
        furrt__free(&rt->allocator, m);
        if (st != GL_FRAMEBUFFER_COMPLETE)
            return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_FRAMEBUFFER,
                               "furrt_motion_create: RGBA32F render targets are incomplete "
                               "(status 0x%x)", st);
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_motion_create: %s while making the motion textures",
                           furrt__gl_error_name(e));
    }
    FURRT__LIST_PUSH(rt->motions, m);
    furrt__log(&rt->logger, FURRT_LOG_INFO, FURRT_LOGID_MOTION_CREATED,
               "motion state: %ux%u texels, dilation %u, %.1f MiB of float textures", res, res,
               dil,
               (FURRT_MTEX_COUNT * 16.0 + (m->rest ? 8.0 : 0.0)) * res * res / (1024.0 * 1024.0));
    *out = m;
    return FURRT_OK;
}

void furrt_motion_destroy(furrt *rt, furrt_motion *m)
{
    if (!m)
        return;
    if (!rt || m->rt != rt) {
        furrt__log(rt ? &rt->logger : NULL, FURRT_LOG_ERROR, FURRT_LOGID_ARGUMENT,
                   "furrt_motion_destroy: the motion state belongs to another runtime");
        return;
    }
    FURRT__LIST_REMOVE(rt->motions, m);
    release(m);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        furrt__log(&rt->logger, FURRT_LOG_ERROR, FURRT_LOGID_GL_ERROR,
                   "furrt_motion_destroy: %s while deleting GL objects", furrt__gl_error_name(e));
    furrt__free(&rt->allocator, m);
}

void furrt__destroy_motions(furrt *rt, const furrt_asset *asset)
{
    uint32_t n = 0;
    for (furrt_motion *m = rt->motions, *next; m; m = next) {
        next = m->next;
        if (asset && m->asset != asset)
            continue;
        furrt_motion_destroy(rt, m);
        n++;
    }
    if (n)
        furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_MOTION_ALIVE,
                   "%s: %u motion state(s) not destroyed; freeing them",
                   asset ? "furrt_asset_destroy" : "furrt_destroy", n);
}

void furrt_motion_reset(furrt *rt, furrt_motion *m)
{
    if (!rt || !m || m->rt != rt)
        return;
    GLint old_fbo = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    clear_state(m);
    glBindFramebuffer(GL_FRAMEBUFFER, (GLuint)old_fbo);
}

furrt_result furrt_motion_set_vertices(furrt *rt, furrt_motion *m, const float *positions,
                                       const float *normals, uint32_t vertex_count,
                                       furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !m || m->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT, "furrt_motion_set_vertices: needs a runtime "
                                                 "and one of its motion states");
    const furrt_asset *a = m->asset;
    if (!positions) {
        m->deformed = 0;
        return FURRT_OK;
    }
    if (vertex_count != a->info.vertex_count)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_set_vertices: %u vertices given, the asset has %u",
                           vertex_count, a->info.vertex_count);
    GLsizeiptr bytes = (GLsizeiptr)12 * (GLsizeiptr)vertex_count;
    GLint old_buf = 0;
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &old_buf);
    /* First use: the instance's own position and normal buffers (the normals start as the
     * asset's), with the asset's tangents. */
    if (!m->verts.vao)
        furrt__vertices_make(&m->verts, a, 0);
    glBindBuffer(GL_ARRAY_BUFFER, m->verts.vbo_pos);
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, positions);
    if (normals) {
        glBindBuffer(GL_ARRAY_BUFFER, m->verts.vbo_nrm);
        glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, normals);
    }
    glBindBuffer(GL_ARRAY_BUFFER, (GLuint)old_buf);
    m->deformed = 1;
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_motion_set_vertices: %s while uploading",
                           furrt__gl_error_name(e));
    return FURRT_OK;
}

/* The rotation part of a model matrix (columns normalised), row-major 3x3 into r. */
static float rotation_of(const float model[16], float r[9])
{
    float scale3 = 1.0f;
    for (int c = 0; c < 3; c++) {
        float l = sqrtf(model[4 * c] * model[4 * c] + model[4 * c + 1] * model[4 * c + 1] +
                        model[4 * c + 2] * model[4 * c + 2]);
        scale3 *= l;
        for (int k = 0; k < 3; k++)
            r[3 * k + c] = l > 0.0f ? model[4 * c + k] / l : (float)(k == c);
    }
    return cbrtf(scale3);
}

/* Angular velocity (world, rad/s) taking rotation r1 to r0 in dt: the axis-angle of
 * r0 r1^T over dt. */
static void angular_velocity(const float r0[9], const float r1[9], float dt, float w[3])
{
    float d[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            float s = 0.0f;
            for (int k = 0; k < 3; k++)
                s += r0[3 * i + k] * r1[3 * j + k];
            d[3 * i + j] = s;
        }
    float c = 0.5f * (d[0] + d[4] + d[8] - 1.0f);
    c = c < -1.0f ? -1.0f : c > 1.0f ? 1.0f : c;
    float angle = acosf(c);
    float ax[3] = {d[7] - d[5], d[2] - d[6], d[3] - d[1]};
    float l = sqrtf(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    for (int k = 0; k < 3; k++)
        w[k] = l > 1e-12f ? ax[k] / l * angle / dt : 0.0f;
}

static void bind_tex(int unit, GLuint tex)
{
    glActiveTexture(GL_TEXTURE0 + (GLenum)unit);
    glBindTexture(GL_TEXTURE_2D, tex);
}

static GLint loc(GLuint prog, const char *name) { return glGetUniformLocation(prog, name); }

/* Whether the model's 3x3 part is a rotation times a uniform scale c (to 1e-5 of c^2, without
 * a mirror); *inv_c then 1 / c. Such a model turns and scales dP/du, dP/dv, T and B alike, so
 * the groom's rest state s_g (dual coordinates of a unit-frame vector) is the object-space
 * one / c. */
static int is_similarity(const float model[16], float *inv_c)
{
    const float *a = model, *b = model + 4, *c = model + 8;
    double g[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const float *x = model + 4 * i, *y = model + 4 * j;
            g[i][j] = (double)x[0] * y[0] + (double)x[1] * y[1] + (double)x[2] * y[2];
        }
    double c2 = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
    double det = (double)a[0] * ((double)b[1] * c[2] - (double)b[2] * c[1]) -
                 (double)b[0] * ((double)a[1] * c[2] - (double)a[2] * c[1]) +
                 (double)c[0] * ((double)a[1] * b[2] - (double)a[2] * b[1]);
    if (!(c2 > 0.0) || !isfinite(c2) || !(det > 0.0))
        return 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (fabs(g[i][j] - (i == j ? c2 : 0.0)) > 1e-5 * c2)
                return 0;
    *inv_c = (float)(1.0 / sqrt(c2));
    return 1;
}

/* The position pass into the raw targets: world positions, dP/du, dP/dv; with groom, the
 * groom's rest state s_g into m->rest as well (FURRT_PROG_MPOS_GROOM). dv: deformed vertices,
 * or NULL for the asset's mesh. */
static void position_pass(furrt *rt, furrt_motion *m, const float model[16],
                          const furrt_vertices *dv, int groom)
{
    static const float zero[4] = {0, 0, 0, 0};
    GLuint raw[4] = {m->tex[FURRT_MTEX_RAW_POS], m->tex[FURRT_MTEX_RAW_TU],
                     m->tex[FURRT_MTEX_RAW_TV], m->rest};
    int targets = groom ? 4 : 3;
    attach(m->fbo[FURRT_MFBO_RAW], raw, targets);
    for (int i = 0; i < targets; i++)
        glClearBufferfv(GL_COLOR, i, zero);
    GLuint prog = furrt__program(rt, groom ? FURRT_PROG_MPOS_GROOM : FURRT_PROG_MPOS,
                                 groom ? m->asset->shape_variant : 0);
    glUseProgram(prog);
    if (groom) {
        bind_tex(FURRT_UNIT_GROOM, m->asset->textures[FURRT_TEX_GROOM]);
        mat4 mm;
        mat3 m3, nm;
        memcpy(mm, model, sizeof mm);
        glm_mat4_pick3(mm, m3);
        glm_mat3_inv(m3, nm);
        glm_mat3_transpose(nm);
        glUniformMatrix3fv(loc(prog, "u_mnormal"), 1, GL_FALSE, (const float *)nm);
    }
    glUniformMatrix4fv(loc(prog, "u_mmodel"), 1, GL_FALSE, model);
    glUniform1f(loc(prog, "u_res"), (float)m->res);
    glBindVertexArray(dv ? dv->vao : m->asset->vaos[FURRT_VAO_MESH]);
    glDrawElements(GL_TRIANGLES, (GLsizei)m->asset->index_count, GL_UNSIGNED_INT, NULL);
    if (groom)
        bind_tex(FURRT_UNIT_GROOM, 0);
}

furrt_result furrt_motion_step(furrt *rt, furrt_motion *m, const furrt_motion_step_desc *d,
                               furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !m || !d || m->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_motion_step: needs a runtime, one of its motion states and a "
                           "descriptor");
    if (!(d->dt > 0.0f) || !isfinite(d->dt))
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_step: dt %g must be a positive number of seconds",
                           (double)d->dt);
    const furrt_motion_params *p = &d->params;
    if (d->skin && (d->skin->rt != rt || d->skin->asset != m->asset))
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_step: the skin was made for another asset");
    if ((unsigned)p->model > FURRT_MOTION_REPORT)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_step: unknown motion model %d", (int)p->model);
    float model[16];
    if (furrt__all_zero(d->model, 16))
        glm_mat4_identity((vec4 *)model);
    else
        memcpy(model, d->model, sizeof model);

    /* --- parameters (furrt.h): defaults and ranges --- */
    float rot[9];
    float scale = rotation_of(model, rot);
    float L = m->asset->info.hair_length * scale;
    if (!(L > 0.0f) || !isfinite(L))
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_step: the hair length in world units (%g) must be "
                           "positive: check the model matrix", (double)L);
    float grav[3] = {0.0f, -9.81f, 0.0f};
    if (p->no_gravity)
        grav[1] = 0.0f;
    else if (!furrt__all_zero(p->gravity, 3))
        memcpy(grav, p->gravity, sizeof grav);
#define CLAMP(what, v, lo, hi) furrt__clampf(rt, "furrt_motion_step", what, v, lo, hi)
    float drag = p->no_drag ? 0.0f : CLAMP("drag", furrt__or_default(p->drag, 1.0f), 0.0f, 1e4f);
    float k = CLAMP("stiffness", furrt__or_default(p->stiffness, 9.81f / (0.35f * L)), 1e-3f, 1e7f);
    float zeta = CLAMP("damping", furrt__or_default(p->damping, 0.25f), 0.0f, 100.0f);
    float bend = CLAMP("bend_limit", furrt__or_default(p->bend_limit, 1.05f), 0.0f, 1.5f);
    float curv = CLAMP("curvature", furrt__or_default(p->curvature, 2.0f), 1.0f, 4.0f);
    float h = CLAMP("substep", furrt__or_default(p->substep, 1.0f / 240.0f), 1.0f / 2000.0f,
                    1.0f / 30.0f);
    float max_frame = CLAMP("max_frame_time", furrt__or_default(p->max_frame_time, 1.0f), h, 10.0f);
    float blend = CLAMP("report_blend", furrt__or_default(p->report_blend, 0.2f), 0.0f, 1.0f);
    float gust = CLAMP("wind_gust", p->wind_gust, 0.0f, 1.0f);
    float gust_hz = CLAMP("wind_gust_hz", furrt__or_default(p->wind_gust_hz, 0.5f), 0.0f, 1e3f);
#undef CLAMP
    for (int i = 0; i < 3; i++)
        if (!isfinite(grav[i]) || !isfinite(p->wind[i]))
            return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                               "furrt_motion_step: gravity and wind must be finite");
    m->hair_length = L;
    m->scale = scale;
    m->stiffness = k;
    m->damping = zeta;
    m->bend_limit = bend;
    m->curvature = curv;

    /* --- time: whole sub-steps, the rest carried --- */
    double sim = d->dt < max_frame ? d->dt : max_frame;
    double start = m->time - m->carry; /* where the sub-steps have got to */
    double total = m->carry + sim;
    uint32_t n = (uint32_t)floor(total / h + 1e-9);
    m->carry = total - n * (double)h;
    if (m->carry < 0.0)
        m->carry = 0.0;

    /* --- the report model's angular acceleration, from the model matrices --- */
    float alpha[3] = {0, 0, 0}, omega[3] = {0, 0, 0};
    if (m->history >= 1)
        angular_velocity(rot, m->rot[0], d->dt, omega);
    if (m->history >= 2) {
        float span = 0.5f * (d->dt + m->dt_prev);
        for (int i = 0; i < 3; i++)
            alpha[i] = (omega[i] - m->omega_prev[i]) / span;
    }

    /* --- GL state the passes change, saved --- */
    GLint old_fbo = 0, old_vp[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    glGetIntegerv(GL_VIEWPORT, old_vp);
    GLboolean srgb = glIsEnabled(GL_FRAMEBUFFER_SRGB);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glViewport(0, 0, (GLsizei)m->res, (GLsizei)m->res);

    /* 1. the position pass, into the raw targets. A groomed asset's s_g depends on the model
     * only through its scale where the model is a similarity and the mesh undeformed: then it
     * is made once, in object space (the same pass with the identity), and the frame's pass
     * is the plain one; else the frame's pass makes it. */
    const furrt_vertices *dv = furrt__deformed(d->skin, m);
    m->skinned = d->skin != NULL;
    int groomed = m->asset->groomed;
    float rest_scale = 1.0f;
    int groom_pass = groomed && (dv || !is_similarity(model, &rest_scale));
    if (groomed && !groom_pass && !m->rest_object) {
        static const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        position_pass(rt, m, identity, NULL, 1);
        m->rest_object = 1;
    }
    if (groom_pass) {
        m->rest_object = 0;
        rest_scale = 1.0f;
    }
    position_pass(rt, m, model, dv, groom_pass);

    /* 2. dilation, into the next ring slot and the bases */
    int slot = m->history == 0 ? 0 : (m->ring + 1) % 3;
    int basis = m->history == 0 ? 0 : 1 - m->basis;
    GLuint dil[3] = {m->tex[FURRT_MTEX_POS0 + slot], m->tex[FURRT_MTEX_TU0 + basis],
                     m->tex[FURRT_MTEX_TV0 + basis]};
    attach(m->fbo[FURRT_MFBO_DILATE], dil, 3);
    GLuint prog = rt->programs[groomed ? FURRT_PROG_MDILATE_REST : FURRT_PROG_MDILATE];
    glUseProgram(prog);
    glUniform1i(loc(prog, "u_dilate"), (GLint)m->dilate);
    if (groomed) {
        bind_tex(3, m->rest);
        glUniform1f(loc(prog, "u_rest_scale"), rest_scale);
    }
    for (int i = 0; i < 3; i++)
        bind_tex(i, m->tex[FURRT_MTEX_RAW_POS + i]);
    glBindVertexArray(m->vao_empty);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    m->ring = slot;
    m->basis = basis;
    m->history = m->history < 3 ? m->history + 1 : 3;

    /* 3. the hair update, state -> the other state and the displacement */
    GLuint upd[2] = {m->tex[FURRT_MTEX_STATE0 + (1 - m->state)], m->tex[FURRT_MTEX_DISP]};
    attach(m->fbo[FURRT_MFBO_UPDATE], upd, 2);
    prog = rt->programs[FURRT_PROG_MUPDATE];
    glUseProgram(prog);
    int s1 = (slot + 2) % 3, s2 = (slot + 1) % 3; /* one and two frames back */
    bind_tex(0, m->tex[FURRT_MTEX_POS0 + slot]);
    bind_tex(1, m->tex[FURRT_MTEX_POS0 + (m->history >= 2 ? s1 : slot)]);
    bind_tex(2, m->tex[FURRT_MTEX_POS0 + (m->history >= 3 ? s2 : slot)]);
    int pb = m->history >= 2 ? 1 - basis : basis; /* the last frame's basis */
    bind_tex(3, m->tex[FURRT_MTEX_TU0 + basis]);
    bind_tex(4, m->tex[FURRT_MTEX_TV0 + basis]);
    bind_tex(5, m->tex[FURRT_MTEX_STATE0 + m->state]);
    bind_tex(6, m->tex[FURRT_MTEX_TU0 + pb]);
    bind_tex(7, m->tex[FURRT_MTEX_TV0 + pb]);
    glUniform4f(loc(prog, "u_dt"), d->dt, m->history >= 3 ? m->dt_prev : d->dt, h, (float)n);
    glUniform1i(loc(prog, "u_history"), m->history);
    glUniform1i(loc(prog, "u_model_kind"), (GLint)p->model);
    glUniform4f(loc(prog, "u_grav"), grav[0], grav[1], grav[2], drag);
    glUniform4f(loc(prog, "u_wind"), p->wind[0], p->wind[1], p->wind[2], gust);
    /* Gusts travel along the wind, one object diameter per half period. */
    const furrt_asset_info *ai = &m->asset->info;
    float ext[3] = {ai->bounds_max[0] - ai->bounds_min[0], ai->bounds_max[1] - ai->bounds_min[1],
                    ai->bounds_max[2] - ai->bounds_min[2]};
    float diam = sqrtf(ext[0] * ext[0] + ext[1] * ext[1] + ext[2] * ext[2]) * scale;
    double phase0 = fmod(start * gust_hz, 1.0);
    float wl = sqrtf(p->wind[0] * p->wind[0] + p->wind[1] * p->wind[1] + p->wind[2] * p->wind[2]);
    float kw = wl > 0.0f && diam > 0.0f ? 0.5f / (diam * wl) : 0.0f;
    glUniform4f(loc(prog, "u_gust"), (float)phase0, h * gust_hz, 0.0f, 1.0f / L);
    glUniform3f(loc(prog, "u_gust_k"), kw * p->wind[0], kw * p->wind[1], kw * p->wind[2]);
    glUniform4f(loc(prog, "u_spring"), k, 2.0f * zeta * sqrtf(k), sinf(bend), L);
    glUniform4f(loc(prog, "u_report"), alpha[0], alpha[1], alpha[2], blend);
    glUniform3f(loc(prog, "u_origin"), model[12], model[13], model[14]);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    m->state = 1 - m->state;

    /* --- bookkeeping, restore --- */
    memcpy(m->rot[1], m->rot[0], sizeof rot);
    memcpy(m->rot[0], rot, sizeof rot);
    memcpy(m->omega_prev, omega, sizeof omega);
    m->dt_prev = d->dt;
    m->time += sim;
    m->steps++;
    m->last_substeps = n;
    glBindVertexArray(0);
    glUseProgram(0);
    for (int i = 7; i >= 0; i--)
        bind_tex(i, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, (GLuint)old_fbo);
    glViewport(old_vp[0], old_vp[1], old_vp[2], old_vp[3]);
    glEnable(GL_DEPTH_TEST);
    if (srgb)
        glEnable(GL_FRAMEBUFFER_SRGB);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_motion_step: %s in the motion passes", furrt__gl_error_name(e));
    return FURRT_OK;
}

void furrt_motion_get_info(const furrt_motion *m, furrt_motion_info *info)
{
    if (!info)
        return;
    memset(info, 0, sizeof *info);
    if (!m)
        return;
    info->resolution = m->res;
    info->dilate = m->dilate;
    info->steps = m->steps;
    info->last_substeps = m->last_substeps;
    info->time = m->time;
    info->hair_length = m->hair_length;
    info->stiffness = m->stiffness;
    info->damping = m->damping;
    info->bend_limit = m->bend_limit;
    info->curvature = m->curvature;
    info->deformed = m->deformed != 0 || m->skinned != 0;
}

furrt_result furrt_motion_read(furrt *rt, const furrt_motion *m, furrt_motion_channel channel,
                               float *out, size_t count, furrt_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
    if (!rt || !m || m->rt != rt || !out)
        return furrt__fail(rt ? &rt->logger : NULL, err, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_motion_read: needs a runtime, one of its motion states and out");
    if (count < 4ull * m->res * m->res)
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_read: out holds %zu floats, %u needed", count,
                           4u * m->res * m->res);
    GLuint tex;
    int prev = m->history >= 2 ? (m->ring + 2) % 3 : -1;
    switch (channel) {
    case FURRT_MOTION_POSITION: tex = m->tex[FURRT_MTEX_POS0 + m->ring]; break;
    case FURRT_MOTION_PREV_POSITION:
        if (prev < 0) {
            memset(out, 0, sizeof(float) * 4 * m->res * m->res);
            return FURRT_OK;
        }
        tex = m->tex[FURRT_MTEX_POS0 + prev];
        break;
    case FURRT_MOTION_BASIS_U: tex = m->tex[FURRT_MTEX_TU0 + m->basis]; break;
    case FURRT_MOTION_BASIS_V: tex = m->tex[FURRT_MTEX_TV0 + m->basis]; break;
    case FURRT_MOTION_PREV_BASIS_U:
    case FURRT_MOTION_PREV_BASIS_V:
        if (m->history < 2) {
            memset(out, 0, sizeof(float) * 4 * m->res * m->res);
            return FURRT_OK;
        }
        tex = m->tex[(channel == FURRT_MOTION_PREV_BASIS_U ? FURRT_MTEX_TU0 : FURRT_MTEX_TV0) +
                     1 - m->basis];
        break;
    case FURRT_MOTION_STATE: tex = m->tex[FURRT_MTEX_STATE0 + m->state]; break;
    case FURRT_MOTION_DISPLACEMENT: tex = m->tex[FURRT_MTEX_DISP]; break;
    default:
        return furrt__fail(&rt->logger, err, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_motion_read: unknown channel %d", (int)channel);
    }
    GLint old_fbo = 0, old_read = 0, old_pack = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &old_fbo);
    glGetIntegerv(GL_PACK_ALIGNMENT, &old_pack);
    glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &old_read);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m->fbo[FURRT_MFBO_RAW]);
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, (GLsizei)m->res, (GLsizei)m->res, GL_RGBA, GL_FLOAT, out);
    /* The raw target gets its own texture back for the next step. */
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           m->tex[FURRT_MTEX_RAW_POS], 0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, (GLuint)old_fbo);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, (GLuint)old_read);
    glPixelStorei(GL_PACK_ALIGNMENT, old_pack);
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_motion_read: %s while reading back", furrt__gl_error_name(e));
    return FURRT_OK;
}
