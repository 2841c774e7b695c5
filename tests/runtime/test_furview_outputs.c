/* test_furview_outputs.c — furview's outputs follow furbake's rules: --out, each
 * --out-dir frame and --trace never replace the asset (also through a symbolic or hard
 * link) or a file that is not regular (a FIFO: refused at once, never opened), exit 2
 * with the asset's bytes unchanged; a write that fails (a file size limit: EFBIG) exits
 * 3 naming the file, with nothing under its name; the PNG and the trace are whole. */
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

#include "spawn.h"
#include "testutil.h"

static char *furview, *furbake;
static char work[1024];

/* Runs prog with args in work (output in work/log.txt) under a file size limit (0: none)
 * and a 20 s alarm (a blocked open would end as 128 + SIGALRM). */
static int run(const char *prog, long fsize, char *const args[])
{
    return test_run_limited(prog, args, work, fsize, 20);
}

static const char *in_work(const char *name) { return test_path_in(work, name); }

static int present(const char *name)
{
    struct stat st;
    return lstat(in_work(name), &st) == 0;
}

static char *log_text(void)
{
    return (char *)test_slurp(in_work("log.txt"), NULL);
}

static uint8_t *asset_bytes;
static size_t asset_size;

static void assert_asset_unchanged(void)
{
    size_t n = 0;
    uint8_t *now = test_slurp(in_work("a.fur"), &n);
    assert_int_equal(n, asset_size);
    assert_memory_equal(now, asset_bytes, n);
    free(now);
}

static void test_outputs_never_replace_the_asset(void **state)
{
    (void)state;
    assert_int_equal(symlink("a.fur", in_work("link.png")), 0);
    assert_int_equal(mkfifo(in_work("fifo.png"), 0600), 0);
    assert_int_equal(mkfifo(in_work("fifo.csv"), 0600), 0);
    mkdir(in_work("seq"), 0777);
    assert_int_equal(symlink("../a.fur", in_work("seq/frame_0001.png")), 0);
    mkdir(in_work("seq2"), 0777);
    assert_int_equal(link(in_work("a.fur"), in_work("seq2/frame_0002.png")), 0);
    char *cases[][14] = {
        {"a.fur", "--headless", "--out", "a.fur", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "link.png", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "fifo.png", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out-dir", "seq", "--frames", "3", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out-dir", "seq2", "--frames", "3", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "o.png", "--trace", "a.fur", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "o.png", "--trace", "link.png", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "o.png", "--trace", "fifo.csv", "--size", "32x32", "-q", NULL},
        {"a.fur", "--headless", "--out", "o.png", "--trace", "o.png", "--size", "32x32", "-q", NULL},
    };
    static const char *const named[] = {"a.fur", "link.png", "fifo.png", "seq/frame_0001.png",
                                        "seq2/frame_0002.png", "--trace a.fur", "--trace link.png",
                                        "--trace fifo.csv", "o.png"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(furview, 0, cases[i]);
        char *e = log_text();
        if (rc != 2 || !strstr(e, named[i]))
            fprintf(stderr, "case %zu: exit %d: %s\n", i, rc, e);
        assert_int_equal(rc, 2);
        assert_non_null(strstr(e, named[i]));
        free(e);
        assert_asset_unchanged();
    }
    assert_false(present("o.png"));
    assert_false(present("seq/frame_0000.png")); /* refused before any frame */
    struct stat st;
    assert_int_equal(lstat(in_work("fifo.png"), &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
}

/* Exit 3, the file and EFBIG named, nothing under its name, no temporary beside it. */
static void assert_write_failed(int rc, const char *file)
{
    char *e = log_text();
    if (rc != 3 || !strstr(e, file) || !strstr(e, "File too large"))
        fprintf(stderr, "expected exit 3 writing %s, got %d:\n%s\n", file, rc, e);
    assert_int_equal(rc, 3);
    assert_non_null(strstr(e, file));
    assert_non_null(strstr(e, "File too large"));
    free(e);
    assert_false(present(file));
    DIR *d = opendir(work);
    for (struct dirent *de; (de = readdir(d));)
        assert_null(strstr(de->d_name, ".tmp"));
    closedir(d);
}

static void test_write_failures_exit_3(void **state)
{
    (void)state;
    /* a 256x256 frame is past 1000 bytes of PNG */
    char *out[] = {"a.fur", "--headless", "--out", "big.png", "--size", "256x256", "--no-motion", "-q", NULL};
    assert_write_failed(run(furview, 1000, out), "big.png");
    mkdir(in_work("frames"), 0777);
    char *dir[] = {"a.fur", "--headless", "--out-dir", "frames", "--frames", "2", "--size", "256x256", "--no-motion",
                   "-q", NULL};
    assert_write_failed(run(furview, 1000, dir), "frames/frame_0000.png");
    assert_false(present("frames/frame_0001.png"));
    /* 40 rows of trace are past 1000 bytes; the 8x8 PNG is not */
    char *trace[] = {"a.fur", "--headless", "--out", "small.png", "--trace", "t.csv", "--frames", "40",
                     "--size", "8x8", "--settle", "0", "--motion-res", "8", "-q", NULL};
    assert_write_failed(run(furview, 1000, trace), "t.csv");
    /* without the limit: the trace whole (a header and a row per frame), the PNG a PNG */
    assert_int_equal(run(furview, 0, trace), 0);
    char *t = (char *)test_slurp(in_work("t.csv"), NULL);
    int lines = 0;
    for (char *p = t; *p; p++)
        lines += *p == '\n';
    free(t);
    assert_int_equal(lines, 41);
    size_t n = 0;
    uint8_t *png = test_slurp(in_work("small.png"), &n);
    assert_true(n > 8);
    assert_memory_equal(png, "\x89PNG\r\n\x1a\n", 8);
    free(png);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_furview_outputs FURVIEW FURBAKE WORKDIR\n");
        return 1;
    }
    furview = argv[1];
    furbake = argv[2];
    snprintf(work, sizeof work, "%s", argv[3]);
    if (test_fresh_dir(work) != 0)
        return 1;
    char *bake[] = {"bake", "builtin:sphere:16", "--hair-size", "64", "-o", "a.fur", "-q", NULL};
    if (run(furbake, 0, bake) != 0) {
        fprintf(stderr, "furbake bake failed\n");
        return 1;
    }
    asset_bytes = test_slurp(in_work("a.fur"), &asset_size);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outputs_never_replace_the_asset),
        cmocka_unit_test(test_write_failures_exit_3),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(asset_bytes);
    return rc;
}
