/* furrt_internal.h — the runtime's private types, shared by its source files. */
#ifndef FURRT_INTERNAL_H
#define FURRT_INTERNAL_H

#include "furrt/furrt.h"
#include "fur/fur.h"

#include <epoxy/gl.h>

/* Texture units, fixed for all programs (set once after linking). */
enum {
    FURRT_UNIT_HAIR = 0,
    FURRT_UNIT_BASE = 1,
    FURRT_UNIT_POS = 2, /* buffer texture over VPOS, R32F: 3 texels per vertex */
    FURRT_UNIT_NRM = 3, /* buffer texture over VNRM, R32F */
    FURRT_UNIT_TAN = 4, /* buffer texture over VTAN, RGBA32F */
    FURRT_UNIT_FINU = 5, /* buffer texture over the fin records, RGBA32UI: texel 4i = face0, va, vb,
                            flags; 4i+2 .w = face1 */
    FURRT_UNIT_FINF = 6, /* the same, RGBA32F: texels 4i+1..3 = n0|len, n1|-, uva|uvb (furrt_fin_record) */
    FURRT_UNIT_MSTATE = 7, /* motion: hair state (a, b, va, vb) */
    FURRT_UNIT_MDISP = 8,  /* motion: world displacement per hair length, energy */
    FURRT_UNIT_TIDX = 9,   /* buffer texture over TIDX, R32UI: deformed fins' face normals */
    FURRT_UNIT_GROOM = 10, /* groomed assets: GROM, the lean vector per texel (RG8) */
    FURRT_UNIT_DUV = 11,   /* groomed assets: buffer texture over the per-vertex UV map, RGBA32F */
    FURRT_UNIT_MTU = 12,   /* groomed assets with motion: dP/du | s_g.a, dP/dv | s_g.b */
    FURRT_UNIT_MTV = 13,
    FURRT_UNIT_ROOT = 14   /* the root map (roots.c): per HAIR texel its hair's root, RG16UI */
};

/* Vertex attribute locations of the mesh programs (and the skinning pass's joints, weights). */
enum { FURRT_ATTR_POS = 0, FURRT_ATTR_NRM = 1, FURRT_ATTR_TAN = 2, FURRT_ATTR_UV = 3,
       FURRT_ATTR_JOINTS = 4, FURRT_ATTR_WEIGHTS = 5,
       FURRT_ATTR_DUV = 6 /* groomed assets: the UV offsets of the unit T and B (asset.c) */,
       FURRT_ATTR_LEAN = 7 /* groomed assets whose lean is linear per triangle (groom.c) */ };

enum {
    FURRT_PROG_BASE,
    FURRT_PROG_SHELL,
    FURRT_PROG_FIN,
    FURRT_PROG_SHELL_MOTION, /* the same shaders compiled with FUR_MOTION */
    FURRT_PROG_FIN_MOTION,
    FURRT_PROG_MPOS,    /* motion: the UV-space position pass */
    FURRT_PROG_MDILATE, /* motion: gutter dilation */
    FURRT_PROG_MUPDATE, /* motion: the hair update */
    FURRT_PROG_SKIN,    /* skinning: linear blend skinning into transform feedback */
    FURRT_PROG_SHELL_GROOM, /* groomed assets (FUR_GROOM): the shells and fins along the */
    FURRT_PROG_FIN_GROOM,   /* groomed centreline (FORMAT.md "The groomed hair") */
    FURRT_PROG_STRANDS,     /* explicit strands (strands.c): straight, groomed, with motion */
    FURRT_PROG_STRANDS_GROOM,
    FURRT_PROG_STRANDS_MOTION,
    FURRT_PROG_SHELL_MOTION_GROOM, /* groomed assets with motion: the groom is the rest state */
    FURRT_PROG_FIN_MOTION_GROOM,
    FURRT_PROG_STRANDS_MOTION_GROOM,
    FURRT_PROG_MPOS_GROOM,         /* the position pass writing the groom's rest state */
    FURRT_PROG_MDILATE_REST,       /* the dilation carrying it into the bases */
    FURRT_PROG_COUNT
};
/* The groomed programs' variants (shaders.c): FUR_CLUMP and FUR_CURL compiled in only where the
 * asset's shape has them (a software GL runs both sides of a uniform branch). Variant 0, the
 * lean alone, is built with the rest in furrt_create; the others when an asset needs them.
 * FURRT_SHAPE_LEAN_VERTEX (FUR_LEAN_VERTEX): the shells take the lean from the vertices
 * (attribute FURRT_ATTR_LEAN) instead of the groom texture, where groom.c found it linear
 * over every triangle (and, clumped, every triangle small against a clump cell), and trace
 * back per vertex (without motion); it applies to the shell programs only. Where groom.c
 * found it so over only some triangles (furrt_asset.shell_split), those triangles' shells
 * draw so and the others' with the variant without it, motion or not (draw.c). */
