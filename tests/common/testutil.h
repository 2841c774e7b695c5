/* testutil.h — small things many tests need. */
#ifndef FURBAKE_TESTUTIL_H
#define FURBAKE_TESTUTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* A whole file, NUL-terminated (for text). A file that cannot be read fails
 * the test program on the spot: every caller expects it to be there. */
static inline uint8_t *test_slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "FAIL: %s: cannot open\n", path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *d = n >= 0 ? malloc((size_t)n + 1) : NULL;
    size_t got = d ? fread(d, 1, (size_t)n, f) : 0;
    fclose(f);
    if (!d || got != (size_t)n) {
        fprintf(stderr, "FAIL: %s: cannot read\n", path);
        exit(1);
    }
    d[got] = 0;
    if (size)
        *size = got;
    return d;
}

/* dir/name in one of four rotating buffers (four may be in use at once, e.g. as the
 * arguments of one call). */
static inline const char *test_path_in(const char *dir, const char *name)
{
    static char buf[4][4200];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

/* Empties dir, making it (and its parents) where missing; 0 on success. */
static inline int test_fresh_dir(const char *dir)
{
    char cmd[4200];
    if (snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir) >= (int)sizeof cmd)
        return -1;
    return system(cmd) == 0 ? 0 : -1;
}

#endif
