/* bench_util.h — what every benchmark here needs: a monotonic clock, medians with their
 * spread, how busy the machine was, and the row format of ./dev bench's one table.
 *
 * A figure is one line on stdout (everything else a benchmark says goes to stderr):
 *
 *   @row<TAB>figure<TAB>value<TAB>spread<TAB>baseline<TAB>ratio<TAB>target<TAB>verdict<TAB>machine
 *
 * value is the median of the figure's samples and spread their min..max (bench_row_stat;
 * "-" for a figure that is one number, not a timing: a size, a count); baseline is what the
 * figure is held against, measured in the same run, with its own min..max ("-" when there is
 * none); ratio = value / baseline (medians); verdict is ok or MISS against the target, "-"
 * for a figure without one, and "unresolved" for a difference of timings whose spread
 * reaches zero (bench_row_diff: noise larger than the figure, judged neither way).
 *
 * machine says whether a timing (a figure in s, ms or us) counts; a size or a count shows
 * "-" and always counts. A timing is "noisy" when, while it was measured, the machine was
 * busy with other work or its samples scattered:
 *   - others' CPU: the share of all the machine's CPU time (/proc/stat: user, nice, system,
 *     irq, softirq and steal, on every CPU) that was not this benchmark's own or its waited-for
 *     children's (/proc/self/stat), over the row's measurement, above BENCH_NOISY_OTHERS (10%);
 *   - or the spread: (max - min) / median of the value or the baseline above
 *     BENCH_NOISY_SPREAD (30%).
 * A row's measurement is the time since the previous row (the first: since the program's
 * first bench_now()); rows printed together (within 0.2 s) share the one before them. A
 * noisy row keeps its verdict but is not counted: ./dev bench counts ok and MISS over the
 * rows that are quiet, and lists the noisy ones apart. ./dev bench collects the rows of every
 * benchmark and prints them as one table. Header only: furview's --bench includes it too.
 */
#ifndef FURBAKE_BENCH_UTIL_H
#define FURBAKE_BENCH_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BENCH_NOISY_OTHERS 0.10 /* others' share of the machine's CPU time */
#define BENCH_NOISY_SPREAD 0.30 /* (max - min) / median */

/* CPU seconds from /proc: *machine the whole machine's busy time (every CPU), *own this
 * process's and its waited-for children's; *cpus the CPU count. 0 on success. */
static inline int bench_cpu_times(double *machine, double *own, int *cpus)
{
    char line[512];
    FILE *f = fopen("/proc/stat", "r");
    if (!f)
        return -1;
    unsigned long long v[8] = {0};
    int n = 0, ok = 0;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "cpu ", 4) == 0)
            ok = sscanf(line + 4, "%llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
                        &v[5], &v[6], &v[7]) == 8;
        else if (strncmp(line, "cpu", 3) == 0)
            n++;
    }
    fclose(f);
    /* user nice system idle iowait irq softirq steal: all but idle and iowait */
    const double hz = 100.0; /* USER_HZ, the unit of /proc/stat and /proc/PID/stat on Linux */
    *machine = (double)(v[0] + v[1] + v[2] + v[5] + v[6] + v[7]) / hz;
    *cpus = n > 0 ? n : 1;
    f = fopen("/proc/self/stat", "r");
    if (!f || !ok)
        return f ? (fclose(f), -1) : -1;
    size_t got = fread(line, 1, sizeof line - 1, f);
    fclose(f);
    line[got] = 0;
    const char *p = strrchr(line, ')'); /* the name may hold spaces */
    unsigned long long t[4];
    /* after "pid (comm)": state ppid pgrp session tty tpgid flags minflt cminflt majflt
     * cmajflt, then utime stime cutime cstime */
    if (!p || sscanf(p + 1, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %llu %llu %llu %llu", &t[0], &t[1], &t[2],
                     &t[3]) != 4)
        return -1;
    *own = (double)(t[0] + t[1] + t[2] + t[3]) / hz;
    return 0;
}

/* The row measurement's window (see the top): where it began and the last share found. */
typedef struct bench_window {
    int started;
    double wall, machine, own;
    double others; /* the last window's share, NAN where /proc could not be read */
} bench_window;
static bench_window bench_win;

static inline void bench_window_start(double now)
{
    int cpus;
    bench_win.started = 1;
    bench_win.wall = now;
    if (bench_cpu_times(&bench_win.machine, &bench_win.own, &cpus) != 0)
        bench_win.machine = NAN;
}

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    const double now = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    if (!bench_win.started) {
        bench_win.others = NAN;
        bench_window_start(now);
    }
    return now;
}

/* Others' share of the machine's CPU time since the window began (a window under 0.2 s:
 * the previous one's); starts the next window. */
