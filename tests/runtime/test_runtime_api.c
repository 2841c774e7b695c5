/* test_runtime_api.c — the runtime's contract: every GL object released (counted by
 * wrapping libepoxy's entry points, and by glIs* on the names), corrupt assets refused with
 * the reader's message and no GL object left behind, logger ids, parameter clamps, the LOD,
 * no context, memory assets, the allocator, alpha-to-coverage on a multisampled target. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "fur/fur.h"
#include "furrt_internal.h"
#include "harness.h"

#include <stb_image_write.h>

#define SIZE 64

/* --- GL object ledger: libepoxy calls through public function pointers; wrapping them
 * sees every object the runtime creates and deletes. --- */
enum { K_BUFFER, K_TEXTURE, K_VAO, K_PROGRAM, K_SHADER, K_COUNT };
#define MAX_LIVE 4096
static struct { int kind; GLuint name; } live[MAX_LIVE];
static int live_count, created[K_COUNT];

static void ledger_add(int kind, GLuint name)
{
    if (!name)
        return;
    assert_true(live_count < MAX_LIVE);
    live[live_count].kind = kind;
    live[live_count].name = name;
    live_count++;
    created[kind]++;
}

static void ledger_remove(int kind, GLuint name)
{
    for (int i = 0; i < live_count; i++)
        if (live[i].kind == kind && live[i].name == name) {
            live[i] = live[--live_count];
            return;
        }
}

static PFNGLGENBUFFERSPROC real_gen_buffers;
static PFNGLDELETEBUFFERSPROC real_delete_buffers;
static PFNGLGENTEXTURESPROC real_gen_textures;
static PFNGLDELETETEXTURESPROC real_delete_textures;
static PFNGLGENVERTEXARRAYSPROC real_gen_vaos;
static PFNGLDELETEVERTEXARRAYSPROC real_delete_vaos;
static PFNGLCREATEPROGRAMPROC real_create_program;
static PFNGLDELETEPROGRAMPROC real_delete_program;
static PFNGLCREATESHADERPROC real_create_shader;
static PFNGLDELETESHADERPROC real_delete_shader;

#define WRAP_GEN(fn, real, kind)                                 \
    static void APIENTRY fn(GLsizei n, GLuint *names)            \
    {                                                            \
        real(n, names);                                          \
        for (GLsizei i = 0; i < n; i++)                          \
            ledger_add(kind, names[i]);                          \
    }
#define WRAP_DEL(fn, real, kind)                                 \
    static void APIENTRY fn(GLsizei n, const GLuint *names)      \
    {                                                            \
        for (GLsizei i = 0; i < n; i++)                          \
            ledger_remove(kind, names[i]);                       \
        real(n, names);                                          \
    }
WRAP_GEN(wrap_gen_buffers, real_gen_buffers, K_BUFFER)
WRAP_DEL(wrap_delete_buffers, real_delete_buffers, K_BUFFER)
WRAP_GEN(wrap_gen_textures, real_gen_textures, K_TEXTURE)
WRAP_DEL(wrap_delete_textures, real_delete_textures, K_TEXTURE)
WRAP_GEN(wrap_gen_vaos, real_gen_vaos, K_VAO)
WRAP_DEL(wrap_delete_vaos, real_delete_vaos, K_VAO)

static GLuint APIENTRY wrap_create_program(void)
{
    GLuint p = real_create_program();
    ledger_add(K_PROGRAM, p);
    return p;
}
static void APIENTRY wrap_delete_program(GLuint p)
{
    ledger_remove(K_PROGRAM, p);
    real_delete_program(p);
}
static GLuint APIENTRY wrap_create_shader(GLenum type)
{
    GLuint s = real_create_shader(type);
    ledger_add(K_SHADER, s);
    return s;
}
static void APIENTRY wrap_delete_shader(GLuint s)
{
    ledger_remove(K_SHADER, s);
    real_delete_shader(s);
}

static void ledger_install(void)
{
    /* libepoxy's pointers start at resolver stubs that overwrite themselves on the first
     * call: call each once so they hold the driver's functions, then wrap those. */
    GLuint b = 0, t = 0, v = 0;
    glGenBuffers(1, &b);
    glDeleteBuffers(1, &b);
    glGenTextures(1, &t);
    glDeleteTextures(1, &t);
    glGenVertexArrays(1, &v);
    glDeleteVertexArrays(1, &v);
    glDeleteProgram(glCreateProgram());
    glDeleteShader(glCreateShader(GL_VERTEX_SHADER));
    real_gen_buffers = epoxy_glGenBuffers, epoxy_glGenBuffers = wrap_gen_buffers;
    real_delete_buffers = epoxy_glDeleteBuffers, epoxy_glDeleteBuffers = wrap_delete_buffers;
    real_gen_textures = epoxy_glGenTextures, epoxy_glGenTextures = wrap_gen_textures;
    real_delete_textures = epoxy_glDeleteTextures, epoxy_glDeleteTextures = wrap_delete_textures;
    real_gen_vaos = epoxy_glGenVertexArrays, epoxy_glGenVertexArrays = wrap_gen_vaos;
    real_delete_vaos = epoxy_glDeleteVertexArrays, epoxy_glDeleteVertexArrays = wrap_delete_vaos;
    real_create_program = epoxy_glCreateProgram, epoxy_glCreateProgram = wrap_create_program;
    real_delete_program = epoxy_glDeleteProgram, epoxy_glDeleteProgram = wrap_delete_program;
    real_create_shader = epoxy_glCreateShader, epoxy_glCreateShader = wrap_create_shader;
    real_delete_shader = epoxy_glDeleteShader, epoxy_glDeleteShader = wrap_delete_shader;
}

