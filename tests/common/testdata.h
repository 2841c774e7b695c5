/* testdata.h — where ../shared/data is, for tests that read it. */
#ifndef FURBAKE_TESTDATA_H
#define FURBAKE_TESTDATA_H

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

/* The shared data folder, or NULL when it is absent (the caller then skips). */
static inline const char *testdata_dir(void)
{
    const char *dir = getenv("FURBAKE_DATA_DIR");
    struct stat st;
    if (!dir || !*dir || stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return NULL;
    return dir;
}

/* Exits with CTest's skip code and a message when the shared data is missing. */
#define TESTDATA_REQUIRE(dir_var)                                                          \
    const char *dir_var = testdata_dir();                                                  \
    if (!dir_var) {                                                                        \
        fprintf(stderr, "SKIP: shared test data not found (FURBAKE_DATA_DIR=%s)\n",        \
                getenv("FURBAKE_DATA_DIR") ? getenv("FURBAKE_DATA_DIR") : "(unset)");      \
        return 77;                                                                         \
    }

#endif
