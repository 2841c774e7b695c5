/* cli_run.h — what the end-to-end tests of the command-line tools share: running a tool as
 * a shell command with its stderr kept in the work folder, reading that stderr back, and
 * reading JSON reports. Include after <cmocka.h> (the JSON readers fail the test). */
#ifndef FURBAKE_CLI_RUN_H
#define FURBAKE_CLI_RUN_H

#include <cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "testutil.h"

/* Runs 'exe' args (a shell fragment: args may redirect stdout) with stderr going to
 * work/stderr.txt; returns its exit status, -1 if it did not exit (a signal). */
static inline int test_cli_run(const char *exe, const char *work, const char *args)
{
    char cmd[8192];
    if (snprintf(cmd, sizeof cmd, "'%s' %s 2>'%s/stderr.txt'", exe, args, work) >= (int)sizeof cmd)
        return -1;
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The stderr of the last test_cli_run() in work (malloc'ed, NUL-terminated). */
static inline char *test_cli_stderr(const char *work)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    return (char *)test_slurp(path, NULL);
}

/* work/name parsed as JSON; fails the test when it is not JSON. */
static inline cJSON *test_load_json(const char *work, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", work, name);
    char *text = (char *)test_slurp(path, NULL);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    return j;
}

/* The member at a dotted path ("stats.overlap.pairs"), or NULL. */
static inline const cJSON *test_json_at(const cJSON *j, const char *path)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *save = NULL, *k = strtok_r(buf, ".", &save); k && j; k = strtok_r(NULL, ".", &save))
        j = cJSON_GetObjectItemCaseSensitive(j, k);
    return j;
}

/* The number at a dotted path; fails the test when it is not one. */
static inline double test_json_num(const cJSON *j, const char *path)
{
    const cJSON *x = test_json_at(j, path);
    if (!cJSON_IsNumber(x))
        fail_msg("%s is not a number", path);
    return x->valuedouble;
}

#endif
