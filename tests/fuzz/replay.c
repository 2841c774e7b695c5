/* replay.c — runs a libFuzzer target over corpus files and folders, without
 * libFuzzer (any compiler, under the sanitizers of the build). Exits non-zero
 * on an empty corpus, so a lost corpus cannot pass silently.
 *   replay [--ext .X] PATH... [--optional DIR]...   (--ext filters folders' files) */
#define _DEFAULT_SOURCE
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: %s: cannot open\n", path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *d = malloc(n > 0 ? (size_t)n : 1);
    size_t got = fread(d, 1, (size_t)n, f);
    fclose(f);
    LLVMFuzzerTestOneInput(d, got);
    free(d);
    return 1;
}

static const char *only_ext; /* --ext .X: in folders, only files ending so */

static int wanted(const char *name)
{
    if (!only_ext)
        return 1;
    size_t n = strlen(name), e = strlen(only_ext);
    return n >= e && strcmp(name + n - e, only_ext) == 0;
}

static size_t run_path(const char *path, int explicit_file)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "replay: %s: not found\n", path);
        exit(1);
    }
    if (!S_ISDIR(st.st_mode))
        return explicit_file || wanted(path) ? run_file(path) : 0;
    size_t n = 0;
    DIR *d = opendir(path);
    struct dirent *e;
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        char p[4096];
        snprintf(p, sizeof p, "%s/%s", path, e->d_name);
        n += run_path(p, 0);
    }
    if (d)
        closedir(d);
    return n;
}

int main(int argc, char **argv)
{
    size_t n = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--ext") == 0 && i + 1 < argc) {
            only_ext = argv[++i];
            continue;
        }
        struct stat st;
        if (strcmp(argv[i], "--optional") == 0 && i + 1 < argc) {
            /* a folder that may be absent (the shared test data) */
            if (stat(argv[++i], &st) == 0)
                n += run_path(argv[i], 0);
            else
                printf("replay: %s absent, not replayed\n", argv[i]);
            continue;
        }
        n += run_path(argv[i], 1);
    }
    printf("replay: %zu inputs\n", n);
    return n ? 0 : 1;
}
