/* test_depfile.c — `furbake bake --depfile` read by a real GNU make and a real ninja:
 * file names with spaces, '$', '#' and ':' are the same files to both, touching one
 * makes the asset out of date, and names neither can hold (a newline and a TAB that
 * would start a recipe line) are refused before anything is written. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bake/image.h"
#include "testutil.h"

static char *furbake_exe;
static char work[1024];

/* Runs argv in dir, stdout and stderr to dir/out.txt; returns the exit status. */
static int run_in(const char *dir, char *const argv[])
{
    pid_t pid = fork();
    if (pid == 0) {
        char log[1200];
        snprintf(log, sizeof log, "%s/out.txt", dir);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fd < 0 || chdir(dir) != 0)
            _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        execvp(argv[0], argv);
        _exit(127);
    }
    int st;
    if (pid < 0 || waitpid(pid, &st, 0) != pid)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *out_of(const char *dir)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/out.txt", dir);
    return (char *)test_slurp(p, NULL);
}

static void put(const char *dir, const char *name, const void *data, size_t n)
{
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static int exists_in(const char *dir, const char *name)
{
    char p[2048];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return lstat(p, &st) == 0;
}

/* A unit quad in glTF: its buffer in the file bin_name, its base colour texture in png_name. */
static void write_quad_gltf(const char *dir, const char *gltf, const char *bin_uri, const char *bin_name,
                            const char *png_uri, const char *png_name)
{
    float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    float uv[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    uint8_t bin[92];
    memcpy(bin, pos, 48);
    memcpy(bin + 48, uv, 32);
    memcpy(bin + 80, idx, 12);
    put(dir, bin_name, bin, sizeof bin);
    uint8_t px[4 * 4 * 4];
    for (int i = 0; i < 64; i++)
        px[i] = (uint8_t)(i % 4 == 3 ? 255 : 40 * (i % 4));
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, png_name);
    assert_int_equal(bake_image_write_png(p, 4, 4, px, NULL), BAKE_OK);
    char json[4096];
    int n = snprintf(json, sizeof json,
        "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1},\"indices\":2,"
        "\"material\":0}]}],"
        "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}],"
        "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"%s\"}],"
        "\"buffers\":[{\"byteLength\":92,\"uri\":\"%s\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":32},{\"buffer\":0,\"byteOffset\":80,\"byteLength\":12}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
        "\"min\":[0,0,0],\"max\":[1,1,0]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
        "{\"bufferView\":2,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}]}",
        png_uri, bin_uri);
    put(dir, gltf, json, (size_t)n);
}

/* Sets a file's times to now + dt seconds. */
static void touch_at(const char *dir, const char *name, int dt)
{
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct timespec ts[2];
    clock_gettime(CLOCK_REALTIME, &ts[0]);
    ts[0].tv_sec += dt;
    ts[1] = ts[0];
    assert_int_equal(utimensat(AT_FDCWD, p, ts, 0), 0);
}

#define BIN "a b$c#d:e.bin"
#define PNG "t ex$#.png"
#define LEN "len map $1.png"
#define DEN "den#map.png"
#define COL "col: or.png"

static void odd_names_setup(const char *dir)
{
    /* '#' and ' ' percent-escaped in the URI, as a glTF exporter writes them */
    write_quad_gltf(dir, "m.gltf", "a%20b$c%23d:e.bin", BIN, "t%20ex$%23.png", PNG);
    uint8_t grey[4 * 4 * 4];
    memset(grey, 200, sizeof grey);
    char p[2048];
    const char *maps[] = {LEN, DEN, COL};
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, maps[i]);
        assert_int_equal(bake_image_write_png(p, 4, 4, grey, NULL), BAKE_OK);
    }
}

static const char *const odd_deps[] = {"m.gltf", BIN, PNG, LEN, DEN, COL};

/* make: the depfile included by a Makefile; make -q says up to date, then out of date
 * after any one dependency is touched (and up to date again when the asset is newer). */
