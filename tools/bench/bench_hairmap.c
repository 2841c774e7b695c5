/* bench_hairmap.c — the hair-height texture of a 1M-triangle sphere at 2048^2.
 *
 * The whole bake of such a mesh must fit in 2 s; the hair map's share is
 * 0.6 s. One row (bench_util.h): the median of 5 runs (defaults: density,
 * length, radius) against that budget; the hairs placed on stderr.
 * Usage: bench_hairmap [triangles] [size]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bake/bake.h"

#include "bench_util.h"

#define RUNS 5
#define BUDGET_S 0.6

int main(int argc, char **argv)
{
    uint64_t tris = argc > 1 ? strtoull(argv[1], NULL, 10) : 1000000;
    uint32_t size = argc > 2 ? (uint32_t)strtoul(argv[2], NULL, 10) : 2048;
    bake_primitive_desc pd = {.kind = BAKE_PRIM_SPHERE};
    bake_primitive_desc_for_triangles(&pd, tris);
    bake_mesh *mesh = NULL;
    bake_error err = {0};
    if (bake_primitive_generate(&pd, &mesh, &err) != BAKE_OK) {
        fprintf(stderr, "bench_hairmap: %s\n", err.message);
        return 1;
    }
    bake_hair_desc d = {.size = size, .length_variation = 0.3, .seed = 1};
    double t[RUNS];
    uint64_t hairs = 0;
    for (int i = 0; i < RUNS; i++) {
        bake_hair_map *map = NULL;
        double t0 = bench_now();
        if (bake_hair_generate(mesh, &d, &map, &err) != BAKE_OK) {
            fprintf(stderr, "bench_hairmap: %s\n", err.message);
            bake_mesh_free(mesh);
            return 1;
        }
        t[i] = bench_now() - t0;
        hairs = map->hair_count;
        bake_hair_map_free(map);
    }
    bench_stat st = bench_stats(t, RUNS, 1);
    fprintf(stderr, "bench_hairmap: %u triangles, %ux%u, %llu hairs placed: median %.3f s of %d (min %.3f max %.3f)\n",
            mesh->triangle_count, size, size, (unsigned long long)hairs, st.med, RUNS, st.min, st.max);
    char fig[128];
    snprintf(fig, sizeof fig, "hair map %u^2 (generated sphere, %u triangles)", size, mesh->triangle_count);
    bench_row_stat(fig, st, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, BUDGET_S);
    bake_mesh_free(mesh);
    return 0;
}
