/* fur/file.h — opening an input file the way every reader of furbake does (POSIX).
 *
 * fur_open_regular() opens path read-only without blocking (open() would block on a FIFO,
 * and a device could be read without end) and keeps it only when what it opened is a
 * regular file, which it then reads blocking as usual. The .fur reader, furbake info and
 * the bake library's importers all open their inputs through it. */
#ifndef FUR_FILE_H
#define FUR_FILE_H

#include <sys/stat.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The descriptor (>= 0, close-on-exec), with fstat's answer in *st; or -1 with errno set
 * (it could not be opened or looked at), or -1 with *not_regular set and st->st_mode saying
 * what it is instead (a folder, a FIFO, a device, a socket). */
int fur_open_regular(const char *path, struct stat *st, int *not_regular);

#ifdef __cplusplus
}
#endif
#endif