static void test_make_reads_depfile(void **state)
{
    (void)state;
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/make", work);
    mkdir(dir, 0777);
    odd_names_setup(dir);
    char *bake[] = {furbake_exe, "bake", "m.gltf", "-o", "out.fur", "--hair-size", "64",
                    "--length-map", LEN, "--density-map", DEN, "--color", COL, "--depfile", "out.d", "-q", NULL};
    assert_int_equal(run_in(dir, bake), 0);
    char *dep;
    {
        char p[1200];
        snprintf(p, sizeof p, "%s/out.d", dir);
        dep = (char *)test_slurp(p, NULL);
    }
    /* the escapes make and ninja both read, written by hand */
    assert_non_null(strstr(dep, "out.fur: "));
    assert_non_null(strstr(dep, "a\\ b$$c\\#d\\:e.bin "));
    assert_non_null(strstr(dep, "t\\ ex$$\\#.png "));
    assert_non_null(strstr(dep, " len\\ map\\ $$1.png "));
    assert_non_null(strstr(dep, " den\\#map.png "));
    assert_non_null(strstr(dep, " col\\:\\ or.png\n"));
    free(dep);
    const char mk[] = "include out.d\nout.fur:\n\ttouch out.fur\n";
    put(dir, "Makefile", mk, sizeof mk - 1);
    char *q[] = {"make", "-q", "out.fur", NULL};
    touch_at(dir, "out.fur", 100);
    assert_int_equal(run_in(dir, q), 0);
    for (size_t i = 0; i < sizeof odd_deps / sizeof *odd_deps; i++) {
        touch_at(dir, "out.fur", 100);
        touch_at(dir, odd_deps[i], 200);
        int rc = run_in(dir, q);
        if (rc != 1) {
            char *o = out_of(dir);
            fprintf(stderr, "make -q after touching '%s': %d\n%s\n", odd_deps[i], rc, o);
            free(o);
        }
        assert_int_equal(rc, 1); /* 1: needs remaking; 2 would be make's own error */
        touch_at(dir, "out.fur", 300);
        assert_int_equal(run_in(dir, q), 0);
        touch_at(dir, odd_deps[i], 0);
    }
}

/* ninja: deps = gcc reads the depfile after the build; ninja -t deps lists each name as
 * it is on disk, and a touched dependency makes ninja run the bake again. */
static void test_ninja_reads_depfile(void **state)
{
    (void)state;
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/ninja", work);
    mkdir(dir, 0777);
    odd_names_setup(dir);
    char nj[4096];
    int n = snprintf(nj, sizeof nj,
                     "rule bake\n  command = '%s' bake m.gltf -o out.fur --hair-size 64 --length-map 'len map $$1.png'"
                     " --density-map 'den#map.png' --color 'col: or.png' --depfile out.d -q\n"
                     "  depfile = out.d\n  deps = gcc\nbuild out.fur: bake\n",
                     furbake_exe);
    put(dir, "build.ninja", nj, (size_t)n);
    for (size_t i = 0; i < sizeof odd_deps / sizeof *odd_deps; i++)
        touch_at(dir, odd_deps[i], -10000); /* mtimes ninja compares: all in the past */
    char *build[] = {"ninja", NULL}, *dry[] = {"ninja", "-n", NULL}, *deps[] = {"ninja", "-t", "deps", NULL};
    assert_int_equal(run_in(dir, build), 0);
    assert_int_equal(run_in(dir, deps), 0);
    char *o = out_of(dir);
    for (size_t i = 0; i < sizeof odd_deps / sizeof *odd_deps; i++) {
        char line[256];
        snprintf(line, sizeof line, "\n    %s\n", odd_deps[i]);
        if (!strstr(o, line))
            fprintf(stderr, "ninja -t deps lacks '%s':\n%s\n", odd_deps[i], o);
        assert_non_null(strstr(o, line));
    }
    free(o);
    assert_int_equal(run_in(dir, dry), 0);
    o = out_of(dir);
    assert_non_null(strstr(o, "no work to do"));
    free(o);
    /* touching the buffer, the image and a map (every escape among them; make tries them all) */
    for (size_t i = 1; i < 4; i++) {
        touch_at(dir, "out.fur", -5000);
        touch_at(dir, odd_deps[i], -4000);
        assert_int_equal(run_in(dir, dry), 0);
        o = out_of(dir);
        assert_null(strstr(o, "no work to do"));
        free(o);
        assert_int_equal(run_in(dir, build), 0);
        assert_int_equal(run_in(dir, dry), 0);
        o = out_of(dir);
        assert_non_null(strstr(o, "no work to do"));
        free(o);
    }
}

