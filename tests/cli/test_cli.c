/* test_cli.c — `furbake validate` end to end: exit codes, JSON report, overlay, batches. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bake/bake.h"
#include "bake/image.h"
#include "fur_sample.h"
#include "testdata.h"
#include "cli_run.h"
#include "testutil.h"

static const char *furbake_exe;
static const char *work;

/* Runs furbake with args (a shell fragment); returns its exit status. */
static int run(const char *args) { return test_cli_run(furbake_exe, work, args); }

static cJSON *load_json(const char *name) { return test_load_json(work, name); }

static double num_at(const cJSON *j, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, a);
    if (b)
        x = cJSON_GetObjectItemCaseSensitive(x, b);
    assert_true(cJSON_IsNumber(x));
    return x->valuedouble;
}

static const cJSON *finding(const cJSON *report, const char *code)
{
    const cJSON *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(report, "findings"))
    {
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(f, "code");
        if (cJSON_IsString(c) && strcmp(c->valuestring, code) == 0)
            return f;
    }
    return NULL;
}

/* The stderr of the last run(). */
static char *last_stderr(void) { return test_cli_stderr(work); }

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A file's bytes equal text. */
static void assert_file_is(const char *path, const char *text)
{
    size_t n = 0;
    char *d = (char *)test_slurp(path, &n);
    assert_non_null(d);
    assert_int_equal(n, strlen(text));
    assert_memory_equal(d, text, n);
    free(d);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}


/* Two 0.5x0.5 quads in UV, the second shifted by (0.25, 0.125): they overlap by 0.25 * 0.375. */
static void write_overlap_obj(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
          "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
          "vt 0 0\nvt 0.5 0\nvt 0.5 0.5\nvt 0 0.5\n"
          "vt 0.25 0.125\nvt 0.75 0.125\nvt 0.75 0.625\nvt 0.25 0.625\n"
          "f 1/1 2/2 3/3 4/4\nf 5/5 6/6 7/7 8/8\n",
          f);
    fclose(f);
}

static void test_builtin_passes(void **state)
{
    (void)state;
    char args[1024];
    snprintf(args, sizeof args, "validate builtin:sphere:32 --json %s/sphere.json --overlay %s/sphere.png --size 512", work, work);
    assert_int_equal(run(args), 0);
    cJSON *j = load_json("sphere.json");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "result")->valuestring, "pass");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "schema")->valuestring, "furbake.validate/1");
    assert_int_equal((int)num_at(j, "counts", "triangles"), 2 * 32 * 15);
    assert_int_equal((int)num_at(j, "counts", "errors"), 0);
    assert_int_equal((int)num_at(j, "texture_size", NULL), 512);
    const cJSON *topo = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "stats"), "topology");
    assert_int_equal((int)num_at(topo, "boundary_edges", NULL), 0);
    assert_int_equal((int)num_at(topo, "components", NULL), 1);
    cJSON_Delete(j);

    /* The overlay: the right size; no problem colours on a clean layout. */
    char png[1024];
    snprintf(png, sizeof png, "%s/sphere.png", work);
    uint32_t w = 0, h = 0;
    uint8_t *rgba = NULL;
    assert_int_equal(bake_image_load(png, &w, &h, &rgba, NULL), BAKE_OK);
    assert_int_equal(w, 1024);
    assert_int_equal(h, 1024);
    size_t magenta = 0, red = 0;
    for (size_t i = 0; i < (size_t)w * h; i++) {
        const uint8_t *p = &rgba[4 * i];
        if (p[0] > 200 && p[1] < 100 && p[2] > 180) magenta++;
        if (p[0] > 200 && p[1] < 80 && p[2] < 80) red++;
    }
    assert_int_equal(magenta, 0);
    assert_int_equal(red, 0);
    bake_free(rgba);
}

static void test_overlap_fails_and_overrides(void **state)
{
    (void)state;
    char obj[1024], args[2048];
    snprintf(obj, sizeof obj, "%s/overlap.obj", work);
    write_overlap_obj(obj);
    snprintf(args, sizeof args, "validate %s --json %s/overlap.json --overlay %s/overlap.png --overlay-size 256", obj, work, work);
    assert_int_equal(run(args), 1);
    cJSON *j = load_json("overlap.json");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "result")->valuestring, "fail");
    const cJSON *f = finding(j, "uv.overlap");
    assert_non_null(f);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(f, "severity")->valuestring, "error");
    /* exact: 0.25 * 0.375 of UV area */
    const cJSON *ov = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "stats"), "overlap");
    assert_true(fabs(num_at(ov, "area", NULL) - 0.25 * 0.375) < 1e-6);
    cJSON_Delete(j);

    /* Magenta, doubled where the quads overlap, in the overlay. */
    char png[1024];
    snprintf(png, sizeof png, "%s/overlap.png", work);
    uint32_t w, h;
    uint8_t *rgba = NULL;
    assert_int_equal(bake_image_load(png, &w, &h, &rgba, NULL), BAKE_OK);
    size_t magenta = 0;
    for (size_t i = 0; i < (size_t)w * h; i++)
        if (rgba[4 * i] > 150 && rgba[4 * i + 1] < 120 && rgba[4 * i + 2] > 130)
            magenta++;
    assert_true(magenta > 100);
    bake_free(rgba);

    snprintf(args, sizeof args, "validate %s --severity uv.overlap=warning -q", obj);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "validate %s --ignore uv.overlap,uv.flipped -q --json -", obj);
    assert_int_equal(run(args), 0);
}

static void test_usage_and_unreadable(void **state)
{
    (void)state;
    assert_int_equal(run("validate"), 2);
    assert_int_equal(run("validate builtin:sphere --ignore no.such.code"), 2);
    assert_int_equal(run("validate builtin:sphere --severity uv.overlap=fatal"), 2);
    assert_int_equal(run("validate builtin:sphere --size abc"), 2);
    assert_int_equal(run("frobnicate"), 2);
    assert_int_equal(run("validate --help >/dev/null"), 0);
    assert_int_equal(run("validate /nonexistent/mesh.obj"), 3);
    char *err = NULL;
    char path[1024];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    err = (char *)test_slurp(path, NULL);
    assert_non_null(strstr(err, "/nonexistent/mesh.obj"));
    free(err);
}

