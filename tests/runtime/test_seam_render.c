/* test_seam_render.c — the chart borders of a fur UV layout the bake made leave no holes:
 * the Duck (../shared/data) baked with --fur-uv repack, drawn without the base mesh
 * (shells and fins, as furview --no-base draws them) on llvmpipe.
 *
 * "Along the chart borders": the borders are found from the asset itself, not from the
 * bake's code: every EDGE whose two faces give one of its welded vertices different fur UVs
 * (VUVF) is a cut. Each such edge is projected with the render's camera (sampled every
 * quarter pixel); a sample counts where both its faces face the camera and its depth lies
 * at the depth buffer of the base mesh drawn alone (it is not hidden), and its pixel and
 * the pixels beside it are border pixels.
 * "Inside the fur": the base mesh alone covers the pixel (alpha > 0.5) and every pixel
 * within two of it, so the silhouette, where shells thin out whatever the layout, is left
 * out.
 * A hole pixel there is one the fur alone leaves (alpha < 0.5). At the bake's default
 * density the shells leave some holes everywhere (a pixel between hairs seen down the
 * normal), so the fur inside the body away from the borders gives the reference: the
 * borders may have no larger share of hole pixels than it. Four views (front, right, back,
 * left), orthographic over the middle of the body (half its box, so a texel of the 2048
 * hair map is about half a pixel), 256 px, 32 shells.
 * No dark line either: each border pixel the fur covers is compared with the mean of the fur
 * within 4 px of it off the borders (colour over alpha, luminance); over a view, border pixels
 * may be no more than 3% darker than their surroundings on average. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"
#include "testdata.h"

#define SIZE 256

static furrt *rt;
static furrt_asset *duck;
static fur_asset *file;
static char duck_path[1024];
static const char *data;

static void mat_vec(const float m[16], const double v[4], double o[4])
{
    for (int r = 0; r < 4; r++)
        o[r] = m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3];
}

/* The view: the box centre at the origin, turned by yaw about y, orthographic. */
static void view_of(const furrt_asset_info *p, float yaw, furrt_draw_desc *d)
{
    float c[3], half = 0;
    for (int k = 0; k < 3; k++) {
        c[k] = 0.5f * (p->bounds_min[k] + p->bounds_max[k]);
        float e = p->bounds_max[k] - p->bounds_min[k];
        half += e * e;
    }
    half = 0.5f * sqrtf(half) + p->hair_length;
    half *= 0.5f; /* the middle of the body, at twice the scale */
    memset(d, 0, sizeof *d);
    d->shell_count = 32;
    const float cy = cosf(yaw), sy = sinf(yaw);
    float m[16] = {cy, 0, -sy, 0, 0, 1, 0, 0, sy, 0, cy, 0, 0, 0, 0, 1};
    for (int r = 0; r < 3; r++)
        m[12 + r] = -(m[r] * c[0] + m[4 + r] * c[1] + m[8 + r] * c[2]);
    memcpy(d->model, m, sizeof m);
    harness_ortho(d, half);
}

/* Screen position (pixels, row 0 at the top) and window depth 0..1 of object point p. */
static void project(const furrt_draw_desc *d, const float *p, double s[3])
{
    double a[4] = {p[0], p[1], p[2], 1}, b[4], e[4], c[4];
    mat_vec(d->model, a, b);
    mat_vec(d->view, b, e);
    mat_vec(d->proj, e, c);
    s[0] = (c[0] / c[3] * 0.5 + 0.5) * SIZE;
    s[1] = (0.5 - c[1] / c[3] * 0.5) * SIZE;
    s[2] = c[2] / c[3] * 0.5 + 0.5;
}

/* Whether face f faces the camera (its normal's eye-space z > 0, orthographic). */
static int faces_camera(const fur_view *v, const furrt_draw_desc *d, uint32_t f)
{
    double s[3][3];
    for (int i = 0; i < 3; i++)
        project(d, &v->positions[3 * (size_t)v->triangles[3 * (size_t)f + i]], s[i]);
    /* screen rows grow downwards: counter-clockwise on screen is a negative cross here */
    double z = (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[1][1] - s[0][1]) * (s[2][0] - s[0][0]);
    return z < 0;
}

/* The corner of face f on welded vertex w, or UINT32_MAX. */
static uint32_t corner_on(const fur_view *v, uint32_t f, uint32_t w)
{
    for (int i = 0; i < 3; i++) {
        uint32_t x = v->triangles[3 * (size_t)f + i];
        if (v->weld[x] == w)
            return x;
    }
    return UINT32_MAX;
}

