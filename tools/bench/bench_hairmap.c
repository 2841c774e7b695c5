/* bench_hairmap.c — the hair-height texture of a 1M-triangle sphere at 2048^2.
 *
 * The whole bake of such a mesh must fit in 2 s; the hair map's share is
 * 0.6 s. One row (bench_util.h): the median of 5 runs (defaults: density,
 * length, radius) against that budget; the hairs placed on stderr.
 * A second row: that map block-compressed (RGTC2, every level, as the bake writes
 * HAIR by default), median of 5 with min..max; on a 2-core machine the write stage
 * of every bake at that size pays it.
 * Usage: bench_hairmap [triangles] [size]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bake/bake.h"
#include "fur/fur.h"

#include "bench_util.h"

#define RUNS 5
#define BUDGET_S 0.6
#define COMPRESS_BUDGET_S 0.1 /* a tenth of the 1M-triangle bake's 1 s */

/* libbake/src/bake/bake_internal.h: the bake's block compression of a texture's levels. */
bake_result bake__texture_compress(uint32_t format, uint32_t size, uint32_t levels, const uint8_t *const *in,
                                  uint8_t **out, bake_error *err);

/* The map's RGTC2 compression, RUNS times: its row. 0 on success. */
static int bench_compress(const bake_hair_map *map)
{
    double t[RUNS];
    for (int i = 0; i < RUNS; i++) {
        uint8_t *out[BAKE_HAIR_MAX_LEVELS] = {0};
        bake_error err = {0};
        double t0 = bench_now();
        if (bake__texture_compress(FUR_TEXTURE_RGTC2, map->size, map->levels, (const uint8_t *const *)map->level, out,
                                  &err) != BAKE_OK) {
            fprintf(stderr, "bench_hairmap: %s\n", err.message);
            return 1;
        }
        t[i] = bench_now() - t0;
        for (uint32_t l = 0; l < map->levels; l++)
            bake_free(out[l]);
    }
    bench_stat st = bench_stats(t, RUNS, 1);
    char fig[128];
    snprintf(fig, sizeof fig, "hair map %u^2 RGTC2-compressed, all levels", map->size);
    bench_row_stat(fig, st, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, COMPRESS_BUDGET_S);
    return 0;
}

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
    bake_hair_map *last = NULL;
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
        if (i + 1 < RUNS)
            bake_hair_map_free(map);
        else
            last = map;
    }
    bench_stat st = bench_stats(t, RUNS, 1);
    fprintf(stderr, "bench_hairmap: %u triangles, %ux%u, %llu hairs placed: median %.3f s of %d (min %.3f max %.3f)\n",
            mesh->triangle_count, size, size, (unsigned long long)hairs, st.med, RUNS, st.min, st.max);
    char fig[128];
    snprintf(fig, sizeof fig, "hair map %u^2 (generated sphere, %u triangles)", size, mesh->triangle_count);
    bench_row_stat(fig, st, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, BUDGET_S);
    int rc = bench_compress(last);
    bake_hair_map_free(last);
    bake_mesh_free(mesh);
    return rc;
}
