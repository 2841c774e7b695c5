/* bench_layout_cli.c — the fur UV layout as a user meets it: whole `furbake bake`
 * processes on meshes of the two shapes that need a layout of the bake's own.
 *
 *   bench_layout_cli [--furbake PATH] [--dir DIR] [--runs R] [--only NAME] [--baseline PATH]
 *
 * Writes three OBJ files to DIR (default out/bench), by its own writer (no libbake):
 *
 *   scan20k.obj   a scan-like surface: an icosphere of 32 x 32 triangles per face
 *                 (20,480 triangles), pushed into lobes (a body of sorts) and then
 *                 moved along its normal by per-vertex noise of 0.15 edge lengths (a
 *                 scan's normals scatter 10-15 degrees); UVs by a mirrored box
 *                 projection (+x and -x, +y and -y, +z and -z share a square), one
 *                 UV per corner: the halves overlap, so the bake lays the fur out anew;
 *   scan200k.obj  the same surface at 101 x 101 per face (204,020 triangles): the
 *                 row that says whether the layout's time grows linearly;
 *   lowpoly2k.obj a low-poly organic control mesh: the lobed body alone (no noise)
 *                 at 10 x 10 per face (2,000 triangles), without UVs.
 *
 * Each is baked R times (default 5), taking turns, as
 *   furbake bake X.obj -o X.fur --json X.json -q
 * fork + exec + wait4: wall time from before the fork to after wait4, CPU time (user +
 * system) from wait4's rusage, which a busy machine disturbs less. The bake's JSON
 * gives its layout stage (seconds.layout, which includes validating the new layout),
 * the chart count, the packing efficiency and the new layout's texel-density CV
 * (validation.stats.texel_density.cv). Rows: medians with min and max. The issue's
 * targets: the 20k scan in 1 s with at most 400 charts, 65% packing and a CV of at most
 * 5%; the 2k mesh in 0.2 s; the 200k scan in at most 12x the 20k scan's time. Each is
 * judged on the whole process and on the bake's layout stage (the rest of a bake, its
 * validation, hair map and write, is not the layout's).
 *
 * --only NAME bakes that mesh alone (its rows only). --baseline PATH (another furbake, say
 * one built from an earlier commit in a folder of its own) bakes each mesh with it too, in
 * the same rounds just before the current one, into X.base.fur: a row of its wall time,
 * one of the current's against it (medians, their ranges, the ratio), and whether the two
 * assets are byte-identical (stderr, and the exit status 1 where they differ).
 */
#define _GNU_SOURCE
#include <cJSON.h>

#include <errno.h>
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

/* --- the meshes ----------------------------------------------------------- */

typedef struct vec3 {
    double x, y, z;
} vec3;

static vec3 v3(double x, double y, double z) { return (vec3){x, y, z}; }
static vec3 lerp(vec3 a, vec3 b, double t) { return v3(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t); }
static vec3 unit(vec3 a)
{
    double l = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return v3(a.x / l, a.y / l, a.z / l);
}

typedef struct gen_mesh {
    vec3 *p;
    uint32_t nv, cap;
    uint32_t *tri;
    uint32_t nt;
} gen_mesh;

/* The icosahedron. */
static const double ico_v[12][3] = {{-1, 1.618033988749895, 0}, {1, 1.618033988749895, 0},  {-1, -1.618033988749895, 0},
                                    {1, -1.618033988749895, 0}, {0, -1, 1.618033988749895},  {0, 1, 1.618033988749895},
                                    {0, -1, -1.618033988749895}, {0, 1, -1.618033988749895}, {1.618033988749895, 0, -1},
                                    {1.618033988749895, 0, 1},  {-1.618033988749895, 0, -1}, {-1.618033988749895, 0, 1}};
static const int ico_f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};

/* The vertex of face f's barycentric grid point (i along a->b, j along a->c), n per
 * edge: corners are the icosahedron's, edge points are indexed by (edge, step from
 * its lower corner), so neighbouring faces share them; interior points are the face's. */
