/* bench_layout.c — the fur UV layout (libbake/src/layout/) on a 1M-triangle mesh
 * that must be cut and repacked everywhere.
 *
 *   bench_layout [--runs R] [MESH...]
 *
 * The mesh: a torus (radii 4 and 1) of 1400 x 350 quads (980,000 triangles,
 * the quads about square) cut into patches of 7 x 7 quads (98 triangles),
 * every patch mapped onto the same UV square [0,1]^2, so 10,000 patches
 * overlap each other and the layout has to take each as a chart of its own
 * and pack them all. (Their UVs are usable: the quads' aspect stays within
 * 0.75..1.25 and the density within a patch within 3%.) The weld and edges are built
 * once (as validation builds them, untimed); each run times
 * bake__layout_build + bake__layout_apply on a fresh copy of the mesh, at the
 * defaults (texture 2048, gutter 4 texels). Prints the median of R runs
 * (default 5) against the 1 s, and the chart count and packing
 * efficiency as figures without a target. Each MESH (e.g. the shared data's
 * Duck.glb) is laid out the same way from its UV set 0 (or its surface when
 * it has none), a row without a target each.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c11 */

#include "bake/import.h"
#include "layout.h"
#include "topology.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"

#define MAX_RUNS 21
#define TARGET_S 1.0

/* nu x nv quads, patches of pu x pv quads, each with its own vertices (8 x 8
 * for 7 x 7) and UVs spanning [0,1]^2. Grid points shared by patches get the
 * same position bits (one formula), so the exact weld joins them. */
static bake_mesh *patched_torus(uint32_t nu, uint32_t nv, uint32_t pu, uint32_t pv)
{
    const uint32_t patches = (nu / pu) * (nv / pv), per = (pu + 1) * (pv + 1);
    bake_mesh *m = bake_mesh_create("generated:patched-torus", patches * per, 2 * nu * nv, 0, 1, 1, 0, 0);
    if (!m)
        return NULL;
    m->primitives[0].material = -1;
    m->primitives[0].triangle_count = m->triangle_count;
    const double R = 4, r = 1, pi2 = 6.283185307179586;
    uint32_t v = 0, t = 0;
    for (uint32_t pj = 0; pj < nv / pv; pj++)
        for (uint32_t pi = 0; pi < nu / pu; pi++) {
            uint32_t base = v;
            for (uint32_t j = 0; j <= pv; j++)
                for (uint32_t i = 0; i <= pu; i++, v++) {
                    uint32_t gi = (pi * pu + i) % nu, gj = (pj * pv + j) % nv;
                    double a = pi2 * gi / nu, b = pi2 * gj / nv;
                    m->positions[3 * v] = (float)((R + r * cos(b)) * cos(a));
                    m->positions[3 * v + 1] = (float)((R + r * cos(b)) * sin(a));
                    m->positions[3 * v + 2] = (float)(r * sin(b));
                    m->uv[0][2 * v] = (float)i / pu;
                    m->uv[0][2 * v + 1] = (float)j / pv;
                }
            for (uint32_t j = 0; j < pv; j++)
                for (uint32_t i = 0; i < pu; i++) {
                    uint32_t a = base + j * (pu + 1) + i, b = a + 1, c = a + pu + 1, d = c + 1;
                    uint32_t *I = &m->indices[3 * t];
                    I[0] = a, I[1] = b, I[2] = d, I[3] = a, I[4] = d, I[5] = c;
                    t += 2;
                }
        }
    return m;
}

