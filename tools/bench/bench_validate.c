/* bench_validate.c — how long bake_validate() takes, per check and in total.
 *
 *   bench_validate [--triangles N] [--runs K] [--kind sphere|torus] [MESH]
 *
 * Without MESH it validates a generated UV-mapped mesh of about N triangles
 * (default 1,000,000) with every check on (exact overlap included): rows
 * (bench_util.h) for each check's median time over K runs (default 7) and the
 * median wall time against the target, 0.5 s per 1M triangles; then the same
 * mesh through a GLB file (import, and validation of what it read). With MESH it
 * imports the file with bake_import() and times import and validation separately.
 */
#define _POSIX_C_SOURCE 200809L
#include "bake/bake.h"
#include "bake/export.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_util.h"

#define TARGET_SECONDS 0.5
#define MAX_RUNS 101

/* Rows for each check and the wall time; label names the mesh. */
static int validate_runs(const bake_mesh *mesh, int runs, const char *label, double *wall_med)
{
    static double per[BAKE_CHECK_COUNT_][MAX_RUNS];
    double wall[MAX_RUNS];
    bake_report *last = NULL;
    for (int k = 0; k < runs; k++) {
        bake_error err = {0};
        bake_report *r = NULL;
        double t0 = bench_now();
        if (bake_validate(mesh, NULL, &r, &err) != BAKE_OK) {
            fprintf(stderr, "bench_validate: %s\n", err.message);
            return 1;
        }
        wall[k] = bench_now() - t0;
        for (int c = 0; c < BAKE_CHECK_COUNT_; c++)
            per[c][k] = r->seconds[c];
        if (last)
            bake_report_free(last);
        last = r;
    }
    char fig[160];
    for (int c = 0; c < BAKE_CHECK_COUNT_; c++) {
        snprintf(fig, sizeof fig, "validate %s: check %s", label, bake_check_code((bake_check)c));
        bench_row_runs(fig, per[c], runs, 1e3, "ms", NULL, NULL, 0, BENCH_INFO, 0);
    }
    bench_stat ws = bench_stats(wall, runs, 1);
    *wall_med = ws.med;
    /* topology runs on a second thread beside the UV checks: the wall is less than the sum */
    double target = TARGET_SECONDS * (double)mesh->triangle_count / 1e6;
    snprintf(fig, sizeof fig, "validate %s: all checks (wall)", label);
    bench_row_stat(fig, ws, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, target);
    fprintf(stderr, "bench_validate %s: findings: %u, failed: %d, islands %u, overlap pairs %llu, coverage %.6f, "
                    "components %u, boundary edges %llu\n",
            label, last->finding_count, last->failed, last->island_count,
            (unsigned long long)last->overlap_pairs, last->coverage, last->components,
            (unsigned long long)last->boundary_edges);
    bake_report_free(last);
    return 0;
}

int main(int argc, char **argv)
{
    uint64_t triangles = 1000000;
    int runs = 7;
    const char *path = NULL, *kind = "sphere";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--triangles") == 0 && i + 1 < argc)
            triangles = strtoull(argv[++i], NULL, 10);
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--kind") == 0 && i + 1 < argc)
            kind = argv[++i];
        else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: bench_validate [--triangles N] [--runs K] "
                            "[--kind sphere|torus] [MESH]\n");
            return 2;
        } else
            path = argv[i];
    }
    if (runs < 1)
        runs = 1;
    if (runs > MAX_RUNS)
        runs = MAX_RUNS;
    bake_error err = {0};
    bake_mesh *mesh = NULL;
    double wall = 0;
    if (path) {
        /* A mesh file: import and validation timed apart. */
        double imp[MAX_RUNS];
        for (int k = 0; k < runs; k++) {
            bake_mesh_free(mesh);
            mesh = NULL;
            double t0 = bench_now();
            if (bake_import(path, NULL, &mesh, &err) != BAKE_OK) {
                fprintf(stderr, "bench_validate: %s\n", err.message);
                return 1;
            }
            imp[k] = bench_now() - t0;
        }
        fprintf(stderr, "bench_validate: %s: %u vertices, %u triangles, %d runs\n", path, mesh->vertex_count,
                mesh->triangle_count, runs);
        bench_row_runs("validate MESH: import", imp, runs, 1e3, "ms", NULL, NULL, 0, BENCH_INFO, 0);
    } else {
        bake_primitive_desc d;
        memset(&d, 0, sizeof d);
        d.kind = bake_primitive_kind_from_name(kind);
        if (d.kind == BAKE_PRIM_KIND_COUNT_) {
            fprintf(stderr, "bench_validate: unknown kind %s\n", kind);
            return 2;
        }
        bake_primitive_desc_for_triangles(&d, triangles);
        if (bake_primitive_generate(&d, &mesh, &err) != BAKE_OK) {
            fprintf(stderr, "bench_validate: %s\n", err.message);
            return 1;
        }
        fprintf(stderr, "bench_validate: generated %s %ux%u: %u vertices, %u triangles; %d runs, every check "
                        "on, exact overlap\n",
                kind, d.segments, d.rings, mesh->vertex_count, mesh->triangle_count, runs);
    }
    char label[64];
    snprintf(label, sizeof label, "%s (%u triangles)", path ? "MESH" : kind, mesh->triangle_count);
    int rc = validate_runs(mesh, runs, label, &wall);
    if (rc == 0 && !path) {
        /* The same mesh through a GLB file: import timed, then the checks on what it read. */
        char glb[256];
        snprintf(glb, sizeof glb, "/tmp/bench_validate.%ld.glb", (long)getpid());
        if (bake_export_glb(mesh, glb, &err) != BAKE_OK) {
            fprintf(stderr, "bench_validate: %s\n", err.message);
            bake_mesh_free(mesh);
            return 1;
        }
        double imp[MAX_RUNS];
        bake_mesh *from_file = NULL;
        for (int k = 0; k < runs; k++) {
            bake_mesh_free(from_file);
            from_file = NULL;
            double t0 = bench_now();
            if (bake_import(glb, NULL, &from_file, &err) != BAKE_OK) {
                fprintf(stderr, "bench_validate: %s\n", err.message);
                remove(glb);
                bake_mesh_free(mesh);
                return 1;
            }
            imp[k] = bench_now() - t0;
        }
        remove(glb);
        bench_stat imp_st = bench_stats(imp, runs, 1e3);
        double wall_glb = 0;
        snprintf(label, sizeof label, "%s GLB", kind);
        rc = validate_runs(from_file, runs, label, &wall_glb);
        snprintf(label, sizeof label, "validate %s GLB: import", kind);
        bench_row_stat(label, imp_st, "ms", NULL, bench_exact(NAN), BENCH_INFO, 0);
        snprintf(label, sizeof label, "validate %s GLB: import + all checks (sum of medians)", kind);
        bench_row(label, 1e-3 * imp_st.med + wall_glb, "s", NULL, NAN, BENCH_INFO, 0);
        bake_mesh_free(from_file);
    }
    bake_mesh_free(mesh);
    return rc;
}
