/* junit.h — `furbake validate --junit FILE`: the run as a JUnit XML report (junit.c). */
#ifndef FURBAKE_JUNIT_H
#define FURBAKE_JUNIT_H

#include "cli.h"

typedef struct cli_junit cli_junit;

/* An empty report (NULL when out of memory). */
cli_junit *cli_junit_new(void);
void cli_junit_free(cli_junit *j);
/* A validated mesh's testcase: a <failure> per error finding, its warnings as system-out.
 * 0, or -1 when out of memory. */
int cli_junit_report(cli_junit *j, const char *name, const bake_report *r, double seconds);
/* A mesh that could not be validated: a <failure> (failure != 0: its content is at fault)
 * or an <error> (it could not be read), of type type. 0 or -1. */
int cli_junit_problem(cli_junit *j, const char *name, int failure, const char *type, const char *message,
                      double seconds);
/* The whole report to path ("-": stdout), atomically (cli_write_text). 0 or -1 (err set). */
int cli_junit_write(cli_junit *j, const char *path, bake_error *err);

#endif
