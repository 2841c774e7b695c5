/* furrt/furrt.h — furbake's lean OpenGL runtime: draws shell-and-fin fur from a .fur asset.
 *
 * WHAT IT DOES
 *   Loads a .fur asset (formats/FORMAT.md) through the checked formats/ reader and
 *   uploads it to OpenGL straight from the bytes read (a file is read, not mapped): vertex buffers, the fin records
 *   and the two textures, with no per-vertex work on the CPU. Each furrt_draw() then
 *   draws, in this order:
 *     1. the opaque base mesh (depth writes on);
 *     2. fins, in one draw: a strip of quads per FINS record (one while the hairs stand
 *        straight, as today; PARM.fin_segments once the motion bends them), built in
 *        the vertex shader from gl_VertexID (fin and corner) reading the records and
 *        vertices through buffer textures over the uploaded buffers; each fin shows the hairs of
 *        a band of the hair-height texture along its edge, projected onto it, and fades
 *        in only near the silhouette (edge normal against the view direction), so fins
 *        and shells never show the same hair twice. Fins facing the viewer are dropped:
 *        clusters of 8 fins by a CPU test per frame against bounds computed once at
 *        load (a read over FINS and VPOS: the one CPU pass at load, because a software GL
 *        cannot afford the fin vertex shader for every fin), single fins in the vertex
 *        shader; they cost no fragments. The fins go before the shells: they fill the
 *        gaps between the shells where those are seen edge-on, and the shells in front
 *        of a fin (which write no depth) cover it, as hair in front would;
 *     3. N shells, inner to outer, in one instanced draw: shell i is the mesh pushed
 *        out along its normals by h * hair_length * length_scale, h = (i+1)/N; a
 *        fragment lives where the hair-height texture says a hair at least h tall
 *        stands and the hair's tapered cross-section (the texture's distance channel)
 *        covers it; soft edges by blending (depth test on, depth writes off) or by
 *        alpha-to-coverage (multisampled targets).
 *   Colour: the base colour texture at the hair's root, lit with Kajiya-Kay (1989)
 *   along the hair direction T (today the surface normal: hairs stand straight):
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
 *   context), load anything but .fur files, sort transparent objects for you, or move
 *   the fur (the motion texture arrives later; the shell and fin shaders take the hair
 *   direction from one place so that it can bend).
 *
 * STEP BY STEP
 *   1. Make an OpenGL 3.3 core context current (libepoxy resolves the entry points).
 *   2. furrt *rt; furrt_create(&(furrt_desc){ .logger.func = my_log }, &rt, &err);
 *      compiles the built-in shaders once.
 *   3. furrt_asset *a; furrt_asset_load(rt, &(furrt_asset_desc){ .path = "cat.fur" }, &a, &err);
 *      On a corrupt file this returns FURRT_ERR_ASSET and err.message is the formats
 *      reader's message (file, chunk, element).
 *   4. Per frame: furrt_draw(rt, a, &(furrt_draw_desc){ .view = V, .proj = P,
 *      .shell_count = 48 }, NULL); every field left 0 takes the default given beside it.
 *   5. furrt_asset_destroy(rt, a); furrt_destroy(rt); with the context still current:
 *      every GL object the runtime made is deleted.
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
 *   off, the active texture unit GL_TEXTURE0; texture units 0..6 may hold its textures.
 *   furrt_asset_load() restores the pixel-unpack state it changes.
 *
 * Matrices are column-major float[16] (OpenGL's and cglm's layout). The header
 * compiles as C and as C++.
 */
#ifndef FURRT_FURRT_H
#define FURRT_FURRT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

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

typedef struct furrt_desc {
    furrt_logger logger;       /* default: silent */
    furrt_allocator allocator; /* default: malloc / free */
} furrt_desc;

/* Creates the runtime on the current GL context and compiles its shaders (once).
 * desc may be NULL (all defaults). *out is NULL on failure. */
furrt_result furrt_create(const furrt_desc *desc, furrt **out, furrt_error *err);

/* Deletes every GL object the runtime made (assets still alive included, with a
 * FURRT_LOGID_ASSETS_ALIVE warning). Call with the same context current. NULL is a no-op. */
void furrt_destroy(furrt *rt);

/* --- assets ------------------------------------------------------------- */
typedef struct furrt_asset_desc {
    const char *path;   /* a .fur file (mapped, uploaded, unmapped); or: */
    const void *data;   /* a .fur in memory, size bytes (read in place, not kept) */
    size_t size;
    const char *name;   /* names the memory asset in messages (default "memory") */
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
    float fin_band;          /* half width of the band of hairs a fin shows, in hair radii; 0 = 3 */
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
} furrt_draw_desc;

typedef struct furrt_draw_stats {
    uint32_t shells;         /* shells drawn (after the LOD) */
    uint32_t fins;           /* fins submitted after the per-cluster test (the vertex shader
                                drops the faded ones among them) */
    uint32_t draw_calls;
    float projected_size_px; /* the projected diameter of the bounding sphere the LOD used */
} furrt_draw_stats;

/* Draws the asset into the current framebuffer. stats may be NULL. */
furrt_result furrt_draw(furrt *rt, const furrt_asset *asset, const furrt_draw_desc *desc,
                        furrt_draw_stats *stats);

/* --- introspection (tests, tools) --------------------------------------- */
typedef enum furrt_gl_kind {
    FURRT_GL_BUFFER = 1,
    FURRT_GL_TEXTURE = 2,
    FURRT_GL_VERTEX_ARRAY = 3,
    FURRT_GL_PROGRAM = 4      /* shaders are deleted once their program is linked */
} furrt_gl_kind;

/* Calls fn for every GL object the runtime and its assets hold now. Returns how many. */
uint32_t furrt_enumerate_gl_objects(const furrt *rt,
                                    void (*fn)(void *user_data, furrt_gl_kind kind, uint32_t name),
                                    void *user_data);

#ifdef __cplusplus
}
#endif
#endif /* FURRT_FURRT_H */