static void test_directory_batch(void **state)
{
    (void)state;
    char dir[1024], path[1100], args[2048];
    snprintf(dir, sizeof dir, "%s/batch", work);
    mkdir(dir, 0777);
    snprintf(path, sizeof path, "%s/sub", dir);
    mkdir(path, 0777);
    snprintf(path, sizeof path, "%s/sub/overlap.obj", dir);
    write_overlap_obj(path);
    snprintf(path, sizeof path, "%s/broken.obj", dir);
    FILE *f = fopen(path, "w");
    fputs("f 1 2 3\n", f); /* no vertices */
    fclose(f);
    snprintf(path, sizeof path, "%s/notes.txt", dir); /* not a mesh: skipped */
    f = fopen(path, "w");
    fputs("hello\n", f);
    fclose(f);
    snprintf(args, sizeof args, "validate %s --json %s/batch.json --overlay %s/overlays", dir, work, work);
    /* broken.obj's content is at fault (exit 1, "fail" with the error), not unreadable */
    assert_int_equal(run(args), 1);
    cJSON *j = load_json("batch.json");
    const cJSON *total = cJSON_GetObjectItemCaseSensitive(j, "total");
    assert_int_equal((int)num_at(total, "files", NULL), 2);
    assert_int_equal((int)num_at(total, "failed", NULL), 2);
    assert_int_equal((int)num_at(total, "unreadable", NULL), 0);
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(j, "files");
    assert_int_equal(cJSON_GetArraySize(files), 2);
    /* sorted: broken.obj before sub/ */
    const cJSON *first = cJSON_GetArrayItem(files, 0);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(first, "result")->valuestring, "fail");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(first, "error"), "code")
                            ->valuestring, "data");
    cJSON_Delete(j);
    /* a file that cannot be read as a mesh makes it 3 */
    snprintf(path, sizeof path, "%s/truncated.glb", dir);
    write_text(path, "glTF\x02");
    snprintf(args, sizeof args, "validate %s --json %s/batch.json -q", dir, work);
    assert_int_equal(run(args), 3);
    j = load_json("batch.json");
    assert_int_equal((int)num_at(cJSON_GetObjectItemCaseSensitive(j, "total"), "unreadable", NULL), 1);
    cJSON_Delete(j);
    unlink(path);
    struct stat st;
    snprintf(path, sizeof path, "%s/overlays", work);
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
}

/* Links that loop (two to "..", one to a sibling, one to a file) are followed
 * to each real folder and file once; what was skipped is said. */
static void test_directory_links(void **state)
{
    (void)state;
    char dir[512], p[1100], args[4096];
    snprintf(dir, sizeof dir, "%s/links", work);
    mkdir(dir, 0777);
    snprintf(p, sizeof p, "%s/a", dir);
    mkdir(p, 0777);
    snprintf(p, sizeof p, "%s/b", dir);
    mkdir(p, 0777);
    static const char *const meshes[] = {"a/one.obj", "a/two.obj", "b/three.obj"};
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, meshes[i]);
        write_overlap_obj(p);
    }
    static const char *const links[][2] = {
        {"..", "a/up1"}, {"..", "a/up2"}, {".", "b/up"}, {"../b", "a/sib"}, {"one.obj", "a/same.obj"},
        {"nowhere.obj", "b/dangling.obj"},
    };
    for (int i = 0; i < 6; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, links[i][1]);
        unlink(p);
        assert_int_equal(symlink(links[i][0], p), 0);
    }
    snprintf(p, sizeof p, "%s/.hidden.obj", dir);
    write_overlap_obj(p);
    snprintf(args, sizeof args, "validate %s --json %s/links.json", dir, work);
    assert_int_equal(run(args), 1);
    cJSON *j = load_json("links.json");
    assert_int_equal((int)num_at(cJSON_GetObjectItemCaseSensitive(j, "total"), "files", NULL), 3);
    cJSON_Delete(j);
    char *e = last_stderr();
    assert_non_null(strstr(e, "1 hidden entry"));
    assert_non_null(strstr(e, "1 dangling link"));
    assert_non_null(strstr(e, "already visited"));
    free(e);
}

