/* bench_tangents.c — bake_mesh_generate_tangents() on a 1M-triangle sphere.
 *
 * Target (from the issue): under 0.3 s per call. Prints the median of 5 runs,
 * each on a freshly generated mesh (generation is not timed), and the ratio
 * to the target. Usage: bench_tangents [triangles] (default 1000000).
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c11 */

#include "bake/primitives.h"
#include "bake/tangents.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"

#define RUNS 5
#define TARGET_S 0.3

int main(int argc, char **argv)
{
    uint64_t want = argc > 1 ? strtoull(argv[1], NULL, 10) : 1000000ull;
    bake_primitive_desc desc = {.kind = BAKE_PRIM_SPHERE};
    bake_primitive_desc_for_triangles(&desc, want);
    double t[RUNS];
    uint32_t tris = 0, verts = 0, verts_after = 0;
    for (int i = 0; i < RUNS; i++) {
        bake_mesh *m = NULL;
        bake_error err;
        if (bake_primitive_generate(&desc, &m, &err) != BAKE_OK) {
            fprintf(stderr, "bench_tangents: %s\n", err.message);
            return 1;
        }
        tris = m->triangle_count;
        verts = m->vertex_count;
        double t0 = bench_now();
        bake_result r = bake_mesh_generate_tangents(m, 0, &err);
        t[i] = bench_now() - t0;
        verts_after = m->vertex_count;
        bake_mesh_free(m);
        if (r != BAKE_OK) {
            fprintf(stderr, "bench_tangents: %s\n", err.message);
            return 1;
        }
    }
    qsort(t, RUNS, sizeof t[0], bench_cmp_double);
    printf("bench_tangents: sphere %ux%u, %u triangles, %u vertices (%u after splits)\n",
           desc.segments, desc.rings, tris, verts, verts_after);
    printf("bench_tangents: median of %d: %.3f s (min %.3f, max %.3f); target %.3f s; ratio %.2f (%s)\n",
           RUNS, t[RUNS / 2], t[0], t[RUNS - 1], TARGET_S, t[RUNS / 2] / TARGET_S,
           t[RUNS / 2] <= TARGET_S ? "meets target" : "MISSES target");
    return 0;
}
