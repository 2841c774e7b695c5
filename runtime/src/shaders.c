/* shaders.c — the built-in GLSL 3.30 programs: base mesh, shells, fins. Compiled once per
 * runtime (furrt_create); the groomed programs' clump and curl variants when an asset first
 * needs them (furrt_asset_load), kept per runtime; shaders are deleted as soon as their
 * program links. */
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
    "    vec4 u_motion;      /* x hair length (world), y curvature exponent k, z 1: deformed */\n"
    "    vec4 u_gshape;      /* groomed: x clump cell (UV), y clump, z curl, w curl radius */\n"
    "    vec4 u_gmisc;       /* groomed: x seed (bits), y clump or curl phase cell (UV); z HAIR's\n"
    "                         * last level */\n"
    "    vec4 u_strand;      /* strands: x segments, y hair radius, z pixel at w 1, w scale */\n"
    "};\n"
    "vec3 fur_view_vec(vec3 wpos) {\n"
    "    return u_eye.w > 0.5 ? u_view_dir.xyz : normalize(u_eye.xyz - wpos);\n"
    "}\n";

/* Fragment stages: hair direction and Kajiya-Kay shading (the formulas of furrt.h). */
static const char shade_src[] =
    "#ifdef FUR_MOTION\n"
    "uniform sampler2D u_mstate; /* a, b: tip displacement in the dP/du, dP/dv basis, per L */\n"
    "uniform sampler2D u_mdisp;  /* s = d / L, world */\n"
    "/* The bent hair p(t) = root + L (c t N + t^k s), c = sqrt(1 - |s|^2) (furrt.h): its\n"
    " * direction at parameter t. */\n"
    "vec3 fur_bent_dir(vec3 N, vec3 s, float c, float t) {\n"
    "    float k = u_motion.y;\n"
    "    return normalize(c * N + s * (k * pow(max(t, 1e-3), k - 1.0)));\n"
    "}\n"
    "#endif\n"
    "/* The light at a point along a hair of direction T (the normal N when it stands\n"
    " * straight), split so that colour = depth * (base * tint * diffuse + spec): fins\n"
    " * evaluate it per vertex, shells and the base mesh per fragment. */\n"
    "void fur_light(vec3 n, vec3 T, vec3 tg, vec3 wpos, out vec3 lit, out vec3 spec) {\n"
    "    vec3 N = normalize(n);\n"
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
    "vec3 fur_shade(vec3 base, vec3 n, vec3 T, vec3 tg, vec3 wpos, float h) {\n"
    "    vec3 lit, spec;\n"
    "    fur_light(n, T, tg, wpos, lit, spec);\n"
    "    return mix(u_tint.w, 1.0, h) * (base * lit + spec);\n"
    "}\n";

