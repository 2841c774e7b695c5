/* outputs.c — outputs that would destroy an input or each other, refused before any work:
 * the one check of furbake and furview (libc only).
 *
 * Existing files are compared by device and inode (so "a.obj", "./a.obj", a hard
 * link or a symbolic link to it are one file); files not there yet by their
 * normalised absolute path (the real path of the folder, plus the name). An
 * output that exists must be a regular file: the writers rename a finished
 * temporary file over the target, which would replace a device node or a FIFO. */
#define _DEFAULT_SOURCE
#include "outputs.h"

#include <stdio.h>

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct file_key {
    int exists;
    dev_t dev;
    ino_t ino;
    char *norm; /* normalised absolute path, or NULL */
} file_key;

/* The absolute path of p with "." and ".." and repeated slashes resolved, the
 * folder through realpath when it exists. Returns a malloc'd string or NULL. */
static char *normalise(const char *p)
{
    const char *slash = strrchr(p, '/');
    char dir[PATH_MAX];
    const char *base = slash ? slash + 1 : p;
    if (slash) {
        size_t n = slash == p ? 1 : (size_t)(slash - p);
        if (n >= sizeof dir)
            return NULL;
        memcpy(dir, p, n);
        dir[n] = 0;
    } else {
        strcpy(dir, ".");
    }
    char real[PATH_MAX];
    size_t need = strlen(base) + 2;
    if (realpath(dir, real)) {
        char *out = malloc(strlen(real) + need);
        if (out)
            sprintf(out, "%s/%s", strcmp(real, "/") == 0 ? "" : real, base);
        return out;
    }
    /* The folder does not exist: lexical normalisation of cwd + p. */
    char cwd[PATH_MAX] = "";
    if (p[0] != '/' && !getcwd(cwd, sizeof cwd))
        return NULL;
    size_t len = strlen(cwd) + strlen(p) + 2;
    char *joined = malloc(len), *out = malloc(len + 1);
    if (!joined || !out) {
        free(joined);
        free(out);
        return NULL;
    }
    snprintf(joined, len, "%s/%s", cwd, p);
    size_t k = 0;
    for (char *save = NULL, *tok = strtok_r(joined, "/", &save); tok; tok = strtok_r(NULL, "/", &save)) {
        if (strcmp(tok, ".") == 0)
            continue;
        if (strcmp(tok, "..") == 0) {
            while (k > 0 && out[k - 1] != '/')
                k--;
            if (k > 0)
                k--;
            continue;
        }
        out[k++] = '/';
        size_t t = strlen(tok);
        memcpy(out + k, tok, t);
        k += t;
    }
    if (k == 0)
        out[k++] = '/';
    out[k] = 0;
    free(joined);
    return out;
}

static void key_of(const char *p, file_key *k, struct stat *st)
{
    memset(k, 0, sizeof *k);
    if (stat(p, st) == 0) {
        k->exists = 1;
        k->dev = st->st_dev;
        k->ino = st->st_ino;
    }
    k->norm = normalise(p);
}

static int same(const file_key *a, const file_key *b)
{
    if (a->exists && b->exists)
        return a->dev == b->dev && a->ino == b->ino;
    return a->norm && b->norm && strcmp(a->norm, b->norm) == 0;
}

int tool_check_outputs(const char *cmd, const tool_output *outs, size_t nout, const char *const *inputs,
                       const char *const *notes, size_t nin)
{
    int rc = 0;
    file_key *ok = calloc(nout ? nout : 1, sizeof *ok), *ik = calloc(nin ? nin : 1, sizeof *ik);
    if (!ok || !ik) {
        free(ok);
        free(ik);
        fprintf(stderr, "%s: out of memory\n", cmd);
        return TOOL_EXIT_IO;
    }
    for (size_t j = 0; j < nin; j++)
        if (inputs[j]) {
            struct stat ist;
            key_of(inputs[j], &ik[j], &ist);
        }
    for (size_t i = 0; i < nout && !rc; i++) {
        const tool_output *o = &outs[i];
        if (!o->path)
            continue;
        if (!*o->path) {
            fprintf(stderr, "%s: %s: empty file name\n", cmd, o->option);
            rc = TOOL_EXIT_USAGE;
            break;
        }
        if (o->may_be_stdout && strcmp(o->path, "-") == 0)
            continue;
        struct stat st;
        key_of(o->path, &ok[i], &st);
        if (ok[i].exists && !S_ISREG(st.st_mode)) {
            fprintf(stderr, "%s: %s %s: %s, not a regular file: refusing to replace it\n", cmd, o->option,
                    o->path, S_ISDIR(st.st_mode) ? "a directory" : "exists");
            rc = TOOL_EXIT_USAGE;
            break;
        }
        for (size_t j = 0; j < nin && !rc; j++) {
            if (!inputs[j])
                continue;
            if (same(&ok[i], &ik[j])) {
                fprintf(stderr, "%s: %s %s is the input %s%s%s: refusing to overwrite it\n", cmd, o->option,
                        o->path, inputs[j], notes && notes[j] ? " " : "", notes && notes[j] ? notes[j] : "");
                rc = TOOL_EXIT_USAGE;
            }
        }
        for (size_t j = 0; j < i && !rc; j++)
            if (outs[j].path && (ok[j].exists || ok[j].norm) && same(&ok[i], &ok[j])) {
                fprintf(stderr, "%s: %s %s and %s %s name the same file\n", cmd, outs[j].option, outs[j].path,
                        o->option, o->path);
                rc = TOOL_EXIT_USAGE;
            }
    }
    for (size_t i = 0; i < nout; i++)
        free(ok[i].norm);
    for (size_t j = 0; j < nin; j++)
        free(ik[j].norm);
    free(ok);
    free(ik);
    return rc;
}