static int differ(const float *uv, uint32_t a, uint32_t b)
{
    return uv[2 * (size_t)a] != uv[2 * (size_t)b] || uv[2 * (size_t)a + 1] != uv[2 * (size_t)b + 1];
}

/* The luminance of a read-back pixel's colour (over its alpha: the fur's own colour). */
static double luminance(const float *px)
{
    return (0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]) / px[3];
}

typedef struct counts {
    int inner, border, border_holes, other_holes, cuts;
    double border_alpha, other_alpha;
    int local_n;        /* border pixels the fur covers, with fur off the borders around them */
    double local_ratio; /* summed: their luminance over the mean of that fur's */
} counts;

static counts measure(float yaw)
{
    const fur_view *v = fur_asset_view(file);
    furrt_asset_info info;
    furrt_asset_get_info(duck, &info);
    furrt_draw_desc d;
    view_of(&info, yaw, &d);
    d.disable_shells = d.disable_fins = true;
    assert_int_equal(harness_render(rt, duck, &d, NULL), FURRT_OK);
    float *depth = malloc(sizeof(float) * SIZE * SIZE);
    offscreen_begin(&H.os);
    glReadPixels(0, 0, SIZE, SIZE, GL_DEPTH_COMPONENT, GL_FLOAT, depth); /* bottom row first */
    assert_int_equal(glGetError(), GL_NO_ERROR);
    unsigned char *base = malloc(SIZE * SIZE), *inner = calloc(SIZE * SIZE, 1), *border = calloc(SIZE * SIZE, 1);
    for (int k = 0; k < SIZE * SIZE; k++)
        base[k] = H.img[4 * k + 3] > 0.5f;
    for (int j = 2; j < SIZE - 2; j++)
        for (int i = 2; i < SIZE - 2; i++) {
            int in = 1;
            for (int dj = -2; dj <= 2 && in; dj++)
                for (int di = -2; di <= 2 && in; di++)
                    in = base[(j + dj) * SIZE + i + di];
            inner[j * SIZE + i] = (unsigned char)in;
        }
    counts c = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const uint32_t edges = v->params->edge_count;
    for (uint32_t e = 0; e < edges; e++) {
        const fur_edge *g = &v->edges[e];
        if (g->f1 >= v->params->triangle_count)
            continue; /* a border of the surface */
        uint32_t a0 = corner_on(v, g->f0, g->v0), a1 = corner_on(v, g->f0, g->v1);
        uint32_t b0 = corner_on(v, g->f1, g->v0), b1 = corner_on(v, g->f1, g->v1);
        if (a0 == UINT32_MAX || a1 == UINT32_MAX || b0 == UINT32_MAX || b1 == UINT32_MAX)
            continue;
        if (!differ(v->fur_uv, a0, b0) && !differ(v->fur_uv, a1, b1))
            continue; /* inside a chart */
        c.cuts++;
        if (!faces_camera(v, &d, g->f0) || !faces_camera(v, &d, g->f1))
            continue;
        double p[3], q[3];
        project(&d, &v->positions[3 * (size_t)a0], p);
        project(&d, &v->positions[3 * (size_t)a1], q);
        const double len = hypot(q[0] - p[0], q[1] - p[1]);
        const int n = 1 + (int)(4 * len);
        for (int k = 0; k <= n; k++) {
            const double t = (double)k / n;
            const double x = p[0] + t * (q[0] - p[0]), y = p[1] + t * (q[1] - p[1]), z = p[2] + t * (q[2] - p[2]);
            const int i = (int)floor(x), j = (int)floor(y);
            if (i < 1 || j < 1 || i >= SIZE - 1 || j >= SIZE - 1)
                continue;
            if (!(z <= depth[(SIZE - 1 - j) * SIZE + i] + 2e-3))
                continue; /* hidden behind the body */
            for (int dj = -1; dj <= 1; dj++)
                for (int di = -1; di <= 1; di++)
                    border[(j + dj) * SIZE + i + di] = 1;
        }
    }
    view_of(&info, yaw, &d);
    d.disable_base = true;
    assert_int_equal(harness_render(rt, duck, &d, NULL), FURRT_OK);
    for (int k = 0; k < SIZE * SIZE; k++) {
        if (!inner[k])
            continue;
        c.inner++;
        const int hole = H.img[4 * k + 3] < 0.5f;
        if (border[k]) {
            c.border++;
            c.border_holes += hole;
            c.border_alpha += H.img[4 * k + 3];
        } else {
            c.other_alpha += H.img[4 * k + 3];
            c.other_holes += hole;
        }
    }
    /* each border pixel the fur covers against the fur around it (within 4 px) off the borders */
    for (int j = 4; j < SIZE - 4; j++)
        for (int i = 4; i < SIZE - 4; i++) {
            const int k = j * SIZE + i;
            if (!inner[k] || !border[k] || H.img[4 * k + 3] < 0.5f)
                continue;
            double sum = 0;
            int n = 0;
            for (int dj = -4; dj <= 4; dj++)
                for (int di = -4; di <= 4; di++) {
                    const int q = (j + dj) * SIZE + i + di;
                    const float *px = &H.img[4 * q];
                    if (!inner[q] || border[q] || px[3] < 0.5f)
                        continue;
                    sum += luminance(px);
                    n++;
                }
            if (n < 8)
                continue;
            const float *px = &H.img[4 * k];
            c.local_ratio += luminance(px) / (sum / n);
            c.local_n++;
        }
    free(depth);
    free(base);
    free(inner);
    free(border);
    return c;
}

