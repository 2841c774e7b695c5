/* test_validate_walk.c — `furbake validate DIR` over trees made here: every mesh found at
 * any depth (a tree whose only mesh is 300 folders down, with a link cycle beside it), a
 * tree of 20,000 folders walked with a (device, inode) set whose probes stay constant per
 * folder (seen_set.c, counted: no timing), a folder with no mesh an error (exit 1, also with
 * -q), and a path the system cannot name (longer than PATH_MAX) an error naming it (3). */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "seen_set.h"

static const char *furbake, *work;
static char err_text[16384];

static int run(const char *args)
{
    char cmd[8192], path[1200];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    snprintf(cmd, sizeof cmd, "'%s' %s >/dev/null 2>'%s'", furbake, args, path);
    int st = system(cmd);
    FILE *f = fopen(path, "rb");
    size_t n = f ? fread(err_text, 1, sizeof err_text - 1, f) : 0;
    err_text[n] = 0;
    if (f)
        fclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static const char quad_obj[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                               "vt 0.1 0.1\nvt 0.9 0.1\nvt 0.9 0.9\nvt 0.1 0.9\n"
                               "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* total.files of the batch report furbake wrote to work/name. */
static int files_in(const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 22];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(j, "total"), "files");
    assert_non_null(t);
    int k = (int)t->valuedouble;
    cJSON_Delete(j);
    return k;
}

static void fresh(const char *dir)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(mkdir(dir, 0777), 0);
}

/* The exit status of validating the quad on its own: what a folder holding only it gives. */
static int quad_status(void)
{
    char path[1200], args[2048];
    snprintf(path, sizeof path, "%s/quad.obj", work);
    write_file(path, quad_obj);
    snprintf(args, sizeof args, "validate '%s' -q", path);
    int rc = run(args);
    assert_true(rc == 0 || rc == 1);
    return rc;
}

/* The only mesh is 300 folders down (the walk stopped at 64 and said "no meshes found",
 * exit 0); a link at the bottom back to the top ends there. */
static void test_deep_tree(void **state)
{
    (void)state;
    const int want = quad_status();
    char root[1024], path[4096], args[4096];
    snprintf(root, sizeof root, "%s/deep", work);
    fresh(root);
    size_t n = (size_t)snprintf(path, sizeof path, "%s", root);
    for (int i = 0; i < 300; i++) {
        n += (size_t)snprintf(path + n, sizeof path - n, "/d");
        assert_int_equal(mkdir(path, 0777), 0);
    }
    char mesh[4200], link[4200];
    snprintf(mesh, sizeof mesh, "%s/bottom.obj", path);
    write_file(mesh, quad_obj);
    snprintf(link, sizeof link, "%s/up", path);
    char abs_root[4096];
    assert_non_null(realpath(root, abs_root));
    assert_int_equal(symlink(abs_root, link), 0); /* absolute: the work folder may be given relative */
    snprintf(args, sizeof args, "validate '%s' --json '%s/deep.json'", root, work);
    assert_int_equal(run(args), want);
    assert_int_equal(files_in("deep.json"), 1);
    assert_non_null(strstr(err_text, "1 folder or file already visited"));
    assert_null(strstr(err_text, "no meshes found"));
}

/* 20,000 folders (200 x 100), a mesh in every 1000th: all 20 found. The walk's (device,
 * inode) set is checked on its own below; here the whole walk runs on a real tree. */
static void test_many_folders(void **state)
{
    (void)state;
    char root[1024], path[1200], args[4096], done[1200];
    snprintf(root, sizeof root, "%s/many", work);
    /* Made once and kept (deleting 20,000 folders can take a minute on a busy disk); a
     * hidden marker, which the walk skips, says the tree is whole. */
    snprintf(done, sizeof done, "%s/.complete", root);
    struct stat st;
    if (stat(done, &st) == 0)
        goto walk;
    fresh(root);
    int k = 0;
    for (int i = 0; i < 200; i++) {
        snprintf(path, sizeof path, "%s/%03d", root, i);
        assert_int_equal(mkdir(path, 0777), 0);
        for (int j = 0; j < 100; j++, k++) {
            snprintf(path, sizeof path, "%s/%03d/%02d", root, i, j);
            assert_int_equal(mkdir(path, 0777), 0);
            if (k % 1000 == 0) {
                snprintf(path, sizeof path, "%s/%03d/%02d/m.obj", root, i, j);
                write_file(path, quad_obj);
            }
        }
    }
    write_file(done, "");
walk:
    snprintf(args, sizeof args, "validate '%s' --json '%s/many.json' -q", root, work);
    assert_int_equal(run(args), quad_status());
    assert_int_equal(files_in("many.json"), 20);
}