static void ledger_reset(void)
{
    live_count = 0;
    memset(created, 0, sizeof created);
}

/* --- logger that records message ids --- */
typedef struct log_record {
    int count[FURRT_LOGID_COUNT_];
    char last[FURRT_LOGID_COUNT_][512];
} log_record;

static void record_log(void *user, furrt_log_level level, furrt_log_id id, const char *msg)
{
    (void)level;
    log_record *r = user;
    assert_true(id > 0 && id < FURRT_LOGID_COUNT_);
    r->count[id]++;
    snprintf(r->last[id], sizeof r->last[id], "%s", msg);
}

static char sphere_path[1024];

/* --- names the runtime reports, checked with glIs* --- */
typedef struct names {
    int n;
    furrt_gl_kind kind[256];
    GLuint name[256];
} names;

static void collect(void *user, furrt_gl_kind kind, uint32_t name)
{
    names *s = user;
    assert_true(s->n < 256);
    s->kind[s->n] = kind;
    s->name[s->n] = name;
    s->n++;
}

static int gl_is(furrt_gl_kind kind, GLuint name)
{
    switch (kind) {
    case FURRT_GL_BUFFER: return glIsBuffer(name);
    case FURRT_GL_TEXTURE: return glIsTexture(name);
    case FURRT_GL_VERTEX_ARRAY: return glIsVertexArray(name);
    case FURRT_GL_PROGRAM: return glIsProgram(name);
    case FURRT_GL_FRAMEBUFFER: return glIsFramebuffer(name);
    }
    return -1;
}

static furrt_draw_desc ortho_desc(void)
{
    furrt_draw_desc d = {.shell_count = 8};
    harness_ortho(&d, 1.4f);
    return d;
}

static void test_every_gl_object_released(void **state)
{
    (void)state;
    ledger_reset();
    log_record log;
    memset(&log, 0, sizeof log);
    furrt *rt = NULL;
    furrt_error err;
    assert_int_equal(furrt_create(&(furrt_desc){.logger = {record_log, &log}}, &rt, &err), FURRT_OK);
    /* Shaders are deleted once linked: 19 programs (base, shell, fin, the motion variants of
     * shell and fin, the three motion passes and the groomed assets' dilation, the vertex-only
     * skinning pass, the groomed shell and fin, the strands straight, groomed and with
     * motion, the groomed motion shell, fin and strands, the groomed position pass) and 1
     * uniform buffer remain. */
    assert_int_equal(created[K_SHADER], 37);
    assert_int_equal(live_count, 20);
    furrt_asset *a = NULL, *b = NULL;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &a, &err), FURRT_OK);
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &b, &err), FURRT_OK);
    assert_int_equal(log.count[FURRT_LOGID_ASSET_LOADED], 2);
    furrt_draw_desc d = ortho_desc();
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    assert_int_equal(harness_render(rt, b, &d, NULL), FURRT_OK);

    /* Per asset: 7 buffers (4 vertex streams, indices, fins, the strands' roots), 9 textures
     * (hair, its root map, base and six buffer textures: positions, normals, tangents, fin
     * records twice, triangles), 3 vertex arrays (mesh, fins, strands; an unskinned asset has no joint,
     * weight or skinning objects; an uncombed, unclumped, uncurled bake's groom draws as none,
     * without a groom texture or UV map). */
    assert_int_equal(live_count, 20 + 2 * 19);
    names before = {0};
    assert_int_equal(furrt_enumerate_gl_objects(rt, collect, &before), (uint32_t)live_count);
    for (int i = 0; i < before.n; i++)
        assert_int_equal(gl_is(before.kind[i], before.name[i]), GL_TRUE);

    furrt_asset_destroy(rt, a);
    assert_int_equal(live_count, 20 + 19);
    furrt_destroy(rt); /* b still alive: freed with a warning */
    assert_int_equal(log.count[FURRT_LOGID_ASSETS_ALIVE], 1);
    assert_int_equal(log.count[FURRT_LOGID_GL_ERROR], 0);
    print_message("created %d buffers, %d textures, %d vertex arrays, %d programs, %d shaders; "
                  "%d alive after destroy\n",
                  created[K_BUFFER], created[K_TEXTURE], created[K_VAO], created[K_PROGRAM],
                  created[K_SHADER], live_count);
    assert_int_equal(live_count, 0);
    for (int i = 0; i < before.n; i++)
        assert_int_equal(gl_is(before.kind[i], before.name[i]), GL_FALSE);
    assert_int_equal(glGetError(), GL_NO_ERROR);
}