static void test_bake_info_depfile(void **state)
{
    (void)state;
    char args[4096], path[1100];
    /* An OBJ with a material and a texture: the depfile lists all three files. */
    snprintf(path, sizeof path, "%s/tex", work);
    mkdir(path, 0777);
    uint8_t px[4 * 4 * 4];
    for (int i = 0; i < 16; i++) {
        px[4 * i] = (uint8_t)(i < 8 ? 255 : 0);
        px[4 * i + 1] = 0;
        px[4 * i + 2] = (uint8_t)(i < 8 ? 0 : 255);
        px[4 * i + 3] = 255;
    }
    snprintf(path, sizeof path, "%s/tex/red-blue.png", work);
    assert_int_equal(bake_image_write_png(path, 4, 4, px, NULL), BAKE_OK);
    snprintf(path, sizeof path, "%s/tex/quad.mtl", work);
    FILE *f = fopen(path, "w");
    fputs("newmtl fur\nKd 1 1 1\nmap_Kd red-blue.png\n", f);
    fclose(f);
    snprintf(path, sizeof path, "%s/tex/quad.obj", work);
    f = fopen(path, "w");
    fputs("mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
          "usemtl fur\nf 1/1 2/2 3/3 4/4\n", f);
    fclose(f);
    snprintf(args, sizeof args, "bake %s -o %s/quad.fur --hair-size 64 --depfile %s/quad.d --json %s/bake.json -q",
             path, work, work, work);
    assert_int_equal(run(args), 0);
    snprintf(path, sizeof path, "%s/quad.d", work);
    char *dep = (char *)test_slurp(path, NULL);
    assert_non_null(strstr(dep, "quad.fur:"));
    assert_non_null(strstr(dep, "tex/quad.obj"));
    assert_non_null(strstr(dep, "tex/quad.mtl"));
    assert_non_null(strstr(dep, "tex/red-blue.png"));
    free(dep);
    cJSON *j = load_json("bake.json");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "result")->valuestring, "baked");
    assert_int_equal((int)num_at(j, "counts", "triangles"), 2);
    assert_int_equal((int)num_at(j, "counts", "boundary_edges"), 4);
    cJSON_Delete(j);

    /* info: whole, then with one byte of a chunk flipped. */
    snprintf(args, sizeof args, "info %s/quad.fur --json > %s/info.json", work, work);
    assert_int_equal(run(args), 0);
    j = load_json("info.json");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(j, "ok")));
    const cJSON *chunks = cJSON_GetObjectItemCaseSensitive(j, "chunks");
    /* Format 2.3; no VUVM: the quad's UVs needed no tile shift, so they are VUVF's; no skin; the
     * groom's GROM and GSHP (straight: no source), listed by type, and its shape. */
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(j, "version");
    assert_int_equal((int)cJSON_GetArrayItem(ver, 0)->valuedouble, 2);
    assert_int_equal((int)cJSON_GetArrayItem(ver, 1)->valuedouble, 3);
    assert_null(cJSON_GetObjectItemCaseSensitive(j, "skin"));
    assert_int_equal(cJSON_GetArraySize(chunks), 14);
    int groom_chunks = 0;
    for (int i = 0; i < cJSON_GetArraySize(chunks); i++) {
        const cJSON *c = cJSON_GetArrayItem(chunks, i);
        const char *type = cJSON_GetObjectItemCaseSensitive(c, "type")->valuestring;
        groom_chunks += strcmp(type, "GROM") == 0 || strcmp(type, "GSHP") == 0;
        if (strcmp(type, "GSHP") == 0)
            assert_int_equal((int)num_at(c, "size", NULL), 64);
        if (strcmp(type, "GROM") == 0) /* 32-byte header, one level entry, straight: 1 x 1 RG8 (2.3),
                                      * padded to 16 */
            assert_int_equal((int)num_at(c, "size", NULL), 32 + 16 + 16);
        assert_string_not_equal(cJSON_GetObjectItemCaseSensitive(c, "type")->valuestring, "VUVM");
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "status")->valuestring, "ok");
    }
    assert_int_equal(groom_chunks, 2);
    assert_int_equal((int)num_at(j, "groom", "width"), 1);
    assert_true(num_at(j, "groom", "uv_per_world") == 1); /* the unit quad on UVs [0,1]^2 */
    assert_true(num_at(j, "groom", "curl") == 0);
    uint64_t vpos_off = (uint64_t)num_at(cJSON_GetArrayItem(chunks, 1), "offset", NULL);
    cJSON_Delete(j);
    size_t n;
    snprintf(path, sizeof path, "%s/quad.fur", work);
    uint8_t *d = test_slurp(path, &n);
    d[vpos_off + 3] ^= 0x40;
    snprintf(path, sizeof path, "%s/broken.fur", work);
    f = fopen(path, "wb");
    fwrite(d, 1, n, f);
    fclose(f);
    free(d);
    snprintf(args, sizeof args, "info %s --json > %s/info-broken.json", path, work);
    assert_int_equal(run(args), 1);
    j = load_json("info-broken.json");
    assert_false(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(j, "ok")));
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "error"), "code")->valuestring,
                        "checksum");
    chunks = cJSON_GetObjectItemCaseSensitive(j, "chunks");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(chunks, 1), "status")->valuestring,
                        "bad-checksum");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(chunks, 2), "status")->valuestring, "ok");
    cJSON_Delete(j);
    snprintf(args, sizeof args, "info %s/nonexistent.fur", work);
    assert_int_equal(run(args), 3);

    /* A mesh with errors is refused (exit 1) under --fur-uv mesh, nothing written; --force bakes it. */
    snprintf(path, sizeof path, "%s/overlap.obj", work);
    write_overlap_obj(path);
    snprintf(args, sizeof args, "bake %s -o %s/refused.fur --hair-size 64 --fur-uv mesh", path, work);
    assert_int_equal(run(args), 1);
    struct stat st;
    snprintf(path, sizeof path, "%s/refused.fur", work);
    assert_int_not_equal(stat(path, &st), 0);
    snprintf(args, sizeof args, "bake %s/overlap.obj -o %s/refused.fur --hair-size 64 --force -q --fur-uv mesh",
             work, work);
    assert_int_equal(run(args), 0);
    assert_int_equal(stat(path, &st), 0);
    /* No UVs at all, under --fur-uv mesh: even --force cannot bake it; the mesh's fault,
     * exit 1. Under auto (the default) the bake lays the fur out itself. */
    snprintf(path, sizeof path, "%s/nouv.obj", work);
    f = fopen(path, "w");
    fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", f);
    fclose(f);
    snprintf(args, sizeof args, "bake %s -o %s/nouv.fur --force --fur-uv mesh", path, work);
    assert_int_equal(run(args), 1);
    snprintf(args, sizeof args, "bake %s -o %s/nouv.fur --hair-size 256 --base-size 64 -q", path, work);
    assert_int_equal(run(args), 0);
    assert_int_equal(run("bake builtin:sphere"), 2);                 /* no -o */
    assert_int_equal(run("bake builtin:sphere -o x.fur --hair-size 100"), 2); /* not a power of two */
}

/* Outputs that name an input (by any spelling or link) or each other, or a
 * non-regular file, are refused with exit 2 before any work; the input stays. */
