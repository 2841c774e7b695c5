/* shaders.c — the built-in GLSL 3.30 programs: base mesh, shells, fins. Compiled once per
 * runtime (furrt_create); shaders are deleted as soon as their program links. */
#include "furrt_internal.h"

#include <stdio.h>
#include <string.h>

/* Shared by every stage: the per-draw uniform block (furrt_frame_ubo) and the view vector. */
static const char common_src[] =
    "#version 330 core\n"
    "layout(std140) uniform FurFrame {\n"
    "    mat4 u_model;\n"
    "    mat4 u_view_proj;\n"
    "    mat4 u_normal_matrix;\n"
    "    vec4 u_eye;         /* xyz eye (world), w 1: orthographic */\n"
    "    vec4 u_view_dir;    /* xyz toward the viewer (orthographic), w fin fade width */\n"
    "    vec4 u_light_dir;   /* xyz toward the light, w ambient */\n"
    "    vec4 u_light_color; /* rgb, w specular strength */\n"
    "    vec4 u_tint;        /* rgb, w root shade */\n"
    "    vec4 u_spec;        /* x exponent, y shift, z taper, w hair length */\n"
    "    vec4 u_shells;      /* x 1/N, y fin band half width, z fin segments, w band in radii */\n"
    "};\n"
    "vec3 fur_view_vec(vec3 wpos) {\n"
    "    return u_eye.w > 0.5 ? u_view_dir.xyz : normalize(u_eye.xyz - wpos);\n"
    "}\n";

/* Fragment stages: hair direction and Kajiya-Kay shading (the formulas of furrt.h). */
static const char shade_src[] =
    "/* The hair's direction: straight up the normal today. The motion texture bends it\n"
    " * here (and back-traces the root UV) when it arrives. */\n"
    "vec3 fur_hair_dir(vec3 n, vec3 tg) { return n; }\n"
    "/* The light at a point, split so that colour = depth * (base * tint * diffuse + spec):\n"
    " * fins evaluate it per vertex, shells and the base mesh per fragment. */\n"
    "void fur_light(vec3 n, vec3 tg, vec3 wpos, out vec3 lit, out vec3 spec) {\n"
    "    vec3 N = normalize(n);\n"
    "    vec3 T = fur_hair_dir(N, tg);\n"
    "    vec3 L = u_light_dir.xyz;\n"
    "    vec3 V = fur_view_vec(wpos);\n"
    "    float tl = dot(T, L);\n"
    "    float diffuse = sqrt(max(1.0 - tl * tl, 0.0));\n"
    "    vec3 Ts = normalize(T + u_spec.y * tg);\n"
    "    vec3 H = normalize(L + V);\n"
    "    float th = dot(Ts, H);\n"
    "    float specular = pow(max(1.0 - th * th, 0.0), 0.5 * u_spec.x);\n"
    "    float shadow = clamp(0.5 + 2.0 * dot(N, L), 0.0, 1.0);\n"
    "    vec3 light = u_light_color.rgb;\n"
    "    lit = u_tint.rgb * (u_light_dir.w + light * diffuse * shadow);\n"
    "    spec = light * (u_light_color.w * specular * shadow);\n"
    "}\n"
    "vec3 fur_shade(vec3 base, vec3 n, vec3 tg, vec3 wpos, float h) {\n"
    "    vec3 lit, spec;\n"
    "    fur_light(n, tg, wpos, lit, spec);\n"
    "    return mix(u_tint.w, 1.0, h) * (base * lit + spec);\n"
    "}\n";