static const char *write_corrupt(const char *name, long offset, long truncate_to)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", H.work, name);
    FILE *in = fopen(sphere_path, "rb"), *out = fopen(path, "wb");
    assert_non_null(in);
    assert_non_null(out);
    long i = 0;
    int c;
    while ((c = fgetc(in)) != EOF && (truncate_to < 0 || i < truncate_to)) {
        fputc(i == offset ? c ^ 0x5A : c, out);
        i++;
    }
    fclose(in);
    fclose(out);
    return path;
}

static void test_corrupt_assets_refused(void **state)
{
    (void)state;
    log_record log;
    memset(&log, 0, sizeof log);
    furrt *rt = NULL;
    assert_int_equal(furrt_create(&(furrt_desc){.logger = {record_log, &log}}, &rt, NULL), FURRT_OK);
    ledger_reset();
    struct { const char *name; long offset, truncate; int fur_code; } cases[] = {
        {"flipped.fur", 5000, -1, FUR_ERR_CHECKSUM},
        {"truncated.fur", -1, 3000, FUR_ERR_TRUNCATED},
        {"magic.fur", 1, -1, FUR_ERR_MAGIC},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *path = write_corrupt(cases[k].name, cases[k].offset, cases[k].truncate);
        furrt_asset *a = (furrt_asset *)1;
        furrt_error err;
        assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = path}, &a, &err),
                         FURRT_ERR_ASSET);
        assert_null(a);
        assert_int_equal(err.code, FURRT_ERR_ASSET);
        assert_int_equal(err.fur_code, cases[k].fur_code);
        assert_non_null(strstr(err.message, cases[k].name)); /* the reader names the file */
        assert_string_equal(log.last[FURRT_LOGID_ASSET_OPEN], err.message);
        print_message("%s: %s\n", cases[k].name, err.message);
    }
    furrt_asset *a = NULL;
    furrt_error err;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = "/nonexistent/x.fur"}, &a, &err),
                     FURRT_ERR_ASSET);
    assert_int_equal(err.fur_code, FUR_ERR_IO);
    /* Garbage in memory. */
    static const uint8_t junk[100] = {0x89, 'F', 'U', 'R'};
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.data = junk, .size = sizeof junk,
                                                              .name = "junk"}, &a, &err),
                     FURRT_ERR_ASSET);
    assert_non_null(strstr(err.message, "junk"));
    assert_int_equal(log.count[FURRT_LOGID_ASSET_OPEN], 5);
    assert_int_equal(created[K_BUFFER] + created[K_TEXTURE] + created[K_VAO], 0);
    furrt_destroy(rt);
}

typedef struct alloc_counts {
    int allocs, frees;
} alloc_counts;

static void *alloc_counted(size_t size, void *user)
{
    ((alloc_counts *)user)->allocs++;
    return malloc(size);
}

static void free_counted(void *p, void *user)
{
    ((alloc_counts *)user)->frees++;
    free(p);
}

static void test_memory_asset_and_allocator(void **state)
{
    (void)state;
    FILE *f = fopen(sphere_path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *bytes = malloc((size_t)size);
    assert_int_equal(fread(bytes, 1, (size_t)size, f), (size_t)size);
    fclose(f);

    alloc_counts c = {0, 0};
    furrt_allocator al = {
        .alloc_fn = NULL, .free_fn = NULL, .user_data = &c,
    };
    /* Only one of the two: refused. */
    al.free_fn = free_counted;
    furrt *rt = NULL;
    furrt_error err;
    assert_int_equal(furrt_create(&(furrt_desc){.allocator = al}, &rt, &err), FURRT_ERR_ARGUMENT);
    al.alloc_fn = alloc_counted;
    assert_int_equal(furrt_create(&(furrt_desc){.allocator = al}, &rt, &err), FURRT_OK);
    furrt_asset *a = NULL;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.data = bytes, .size = (size_t)size},
                                      &a, &err),
                     FURRT_OK);
    /* From an asset the formats reader opened: uploaded from it, left open for the caller
     * (still readable after the load), and only one source at a time. */
    fur_asset *fa = NULL;
    fur_error fe;
    assert_int_equal(fur_open_memory(bytes, (size_t)size, 0, "api.fur", &fa, &fe), FUR_OK);
    furrt_asset *b = NULL;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.asset = fa, .data = bytes, .size = (size_t)size},
                                      &b, &err), FURRT_ERR_ARGUMENT);
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.asset = fa}, &b, &err), FURRT_OK);
    assert_int_equal(fur_asset_view(fa)->params->triangle_count, 2 * 48 * 24 - 2 * 48);
    furrt_asset_info binfo;
    furrt_asset_get_info(b, &binfo);
    assert_int_equal(binfo.triangle_count, 2 * 48 * 24 - 2 * 48);
    fur_close(fa);
    furrt_asset_destroy(rt, b);
    free(bytes); /* uploaded: the runtime keeps no pointer into it */
    furrt_asset_info info;
    furrt_asset_get_info(a, &info);
    assert_int_equal(info.triangle_count, 2 * 48 * 24 - 2 * 48);
    assert_int_equal(info.fin_segments, 4);
    furrt_draw_desc d = ortho_desc();
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    int covered = 0;
    for (int k = 0; k < SIZE * SIZE; k++)
        covered += H.img[4 * k + 3] > 0.5f;
    assert_true(covered > SIZE * SIZE / 4);
    furrt_asset_destroy(rt, a);
    furrt_destroy(rt);
    assert_true(c.allocs >= 2);
    assert_int_equal(c.allocs, c.frees);
}