static void test_outputs_never_destroy_inputs(void **state)
{
    (void)state;
    char dir[512], obj[1100], mtl[1100], args[8192], p[1200];
    snprintf(dir, sizeof dir, "%s/outs", work);
    mkdir(dir, 0777);
    snprintf(obj, sizeof obj, "%s/a.obj", dir);
    snprintf(mtl, sizeof mtl, "%s/a.mtl", dir);
    static const char text[] = "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n";
    static const char mtext[] = "newmtl m\nKd 1 1 1\n";
    write_text(obj, text);
    write_text(mtl, mtext);

    snprintf(args, sizeof args, "bake %s -o %s", obj, obj);
    assert_int_equal(run(args), 2);
    char *e = last_stderr();
    assert_non_null(strstr(e, "refusing to overwrite"));
    free(e);
    /* other spellings: ./, .., a hard link, a symbolic link */
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --json %s/../outs/./a.obj", obj, dir, dir);
    assert_int_equal(run(args), 2);
    snprintf(p, sizeof p, "%s/hard.obj", dir);
    unlink(p);
    assert_int_equal(link(obj, p), 0);
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --depfile %s", p, dir, obj);
    assert_int_equal(run(args), 2);
    snprintf(p, sizeof p, "%s/sym.obj", dir);
    unlink(p);
    assert_int_equal(symlink("a.obj", p), 0);
    snprintf(args, sizeof args, "validate %s --json %s", obj, p);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "validate %s --overlay %s", p, obj);
    assert_int_equal(run(args), 2);
    /* a file the mesh refers to (its mtllib) */
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --json %s", obj, dir, mtl);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "validate %s --json %s", obj, mtl);
    assert_int_equal(run(args), 2);
    /* outputs naming each other: the asset would be overwritten by text */
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --json %s/x.fur", obj, dir, dir);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --depfile %s/./x.fur", obj, dir, dir);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --json %s/j --depfile %s/j", obj, dir, dir, dir);
    assert_int_equal(run(args), 2);
    /* --write-maps writes base.png: not over the --color image */
    snprintf(p, sizeof p, "%s/base.png", dir);
    uint8_t px[16] = {255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255};
    assert_int_equal(bake_image_write_png(p, 2, 2, px, NULL), BAKE_OK);
    size_t png_n = 0;
    uint8_t *png = test_slurp(p, &png_n);
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --color %s --write-maps %s", obj, dir, p, dir);
    assert_int_equal(run(args), 2);
    size_t png_n2 = 0;
    uint8_t *png2 = test_slurp(p, &png_n2);
    assert_int_equal(png_n, png_n2);
    assert_memory_equal(png, png2, png_n);
    free(png);
    free(png2);
    /* non-regular outputs: a device, a FIFO, a directory; an empty name */
    snprintf(args, sizeof args, "bake %s -o /dev/null", obj);
    assert_int_equal(run(args), 2);
    struct stat st;
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    snprintf(p, sizeof p, "%s/fifo.fur", dir);
    unlink(p);
    assert_int_equal(mkfifo(p, 0600), 0);
    snprintf(args, sizeof args, "bake %s -o %s", obj, p);
    assert_int_equal(run(args), 2);
    assert_int_equal(stat(p, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    snprintf(args, sizeof args, "bake %s -o %s", obj, dir);
    assert_int_equal(run(args), 2);
    snprintf(args, sizeof args, "validate %s --json %s", obj, dir);
    assert_int_equal(run(args), 2);
    assert_int_equal(run("bake builtin:sphere -o ''"), 2);
    e = last_stderr();
    assert_non_null(strstr(e, "empty file name"));
    free(e);
    assert_int_equal(run("bake builtin:sphere -o -"), 2);
    /* nothing was written over: the mesh and material are as they were, no asset */
    assert_file_is(obj, text);
    assert_file_is(mtl, mtext);
    snprintf(p, sizeof p, "%s/x.fur", dir);
    assert_false(exists(p));
    snprintf(p, sizeof p, "%s/j", dir);
    assert_false(exists(p));
    /* and the same command with distinct outputs works */
    snprintf(args, sizeof args, "bake %s -o %s/x.fur --json %s/j --depfile %s/d --hair-size 64 -q", obj, dir, dir, dir);
    assert_int_equal(run(args), 0);
}

/* Every numeric option is decimal, whole and finite; colours are #RRGGBB. */
static void test_strict_numbers_and_colours(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "--color '#-1-1-1'", "--color '# f f f'", "--color '#12345g'", "--color '#+1+1+1'",
        "--density 0x10", "--density ' 5'", "--density inf", "--density nan", "--density 1e999",
        "--density 5x", "--length 0x1p-3", "--hair-radius ''", "--weld-epsilon -1", "--seed ' 1'",
        "--seed +1", "--seed 0x1", "--seed -1", "--hair-size ' 64'", "--fin-segments 4.0",
        "--taper .", "--length-variation 1e",
    };
    char args[1024];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(args, sizeof args, "bake builtin:sphere:8 -o %s/n.fur %s", work, bad[i]);
        if (run(args) != 2)
            fail_msg("accepted: %s", bad[i]);
    }
    static const char *const vbad[] = {"--tolerance 0x1", "--size 0x10", "--overlap-threshold nan",
                                       "--max-issues +3", "--weld-epsilon inf"};
    for (size_t i = 0; i < sizeof vbad / sizeof vbad[0]; i++) {
        snprintf(args, sizeof args, "validate builtin:sphere:8 -q %s", vbad[i]);
        if (run(args) != 2)
            fail_msg("accepted: %s", vbad[i]);
    }
    char path[512], ok[1400];
    snprintf(path, sizeof path, "%s/n.fur", work);
    assert_false(exists(path));
    snprintf(ok, sizeof ok, "bake builtin:sphere:8 -o %s --hair-size 64 --color '#C08040' --density 1.5e3 "
                                "--length 0.05 --seed 7 -q", path);
    assert_int_equal(run(ok), 0);
}

