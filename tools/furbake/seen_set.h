/* seen_set.h — a set of (device, inode) pairs: the folders and files a directory walk has
 * seen, so that links never make it visit one twice. Open addressing, kept at most half
 * full: constant expected time per lookup, however many folders a tree holds. */
#ifndef FURBAKE_SEEN_SET_H
#define FURBAKE_SEEN_SET_H

#include <stddef.h>
#include <sys/types.h>

typedef struct seen_slot {
    dev_t dev;
    ino_t ino;
    int used;
} seen_slot;

typedef struct seen_set {
    seen_slot *slots;
    size_t cap, count; /* cap: 0 or a power of two */
    size_t probes;     /* slots looked at, over all calls (for tests) */
} seen_set;

/* 1 when (dev, ino) was already there, else adds it and returns 0 (-1: no memory). */
int seen_set_add(seen_set *s, dev_t dev, ino_t ino);
void seen_set_free(seen_set *s);

#endif
