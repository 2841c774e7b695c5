/* bench_tangents.c — bake_mesh_generate_tangents() on a 1M-triangle mesh.
 *
 *   bench_tangents [--runs R] [--triangles N] [MESH]
 *
 * With MESH (./dev bench passes gen_torus's torus.glb) the file is imported once per
 * run; without, a UV torus of about N triangles (default 1000000) is generated per run.
 * Neither is timed: each run times one call on a fresh mesh. Prints the median of R runs
 * (default 7) with min..max as a row against the fixed target of 0.10 s (there is no reference
 * implementation in Debian 12 to hold it against: meshoptimizer has no tangent
 * generator), and min/max on stderr. Beside it, the tangents' first step, the weld of
 * vertices with bit-identical position, normal and UV (bake__weld_keys), against
 * meshoptimizer's meshopt_generateVertexRemapMulti on the same three streams (the same
 * job), timed in the same runs on the mesh before its tangents.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c11 */

#include "bake/import.h"
#include "bake/primitives.h"
#include "bake/tangents.h"
#include "topology.h" /* bake_weld_keys */

#include <meshoptimizer.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"

#define MAX_RUNS 51
#define TARGET_S 0.10

int main(int argc, char **argv)
{
    uint64_t want = 1000000ull;
    int runs = 7;
    const char *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--triangles") == 0 && i + 1 < argc)
            want = strtoull(argv[++i], NULL, 10);
        else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: bench_tangents [--runs R] [--triangles N] [MESH]\n");
            return 2;
        } else
            path = argv[i];
    }
    runs = runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs;
    bake_primitive_desc desc = {.kind = BAKE_PRIM_TORUS};
    bake_primitive_desc_for_triangles(&desc, want);
    double t[MAX_RUNS], t_weld[MAX_RUNS], t_mo[MAX_RUNS];
    int have_weld = 1;
    uint32_t tris = 0, verts = 0, verts_after = 0;
    for (int i = 0; i < runs; i++) {
        bake_mesh *m = NULL;
        bake_error err;
        bake_result r = path ? bake_import(path, NULL, &m, &err) : bake_primitive_generate(&desc, &m, &err);
        if (r != BAKE_OK) {
            fprintf(stderr, "bench_tangents: %s\n", err.message);
            return 1;
        }
        tris = m->triangle_count;
        verts = m->vertex_count;
        if (m->normals && m->uv_set_count && m->uv[0]) {
            /* the weld of step 1, ours and meshoptimizer's, each into memory faulted in before */
            uint32_t *remap = malloc((size_t)verts * sizeof *remap);
            if (!remap)
                return 1;
            memset(remap, 0, (size_t)verts * sizeof *remap);
            const bake__weld_attr key[3] = {{m->positions, 3}, {m->normals, 3}, {m->uv[0], 2}};
            double w0 = bench_now();
            if (bake__weld_keys(verts, key, 3, 0, remap) != BAKE_OK)
                return 1;
            t_weld[i] = bench_now() - w0;
            const struct meshopt_Stream streams[3] = {{m->positions, 12, 12}, {m->normals, 12, 12}, {m->uv[0], 8, 8}};
            w0 = bench_now();
            meshopt_generateVertexRemapMulti(remap, m->indices, 3 * (size_t)tris, verts, streams, 3);
            t_mo[i] = bench_now() - w0;
            free(remap);
        } else {
            have_weld = 0;
        }
        double t0 = bench_now();
        r = bake_mesh_generate_tangents(m, 0, &err);
        t[i] = bench_now() - t0;
        verts_after = m->vertex_count;
        bake_mesh_free(m);
        if (r != BAKE_OK) {
            fprintf(stderr, "bench_tangents: %s\n", err.message);
            return 1;
        }
    }
    bench_stat st = bench_stats(t, runs, 1);
    char figure[160];
    if (path) {
        const char *base = strrchr(path, '/');
        snprintf(figure, sizeof figure, "tangents: %s, %u triangles", base ? base + 1 : path, tris);
    } else {
        snprintf(figure, sizeof figure, "tangents: generated torus, %u triangles", tris);
    }
    fprintf(stderr, "bench_tangents: %u triangles, %u vertices (%u after splits): median of %d %.3f s "
                    "(min %.3f, max %.3f)\n",
            tris, verts, verts_after, runs, st.med, st.min, st.max);
    bench_row_stat(figure, st, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, TARGET_S);
    if (have_weld)
        bench_row_runs("tangents' step 1: weld by position + normal + UV bits", t_weld, runs, 1e3, "ms",
                       "meshopt_generateVertexRemapMulti", t_mo, runs, BENCH_INFO, 0);
    return 0;
}
