/* bench_cli.c — furbake as a user runs it: whole processes, timed as /usr/bin/time -v does.
 *
 *   bench_cli [--furbake PATH] [--gen PATH] [--dir DIR] [--triangles N] [--runs R]
 *
 * Writes a UV torus of about N triangles (default 1000000) with gen_torus (not our
 * generators, not our exporter) to DIR/torus.glb (default out/bench), then runs, R
 * times each (default 5), taking turns so that load from elsewhere falls on all alike:
 *
 *   furbake bake DIR/torus.glb -o DIR/t.fur --hair-size 2048
 *   furbake validate DIR/torus.glb
 *   furbake info DIR/t.fur
 *   furbake bake DIR/torus.glb -o DIR/t-repack.fur --hair-size 2048 --fur-uv repack
 *     (the fur laid out anew by the bake, against the first bake, in the torus's own UVs)
 *   and the baseline: a process that reads the same file into memory (bench_cli --read FILE),
 *   t.fur read once untimed before it and info (the bake writes around the page cache), so both
 *   find it cached
 *
 * Each is fork + exec + wait4: wall time from before the fork to after wait4, peak
 * resident memory from wait4's rusage (ru_maxrss), medians with min..max. The children's output goes to
 * stderr. furbake and gen_torus are found beside this program in the build tree
 * (../furbake/furbake, ./gen_torus) unless given.
 */
#define _GNU_SOURCE
#include "fur/fur.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <limits.h>
#include <stdint.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_proc.h"

#define MAX_RUNS 15

/* The baseline process: the file's bytes into one malloc'ed buffer. */
static int read_mode(const char *path)
{
    int fd = open(path, O_RDONLY);
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0) {
        fprintf(stderr, "bench_cli --read: %s: %s\n", path, strerror(errno));
        return 1;
    }
    size_t size = (size_t)sb.st_size, got = 0;
    unsigned char *buf = malloc(size ? size : 1);
    if (!buf)
        return 1;
    while (got < size) {
        ssize_t k = read(fd, buf + got, size - got);
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    close(fd);
    /* one byte per page summed, so the read cannot be optimised away */
    unsigned sum = 0;
    for (size_t i = 0; i < got; i += 4096)
        sum += buf[i];
    free(buf);
    return got == size ? (int)(sum & 0) : 1;
}

typedef struct job {
    const char *name;
    char *argv[16];
    double wall[MAX_RUNS], cpu[MAX_RUNS], rss[MAX_RUNS];
} job;

static int run(job *j, int r)
{
    int rc = bench_spawn("bench_cli", j->argv, &j->wall[r], &j->cpu[r], &j->rss[r]);
    if (rc != 0) {
        fprintf(stderr, "bench_cli: %s exited with %d\n", j->name, rc);
        j->wall[r] = j->cpu[r] = j->rss[r] = NAN;
    }
    return rc;
}

static double file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (double)sb.st_size : NAN;
}

/* The asset sizes issue 20 sets targets for, each against the same bake with uncompressed
 * textures: the torus (--hair-size 2048) and, when given, the shared Fox (default options). */