static void test_parameters_clamped_and_logged(void **state)
{
    (void)state;
    log_record log;
    memset(&log, 0, sizeof log);
    furrt *rt = NULL;
    furrt_asset *a = NULL;
    assert_int_equal(furrt_create(&(furrt_desc){.logger = {record_log, &log}}, &rt, NULL), FURRT_OK);
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &a, NULL), FURRT_OK);
    furrt_draw_desc d = ortho_desc();
    furrt_draw_stats st;
    d.shell_count = 1000;
    assert_int_equal(harness_render(rt, a, &d, &st), FURRT_OK);
    assert_int_equal(st.shells, FURRT_MAX_SHELLS);
    assert_int_equal(st.draw_calls, 3);
    assert_int_equal(log.count[FURRT_LOGID_PARAM_CLAMPED], 1);
    assert_non_null(strstr(log.last[FURRT_LOGID_PARAM_CLAMPED], "shell_count"));
    d.shell_count = 0; /* default */
    d.root_shade = 7.0f;
    assert_int_equal(harness_render(rt, a, &d, &st), FURRT_OK);
    assert_int_equal(st.shells, FURRT_DEFAULT_SHELLS);
    assert_int_equal(log.count[FURRT_LOGID_PARAM_CLAMPED], 2);
    assert_non_null(strstr(log.last[FURRT_LOGID_PARAM_CLAMPED], "root_shade"));
    /* Toggles: draw calls follow. */
    d.root_shade = 0;
    d.disable_base = d.disable_fins = true;
    assert_int_equal(harness_render(rt, a, &d, &st), FURRT_OK);
    assert_int_equal(st.draw_calls, 1);
    assert_int_equal(st.fins, 0);
    /* Missing matrices and foreign assets are argument errors. */
    furrt_draw_desc empty = {0};
    assert_int_equal(furrt_draw(rt, a, &empty, NULL), FURRT_ERR_ARGUMENT);
    assert_int_equal(furrt_draw(rt, NULL, &d, NULL), FURRT_ERR_ARGUMENT);
    assert_true(log.count[FURRT_LOGID_ARGUMENT] >= 2);
    assert_int_equal(log.count[FURRT_LOGID_GL_ERROR], 0);
    furrt_destroy(rt);
}

/* LOD: shells follow the projected size, from all of them down to min_shells. */
static void test_lod(void **state)
{
    (void)state;
    furrt *rt = NULL;
    furrt_asset *a = NULL;
    assert_int_equal(furrt_create(NULL, &rt, NULL), FURRT_OK);
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &a, NULL), FURRT_OK);
    static const float dist[] = {4, 8, 16, 64, 1000};
    uint32_t prev = 1000;
    float prev_size = INFINITY;
    for (size_t k = 0; k < sizeof dist / sizeof dist[0]; k++) {
        /* perspective, 60 degrees vertical, camera on +z */
        float f = 1.0f / tanf(0.5f * (float)(H_PI / 3)), n = 0.1f, fa = 2000.0f;
        furrt_draw_desc d = {.shell_count = 64, .lod = {.enabled = true, .full_size_px = 48}};
        float view[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -dist[k], 1};
        float proj[16] = {f, 0, 0, 0, 0, f, 0, 0, 0, 0, (fa + n) / (n - fa), -1,
                          0, 0, 2 * fa * n / (n - fa), 0};
        memcpy(d.view, view, sizeof view);
        memcpy(d.proj, proj, sizeof proj);
        furrt_draw_stats st;
        assert_int_equal(harness_render(rt, a, &d, &st), FURRT_OK);
        /* bounding sphere of the [-1,1]^3 box plus the hair: sqrt(3) + 0.15 */
        double expect = 2 * (sqrt(3.0) + 0.15) * f * 0.5 * SIZE / dist[k];
        print_message("distance %6.0f: %.1f px -> %u shells\n", dist[k], st.projected_size_px,
                      st.shells);
        assert_true(fabs(st.projected_size_px - expect) < 1e-3 * expect);
        assert_true(st.shells <= prev);
        assert_true(st.projected_size_px < prev_size);
        if (st.projected_size_px >= 48)
            assert_int_equal(st.shells, 64);
        else
            assert_int_equal(st.shells, (uint32_t)fmax(4, ceil(64 * st.projected_size_px / 48)));
        prev = st.shells;
        prev_size = st.projected_size_px;
    }
    assert_int_equal(prev, 4); /* min_shells default */
    furrt_destroy(rt);
}