/* 1 the mesh's content, 2 arguments, 3 unreadable; bake and validate agree. */
static void test_exit_codes(void **state)
{
    (void)state;
    char dir[512], p[1100], args[4096];
    snprintf(dir, sizeof dir, "%s/codes", work);
    mkdir(dir, 0777);
    struct { const char *name, *text; int code; } cases[] = {
        {"badindex.obj", "f 1 2 3\n", 1},                      /* index out of range */
        {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", 1},      /* no triangles */
        {"points.gltf",                                        /* POINTS mode */
         "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/"
         "octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\"}],\"bufferViews\":[{\"buffer\":0,"
         "\"byteLength\":36}],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
         "\"min\":[0,0,0],\"max\":[1,1,0]}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
         "\"mode\":0}]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}", 1},
        {"truncated.glb", "glTF\x02", 3},                      /* not a readable file */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, cases[i].name);
        write_text(p, cases[i].text);
        snprintf(args, sizeof args, "validate %s -q", p);
        if (run(args) != cases[i].code)
            fail_msg("validate %s: expected %d", cases[i].name, cases[i].code);
        snprintf(args, sizeof args, "bake %s -o %s/c.fur -q", p, dir);
        if (run(args) != cases[i].code)
            fail_msg("bake %s: expected %d", cases[i].name, cases[i].code);
    }
    /* no triangle with 3D area: fails validation with its own code (no "nan"), and bake refuses it */
    snprintf(p, sizeof p, "%s/flat.obj", dir);
    write_text(p, "v 0 0 0\nv 1 0 0\nv 2 0 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    snprintf(args, sizeof args, "validate %s", p);
    assert_int_equal(run(args), 1);
    char *fe = last_stderr();
    assert_non_null(strstr(fe, "mesh.no_hair_area"));
    assert_null(strstr(fe, "nan"));
    free(fe);
    snprintf(args, sizeof args, "bake %s -o %s/flat.fur", p, dir);
    assert_int_equal(run(args), 1);
    snprintf(p, sizeof p, "%s/flat.fur", dir);
    assert_false(exists(p));
    static const char *const usage[] = {"builtin:cube", "builtin:sphere:1", "builtin:torus:x"};
    for (size_t i = 0; i < 3; i++) {
        snprintf(args, sizeof args, "validate %s -q", usage[i]);
        assert_int_equal(run(args), 2);
        snprintf(args, sizeof args, "bake %s -o %s/c.fur -q", usage[i], dir);
        assert_int_equal(run(args), 2);
    }
    /* in a batch too, before any mesh is read: no report written */
    snprintf(args, sizeof args, "validate builtin:sphere:8 builtin:cube --json %s/usage.json", dir);
    assert_int_equal(run(args), 2);
    snprintf(p, sizeof p, "%s/usage.json", dir);
    assert_false(exists(p));
    snprintf(args, sizeof args, "bake %s/missing.obj -o %s/c.fur", dir, dir);
    assert_int_equal(run(args), 3);
    snprintf(p, sizeof p, "%s/c.fur", dir);
    assert_false(exists(p));
    /* info on a directory: said so, exit 3 */
    snprintf(args, sizeof args, "info %s", dir);
    assert_int_equal(run(args), 3);
    char *e = last_stderr();
    assert_non_null(strstr(e, "is a directory"));
    free(e);
    /* a FIFO: refused at once, not waited on */
    snprintf(p, sizeof p, "%s/fifo.fur", dir);
    unlink(p);
    assert_int_equal(mkfifo(p, 0600), 0);
    snprintf(args, sizeof args, "info %s", p);
    assert_int_equal(run(args), 3);
    e = last_stderr();
    assert_non_null(strstr(e, "not a regular file"));
    free(e);
}

static int has_byte(const char *path, unsigned char b)
{
    size_t n = 0;
    unsigned char *d = test_slurp(path, &n);
    assert_non_null(d);
    int found = memchr(d, b, n) != NULL;
    free(d);
    return found;
}

/* info prints what a hostile asset holds without passing terminal escapes
 * through, and its --json is valid JSON whatever META holds. */
static void test_info_escapes(void **state)
{
    (void)state;
    char p[1100], args[4096], out[1200];
    fur_sample s;
    /* META with an escape sequence (not valid JSON: the reader refuses it) in a file named with one */
    fur_sample_init(&s);
    s.meta = "{\"a\":\"\x1b]0;owned\x07\x1b[2J\"}";
    snprintf(p, sizeof p, "%s/esc\x1b[1m.fur", work);
    assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
    snprintf(out, sizeof out, "%s/info-esc.txt", work);
    snprintf(args, sizeof args, "info '%s' > '%s'", p, out);
    assert_int_equal(run(args), 1);
    assert_false(has_byte(out, 0x1b));
    assert_false(has_byte(out, 0x07));
    char *t = (char *)test_slurp(out, NULL);
    assert_non_null(strstr(t, "\\x1b]0;owned"));
    assert_non_null(strstr(t, "META"));
    free(t);
    snprintf(args, sizeof args, "info '%s' --json > %s/info-esc.json", p, work);
    assert_int_equal(run(args), 1);
    cJSON *j = load_json("info-esc.json");
    assert_false(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(j, "ok")));
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "error"), "code")->valuestring,
                        "layout");
    cJSON_Delete(j);
    /* valid JSON holding a C1 control (U+009B, a CSI to some terminals): whole, but escaped in text */
    fur_sample_init(&s);
    s.meta = "{\"a\":\"x\xc2\x9b" "31mred\"}";
    snprintf(p, sizeof p, "%s/c1.fur", work);
    assert_int_equal(fur_sample_write(&s, p, 0, NULL, NULL), FUR_OK);
    snprintf(args, sizeof args, "info %s > %s", p, out);
    assert_int_equal(run(args), 0);
    assert_false(has_byte(out, 0x9b));
    snprintf(args, sizeof args, "info %s --json > %s/info-c1.json", p, work);
    assert_int_equal(run(args), 0);
    j = load_json("info-c1.json");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(j, "ok")));
    assert_non_null(cJSON_GetObjectItemCaseSensitive(j, "meta"));
    cJSON_Delete(j);
}

/* Parameters that give no hair, no fins, or unbounded work are refused (exit 2)
 * up front, before any stage runs, with the parameter named; nothing is written. */