/* A buffer file whose name holds "\n\ttouch${IFS}PWNED": in a depfile it would be a
 * recipe line. Refused with exit 2 naming the file; no asset, no depfile, and make
 * (which reads whatever depfile there is) creates no PWNED. So is every other name
 * neither tool can hold, whether it comes from the mesh or from the command line. */
static void test_injection_refused(void **state)
{
    (void)state;
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/inject", work);
    mkdir(dir, 0777);
    write_quad_gltf(dir, "m.gltf", "m.gltf\\n\\ttouch${IFS}PWNED", "m.gltf\n\ttouch${IFS}PWNED", "t.png", "t.png");
    char *bake[] = {furbake_exe, "bake", "m.gltf", "-o", "out.fur", "--hair-size", "64",
                    "--depfile", "out.d", NULL};
    assert_int_equal(run_in(dir, bake), 2);
    char *o = out_of(dir);
    assert_non_null(strstr(o, "m.gltf\\n\\ttouch${IFS}PWNED"));
    assert_non_null(strstr(o, "--depfile"));
    free(o);
    assert_false(exists_in(dir, "out.d"));
    assert_false(exists_in(dir, "out.fur"));
    const char mk[] = "-include out.d\nout.fur:\n\ttrue\n";
    put(dir, "Makefile", mk, sizeof mk - 1);
    char *m[] = {"make", "out.fur", NULL};
    run_in(dir, m);
    assert_false(exists_in(dir, "PWNED"));
    /* without --depfile the same mesh bakes: the refusal is the depfile's */
    char *plain[] = {furbake_exe, "bake", "m.gltf", "-o", "out.fur", "--hair-size", "64", "-q", NULL};
    assert_int_equal(run_in(dir, plain), 0);
    char p0[1200];
    snprintf(p0, sizeof p0, "%s/out.fur", dir);
    assert_int_equal(remove(p0), 0);

    /* Names on the command line are refused before the import: a builtin mesh that would
     * take minutes to bake is refused at once. */
    static char *const bad[] = {"x\ny.png", "x\ry.png", "x\ty.png", "x;touch PWNED.png", "x|y.png",
                                      "SHELL=y.png", "x*.png", "x?.png", "x[1].png", "x\\ y.png", "x'y.png",
                                      "x\"y.png", "x`y`.png", "lib(x.png)", "x\x7fy.png"};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        uint8_t grey[16];
        memset(grey, 128, sizeof grey);
        char p[2048];
        snprintf(p, sizeof p, "%s/%s", dir, bad[i]);
        assert_int_equal(bake_image_write_png(p, 2, 2, grey, NULL), BAKE_OK);
        char *b[] = {furbake_exe, "bake", "builtin:sphere:400", "-o", "big.fur", "--hair-size", "4096",
                     "--length-map", bad[i], "--depfile", "big.d", NULL};
        time_t t0 = time(NULL);
        int rc = run_in(dir, b);
        if (rc != 2)
            fprintf(stderr, "--length-map '%s': exit %d\n", bad[i], rc);
        assert_int_equal(rc, 2);
        assert_true(time(NULL) - t0 < 5);
        assert_false(exists_in(dir, "big.d"));
        assert_false(exists_in(dir, "big.fur"));
    }
    /* '%' makes a target a pattern rule: refused in the asset's name, kept in a dependency */
    char *pct[] = {furbake_exe, "bake", "builtin:sphere:8", "-o", "o%.fur", "--depfile", "o.d", "-q", NULL};
    assert_int_equal(run_in(dir, pct), 2);
    assert_false(exists_in(dir, "o%.fur"));
    assert_false(exists_in(dir, "PWNED"));
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_depfile FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    snprintf(work, sizeof work, "%s", argv[2]);
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_make_reads_depfile),
        cmocka_unit_test(test_ninja_reads_depfile),
        cmocka_unit_test(test_injection_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