static void asset_sizes(char *furbake, char *glb, char *fox, const char *dir)
{
    char packed[PATH_MAX], raw[PATH_MAX];
    char *mesh[2] = {glb, fox};
    const char *name[2] = {"torus.glb --hair-size 2048", "Fox (defaults)"};
    const double target[2] = {60, 8};
    for (int k = 0; k < 2 && mesh[k]; k++) {
        snprintf(packed, sizeof packed, "%s/size-%d.fur", dir, k);
        snprintf(raw, sizeof raw, "%s/size-%d-raw.fur", dir, k);
        char *hs = k == 0 ? "--hair-size" : NULL; /* the Fox: every option its default */
        job a = {.name = "bake", .argv = {furbake, "bake", mesh[k], "-o", packed, "-q", hs, "2048", NULL}};
        job b = {.name = "bake raw", .argv = {furbake, "bake", mesh[k], "-o", raw, "-q", "--hair-format",
                                            "rg8", "--base-format", "rgba8", hs, "2048", NULL}};
        run(&a, 0);
        run(&b, 0);
        char row[128];
        snprintf(row, sizeof row, "asset size: %s", name[k]);
        bench_row(row, file_size(packed) / 1e6, "MB", "uncompressed textures", file_size(raw) / 1e6, BENCH_AT_MOST,
                  target[k]);
    }
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--read") == 0)
        return read_mode(argv[2]);
    char self[PATH_MAX + 32], furbake[PATH_MAX + 32], gen[PATH_MAX + 32];
    if (bench_beside_self("bench_cli", "bench_cli", self, sizeof self) ||
        bench_beside_self("bench_cli", "../furbake/furbake", furbake, sizeof furbake) ||
        bench_beside_self("bench_cli", "gen_torus", gen, sizeof gen))
        return 1;
    const char *dir = "out/bench";
    char *fox = NULL;
    char *tris = "1000000";
    int runs = 5;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--furbake") == 0 && i + 1 < argc)
            snprintf(furbake, sizeof furbake, "%s", argv[++i]);
        else if (strcmp(argv[i], "--gen") == 0 && i + 1 < argc)
            snprintf(gen, sizeof gen, "%s", argv[++i]);
        else if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc)
            dir = argv[++i];
        else if (strcmp(argv[i], "--triangles") == 0 && i + 1 < argc)
            tris = argv[++i];
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--fox") == 0 && i + 1 < argc)
            fox = argv[++i];
        else {
            fprintf(stderr, "usage: bench_cli [--furbake PATH] [--gen PATH] [--dir DIR] [--triangles N] "
                            "[--runs R] [--fox FOX.gltf]\n");
            return 2;
        }
    }
    runs = runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs;
    mkdir(dir, 0777);
    char glb[PATH_MAX], fur[PATH_MAX], fur_repack[PATH_MAX];
    snprintf(glb, sizeof glb, "%s/torus.glb", dir);
    snprintf(fur, sizeof fur, "%s/t.fur", dir);
    snprintf(fur_repack, sizeof fur_repack, "%s/t-repack.fur", dir);
    double w, m;
    char *gen_argv[] = {gen, "--triangles", tris, "-o", glb, NULL};
    if (bench_spawn("bench_cli", gen_argv, &w, NULL, &m) != 0) {
        fprintf(stderr, "bench_cli: %s failed\n", gen);
        return 1;
    }

    job bake = {.name = "furbake bake", .argv = {furbake, "bake", glb, "-o", fur, "--hair-size", "2048", NULL}};
    job validate = {.name = "furbake validate", .argv = {furbake, "validate", glb, NULL}};
    job info = {.name = "furbake info", .argv = {furbake, "info", fur, NULL}};
    job read_glb = {.name = "read torus.glb", .argv = {self, "--read", glb, NULL}};
    job read_fur = {.name = "read t.fur", .argv = {self, "--read", fur, NULL}};
    job repack = {.name = "furbake bake repack",
                  .argv = {furbake, "bake", glb, "-o", fur_repack, "--hair-size", "2048", "--fur-uv", "repack", NULL}};
    /* the first bake writes t.fur for the first info; every bake writes the same file. The bake
     * writes around the page cache (O_DIRECT), so t.fur is read once untimed before the pair that
     * reads it: the baseline and info both find it in the cache, neither pays the disk for the other. */
    job warm_fur = {.name = "warm t.fur", .argv = {self, "--read", fur, NULL}};
    for (int r = 0; r < runs; r++) {
        run(&read_glb, r);
        run(&bake, r);
        run(&validate, r);
        run(&warm_fur, r);
        run(&read_fur, r);
        run(&info, r);
        run(&repack, r);
    }
    fprintf(stderr, "bench_cli: %s triangles, %d runs each, medians (wall s, CPU s, peak RSS MB):\n", tris, runs);
    job *all[] = {&read_glb, &bake, &validate, &read_fur, &info, &repack};
    for (int k = 0; k < 6; k++) {
        bench_stat sw = bench_stats(all[k]->wall, runs, 1), sm = bench_stats(all[k]->rss, runs, 1e-6);
        bench_stat sc = bench_stats(all[k]->cpu, runs, 1);
        fprintf(stderr, "  %-18s %8.3f s (%.3f..%.3f)  cpu %.3f s (%.3f..%.3f) %8.1f MB\n", all[k]->name, sw.med,
                sw.min, sw.max, sc.med, sc.min, sc.max, sm.med);
    }

    /* The asset's bytes beyond its three textures, per triangle; the groom's (GROM + GSHP) per
     * texel of HAIR's level 0: the per-texel charge (without the two chunks' fixed 48 + 64 header
     * and shape bytes) and the whole. */
    fur_inspection in;
    fur_error err;
    double per_tri = NAN, fur_mb = file_size(fur) / 1e6, groom_per_texel = NAN, groom_whole = NAN;
    if (fur_inspect_file(fur, &in, &err) == FUR_OK && in.has_params && in.params.triangle_count) {
        uint64_t tex = 0, groom = 0, hair_texels = 0;
        for (uint32_t c = 0; c < in.chunk_count; c++) {
            const uint32_t type = in.chunks[c].type;
            if (type == FUR_CHUNK_HAIR || type == FUR_CHUNK_BASE || type == FUR_CHUNK_GROM)
                tex += in.chunks[c].size;
            if (type == FUR_CHUNK_GROM || type == FUR_CHUNK_GSHP)
                groom += in.chunks[c].size;
        }
        fur_asset *a = NULL;
        if (fur_open_file(fur, &a, &err) == FUR_OK) {
            const fur_view *v = fur_asset_view(a);
            hair_texels = (uint64_t)v->hair.width * v->hair.height;
            fur_close(a);
        }
        if (hair_texels && groom) {
            groom_whole = (double)groom / (double)hair_texels;
            groom_per_texel = (double)(groom - (32 + 16) - sizeof(fur_shape)) / (double)hair_texels;
        }
        per_tri = ((double)in.actual_size - (double)tex) / in.params.triangle_count;
        fur_inspection_free(&in);
    } else {
        fprintf(stderr, "bench_cli: cannot inspect %s\n", fur);
    }

    /* whole-process figures with their spread over the runs (bench_util.h) */
    bench_row_runs("furbake bake torus.glb --hair-size 2048: wall", bake.wall, runs, 1, "s", "read torus.glb",
                   read_glb.wall, runs, BENCH_AT_MOST, 1.0);
    bench_row_runs("furbake bake: peak RSS", bake.rss, runs, 1e-6, "MB", "read torus.glb", read_glb.rss, runs,
                   BENCH_INFO, 0);
    bench_row_runs("furbake bake torus.glb --fur-uv repack: wall", repack.wall, runs, 1, "s", "the bake above",
                   bake.wall, runs, BENCH_INFO, 0);
    bench_row_runs("furbake validate torus.glb: wall", validate.wall, runs, 1, "s", "read torus.glb", read_glb.wall,
                   runs, BENCH_AT_MOST, 0.6);
    bench_row_runs("furbake validate: peak RSS", validate.rss, runs, 1e-6, "MB", "read torus.glb", read_glb.rss,
                   runs, BENCH_INFO, 0);
    bench_row_runs("furbake info t.fur: wall", info.wall, runs, 1, "s", "read t.fur", read_fur.wall, runs,
                   BENCH_RATIO_AT_MOST, 1.2);
    bench_row_stat("furbake info t.fur: peak RSS", bench_stats(info.rss, runs, 1e-6), "MB", "t.fur's size",
                   bench_exact(fur_mb), BENCH_RATIO_AT_MOST, 1.1);
    bench_row_stat("read t.fur (process): peak RSS", bench_stats(read_fur.rss, runs, 1e-6), "MB", "t.fur's size",
                   bench_exact(fur_mb), BENCH_INFO, 0);
    bench_row("t.fur bytes/triangle beyond HAIR+BASE+GROM", per_tri, "B", NULL, NAN, BENCH_AT_MOST, 120);
    bench_row("t.fur groom (GROM+GSHP) bytes/HAIR texel, per texel", groom_per_texel, "B", NULL, NAN, BENCH_AT_MOST, 2);
    bench_row("t.fur groom (GROM+GSHP) bytes/HAIR texel, with its 112 fixed bytes", groom_whole, "B", NULL, NAN,
              BENCH_INFO, 0);
    asset_sizes(furbake, glb, fox, dir);
    return 0;
}