enum { FURRT_SHAPE_CLUMP = 1, FURRT_SHAPE_CURL = 2, FURRT_SHAPE_LEAN_VERTEX = 4,
       FURRT_SHAPE_VARIANTS = 8 };

/* The per-draw uniform block (std140; mirrors FurFrame in shaders.c). */
typedef struct furrt_frame_ubo {
    float model[16];
    float view_proj[16];
    float normal_matrix[16]; /* mat3 padded to mat4 columns */
    float eye[4];            /* xyz eye position (world), w: 1 orthographic */
    float view_dir[4];       /* xyz toward the viewer (orthographic), w: fin fade width */
    float light_dir[4];      /* xyz toward the light, w: ambient */
    float light_color[4];    /* rgb, w: specular strength */
    float tint[4];           /* rgb, w: root shade */
    float spec[4];           /* x exponent, y shift, z taper, w hair length (object units) */
    float shells[4];         /* x 1/N, y fin band half width (object units), z fin segments, w band in radii */
    float motion[4];         /* x hair length (world units), y curvature exponent */
    float gshape[4];         /* groomed: x clump cell side (fur UV; 0 none), y clump, z curl (turns
                                per L), w curl radius (object units) */
    float gmisc[4];          /* groomed: x the seed's bits (u32), y the clump or curl phase cell's
                                side (fur UV); every asset: z HAIR's last level */
    float strand[4];         /* strands: x segments, y hair radius (object), z a pixel's world size
                                at clip w 1, w the model's scale */
} furrt_frame_ubo;

enum { FURRT_ASSET_BUFFERS = 11, FURRT_ASSET_TEXTURES = 11, FURRT_ASSET_VAOS = 3 };
enum { FURRT_BUF_POS, FURRT_BUF_NRM, FURRT_BUF_TAN, FURRT_BUF_UV, FURRT_BUF_IDX, FURRT_BUF_FINS,
       FURRT_BUF_JOINTS, FURRT_BUF_WEIGHTS /* skinned assets only (0 otherwise) */,
       FURRT_BUF_DUV /* groomed assets only (0 otherwise) */,
       FURRT_BUF_LEAN /* groomed assets with a lean per vertex only (0 otherwise) */,
       FURRT_BUF_SHELL_IDX /* the shells' split index buffer (groom.c; 0 unless split) */ };
enum { FURRT_TEX_HAIR, FURRT_TEX_BASE, FURRT_TEX_POS, FURRT_TEX_NRM, FURRT_TEX_TAN, FURRT_TEX_FINU,
       FURRT_TEX_FINF, FURRT_TEX_TIDX,
       FURRT_TEX_GROOM, FURRT_TEX_DUV /* groomed assets only (0 otherwise) */,
       FURRT_TEX_ROOT /* the root map (roots.c) */ };
enum { FURRT_VAO_MESH, FURRT_VAO_FINS /* no attributes: fins come from gl_VertexID */,
       FURRT_VAO_SKIN /* skinned assets: rest pose, joints and weights for the skinning pass */ };

/* Fin clusters (fins.c): consecutive FINS records culled together on the CPU per frame. */
#define FURRT_FIN_CLUSTER 8u
#define FURRT_FIN_MIN_DIHEDRAL 0.02f
typedef struct furrt_fin_cluster {
    float center[3], radius; /* bounding sphere of the edge midpoints (object space) */
    float axis[3], cone;     /* edge normals lie within `cone` radians of axis */
    float dihedral;          /* the largest per-fin bound factor (fins.c, fin_dihedral) */
} furrt_fin_cluster;

/* The runtime's lists of live objects (assets, skins, motion states; struct furrt): intrusive
 * and doubly linked through each object's own prev and next, newest first, like <sys/queue.h>'s
 * LIST_INSERT_HEAD and LIST_REMOVE. head is the list (rt->assets, ...), obj an object of its type. */