typedef struct ico_index {
    uint32_t n;
    uint32_t edge_base[12][12]; /* first vertex of edge (lo, hi), UINT32_MAX none yet */
} ico_index;

static uint32_t add_vertex(gen_mesh *m, vec3 p)
{
    if (m->nv == m->cap) {
        m->cap = m->cap ? 2 * m->cap : 1024;
        m->p = realloc(m->p, m->cap * sizeof *m->p);
        if (!m->p) {
            fprintf(stderr, "bench_layout_cli: out of memory\n");
            exit(1);
        }
    }
    m->p[m->nv] = p;
    return m->nv++;
}

static uint32_t edge_vertex(gen_mesh *m, ico_index *x, int a, int b, uint32_t step)
{
    /* step from a; the edge's points are stored from its lower corner */
    int lo = a < b ? a : b, hi = a < b ? b : a;
    uint32_t s = a == lo ? step : x->n - step;
    if (x->edge_base[lo][hi] == UINT32_MAX) {
        vec3 A = v3(ico_v[lo][0], ico_v[lo][1], ico_v[lo][2]), B = v3(ico_v[hi][0], ico_v[hi][1], ico_v[hi][2]);
        x->edge_base[lo][hi] = m->nv;
        for (uint32_t k = 1; k < x->n; k++)
            add_vertex(m, unit(lerp(A, B, (double)k / x->n)));
    }
    return x->edge_base[lo][hi] + s - 1;
}

static void icosphere(gen_mesh *m, uint32_t n)
{
    memset(m, 0, sizeof *m);
    ico_index x;
    x.n = n;
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            x.edge_base[i][j] = UINT32_MAX;
    for (int i = 0; i < 12; i++)
        add_vertex(m, unit(v3(ico_v[i][0], ico_v[i][1], ico_v[i][2])));
    m->tri = malloc(20 * (size_t)n * n * 3 * sizeof *m->tri);
    uint32_t *grid = malloc((size_t)(n + 1) * (n + 1) * sizeof *grid);
    if (!m->tri || !grid) {
        fprintf(stderr, "bench_layout_cli: out of memory\n");
        exit(1);
    }
    for (int f = 0; f < 20; f++) {
        const int a = ico_f[f][0], b = ico_f[f][1], c = ico_f[f][2];
        vec3 A = v3(ico_v[a][0], ico_v[a][1], ico_v[a][2]), B = v3(ico_v[b][0], ico_v[b][1], ico_v[b][2]),
             C = v3(ico_v[c][0], ico_v[c][1], ico_v[c][2]);
        for (uint32_t j = 0; j <= n; j++)
            for (uint32_t i = 0; i + j <= n; i++) {
                uint32_t v;
                if (i == 0 && j == 0)
                    v = (uint32_t)a;
                else if (i == n)
                    v = (uint32_t)b;
                else if (j == n)
                    v = (uint32_t)c;
                else if (j == 0)
                    v = edge_vertex(m, &x, a, b, i);
                else if (i == 0)
                    v = edge_vertex(m, &x, a, c, j);
                else if (i + j == n)
                    v = edge_vertex(m, &x, b, c, j);
                else {
                    vec3 p = v3(A.x + (B.x - A.x) * i / n + (C.x - A.x) * j / n,
                                A.y + (B.y - A.y) * i / n + (C.y - A.y) * j / n,
                                A.z + (B.z - A.z) * i / n + (C.z - A.z) * j / n);
                    v = add_vertex(m, unit(p));
                }
                grid[j * (n + 1) + i] = v;
            }
        for (uint32_t j = 0; j < n; j++)
            for (uint32_t i = 0; i + j < n; i++) {
                uint32_t *t = &m->tri[3 * (size_t)m->nt++];
                t[0] = grid[j * (n + 1) + i], t[1] = grid[j * (n + 1) + i + 1], t[2] = grid[(j + 1) * (n + 1) + i];
                if (i + j + 1 < n) {
                    t = &m->tri[3 * (size_t)m->nt++];
                    t[0] = grid[j * (n + 1) + i + 1], t[1] = grid[(j + 1) * (n + 1) + i + 1],
                    t[2] = grid[(j + 1) * (n + 1) + i];
                }
            }
    }
    free(grid);
}