/* Per pixel, from a 4x multisampled colour texture: how many samples hold coverage
 * (alpha > 0), written as x = count / 4 into a float target (a full-screen triangle). */
static const char *const mask_vs =
    "#version 330 core\n"
    "void main() { vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "              gl_Position = vec4(p, 0.0, 1.0); }\n";
static const char *const mask_fs =
    "#version 330 core\n"
    "uniform sampler2DMS ms;\n"
    "out vec4 o;\n"
    "void main() { float n = 0.0;\n"
    "  for (int s = 0; s < 4; s++) n += texelFetch(ms, ivec2(gl_FragCoord.xy), s).a > 0.0 ? 1.0 : 0.0;\n"
    "  o = vec4(n / 4.0, 0.0, 0.0, 1.0); }\n";

static GLuint mask_program(void)
{
    GLuint p = glCreateProgram();
    for (int k = 0; k < 2; k++) {
        GLuint sh = glCreateShader(k ? GL_FRAGMENT_SHADER : GL_VERTEX_SHADER);
        glShaderSource(sh, 1, k ? &mask_fs : &mask_vs, NULL);
        glCompileShader(sh);
        GLint ok = 0;
        glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
        assert_true(ok);
        glAttachShader(p, sh);
        glDeleteShader(sh);
    }
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    assert_true(ok);
    return p;
}

/* Alpha-to-coverage: on a 4x multisampled target the fur still shows outside the silhouette,
 * with partial coverage at hair edges after the resolve, and depth written where it covers.
 * What tells it from blending and from plain opaque writes is the sample mask: a fragment
 * covers as many of a pixel's samples as its alpha says, so a soft hair edge leaves pixels
 * with 1 to 3 of 4 samples written. Without it a fragment writes every sample its triangle
 * covers (shading is per pixel; the hair's edge is its alpha): a partial mask then comes
 * only from a triangle's edge. */
static void test_alpha_to_coverage(void **state)
{
    (void)state;
    furrt *rt = NULL;
    furrt_asset *a = NULL;
    assert_int_equal(furrt_create(NULL, &rt, NULL), FURRT_OK);
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &a, NULL), FURRT_OK);
    const int S = 96;
    GLuint fbo[3], rb[4], ms_tex;
    glGenFramebuffers(3, fbo);
    glGenRenderbuffers(4, rb);
    glGenTextures(1, &ms_tex);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, ms_tex);
    glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, 4, GL_RGBA16F, S, S, GL_TRUE);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_DEPTH_COMPONENT24, S, S);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[2]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA16F, S, S);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[3]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, S, S);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, S, S);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE, ms_tex, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
    assert_int_equal(glCheckFramebufferStatus(GL_FRAMEBUFFER), GL_FRAMEBUFFER_COMPLETE);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[1]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[2]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[3]);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[2]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    assert_int_equal(glCheckFramebufferStatus(GL_FRAMEBUFFER), GL_FRAMEBUFFER_COMPLETE);
    GLuint prog = mask_program(), vao;
    glGenVertexArrays(1, &vao);
    float *img = malloc(sizeof(float) * 4 * S * S), *depth = malloc(sizeof(float) * S * S);
    float *mask = malloc(sizeof(float) * 4 * S * S);
    int outside[2], partial[2], deep[2], mixed[2], centre = 0;
    for (int a2c = 0; a2c < 2; a2c++) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
        glViewport(0, 0, S, S);
        glClearColor(0, 0, 0, 0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        furrt_draw_desc d = ortho_desc();
        d.shell_count = 32;
        d.disable_fins = true;
        d.alpha_to_coverage = a2c;
        assert_int_equal(furrt_draw(rt, a, &d, NULL), FURRT_OK);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[1]);
        glBlitFramebuffer(0, 0, S, S, 0, 0, S, S, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
        glReadPixels(0, 0, S, S, GL_RGBA, GL_FLOAT, img);
        glReadPixels(0, 0, S, S, GL_DEPTH_COMPONENT, GL_FLOAT, depth);
        /* The sample masks, of the fur alone (no base mesh under it), face-on. */
        glBindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        d.disable_base = true;
        assert_int_equal(furrt_draw(rt, a, &d, NULL), FURRT_OK);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo[2]);
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
        glDisable(GL_CULL_FACE);
        glUseProgram(prog);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, ms_tex);
        glUniform1i(glGetUniformLocation(prog, "ms"), 0);
        glBindVertexArray(vao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glReadPixels(0, 0, S, S, GL_RGBA, GL_FLOAT, mask);
        glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
        outside[a2c] = partial[a2c] = deep[a2c] = mixed[a2c] = 0;
        for (int j = 0; j < S; j++)
            for (int i = 0; i < S; i++) {
                double x = ((i + 0.5) / S * 2 - 1) * 1.4, y = ((j + 0.5) / S * 2 - 1) * 1.4;
                float al = img[4 * (j * S + i) + 3], n = mask[4 * (j * S + i)];
                if (x * x + y * y > 1.02 * 1.02 && al > 0.1f) {
                    outside[a2c]++;
                    /* alpha-to-coverage writes depth where the hair covers; blending does not */
                    deep[a2c] += depth[j * S + i] < 1.0f;
                }
                partial[a2c] += al > 0.05f && al < 0.95f;
                if (x * x + y * y < 0.8 * 0.8) {
                    centre += !a2c;
                    mixed[a2c] += n > 0.1f && n < 0.9f;
                }
            }
    }
    print_message("fur pixels outside the silhouette: %d blended (%d with depth written), %d "
                  "alpha-to-coverage (%d partly covered, %d with depth written); of %d pixels "
                  "face-on, %d blended and %d alpha-to-coverage have 1..3 of 4 samples covered\n",
                  outside[0], deep[0], outside[1], partial[1], deep[1], centre, mixed[0], mixed[1]);
    assert_true(outside[1] > 0.5 * outside[0]);
    assert_true(partial[1] > 20);
    assert_int_equal(deep[0], 0);
    assert_true(deep[1] > 0.9 * outside[1]);
    /* Face-on, where no triangle edge of the shells is a silhouette (their inner edges are
     * shared: the two faces cover complementary samples of one pixel and mostly decide
     * alike), a partial mask comes from alpha-to-coverage, at the hairs' soft edges: without
     * it only where a hair's edge happens to meet a triangle edge (the two faces extrapolate
     * their UVs to the pixel centre differently): rare, under 0.1% of the pixels (seen 1 of
     * 2348 with it switched off). With it, over 1%: well above that, and well below the soft
     * edges dense face-on fur shows. */
    assert_true(mixed[0] < centre / 1000);
    assert_true(mixed[1] > centre / 100);
    free(img);
    free(depth);
    free(mask);
    glDeleteVertexArrays(1, &vao);
    glDeleteProgram(prog);
    glDeleteTextures(1, &ms_tex);
    glDeleteFramebuffers(3, fbo);
    glDeleteRenderbuffers(4, rb);
    furrt_destroy(rt);
    offscreen_begin(&H.os);
    assert_int_equal(glGetError(), GL_NO_ERROR);
}