static void test_chart_borders_without_holes(void **state)
{
    (void)state;
    static const struct { const char *name; float yaw; } views[] = {
        {"front", 0.0f}, {"right", 1.5707963f}, {"back", 3.1415927f}, {"left", -1.5707963f},
    };
    int border = 0, holes = 0, other = 0, inner = 0;
    for (size_t k = 0; k < sizeof views / sizeof views[0]; k++) {
        counts c = measure(views[k].yaw);
        print_message("%-5s: %d cut edges, %d px inside the fur, %d of them along chart borders: %d holes there, "
                      "%d holes elsewhere\n",
                      views[k].name, c.cuts, c.inner, c.border, c.border_holes, c.other_holes);
        assert_true(c.cuts > 100);   /* a layout of the bake's own: charts with borders */
        assert_true(c.border > 100); /* and they show */
        print_message("       mean fur alpha: %.4f along the borders, %.4f elsewhere\n", c.border_alpha / c.border,
                      c.other_alpha / (c.inner - c.border));
        const double dark = c.local_ratio / c.local_n;
        print_message("       fur luminance along the borders over the fur around them: %.4f (%d px)\n", dark,
                      c.local_n);
        /* a darker line along the borders (a gutter read as black: 0.92 to 0.95 here) */
        assert_true(c.local_n > 1000 && dark >= 0.97);
        border += c.border;
        holes += c.border_holes;
        other += c.other_holes;
        inner += c.inner;
    }
    const double rate = (double)holes / border, ref = (double)other / (inner - border);
    print_message("all views: %d border px, %d holes (%.4f); %d px elsewhere, %d holes (%.4f)\n", border, holes, rate,
                  inner - border, other, ref);
    /* The shells' own holes (a pixel between hairs, seen down the normal) are everywhere at
     * this density: the fur elsewhere has about 0.9% of them. An empty gutter leaves more
     * along the borders (1.25% there, measured before the cuts were continued); continued,
     * the borders may have no more holes than the fur elsewhere. */
    assert_true(ref > 0 && ref < 0.02); /* the reference holds and is small */
    assert_true(rate <= ref);
}

static int setup(void **state)
{
    (void)state;
    char mesh[1200], cmd[4096];
    snprintf(mesh, sizeof mesh, "%s/gltf/Duck/Duck.glb", data);
    snprintf(duck_path, sizeof duck_path, "%s/duck_repack.fur", H.work);
    snprintf(cmd, sizeof cmd, "'%s' bake '%s' -o '%s' -q --fur-uv repack --hair-size 2048 --base-size 64",
             harness_furbake, mesh, duck_path);
    int st = system(cmd);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return -1;
    fur_error ferr;
    if (fur_open_file(duck_path, &file, &ferr) != FUR_OK)
        return -1;
    if (furrt_create(NULL, &rt, NULL) || furrt_asset_load(rt, &(furrt_asset_desc){.path = duck_path}, &duck, NULL))
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    furrt_destroy(rt);
    fur_close(file);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_seam_render FURBAKE WORKDIR\n");
        return 1;
    }
    TESTDATA_REQUIRE(dir);
    data = dir;
    harness_furbake = argv[1];
    if (harness_init(argv[2], SIZE))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chart_borders_without_holes),
    };
    int rc = cmocka_run_group_tests(tests, setup, teardown);
    harness_free();
    return rc;
}
