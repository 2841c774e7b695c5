/* bench_proc.h — what the benchmarks that time whole furbake processes share: the path of a
 * program beside the benchmark, one child run with its wall time, CPU time and peak memory,
 * and a median with its range. Header-only, POSIX. */
#ifndef FURBAKE_BENCH_PROC_H
#define FURBAKE_BENCH_PROC_H

#include "bench_util.h"

#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* out = the folder of this program, '/', rel (e.g. "../furbake/furbake"). -1 (said on stderr
 * as who) when /proc/self/exe cannot be read. */
static inline int bench_beside_self(const char *who, const char *rel, char *out, size_t size)
{
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        fprintf(stderr, "%s: cannot find myself\n", who);
        return -1;
    }
    self[n] = 0;
    snprintf(out, size, "%s/%s", dirname(self), rel);
    return 0;
}

/* Runs argv as a child, its stdout on our stderr (only rows on our stdout): *wall in s from
 * before the fork to after the wait, *cpu its user + system time in s, *rss its peak resident
 * memory in bytes (each may be NULL). Returns its exit status, -1 where it did not exit. */
static inline int bench_spawn(const char *who, char *const argv[], double *wall, double *cpu, double *rss)
{
    fflush(stdout);
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        dup2(STDERR_FILENO, STDOUT_FILENO);
        execv(argv[0], argv);
        fprintf(stderr, "%s: cannot run %s: %s\n", who, argv[0], strerror(errno));
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid)
        return -1;
    if (wall)
        *wall = bench_now() - t0;
    if (cpu)
        *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
               1e-6 * (double)ru.ru_stime.tv_usec;
    if (rss)
        *rss = 1024.0 * (double)ru.ru_maxrss;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* The median of v[0..n) with its min and max (sorts v). */
static inline void bench_median_range(double *v, int n, double *med, double *mn, double *mx)
{
    *med = bench_median(v, n);
    *mn = v[0];
    *mx = v[n - 1];
}

#endif