#define FURRT__LIST_PUSH(head, obj)                                                                \
    do {                                                                                           \
        (obj)->prev = NULL;                                                                        \
        (obj)->next = (head);                                                                      \
        if (head)                                                                                  \
            (head)->prev = (obj);                                                                  \
        (head) = (obj);                                                                            \
    } while (0)
/* Takes obj out of the list head; obj must be in it. */
#define FURRT__LIST_REMOVE(head, obj)                                                              \
    do {                                                                                           \
        if ((obj)->prev)                                                                           \
            (obj)->prev->next = (obj)->next;                                                       \
        else                                                                                       \
            (head) = (obj)->next;                                                                  \
        if ((obj)->next)                                                                           \
            (obj)->next->prev = (obj)->prev;                                                       \
        (obj)->prev = (obj)->next = NULL;                                                          \
    } while (0)

struct furrt_asset {
    furrt *rt;
    furrt_asset *prev, *next; /* the runtime's list of live assets */
    GLuint buffers[FURRT_ASSET_BUFFERS];
    GLuint textures[FURRT_ASSET_TEXTURES];
    GLuint vaos[FURRT_ASSET_VAOS];
    furrt_asset_info info;
    uint32_t index_count;
    uint32_t cluster_count;
    furrt_fin_cluster *clusters;
    GLint *run_first; /* per-frame scratch for glMultiDrawArrays, cluster_count long */
    int groomed;      /* GROM and GSHP: the shape below, the groom texture and UV map */
    int shape_variant; /* FURRT_SHAPE_* of the shape: which groomed programs draw it */
    uint32_t shell_split; /* FURRT_SHAPE_LEAN_VERTEX over only these first triangles of
                           * FURRT_BUF_SHELL_IDX (groom.c); 0: over all of them, or none */
    fur_shape shape;
    uint32_t seed;    /* PARM.seed: the clump hash's */
    GLuint strand_buf, strand_vao; /* the roots (strands.c), one instance each */
    uint32_t strand_count;
    uint32_t hair_levels; /* HAIR's mip levels (the root map's too) */
    GLsizei *run_count;
    fur_view skeleton;    /* its skin and clips for the clip sampler (skeleton.c), or all zero */
    void *skeleton_block; /* what skeleton's arrays live in, or NULL */
};

/* skeleton.c: keeps a copy of v's skin and clips in a->skeleton (none: all zero). */
furrt_result furrt__keep_skeleton(furrt *rt, furrt_asset *a, const fur_view *v);

/* vertices.c: a drawn instance's own vertex positions, normals and (skins) tangents, in a
 * vertex array with the asset's other streams (UVs, triangles), and buffer textures over
 * them for the fins: what a motion state's furrt_motion_set_vertices and a skin write into,
 * and what draws and position passes then read instead of the asset's. */
typedef struct furrt_vertices {
    GLuint vbo_pos, vbo_nrm, vbo_tan; /* vbo_tan 0: the asset's tangents */
    GLuint vao;
    GLuint tex_pos, tex_nrm, tex_tan; /* buffer textures: R32F, R32F, RGBA32F (tex_tan 0: the
                                         asset's) */
} furrt_vertices;
/* Makes the buffers (normals, and tangents when own_tangents, start as the asset's copies;
 * positions undefined) and the vertex array; restores the bindings it changes. */
void furrt__vertices_make(furrt_vertices *v, const furrt_asset *a, int own_tangents);
void furrt__vertices_release(furrt_vertices *v);

/* skin.c: a drawn instance's skinned vertices (furrt.h "skinning"). */
struct furrt_skin {
    furrt *rt;
    const furrt_asset *asset;
    furrt_skin *prev, *next; /* the runtime's list of live skins */
    furrt_vertices verts;
    GLuint joints_buf, joints_tex; /* the matrices: a buffer texture, RGBA32F, 4 texels per joint */
};
/* skin.c: destroys the skins of asset (all of them when asset is NULL). */
void furrt__destroy_skins(furrt *rt, const furrt_asset *asset);

/* The vertices a draw or a position pass reads: the skin's, else the motion state's own
 * (furrt_motion_set_vertices), else NULL (the asset's). */
const furrt_vertices *furrt__deformed(const furrt_skin *skin, const furrt_motion *motion);

