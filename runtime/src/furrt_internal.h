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
    FURRT_UNIT_FINU = 5, /* buffer texture over FINS, RGBA32UI: texel 4i = edge, va, vb, flags */
    FURRT_UNIT_FINF = 6  /* buffer texture over FINS, RGBA32F: texels 4i+1..3 = n0|len, n1|-, uva|uvb */
};

/* Vertex attribute locations of the mesh programs. */
enum { FURRT_ATTR_POS = 0, FURRT_ATTR_NRM = 1, FURRT_ATTR_TAN = 2, FURRT_ATTR_UV = 3 };

enum { FURRT_PROG_BASE = 0, FURRT_PROG_SHELL = 1, FURRT_PROG_FIN = 2, FURRT_PROG_COUNT = 3 };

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
} furrt_frame_ubo;

enum { FURRT_ASSET_BUFFERS = 6, FURRT_ASSET_TEXTURES = 7, FURRT_ASSET_VAOS = 2 };
enum { FURRT_BUF_POS, FURRT_BUF_NRM, FURRT_BUF_TAN, FURRT_BUF_UV, FURRT_BUF_IDX, FURRT_BUF_FINS };
enum { FURRT_TEX_HAIR, FURRT_TEX_BASE, FURRT_TEX_POS, FURRT_TEX_NRM, FURRT_TEX_TAN, FURRT_TEX_FINU,
       FURRT_TEX_FINF };
enum { FURRT_VAO_MESH, FURRT_VAO_FINS /* no attributes: fins come from gl_VertexID */ };

/* Fin clusters (fins.c): consecutive FINS records culled together on the CPU per frame. */
#define FURRT_FIN_CLUSTER 8u
#define FURRT_FIN_MIN_DIHEDRAL 0.02f
typedef struct furrt_fin_cluster {
    float center[3], radius; /* bounding sphere of the edge midpoints (object space) */
    float axis[3], cone;     /* edge normals lie within `cone` radians of axis */
    float dihedral;          /* the largest per-fin bound factor (fins.c, fin_dihedral) */
} furrt_fin_cluster;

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
    GLsizei *run_count;
};

struct furrt {
    furrt_logger logger;
    furrt_allocator allocator;
    GLuint programs[FURRT_PROG_COUNT];
    GLuint ubo;
    GLint max_texture_size, max_texture_buffer_texels;
    furrt_asset *assets;
};

void *furrt__alloc(const furrt_allocator *a, size_t size);
void furrt__free(const furrt_allocator *a, void *p);

/* Logs (when a logger is set) and, for errors, fills err (may be NULL); returns code. */
furrt_result furrt__fail(const furrt_logger *log, furrt_error *err, furrt_result code,
                         furrt_log_id id, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void furrt__log(const furrt_logger *log, furrt_log_level level, furrt_log_id id, const char *fmt,
                ...) __attribute__((format(printf, 4, 5)));

/* Drains GL errors; returns the first (GL_NO_ERROR when none). */
GLenum furrt__gl_error(void);
const char *furrt__gl_error_name(GLenum e);

/* fins.c */
furrt_result furrt__build_fin_clusters(furrt *rt, furrt_asset *a, const fur_view *v);
/* Fills a->run_first/run_count with the vertex ranges of the clusters that may show a fin;
 * returns the fins in them, *runs the number of ranges. */
uint32_t furrt__select_fins(const furrt_asset *a, const float model[16], const float eye_world[3],
                            const float toward_viewer[3], int ortho, float fade, GLsizei per_fin,
                            uint32_t *runs);

/* shaders.c: builds the three programs into rt->programs (once, in furrt_create). */
furrt_result furrt__build_programs(furrt *rt, furrt_error *err);
void furrt__delete_programs(furrt *rt);

#endif