/* bake__layout_build on one imported mesh, R runs: the median time, as a row. */
static int bench_file(const char *path, int runs)
{
    bake_mesh *m = NULL;
    bake_error err = {0};
    bake_import_desc id = {.skip_images = 1};
    if (bake_import(path, &id, &m, &err) != BAKE_OK) {
        fprintf(stderr, "bench_layout: %s\n", err.message);
        return 1;
    }
    bake__weld w = {0};
    bake__edges e = {0};
    if (bake__weld_positions(m->positions, m->vertex_count, 0, &w) != BAKE_OK ||
        bake__edges_build(m->indices, m->triangle_count, &w, NULL, &e) != BAKE_OK) {
        fprintf(stderr, "bench_layout: %s: weld/edges failed\n", path);
        return 1;
    }
    bake__layout_desc d = {.uv = m->uv_set_count ? m->uv[0] : NULL};
    double t[MAX_RUNS];
    bake__layout L = {0};
    for (int k = 0; k < runs; k++) {
        bake__layout_free(&L);
        double t0 = bench_now();
        if (bake__layout_build(m, &w, &e, &d, &L, &err) != BAKE_OK) {
            fprintf(stderr, "bench_layout: %s\n", err.message);
            return 1;
        }
        t[k] = bench_now() - t0;
    }
    const char *base = strrchr(path, '/');
    char fig[200];
    snprintf(fig, sizeof fig, "layout build: %s, %u triangles, %u charts (%u from its UVs), efficiency %.1f%%",
             base ? base + 1 : path, m->triangle_count, L.chart_count, L.charts_from_uv, 100 * L.efficiency);
    bench_row_runs(fig, t, runs, 1, "s", NULL, NULL, 0, BENCH_INFO, 0);
    bake__layout_free(&L);
    bake__weld_free(&w);
    bake__edges_free(&e);
    bake_mesh_free(m);
    return 0;
}

int main(int argc, char **argv)
{
    int runs = 5;
    const char *files[16];
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            runs = atoi(argv[++i]);
        } else if (argv[i][0] != '-' && nfiles < 16) {
            files[nfiles++] = argv[i];
        } else {
            fprintf(stderr, "usage: bench_layout [--runs R] [MESH...]\n");
            return 2;
        }
    }
    runs = runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs;
    for (int i = 0; i < nfiles; i++)
        if (bench_file(files[i], runs))
            return 1;
    double tb[MAX_RUNS], ta[MAX_RUNS], tt[MAX_RUNS];
    uint32_t charts = 0, tris = 0, verts = 0, verts_after = 0, grown = 0;
    double eff = 0;
    bake__weld weld = {0};
    bake__edges edges = {0};
    for (int k = 0; k < runs; k++) {
        bake_mesh *m = patched_torus(1400, 350, 7, 7);
        if (!m) {
            fprintf(stderr, "bench_layout: out of memory\n");
            return 1;
        }
        if (k == 0 && (bake__weld_positions(m->positions, m->vertex_count, 0, &weld) != BAKE_OK ||
                       bake__edges_build(m->indices, m->triangle_count, &weld, NULL, &edges) != BAKE_OK)) {
            fprintf(stderr, "bench_layout: weld/edges failed\n");
            return 1;
        }
        tris = m->triangle_count;
        verts = m->vertex_count;
        bake__layout_desc d = {.uv = m->uv[0]};
        bake__layout L;
        bake_error err = {0};
        uint32_t set, *split = NULL, nsplit = 0;
        double t0 = bench_now();
        bake_result r = bake__layout_build(m, &weld, &edges, &d, &L, &err);
        double t1 = bench_now();
        if (r == BAKE_OK)
            r = bake__layout_apply(m, &L, &set, &split, &nsplit, &err);
        double t2 = bench_now();
        if (r != BAKE_OK) {
            fprintf(stderr, "bench_layout: %s\n", err.message);
            return 1;
        }
        tb[k] = t1 - t0;
        ta[k] = t2 - t1;
        tt[k] = t2 - t0;
        charts = L.chart_count;
        grown = L.charts_grown;
        eff = L.efficiency;
        verts_after = m->vertex_count;
        bake_free(split);
        bake__layout_free(&L);
        bake_mesh_free(m);
    }
    bake__weld_free(&weld);
    bake__edges_free(&edges);
    bench_stat st = bench_stats(tt, runs, 1);
    double mb = bench_median(tb, runs), ma = bench_median(ta, runs), mt = st.med;
    fprintf(stderr,
            "bench_layout: %u triangles, %u vertices (%u after apply), %u charts (%u grown from the "
            "surface), efficiency %.1f%%: median of %d: build %.3f s + apply %.3f s = %.3f s (min %.3f, max %.3f)\n",
            tris, verts, verts_after, charts, grown, 100 * eff, runs, mb, ma, mt, st.min, st.max);
    char fig[160];
    snprintf(fig, sizeof fig, "layout build + apply: patched torus, %u triangles, %u charts", tris, charts);
    bench_row_stat(fig, st, "s", NULL, bench_exact(NAN), BENCH_AT_MOST, TARGET_S);
    bench_row("layout: packing efficiency (chart area / square)", 100 * eff, "%", NULL, NAN, BENCH_INFO, 0);
    return 0;
}
