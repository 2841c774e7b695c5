/* furrt/furrt.h — furbake's lean OpenGL runtime: draws shell-and-fin fur from a .fur asset.
 *
 * WHAT IT DOES
 *   Loads a .fur asset (formats/FORMAT.md) through the checked formats/ reader and
 *   uploads it to OpenGL straight from the bytes read (a file is read, not mapped):
 *   vertex buffers and the two textures, with no per-vertex work on the CPU; the fin
 *   records (the asset's FINS entries with their face normals, edge length and UVs,
 *   derived from the mesh chunks as FORMAT.md says) are made in the one CPU pass at
 *   load (below). Each furrt_draw() then
 *   draws, in this order:
 *     1. the opaque base mesh (depth writes on);
 *     2. fins, in one draw: a strip of quads per FINS record (one while the hairs stand
 *        straight; PARM.fin_segments when a motion state bends them), built in
 *        the vertex shader from gl_VertexID (fin and corner) reading the records and
 *        vertices through buffer textures over the uploaded buffers; each fin shows the hairs of
 *        a band of the hair-height texture along its edge, projected onto it (each at its
 *        tapered width around its root, found at load in a root map per texel), and fades
 *        in only near the silhouette (edge normal against the view direction), so fins
 *        and shells never show the same hair twice. Fins facing the viewer cost no
 *        fragments and little vertex work: they are culled per frame on the CPU in
 *        clusters of 8 (bounds made at load) and singly in the vertex shader. The fins go before the shells: they fill the
 *        gaps between the shells where those are seen edge-on, and the shells in front
 *        of a fin (which write no depth) cover it, as hair in front would;
 *     3. N shells, inner to outer, in one instanced draw: shell i is the mesh pushed
 *        out along its normals by h * hair_length * length_scale, h = (i+1)/N; a
 *        fragment lives where the hair-height texture says a hair at least h tall
 *        stands and the hair's tapered cross-section (the texture's distance channel)
 *        covers it; soft edges by blending (depth test on, depth writes off) or by
 *        alpha-to-coverage (multisampled targets).
 *   Colour: the base colour texture at the hair's root, lit with Kajiya-Kay (1989)
 *   along the hair direction T (the surface normal for straight hair; the bent hair's
 *   direction with a motion state, below):
 *       diffuse  = sin(T, L)                 = sqrt(1 - (T.L)^2)
 *       specular = sin(T', H)^exponent,      T' = normalize(T + shift * tangent)
 *       shadow   = clamp(0.5 + 2 N.L, 0, 1)  (the object shadows its own far side)
 *       depth    = mix(root_shade, 1, h)     (darker toward the root)
 *       colour   = depth * (base * tint * (ambient + light * diffuse * shadow)
 *                           + light * specular_strength * specular * shadow)
 *   The base mesh is lit the same way at h = 0. Colours are linear: render into an
 *   sRGB framebuffer with GL_FRAMEBUFFER_SRGB on to display them correctly.
 *
 * WHAT IT DOES NOT
 *   Create windows or contexts (it works on the caller's current OpenGL 3.3 core
 *   context), load anything but .fur files, sort transparent objects for you, animate
 *   the object on its own (you hand in its model matrix, its deformed vertices, or a skinned
 *   asset's joint matrices each frame; furrt/clip.h samples the asset's clips into those),
 *   or collide hair with anything.
 *
 * STEP BY STEP
 *   1. Make an OpenGL 3.3 core context current (libepoxy resolves the entry points).
 *   2. furrt *rt; furrt_create(&(furrt_desc){ .logger.func = my_log }, &rt, &err);
 *      compiles the built-in shaders once.
 *   3. furrt_asset *a; furrt_asset_load(rt, &(furrt_asset_desc){ .path = "cat.fur" }, &a, &err);
 *      On a corrupt file this returns FURRT_ERR_ASSET and err.message is the formats
 *      reader's message (file, chunk, element).
 *   4. Moving fur (optional), per drawn instance: furrt_motion *m;
 *      furrt_motion_create(rt, a, NULL, &m, &err); then per frame
 *      furrt_motion_step(rt, m, &(furrt_motion_step_desc){ .model = M, .dt = dt }, &err).
 *   5. Per frame: furrt_draw(rt, a, &(furrt_draw_desc){ .model = M, .view = V, .proj = P,
 *      .shell_count = 48, .motion = m }, NULL); every field left 0 takes the default
 *      given beside it.
 *      Skinned assets (optional), per drawn instance: furrt_skin *k; furrt_skin_create(rt, a,
 *      &k, &err); per frame, before the step and the draw: furrt_skin_update(rt, k,
 *      joint_matrices, joint_count, &err), then .skin = k in both descriptors.
 *   6. furrt_skin_destroy, furrt_motion_destroy(rt, m); furrt_asset_destroy(rt, a); furrt_destroy(rt); with the
 *      context still current: every GL object the runtime made is deleted.
 *
 * ERRORS AND LOGGING
 *   Fallible calls return a furrt_result and, when err is not NULL, fill it with the
 *   code and a message. Everything worth knowing also goes to the logger callback,
 *   with a level and a stable message id (furrt_log_id: numbers never change meaning,
 *   tests can assert on them). GL errors are checked after every load and draw and
 *   reported as FURRT_LOGID_GL_ERROR. Without a logger the runtime is silent.
 *
 * GL STATE
 *   furrt_draw() sets what it needs and leaves: program 0, vertex array 0, blending
 *   off, depth test on with GL_LESS, depth writes on, face culling off, alpha-to-coverage
 *   off, clip distances 0 and 1 off, the active texture unit GL_TEXTURE0; texture units
 *   0..9 may hold its textures.
 *   furrt_motion_step() leaves the same, and restores the framebuffer binding, the
 *   viewport and GL_FRAMEBUFFER_SRGB. furrt_asset_load() restores the pixel-unpack state
 *   it changes.
 *
 * Matrices are column-major float[16] (OpenGL's and cglm's layout). The header
 * compiles as C and as C++.
 */