/* The set's probes per lookup stay bounded however many folders there are: 200,000 keys
 * as a file system hands them out (consecutive inodes, two devices), each added and then
 * looked up again. A list scan (the walk's set before) needs about n^2/2 = 2e10 probes. */
static void test_seen_set_probes(void **state)
{
    (void)state;
    seen_set s = {0};
    const size_t n = 200000;
    size_t ops = 0;
    /* checked as it goes (8 probes a lookup on average, at any point), so a quadratic set
     * fails within the first few hundred keys instead of running for minutes */
#define BOUNDED()                                                                                 \
    do {                                                                                          \
        if (s.probes > 8 * ++ops + 64)                                                            \
            fail_msg("%zu probes for %zu lookups: not constant per lookup", s.probes, ops);       \
    } while (0)
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(seen_set_add(&s, (dev_t)(i & 1 ? 2049 : 64768), (ino_t)(1000 + i / 2)), 0);
        BOUNDED();
    }
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(seen_set_add(&s, (dev_t)(i & 1 ? 2049 : 64768), (ino_t)(1000 + i / 2)), 1);
        BOUNDED();
    }
    assert_int_equal(seen_set_add(&s, 7, 1000), 0); /* same inode, another device: another file */
    assert_int_equal(s.count, n + 1);
#undef BOUNDED
    seen_set_free(&s);
}

/* A folder with nothing to check is an error, so a pipeline does not pass having checked
 * nothing: alone, beside a good mesh, with -q, and a folder of other files. */
static void test_no_meshes_is_an_error(void **state)
{
    (void)state;
    char root[1024], other[1024], path[1200], args[4096];
    snprintf(root, sizeof root, "%s/empty", work);
    fresh(root);
    snprintf(other, sizeof other, "%s/notes", work);
    fresh(other);
    snprintf(path, sizeof path, "%s/readme.txt", other);
    write_file(path, "not a mesh\n");
    snprintf(path, sizeof path, "%s/sub", other);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(args, sizeof args, "validate '%s'", root);
    assert_int_equal(run(args), 1);
    assert_non_null(strstr(err_text, "no meshes found"));
    snprintf(args, sizeof args, "validate '%s' -q", root);
    assert_int_equal(run(args), 1);
    assert_non_null(strstr(err_text, "no meshes found"));
    snprintf(args, sizeof args, "validate '%s' -q", other);
    assert_int_equal(run(args), 1);
    assert_non_null(strstr(err_text, "in 2 folders"));
    snprintf(path, sizeof path, "%s/quad.obj", work);
    snprintf(args, sizeof args, "validate '%s' '%s' -q", path, root);
    assert_int_equal(run(args), 1);
}

/* Deeper than a path can say (over PATH_MAX, 4096): the walk cannot name the folder to the
 * system; an error naming where it stopped (3), not a silent skip. Made with mkdirat. */
static void test_path_too_long(void **state)
{
    (void)state;
    char root[1024], args[4096], name[201];
    snprintf(root, sizeof root, "%s/long", work);
    fresh(root);
    memset(name, 'n', 200);
    name[200] = 0;
    int fd = open(root, O_RDONLY | O_DIRECTORY);
    assert_true(fd >= 0);
    for (int i = 0; i < 25; i++) { /* 25 x 201 bytes: past 4096 */
        assert_int_equal(mkdirat(fd, name, 0777), 0);
        int next = openat(fd, name, O_RDONLY | O_DIRECTORY);
        assert_true(next >= 0);
        close(fd);
        fd = next;
    }
    int m = openat(fd, "deep.obj", O_WRONLY | O_CREAT, 0644);
    assert_true(m >= 0);
    assert_int_equal(write(m, quad_obj, sizeof quad_obj - 1), (ssize_t)(sizeof quad_obj - 1));
    close(m);
    close(fd);
    snprintf(args, sizeof args, "validate '%s' -q", root);
    assert_int_equal(run(args), 3);
    assert_non_null(strstr(err_text, "nnnnnnnn"));
    assert_non_null(strstr(err_text, "cannot read"));
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_validate_walk FURBAKE WORKDIR\n");
        return 2;
    }
    furbake = argv[1];
    work = argv[2];
    mkdir(work, 0777);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seen_set_probes),
        cmocka_unit_test(test_deep_tree),
        cmocka_unit_test(test_many_folders),
        cmocka_unit_test(test_no_meshes_is_an_error),
        cmocka_unit_test(test_path_too_long),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
