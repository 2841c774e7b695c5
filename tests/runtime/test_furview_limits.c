/* test_furview_limits.c — furview refuses unbounded or out-of-range options up front, with
 * exit status 2 and a message naming the option: the motion's work (--dt, --settle,
 * --frames, --motion-res: furview --help "bounded work"), --scale's range and what it does
 * to the asset's hair length, and numbers too small for a float (accepted, rounded).
 * The refusals come before any work: the asset named does not exist, so a run that got
 * past the checks ends with 3 (cannot load), one refused with 2. Only the --scale check
 * against a real asset opens GL (llvmpipe). */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

static const char *furview, *furbake, *work;
static char missing[1100], err_text[8192];

static int run(const char *asset, const char *args)
{
    char cmd[8192], path[1200];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --headless --size 32x32 --out '%s/o.png' -q %s >/dev/null 2>'%s'",
             furview, asset, work, args, path);
    int st = system(cmd);
    FILE *f = fopen(path, "rb");
    size_t n = f ? fread(err_text, 1, sizeof err_text - 1, f) : 0;
    err_text[n] = 0;
    if (f)
        fclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void refused(const char *args, const char *want1, const char *want2)
{
    int rc = run(missing, args);
    if (rc != 2)
        fail_msg("furview %s: exit %d, expected 2 (refused before loading): %s", args, rc, err_text);
    if (!strstr(err_text, want1) || (want2 && !strstr(err_text, want2)))
        fail_msg("furview %s: message \"%s\" does not name \"%s\"%s%s", args, err_text, want1,
                 want2 ? " and " : "", want2 ? want2 : "");
}

/* Past every check: the missing asset is what stops it (3). */
static void accepted(const char *args)
{
    int rc = run(missing, args);
    if (rc != 3)
        fail_msg("furview %s: exit %d, expected 3 (accepted, then the asset is missing): %s", args, rc, err_text);
}

static void test_motion_work(void **state)
{
    (void)state;
    /* Work = res^2 x (64 x steps + sub-steps of 1/240 s). Before frame 0 at most
     * 2 x 256^2 x (64 x 120 + 480) = 1.0695e9: the settle's ceil(settle / dt) steps. */
    refused("--dt 1e-4", "motion steps", "before the first frame");       /* 20000 steps */
    refused("--dt 1e-30", "--dt 1e-30", "before the first frame");        /* 2e30 steps */
    refused("--dt 1e-45", "before the first frame", NULL);                /* a denormal dt */
    refused("--settle 30 --dt 0.05", "before the first frame", NULL);     /* 600 x (64 + 12) x 256^2 */
    refused("--motion-res 4096 --settle 1", "--motion-res 4096", NULL);   /* 4096^2 x 60 x 68 */
    refused("--motion-res 1024", "before the first frame", NULL);         /* 16 x the default */
    refused("--settle 4.1", "before the first frame", NULL);              /* 246 steps of 1/60 s */
    accepted("--settle 4");                    /* 240 steps, 960 sub-steps: the limit exactly */
    accepted("--motion-res 512 --settle 1");   /* 512^2 x 60 x 68: the limit exactly */
    accepted("--settle 30 --dt 1");            /* 256^2 x (64 x 30 + 7200) */
    accepted("--dt 1e-30 --settle 0");         /* one step of 1e-30 s */
    accepted("--dt 1e-4 --no-motion");         /* no motion: dt only times the clip */
    /* Over the run at most 256^2 x 2^18: the default settle and 3735 frames of 1/60 s. */
    accepted("--frames 3735");
    refused("--frames 3736", "over the run", "--frames 3736");
    refused("--frames 100000", "over the run", NULL);
    refused("--frames 100000 --dt 1 --settle 0 --motion-res 4096", "over the run", NULL);
    /* --settle has a range of its own, 0..30 s */
    refused("--dt 1 --settle 600", "--settle 600 is out of range", "0..30");
    refused("--settle -1", "--settle -1 is out of range", NULL);
}

static void test_ranges_and_tiny_numbers(void **state)
{
    (void)state;
    refused("--scale 1e-30", "--scale 1e-30 is out of range", "1e-6..1e6");
    refused("--scale 2e6", "--scale 2e6 is out of range", NULL);
    refused("--scale 0", "--scale", NULL);
    accepted("--scale 1e-6");
    refused("--dt 0", "--dt 0 is out of range", "(0, 1]");
    refused("--dt 1e-50", "--dt 1e-50 is out of range", "(0, 1]"); /* 0 as a float */
    refused("--dt 2", "--dt 2 is out of range", NULL);
    refused("--clip-time 1e39", "--clip-time", "3.4e38");
    refused("--clip-time nan", "--clip-time", NULL);
    accepted("--clip-time 1e-45"); /* a denormal: that value */
    accepted("--clip-time -1e-45");
    accepted("--clip-time 1e-50"); /* below every float: 0 */
    refused("--gust 1e-46 --gust 2", "--gust 2 is out of range", "0..1");
    accepted("--gust 1e-46");
}

/* --scale against the asset: a hair length of 1e-33 scaled by 1e-6 is below every normal
 * float (1.18e-38), which the motion cannot take; refused with 2 naming --scale (it failed
 * with 1 at the first motion step). */
static void test_scale_against_asset(void **state)
{
    (void)state;
    char asset[1100], cmd[4096];
    snprintf(asset, sizeof asset, "%s/tiny-hair.fur", work);
    snprintf(cmd, sizeof cmd,
             "'%s' bake builtin:sphere:16 --length 1e-33 --hair-radius 0.05 --density 100 --hair-size 64 "
             "-o '%s' -q",
             furbake, asset);
    assert_int_equal(system(cmd), 0);
    int rc = run(asset, "--scale 1e-6 --settle 0");
    if (rc != 2 || !strstr(err_text, "--scale 1e-06") || !strstr(err_text, "hair length"))
        fail_msg("exit %d: %s", rc, err_text);
    rc = run(asset, "--settle 0");
    if (rc != 0)
        fail_msg("unscaled: exit %d: %s", rc, err_text);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_furview_limits FURVIEW FURBAKE WORKDIR\n");
        return 1;
    }
    furview = argv[1];
    furbake = argv[2];
    work = argv[3];
    mkdir(work, 0777);
    snprintf(missing, sizeof missing, "%s/no-such-asset.fur", work);
    remove(missing);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_motion_work),
        cmocka_unit_test(test_ranges_and_tiny_numbers),
        cmocka_unit_test(test_scale_against_asset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
