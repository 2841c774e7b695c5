/* bench_overlap_cli.c — the exact UV overlap check (uv.overlap, with uv.coverage
 * beside it) as a user meets it: whole `furbake validate` processes on meshes whose
 * UVs overlap or stack.
 *
 *   bench_overlap_cli [--furbake PATH] [--dir DIR] [--runs R]
 *
 * Writes two OBJ files to DIR (default out/bench), by its own writer (no libbake):
 *
 *   stacked100k.obj  50,000 unit quads apart in space, each mapped to the same UV
 *                    square (0.1..0.9): 100,000 triangles on two UV triangles, every
 *                    copy its own island (a tiled or voxel export): the pair budget
 *                    runs out, the check must stop and say so, quickly;
 *   chart20k.obj     20 copies of one 22 x 22 grid chart (19,360 triangles): an
 *                    instanced part whose copies share one chart;
 *
 * and validates them, and DIR/scan20k.obj where bench_layout_cli wrote it (the
 * scan-like mesh with mirrored, overlapping UVs), R times each (default 5), taking
 * turns, as
 *   furbake validate X.obj --json X.validate.json -v
 * fork + exec + wait4, wall time from before the fork to after wait4; the checks'
 * own times from the timings line -v prints (uv.overlap and uv.coverage). Rows:
 * medians with min and max.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_proc.h"

#define MAX_RUNS 15

/* copies of an n x n grid chart: positions apart per copy, UVs shared. */
static int write_stack(const char *path, uint32_t copies, uint32_t n)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench_overlap_cli: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    for (uint32_t c = 0; c < copies; c++)
        for (uint32_t j = 0; j <= n; j++)
            for (uint32_t i = 0; i <= n; i++)
                fprintf(f, "v %u %u %u\n", i, j, 3 * c);
    for (uint32_t j = 0; j <= n; j++)
        for (uint32_t i = 0; i <= n; i++)
            fprintf(f, "vt %.6f %.6f\n", 0.1 + 0.8 * i / n, 0.1 + 0.8 * j / n);
    uint32_t nv = (n + 1) * (n + 1);
    for (uint32_t c = 0; c < copies; c++)
        for (uint32_t j = 0; j < n; j++)
            for (uint32_t i = 0; i < n; i++) {
                uint32_t a = j * (n + 1) + i + 1, b = a + 1, d = a + n + 1, e = d + 1, o = c * nv;
                fprintf(f, "f %u/%u %u/%u %u/%u\n", a + o, a, b + o, b, e + o, e);
                fprintf(f, "f %u/%u %u/%u %u/%u\n", a + o, a, e + o, e, d + o, d);
            }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad)
        fprintf(stderr, "bench_overlap_cli: cannot write %s\n", path);
    return bad;
}

typedef struct job {
    const char *name;
    char obj[PATH_MAX], json[PATH_MAX];
    double wall[MAX_RUNS], overlap[MAX_RUNS], coverage[MAX_RUNS];
} job;

/* The figure after "NAME " in the timings line, in ms; NAN when absent. */
static double timing(const char *text, const char *name)
{
    const char *t = strstr(text, "timings:");
    char key[64];
    snprintf(key, sizeof key, " %s ", name);
    const char *p = t ? strstr(t, key) : NULL;
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

static int validate_once(char *furbake, job *j, int r)
{
    char *argv[] = {furbake, "validate", j->obj, "--json", j->json, "-v", NULL};
    int fd[2];
    if (pipe(fd))
        return 1;
    fflush(stdout);
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0)
        return 1;
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], STDERR_FILENO);
        dup2(fd[1], STDOUT_FILENO);
        execv(argv[0], argv);
        fprintf(stderr, "bench_overlap_cli: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    static char text[1 << 16];
    size_t len = 0;
    ssize_t k;
    while ((k = read(fd[0], text + len, sizeof text - 1 - len)) > 0)
        len += (size_t)k;
    text[len] = 0;
    close(fd[0]);
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return 1;
    j->wall[r] = bench_now() - t0;
    /* exit 1: the overlap is an error finding, which is the point here */
    if (!WIFEXITED(status) || WEXITSTATUS(status) > 1) {
        fprintf(stderr, "bench_overlap_cli: furbake validate %s failed:\n%s\n", j->obj, text);
        return 1;
    }
    j->overlap[r] = timing(text, "uv.overlap");
    j->coverage[r] = timing(text, "uv.coverage");
    if (r == 0) {
        const char *f = strstr(text, "uv.overlap ");
        const char *e = f ? strchr(f, '\n') : NULL;
        fprintf(stderr, "bench_overlap_cli: %s: %.*s\n", j->name, f && e ? (int)(e - f) : 0, f ? f : "");
    }
    return 0;
}

int main(int argc, char **argv)
{
    char furbake[PATH_MAX + 32];
    if (bench_beside_self("bench_overlap_cli", "../furbake/furbake", furbake, sizeof furbake))
        return 1;
    const char *dir = "out/bench";
    int runs = 5;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--furbake") == 0 && i + 1 < argc)
            snprintf(furbake, sizeof furbake, "%s", argv[++i]);
        else if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc)
            dir = argv[++i];
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: bench_overlap_cli [--furbake PATH] [--dir DIR] [--runs R]\n");
            return 2;
        }
    }
    runs = runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs;
    mkdir(dir, 0777);
    static job jobs[3] = {{.name = "stacked100k"}, {.name = "chart20k"}, {.name = "scan20k"}};
    int nj = 0;
    for (int k = 0; k < 3; k++) {
        job *j = &jobs[k];
        snprintf(j->obj, sizeof j->obj, "%s/%s.obj", dir, j->name);
        snprintf(j->json, sizeof j->json, "%s/%s.validate.json", dir, j->name);
        if (k == 0 && write_stack(j->obj, 50000, 1))
            return 1;
        if (k == 1 && write_stack(j->obj, 20, 22))
            return 1;
        if (k == 2 && access(j->obj, R_OK) != 0) {
            fprintf(stderr, "bench_overlap_cli: %s is missing (bench_layout_cli writes it): its rows skipped\n",
                    j->obj);
            break;
        }
        nj = k + 1;
    }
    for (int r = 0; r < runs; r++)
        for (int k = 0; k < nj; k++)
            if (validate_once(furbake, &jobs[k], r))
                return 1;
    for (int k = 0; k < nj; k++) {
        job *j = &jobs[k];
        double med, mn, mx, omed, omn, omx, cmed, cmn, cmx;
        bench_median_range(j->wall, runs, &med, &mn, &mx);
        bench_median_range(j->overlap, runs, &omed, &omn, &omx);
        bench_median_range(j->coverage, runs, &cmed, &cmn, &cmx);
        char fig[256];
        snprintf(fig, sizeof fig, "furbake validate %s.obj: wall [min %.3f, max %.3f]", j->name, mn, mx);
        bench_row(fig, med, "s", NULL, NAN, BENCH_INFO, 0);
        snprintf(fig, sizeof fig, "  %s: check uv.overlap [min %.1f, max %.1f]", j->name, omn, omx);
        bench_row(fig, omed, "ms", NULL, NAN, BENCH_INFO, 0);
        snprintf(fig, sizeof fig, "  %s: check uv.coverage [min %.1f, max %.1f]", j->name, cmn, cmx);
        bench_row(fig, cmed, "ms", NULL, NAN, BENCH_INFO, 0);
    }
    return 0;
}