/* The fin records the runtime makes at load (the shader's input: FINS entries with their face
 * normals, length and UVs) against the mesh in the asset, computed here another way: the face
 * normal in single precision from TIDX and VPOS, pointing away from the sphere's centre. */
static void test_fin_records_derived(void **state)
{
    (void)state;
    furrt *rt = NULL;
    furrt_error err;
    assert_int_equal(furrt_create(&(furrt_desc){0}, &rt, &err), FURRT_OK);
    furrt_asset *ra = NULL;
    assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &ra, &err), FURRT_OK);
    fur_asset *a = NULL;
    assert_int_equal(fur_open_file(sphere_path, &a, NULL), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    const uint32_t F = v->params->fin_count;
    assert_true(F > 1000);
    furrt_fin_record *rec = calloc(F, sizeof *rec);
    assert_non_null(rec);
    glBindBuffer(GL_TEXTURE_BUFFER, ra->buffers[FURRT_BUF_FINS]);
    glGetBufferSubData(GL_TEXTURE_BUFFER, 0, (GLsizeiptr)(64 * (size_t)F), rec);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    assert_int_equal(glGetError(), GL_NO_ERROR);
    const float *P = v->positions;
    double worst_n = 0, worst_len = 0;
    for (uint32_t i = 0; i < F; i++) {
        const fur_fin *f = &v->fins[i];
        const fur_edge *e = &v->edges[f->edge];
        const furrt_fin_record *r = &rec[i];
        assert_int_equal(r->face0, e->f0);
        assert_int_equal(r->face1, e->f1 == FUR_NO_FACE ? e->f0 : e->f1);
        assert_int_equal(r->va, f->va);
        assert_int_equal(r->vb, f->vb);
        assert_int_equal(r->flags, f->flags);
        uint32_t faces[2] = {e->f0, e->f1 == FUR_NO_FACE ? e->f0 : e->f1};
        const float *got[2] = {r->n0, r->n1};
        const float *pa = &P[3 * f->va], *pb = &P[3 * f->vb];
        for (int s = 0; s < 2; s++) {
            const uint32_t *t = &v->triangles[3 * faces[s]];
            const float *p0 = &P[3 * t[0]], *p1 = &P[3 * t[1]], *p2 = &P[3 * t[2]];
            float u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
            float w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
            float n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
            float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            assert_true(l > 0);
            float c[3] = {p0[0] + p1[0] + p2[0], p0[1] + p1[1] + p2[1], p0[2] + p1[2] + p2[2]};
            assert_true(n[0] * c[0] + n[1] * c[1] + n[2] * c[2] > 0); /* outward: the mesh is CCW */
            for (int k = 0; k < 3; k++) {
                double d = fabs((double)got[s][k] - n[k] / l);
                worst_n = d > worst_n ? d : worst_n;
            }
        }
        float dx = pb[0] - pa[0], dy = pb[1] - pa[1], dz = pb[2] - pa[2];
        double len = sqrtf(dx * dx + dy * dy + dz * dz);
        double dl = fabs(r->length - len) / len;
        worst_len = dl > worst_len ? dl : worst_len;
        assert_true(r->uva[0] == v->fur_uv[2 * f->va] && r->uva[1] == v->fur_uv[2 * f->va + 1]);
        assert_true(r->uvb[0] == v->fur_uv[2 * f->vb] && r->uvb[1] == v->fur_uv[2 * f->vb + 1]);
    }
    print_message("%u fin records: normals within %.2g, lengths within %.2g (relative)\n", F, worst_n,
                  worst_len);
    assert_true(worst_n < 1e-5);
    assert_true(worst_len < 1e-6);
    free(rec);
    fur_close(a);
    furrt_asset_destroy(rt, ra);
    furrt_destroy(rt);
}