static void test_bake_parameters_bounded(void **state)
{
    (void)state;
    char args[4096], out[1100];
    snprintf(out, sizeof out, "%s/bounded.fur", work);
    static const struct { const char *opts, *says; } cases[] = {
        {"--density 1e300", "density 1e+300"},
        {"--length 1e-30", "length / 20"},                     /* the default density, and why */
        {"--density 1e-300", "no hair"},
        {"--length 1e30", "no hair"},
        {"--hair-radius 1e30", "no hair"},
        {"--weld-epsilon 1e30", "weld epsilon"},
        {"--hair-radius 10 --density 100 --hair-size 4096", "texels"}, /* each hair covers the texture */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        /* -v prints each stage's time once the stages ran ("stages:"), and validation's
         * ("timings:"): a refusal up front prints neither. (Not a timed test: sanitizer
         * builds on a busy machine take what they take.) */
        snprintf(args, sizeof args, "bake builtin:sphere:16 -o %s %s -v", out, cases[i].opts);
        int rc = run(args);
        if (rc != 2)
            fail_msg("%s: exit %d, expected 2", cases[i].opts, rc);
        char *e = last_stderr();
        if (!strstr(e, cases[i].says))
            fail_msg("%s: message does not say '%s': %s", cases[i].opts, cases[i].says, e);
        if (strstr(e, "stages:") || strstr(e, "timings:"))
            fail_msg("%s: refused only after the work: %s", cases[i].opts, e);
        free(e);
        assert_false(exists(out));
    }
    /* 100k copies of one triangle: the default density is refused before validation runs */
    char obj[1100];
    snprintf(obj, sizeof obj, "%s/copies.obj", work);
    FILE *f = fopen(obj, "w");
    assert_non_null(f);
    fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n", f);
    for (int i = 0; i < 100000; i++)
        fputs("f 1/1 2/2 3/3\n", f);
    fclose(f);
    snprintf(args, sizeof args, "bake %s -o %s -v", obj, out);
    assert_int_equal(run(args), 2);
    char *e = last_stderr();
    assert_non_null(strstr(e, "default density"));
    assert_null(strstr(e, "timings:")); /* validation did not run */
    free(e);
    assert_false(exists(out));
}

/* The area of builtin:sphere:S (R = S / 2 rings, radius 1), from the generator's layout
 * (libbake/src/primitives.c): a fan at each pole, two triangles per quad between the rings,
 * computed in double. */
static double faceted_sphere_area(int S)
{
    const int R = S / 2;
    const double pi = 3.14159265358979323846;
    double area = 0;
    for (int j = 0; j < R; j++)
        for (int i = 0; i < S; i++) {
            double p[4][3];
            for (int k = 0; k < 4; k++) {
                int jj = j + (k >= 2), ii = i + (k == 1 || k == 2);
                double th = pi * jj / R, ph = 2 * pi * ii / S;
                p[k][0] = sin(th) * cos(ph), p[k][1] = cos(th), p[k][2] = -sin(th) * sin(ph);
            }
            /* quad a = (j, i), d = (j, i+1), c = (j+1, i+1), b = (j+1, i): at the poles one of
             * its rows is a point and the quad a single triangle; the cross products give it */
            for (int t = 0; t < 2; t++) {
                const double *a = p[0], *b = t ? p[2] : p[3], *c = t ? p[1] : p[2];
                double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
                double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
                area += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            }
        }
    return area;
}

/* Bake options take effect, each against an independent expectation: --fin-segments lands in
 * PARM; --density scales the hair count as density x area (the area of the 16 x 8 sphere's
 * facets, computed here); --write-maps writes the hair-height, hair-distance and base
 * pictures at the texture sizes, the base in the --color given. */
static void test_bake_options_take_effect(void **state)
{
    (void)state;
    char args[4096];
    double hairs[2];
    const double density[2] = {2000, 4000};
    for (int k = 0; k < 2; k++) {
        snprintf(args, sizeof args,
                 "bake builtin:sphere:16 -o %s/opt%d.fur --density %g --fin-segments %d "
                 "--hair-size 1024 --base-size 64 --color '#ff2000' --write-maps %s/maps%d "
                 "--json %s/opt%d.json -q",
                 work, k, density[k], k ? 7 : 3, work, k, work, k);
        assert_int_equal(run(args), 0);
        char name[64];
        snprintf(name, sizeof name, "opt%d.json", k);
        cJSON *j = load_json(name);
        hairs[k] = num_at(j, "counts", "hairs");
        cJSON_Delete(j);
        snprintf(args, sizeof args, "info %s/opt%d.fur --json > %s/info%d.json", work, k, work, k);
        assert_int_equal(run(args), 0);
        snprintf(name, sizeof name, "info%d.json", k);
        j = load_json(name);
        assert_int_equal((int)num_at(j, "params", "fin_segments"), k ? 7 : 3);
        cJSON_Delete(j);
        double area = faceted_sphere_area(16);
        double ratio = hairs[k] / (density[k] * area);
        print_message("--density %g: %.0f hairs, %.4f of density x area (%.4f, 4 pi %.4f)\n",
                      density[k], hairs[k], ratio, area, 4 * 3.14159265358979);
        /* Placement draws per triangle (a floor and a Bernoulli trial): the count's
         * standard deviation is below sqrt(count); 4 of them. */
        double slack = 4.0 / sqrt(hairs[k]);
        assert_true(fabs(ratio - 1) < slack);
        static const struct { const char *file; uint32_t size; } maps[] = {
            {"hair-height.png", 1024}, {"hair-distance.png", 1024}, {"base.png", 64}};
        for (size_t m = 0; m < 3; m++) {
            char png[1100];
            snprintf(png, sizeof png, "%s/maps%d/%s", work, k, maps[m].file);
            uint32_t w = 0, h = 0;
            uint8_t *px = NULL;
            assert_int_equal(bake_image_load(png, &w, &h, &px, NULL), BAKE_OK);
            assert_int_equal(w, maps[m].size);
            assert_int_equal(h, maps[m].size);
            size_t lit = 0, red = 0;
            for (size_t i = 0; i < (size_t)w * h; i++) {
                lit += px[4 * i] > 0;
                red += px[4 * i] == 255 && abs(px[4 * i + 1] - 0x20) <= 1 && px[4 * i + 2] == 0;
            }
            if (m == 0) /* hairs stand on part of the map, not all of it */
                assert_true(lit > w * h / 50 && lit < w * h);
            if (m == 2) /* the flat colour everywhere (sRGB bytes as given) */
                assert_int_equal(red, (size_t)w * h);
            free(px);
        }
    }
    assert_true(hairs[1] > 1.8 * hairs[0] && hairs[1] < 2.2 * hairs[0]);
}