/* Base mesh (FUR_BASE) and shells: one vertex shader. Shell i = gl_InstanceID. */
static const char mesh_vs[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec4 a_tan;\n"
    "layout(location = 3) in vec2 a_uv;\n"
    "out vec2 v_uv;\n"
    "out vec3 v_n;\n"
    "out vec3 v_tg;\n"
    "out vec3 v_wpos;\n"
    "flat out float v_h;\n"
    "void main() {\n"
    "#ifdef FUR_BASE\n"
    "    float h = 0.0;\n"
    "#else\n"
    "    float h = float(gl_InstanceID + 1) * u_shells.x;\n"
    "#endif\n"
    "    vec4 w = u_model * vec4(a_pos + a_nrm * (h * u_spec.w), 1.0);\n"
    "    v_wpos = w.xyz;\n"
    "    v_n = mat3(u_normal_matrix) * a_nrm;\n"
    "    v_tg = mat3(u_model) * a_tan.xyz;\n"
    "    v_uv = a_uv;\n"
    "    v_h = h;\n"
    "    gl_Position = u_view_proj * w;\n"
    "}\n";

/* What the mesh vertex shader hands the base and shell fragment shaders. */
#define MESH_FS_INTERFACE \
    "uniform sampler2D u_base;\n" \
    "in vec2 v_uv;\n" \
    "in vec3 v_n;\n" \
    "in vec3 v_tg;\n" \
    "in vec3 v_wpos;\n" \
    "flat in float v_h;\n" \
    "out vec4 o_color;\n"

static const char base_fs[] =
    MESH_FS_INTERFACE
    "void main() {\n"
    "    vec3 base = texture(u_base, v_uv).rgb;\n"
    "    o_color = vec4(fur_shade(base, v_n, v_tg, v_wpos, 0.0), 1.0);\n"
    "}\n";

/* A shell fragment lives where a hair at least h tall stands (R) and its cross-section,
 * tapered toward the tip, covers the fragment (G: distance to the hair's axis / radius;
 * FORMAT.md "HAIR"). Both edges are anti-aliased over one pixel's change of R and G: G's
 * edge is the round one; R's contour is the edge where empty texels hold G = 0. */
static const char shell_fs[] =
    "uniform sampler2D u_hair;\n"
    MESH_FS_INTERFACE
    "void main() {\n"
    "    vec2 hg = texture(u_hair, v_uv).rg;\n"
    "    vec2 fw = max(fwidth(hg), vec2(1.0 / 255.0, 1.0 / 64.0));\n"
    "    float keep = 1.0 - u_spec.z * v_h / max(hg.r, 1.0 / 255.0);\n"
    "    float a = min(clamp((keep - hg.g) / fw.y + 0.5, 0.0, 1.0),\n"
    "                  clamp((hg.r - v_h) / fw.x + 0.5, 0.0, 1.0));\n"
    "    if (hg.r <= 0.0 || a <= 0.0) discard;\n"
    "    vec3 base = texture(u_base, v_uv).rgb;\n"
    "    o_color = vec4(fur_shade(base, v_n, v_tg, v_wpos, v_h), a);\n"
    "}\n";

/* Fins: one triangle strip for all of them, 2S + 4 vertices per fin (the S-quad strip plus
 * one repeated vertex at each end, so that the triangles joining two fins have no area).
 * gl_VertexID gives the fin and the corner. Fins whose edge faces the viewer get weight 0
 * and collapse to one point outside the clip volume: no fragments. */
#define FURRT_STR_(x) #x
#define FURRT_STR(x) FURRT_STR_(x)
static const char fin_vs[] =
    "#define FURRT_FIN_MIN_DIHEDRAL " FURRT_STR(FURRT_FIN_MIN_DIHEDRAL) "\n"
    "uniform usamplerBuffer u_finu; /* per fin: edge, va, vb, flags */\n"
    "uniform samplerBuffer u_finf;  /* per fin, texels 1..3: n0|length, n1|-, uva|uvb */\n"
    "uniform samplerBuffer u_pos;\n"
    "uniform samplerBuffer u_nrm;\n"
    "uniform samplerBuffer u_tan;\n"
    "out vec2 v_st;\n"
    "flat out vec4 v_uvab;\n"
    "flat out vec2 v_band;\n"
    "flat out float v_weight;\n"
    "out vec3 v_lit;\n"
    "out vec3 v_spec;\n"
    "vec3 fetch3(samplerBuffer b, uint v) {\n"
    "    int i = int(v) * 3;\n"
    "    return vec3(texelFetch(b, i).r, texelFetch(b, i + 1).r, texelFetch(b, i + 2).r);\n"
    "}\n"
    "void main() {\n"
    "    int segments = int(u_shells.z);\n"
    "    int per_fin = 2 * segments + 4;\n"
    "    int fin = gl_VertexID / per_fin;\n"
    "    int corner = clamp(gl_VertexID - fin * per_fin - 1, 0, 2 * segments + 1);\n"
    "    int seg = corner >> 1;\n"
    "    int side = corner & 1;\n"
    "    uvec4 rec = texelFetch(u_finu, 4 * fin);\n"
    "    vec4 n0 = texelFetch(u_finf, 4 * fin + 1);\n"
    "    vec4 n1 = texelFetch(u_finf, 4 * fin + 2);\n"
    "    vec4 uvab = texelFetch(u_finf, 4 * fin + 3);\n"
    "    vec3 pa = fetch3(u_pos, rec.y);\n"
    "    vec3 pb = fetch3(u_pos, rec.z);\n"
    "    vec3 mid = (u_model * vec4(0.5 * (pa + pb), 1.0)).xyz;\n"
    "    vec3 V = fur_view_vec(mid);\n"
    "    /* How far the silhouette is from this edge, in edges: c0, c1 are the two faces'\n"
    "     * normals against the view; they change sign across the silhouette, so\n"
    "     * sil = |c0 + c1| / |c0 - c1| is below 1 exactly on a silhouette edge, and grows by\n"
    "     * about 2 per edge away from it. An edge seen end-on (c0 = c1) gets no fin: its\n"
    "     * hairs would be a streak. The fin fades out as sil goes from fade/2 to fade. */\n"
    "    float c0 = dot(normalize(mat3(u_normal_matrix) * n0.xyz), V);\n"
    "    float c1 = dot(normalize(mat3(u_normal_matrix) * n1.xyz), V);\n"
    "    float sil = abs(c0 + c1) / max(abs(c0 - c1), FURRT_FIN_MIN_DIHEDRAL);\n"
    "    float weight = 1.0 - smoothstep(0.5 * u_view_dir.w, u_view_dir.w, sil);\n"
    "    v_uvab = uvab;\n"
    "    v_weight = weight;\n"
    "    if (weight <= 0.0) {\n"
    "        v_st = vec2(0.0);\n"
    "        v_band = vec2(0.0); v_lit = vec3(0.0); v_spec = vec3(0.0);\n"
    "        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);\n"
    "        return;\n"
    "    }\n"
    "    uint vi = side == 0 ? rec.y : rec.z;\n"
    "    vec3 n = fetch3(u_nrm, vi);\n"
    "    float t = float(seg) / float(segments);\n"
    "    vec4 w = u_model * vec4((side == 0 ? pa : pb) + n * (t * u_spec.w), 1.0);\n"
    "    vec3 wn = mat3(u_normal_matrix) * n;\n"
    "    vec3 wt = mat3(u_model) * texelFetch(u_tan, int(vi)).xyz;\n"
    "    v_st = vec2(float(side), t);\n"
    "    /* The light per vertex: along the fin only the normal (between the edge's two\n"
    "     * vertices) and the view change, slowly; the fragment adds root colour and depth. */\n"
    "    fur_light(wn, wt, w.xyz, v_lit, v_spec);\n"
    "    /* The band runs across the edge in UV; its UV width follows the edge's UV per world\n"
    "     * unit (a conformal-UV estimate): rot90(uvb - uva) * band / length. */\n"
    "    vec2 e = uvab.zw - uvab.xy;\n"
    "    v_band = vec2(-e.y, e.x) * (u_shells.y / max(n0.w, 1e-20));\n"
    "    gl_Position = u_view_proj * w;\n"
    "}\n";

/* A fin fragment at (s along the edge, h up the hair) samples the hair-height texture across
 * the band: the hairs standing there, projected onto the fin, with the same height and taper
 * test as the shells. Colour comes from the base texture at the root of the hair it shows. */
static const char fin_fs[] =
    "#define FUR_BAND_SAMPLES 4\n"
    "uniform sampler2D u_hair;\n"
    "uniform sampler2D u_base;\n"
    "in vec2 v_st;\n"
    "flat in vec4 v_uvab;\n"
    "flat in vec2 v_band;\n"
    "flat in float v_weight;\n"
    "in vec3 v_lit;\n"
    "in vec3 v_spec;\n"
    "out vec4 o_color;\n"
    "void main() {\n"
    "    vec2 uv0 = mix(v_uvab.xy, v_uvab.zw, v_st.x);\n"
    "    /* One level of detail for all band samples, from the edge's UV footprint, rounded\n"
    "     * to a whole level: each sample then reads one mip level, not two (a quarter of\n"
    "     * the fin's cost on llvmpipe), and a fin spans too few pixels for the switch between\n"
    "     * levels to show. */\n"
    "    vec2 ts = vec2(textureSize(u_hair, 0));\n"
    "    vec2 gx = dFdx(uv0) * ts, gy = dFdy(uv0) * ts;\n"
    "    float lod = floor(max(0.5 * log2(max(dot(gx, gx), dot(gy, gy))), 0.0) + 0.5);\n"
    "    float h = v_st.y;\n"
    "    float fh = max(fwidth(h), 1.0 / 255.0);\n"
    "    /* A sample lies up to half a spacing (band/N radii) across from the axis of the hair\n"
    "     * it hits, so its G overstates the distance along the fin; take off the mean square\n"
    "     * of that offset, (band/N)^2 / 3, so that hairs keep their width on the fin. */\n"
    "    float off = u_shells.w / float(FUR_BAND_SAMPLES);\n"
    "    float off2 = off * off / 3.0;\n"
    "    float best = 0.0;\n"
    "    vec2 best_uv = uv0;\n"
    "    for (int k = 0; k < FUR_BAND_SAMPLES; k++) {\n"
    "        float d = (float(k) + 0.5) * (2.0 / float(FUR_BAND_SAMPLES)) - 1.0;\n"
    "        vec2 uv = uv0 + v_band * d;\n"
    "        vec2 hg = textureLod(u_hair, uv, lod).rg;\n"
    "        if (hg.r > 0.0) {\n"
    "            float keep = 1.0 - u_spec.z * h / hg.r;\n"
    "            float g = sqrt(max(hg.g * hg.g - off2, 0.0));\n"
    "            float a = min(clamp((keep - g) * 4.0 + 0.5, 0.0, 1.0),\n"
    "                          clamp((hg.r - h) / fh + 0.5, 0.0, 1.0));\n"
    "            if (a > best) { best = a; best_uv = uv; }\n"
    "            if (best >= 1.0) break;\n"
    "        }\n"
    "    }\n"
    "    /* The roots stand where the base mesh and the dense grazing shells already are: a\n"
    "     * fin fades in over its lowest quarter, so it leaves no line along the silhouette. */\n"
    "    float alpha = best * v_weight * smoothstep(0.0, 0.25, h);\n"
    "    if (alpha <= 0.0) discard;\n"
    "    vec3 base = textureLod(u_base, best_uv, lod).rgb;\n"
    "    o_color = vec4(mix(u_tint.w, 1.0, h) * (base * v_lit + v_spec), alpha);\n"
    "}\n";

static const char *const program_names[FURRT_PROG_COUNT] = {"base", "shell", "fin"};

static GLuint compile(furrt *rt, furrt_error *err, GLenum stage, const char *program,
                      const char *define, const char *body, int with_shading)
{
    const char *parts[4] = {common_src, define, with_shading ? shade_src : "", body};
    GLuint s = glCreateShader(stage);
    if (!s)
        return 0;
    glShaderSource(s, 4, parts, NULL);
    glCompileShader(s);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char info[768] = "";
        glGetShaderInfoLog(s, sizeof info, NULL, info);
        furrt__fail(&rt->logger, err, FURRT_ERR_SHADER, FURRT_LOGID_SHADER_COMPILE,
                    "furrt: the %s program's %s shader does not compile: %s", program,
                    stage == GL_VERTEX_SHADER ? "vertex" : "fragment", info);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

static furrt_result link(furrt *rt, furrt_error *err, int which, const char *vs_define,
                         const char *vs, const char *fs)
{
    const char *name = program_names[which];
    /* The fin vertex shader lights its vertices (fin_vs). */
    GLuint v = compile(rt, err, GL_VERTEX_SHADER, name, vs_define, vs, which == FURRT_PROG_FIN);
    if (!v)
        return FURRT_ERR_SHADER;
    GLuint f = compile(rt, err, GL_FRAGMENT_SHADER, name, "", fs, 1);
    if (!f) {
        glDeleteShader(v);
        return FURRT_ERR_SHADER;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    /* A linked program keeps its code: the shader objects can go now. */
    glDetachShader(p, v);
    glDetachShader(p, f);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = GL_FALSE;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char info[768] = "";
        glGetProgramInfoLog(p, sizeof info, NULL, info);
        glDeleteProgram(p);
        return furrt__fail(&rt->logger, err, FURRT_ERR_SHADER, FURRT_LOGID_PROGRAM_LINK,
                           "furrt: the %s program does not link: %s", name, info);
    }
    GLuint block = glGetUniformBlockIndex(p, "FurFrame");
    if (block != GL_INVALID_INDEX)
        glUniformBlockBinding(p, block, 0);
    static const struct { const char *name; GLint unit; } samplers[] = {
        {"u_hair", FURRT_UNIT_HAIR}, {"u_base", FURRT_UNIT_BASE}, {"u_pos", FURRT_UNIT_POS},
        {"u_nrm", FURRT_UNIT_NRM},   {"u_tan", FURRT_UNIT_TAN},   {"u_finu", FURRT_UNIT_FINU},
        {"u_finf", FURRT_UNIT_FINF},
    };
    glUseProgram(p);
    for (size_t i = 0; i < sizeof samplers / sizeof samplers[0]; i++) {
        GLint loc = glGetUniformLocation(p, samplers[i].name);
        if (loc >= 0)
            glUniform1i(loc, samplers[i].unit);
    }
    glUseProgram(0);
    rt->programs[which] = p;
    return FURRT_OK;
}

furrt_result furrt__build_programs(furrt *rt, furrt_error *err)
{
    furrt_result r = link(rt, err, FURRT_PROG_BASE, "#define FUR_BASE 1\n", mesh_vs, base_fs);
    if (r == FURRT_OK)
        r = link(rt, err, FURRT_PROG_SHELL, "", mesh_vs, shell_fs);
    if (r == FURRT_OK)
        r = link(rt, err, FURRT_PROG_FIN, "", fin_vs, fin_fs);
    if (r == FURRT_OK) {
        GLenum e = furrt__gl_error();
        if (e != GL_NO_ERROR)
            r = furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                            "furrt_create: %s while building the shaders",
                            furrt__gl_error_name(e));
    }
    return r;
}

void furrt__delete_programs(furrt *rt)
{
    for (int i = 0; i < FURRT_PROG_COUNT; i++) {
        if (rt->programs[i])
            glDeleteProgram(rt->programs[i]);
        rt->programs[i] = 0;
    }
}