static void test_no_context(void **state)
{
    (void)state;
    log_record log;
    memset(&log, 0, sizeof log);
    eglMakeCurrent(H.os.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    furrt *rt = (furrt *)1;
    furrt_error err;
    furrt_result r = furrt_create(&(furrt_desc){.logger = {record_log, &log}}, &rt, &err);
    eglMakeCurrent(H.os.display, EGL_NO_SURFACE, EGL_NO_SURFACE, H.os.context);
    assert_int_equal(r, FURRT_ERR_CONTEXT);
    assert_null(rt);
    assert_int_equal(log.count[FURRT_LOGID_CONTEXT], 1);
    assert_string_equal(furrt_result_name(r), "context");
    assert_string_equal(furrt_log_id_name(FURRT_LOGID_GL_ERROR), "GL_ERROR");
    assert_int_equal(furrt_create(NULL, NULL, NULL), FURRT_ERR_ARGUMENT);
}

/* A BC1 base colour decoded on the CPU (FURRT_DECODE_BC1: what a GL without S3TC gets) draws
 * what the GL's own decoding of the same blocks draws: within 2/255 per channel, the rounding
 * of the interpolated colours the BC1 definition leaves open. Red with the decoder's colours
 * 2 and 3 swapped. */
static void test_bc1_decoded_on_cpu(void **state)
{
    (void)state;
    char png[1024], fur[1024];
    snprintf(png, sizeof png, "%s/bc1.png", H.work);
    static unsigned char img[64 * 64 * 3];
    for (int i = 0; i < 64 * 64; i++) {
        int x = i % 64, y = i / 64;
        img[3 * i] = (unsigned char)(x * 4);
        img[3 * i + 1] = (unsigned char)(y * 4);
        img[3 * i + 2] = (unsigned char)((x ^ y) * 4);
    }
    assert_true(stbi_write_png(png, 64, 64, 3, img, 64 * 3));
    char extra[1200];
    snprintf(extra, sizeof extra, "--hair-size 128 --color '%s'", png);
    assert_non_null(harness_bake("bc1.fur", extra, fur, sizeof fur));
    float *img_gl = NULL;
    for (int decode = 0; decode < 2; decode++) {
        furrt *rt = NULL;
        furrt_asset *a = NULL;
        furrt_desc rd = {.flags = decode ? FURRT_DECODE_BC1 : 0};
        assert_int_equal(furrt_create(&rd, &rt, NULL), FURRT_OK);
        if (!decode)
            print_message("this GL %s BC1 sRGB textures\n", rt->s3tc_srgb ? "takes" : "lacks (both decode)");
        assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = fur}, &a, NULL), FURRT_OK);
        furrt_draw_desc d = {.shell_count = 16};
        harness_ortho(&d, 1.3f);
        assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
        if (!decode) {
            img_gl = harness_copy();
        } else {
            double mx = 0;
            size_t lit = 0;
            for (size_t k = 0; k < 4ull * H.w * H.h; k++) {
                mx = fmax(mx, fabs(img_gl[k] - H.img[k]));
                lit += H.img[k] > 0.05f;
            }
            print_message("CPU-decoded BC1 vs the GL's: largest difference %.4f\n", mx);
            assert_true(lit > (size_t)H.w * H.h / 4);
            assert_true(mx <= 2.0 / 255);
        }
        furrt_asset_destroy(rt, a);
        furrt_destroy(rt);
    }
    free(img_gl);
}

static void count_program(void *user, furrt_gl_kind kind, GLuint name)
{
    (void)name;
    if (kind == FURRT_GL_PROGRAM)
        ++*(int *)user;
}

static int programs_of(const furrt *rt)
{
    int n = 0;
    furrt_enumerate_gl_objects(rt, count_program, &n);
    return n;
}

