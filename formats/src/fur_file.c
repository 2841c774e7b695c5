/* fur_file.c — fur_open_regular (fur/file.h): the one way an input file is opened; and
 * fur_open_input, the same with the reader's error messages. */
#define _POSIX_C_SOURCE 200809L
#include "fur/file.h"
#include "fur_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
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

fur_result fur_open_input(const char *path, int *fd, uint64_t *size, fur_error *err)
{
    struct stat st;
    int not_regular;
    *fd = fur_open_regular(path, &st, &not_regular);
    if (*fd < 0)
        return not_regular ? fur_set_error(err, FUR_ERR_IO, "%s: %s", path,
                                           S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file")
                           : fur_set_error(err, FUR_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    *size = (uint64_t)st.st_size;
    return FUR_OK;
}