/* motion.c: a drawn instance's motion state (furrt.h "motion"). */
enum {
    FURRT_MTEX_RAW_POS, FURRT_MTEX_RAW_TU, FURRT_MTEX_RAW_TV, /* the position pass, undilated */
    FURRT_MTEX_POS0, FURRT_MTEX_POS1, FURRT_MTEX_POS2,         /* dilated positions: a ring of 3 */
    FURRT_MTEX_TU0, FURRT_MTEX_TU1,                            /* dilated dP/du: this frame's */
    FURRT_MTEX_TV0, FURRT_MTEX_TV1,                            /* and the last (dP/dv alike) */
    FURRT_MTEX_STATE0, FURRT_MTEX_STATE1,                      /* hair state, ping-pong */
    FURRT_MTEX_DISP,                                           /* world displacement, energy */
    FURRT_MTEX_COUNT
};
enum { FURRT_MFBO_RAW, FURRT_MFBO_DILATE, FURRT_MFBO_UPDATE, FURRT_MFBO_COUNT };

struct furrt_motion {
    furrt *rt;
    const furrt_asset *asset;
    furrt_motion *prev, *next; /* the runtime's list of live motion states */
    uint32_t res, dilate;
    GLuint tex[FURRT_MTEX_COUNT];
    GLuint fbo[FURRT_MFBO_COUNT];
    furrt_vertices verts;    /* deformed vertices (made on the first furrt_motion_set_vertices) */
    GLuint vao_empty;        /* full-screen passes */
    int deformed;            /* verts are in effect */
    int skinned;             /* the last step's position pass read a skin's vertices */
    GLuint rest;             /* groomed assets: the position pass's s_g, undilated (RG32F) */
    int rest_object;         /* rest holds s_g of the undeformed mesh in object space */
    int ring;                /* slot (0..2) of the newest position frame */
    int history;             /* position frames known, 0..3 */
    int basis;               /* 0 or 1: which TU/TV pair holds this frame's basis */
    int state;               /* 0 or 1: which STATE texture holds the current state */
    double time, carry;      /* simulated time; time not yet simulated (< one sub-step) */
    float dt_prev;
    uint32_t steps, last_substeps;
    float rot[2][9];         /* the model's rotation at the last two steps (report model) */
    float omega_prev[3];     /* angular velocity at the last step */
    float hair_length;       /* L at the last step (world) */
    float scale;             /* the model's scale at the last step */
    float stiffness, damping, bend_limit, curvature;
};

struct furrt {
    furrt_logger logger;
    furrt_allocator allocator;
    GLuint programs[FURRT_PROG_COUNT];
    GLuint shaped[FURRT_SHAPE_VARIANTS - 1][FURRT_PROG_COUNT]; /* variants 1..7, groomed only */
    GLuint ubo;
    GLint max_texture_size, max_texture_buffer_texels;
    int s3tc_srgb;           /* BC1 sRGB levels go to GL as they are (else decoded: asset.c) */
    int groom_per_fragment;  /* FURRT_GROOM_PER_FRAGMENT: no per-vertex lean (groom.c) */
    furrt_asset *assets;
    furrt_motion *motions;
    furrt_skin *skins;
};

void *furrt__alloc(const furrt_allocator *a, size_t size);
void furrt__free(const furrt_allocator *a, void *p);

/* Logs (when a logger is set) and, for errors, fills err (may be NULL); returns code. The
 * message is formatted by fur/message.h (up to 1023 bytes), cut again to err's buffer. */
