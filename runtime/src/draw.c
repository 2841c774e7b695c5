/* draw.c — one frame of fur: base mesh, fins (one multi-draw), shells (one instanced
 * draw). Parameters resolve to their defaults here; all per-draw values go to the GPU in
 * one uniform-buffer update, so the three draws change as little state as they can. */
#include "furrt_internal.h"

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

static void clamped(const furrt *rt, const char *what, double given, double used)
{
    furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_PARAM_CLAMPED,
               "furrt_draw: %s %g is out of range, using %g", what, given, used);
}

static float clampf_logged(const furrt *rt, const char *what, float v, float lo, float hi)
{
    return furrt__clampf(rt, "furrt_draw", what, v, lo, hi);
}

/* Projected diameter in pixels of the asset's bounding sphere, fur included. */
static float projected_size(const furrt_asset *a, mat4 model, mat4 view, mat4 proj, float length,
                            float viewport_h)
{
    const furrt_asset_info *in = &a->info;
    vec4 c = {0.5f * (in->bounds_min[0] + in->bounds_max[0]),
              0.5f * (in->bounds_min[1] + in->bounds_max[1]),
              0.5f * (in->bounds_min[2] + in->bounds_max[2]), 1.0f};
    vec3 ext = {in->bounds_max[0] - in->bounds_min[0], in->bounds_max[1] - in->bounds_min[1],
                in->bounds_max[2] - in->bounds_min[2]};
    float r = 0.5f * glm_vec3_norm(ext) + length;
    float s = 0.0f; /* the model's largest axis scale */
    for (int i = 0; i < 3; i++) {
        float l = glm_vec3_norm(model[i]);
        s = l > s ? l : s;
    }
    r *= s;
    vec4 w, e;
    glm_mat4_mulv(model, c, w);
    glm_mat4_mulv(view, w, e);
    float focal = proj[1][1] * 0.5f * viewport_h; /* pixels per unit at distance 1 */
    if (proj[3][3] == 1.0f)                       /* orthographic */
        return 2.0f * r * focal;
    float depth = -e[2];
    if (depth <= r) /* the camera is inside the sphere or it is behind: as large as it gets */
        return INFINITY;
    return 2.0f * r * focal / depth;
}

/* The clip distances of the shells that trace back per vertex (mesh_vs): 0 where the hairs
 * end, 1 (clumped) where the gaps between the clumps begin; both off when not on. */
static void shell_clips(int on, int variant)
{
    if (on)
        glEnable(GL_CLIP_DISTANCE0);
    else
        glDisable(GL_CLIP_DISTANCE0);
    if (on && (variant & FURRT_SHAPE_CLUMP))
        glEnable(GL_CLIP_DISTANCE1);
    else
        glDisable(GL_CLIP_DISTANCE1);
}

/* The shells, innermost first (instances are drawn in order, GL 3.3 core 10.5); returns the
 * draw calls. Shells that trace back per vertex (the lean per vertex, no motion) are clipped
 * (shell_clips). Split (groom.c): the part with the lean per vertex, then the rest, shell by
 * shell, so that every shell still lies over the one below it everywhere. */
static uint32_t draw_shells(const furrt *rt, const furrt_asset *a, int which, int variant,
                            int motion, GLsizei shells)
{
    int lean_vertex = (variant & FURRT_SHAPE_LEAN_VERTEX) != 0;
    int clip = lean_vertex && !motion;
    if (!lean_vertex || a->shell_split == 0) {
        glUseProgram(furrt__program(rt, which, variant));
        shell_clips(clip, variant);
        glDrawElementsInstanced(GL_TRIANGLES, (GLsizei)a->index_count, GL_UNSIGNED_INT, NULL,
                                shells);
        shell_clips(0, variant);
        return 1;
    }
    GLuint part[2] = {furrt__program(rt, which, variant),
                      furrt__program(rt, which, variant & ~FURRT_SHAPE_LEAN_VERTEX)};
    GLint first[2] = {glGetUniformLocation(part[0], "u_shell0"),
                      glGetUniformLocation(part[1], "u_shell0")};
    size_t split_at = 3 * (size_t)a->shell_split;
    GLsizei count[2] = {(GLsizei)split_at, (GLsizei)(a->index_count - split_at)};
    const void *offset[2] = {NULL, (const void *)(sizeof(uint32_t) * split_at)};
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, a->buffers[FURRT_BUF_SHELL_IDX]);
    for (GLsizei i = 0; i < shells; i++)
        for (int k = 0; k < 2; k++) {
            glUseProgram(part[k]);
            glUniform1i(first[k], (GLint)i);
            shell_clips(clip && k == 0, variant);
            glDrawElements(GL_TRIANGLES, count[k], GL_UNSIGNED_INT, offset[k]);
        } /* the last draw's clips were off */
    for (int k = 0; k < 2; k++) { /* the programs are shared with unsplit assets */
        glUseProgram(part[k]);
        glUniform1i(first[k], 0);
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, a->buffers[FURRT_BUF_IDX]);
    return 2 * (uint32_t)shells;
}