/* Fins on a non-manifold edge: three triangles on one edge (7 edges: the shared one and 6 on
 * the border) give 6 fins, and 7 with --keep-nonmanifold-fins. */
static void test_keep_nonmanifold_fins(void **state)
{
    (void)state;
    char obj[1100], args[4096];
    snprintf(obj, sizeof obj, "%s/fan.obj", work);
    write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                    "vt 0.1 0.1\nvt 0.3 0.1\nvt 0.1 0.3\nvt 0.5 0.5\nvt 0.7 0.5\nvt 0.5 0.7\n"
                    "vt 0.1 0.6\nvt 0.3 0.6\nvt 0.1 0.8\n"
                    "f 1/1 2/2 3/3\nf 2/5 1/4 4/6\nf 1/7 2/8 5/9\n");
    int fins[2];
    for (int keep = 0; keep < 2; keep++) {
        snprintf(args, sizeof args, "bake %s -o %s/fan%d.fur --json %s/fan%d.json --hair-size 256 --base-size 64 -q %s", obj, work,
                 keep, work, keep, keep ? "--keep-nonmanifold-fins" : "");
        assert_int_equal(run(args), 0);
        char name[64];
        snprintf(name, sizeof name, "fan%d.json", keep);
        cJSON *j = load_json(name);
        assert_int_equal((int)num_at(j, "counts", "edges"), 7);
        assert_int_equal((int)num_at(j, "counts", "nonmanifold_edges"), 1);
        fins[keep] = (int)num_at(j, "counts", "fins");
        cJSON_Delete(j);
    }
    assert_int_equal(fins[0], 6);
    assert_int_equal(fins[1], 7);
}

/* --length-map and --density-map are read in the fur UV layout: black on the image's left half
 * (u < 1/2) leaves no hair there, white keeps it. Seen in the written hair-height map. */
static void test_length_and_density_maps(void **state)
{
    (void)state;
    char img[1100], args[4096];
    snprintf(img, sizeof img, "%s/half.png", work);
    static uint8_t px[64 * 16 * 4];
    for (int y = 0; y < 16; y++)
        for (int x = 0; x < 64; x++) {
            uint8_t v = x < 32 ? 0 : 255;
            uint8_t *p = px + 4 * (y * 64 + x);
            p[0] = p[1] = p[2] = v;
            p[3] = 255;
        }
    assert_int_equal(bake_image_write_png(img, 64, 16, px, NULL), BAKE_OK);
    static const char *const opt[2] = {"--length-map", "--density-map"};
    for (int k = 0; k < 2; k++) {
        snprintf(args, sizeof args,
                 "bake builtin:sphere:32 -o %s/half%d.fur %s %s --hair-size 512 --base-size 64 "
                 "--write-maps %s/halfmaps%d -q",
                 work, k, opt[k], img, work, k);
        assert_int_equal(run(args), 0);
        char png[1100];
        snprintf(png, sizeof png, "%s/halfmaps%d/hair-height.png", work, k);
        uint32_t w = 0, h = 0;
        uint8_t *m = NULL;
        assert_int_equal(bake_image_load(png, &w, &h, &m, NULL), BAKE_OK);
        size_t left = 0, right = 0;
        /* away from the seam at u = 1/2 by a hair's footprint */
        for (uint32_t y = 0; y < h; y++)
            for (uint32_t x = 0; x < w; x++) {
                if (x > w / 2 - 16 && x < w / 2 + 16)
                    continue;
                if (m[4 * ((size_t)y * w + x)] > 0)
                    *(x < w / 2 ? &left : &right) += 1;
            }
        free(m);
        print_message("%s black on the left: %zu hair texels on the left, %zu on the right\n",
                      opt[k], left, right);
        assert_true(right > (size_t)w * h / 100);
        assert_true(left == 0);
    }
}

/* The xxh64 of chunk type in `furbake info --json` of asset (written to name). */
static char *chunk_hash(const char *asset, const char *type, const char *name)
{
    char args[4096];
    snprintf(args, sizeof args, "info %s --json > %s/%s", asset, work, name);
    assert_int_equal(run(args), 0);
    cJSON *j = load_json(name), *c;
    char *h = NULL;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(j, "chunks"))
        if (!strcmp(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "type")), type))
            h = strdup(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "xxh64")));
    cJSON_Delete(j);
    assert_non_null(h);
    return h;
}

/* --regen-tangents replaces the file's tangents with ours (VTAN changes, and the bake reports
 * how far they are from the exporter's: MikkTSpace both, within 1 deg on average); --uv picks
 * the UV set the fur is laid out in (VUVF changes, META says which). Shared data. */
static void test_regen_tangents_and_uv(void **state)
{
    (void)state;
    const char *data = testdata_dir();
    if (!data) {
        print_message("SKIP: shared test data not found\n");
        skip();
    }
    char args[4096], src[1100], a0[1100], a1[1100];
    snprintf(src, sizeof src, "%s/gltf/Sphere/sphere.gltf", data);
    snprintf(a0, sizeof a0, "%s/tan0.fur", work);
    snprintf(a1, sizeof a1, "%s/tan1.fur", work);
    snprintf(args, sizeof args, "bake %s -o %s --json %s/tan0.json --hair-size 256 --base-size 64 -q", src, a0, work);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "bake %s -o %s --regen-tangents --json %s/tan1.json --hair-size 256 --base-size 64 -q", src, a1, work);
    assert_int_equal(run(args), 0);
    cJSON *j0 = load_json("tan0.json"), *j1 = load_json("tan1.json");
    assert_null(cJSON_GetObjectItemCaseSensitive(j0, "tangents_vs_file_deg"));
    double mean = num_at(j1, "tangents_vs_file_deg", "mean");
    print_message("--regen-tangents: ours against the exporter's, mean %.4f deg\n", mean);
    assert_true(mean > 0 && mean < 1.0);
    cJSON_Delete(j0);
    cJSON_Delete(j1);
    char *h0 = chunk_hash(a0, "VTAN", "tan0-info.json"), *h1 = chunk_hash(a1, "VTAN", "tan1-info.json");
    assert_string_not_equal(h0, h1);
    free(h0), free(h1);

    snprintf(src, sizeof src, "%s/gltf/MultiUVTest/MultiUVTest.gltf", data);
    char *uvh[2];
    for (int k = 0; k < 2; k++) {
        snprintf(a0, sizeof a0, "%s/uv%d.fur", work, k);
        /* set 1 overlaps itself: baked anyway for the test */
        snprintf(args, sizeof args, "bake %s -o %s --uv %d --force --hair-size 256 --base-size 64 -q", src, a0, k);
        assert_int_equal(run(args), 0);
        char name[64];
        snprintf(name, sizeof name, "uv%d-info.json", k);
        uvh[k] = chunk_hash(a0, "VUVF", name);
        cJSON *j = load_json(name);
        const cJSON *bake = cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(j, "meta"), "bake");
        assert_int_equal((int)num_at(bake, "uv_set", NULL), k);
        cJSON_Delete(j);
    }
    assert_string_not_equal(uvh[0], uvh[1]);
    free(uvh[0]), free(uvh[1]);
}