#ifndef FURRT_FURRT_H
#define FURRT_FURRT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

struct fur_asset; /* fur/fur.h: the formats reader's asset */

#ifdef __cplusplus
extern "C" {
#endif

#define FURRT_MAX_SHELLS 256u     /* more than anyone sees a difference; bounds the instance count */
#define FURRT_DEFAULT_SHELLS 32u

typedef enum furrt_result {
    FURRT_OK = 0,
    FURRT_ERR_ARGUMENT, /* a NULL or out-of-range argument */
    FURRT_ERR_NOMEM,    /* the allocator returned NULL */
    FURRT_ERR_CONTEXT,  /* no current context, or it is not OpenGL 3.3 core or newer */
    FURRT_ERR_SHADER,   /* a built-in shader failed to compile or link (a driver problem) */
    FURRT_ERR_ASSET,    /* the formats reader refused the asset; the message says why */
    FURRT_ERR_LIMIT,    /* the asset exceeds a limit of this GL (texture size, buffer texture size) */
    FURRT_ERR_GL,       /* OpenGL reported an error */
    FURRT_RESULT_COUNT_
} furrt_result;

/* Stable lower-case name of a result ("asset", "gl", ...). */
const char *furrt_result_name(furrt_result r);

typedef struct furrt_error {
    furrt_result code;
    int fur_code;       /* the formats reader's fur_result when code is FURRT_ERR_ASSET, else 0 */
    char message[320];
} furrt_error;

/* --- logging ------------------------------------------------------------ */
typedef enum furrt_log_level {
    FURRT_LOG_ERROR = 1,
    FURRT_LOG_WARNING = 2,
    FURRT_LOG_INFO = 3
} furrt_log_level;

/* Stable message ids: a number keeps its meaning forever; new ones are added at the end. */
typedef enum furrt_log_id {
    FURRT_LOGID_NONE = 0,
    FURRT_LOGID_CONTEXT = 1,         /* no usable GL 3.3 core context */
    FURRT_LOGID_SHADER_COMPILE = 2,  /* a built-in shader did not compile (message has the log) */
    FURRT_LOGID_PROGRAM_LINK = 3,    /* a built-in program did not link */
    FURRT_LOGID_ASSET_OPEN = 4,      /* the formats reader refused an asset */
    FURRT_LOGID_ASSET_LIMIT = 5,     /* an asset is too large for this GL */
    FURRT_LOGID_GL_ERROR = 6,        /* glGetError reported an error (message names the step) */
    FURRT_LOGID_PARAM_CLAMPED = 7,   /* a draw parameter was out of range and was clamped */
    FURRT_LOGID_ASSETS_ALIVE = 8,    /* furrt_destroy found assets not yet destroyed (it frees them) */
    FURRT_LOGID_ALLOC = 9,           /* an allocation failed */
    FURRT_LOGID_ASSET_LOADED = 10,   /* info: an asset was loaded (counts, texture sizes) */
    FURRT_LOGID_ARGUMENT = 11,       /* a NULL or invalid argument */
    FURRT_LOGID_MOTION_ALIVE = 12,   /* an asset or the runtime was destroyed with motion states
                                        still alive (they are freed with it) */
    FURRT_LOGID_MOTION_CREATED = 13, /* info: a motion state was made (resolution, memory) */
    FURRT_LOGID_FRAMEBUFFER = 14,    /* a float render target is incomplete on this GL */
    FURRT_LOGID_SKIN_ALIVE = 15,     /* an asset or the runtime was destroyed with skins still
                                        alive (they are freed with it) */
    FURRT_LOGID_COUNT_
} furrt_log_id;

/* Stable upper-case name of a message id ("GL_ERROR", ...). */
const char *furrt_log_id_name(furrt_log_id id);

typedef struct furrt_logger {
    /* Called on the calling thread; message is valid during the call only. */
    void (*func)(void *user_data, furrt_log_level level, furrt_log_id id, const char *message);
    void *user_data;
} furrt_logger;

/* All runtime allocations go through these (both NULL: malloc / free). */
typedef struct furrt_allocator {
    void *(*alloc_fn)(size_t size, void *user_data);
    void (*free_fn)(void *ptr, void *user_data);
    void *user_data;
} furrt_allocator;

/* --- the runtime -------------------------------------------------------- */
typedef struct furrt furrt;
typedef struct furrt_asset furrt_asset;
typedef struct furrt_motion furrt_motion;
typedef struct furrt_skin furrt_skin;

/* furrt_desc.flags */
enum {
    /* Decode BC1 base colours on the CPU even where the GL has S3TC (tests of that path). Without
     * GL_EXT_texture_compression_s3tc and sRGB S3TC formats (GL_EXT_texture_sRGB or
     * GL_EXT_texture_compression_s3tc_srgb; not core in GL 3.3) the runtime always does:
     * the level is uploaded as SRGB8_ALPHA8, 8 times the GPU memory. RGTC2 is core (GL 3.0). */
    FURRT_DECODE_BC1 = 1u << 0,
    /* Shells trace every groomed hair back per fragment, even over the triangles where the
     * lean is linear and the runtime would trace per vertex and find the clump there (a
     * reference for tests of that path; it costs more). */
    FURRT_GROOM_PER_FRAGMENT = 1u << 1
};

typedef struct furrt_desc {
    furrt_logger logger;       /* default: silent */
    furrt_allocator allocator; /* default: malloc / free */
    unsigned flags;            /* FURRT_DECODE_BC1, FURRT_GROOM_PER_FRAGMENT */
} furrt_desc;

/* Creates the runtime on the current GL context and compiles its shaders (once).
 * desc may be NULL (all defaults). *out is NULL on failure. */
furrt_result furrt_create(const furrt_desc *desc, furrt **out, furrt_error *err);

/* Deletes every GL object the runtime made (assets still alive included, with a
 * FURRT_LOGID_ASSETS_ALIVE warning). Call with the same context current. NULL is a no-op. */
void furrt_destroy(furrt *rt);

/* --- assets ------------------------------------------------------------- */
typedef struct furrt_asset_desc {
    const char *path;   /* a .fur file (read, checked, uploaded, freed); or: */
    const void *data;   /* a .fur in memory, size bytes (read in place, not kept) */
    size_t size;
    const char *name;   /* names the memory asset in messages (default "memory") */
    struct fur_asset *asset;       /* or: an asset the formats reader opened (fur/fur.h, checked there):
                             * uploaded from it, not read or checked again; the caller closes it */
} furrt_asset_desc;

/* Loads and uploads an asset. On a corrupt asset: FURRT_ERR_ASSET, err->fur_code and the
 * reader's message; no GL object is left behind. */
furrt_result furrt_asset_load(furrt *rt, const furrt_asset_desc *desc, furrt_asset **out,
                              furrt_error *err);
void furrt_asset_destroy(furrt *rt, furrt_asset *asset);

typedef struct furrt_asset_info {
    uint32_t vertex_count, triangle_count, fin_count, fin_segments;
    float hair_length, hair_radius, taper;
    float bounds_min[3], bounds_max[3];
    uint32_t hair_size[2], base_size[2]; /* level-0 width, height */
    uint32_t joint_count;    /* skinned assets (VJNT, VWGT, SKIN): the skin's joints; else 0 */
} furrt_asset_info;
void furrt_asset_get_info(const furrt_asset *asset, furrt_asset_info *info);

/* --- drawing ------------------------------------------------------------ */
typedef struct furrt_lod {
    bool enabled;            /* lower the shell count with the object's projected size (default off) */
    float full_size_px;      /* projected diameter (pixels) at and above which all shells are drawn; 0 = 256 */
    uint32_t min_shells;     /* never fewer than this; 0 = 4 (capped at shell_count) */
} furrt_lod;

typedef struct furrt_draw_desc {
    float model[16];         /* object to world; all 0 = identity */
    float view[16];          /* world to eye (required) */
    float proj[16];          /* eye to clip (required; perspective or orthographic) */
    uint32_t viewport_height;/* pixels, for the LOD; 0 = read GL_VIEWPORT */

    uint32_t shell_count;    /* 1..256; 0 = 32 */
    float length_scale;      /* multiplies the baked hair length; 0 = 1 */
    bool disable_base;       /* skip the base mesh */
    bool disable_shells;     /* skip the shells */
    bool disable_fins;       /* skip the fins */
    float fin_fade;          /* how far from the silhouette fins show, in edges: with c0, c1 the
                                edge's two face normals against the view, s = |c0 + c1| / |c0 - c1|
                                is < 1 on a silhouette edge and grows by about 2 per edge away;
                                a fin's weight falls from 1 to 0 as s goes fin_fade/2 -> fin_fade;
                                0 = 3 */
    float fin_band;          /* half width of the band of hairs a fin shows, in hair radii; 0 = 4.5 */
    bool alpha_to_coverage;  /* soft edges by alpha-to-coverage and depth writes (use an MSAA
                                target) instead of blending; default off */
    furrt_lod lod;

    float light_dir[3];      /* direction TOWARD the light, world space; all 0 = (0.4, 0.8, 0.45) normalised */
    float light_color[3];    /* linear RGB; all 0 = (1, 1, 1) */
    float ambient;           /* 0 = 0.2 */
    float specular;          /* specular strength; 0 = 0.3 */
    float specular_exponent; /* 0 = 48 */
    float specular_shift;    /* tilts the highlight's hair direction toward the surface tangent; default 0 */
    float tint[3];           /* multiplies the base colour; all 0 = (1, 1, 1) */
    float root_shade;        /* brightness at the root relative to the tip, 0..1; 0 = 0.4 */

    const furrt_motion *motion; /* the drawn instance's motion state (furrt_motion_step'ed for
                                   this asset): shells back-trace, fins bend along it, and its
                                   deformed vertices (furrt_motion_set_vertices) are drawn.
                                   NULL = straight hair on the asset's own vertices */
    const furrt_skin *skin;     /* the drawn instance's skinned vertices (furrt_skin_update'd
                                   this frame; pass the same to furrt_motion_step): base, shells
                                   and fins are drawn on them, before the motion state's
                                   furrt_motion_set_vertices. NULL = not skinned */
    bool strands;               /* draw the hairs as explicit strands instead of shells and fins:
                                   the reference they approximate. Each hair of HAIR's level 0
                                   (its root: the texel where G is least, R > 0, found at load)
                                   is a camera-facing ribbon along the centreline that shells
                                   and fins draw (FORMAT.md "The groomed hair"; bent by .motion
                                   as the shells bend it), 2 hair_radius (1 - taper a / l) wide
                                   (at least a pixel, its alpha scaled to the true width), lit
                                   as the shells are, coloured from BASE at the root */
    uint32_t strand_segments;   /* segments per strand, 1..64; 0 = 8 */
} furrt_draw_desc;

typedef struct furrt_draw_stats {
    uint32_t shells;         /* shells drawn (after the LOD) */
    uint32_t fins;           /* fins submitted after the per-cluster test (the vertex shader
                                drops the faded ones among them) */
    uint32_t draw_calls;     /* the GL draws made: base, fins, shells (one draw for all of
                                them; two per shell where a groomed asset's are split),
                                strands */
    float projected_size_px; /* the projected diameter of the bounding sphere the LOD used */
} furrt_draw_stats;

/* Draws the asset into the current framebuffer. stats may be NULL.
 * A groomed asset (GROM and GSHP, FORMAT.md "Chunks added in version 2.2") draws its hairs
 * along the groomed centreline x(a) of FORMAT.md "The groomed hair": a shell at height h
 * (world z = h L) meets a hair at arc a = z / cos(theta) (g read at the fragment: the field is
 * smooth), and back-traces its root there: UV - J (a g) (J: the fur-UV offsets of the unit T
 * and B, per vertex: the triangles' dual bases on the vertex's T and B, interpolated), the
 * clump pull inverted about the nearest clump centre c (r = (x - k c) / (1 - k); only roots
 * whose own clump is c), less the curl's offset; the hair is drawn where a <= l and its
 * tapered cross-section covers. Fins are strips along the same centreline from the edge's
 * vertices; strands (.strands) follow it exactly. A groom that is straight everywhere, with
 * no clumps and no curl, draws exactly as no groom. With .motion, the groom's lean is the
 * spring's rest state ("motion" below), and the hair is the bent curve
 * root + L (c t N + t g + t^k (s - s_g)), g from the smooth frame, c = sqrt(1 - |g + s - s_g|^2):
 * leaning at rest, with the clump pull and the curl's offset added about it as about the
 * straight hair (in the rest frame). */
furrt_result furrt_draw(furrt *rt, const furrt_asset *asset, const furrt_draw_desc *desc,
                        furrt_draw_stats *stats);

/* --- motion -------------------------------------------------------------
 * A motion state belongs to one drawn instance of one asset: the same asset drawn three
 * times moving three ways has three states. It owns float textures laid out in the asset's
 * fur UV layout (resolution R x R, default 256):
 *   - the UV-space position pass: the mesh rasterised with gl_Position = uv * 2 - 1 writes,
 *     per texel, its world position and the world vectors dP/du, dP/dv (from the triangle's
 *     screen-space derivatives, exact per triangle); texels in the gutters take the values of
 *     the nearest covered texel within `dilate` texels, so that lookups at chart borders are
 *     valid. The last three position frames are kept.
 *   - the hair state per texel: the tip displacement s and its velocity, in the tangent
 *     plane, as coordinates (a, b) in the basis dP/du, dP/dv and relative to the hair length
 *     L (world tip displacement d = L (a dP/du + b dP/dv), |d| / L = |s| <= sin(bend_limit)).
 * furrt_motion_step() advances it by one frame (FURRT_MOTION_SPRING, the default):
 *     v_root  = first difference of the texel's world position (its mean velocity over the frame)
 *     dv_root = v_root - the previous frame's: the second difference over the last three
 *               position frames (translation, angular acceleration, centrifugal terms and
 *               deformation alike). The tip keeps its world velocity when the root's changes,
 *               so d' -= P'(dv_root), once, at the start of the frame's sub-steps (an impulse,
 *               centred where the change happened: no half-frame lag, whatever the frame
 *               rate; P' projects onto the tangent plane of that moment, the last frame's)
 *     f       = gravity + wind(t, p) - drag * v_root                 (world, per unit mass)
 *     d''     = P(f) - stiffness * (d - d_g) - 2 damping sqrt(stiffness) d'  (P: onto the tangent
 *               plane; d_g the groom's rest state, L (g.x T + g.y B) for a groomed asset
 *               (FORMAT.md "GROM"), written by the position pass, or made once in object
 *               space where the mesh is undeformed and the model a rotation times a uniform
 *               scale (d_g then follows the model); 0 otherwise)
 *   integrated in fixed sub-steps of `substep` seconds (implicit Euler: stable for any
 *   stiffness; a frame's left-over time is carried to the next), the bend clamped to
 *   bend_limit after each sub-step (measured from d_g; a groomed texel's |d| / L also within
 *   the larger of sin(bend_limit) and |d_g| / L; outward velocity removed), so the result does
 *   not depend
 *   on the frame rate and a long frame (a 0.5 s hitch) stays stable.
 *   FURRT_MOTION_REPORT is the original report's model for comparison: s = mix(s_prev,
 *   P(gravity + wind + p x alpha) / (stiffness L), report_blend) per frame, with p the texel's
 *   position relative to the object's origin and alpha the object's angular acceleration from
 *   its model matrices (so it sees rotation, not translation or deformation, and its
 *   smoothing depends on the frame rate).
 * furrt_draw() with .motion then, for a shell at height h and a texel of displacement s:
 *   the hair keeps its length: it rises to c = sqrt(1 - |s|^2) of it, so the shell meets the
 *   hair at parameter t = h / c; the root is back-traced, root UV = UV - L (a, b) t^k
 *   (k = curvature), the hair height and colour are read there, and the lighting uses the
 *   curve's direction c N + k t^(k-1) s. Fins become strips of PARM.fin_segments quads whose
 *   points are root + L (c t N + t^k s), s read at the fin vertex's UV: they bend with the
 *   shells. */
typedef enum furrt_motion_model {
    FURRT_MOTION_SPRING = 0, /* the damped spring driven by the root's acceleration (default) */
    FURRT_MOTION_REPORT = 1  /* F = F_external + p x Omega, blended with the previous frame */
} furrt_motion_model;

typedef struct furrt_motion_desc {
    uint32_t resolution; /* texels per side of the motion textures, 8..4096; 0 = 256 */
    uint32_t dilate;     /* gutter texels filled from their nearest covered neighbour, 0..8;
                            0 = 3 */
} furrt_motion_desc;

/* Makes a motion state for drawing `asset` (at rest: straight hair, or a groomed asset's groom;
 * no history). */
furrt_result furrt_motion_create(furrt *rt, const furrt_asset *asset,
                                 const furrt_motion_desc *desc, furrt_motion **out,
                                 furrt_error *err);
/* NULL is a no-op. Call with the context current. */
void furrt_motion_destroy(furrt *rt, furrt_motion *motion);

/* Straight hair (a groomed asset: its groom), at rest, no position history (the next step
 * starts from standstill). Deformed vertices stay. */
void furrt_motion_reset(furrt *rt, furrt_motion *motion);

/* Deforming meshes: the instance's vertex positions and normals (object space, f32[3] each,
 * the asset's vertex_count of each) for the next steps and draws, from the application's own
 * skinning or simulation; normals may be NULL (the asset's are kept). positions NULL goes back
 * to the asset's own vertices. Fins are then culled in the vertex shader only (the load-time
 * cluster bounds describe the rest pose). */
furrt_result furrt_motion_set_vertices(furrt *rt, furrt_motion *motion, const float *positions,
                                       const float *normals, uint32_t vertex_count,
                                       furrt_error *err);

typedef struct furrt_motion_params {
    furrt_motion_model model;
    float gravity[3];     /* world units/s^2; all 0 = (0, -9.81, 0) */
    bool no_gravity;      /* gravity off */
    float wind[3];        /* the air's push on the hair, world units/s^2; default none */
    float wind_gust;      /* 0..1: the wind's strength varies by up to this fraction, in gusts
                             that travel along it; default 0 (steady) */
    float wind_gust_hz;   /* gusts per second; 0 = 0.5 */
    float drag;           /* air drag against the root's velocity, 1/s; 0 = 1 */
    bool no_drag;         /* drag off */
    float stiffness;      /* spring, 1/s^2; 0 = 9.81 / (0.35 L): standard gravity across the
                             hair bends it by 35% of its length (L = the asset's hair length in
                             world units) */
    float damping;        /* damping ratio (1 = critical); 0 = 0.25 */
    float bend_limit;     /* largest bend from the normal, radians, 0..1.5; 0 = 1.05 (60 deg) */
    float curvature;      /* k: a hair at parameter t is displaced by t^k; 1..4; 0 = 2 */
    float substep;        /* seconds per sub-step, 1/2000..1/30; 0 = 1/240 */
    float max_frame_time; /* longer frames simulate this long (the derivatives still use the
                             true time), seconds; 0 = 1 */
    float report_blend;   /* FURRT_MOTION_REPORT: weight of the new value per frame, 0..1;
                             0 = 0.2 */
} furrt_motion_params;

typedef struct furrt_motion_step_desc {
    float model[16];           /* the instance's object-to-world matrix this frame; 0 = identity */
    float dt;                  /* seconds since the previous step (> 0) */
    furrt_motion_params params;
    const furrt_skin *skin;    /* skinned vertices for the position pass (the ones drawn this
                                  frame), so the hair feels the deformation; NULL = none */
} furrt_motion_step_desc;

/* Runs the position pass and advances the hair by dt (GL state: as furrt_draw() leaves it,
 * framebuffer binding, viewport and sRGB writes restored). */
furrt_result furrt_motion_step(furrt *rt, furrt_motion *motion,
                               const furrt_motion_step_desc *desc, furrt_error *err);

typedef enum furrt_motion_channel {
    FURRT_MOTION_POSITION = 1,      /* world position (xyz), w: 1 covered, 0.5 a gutter texel
                                       filled from its nearest covered one, 0 empty */
    FURRT_MOTION_PREV_POSITION = 2, /* the previous frame's (w 0 before there is one) */
    FURRT_MOTION_BASIS_U = 3,       /* dP/du (world units per UV unit), w: a of d_g / L (a
                                       groomed asset's rest state; 0 otherwise) */
    FURRT_MOTION_BASIS_V = 4,       /* dP/dv, w: b of d_g / L */
    FURRT_MOTION_STATE = 5,         /* a, b (displacement), va, vb (its velocity, per s) */
    FURRT_MOTION_DISPLACEMENT = 6,  /* s = d / L in world space (xyz), w: energy per unit mass,
                                       0.5 |d'|^2 + 0.5 stiffness |d|^2 - gravity . d */
    FURRT_MOTION_PREV_BASIS_U = 7,  /* the previous frame's dP/du (0 before there is one) */
    FURRT_MOTION_PREV_BASIS_V = 8
} furrt_motion_channel;

typedef struct furrt_motion_info {
    uint32_t resolution, dilate;
    uint32_t steps;         /* steps since creation or reset */
    uint32_t last_substeps; /* sub-steps the last step ran */
    double time;            /* simulated seconds since creation or reset */
    float hair_length;      /* L, world units (the asset's, times the model's scale) */
    float stiffness, damping, bend_limit, curvature; /* as resolved at the last step */
    bool deformed;          /* furrt_motion_set_vertices is in effect, or the last step's
                               position pass read a skin */
} furrt_motion_info;
void furrt_motion_get_info(const furrt_motion *motion, furrt_motion_info *info);

/* Reads a channel back: resolution^2 RGBA float texels, row 0 at v = 0 (GL's order), into
 * out (count floats, at least 4 * resolution^2). For tests and tools; it stalls the GPU. */
furrt_result furrt_motion_read(furrt *rt, const furrt_motion *motion,
                               furrt_motion_channel channel, float *out, size_t count,
                               furrt_error *err);

/* --- skinning -----------------------------------------------------------
 * A skinned asset (furbake bakes a skinned glTF into VJNT, VWGT and SKIN: FORMAT.md) is
 * deformed per drawn instance by linear blend skinning on the GPU: furrt_skin_update() runs
 * one vertex pass (transform feedback, no rasterisation) over the asset's rest-pose vertices,
 *     p' = M p,  n' = cof(M) n (normalised),  t' = M t (normalised, w kept),
 *     M  = sum over the vertex's 4 influences of weight_i * matrices[joint_i]
 * (cof(M) = det(M) M^-T, the cofactor matrix: right for normals under any invertible M), into
 * the skin's own vertex buffers. Draws and motion steps given the skin read those instead of
 * the asset's: the base mesh, the shells, the fins and the UV-space position pass all see the
 * same deformation, once per frame whatever the shell count. Assets and draws without a skin
 * pay nothing for it. The matrices are object space: world[j] * inverse_bind[j] per joint,
 * what furrt_clip_skinning() (furrt/clip.h) gives from an asset's clip; at the rest pose they
 * are all identity. Fin culling falls back to the vertex shader alone (the load-time cluster
 * bounds describe the rest pose), as for furrt_motion_set_vertices. */

/* Makes a skin for one drawn instance of a skinned asset (FURRT_ERR_ARGUMENT for an asset
 * without one); it starts at the rest pose. */
furrt_result furrt_skin_create(furrt *rt, const furrt_asset *asset, furrt_skin **out,
                               furrt_error *err);
/* NULL is a no-op. Call with the context current. */
void furrt_skin_destroy(furrt *rt, furrt_skin *skin);

/* Deforms the skin's vertices with joint_count (= the asset's) column-major matrices, 16
 * floats each (non-finite values are refused). GL state: as furrt_draw() leaves it. */
furrt_result furrt_skin_update(furrt *rt, furrt_skin *skin, const float *matrices,
                               uint32_t joint_count, furrt_error *err);

/* Reads the skinned vertices back (tests, tools; stalls the GPU): vertex_count * 3 floats
 * each into positions and normals, * 4 into tangents; any may be NULL. */
furrt_result furrt_skin_read(furrt *rt, const furrt_skin *skin, float *positions, float *normals,
                             float *tangents, furrt_error *err);

/* --- introspection (tests, tools) --------------------------------------- */
typedef enum furrt_gl_kind {
    FURRT_GL_BUFFER = 1,
    FURRT_GL_TEXTURE = 2,
    FURRT_GL_VERTEX_ARRAY = 3,
    FURRT_GL_PROGRAM = 4,     /* shaders are deleted once their program is linked */
    FURRT_GL_FRAMEBUFFER = 5
} furrt_gl_kind;

/* Calls fn for every GL object the runtime and its assets hold now. Returns how many. */
uint32_t furrt_enumerate_gl_objects(const furrt *rt,
                                    void (*fn)(void *user_data, furrt_gl_kind kind, uint32_t name),
                                    void *user_data);

#ifdef __cplusplus
}
#endif
#endif /* FURRT_FURRT_H */