furrt_result furrt_draw(furrt *rt, const furrt_asset *a, const furrt_draw_desc *d,
                        furrt_draw_stats *stats)
{
    if (stats)
        memset(stats, 0, sizeof *stats);
    if (!rt || !a || !d || a->rt != rt)
        return furrt__fail(rt ? &rt->logger : NULL, NULL, FURRT_ERR_ARGUMENT,
                           FURRT_LOGID_ARGUMENT,
                           "furrt_draw: needs a runtime, one of its assets and a descriptor");
    if (furrt__all_zero(d->view, 16) || furrt__all_zero(d->proj, 16))
        return furrt__fail(&rt->logger, NULL, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_draw: view and proj are required");
    const furrt_motion *motion = d->motion;
    if (motion && (motion->rt != rt || motion->asset != a))
        return furrt__fail(&rt->logger, NULL, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_draw: the motion state was made for another asset");
    if (d->skin && (d->skin->rt != rt || d->skin->asset != a))
        return furrt__fail(&rt->logger, NULL, FURRT_ERR_ARGUMENT, FURRT_LOGID_ARGUMENT,
                           "furrt_draw: the skin was made for another asset");
    GLenum pending = furrt__gl_error();
    if (pending != GL_NO_ERROR)
        furrt__log(&rt->logger, FURRT_LOG_WARNING, FURRT_LOGID_GL_ERROR,
                   "furrt_draw: %s was pending before the call (not the runtime's)",
                   furrt__gl_error_name(pending));

    mat4 model, view, proj, view_proj, inv_view;
    if (furrt__all_zero(d->model, 16))
        glm_mat4_identity(model);
    else
        memcpy(model, d->model, sizeof model);
    memcpy(view, d->view, sizeof view);
    memcpy(proj, d->proj, sizeof proj);
    glm_mat4_mul(proj, view, view_proj);
    glm_mat4_inv(view, inv_view);

    /* --- parameters, defaults and ranges (furrt.h) --- */
    uint32_t shells = d->shell_count ? d->shell_count : FURRT_DEFAULT_SHELLS;
    if (shells > FURRT_MAX_SHELLS) {
        clamped(rt, "shell_count", shells, FURRT_MAX_SHELLS);
        shells = FURRT_MAX_SHELLS;
    }
    float length_scale = clampf_logged(rt, "length_scale", furrt__or_default(d->length_scale, 1.0f),
                                       0.0f, 1e6f);
    float length = a->info.hair_length * length_scale;
    float fade = clampf_logged(rt, "fin_fade", furrt__or_default(d->fin_fade, 3.0f), 1e-3f, 100.0f);
    float band = clampf_logged(rt, "fin_band", furrt__or_default(d->fin_band, 4.5f), 0.0f, 64.0f);
    float ambient = clampf_logged(rt, "ambient", furrt__or_default(d->ambient, 0.2f), 0.0f, 1e3f);
    float spec = clampf_logged(rt, "specular", furrt__or_default(d->specular, 0.3f), 0.0f, 1e3f);
    float spec_exp = clampf_logged(rt, "specular_exponent",
                                   furrt__or_default(d->specular_exponent, 48.0f), 1.0f, 4096.0f);
    float root_shade = clampf_logged(rt, "root_shade", furrt__or_default(d->root_shade, 0.4f), 0.0f,
                                     1.0f);
    vec3 light_dir = {0.4f, 0.8f, 0.45f};
    if (!furrt__all_zero(d->light_dir, 3))
        memcpy(light_dir, d->light_dir, sizeof light_dir);
    glm_vec3_normalize(light_dir);
    vec3 light_color = {1, 1, 1}, tint = {1, 1, 1};
    if (!furrt__all_zero(d->light_color, 3))
        memcpy(light_color, d->light_color, sizeof light_color);
    if (!furrt__all_zero(d->tint, 3))
        memcpy(tint, d->tint, sizeof tint);

    float size_px = 0.0f;
    if (d->lod.enabled) {
        float vh = (float)d->viewport_height;
        if (vh <= 0.0f) {
            GLint vp[4] = {0, 0, 0, 0};
            glGetIntegerv(GL_VIEWPORT, vp);
            vh = (float)vp[3];
        }
        size_px = projected_size(a, model, view, proj, length, vh);
        float full = d->lod.full_size_px > 0.0f ? d->lod.full_size_px : 256.0f;
        uint32_t lo = d->lod.min_shells ? d->lod.min_shells : 4;
        lo = lo < shells ? lo : shells;
        if (size_px < full) {
            uint32_t n = (uint32_t)ceilf((float)shells * size_px / full);
            shells = n < lo ? lo : n;
        }
    }

    /* --- the frame's uniform block --- */
    furrt_frame_ubo u;
    memset(&u, 0, sizeof u);
    memcpy(u.model, model, sizeof u.model);
    memcpy(u.view_proj, view_proj, sizeof u.view_proj);
    mat3 m3, nm;
    glm_mat4_pick3(model, m3);
    glm_mat3_inv(m3, nm);
    glm_mat3_transpose(nm);
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++)
            u.normal_matrix[4 * c + r] = nm[c][r];
    int ortho = proj[3][3] == 1.0f;
    u.eye[0] = inv_view[3][0];
    u.eye[1] = inv_view[3][1];
    u.eye[2] = inv_view[3][2];
    u.eye[3] = ortho ? 1.0f : 0.0f;
    vec3 back = {inv_view[2][0], inv_view[2][1], inv_view[2][2]}; /* eye +z, toward the viewer */
    glm_vec3_normalize(back);
    memcpy(u.view_dir, back, sizeof back);
    u.view_dir[3] = fade;
    memcpy(u.light_dir, light_dir, sizeof light_dir);
    u.light_dir[3] = ambient;
    memcpy(u.light_color, light_color, sizeof light_color);
    u.light_color[3] = spec;
    memcpy(u.tint, tint, sizeof tint);
    u.tint[3] = root_shade;
    u.spec[0] = spec_exp;
    u.spec[1] = d->specular_shift;
    u.spec[2] = a->info.taper;
    u.spec[3] = length;
    u.shells[0] = 1.0f / (float)shells;
    u.shells[1] = band * a->info.hair_radius;
    u.shells[3] = band;
    /* One quad per fin while the hairs stand straight: a fin point is then root + normal *
     * t * length, linear in t, so PARM.fin_segments quads make the same surface at
     * fin_segments times the vertex-shader runs (the fins' largest fixed cost on a software
     * GL). Bent hair is a curve: then the fins are strips of PARM.fin_segments quads. */
    /* The groom (FORMAT.md "The groomed hair"): its shape goes to the shaders in fur UV and
     * object units. Clumped or curled hair is a curve too; a lean alone is straight. With
     * motion, the groom's lean is the rest state the motion state bends the hair from. */
    int groomed = a->groomed;
    int variant = groomed ? a->shape_variant : 0; /* the clump and curl compiled in (shaders.c) */
    if (groomed) {
        const fur_shape *sh = &a->shape;
        u.gshape[0] = sh->clump_size * sh->uv_per_world;
        u.gshape[1] = sh->clump;
        u.gshape[2] = sh->curl;
        u.gshape[3] = sh->curl_radius;
        memcpy(&u.gmisc[0], &a->seed, sizeof(float));
        /* Without clumps, the curl's phase changes from cell to cell of 4 hair radii. */
        u.gmisc[1] = (sh->clump_size > 0.0f ? sh->clump_size : 4.0f * a->info.hair_radius) *
                     sh->uv_per_world;
    }
    u.gmisc[2] = (float)(a->hair_levels > 0 ? a->hair_levels - 1 : 0);
    int curved = motion || (groomed && ((a->shape.clump_size > 0.0f && a->shape.clump > 0.0f) ||
                                        a->shape.curl > 0.0f));
    u.shells[2] = curved ? (float)a->info.fin_segments : 1.0f;
    if (motion) {
        /* The hair length in world units: the model's scale times the drawn length. */
        u.motion[0] = cbrtf(fabsf(glm_mat3_det(m3))) * length;
        u.motion[1] = motion->curvature > 0.0f ? motion->curvature : 2.0f;
    }
    /* Deformed vertices (a skin's, or the motion state's own): the fins recompute their faces'
     * normals from them (fin_vs). */
    const furrt_vertices *dv = furrt__deformed(d->skin, motion);
    int deformed = dv != NULL;
    u.motion[2] = deformed ? 1.0f : 0.0f;
    uint32_t segments = d->strand_segments ? d->strand_segments : 8u;
    segments = segments > 64u ? 64u : segments;
    if (d->strands) {
        float vh = (float)d->viewport_height;
        if (vh <= 0.0f) {
            GLint vp[4] = {0, 0, 0, 0};
            glGetIntegerv(GL_VIEWPORT, vp);
            vh = (float)vp[3];
        }
        u.strand[0] = (float)segments;
        u.strand[1] = a->info.hair_radius;
        u.strand[2] = 2.0f / (fabsf(proj[1][1]) * (vh > 0.0f ? vh : 1.0f));
        u.strand[3] = cbrtf(fabsf(glm_mat3_det(m3)));
    }
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, rt->ubo);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof u, &u);

    static const GLenum units[FURRT_ASSET_TEXTURES][2] = {
        [FURRT_TEX_HAIR] = {FURRT_UNIT_HAIR, GL_TEXTURE_2D},
        [FURRT_TEX_BASE] = {FURRT_UNIT_BASE, GL_TEXTURE_2D},
        [FURRT_TEX_POS] = {FURRT_UNIT_POS, GL_TEXTURE_BUFFER},
        [FURRT_TEX_NRM] = {FURRT_UNIT_NRM, GL_TEXTURE_BUFFER},
        [FURRT_TEX_TAN] = {FURRT_UNIT_TAN, GL_TEXTURE_BUFFER},
        [FURRT_TEX_FINU] = {FURRT_UNIT_FINU, GL_TEXTURE_BUFFER},
        [FURRT_TEX_FINF] = {FURRT_UNIT_FINF, GL_TEXTURE_BUFFER},
        [FURRT_TEX_TIDX] = {FURRT_UNIT_TIDX, GL_TEXTURE_BUFFER},
    };
    int strands = d->strands && a->strand_count > 0 && length > 0.0f;
    int fins = !strands && !d->disable_fins && a->info.fin_count > 0 && length > 0.0f;
    int shells_on = !strands && !d->disable_shells && length > 0.0f;
    /* The buffer textures feed only the fins and strands; the triangles only deformed fins
     * and strands. */
    int ntex = strands ? FURRT_TEX_TIDX + 1
               : !fins ? FURRT_TEX_BASE + 1
               : deformed ? FURRT_TEX_TIDX + 1 : FURRT_TEX_TIDX;
    for (int i = 0; i < ntex; i++) {
        GLuint tex = a->textures[i];
        if (deformed && i == FURRT_TEX_POS)
            tex = dv->tex_pos;
        if (deformed && i == FURRT_TEX_NRM)
            tex = dv->tex_nrm;
        if (deformed && i == FURRT_TEX_TAN && dv->tex_tan)
            tex = dv->tex_tan;
        glActiveTexture(GL_TEXTURE0 + units[i][0]);
        glBindTexture(units[i][1], tex);
    }
    if (fins) {
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_ROOT);
        glBindTexture(GL_TEXTURE_2D, a->textures[FURRT_TEX_ROOT]);
    }
    if (groomed) {
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_GROOM);
        glBindTexture(GL_TEXTURE_2D, a->textures[FURRT_TEX_GROOM]);
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_DUV);
        glBindTexture(GL_TEXTURE_BUFFER, a->textures[FURRT_TEX_DUV]);
    }
    if (motion && groomed) {
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_MTU);
        glBindTexture(GL_TEXTURE_2D, motion->tex[FURRT_MTEX_TU0 + motion->basis]);
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_MTV);
        glBindTexture(GL_TEXTURE_2D, motion->tex[FURRT_MTEX_TV0 + motion->basis]);
    }
    if (motion) {
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_MSTATE);
        glBindTexture(GL_TEXTURE_2D, motion->tex[FURRT_MTEX_STATE0 + motion->state]);
        glActiveTexture(GL_TEXTURE0 + FURRT_UNIT_MDISP);
        glBindTexture(GL_TEXTURE_2D, motion->tex[FURRT_MTEX_DISP]);
    }
    glActiveTexture(GL_TEXTURE0);
    GLuint mesh_vao = deformed ? dv->vao : a->vaos[FURRT_VAO_MESH];

    uint32_t calls = 0;
    shell_clips(0, 0); /* none of its other draws writes a clip distance */
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glBindVertexArray(mesh_vao);
    if (!d->disable_base) {
        glUseProgram(rt->programs[FURRT_PROG_BASE]);
        glDrawElements(GL_TRIANGLES, (GLsizei)a->index_count, GL_UNSIGNED_INT, NULL);
        calls++;
    }
    if (shells_on || fins || strands) {
        if (d->alpha_to_coverage) {
            glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
        } else {
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE,
                                GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
        }
    }
    /* Fins before shells: drawn after, blended over shells that write no depth, a fin
     * painted its hairs over the shell hairs in front of it, a lighter sheet with an edge
     * where its weight ends. Drawn first, it shows only through the shells' gaps. */
    uint32_t fins_drawn = 0;
    if (fins) {
        GLsizei per_fin = (GLsizei)(2 * u.shells[2] + 4);
        uint32_t runs = 0;
        if (deformed) {
            /* The cluster bounds describe the rest pose: the vertex shader alone culls. */
            a->run_first[0] = 0;
            a->run_count[0] = (GLsizei)a->info.fin_count * per_fin;
            runs = 1;
            fins_drawn = a->info.fin_count;
        } else {
            fins_drawn = furrt__select_fins(a, u.model, u.eye, u.view_dir, ortho, fade,
                                            per_fin, &runs);
        }
        if (runs > 0) {
            glDisable(GL_CULL_FACE); /* a fin is seen from both sides */
            glBindVertexArray(a->vaos[FURRT_VAO_FINS]);
            glUseProgram(furrt__program(rt, motion ? (groomed ? FURRT_PROG_FIN_MOTION_GROOM
                                                             : FURRT_PROG_FIN_MOTION)
                                                  : groomed ? FURRT_PROG_FIN_GROOM
                                                            : FURRT_PROG_FIN, variant));
            glMultiDrawArrays(GL_TRIANGLE_STRIP, a->run_first, a->run_count, (GLsizei)runs);
            glEnable(GL_CULL_FACE);
            glBindVertexArray(mesh_vao);
            calls++;
        }
    }

    if (shells_on)
        calls += draw_shells(rt, a, motion ? (groomed ? FURRT_PROG_SHELL_MOTION_GROOM
                                                      : FURRT_PROG_SHELL_MOTION)
                                           : groomed ? FURRT_PROG_SHELL_GROOM : FURRT_PROG_SHELL,
                             variant, motion != NULL, (GLsizei)shells);
    if (strands) {
        glDisable(GL_CULL_FACE); /* a ribbon is seen from both sides */
        glBindVertexArray(a->strand_vao);
        glUseProgram(furrt__program(rt, motion ? (groomed ? FURRT_PROG_STRANDS_MOTION_GROOM
                                                         : FURRT_PROG_STRANDS_MOTION)
                                              : groomed ? FURRT_PROG_STRANDS_GROOM
                                                        : FURRT_PROG_STRANDS, variant));
        glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, (GLsizei)(2 * segments + 2),
                              (GLsizei)a->strand_count);
        calls++;
    }
    /* Leave the state furrt.h promises. */
    glUseProgram(0);
    glBindVertexArray(0);
    glDisable(GL_BLEND);
    glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);

    if (stats) {
        stats->shells = shells_on ? shells : 0;
        stats->fins = fins_drawn;
        stats->draw_calls = calls;
        stats->projected_size_px = size_px;
    }
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, NULL, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt_draw: %s while drawing", furrt__gl_error_name(e));
    return FURRT_OK;
}