/* The body: the unit sphere pushed out into lobes (a head, four limbs and a tail's
 * worth of bumps), smooth at the scale of a few faces. */
static double body_radius(vec3 d)
{
    static const double lobe[6][4] = {{0.0, 0.9, 0.44, 0.5},  {0.6, -0.6, 0.53, 0.35}, {-0.6, -0.6, 0.53, 0.35},
                                      {0.6, -0.6, -0.53, 0.35}, {-0.6, -0.6, -0.53, 0.35}, {0.0, 0.2, -0.98, 0.3}};
    double r = 1;
    for (int k = 0; k < 6; k++) {
        vec3 c = unit(v3(lobe[k][0], lobe[k][1], lobe[k][2]));
        double dot = d.x * c.x + d.y * c.y + d.z * c.z;
        r += lobe[k][3] * exp(-12 * (1 - dot));
    }
    return r * (1 + 0.04 * sin(7 * d.x) * sin(5 * d.y + 1) * sin(6 * d.z + 2));
}

/* Deterministic noise in [-1, 1] per vertex. */
static double noise(uint32_t v)
{
    uint64_t z = (uint64_t)v * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / (double)(1ull << 52) - 1;
}

/* Writes the body at n per face; noise: per-vertex displacement in edge lengths;
 * uv: the mirrored box projection. */
