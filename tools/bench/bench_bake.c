/* bench_bake.c — the whole bake of a 1M-triangle GLB, in one process, stage by stage.
 *
 *   bench_bake [--mesh FILE.glb] [--triangles N] [--runs R] [--hair-size S] [--keep DIR]
 *
 * With --mesh (./dev bench passes gen_torus's torus.glb) that file is baked; without, a
 * generated UV sphere of about N triangles written as GLB. Rows (bench_util.h), medians
 * with min..max of R runs (default 3): import and each stage; the total; weld + adjacency + fins;
 * our weld + adjacency against OpenMesh's half-edge build and meshoptimizer's
 * meshopt_generateAdjacencyIndexBuffer on the same triangles (both baselines timed in
 * the same runs); the peak memory of a fresh process doing import + bake beyond the
 * textures; and opening + checking the baked asset against reading its bytes into the
 * same buffer.
 *
 * Targets (issue): total bake < 2 s with a 2048^2 hair map; weld + adjacency + fins
 * < 0.2 s; tangents <= 0.10 s; peak memory < 400 bytes per triangle plus the textures;
 * open + check <= 1.2x reading the file.
 */
#define _GNU_SOURCE
#include "bake/asset.h"
#include "openmesh_baseline.h"
#include "bake/bake.h"
#include "bake/export.h"
#include "fur/fur.h"

#include <meshoptimizer.h>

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
    const char *keep = NULL, *mesh_path = NULL;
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
        else if (strcmp(argv[i], "--mesh") == 0 && i + 1 < argc)
            mesh_path = argv[++i];
        else {
            fprintf(stderr, "usage: bench_bake [--mesh FILE.glb] [--triangles N] [--runs R] [--hair-size S] "
                            "[--keep DIR]\n");
            return 2;
        }
    }
    runs = runs < 1 ? 1 : runs > 64 ? 64 : runs;
    char dir[512], glb[600], fur[600];
    if (keep)
        snprintf(dir, sizeof dir, "%s", keep);
    else
        snprintf(dir, sizeof dir, "/tmp/bench_bake.%ld", (long)getpid());
    mkdir(dir, 0777);
    snprintf(glb, sizeof glb, "%s/mesh.glb", dir);
    snprintf(fur, sizeof fur, "%s/mesh.fur", dir);

    bake_error err = {0};
    uint32_t T = 0;
    const char *what = "generated sphere";
    if (mesh_path) {
        snprintf(glb, sizeof glb, "%s", mesh_path);
        what = strrchr(mesh_path, '/') ? strrchr(mesh_path, '/') + 1 : mesh_path;
    } else {
        bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE};
        bake_primitive_desc_for_triangles(&pd, triangles);
        bake_mesh *gen = NULL;
        if (bake_primitive_generate(&pd, &gen, &err) != BAKE_OK || bake_export_glb(gen, glb, &err) != BAKE_OK) {
            fprintf(stderr, "bench_bake: %s\n", err.message);
            return 1;
        }
        bake_mesh_free(gen);
    }
    double t_import[64], t_total[64], t_stage[BAKE_STAGE_COUNT_][64], t_om[64], t_mo[64];
    bake_stats st = {0};
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now();
        bake_mesh *m = NULL;
        if (bake_import(glb, NULL, &m, &err) != BAKE_OK) {
            fprintf(stderr, "bench_bake: %s\n", err.message);
            return 1;
        }
        t_import[r] = bench_now() - t0;
        T = m->triangle_count;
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
        /* meshoptimizer welds by position itself, then pairs the edges: the same
         * job as our weld + adjacency, on the asset's triangles and positions */
        size_t nidx = 3 * (size_t)v->params->triangle_count;
        unsigned int *adj = malloc(2 * nidx * sizeof *adj);
        if (!adj) {
            fprintf(stderr, "bench_bake: out of memory\n");
            return 1;
        }
        memset(adj, 0, 2 * nidx * sizeof *adj); /* its output faulted in before the clock starts */
        o0 = bench_now();
        meshopt_generateAdjacencyIndexBuffer(adj, v->triangles, nidx, v->positions, v->params->vertex_count,
                                             3 * sizeof(float));
        t_mo[r] = bench_now() - o0;
        free(adj);
        fur_close(a);
        bake_mesh_free(m);
    }
    /* per run: import + stages, and the sums the topology rows name */
    double t_all[64], t_topo[64], t_adj[64];
    for (int r = 0; r < runs; r++) {
        t_all[r] = t_import[r] + t_total[r];
        t_adj[r] = t_stage[BAKE_STAGE_WELD][r] + t_stage[BAKE_STAGE_ADJACENCY][r];
        t_topo[r] = t_adj[r] + t_stage[BAKE_STAGE_FINS][r];
    }
    fprintf(stderr, "bench_bake: %s, %u triangles, hair map %u^2, %d runs (medians)\n", what, T, hair_size, runs);
    char fig[160];
    snprintf(fig, sizeof fig, "bake in-process (%s): import", what);
    bench_row_runs(fig, t_import, runs, 1e3, "ms", NULL, NULL, 0, BENCH_INFO, 0);
    for (int s = 0; s < BAKE_STAGE_COUNT_; s++) {
        snprintf(fig, sizeof fig, "bake in-process: stage %s", bake_stage_name((bake_stage)s));
        if (s == BAKE_STAGE_TANGENTS)
            bench_row_runs(fig, t_stage[s], runs, 1e3, "ms", NULL, NULL, 0, BENCH_AT_MOST, 100);
        else
            bench_row_runs(fig, t_stage[s], runs, 1e3, "ms", NULL, NULL, 0, BENCH_INFO, 0);
    }
    bench_row_runs("bake in-process: stages total", t_total, runs, 1e3, "ms", NULL, NULL, 0, BENCH_AT_MOST, 2000);
    bench_row_runs("bake in-process: import + stages", t_all, runs, 1e3, "ms", NULL, NULL, 0, BENCH_AT_MOST, 2000);
    bench_row_runs("bake in-process: weld + adjacency + fins", t_topo, runs, 1e3, "ms", NULL, NULL, 0, BENCH_AT_MOST,
                   200);
    bench_row_runs("adjacency: our weld + adjacency", t_adj, runs, 1e3, "ms", "OpenMesh half-edge", t_om, runs,
                   BENCH_INFO, 0);
    bench_row_runs("adjacency: our weld + adjacency", t_adj, runs, 1e3, "ms", "meshopt adjacency", t_mo, runs,
                   BENCH_INFO, 0);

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
    fprintf(stderr, "bench_bake: peak memory of import + bake %.1f MB, textures %.1f MB\n", used / 1e6,
            textures / 1e6);
    bench_row("bake in-process: peak memory beyond textures, per triangle", peak ? (used - textures) / T : NAN,
              "B", NULL, NAN, BENCH_AT_MOST, 400);
    bench_row("bake in-process: asset size per triangle", (double)st.asset_bytes / T, "B", NULL, NAN, BENCH_INFO,
              0);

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
    bench_row_runs("open + check the asset into a buffer", t_into, 11, 1e3, "ms", "read into it", t_read, 11,
                   BENCH_RATIO_AT_MOST, 1.2);
    bench_row_runs("open + check the asset (fur_open_file)", t_map, 11, 1e3, "ms", "read into a buffer", t_read, 11,
                   BENCH_INFO, 0);
    if (!keep) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "bench_bake: could not remove %s\n", dir);
    }
    return 0;
}
