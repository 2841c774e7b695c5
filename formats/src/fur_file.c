/* fur_file.c — fur_open_regular (fur/file.h): the one way an input file is opened. */
#define _POSIX_C_SOURCE 200809L
#include "fur/file.h"

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

int fur_open_regular(const char *path, struct stat *st, int *not_regular)
{
    *not_regular = 0;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    if (fstat(fd, st) != 0) {
        int e = errno;
        close(fd);
        errno = e;
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        *not_regular = 1;
        close(fd);
        return -1;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    return fd;
}
