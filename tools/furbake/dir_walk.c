/* dir_walk.c — the folder walk of `furbake validate DIR` (dir_walk.h): iterative, so a
 * tree of any depth is walked whole; each real folder and file once (seen_set.h). */
#define _POSIX_C_SOURCE 200809L
#include "dir_walk.h"

#include "cli.h"
#include "seen_set.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* One folder being walked: its path and its sorted entry names, up to next. */
typedef struct frame {
    char *path;
    char **names;
    size_t count, next;
} frame;

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void frame_free(frame *f)
{
    for (size_t i = 0; i < f->count; i++)
        free(f->names[i]);
    free(f->names);
    free(f->path);
}

/* Reads path's entries (less dotfiles, counted) into f, sorted; takes path. 0, -1 no memory,
 * -2 unreadable. */
static int frame_open(frame *f, char *path, int verbose, dir_walk_stats *st)
{
    memset(f, 0, sizeof *f);
    f->path = path;
    DIR *d = opendir(path);
    if (!d) {
        fprintf(stderr, "furbake validate: %s: cannot read directory: %s\n", path, strerror(errno));
        return -2;
    }
    size_t cap = 0;
    int rc = 0;
    struct dirent *e;
    errno = 0;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.') {
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
                st->hidden++;
                if (verbose)
                    fprintf(stderr, "furbake validate: skipped hidden %s/%s\n", path, e->d_name);
            }
            continue;
        }
        if (f->count == cap) {
            cap = cap ? cap * 2 : 32;
            char **n = realloc(f->names, cap * sizeof *n);
            if (!n) {
                rc = -1;
                break;
            }
            f->names = n;
        }
        if (!(f->names[f->count] = strdup(e->d_name))) {
            rc = -1;
            break;
        }
        f->count++;
    }
    if (rc == 0 && errno) {
        fprintf(stderr, "furbake validate: %s: cannot read directory: %s\n", path, strerror(errno));
        rc = -2;
    }
    closedir(d);
    if (f->count)
        qsort(f->names, f->count, sizeof *f->names, cmp_str);
    return rc;
}

int dir_walk(const char *root, int verbose, int (*found)(void *user, const char *path), void *user,
             dir_walk_stats *stats)
{
    memset(stats, 0, sizeof *stats);
    seen_set dirs = {0}, files = {0};
    frame *stack = NULL;
    size_t depth = 0, cap = 0;
    int rc = 0;
    struct stat st;
    char *top = strdup(root);
    if (!top)
        return -1;
    if (stat(root, &st) != 0 || seen_set_add(&dirs, st.st_dev, st.st_ino) < 0) {
        free(top);
        seen_set_free(&dirs);
        return -1;
    }
    stats->folders = 1;
    stack = malloc(sizeof *stack);
    cap = 1;
    if (!stack) {
        free(top);
        seen_set_free(&dirs);
        return -1;
    }
    rc = frame_open(&stack[0], top, verbose, stats);
    depth = 1;
    while (rc == 0 && depth > 0) {
        frame *f = &stack[depth - 1];
        if (f->next == f->count) {
            frame_free(f);
            depth--;
            continue;
        }
        const char *name = f->names[f->next++];
        size_t len = strlen(f->path) + strlen(name) + 2;
        char *p = malloc(len);
        if (!p) {
            rc = -1;
            break;
        }
        snprintf(p, len, "%s/%s", f->path, name);
        if (stat(p, &st) != 0) {
            const int why = errno;
            struct stat lst;
            if (lstat(p, &lst) == 0 && S_ISLNK(lst.st_mode) && (why == ENOENT || why == ELOOP)) {
                stats->dangling++;
                if (verbose)
                    fprintf(stderr, "furbake validate: skipped %s: a link to nothing\n", p);
            } else {
                fprintf(stderr, "furbake validate: %s: cannot read: %s\n", p, strerror(why));
                rc = -2;
            }
            free(p);
        } else if (S_ISDIR(st.st_mode)) {
            int seen = seen_set_add(&dirs, st.st_dev, st.st_ino);
            if (seen < 0) {
                rc = -1;
                free(p);
            } else if (seen) {
                stats->revisits++;
                if (verbose)
                    fprintf(stderr, "furbake validate: skipped %s: a folder already visited\n", p);
                free(p);
            } else {
                if (depth == cap) {
                    frame *n = realloc(stack, 2 * cap * sizeof *n);
                    if (!n) {
                        rc = -1;
                        free(p);
                        break;
                    }
                    stack = n;
                    cap *= 2;
                }
                stats->folders++;
                rc = frame_open(&stack[depth], p, verbose, stats); /* takes p */
                depth++;
            }
        } else if (S_ISREG(st.st_mode)) {
            if (bake_file_kind_of(p) != BAKE_FILE_UNKNOWN || cli_is_fur_file(p)) {
                int seen = seen_set_add(&files, st.st_dev, st.st_ino);
                if (seen < 0)
                    rc = -1;
                else if (seen)
                    stats->revisits++;
                else if (found(user, p) != 0)
                    rc = -1;
            }
            free(p);
        } else {
            stats->other++;
            if (verbose)
                fprintf(stderr, "furbake validate: skipped %s: not a regular file\n", p);
            free(p);
        }
    }
    while (depth > 0)
        frame_free(&stack[--depth]);
    free(stack);
    seen_set_free(&dirs);
    seen_set_free(&files);
    return rc;
}
