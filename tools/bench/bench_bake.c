/* bench_bake.c — bake a generated 1M-triangle UV-mapped mesh from a GLB file.
 *
 * Prints each stage's time (median of runs), the total, the peak memory of a
 * fresh process doing import + bake, the asset size, the adjacency built with
 * OpenMesh's half-edge mesh as a baseline (ratio), and the time to open and
 * check the baked asset (read into a buffer, and mapped) against the time to read its bytes
 * from the page cache into the same buffer.
 *
 *   bench_bake [--triangles N] [--runs R] [--hair-size S] [--keep DIR]
 *
 * Targets (issue): total bake < 2 s with a 2048^2 hair map; weld + adjacency +
 * fins < 0.2 s; tangents < 0.3 s; peak memory < 400 bytes per triangle plus the
 * textures; open + check <= 1.2x reading the file.
 */
#define _GNU_SOURCE
#include "bake/asset.h"
#include "openmesh_baseline.h"
#include "bake/bake.h"
#include "bake/export.h"
#include "fur/fur.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"

static long rss_kb(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, resident = 0;
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &resident) != 2)
            resident = 0;
        fclose(f);
    }
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/* Child mode: import + bake once, print "peak_kb base_kb". */
static int child(const char *glb, const char *out, uint32_t hair_size)
{
    long base = rss_kb();
    bake_mesh *m = NULL;
    bake_error err = {0};
    if (bake_import(glb, NULL, &m, &err) != BAKE_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    bake_desc d = {0};
    d.hair.size = hair_size;
    d.hair.seed = 1;
    d.hair.taper = 0.5;
    if (bake_asset(m, &d, out, NULL, NULL, &err) != BAKE_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    bake_mesh_free(m);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("%ld %ld\n", ru.ru_maxrss, base);
    return 0;
}

int main(int argc, char **argv)
{
    uint64_t triangles = 1000000;
    int runs = 3;
    uint32_t hair_size = 2048;
    const char *keep = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--child") == 0 && i + 3 < argc)
            return child(argv[i + 1], argv[i + 2], (uint32_t)atoi(argv[i + 3]));
        if (strcmp(argv[i], "--triangles") == 0 && i + 1 < argc)
            triangles = strtoull(argv[++i], NULL, 10);
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--hair-size") == 0 && i + 1 < argc)
            hair_size = (uint32_t)atoi(argv[++i]);
        else if (strcmp(argv[i], "--keep") == 0 && i + 1 < argc)
            keep = argv[++i];
        else {
            fprintf(stderr, "usage: bench_bake [--triangles N] [--runs R] [--hair-size S] [--keep DIR]\n");
            return 2;
        }
    }
    if (runs < 1)
        runs = 1;
    char dir[512], glb[600], fur[600];
    if (keep)
        snprintf(dir, sizeof dir, "%s", keep);
    else
        snprintf(dir, sizeof dir, "/tmp/bench_bake.%ld", (long)getpid());
    mkdir(dir, 0777);
    snprintf(glb, sizeof glb, "%s/mesh.glb", dir);
    snprintf(fur, sizeof fur, "%s/mesh.fur", dir);

    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE};
    bake_primitive_desc_for_triangles(&pd, triangles);
    bake_mesh *gen = NULL;
    bake_error err = {0};
    if (bake_primitive_generate(&pd, &gen, &err) != BAKE_OK || bake_export_glb(gen, glb, &err) != BAKE_OK) {
        fprintf(stderr, "bench_bake: %s\n", err.message);
        return 1;
    }
    const uint32_t T = gen->triangle_count;
    printf("bench_bake: generated sphere %ux%u: %u triangles, %u vertices, hair map %u^2, %d runs (medians)\n",
           pd.segments, pd.rings, T, gen->vertex_count, hair_size, runs);
    bake_mesh_free(gen);

    double t_import[64], t_total[64], t_stage[BAKE_STAGE_COUNT_][64], t_om[64];
    bake_stats st = {0};
    for (int r = 0; r < runs && r < 64; r++) {
        double t0 = bench_now();
        bake_mesh *m = NULL;
        if (bake_import(glb, NULL, &m, &err) != BAKE_OK) {
            fprintf(stderr, "bench_bake: %s\n", err.message);
            return 1;
        }
        t_import[r] = bench_now() - t0;
        bake_desc d = {0};
        d.hair.size = hair_size;
        d.hair.seed = 1;
        d.hair.taper = 0.5;
        if (bake_asset(m, &d, fur, NULL, &st, &err) != BAKE_OK) {
            fprintf(stderr, "bench_bake: %s\n", err.message);
            return 1;
        }
        t_total[r] = st.total_seconds;
        for (int s = 0; s < BAKE_STAGE_COUNT_; s++)
            t_stage[s][r] = st.seconds[s];
        /* The baseline: the same welded triangles into OpenMesh's half-edge mesh. */
        fur_asset *a = NULL;
        if (fur_open_file(fur, &a, NULL) != FUR_OK) {
            fprintf(stderr, "bench_bake: cannot reopen %s\n", fur);
            return 1;
        }
        const fur_view *v = fur_asset_view(a);
        bench_openmesh_counts om;
        double o0 = bench_now();
        bench_openmesh_adjacency(v->triangles, v->params->triangle_count, v->weld, v->params->welded_count, &om, &err);
        t_om[r] = bench_now() - o0;
        fur_close(a);
        bake_mesh_free(m);
    }
    double imp = bench_median(t_import, runs), total = bench_median(t_total, runs);
    double stage[BAKE_STAGE_COUNT_];
    for (int s = 0; s < BAKE_STAGE_COUNT_; s++)
        stage[s] = bench_median(t_stage[s], runs);
    printf("\n%-12s %10s\n", "stage", "ms");
    printf("%-12s %10.1f\n", "import", 1e3 * imp);
    for (int s = 0; s < BAKE_STAGE_COUNT_; s++)
        printf("%-12s %10.1f\n", bake_stage_name((bake_stage)s), 1e3 * stage[s]);
    double topo = stage[BAKE_STAGE_WELD] + stage[BAKE_STAGE_ADJACENCY] + stage[BAKE_STAGE_FINS];
    double adj = stage[BAKE_STAGE_WELD] + stage[BAKE_STAGE_ADJACENCY];
    double om = bench_median(t_om, runs);
    printf("\ntargets:\n");
    printf("  bake total (stages)        %8.1f ms  target 2000 ms  ratio %.2f  %s\n", 1e3 * total, total / 2.0,
           total < 2.0 ? "met" : "MISSED");
    printf("  import + bake              %8.1f ms  target 2000 ms  ratio %.2f  %s\n", 1e3 * (imp + total),
           (imp + total) / 2.0, imp + total < 2.0 ? "met" : "MISSED");
    printf("  weld + adjacency + fins    %8.1f ms  target  200 ms  ratio %.2f  %s\n", 1e3 * topo, topo / 0.2,
           topo < 0.2 ? "met" : "MISSED");
    printf("  tangents                   %8.1f ms  target  300 ms  ratio %.2f  %s\n",
           1e3 * stage[BAKE_STAGE_TANGENTS], stage[BAKE_STAGE_TANGENTS] / 0.3,
           stage[BAKE_STAGE_TANGENTS] < 0.3 ? "met" : "MISSED");
    printf("  OpenMesh half-edge adjacency %6.1f ms: ours (weld + adjacency) %.1f ms = %.2fx OpenMesh's time\n",
           1e3 * om, 1e3 * adj, adj / om);

    /* Peak memory of a fresh process doing import + bake. */
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' --child '%s' '%s/child.fur' %u", argv[0], glb, dir, hair_size);
    FILE *p = popen(cmd, "r");
    long peak = 0, base = 0;
    if (!p || fscanf(p, "%ld %ld", &peak, &base) != 2)
        fprintf(stderr, "bench_bake: the memory child failed\n");
    if (p)
        pclose(p);
    double textures = (double)hair_size * hair_size * 2 * 4.0 / 3.0 +
                      (double)st.base_size * st.base_size * 4 * 4.0 / 3.0;
    double used = (double)(peak - base) * 1024.0;
    double budget = 400.0 * T + textures;
    printf("  peak memory (import+bake)  %8.1f MB  budget %.1f MB (400 B/triangle + %.1f MB textures)  "
           "%.0f B/triangle beyond textures  %s\n",
           used / 1e6, budget / 1e6, textures / 1e6, (used - textures) / T, used < budget ? "met" : "MISSED");
    printf("  asset size                 %8.1f MB (%.0f B/triangle)\n", st.asset_bytes / 1e6,
           (double)st.asset_bytes / T);

    /* Opening and checking vs reading the bytes from the page cache, into one
     * buffer already faulted in (the copy alone): fur_open_file_into reads into
     * such a buffer and checks each block while it is in cache. fur_open_file
     * (mmap) is printed beside it: on this VM the first touch of a fresh mapping
     * costs more than the copy. */
    struct stat sb;
    stat(fur, &sb);
    size_t cap = ((size_t)sb.st_size + 63) & ~(size_t)63;
    char *buf = aligned_alloc(64, cap);
    memset(buf, 0, cap);
    double t_read[32], t_into[32], t_map[32];
    int bad_open = 0;
    for (int r = 0; r < 11; r++) {
        double t0 = bench_now();
        int fd = open(fur, O_RDONLY);
        size_t got = 0;
        while (got < (size_t)sb.st_size) {
            ssize_t k = read(fd, buf + got, (size_t)sb.st_size - got);
            if (k <= 0)
                break;
            got += (size_t)k;
        }
        close(fd);
        t_read[r] = bench_now() - t0;
        t0 = bench_now();
        fur_asset *a = NULL;
        bad_open |= fur_open_file_into(fur, buf, cap, &a, NULL) != FUR_OK;
        t_into[r] = bench_now() - t0;
        fur_close(a);
        t0 = bench_now();
        a = NULL;
        bad_open |= fur_open_file(fur, &a, NULL) != FUR_OK;
        t_map[r] = bench_now() - t0;
        fur_close(a);
    }
    free(buf);
    if (bad_open) {
        fprintf(stderr, "bench_bake: the baked asset did not open\n");
        return 1;
    }
    double tr = bench_median(t_read, 11), ti = bench_median(t_into, 11), tm = bench_median(t_map, 11);
    printf("  open + check (into a buffer) %.1f ms vs read into the same buffer %.1f ms (%.1f MB): ratio %.2f  "
           "target <= 1.2  %s\n",
           1e3 * ti, 1e3 * tr, sb.st_size / 1e6, ti / tr, ti / tr <= 1.2 ? "met" : "MISSED");
    printf("  (open + check through mmap: %.1f ms = %.2fx the read)\n", 1e3 * tm, tm / tr);
    if (!keep) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "bench_bake: could not remove %s\n", dir);
    }
    return 0;
}