static int write_obj(const char *path, uint32_t n, double noise_edges, int uv)
{
    gen_mesh m;
    icosphere(&m, n);
    const double edge = 1.0515 / n; /* the icosahedron's edge on the unit sphere, divided */
    for (uint32_t v = 0; v < m.nv; v++) {
        vec3 d = m.p[v];
        double r = body_radius(d) + noise_edges * edge * noise(v);
        m.p[v] = v3(d.x * r, d.y * r, d.z * r);
    }
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench_layout_cli: %s: %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(f, "# generated by bench_layout_cli: %u triangles\n", m.nt);
    for (uint32_t v = 0; v < m.nv; v++)
        fprintf(f, "v %.7f %.7f %.7f\n", m.p[v].x, m.p[v].y, m.p[v].z);
    if (uv) {
        /* per corner: the face's dominant axis picks the plane; its sign is dropped */
        for (uint32_t t = 0; t < m.nt; t++) {
            const uint32_t *i = &m.tri[3 * (size_t)t];
            vec3 a = m.p[i[0]], b = m.p[i[1]], c = m.p[i[2]];
            vec3 e1 = v3(b.x - a.x, b.y - a.y, b.z - a.z), e2 = v3(c.x - a.x, c.y - a.y, c.z - a.z);
            vec3 nn = v3(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
            int axis = fabs(nn.x) >= fabs(nn.y) && fabs(nn.x) >= fabs(nn.z) ? 0 : fabs(nn.y) >= fabs(nn.z) ? 1 : 2;
            for (int k = 0; k < 3; k++) {
                vec3 p = m.p[i[k]];
                double u = axis == 0 ? p.y : p.x, w = axis == 2 ? p.y : p.z;
                fprintf(f, "vt %.7f %.7f\n", 0.5 + 0.3 * u, 0.5 + 0.3 * w);
            }
        }
    }
    for (uint32_t t = 0; t < m.nt; t++) {
        const uint32_t *i = &m.tri[3 * (size_t)t];
        if (uv)
            fprintf(f, "f %u/%u %u/%u %u/%u\n", i[0] + 1, 3 * t + 1, i[1] + 1, 3 * t + 2, i[2] + 1, 3 * t + 3);
        else
            fprintf(f, "f %u %u %u\n", i[0] + 1, i[1] + 1, i[2] + 1);
    }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    free(m.p);
    free(m.tri);
    return bad;
}

/* --- the runs ----------------------------------------------------------- */

static cJSON *json_path(cJSON *j, const char *a, const char *b, const char *c, const char *d)
{
    const char *k[4] = {a, b, c, d};
    for (int i = 0; i < 4 && k[i] && j; i++)
        j = cJSON_GetObjectItemCaseSensitive(j, k[i]);
    return j;
}

static double json_num(cJSON *j) { return cJSON_IsNumber(j) ? j->valuedouble : NAN; }

typedef struct mesh_job {
    const char *name;
    uint32_t n;
    double noise;
    int uv;
    char obj[PATH_MAX], fur[PATH_MAX], json[PATH_MAX], bfur[PATH_MAX], bjson[PATH_MAX];
    double wall[MAX_RUNS], cpu[MAX_RUNS], layout[MAX_RUNS], bwall[MAX_RUNS], bcpu[MAX_RUNS];
    double charts, efficiency, cv;
    uint32_t triangles;
} mesh_job;

/* The baseline's bake of j in round r: its times only. */
static int bake_baseline(char *furbake, mesh_job *j, int r)
{
    char *argv[] = {furbake, "bake", j->obj, "-o", j->bfur, "--json", j->bjson, "-q", NULL};
    int rc = bench_spawn("bench_layout_cli", argv, &j->bwall[r], &j->bcpu[r], NULL);
    if (rc != 0) {
        fprintf(stderr, "bench_layout_cli: %s bake %s exited with %d\n", furbake, j->obj, rc);
        j->bwall[r] = j->bcpu[r] = NAN;
        return 1;
    }
    return 0;
}

/* 1 where files a and b differ (or one cannot be read). */
static int files_differ(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int differ = !fa || !fb;
    while (!differ) {
        int x = getc(fa), y = getc(fb);
        differ = x != y;
        if (x == EOF)
            break;
    }
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return differ;
}

static int bake_once(char *furbake, mesh_job *j, int r)
{
    char *argv[] = {furbake, "bake", j->obj, "-o", j->fur, "--json", j->json, "-q", NULL};
    int rc = bench_spawn("bench_layout_cli", argv, &j->wall[r], &j->cpu[r], NULL);
    j->layout[r] = NAN;
    if (rc != 0) {
        fprintf(stderr, "bench_layout_cli: furbake bake %s exited with %d\n", j->obj, rc);
        j->wall[r] = j->cpu[r] = NAN;
        return 1;
    }
    FILE *f = fopen(j->json, "rb");
    if (!f)
        return 1;
    static char buf[1 << 22];
    size_t got = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[got] = 0;
    cJSON *root = cJSON_Parse(buf);
    if (!root) {
        fprintf(stderr, "bench_layout_cli: %s: not JSON\n", j->json);
        return 1;
    }
    j->layout[r] = json_num(json_path(root, "seconds", "layout", NULL, NULL));
    j->charts = json_num(json_path(root, "fur_uv", "charts", NULL, NULL));
    j->efficiency = json_num(json_path(root, "fur_uv", "efficiency", NULL, NULL));
    j->cv = json_num(json_path(root, "validation", "stats", "texel_density", "cv"));
    j->triangles = (uint32_t)json_num(json_path(root, "counts", "triangles", NULL, NULL));
    cJSON_Delete(root);
    return 0;
}

int main(int argc, char **argv)
{
    char furbake[PATH_MAX + 32];
    if (bench_beside_self("bench_layout_cli", "../furbake/furbake", furbake, sizeof furbake))
        return 1;
    const char *dir = "out/bench", *only = NULL;
    char baseline[PATH_MAX] = "";
    int runs = 5;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--furbake") == 0 && i + 1 < argc)
            snprintf(furbake, sizeof furbake, "%s", argv[++i]);
        else if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc)
            dir = argv[++i];
        else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc)
            only = argv[++i];
        else if (strcmp(argv[i], "--baseline") == 0 && i + 1 < argc)
            snprintf(baseline, sizeof baseline, "%s", argv[++i]);
        else {
            fprintf(stderr, "usage: bench_layout_cli [--furbake PATH] [--dir DIR] [--runs R] [--only NAME] "
                            "[--baseline PATH]\n");
            return 2;
        }
    }
    runs = runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs;
    mkdir(dir, 0777);
    mesh_job jobs[3] = {
        {.name = "scan20k", .n = 32, .noise = 0.15, .uv = 1},
        {.name = "lowpoly2k", .n = 10, .noise = 0, .uv = 0},
        {.name = "scan200k", .n = 101, .noise = 0.15, .uv = 1},
    };
    int use[3], any = 0;
    for (int k = 0; k < 3; k++) {
        mesh_job *j = &jobs[k];
        use[k] = !only || strcmp(only, j->name) == 0;
        any |= use[k];
        snprintf(j->obj, sizeof j->obj, "%s/%s.obj", dir, j->name);
        snprintf(j->fur, sizeof j->fur, "%s/%s.fur", dir, j->name);
        snprintf(j->json, sizeof j->json, "%s/%s.json", dir, j->name);
        snprintf(j->bfur, sizeof j->bfur, "%s/%s.base.fur", dir, j->name);
        snprintf(j->bjson, sizeof j->bjson, "%s/%s.base.json", dir, j->name);
        if (use[k] && write_obj(j->obj, j->n, j->noise, j->uv))
            return 1;
    }
    if (!any) {
        fprintf(stderr, "bench_layout_cli: --only %s: no such mesh (scan20k, lowpoly2k, scan200k)\n", only);
        return 2;
    }
    int bad = 0;
    for (int r = 0; r < runs; r++)
        for (int k = 0; k < 3; k++)
            if (use[k]) {
                if (baseline[0])
                    bad |= bake_baseline(baseline, &jobs[k], r);
                bad |= bake_once(furbake, &jobs[k], r);
            }
    if (bad)
        return 1;
    double med[3], mn[3], mx[3], lmed[3], lmn[3], lmx[3], cmed[3], cmn[3], cmx[3];
    for (int k = 0; k < 3; k++) {
        if (!use[k])
            continue;
        bench_median_range(jobs[k].wall, runs, &med[k], &mn[k], &mx[k]);
        bench_median_range(jobs[k].layout, runs, &lmed[k], &lmn[k], &lmx[k]);
        bench_median_range(jobs[k].cpu, runs, &cmed[k], &cmn[k], &cmx[k]);
        fprintf(stderr,
                "bench_layout_cli: %s: %u triangles, %.0f charts, efficiency %.1f%%, texel density CV %.2f%%; "
                "bake median %.3f s (min %.3f, max %.3f), cpu %.3f s (min %.3f, max %.3f), layout stage %.3f s (min %.3f, "
                "max %.3f), %d runs\n",
                jobs[k].name, jobs[k].triangles, jobs[k].charts, 100 * jobs[k].efficiency, 100 * jobs[k].cv, med[k],
                mn[k], mx[k], cmed[k], cmn[k], cmx[k], lmed[k], lmn[k], lmx[k], runs);
    }
    char fig[256];
    const mesh_job *s = &jobs[0], *l = &jobs[1], *b = &jobs[2];
    if (use[0]) {
        snprintf(fig, sizeof fig,
                 "furbake bake scan20k.obj (%u tris, UVs overlap): wall [min %.3f, max %.3f; cpu %.3f]",
                 s->triangles, mn[0], mx[0], cmed[0]);
        bench_row(fig, med[0], "s", NULL, NAN, BENCH_AT_MOST, 1.0);
        snprintf(fig, sizeof fig, "  scan20k: the bake's layout stage [min %.3f, max %.3f]", lmn[0], lmx[0]);
        bench_row(fig, lmed[0], "s", NULL, NAN, BENCH_AT_MOST, 1.0);
        bench_row("  scan20k: charts", s->charts, "", NULL, NAN, BENCH_AT_MOST, 400);
        printf("@row\t  scan20k: packing efficiency\t%.1f %%\t-\t-\t>= 65 %%\t%s\n", 100 * s->efficiency,
               s->efficiency >= 0.65 ? "ok" : "MISS");
        bench_row("  scan20k: texel density CV", 100 * s->cv, "%", NULL, NAN, BENCH_AT_MOST, 5);
    }
    if (use[1]) {
        snprintf(fig, sizeof fig, "furbake bake lowpoly2k.obj (%u tris, no UVs): wall [min %.3f, max %.3f; cpu %.3f]",
                 l->triangles, mn[1], mx[1], cmed[1]);
        bench_row(fig, med[1], "s", NULL, NAN, BENCH_AT_MOST, 0.2);
        snprintf(fig, sizeof fig, "  lowpoly2k: the bake's layout stage [min %.3f, max %.3f]; %.0f charts, %.1f%%",
                 lmn[1], lmx[1], l->charts, 100 * l->efficiency);
        bench_row(fig, lmed[1], "s", NULL, NAN, BENCH_AT_MOST, 0.2);
        bench_row("  lowpoly2k: texel density CV", 100 * l->cv, "%", NULL, NAN, BENCH_AT_MOST, 5);
    }
    if (use[2]) {
        snprintf(fig, sizeof fig,
                 "furbake bake scan200k.obj (%u tris): wall [min %.3f, max %.3f; cpu %.3f]; %.0f charts, %.1f%%",
                 b->triangles, mn[2], mx[2], cmed[2], b->charts, 100 * b->efficiency);
        bench_row(fig, med[2], "s", use[0] ? "scan20k" : NULL, use[0] ? med[0] : NAN,
                  use[0] ? BENCH_RATIO_AT_MOST : BENCH_INFO, 12);
        snprintf(fig, sizeof fig, "  scan200k: the bake's layout stage [min %.3f, max %.3f]", lmn[2], lmx[2]);
        bench_row(fig, lmed[2], "s", use[0] ? "scan20k's" : NULL, use[0] ? lmed[0] : NAN,
                  use[0] ? BENCH_RATIO_AT_MOST : BENCH_INFO, 12);
        bench_row("  scan200k: texel density CV", 100 * b->cv, "%", NULL, NAN, BENCH_AT_MOST, 5);
    }
    int differ = 0;
    for (int k = 0; k < 3 && baseline[0]; k++) {
        const mesh_job *j = &jobs[k];
        if (!use[k])
            continue;
        const int d = files_differ(j->fur, j->bfur);
        differ |= d;
        fprintf(stderr, "bench_layout_cli: %s: the asset against the baseline's: %s\n", j->name,
                d ? "the bytes DIFFER" : "byte-identical");
        double bc = bench_median(jobs[k].bcpu, runs);
        snprintf(fig, sizeof fig, "  %s: the baseline's bake (%s): wall [cpu %.3f]", j->name, baseline, bc);
        bench_row_runs(fig, j->bwall, runs, 1.0, "s", NULL, NULL, 0, BENCH_INFO, NAN);
        snprintf(fig, sizeof fig, "  %s: this bake against the baseline's, same rounds: wall [cpu %.3f]%s", j->name,
                 cmed[k], d ? "; the assets DIFFER" : "; the assets are byte-identical");
        bench_row_runs(fig, j->wall, runs, 1.0, "s", "baseline", j->bwall, runs, BENCH_INFO, NAN);
    }
    return differ;
}