/* A skinned glTF: bake --json reports the skin kept, info lists it and its clips (text and
 * --json); a morph-target file's bake reports what it left out even when it is refused.
 * Shared data (Fox: 24 joints, clips Survey, Walk, Run; AnimatedMorphCube: 2 targets, 1
 * weights channel). */
static void test_skinned_bake_and_info(void **state)
{
    (void)state;
    const char *data = testdata_dir();
    if (!data) {
        print_message("SKIP: shared test data not found\n");
        skip();
    }
    char args[4096];
    snprintf(args, sizeof args, "bake %s/gltf/Fox/Fox.gltf -o %s/fox.fur --hair-size 256 --json %s/fox.json", data,
             work, work);
    assert_int_equal(run(args), 0);
    char *err = last_stderr();
    assert_non_null(strstr(err, "skin of 24 joints and 3 animation clips kept"));
    assert_null(strstr(err, "left out"));
    free(err);
    cJSON *j = load_json("fox.json");
    assert_int_equal((int)num_at(j, "skin", "joints"), 24);
    assert_int_equal((int)num_at(j, "skin", "clips"), 3);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(j, "left_out")), 0);
    cJSON_Delete(j);
    snprintf(args, sizeof args, "info %s/fox.fur > %s/fox-info.txt", work, work);
    assert_int_equal(run(args), 0);
    char path[1100];
    snprintf(path, sizeof path, "%s/fox-info.txt", work);
    char *text = (char *)test_slurp(path, NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, "skin: 24 joints, 3 clips"));
    assert_non_null(strstr(text, "clip 0: Survey, 3.41667 s, 21 channels"));
    assert_non_null(strstr(text, "clip 2: Run, 1.15833 s, 21 channels"));
    free(text);
    snprintf(args, sizeof args, "info %s/fox.fur --json > %s/fox-info.json", work, work);
    assert_int_equal(run(args), 0);
    j = load_json("fox-info.json");
    assert_int_equal((int)num_at(j, "skin", "joints"), 24);
    const cJSON *clips = cJSON_GetObjectItemCaseSensitive(j, "clips");
    assert_int_equal(cJSON_GetArraySize(clips), 3);
    static const char *const names[3] = {"Survey", "Walk", "Run"};
    for (int i = 0; i < 3; i++) {
        const cJSON *c = cJSON_GetArrayItem(clips, i);
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "name")->valuestring, names[i]);
        assert_int_equal((int)num_at(c, "channels", NULL), 21);
    }
    /* Walk: the file's last key time (accessor max), 0.708333 s */
    assert_true(fabs(num_at(cJSON_GetArrayItem(clips, 1), "duration", NULL) - 0.708333) < 1e-5);
    cJSON_Delete(j);

    /* no UVs, under --fur-uv mesh: refused, and the report still says what the import left out */
    snprintf(args, sizeof args,
             "bake %s/gltf/AnimatedMorphCube/AnimatedMorphCube.gltf -o %s/cube.fur --json %s/cube.json --fur-uv mesh",
             data, work, work);
    assert_int_equal(run(args), 1);
    err = last_stderr();
    assert_non_null(strstr(err, "2 morph targets left out"));
    assert_non_null(strstr(err, "1 morph weight animation channels left out"));
    free(err);
    j = load_json("cube.json");
    assert_int_equal((int)num_at(j, "left_out", "morph_targets"), 2);
    assert_int_equal((int)num_at(j, "left_out", "morph_channels"), 1);
    cJSON_Delete(j);
}

static void test_help_lists_commands(void **state)
{
    (void)state;
    char args[1200];
    snprintf(args, sizeof args, "--help > %s/help.txt", work);
    assert_int_equal(run(args), 0);
    char path[1100];
    snprintf(path, sizeof path, "%s/help.txt", work);
    char *h = (char *)test_slurp(path, NULL);
    assert_non_null(h);
    assert_non_null(strstr(h, "  validate MESH"));
    assert_non_null(strstr(h, "  bake MESH -o OUT.fur"));
    assert_non_null(strstr(h, "  info ASSET.fur"));
    free(h);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_cli FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_passes),
        cmocka_unit_test(test_overlap_fails_and_overrides),
        cmocka_unit_test(test_usage_and_unreadable),
        cmocka_unit_test(test_directory_batch),
        cmocka_unit_test(test_directory_links),
        cmocka_unit_test(test_bake_info_depfile),
        cmocka_unit_test(test_outputs_never_destroy_inputs),
        cmocka_unit_test(test_strict_numbers_and_colours),
        cmocka_unit_test(test_exit_codes),
        cmocka_unit_test(test_help_lists_commands),
        cmocka_unit_test(test_info_escapes),
        cmocka_unit_test(test_bake_parameters_bounded),
        cmocka_unit_test(test_bake_options_take_effect),
        cmocka_unit_test(test_keep_nonmanifold_fins),
        cmocka_unit_test(test_length_and_density_maps),
        cmocka_unit_test(test_regen_tangents_and_uv),
        cmocka_unit_test(test_skinned_bake_and_info),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