/* The groomed programs are compiled per shape: a lean-only groom draws with the 19 programs
 * furrt_create builds; the first clumped and curled asset adds its variant of the 7 groomed
 * ones (shell, fin, strands, each with and without motion, and the groomed position pass),
 * a second asset of the same shape none; a clumped-only asset its own 7; all of them go with
 * the runtime. Where the lean is linear over a triangle (groom.c), its shells take it from
 * the vertices: two more shell programs (with and without motion), the shape's other five
 * shared; where over some triangles only, the shells split and take both. The combed
 * sphere:48 at 128 texels is linear but near its poles, where the comb's projection turns:
 * split, two more (lean only) for the 19. A lean equal everywhere is linear, unless a
 * triangle is wider than a third of a clump cell (the shells then find the clump per
 * fragment): clump cells of 0.3 are 0.073 across in fur UV, a third of that narrower than
 * the sphere:48's triangles (up to 0.042), so the combed and the uncombed clumped assets
 * take their shells per fragment (none added), cells of 1.0 0.24 (two added to the clumped
 * and curled five). A combed sphere:256, its triangles under 2 x 4 texels, is linear all
 * over: the lean-only shells the combed sphere:48 built. */
static void test_groom_variants_built_once(void **state)
{
    (void)state;
    char lean[1024], both[1024], clump[1024];
    assert_non_null(harness_bake("v_lean.fur", "--hair-size 128 --comb 0,-1,0 --lean 45", lean, sizeof lean));
    assert_non_null(harness_bake("v_both.fur", "--hair-size 128 --comb 0,-1,0 --lean 45 --clump-size 0.3 "
                                               "--clump 0.5 --curl 2 --curl-radius 0.02", both, sizeof both));
    assert_non_null(harness_bake("v_clump.fur", "--hair-size 128 --clump-size 0.3 --clump 0.5", clump,
                                 sizeof clump));
    ledger_reset();
    furrt *rt = NULL;
    assert_int_equal(furrt_create(NULL, &rt, NULL), FURRT_OK);
    assert_int_equal(programs_of(rt), 19);
    furrt_asset *a[4] = {NULL, NULL, NULL, NULL};
    const char *paths[4] = {lean, both, both, clump};
    const int expect[4] = {21, 28, 28, 35};
    furrt_draw_desc d = ortho_desc();
    for (int i = 0; i < 4; i++) {
        assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = paths[i]}, &a[i], NULL), FURRT_OK);
        assert_int_equal(programs_of(rt), expect[i]);
        assert_int_equal(harness_render(rt, a[i], &d, NULL), FURRT_OK);
    }
    char coarse[1024], straight[1024], fine[1024], cmd[4096];
    assert_non_null(harness_bake("v_coarse.fur", "--hair-size 128 --clump-size 0.3 --clump 0.5 --curl 2 "
                                                 "--curl-radius 0.02", coarse, sizeof coarse));
    assert_non_null(harness_bake("v_straight.fur", "--hair-size 128 --clump-size 1 --clump 0.5 --curl 2 "
                                                   "--curl-radius 0.02", straight, sizeof straight));
    snprintf(fine, sizeof fine, "%s/v_fine.fur", H.work);
    snprintf(cmd, sizeof cmd, "'%s' bake builtin:sphere:256 -o '%s' -q --hair-size 512 --comb 1,0,0",
             harness_furbake, fine);
    assert_int_equal(system(cmd), 0);
    furrt_asset *b[3] = {NULL, NULL, NULL};
    const char *more[3] = {coarse, straight, fine};
    const int more_expect[3] = {35, 37, 37};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(furrt_asset_load(rt, &(furrt_asset_desc){.path = more[i]}, &b[i], NULL), FURRT_OK);
        assert_int_equal(programs_of(rt), more_expect[i]);
    }
    assert_int_equal(created[K_PROGRAM], 37);
    for (int i = 0; i < 4; i++)
        furrt_asset_destroy(rt, a[i]);
    for (int i = 0; i < 3; i++)
        furrt_asset_destroy(rt, b[i]);
    assert_int_equal(programs_of(rt), 37); /* kept for the next asset of these shapes */
    furrt_destroy(rt);
    assert_int_equal(live_count, 0);
}

static int setup(void **state)
{
    (void)state;
    return harness_bake("sphere.fur", "--hair-size 256", sphere_path, sizeof sphere_path) ? 0 : -1;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_runtime_api FURBAKE WORKDIR\n");
        return 1;
    }
    harness_furbake = argv[1];
    if (harness_init(argv[2], SIZE))
        return 1;
    ledger_install();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_gl_object_released),
        cmocka_unit_test(test_fin_records_derived),
        cmocka_unit_test(test_corrupt_assets_refused),
        cmocka_unit_test(test_memory_asset_and_allocator),
        cmocka_unit_test(test_parameters_clamped_and_logged),
        cmocka_unit_test(test_lod),
        cmocka_unit_test(test_alpha_to_coverage),
        cmocka_unit_test(test_no_context),
        cmocka_unit_test(test_bc1_decoded_on_cpu),
        cmocka_unit_test(test_groom_variants_built_once),
    };
    int rc = cmocka_run_group_tests(tests, setup, NULL);
    harness_free();
    return rc;
}
