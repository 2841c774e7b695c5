/* dir_walk.h — every mesh and asset below a folder, for `furbake validate DIR`. */
#ifndef FURBAKE_DIR_WALK_H
#define FURBAKE_DIR_WALK_H

#include <stddef.h>

typedef struct dir_walk_stats {
    size_t hidden, dangling, revisits, other; /* entries skipped, by kind */
    size_t folders;                           /* real folders visited, the root included */
} dir_walk_stats;

/* Calls found(user, path) for every mesh file (by extension) and .fur asset (by its magic)
 * below root, in sorted order at every level (reports are reproducible): each real folder
 * and file once however links lead to it (a (device, inode) set: a cycle ends there), at
 * any depth (the walk keeps its own stack, bounded by the folders that exist). Dotfiles,
 * dangling links and entries that are neither folders nor regular files are skipped and
 * counted (and named on stderr when verbose).
 * Returns 0; -1 when out of memory or found() failed; -2 when a folder or entry below root
 * cannot be read (a message naming it went to stderr). */
int dir_walk(const char *root, int verbose, int (*found)(void *user, const char *path), void *user,
             dir_walk_stats *stats);

#endif