furrt_result furrt__fail(const furrt_logger *log, furrt_error *err, furrt_result code,
                         furrt_log_id id, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void furrt__log(const furrt_logger *log, furrt_log_level level, furrt_log_id id, const char *fmt,
                ...) __attribute__((format(printf, 4, 5)));

/* Descriptor fields: 0 means the default. */
static inline int furrt__all_zero(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (v[i] != 0.0f)
            return 0;
    return 1;
}
static inline float furrt__or_default(float v, float d) { return v != 0.0f ? v : d; }
/* v clamped to [lo, hi] (NaN to lo), with a FURRT_LOGID_PARAM_CLAMPED warning naming the call
 * and the parameter when it changes. */
float furrt__clampf(const furrt *rt, const char *call, const char *what, float v, float lo,
                    float hi);

/* Drains GL errors; returns the first (GL_NO_ERROR when none). */
GLenum furrt__gl_error(void);
const char *furrt__gl_error_name(GLenum e);

/* fins.c */
/* What the fin vertex shader reads per fin (4 texels of 16 bytes): the FINS entry's vertices
 * and flags, the edge's two faces (face1 = face0 on a boundary: a deformed mesh's fins
 * recompute their normals from them), and what FORMAT.md "FINS entries" derives from EDGE,
 * TIDX, VPOS, VNRM and VUVF: the unit normals of the edge's faces (n1 = n0 on a boundary),
 * the edge's length and the fur UVs of va and vb. */
typedef struct furrt_fin_record {
    uint32_t face0, va, vb, flags;
    float n0[3], length;
    float n1[3];
    uint32_t face1;
    float uva[2], uvb[2];
} furrt_fin_record;
_Static_assert(sizeof(furrt_fin_record) == 64, "a fin record is 4 texels of 16 bytes");
/* Fin i's record from an opened (checked) asset. */
void furrt__fin_record(const fur_view *v, uint32_t i, furrt_fin_record *out);
/* Makes every fin's record into the asset's fin buffer (a->buffers[FURRT_BUF_FINS], made
 * 64 * fin_count bytes long without data), block by block, and the clusters from the same
 * records. */
furrt_result furrt__build_fin_clusters(furrt *rt, furrt_asset *a, const fur_view *v);
/* Fills a->run_first/run_count with the vertex ranges of the clusters that may show a fin;
 * returns the fins in them, *runs the number of ranges. */
uint32_t furrt__select_fins(const furrt_asset *a, const float model[16], const float eye_world[3],
                            const float toward_viewer[3], int ortho, float fade, GLsizei per_fin,
                            uint32_t *runs);

/* groom.c: a groomed asset's (GROM and GSHP) groom texture, its per-vertex UV map (the fur-UV
 * offsets of the unit T and B: vertex attribute FURRT_ATTR_DUV and buffer texture
 * FURRT_TEX_DUV) and shape; nothing for other assets. FURRT_ERR_NOMEM when scratch fails. */
furrt_result furrt__upload_groom(furrt *rt, furrt_asset *a, const fur_view *v);
/* Binds a groomed asset's per-vertex attributes (the UV map, the lean where it is per vertex)
 * into the bound vertex array: the asset's own, and the deformed vertices' (vertices.c). */
void furrt__bind_groom_attribs(const furrt_asset *a);

/* strands.c: finds the hairs' roots in HAIR's level 0 and places them on the mesh into
 * a->strand_buf / strand_vao / strand_count. FURRT_ERR_NOMEM when scratch fails. */
furrt_result furrt__build_strands(furrt *rt, furrt_asset *a, const fur_view *v);
/* Is HAIR level-0 texel (x, y) (w x h texels t, RG8) its hair's root (strands.c). */
int furrt__hair_is_root(const uint8_t *t, int w, int h, int x, int y);

/* roots.c: the root map FURRT_TEX_ROOT over HAIR's levels. FURRT_ERR_NOMEM when scratch
 * fails. */
furrt_result furrt__upload_roots(furrt *rt, furrt_asset *a, const fur_view *v);

/* motion.c: destroys the motion states of asset (all of them when asset is NULL). */
void furrt__destroy_motions(furrt *rt, const furrt_asset *asset);

/* glsl_groom.c, glsl_motion.c: GLSL sources shaders.c compiles (each after the common header,
 * the shading and the groom's functions where a program includes them). */
extern const char furrt__groom_src[], furrt__strand_vs[], furrt__strand_fs[];
extern const char furrt__mpos_vs[], furrt__mpos_fs[], furrt__fullscreen_vs[], furrt__mdilate_fs[],
    furrt__mupdate_fs[];

/* shaders.c: builds the three programs into rt->programs (once, in furrt_create). */
furrt_result furrt__build_programs(furrt *rt, furrt_error *err);
/* Builds the groomed programs of shape variant `variant` (FURRT_SHAPE_*) unless built. */
furrt_result furrt__build_shape_programs(furrt *rt, int variant, furrt_error *err);
/* The program `which` for an asset of shape variant `variant` (0 for ungroomed programs). */
GLuint furrt__program(const furrt *rt, int which, int variant);
void furrt__delete_programs(furrt *rt);

#endif