/* Base mesh (FUR_BASE) and shells: one vertex shader. Shell i = u_shell0 + gl_InstanceID. */
static const char mesh_vs[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec4 a_tan;\n"
    "layout(location = 3) in vec2 a_uv;\n"
    "#ifdef FUR_GROOM\n"
    "layout(location = 6) in vec4 a_duv; /* the UV offsets of the unit T and B (groom.c) */\n"
    "out vec4 v_duv;\n"
    "out float v_tw; /* the tangent's handedness */\n"
    "#ifdef FUR_LEAN_VERTEX\n"
    "layout(location = 7) in vec2 a_lean; /* the lean at the vertex (groom.c) */\n"
    "out vec2 v_lean;\n"
    "#endif\n"
    "#ifdef FUR_TRACE_VERTEX\n"
    "out vec2 v_q;    /* the root the lean traces back to from this shell (fur UV) */\n"
    "out float v_t;   /* the hair's parameter there, arc / L */\n"
    "out vec3 v_hair; /* the hair's direction (world) */\n"
    "#ifdef FUR_CURL\n"
    "out vec4 v_curl; /* the curl's basis there (fur_curl_uv) */\n"
    "#endif\n"
    "#ifdef FUR_CLUMP_VERTEX\n"
    "flat out vec4 v_cc; /* fur_clump_vertex */\n"
    "flat out vec4 v_cp;\n"
    "out float v_sd;\n"
    "#endif\n"
    "#endif\n"
    "#endif\n"
    "out vec2 v_uv;\n"
    "out vec3 v_n;\n"
    "out vec3 v_tg;\n"
    "out vec3 v_wpos;\n"
    "flat out float v_h;\n"
    "uniform int u_shell0; /* the draw's first shell: 0 but where draw.c draws them one by one */\n"
    "/* the same position from every variant: a split shell's two parts share vertices (draw.c) */\n"
    "invariant gl_Position;\n"
    "void main() {\n"
    "#ifdef FUR_GROOM\n"
    "    v_duv = a_duv;\n"
    "    v_tw = a_tan.w;\n"
    "#ifdef FUR_LEAN_VERTEX\n"
    "    v_lean = a_lean;\n"
    "#endif\n"
    "#endif\n"
    "#ifdef FUR_BASE\n"
    "    float h = 0.0;\n"
    "#else\n"
    "    float h = float(gl_InstanceID + u_shell0 + 1) * u_shells.x;\n"
    "#endif\n"
    "    vec4 w = u_model * vec4(a_pos + a_nrm * (h * u_spec.w), 1.0);\n"
    "    v_wpos = w.xyz;\n"
    "    v_n = mat3(u_normal_matrix) * a_nrm;\n"
    "    v_tg = mat3(u_model) * a_tan.xyz;\n"
    "    v_uv = a_uv;\n"
    "    v_h = h;\n"
    "#ifdef FUR_TRACE_VERTEX\n"
    "    /* The shells' back-trace along the lean (shell_fs) at the vertex: the lean is linear\n"
    "     * over the triangles this variant draws (groom.c), and so, to well under a texel, are\n"
    "     * the root and the curl's basis made from it; the fragments interpolate them. */\n"
    "    {\n"
    "        vec2 g = a_lean;\n"
    "        float ct = sqrt(max(1.0 - dot(g, g), 1e-4));\n"
    "        float L = u_spec.w, arc = h * L / ct;\n"
    "        mat2 J = mat2(a_duv.xy, a_duv.zw);\n"
    "        v_q = a_uv - J * (arc * g);\n"
    "        v_t = arc / L;\n"
    "        /* Past its end (t > 1: a hair leaning at theta reaches cos(theta) L high) no hair\n"
    "         * is: the shell is clipped there (draw.c), triangles dropped or cut before they\n"
    "         * are set up, not discarded fragment by fragment. */\n"
    "        gl_ClipDistance[0] = 1.0 - v_t;\n"
    "        v_hair = fur_lean_dir(g, ct, normalize(v_n), v_tg, a_tan.w);\n"
    "#ifdef FUR_CURL\n"
    "        mat2 cb = fur_curl_uv(J, g, ct, arc, L);\n"
    "        v_curl = vec4(cb[0], cb[1]);\n"
    "#endif\n"
    "#ifdef FUR_CLUMP_VERTEX\n"
    "        fur_clump_vertex(v_q, v_t, v_cc, v_cp, v_sd);\n"
    "        /* and where it reaches out of its clump's pulled region: the gaps between the\n"
    "         * clumps (fur_unshape_pair's sd < 0), clipped the same way */\n"
    "        gl_ClipDistance[1] = v_sd;\n"
    "#endif\n"
    "    }\n"
    "#endif\n"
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
    "    o_color = vec4(fur_shade(base, v_n, normalize(v_n), v_tg, v_wpos, 0.0), 1.0);\n"
    "}\n";

/* A shell fragment lives where a hair reaching at least parameter t (R) stands and its
 * cross-section, tapered toward the tip, covers the fragment (G: distance to the hair's axis
 * / radius; FORMAT.md "HAIR"). Both edges are anti-aliased over one pixel's change of R and
 * G: G's edge is the round one; R's contour is the edge where empty texels hold G = 0.
 * Straight hair: t = h and the hair stands at the fragment's own UV. With motion (furrt.h):
 * the bent hair rises to c of its length, so the shell at height h meets it at t = h / c,
 * and its root lies back along the displacement, at UV - L (a, b) t^k. */
static const char shell_fs[] =
    "uniform sampler2D u_hair;\n"
    "#ifdef FUR_GROOM\n"
    "#ifdef FUR_TRACE_VERTEX\n"
    "in vec2 v_q;\n"
    "in float v_t;\n"
    "in vec3 v_hair;\n"
    "#ifdef FUR_CURL\n"
    "in vec4 v_curl;\n"
    "#define FUR_CURL_V mat2(v_curl.xy, v_curl.zw)\n"
    "#else\n"
    "#define FUR_CURL_V mat2(0.0)\n"
    "#endif\n"
    "#ifdef FUR_CLUMP_VERTEX\n"
    "flat in vec4 v_cc;\n"
    "flat in vec4 v_cp;\n"
    "in float v_sd;\n"
    "#endif\n"
    "#else\n"
    "in vec4 v_duv;\n"
    "in float v_tw;\n"
    "#endif\n"
    "/* The lean at the fragment: interpolated from the vertices over the triangles where it is\n"
    " * linear (groom.c), else read from the groom texture. */\n"
    "#ifdef FUR_LEAN_VERTEX\n"
    "in vec2 v_lean;\n"
    "#define FUR_LEAN_HERE v_lean\n"
    "#else\n"
    "#define FUR_LEAN_HERE fur_lean(v_uv)\n"
    "#endif\n"
    "#endif\n"
    MESH_FS_INTERFACE
    "void main() {\n"
    "    vec2 uv = v_uv;\n"
    "    float t = v_h;\n"
    "    vec3 T = normalize(v_n);\n"
    "#ifdef FUR_MOTION\n"
    "    vec2 ab = texture(u_mstate, v_uv).xy;\n"
    "    vec3 s = texture(u_mdisp, v_uv).xyz;\n"
    "#ifdef FUR_GROOM\n"
    "    vec2 abg;\n"
    "    vec2 g0 = FUR_LEAN_HERE;\n"
    "    vec3 sgf, gw = fur_groom_rest(v_uv, g0, T, v_tg, v_tw, abg, sgf);\n"
    "    vec3 sw = gw + (s - sgf);\n"
    "    float c = sqrt(max(1.0 - dot(sw, sw), 0.0));\n"
    "    if (v_h > c) discard;\n"
    "    t = min(v_h / c, 1.0);\n"
    "    uv = v_uv - u_motion.x * (t * abg + pow(t, u_motion.y) * (ab - abg));\n"
    "    T = fur_groom_dir(T, sw, gw, c, t);\n"
    "    /* Clumps and curl about the bent hair as about the straight one (fur_unshape; the\n"
    "     * curl's offset in the rest frame). */\n"
    "#if defined(FUR_CLUMP) || defined(FUR_CURL)\n"
    "    if (!fur_unshape(uv, FUR_CURL_UV(mat2(v_duv.xy, v_duv.zw), g0,\n"
    "                                     sqrt(max(1.0 - dot(g0, g0), 1e-4)), t * u_spec.w, u_spec.w),\n"
    "                     t))\n"
    "        discard;\n"
    "#endif\n"
    "#else\n"
    "    float c = sqrt(max(1.0 - dot(s, s), 0.0));\n"
    "    if (v_h > c) discard;\n"
    "    t = min(v_h / c, 1.0);\n"
    "    uv = v_uv - ab * (u_motion.x * pow(t, u_motion.y));\n"
    "    T = fur_bent_dir(T, s, c, t);\n"
    "#endif\n"
    "#endif\n"
    "#if defined(FUR_GROOM) && !defined(FUR_MOTION)\n"
    "    /* The shell at normal height z meets the hair at arc a = z / cos(theta); its root\n"
    "     * lies back along the lean (g read again there), the clump pull inverted about\n"
    "     * the nearest clump centre c, r = (x - k c) / (1 - k), and the curl's offset. */\n"
    "    float L = u_spec.w;\n"
    "#ifdef FUR_TRACE_VERTEX\n"
    "    /* made per vertex (mesh_vs) */\n"
    "    vec2 q = v_q;\n"
    "    float arc = v_t * L;\n"
    "#ifdef FUR_CLUMP_VERTEX\n"
    "    if (!fur_unshape_pair(q, FUR_CURL_V, v_t, v_cc, v_cp, v_sd)) discard;\n"
    "#else\n"
    "    if (!fur_unshape(q, FUR_CURL_V, v_t)) discard;\n"
    "#endif\n"
    "    T = normalize(v_hair);\n"
    "#else\n"
    "    float z = v_h * L;\n"
    "    /* J: the UV offsets of the unit T and B, per vertex (groom.c: the triangles' dual\n"
    "     * bases, area-weighted, on the vertex's T and B), interpolated: the vertex stage's\n"
    "     * work, not a per-fragment solve from screen derivatives. */\n"
    "    mat2 J = mat2(v_duv.xy, v_duv.zw);\n"
    "    /* The lean is smooth: the fragment's own stands for the root's. */\n"
    "    vec2 g = FUR_LEAN_HERE;\n"
    "    float ct = sqrt(max(1.0 - dot(g, g), 1e-4));\n"
    "    float arc = z / ct;\n"
    "    vec2 q = uv - J * (arc * g);\n"
    "    if (!fur_unshape(q, FUR_CURL_UV(J, g, ct, arc, L), arc / L)) discard;\n"
    "    T = normalize(fur_lean_dir(g, ct, normalize(v_n), v_tg, v_tw));\n"
    "#endif\n"
    "    uv = q;\n"
    "    t = arc / L;\n"
    "    if (t > 1.0) discard; /* past the longest hair */\n"
    "#endif\n"
    "#ifdef FUR_GROOM\n"
    "    /* The level of detail of the fragment's own footprint: the back-trace's derivatives\n"
    "     * (a clump's pull magnifies them 1 / (1 - k) times, a strong lean's change across a\n"
    "     * curved body too) would pick coarse levels, whose texels keep the tallest of their\n"
    "     * hairs: solid fur. */\n"
    "    vec2 lx = dFdx(v_uv), ly = dFdy(v_uv);\n"
    "    vec2 hg = textureGrad(u_hair, uv, lx, ly).rg;\n"
    "#else\n"
    "    vec2 hg = texture(u_hair, uv).rg;\n"
    "#endif\n"
    "    vec2 fw = max(fwidth(hg), vec2(1.0 / 255.0, 1.0 / 64.0));\n"
    "#ifdef FUR_GROOM\n"
    "    /* Where the back-trace runs fast across the pixels (a lean near a UV pole), the\n"
    "     * texels read in neighbouring pixels are far apart: an edge over fwidth would half\n"
    "     * cover everything. A hair's edge spans at most a quarter of its R and G. */\n"
    "    fw = min(fw, vec2(0.25));\n"
    "#endif\n"
    "    float keep = 1.0 - u_spec.z * t / max(hg.r, 1.0 / 255.0);\n"
    "    float a = min(clamp((keep - hg.g) / fw.y + 0.5, 0.0, 1.0),\n"
    "                  clamp((hg.r - t) / fw.x + 0.5, 0.0, 1.0));\n"
    "    if (hg.r <= 0.0 || a <= 0.0) discard;\n"
    "#ifdef FUR_GROOM\n"
    "    vec3 base = textureGrad(u_base, uv, lx, ly).rgb;\n"
    "#else\n"
    "    vec3 base = texture(u_base, uv).rgb;\n"
    "#endif\n"
    "    o_color = vec4(fur_shade(base, v_n, T, v_tg, v_wpos, t), a);\n"
    "}\n";

/* Fins: one triangle strip for all of them, 2S + 4 vertices per fin (the S-quad strip plus
 * one repeated vertex at each end, so that the triangles joining two fins have no area).
 * gl_VertexID gives the fin and the corner. Fins whose edge faces the viewer get weight 0
 * and collapse to one point outside the clip volume: no fragments. */
#define FURRT_STR_(x) #x
#define FURRT_STR(x) FURRT_STR_(x)
static const char fin_vs[] =
    "#define FURRT_FIN_MIN_DIHEDRAL " FURRT_STR(FURRT_FIN_MIN_DIHEDRAL) "\n"
    "uniform usamplerBuffer u_finu; /* per fin: face0, va, vb, flags; texel 2 .w: face1 */\n"
    "uniform samplerBuffer u_finf;  /* per fin, texels 1..3: n0|length, n1|-, uva|uvb */\n"
    "uniform samplerBuffer u_pos;\n"
    "uniform samplerBuffer u_nrm;\n"
    "uniform samplerBuffer u_tan;\n"
    "uniform usamplerBuffer u_tidx; /* the triangles (deformed meshes) */\n"
    "#ifdef FUR_GROOM\n"
    "uniform samplerBuffer u_duv;   /* per vertex: the UV offsets of the unit T and B */\n"
    "#endif\n"
    "out vec2 v_st;\n"
    "flat out vec4 v_uvab;\n"
    "flat out vec2 v_band;\n"
    "flat out vec2 v_weight; /* x the fin's weight, y its edge's length in hair radii */\n"
    "out vec3 v_lit;\n"
    "out vec3 v_spec;\n"
    "vec3 fetch3(samplerBuffer b, uint v) {\n"
    "    int i = int(v) * 3;\n"
    "    return vec3(texelFetch(b, i).r, texelFetch(b, i + 1).r, texelFetch(b, i + 2).r);\n"
    "}\n"
    "/* A face's unit normal from the (deformed) vertices; the baked one if it has no area. */\n"
    "vec3 face_normal(uint f, vec3 baked) {\n"
    "    int i = 3 * int(f);\n"
    "    vec3 a = fetch3(u_pos, texelFetch(u_tidx, i).r);\n"
    "    vec3 b = fetch3(u_pos, texelFetch(u_tidx, i + 1).r);\n"
    "    vec3 c = fetch3(u_pos, texelFetch(u_tidx, i + 2).r);\n"
    "    vec3 n = cross(b - a, c - a);\n"
    "    return dot(n, n) > 0.0 ? normalize(n) : baked;\n"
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
    "    if (u_motion.z > 0.5) { /* deformed: the faces' normals now, not the baked ones */\n"
    "        n0.xyz = face_normal(rec.x, n0.xyz);\n"
    "        n1.xyz = face_normal(texelFetch(u_finu, 4 * fin + 2).w, n1.xyz);\n"
    "    }\n"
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
    "    v_weight = vec2(weight, n0.w * u_shells.w / max(u_shells.y, 1e-20));\n"
    "    if (weight <= 0.0) {\n"
    "        v_st = vec2(0.0);\n"
    "        v_band = vec2(0.0); v_lit = vec3(0.0); v_spec = vec3(0.0);\n"
    "        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);\n"
    "        return;\n"
    "    }\n"
    "    uint vi = side == 0 ? rec.y : rec.z;\n"
    "    vec3 n = fetch3(u_nrm, vi);\n"
    "    float t = float(seg) / float(segments);\n"
    "    vec3 wn = mat3(u_normal_matrix) * n;\n"
    "    vec3 wt = mat3(u_model) * texelFetch(u_tan, int(vi)).xyz;\n"
    "#ifdef FUR_MOTION\n"
    "    /* The bent hair at the vertex's UV (furrt.h): root + L (c t N + t^k s). */\n"
    "    vec3 s = textureLod(u_mdisp, side == 0 ? uvab.xy : uvab.zw, 0.0).xyz;\n"
    "    vec3 N = normalize(wn);\n"
    "    vec4 w = u_model * vec4(side == 0 ? pa : pb, 1.0);\n"
    "#ifdef FUR_GROOM\n"
    "    vec2 abg;\n"
    "    vec3 sgf, gw = fur_groom_rest(side == 0 ? uvab.xy : uvab.zw,\n"
    "                                  fur_lean(side == 0 ? uvab.xy : uvab.zw), N, wt,\n"
    "                                  texelFetch(u_tan, int(vi)).w, abg, sgf);\n"
    "    vec3 sw = gw + (s - sgf);\n"
    "    float c = sqrt(max(1.0 - dot(sw, sw), 0.0));\n"
    "    w.xyz += u_motion.x * (c * t * N + t * gw + pow(t, u_motion.y) * (s - sgf));\n"
    "    vec3 T = fur_groom_dir(N, sw, gw, c, t);\n"
    "    /* Clumps and curl about the bent hair as about the straight one (in the rest frame). */\n"
    "#if defined(FUR_CLUMP) || defined(FUR_CURL)\n"
    "    {\n"
    "        vec2 ruv = side == 0 ? uvab.xy : uvab.zw;\n"
    "        vec4 tan4 = texelFetch(u_tan, int(vi)), duv = texelFetch(u_duv, int(vi));\n"
    "        vec3 No = normalize(n), To = normalize(tan4.xyz - No * dot(No, tan4.xyz));\n"
    "        vec2 g = fur_lean(ruv);\n"
    "        w.xyz += mat3(u_model) * fur_shape_offset(ruv, g, sqrt(max(1.0 - dot(g, g), 1e-4)),\n"
    "                     No, To, tan4.w * cross(No, To), mat2(duv.xy, duv.zw), t * u_spec.w, u_spec.w);\n"
    "    }\n"
    "#endif\n"
    "#else\n"
    "    float c = sqrt(max(1.0 - dot(s, s), 0.0));\n"
    "    w.xyz += u_motion.x * (c * t * N + pow(t, u_motion.y) * s);\n"
    "    vec3 T = fur_bent_dir(N, s, c, t);\n"
    "#endif\n"
    "#elif defined(FUR_GROOM)\n"
    "    /* The groomed centreline x(a) of the hair at the vertex (FORMAT.md), a = t L. */\n"
    "    vec2 ruv = side == 0 ? uvab.xy : uvab.zw;\n"
    "    vec4 tan4 = texelFetch(u_tan, int(vi));\n"
    "    vec4 duv = texelFetch(u_duv, int(vi));\n"
    "    vec3 No = normalize(n);\n"
    "    vec3 To = normalize(tan4.xyz - No * dot(No, tan4.xyz));\n"
    "    vec3 Bo = tan4.w * cross(No, To);\n"
    "    float L = u_spec.w, arc = t * L;\n"
    "    vec2 g = fur_lean(ruv);\n"
    "    float ct = sqrt(max(1.0 - dot(g, g), 1e-4));\n"
    "    vec3 off = arc * (ct * No + g.x * To + g.y * Bo);\n"
    "    off += fur_shape_offset(ruv, g, ct, No, To, Bo, mat2(duv.xy, duv.zw), arc, L);\n"
    "    vec4 w = u_model * vec4((side == 0 ? pa : pb) + off, 1.0);\n"
    "    vec3 T = normalize(mat3(u_model) * (ct * No + g.x * To + g.y * Bo));\n"
    "#else\n"
    "    vec4 w = u_model * vec4((side == 0 ? pa : pb) + n * (t * u_spec.w), 1.0);\n"
    "    vec3 T = normalize(wn);\n"
    "#endif\n"
    "    v_st = vec2(float(side), t);\n"
    "    /* The light per vertex: along the fin only the normal (between the edge's two\n"
    "     * vertices) and the view change, slowly; the fragment adds root colour and depth. */\n"
    "    fur_light(wn, T, wt, w.xyz, v_lit, v_spec);\n"
    "    /* The band runs across the edge in UV; its UV width follows the edge's UV per world\n"
    "     * unit (a conformal-UV estimate): rot90(uvb - uva) * band / length. */\n"
    "    vec2 e = uvab.zw - uvab.xy;\n"
    "    v_band = vec2(-e.y, e.x) * (u_shells.y / max(n0.w, 1e-20));\n"
    "    gl_Position = u_view_proj * w;\n"
    "}\n";

/* A fin fragment at (s along the edge, h up the hair) samples the hair-height texture across
 * the band: the hairs standing there (their roots from the root map, roots.c), each projected
 * onto the fin as a strip of its tapered width 2 r (1 - taper h / l) around its root's place
 * along the edge, with gaps between them: the hairs the strands draw there, as thin. Colour
 * comes from the base texture at the root of the hair it shows most. */
static const char fin_fs[] =
    "uniform sampler2D u_hair;\n"
    "uniform usampler2D u_root;\n"
    "uniform sampler2D u_base;\n"
    "in vec2 v_st;\n"
    "flat in vec4 v_uvab;\n"
    "flat in vec2 v_band;\n"
    "flat in vec2 v_weight;\n"
    "in vec3 v_lit;\n"
    "in vec3 v_spec;\n"
    "out vec4 o_color;\n"
    "void main() {\n"
    "    vec2 uv0 = mix(v_uvab.xy, v_uvab.zw, v_st.x);\n"
    "    /* One level of detail for all band samples, from the edge's UV footprint, rounded\n"
    "     * to a whole level, and texels read whole (the hair at each sample, and where it\n"
    "     * stands: the root map). */\n"
    "    vec2 ts = vec2(textureSize(u_hair, 0));\n"
    "    vec2 gx = dFdx(uv0) * ts, gy = dFdy(uv0) * ts;\n"
    "    int li = int(floor(max(0.5 * log2(max(dot(gx, gx), dot(gy, gy))), 0.0) + 0.5));\n"
    "    li = min(li, int(u_gmisc.z));\n"
    "    ivec2 size = textureSize(u_hair, li);\n"
    "    float h = v_st.y;\n"
    "    float fh = max(fwidth(h), 1.0 / 255.0);\n"
    "    /* The pixel's width along the edge, in hair radii: a hair's cross-section of\n"
    "     * half-width keep, ds from the pixel's centre, covers the part of the pixel it\n"
    "     * overlaps (a box filter, as the strands draw a thin hair: its true width over a\n"
    "     * pixel-wide ribbon). */\n"
    "    float px = max(length(vec2(dFdx(v_st.x), dFdy(v_st.x))) * v_weight.y, 1e-3);\n"
    "    vec2 e = v_uvab.zw - v_uvab.xy;\n"
    "    float ee = max(dot(e, e), 1e-30);\n"
    "    /* Samples a hair radius apart across the band find every hair that reaches into it; each\n"
    "     * hair is drawn at its true width along the fin from where its root stands (ds, the\n"
    "     * root's distance along the edge in radii), hairs in front of each other adding up. */\n"
    "    int n = clamp(int(ceil(2.0 * u_shells.w)), 2, 16);\n"
    "    float cover = 0.0, best = 0.0;\n"
    "    vec2 best_uv = uv0;\n"
    "    uvec2 prev = uvec2(0xFFFFu);\n"
    "    for (int k = 0; k < n; k++) {\n"
    "        float d = (float(k) + 0.5) * (2.0 / float(n)) - 1.0;\n"
    "        vec2 uv = uv0 + v_band * d;\n"
    "        ivec2 tc = clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1);\n"
    "        uvec2 r = texelFetch(u_root, tc, li).rg;\n"
    "        if (r.x == 0xFFFFu || r == prev) continue;\n"
    "        prev = r;\n"
    "        vec2 ruv = (vec2(r) + 0.5) / ts;\n"
    "        vec2 q = ruv - uv0;\n"
    "        float hr = texelFetch(u_hair, tc, li).r;\n"
    "        float ds = abs(dot(q, e)) / ee * v_weight.y;\n"
    "        float keep = 1.0 - u_spec.z * h / hr;\n"
    "        float a = min(clamp((min(ds + 0.5 * px, keep) - max(ds - 0.5 * px, -keep)) / px,\n"
    "                            0.0, 1.0),\n"
    "                      clamp((hr - h) / fh + 0.5, 0.0, 1.0));\n"
    "        cover = 1.0 - (1.0 - cover) * (1.0 - a);\n"
    "        if (a > best) { best = a; best_uv = ruv; }\n"
    "        if (cover >= 0.999) break;\n"
    "    }\n"
    "    /* The roots stand where the base mesh and the dense grazing shells already are: a\n"
    "     * fin fades in over its lowest quarter, so it leaves no line along the silhouette. */\n"
    "    float alpha = cover * v_weight.x * smoothstep(0.0, 0.25, h);\n"
    "    if (alpha <= 0.0) discard;\n"
    "    vec3 base = textureLod(u_base, best_uv, float(li)).rgb;\n"
    "    o_color = vec4(mix(u_tint.w, 1.0, h) * (base * v_lit + v_spec), alpha);\n"
    "}\n";

/* --- skinning (skin.c; furrt.h "skinning") ----------------------------------------- */

/* Linear blend skinning, one vertex per invocation, captured by transform feedback (no
 * fragment stage: rasterisation is off). M = the weighted sum of the vertex's joint
 * matrices; normals go through cof(M), which is det(M) M^-T: the cross products of M's
 * columns, right for any invertible M (non-uniform scale, mirroring) and free of a
 * per-vertex inverse; the tangent's w (handedness) is kept. */
static const char skin_vs[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec4 a_tan;\n"
    "layout(location = 4) in uvec4 a_joints;\n"
    "layout(location = 5) in vec4 a_weights;\n"
    "uniform samplerBuffer u_joints; /* 4 texels (columns) per joint */\n"
    "out vec3 o_pos;\n"
    "out vec3 o_nrm;\n"
    "out vec4 o_tan;\n"
    "mat4 joint(uint j) {\n"
    "    int i = 4 * int(j);\n"
    "    return mat4(texelFetch(u_joints, i), texelFetch(u_joints, i + 1),\n"
    "                texelFetch(u_joints, i + 2), texelFetch(u_joints, i + 3));\n"
    "}\n"
    "void main() {\n"
    "    mat4 m = a_weights.x * joint(a_joints.x) + a_weights.y * joint(a_joints.y)\n"
    "           + a_weights.z * joint(a_joints.z) + a_weights.w * joint(a_joints.w);\n"
    "    o_pos = (m * vec4(a_pos, 1.0)).xyz;\n"
    "    mat3 c = mat3(cross(m[1].xyz, m[2].xyz), cross(m[2].xyz, m[0].xyz),\n"
    "                  cross(m[0].xyz, m[1].xyz));\n"
    "    vec3 n = c * a_nrm;\n"
    "    o_nrm = dot(n, n) > 0.0 ? normalize(n) : a_nrm;\n"
    "    vec3 t = mat3(m) * a_tan.xyz;\n"
    "    o_tan = vec4(dot(t, t) > 0.0 ? normalize(t) : a_tan.xyz, a_tan.w);\n"
    "    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n"
    "}\n";
static const char *const skin_varyings[] = {"o_pos", "o_nrm", "o_tan"};

static const char *const program_names[FURRT_PROG_COUNT] = {
    "base", "shell", "fin", "motion shell", "motion fin", "position pass", "dilation", "update",
    "skinning", "groomed shell", "groomed fin", "strands", "groomed strands", "motion strands",
    "groomed motion shell", "groomed motion fin", "groomed motion strands", "groomed position pass"};

static GLuint compile(furrt *rt, furrt_error *err, GLenum stage, const char *program,
                      const char *define, const char *body, int with_shading)
{
    const char *parts[5] = {common_src, define, with_shading ? shade_src : "",
                            with_shading ? furrt__groom_src : "", body};
    GLuint s = glCreateShader(stage);
    if (!s)
        return 0;
    glShaderSource(s, 5, parts, NULL);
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

/* define goes into both stages; the program goes to *out; vs_shading: the vertex shader has
 * the shading and groom functions (the fins light per vertex, groomed shells trace). fs NULL:
 * a vertex-only program whose outputs `varyings` (varying_count of them, one buffer each) go
 * to transform feedback. */
static furrt_result link(furrt *rt, furrt_error *err, int which, GLuint *out, const char *define,
                         const char *vs, const char *fs, int vs_shading, int fs_shading,
                         const char *const *varyings, int varying_count)
{
    const char *name = program_names[which];
    GLuint v = compile(rt, err, GL_VERTEX_SHADER, name, define, vs, vs_shading);
    if (!v)
        return FURRT_ERR_SHADER;
    GLuint f = fs ? compile(rt, err, GL_FRAGMENT_SHADER, name, define, fs, fs_shading) : 0;
    if (fs && !f) {
        glDeleteShader(v);
        return FURRT_ERR_SHADER;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    if (f)
        glAttachShader(p, f);
    if (varying_count > 0)
        glTransformFeedbackVaryings(p, varying_count, varyings, GL_SEPARATE_ATTRIBS);
    glLinkProgram(p);
    /* A linked program keeps its code: the shader objects can go now. */
    glDetachShader(p, v);
    glDeleteShader(v);
    if (f) {
        glDetachShader(p, f);
        glDeleteShader(f);
    }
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
        {"u_finf", FURRT_UNIT_FINF}, {"u_mstate", FURRT_UNIT_MSTATE}, {"u_tidx", FURRT_UNIT_TIDX},
        {"u_mdisp", FURRT_UNIT_MDISP}, {"u_groom", FURRT_UNIT_GROOM}, {"u_duv", FURRT_UNIT_DUV},
        {"u_mtu", FURRT_UNIT_MTU}, {"u_mtv", FURRT_UNIT_MTV}, {"u_root", FURRT_UNIT_ROOT},
        /* the motion passes' inputs (motion.c binds them to these units) */
        {"u_rpos", 0}, {"u_rtu", 1}, {"u_rtv", 2}, {"u_rsg", 3},
        {"u_p0", 0}, {"u_p1", 1}, {"u_p2", 2}, {"u_tu", 3}, {"u_tv", 4}, {"u_state", 5},
        {"u_tu1", 6}, {"u_tv1", 7},
        {"u_joints", 0}, /* skin.c */
    };
    glUseProgram(p);
    for (size_t i = 0; i < sizeof samplers / sizeof samplers[0]; i++) {
        GLint loc = glGetUniformLocation(p, samplers[i].name);
        if (loc >= 0)
            glUniform1i(loc, samplers[i].unit);
    }
    glUseProgram(0);
    *out = p;
    return FURRT_OK;
}

static const char def_motion[] = "#define FUR_MOTION 1\n";
static const char def_groom[] = "#define FUR_GROOM 1\n";
static const char def_motion_groom[] = "#define FUR_MOTION 1\n#define FUR_GROOM 1\n";
static const struct {
    const char *define, *vs, *fs;
    int vs_shading, fs_shading;
    const char *const *varyings;
    int varying_count;
} progs[FURRT_PROG_COUNT] = {
    [FURRT_PROG_BASE] = {"#define FUR_BASE 1\n", mesh_vs, base_fs, 0, 1},
    [FURRT_PROG_SHELL] = {"", mesh_vs, shell_fs, 0, 1},
    [FURRT_PROG_FIN] = {"", fin_vs, fin_fs, 1, 1},
    [FURRT_PROG_SHELL_MOTION] = {def_motion, mesh_vs, shell_fs, 0, 1},
    [FURRT_PROG_FIN_MOTION] = {def_motion, fin_vs, fin_fs, 1, 1},
    [FURRT_PROG_MPOS] = {"", furrt__mpos_vs, furrt__mpos_fs, 0, 0},
    [FURRT_PROG_MDILATE] = {"", furrt__fullscreen_vs, furrt__mdilate_fs, 0, 0},
    [FURRT_PROG_MUPDATE] = {"", furrt__fullscreen_vs, furrt__mupdate_fs, 0, 0},
    [FURRT_PROG_SKIN] = {"", skin_vs, NULL, 0, 0, skin_varyings, 3},
    [FURRT_PROG_SHELL_GROOM] = {def_groom, mesh_vs, shell_fs, 1, 1},
    [FURRT_PROG_FIN_GROOM] = {def_groom, fin_vs, fin_fs, 1, 1},
    [FURRT_PROG_STRANDS] = {"", furrt__strand_vs, furrt__strand_fs, 1, 1},
    [FURRT_PROG_STRANDS_GROOM] = {def_groom, furrt__strand_vs, furrt__strand_fs, 1, 1},
    [FURRT_PROG_STRANDS_MOTION] = {def_motion, furrt__strand_vs, furrt__strand_fs, 1, 1},
    [FURRT_PROG_SHELL_MOTION_GROOM] = {def_motion_groom, mesh_vs, shell_fs, 1, 1},
    [FURRT_PROG_FIN_MOTION_GROOM] = {def_motion_groom, fin_vs, fin_fs, 1, 1},
    [FURRT_PROG_STRANDS_MOTION_GROOM] = {def_motion_groom, furrt__strand_vs, furrt__strand_fs, 1, 1},
    [FURRT_PROG_MPOS_GROOM] = {def_groom, furrt__mpos_vs, furrt__mpos_fs, 1, 0},
    [FURRT_PROG_MDILATE_REST] = {"#define FUR_REST 1\n", furrt__fullscreen_vs, furrt__mdilate_fs,
                                 0, 0},
};

/* The programs whose code depends on the shape variant (those with FUR_GROOM). */
static int is_groomed(int which)
{
    return progs[which].define == def_groom || progs[which].define == def_motion_groom;
}

static furrt_result check_gl(furrt *rt, furrt_error *err)
{
    GLenum e = furrt__gl_error();
    if (e != GL_NO_ERROR)
        return furrt__fail(&rt->logger, err, FURRT_ERR_GL, FURRT_LOGID_GL_ERROR,
                           "furrt: %s while building the shaders", furrt__gl_error_name(e));
    return FURRT_OK;
}

furrt_result furrt__build_programs(furrt *rt, furrt_error *err)
{
    furrt_result r = FURRT_OK;
    for (int i = 0; i < FURRT_PROG_COUNT && r == FURRT_OK; i++)
        r = link(rt, err, i, &rt->programs[i], progs[i].define, progs[i].vs, progs[i].fs,
                 progs[i].vs_shading, progs[i].fs_shading, progs[i].varyings,
                 progs[i].varying_count);
    return r == FURRT_OK ? check_gl(rt, err) : r;
}

/* The variant program `which` takes for an asset of variant `variant`: the lean per vertex
 * concerns the shells only (the fins and strands read the lean per vertex anyway). */
static int program_variant(int which, int variant)
{
    int shells = which == FURRT_PROG_SHELL_GROOM || which == FURRT_PROG_SHELL_MOTION_GROOM;
    return shells ? variant : variant & ~FURRT_SHAPE_LEAN_VERTEX;
}

furrt_result furrt__build_shape_programs(furrt *rt, int variant, furrt_error *err)
{
    if (variant <= 0 || variant >= FURRT_SHAPE_VARIANTS)
        return FURRT_OK;
    furrt_result r = FURRT_OK;
    for (int i = 0; i < FURRT_PROG_COUNT && r == FURRT_OK; i++) {
        int pv = program_variant(i, variant);
        if (!is_groomed(i) || pv == 0 || rt->shaped[pv - 1][i])
            continue;
        char define[192];
        snprintf(define, sizeof define, "%s%s%s%s", progs[i].define,
                 pv & FURRT_SHAPE_CLUMP ? "#define FUR_CLUMP 1\n" : "",
                 pv & FURRT_SHAPE_CURL ? "#define FUR_CURL 1\n" : "",
                 pv & FURRT_SHAPE_LEAN_VERTEX ? "#define FUR_LEAN_VERTEX 1\n" : "");
        r = link(rt, err, i, &rt->shaped[pv - 1][i], define, progs[i].vs, progs[i].fs,
                 progs[i].vs_shading, progs[i].fs_shading, progs[i].varyings,
                 progs[i].varying_count);
    }
    return r == FURRT_OK ? check_gl(rt, err) : r;
}

GLuint furrt__program(const furrt *rt, int which, int variant)
{
    int pv = variant > 0 && variant < FURRT_SHAPE_VARIANTS ? program_variant(which, variant) : 0;
    if (pv > 0 && is_groomed(which))
        return rt->shaped[pv - 1][which];
    return rt->programs[which];
}

void furrt__delete_programs(furrt *rt)
{
    for (int i = 0; i < FURRT_PROG_COUNT; i++) {
        if (rt->programs[i])
            glDeleteProgram(rt->programs[i]);
        rt->programs[i] = 0;
        for (int v = 0; v < FURRT_SHAPE_VARIANTS - 1; v++) {
            if (rt->shaped[v][i])
                glDeleteProgram(rt->shaped[v][i]);
            rt->shaped[v][i] = 0;
        }
    }
}