static inline double bench_others_share(void)
{
    const double now = bench_now();
    if (now - bench_win.wall < 0.2)
        return bench_win.others;
    double machine, own;
    int cpus;
    double share = NAN;
    if (isfinite(bench_win.machine) && bench_cpu_times(&machine, &own, &cpus) == 0) {
        share = ((machine - bench_win.machine) - (own - bench_win.own)) / ((now - bench_win.wall) * cpus);
        share = share < 0 ? 0 : share > 1 ? 1 : share;
    }
    bench_win.others = share;
    bench_window_start(now);
    return share;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of v[0..n); sorts v (so v[0] is then the minimum). */
static inline double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* A figure's samples in short: median, min, max (n = 0: one number, no spread). */
typedef struct bench_stat {
    double med, min, max;
    int n;
} bench_stat;

/* The samples v[0..n), each times scale (a unit change); v is left as it was. A sample
 * that is NAN (a run that failed) makes the whole figure NAN. */
static inline bench_stat bench_stats(const double *v, int n, double scale)
{
    bench_stat s = {NAN, NAN, NAN, n};
    double *c = n > 0 ? malloc((size_t)n * sizeof *c) : NULL;
    if (!c)
        return s;
    int bad = 0;
    for (int i = 0; i < n; i++) {
        c[i] = scale * v[i];
        bad |= !isfinite(c[i]);
    }
    if (!bad) {
        s.med = bench_median(c, n);
        s.min = c[0];
        s.max = c[n - 1];
    }
    free(c);
    return s;
}

/* One number (a size, a count, a figure computed from medians): no spread. */
static inline bench_stat bench_exact(double x)
{
    bench_stat s = {x, x, x, 0};
    return s;
}

/* What a row's target is. */
typedef enum bench_target {
    BENCH_INFO,         /* no target: the figure is shown, not judged */
    BENCH_AT_MOST,      /* ok when value <= target (in the value's unit) */
    BENCH_RATIO_AT_MOST /* ok when value / baseline <= target */
} bench_target;

/* "12.34 ms", "0.1234 s", "1234 MB": four significant digits above 1, four decimals
 * below, never an exponent. */
static inline void bench_format(char *buf, size_t size, double v, const char *unit)
{
    if (!isfinite(v))
        snprintf(buf, size, "-");
    else if (fabs(v) >= 1000)
        snprintf(buf, size, "%.0f %s", v, unit);
    else if (fabs(v) >= 1)
        snprintf(buf, size, "%.4g %s", v, unit);
    else
        snprintf(buf, size, "%.4f %s", v, unit);
}

/* "min..max unit", or "-" for one number. */
static inline void bench_format_spread(char *buf, size_t size, bench_stat s, const char *unit)
{
    char lo[48], hi[48];
    if (s.n == 0 || !isfinite(s.min)) {
        snprintf(buf, size, "-");
        return;
    }
    bench_format(lo, sizeof lo, s.min, "");
    bench_format(hi, sizeof hi, s.max, unit);
    lo[strcspn(lo, " ")] = 0;
    snprintf(buf, size, "%s..%s", lo, hi);
}

/* (max - min) / median, 0 for one number. */
static inline double bench_spread(bench_stat s)
{
    return s.n == 0 ? 0 : s.med > 0 ? (s.max - s.min) / s.med : (s.max > s.min ? INFINITY : 0);
}

/* The machine column (see the top); spread: the row's, judged against BENCH_NOISY_SPREAD. */
static inline void bench_machine(char *buf, size_t size, double spread)
{
    const double others = bench_others_share();
    char o[32];
    if (isfinite(others))
        snprintf(o, sizeof o, "others %.0f%% CPU", 100 * others);
    else
        snprintf(o, sizeof o, "others' CPU unknown");
    if (isfinite(others) && others > BENCH_NOISY_OTHERS)
        snprintf(buf, size, "noisy: %s", o);
    else if (spread > BENCH_NOISY_SPREAD)
        snprintf(buf, size, "noisy: spread %.0f%%, %s", 100 * spread, o);
    else
        snprintf(buf, size, "quiet: %s", o);
}

/* A figure in s, ms or us is a timing, which the machine's load can disturb; a size or a
 * count is not (its machine column is "-", and it always counts). */
static inline int bench_is_timing(const char *unit)
{
    return !strcmp(unit, "s") || !strcmp(unit, "ms") || !strcmp(unit, "us");
}

static inline void bench_emit(const char *figure, const char *v, const char *spread, const char *b, const char *r,
                              const char *t, const char *verdict, double rel_spread, const char *unit)
{
    char m[64] = "-";
    if (bench_is_timing(unit))
        bench_machine(m, sizeof m, rel_spread);
    printf("@row\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", figure, v, spread, b, r, t, verdict, m);
    fflush(stdout);
}

static inline void bench_format_base(char *b, size_t size, const char *base_name, bench_stat base, const char *unit)
{
    if (!base_name) {
        snprintf(b, size, "-");
        return;
    }
    char bv[64], bs[128];
    bench_format(bv, sizeof bv, base.med, unit);
    bench_format_spread(bs, sizeof bs, base, unit);
    if (base.n)
        snprintf(b, size, "%s %s [%s]", base_name, bv, bs);
    else
        snprintf(b, size, "%s %s", base_name, bv);
}

/* The target's text into t and the verdict for a median x and ratio (NAN: none). A figure
 * that could not be measured (NAN), or came out negative (a difference of two timings lost
 * in noise), is a MISS where it has a target: never a pass by accident. */
static inline const char *bench_judge(double x, double ratio, const char *unit, bench_target kind, double target,
                                      char *t, size_t size)
{
    if (kind == BENCH_AT_MOST) {
        char tv[48];
        bench_format(tv, sizeof tv, target, unit);
        snprintf(t, size, "<= %s", tv);
        return isfinite(x) && x >= 0 && x <= target ? "ok" : "MISS";
    }
    if (kind == BENCH_RATIO_AT_MOST) {
        snprintf(t, size, "<= %.3gx", target);
        return isfinite(ratio) && ratio >= 0 && x >= 0 && ratio <= target ? "ok" : "MISS";
    }
    snprintf(t, size, "-");
    return "-";
}

static inline void bench_format_ratio(char *r, size_t size, double ratio)
{
    if (isfinite(ratio))
        snprintf(r, size, "%.3gx", ratio);
    else
        snprintf(r, size, "-");
}

/* One row (see the top) from a figure's samples (bench_stats) or one number (bench_exact);
 * base likewise, ignored when base_name is NULL. An absolute target is in unit. */
static inline void bench_row_stat(const char *figure, bench_stat value, const char *unit, const char *base_name,
                                  bench_stat base, bench_target kind, double target)
{
    char v[64], sp[128], b[256], r[32], t[64];
    bench_format(v, sizeof v, value.med, unit);
    bench_format_spread(sp, sizeof sp, value, unit);
    bench_format_base(b, sizeof b, base_name, base, unit);
    const int has_base = base_name && isfinite(base.med) && base.med > 0;
    const double ratio = has_base ? value.med / base.med : NAN;
    bench_format_ratio(r, sizeof r, ratio);
    const char *verdict = bench_judge(value.med, ratio, unit, kind, target, t, sizeof t);
    bench_emit(figure, v, sp, b, r, t, verdict, fmax(bench_spread(value), has_base ? bench_spread(base) : 0), unit);
}

/* One row of one number each (a size, a count): bench_row_stat without a spread. */
static inline void bench_row(const char *figure, double value, const char *unit, const char *base_name,
                             double base, bench_target kind, double target)
{
    bench_row_stat(figure, bench_exact(value), unit, base_name, bench_exact(base), kind, target);
}

/* The row of a timing's samples v[0..n), each times scale (s to ms: 1e3), against the
 * samples b[0..bn) of a baseline (base_name NULL: none). v and b are left as they were. */
static inline void bench_row_runs(const char *figure, const double *v, int n, double scale, const char *unit,
                                  const char *base_name, const double *b, int bn, bench_target kind, double target)
{
    bench_row_stat(figure, bench_stats(v, n, scale), unit, base_name,
                   base_name ? bench_stats(b, bn, scale) : bench_exact(NAN), kind, target);
}

/* A figure that is a difference of two timings taken in the same rounds (d[r] = one config's
 * time minus another's in round r, n rounds): the median of the paired differences, shown with
 * their min..max and quartiles. Where the lower quartile is not above zero the noise is as
 * large as the figure: the row says so ("unresolved") and is not judged. The quartiles judge
 * the spread here (a difference's min..max is wide beside its median by nature): only others'
 * CPU makes such a row noisy. d is sorted in place. */
static inline void bench_row_diff(const char *figure, double *d, int n, const char *unit, const char *base_name,
                                  double base, bench_target kind, double target)
{
    qsort(d, (size_t)n, sizeof *d, bench_cmp_double);
    const double q1 = d[n / 4], q3 = d[(3 * n) / 4 < n ? (3 * n) / 4 : n - 1];
    bench_stat s = bench_stats(d, n, 1.0);
    char fig[256];
    snprintf(fig, sizeof fig, "%s [quartiles %.3g..%.3g %s]", figure, q1, q3, unit);
    char v[64], sp[128], b[256];
    bench_format(v, sizeof v, s.med, unit);
    bench_format_spread(sp, sizeof sp, s, unit);
    bench_format_base(b, sizeof b, base_name, bench_exact(base), unit);
    if (q1 > 0) {
        char r[32], t[64];
        const double ratio = base_name && base > 0 ? s.med / base : NAN;
        bench_format_ratio(r, sizeof r, ratio);
        const char *verdict = bench_judge(s.med, ratio, unit, kind, target, t, sizeof t);
        bench_emit(fig, v, sp, b, r, t, verdict, 0, unit);
        return;
    }
    bench_emit(fig, v, sp, b, "-", kind == BENCH_INFO ? "-" : "judged when resolved", "unresolved", 0, unit);
}

#endif
