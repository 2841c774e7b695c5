/* bench_util.h — what every benchmark here needs: a monotonic clock, medians, and the
 * row format of ./dev bench's one table.
 *
 * A figure is one line on stdout (everything else a benchmark says goes to stderr):
 *
 *   @row<TAB>figure<TAB>value<TAB>baseline<TAB>ratio<TAB>target<TAB>verdict
 *
 * value is the median; baseline is what the figure is held against, measured in the same
 * run ("-" when there is none); ratio = value / baseline; verdict is ok or MISS against the
 * target, "-" for a figure without one, and "unresolved" for a difference of timings whose
 * spread reaches zero (bench_row_diff: noise larger than the figure, judged neither way). ./dev bench collects the rows of every benchmark
 * and prints them as one table. Header only: furview's --bench includes it too.
 */
#ifndef FURBAKE_BENCH_UTIL_H
#define FURBAKE_BENCH_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

/* One row (see the top). base_name NULL: no baseline. value, base and an
 * absolute target are in unit. A figure that could not be measured (NAN), or came
 * out negative (a difference of two timings lost in noise), is a MISS where it has
 * a target: never a pass by accident. */
static inline void bench_row(const char *figure, double value, const char *unit, const char *base_name,
                             double base, bench_target kind, double target)
{
    char v[64], b[160], r[32], t[64], bv[64];
    bench_format(v, sizeof v, value, unit);
    int has_base = base_name && isfinite(base) && base > 0;
    double ratio = has_base ? value / base : NAN;
    if (base_name) {
        bench_format(bv, sizeof bv, base, unit);
        snprintf(b, sizeof b, "%s %s", base_name, bv);
    } else {
        snprintf(b, sizeof b, "-");
    }
    if (isfinite(ratio))
        snprintf(r, sizeof r, "%.3gx", ratio);
    else
        snprintf(r, sizeof r, "-");
    const char *verdict = "-";
    if (kind == BENCH_AT_MOST) {
        char tv[48];
        bench_format(tv, sizeof tv, target, unit);
        snprintf(t, sizeof t, "<= %s", tv);
        verdict = isfinite(value) && value >= 0 && value <= target ? "ok" : "MISS";
    } else if (kind == BENCH_RATIO_AT_MOST) {
        snprintf(t, sizeof t, "<= %.3gx", target);
        verdict = isfinite(ratio) && ratio >= 0 && value >= 0 && ratio <= target ? "ok" : "MISS";
    } else {
        snprintf(t, sizeof t, "-");
    }
    printf("@row\t%s\t%s\t%s\t%s\t%s\t%s\n", figure, v, b, r, t, verdict);
    fflush(stdout);
}

/* A figure that is a difference of two timings taken in the same rounds (d[r] = one config's
 * time minus another's in round r, n rounds): the median of the paired differences, shown with
 * their quartiles. Where the lower quartile is not above zero the noise is as large as the
 * figure: the row says so ("unresolved") and is not judged. d is sorted in place. */
static inline void bench_row_diff(const char *figure, double *d, int n, const char *unit, const char *base_name,
                                  double base, bench_target kind, double target)
{
    qsort(d, (size_t)n, sizeof *d, bench_cmp_double);
    double med = bench_median(d, n), q1 = d[n / 4], q3 = d[(3 * n) / 4 < n ? (3 * n) / 4 : n - 1];
    char fig[256];
    snprintf(fig, sizeof fig, "%s [quartiles %.3g..%.3g %s]", figure, q1, q3, unit);
    if (q1 > 0) {
        bench_row(fig, med, unit, base_name, base, kind, target);
        return;
    }
    char v[64], b[160];
    bench_format(v, sizeof v, med, unit);
    if (base_name) {
        char bv[64];
        bench_format(bv, sizeof bv, base, unit);
        snprintf(b, sizeof b, "%s %s", base_name, bv);
    } else {
        snprintf(b, sizeof b, "-");
    }
    printf("@row\t%s\t%s\t%s\t-\t%s\tunresolved\n", fig, v, b, kind == BENCH_INFO ? "-" : "judged when resolved");
    fflush(stdout);
}

#endif
