/* test_outputs.c — furbake's outputs never destroy inputs (validate --overlay against
 * every input of the whole run) and a write that fails is an error: under a file size
 * limit (setrlimit RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG, as a full
 * disk fails them with ENOSPC) validate --overlay, --json, bake -o and --write-maps
 * exit 3 naming the file, and nothing (no empty file, no part) is left under its name. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bake/image.h"
#include "spawn.h"
#include "testutil.h"

static char *furbake_exe;
static char work[1024];

/* Runs furbake with args in work (output in work/log.txt) under a file size limit of fsize
 * bytes (0: none); the exit status, 128 + signal if killed. */
static int run(long fsize, char *const args[]) { return test_run_limited(furbake_exe, args, work, fsize, 0); }

static char *log_text(void)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/log.txt", work);
    return (char *)test_slurp(p, NULL);
}

static const char *in_work(const char *name) { return test_path_in(work, name); }

static void put(const char *name, const char *text)
{
    FILE *f = fopen(in_work(name), "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static int present(const char *name)
{
    struct stat st;
    return lstat(in_work(name), &st) == 0;
}

/* No entry of folder dir (relative to work) holds ".tmp". */
static void assert_no_temp(const char *dir)
{
    DIR *d = opendir(in_work(dir));
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d));)
        assert_null(strstr(e->d_name, ".tmp"));
    closedir(d);
}

static const char tri_obj[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n";

/* u/a.obj, and u/b.obj whose material's texture is "u_a.obj.png": the name a batch
 * overlay of u/a.obj gets. The texture is a real 4x4 PNG. */
static void make_clash_tree(void)
{
    mkdir(in_work("u"), 0777);
    put("u/a.obj", tri_obj);
    put("u/b.mtl", "newmtl m\nKd 1 1 1\nmap_Kd u_a.obj.png\n");
    put("u/b.obj", "mtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl m\nf 1/1 2/2 3/3\n");
    uint8_t px[64];
    for (int i = 0; i < 64; i++)
        px[i] = (uint8_t)(i * 4);
    assert_int_equal(bake_image_write_png(in_work("u/u_a.obj.png"), 4, 4, px, NULL), BAKE_OK);
}

/* One mesh's overlay is another mesh's texture: refused before any overlay is written,
 * naming the overlay, the texture and the mesh that refers to it; the texture's bytes
 * stay. So is --json naming that texture, and a single mesh's --overlay naming it. */
static void test_overlay_never_replaces_another_meshes_file(void **state)
{
    (void)state;
    make_clash_tree();
    size_t n0;
    uint8_t *before = test_slurp(in_work("u/u_a.obj.png"), &n0);
    char *batch[] = {"validate", "u", "--overlay", "u", "-q", NULL};
    assert_int_equal(run(0, batch), 2);
    char *e = log_text();
    assert_non_null(strstr(e, "--overlay u/u_a.obj.png"));
    assert_non_null(strstr(e, "u/b.obj"));
    free(e);
    assert_false(present("u/u_b.obj.png")); /* nothing written: the check came first */
    char *json[] = {"validate", "u", "--json", "u/u_a.obj.png", "-q", NULL};
    assert_int_equal(run(0, json), 2);
    char *single[] = {"validate", "u/b.obj", "--overlay", "u/u_a.obj.png", "-q", NULL};
    assert_int_equal(run(0, single), 2);
    size_t n1;
    uint8_t *after = test_slurp(in_work("u/u_a.obj.png"), &n1);
    assert_int_equal(n0, n1);
    assert_memory_equal(before, after, n0);
    free(before);
    free(after);
    /* elsewhere the same batch writes both overlays */
    char *ok[] = {"validate", "u", "--overlay", "ov", "-q", NULL};
    assert_int_equal(run(0, ok), 0);
    assert_true(present("ov/u_a.obj.png") && present("ov/u_b.obj.png"));
}

/* Exit 3, the message names the file and says why (strerror(EFBIG)), nothing under its name. */
static void assert_write_failed(const char *file)
{
    char *e = log_text();
    if (!strstr(e, file) || !strstr(e, "File too large"))
        fprintf(stderr, "expected a write failure of %s:\n%s\n", file, e);
    assert_non_null(strstr(e, file));
    assert_non_null(strstr(e, "File too large"));
    free(e);
    assert_false(present(file));
}

static void test_write_failures_exit_3(void **state)
{
    (void)state;
    put("t.obj", tri_obj);
    /* validate --overlay: a 1024x1024 PNG, past 2000 bytes */
    char *ov[] = {"validate", "t.obj", "--overlay", "t.png", "-q", NULL};
    assert_int_equal(run(2000, ov), 3);
    assert_write_failed("t.png");
    assert_no_temp(".");
    /* validate --json */
    char *js[] = {"validate", "t.obj", "--json", "t.json", "-q", NULL};
    assert_int_equal(run(100, js), 3);
    assert_write_failed("t.json");
    /* bake -o: the asset, past 4096 bytes */
    char *bake[] = {"bake", "builtin:sphere:16", "--hair-size", "64", "-o", "s.fur", "-q", NULL};
    assert_int_equal(run(4096, bake), 3);
    assert_write_failed("s.fur");
    /* bake --write-maps: the maps come first; the first fails, nothing else is written */
    mkdir(in_work("maps"), 0777);
    char *maps[] = {"bake", "builtin:sphere:16", "--hair-size", "64", "-o", "m.fur", "--write-maps", "maps", "-q",
                    NULL};
    assert_int_equal(run(100, maps), 3);
    assert_write_failed("maps/hair-height.png");
    assert_false(present("maps/hair-distance.png") || present("maps/base.png") || present("maps/layout.png"));
    assert_false(present("m.fur"));
    assert_no_temp("maps");
    assert_no_temp(".");
    /* the old file stays whole when its replacement fails */
    assert_int_equal(run(0, bake), 0);
    size_t n0, n1;
    uint8_t *before = test_slurp(in_work("s.fur"), &n0);
    char *bigger[] = {"bake", "builtin:sphere:32", "--hair-size", "128", "-o", "s.fur", "-q", NULL};
    assert_int_equal(run((long)n0, bigger), 3);
    uint8_t *after = test_slurp(in_work("s.fur"), &n1);
    assert_int_equal(n0, n1);
    assert_memory_equal(before, after, n0);
    free(before);
    free(after);
    /* and without a limit the same runs pass */
    assert_int_equal(run(0, maps), 0);
    assert_true(present("maps/layout.png") && present("m.fur"));
    assert_int_equal(run(0, ov), 0);
    assert_true(present("t.png"));
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_outputs FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    snprintf(work, sizeof work, "%s", argv[2]);
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overlay_never_replaces_another_meshes_file),
        cmocka_unit_test(test_write_failures_exit_3),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
