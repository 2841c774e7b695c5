/* test_fur_uv_render.c — the Duck, whose own UVs overlap, baked under --fur-uv auto (the
 * bake lays the fur out anew) and drawn on llvmpipe: fur over the whole body, without
 * seams of missing hair along the new charts' borders.
 *
 * Measured as test_render.c measures gaps: the base mesh alone gives the body's pixels
 * (alpha > 0.5); the shells alone (no base, no fins) are drawn over them, and a body pixel
 * whose fur coverage (alpha) is below 0.5 is a gap. Pixels within two of the silhouette are
 * left out (there the shells thin out whatever the layout). Five views (front, right, back,
 * left, top) at 128x128, orthographic. A gutter of 4 texels at 2048 is about 0.006 world
 * units on the Duck (about 420 texels per unit), a third of a pixel: a seam of missing
 * hair wider than the gutter would show as a line of gap pixels, so the test counts gap
 * pixels and the largest 8-connected group of them, against the same measure on the
 * built-in sphere (UVs of its own, no layout made) at the same hair density. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "harness.h"
#include "testdata.h"

#define SIZE 128

static furrt *rt;
static furrt_asset *duck, *sphere;
static char duck_path[1024], sphere_path[1024];
static const char *data;

/* Bakes with furbake; path gets WORK/name. */
static int bake(const char *mesh, const char *name, const char *opts, char *path, size_t n)
{
    char cmd[4096];
    snprintf(path, n, "%s/%s", H.work, name);
    snprintf(cmd, sizeof cmd, "'%s' bake '%s' -o '%s' -q %s", harness_furbake, mesh, path, opts);
    int st = system(cmd);
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

typedef struct view_result {
    int body, gaps, largest;
} view_result;

/* The view: the asset's bounding box centre at the origin, turned by yaw about y (then
 * pitch about x), orthographic over half the box's diagonal (plus the hair). */
static void view_of(const furrt_asset_info *p, float yaw, float pitch, furrt_draw_desc *d)
{
    float c[3], half = 0;
    for (int k = 0; k < 3; k++) {
        c[k] = 0.5f * (p->bounds_min[k] + p->bounds_max[k]);
        float e = p->bounds_max[k] - p->bounds_min[k];
        half += e * e;
    }
    half = 0.5f * sqrtf(half) + p->hair_length;
    memset(d, 0, sizeof *d);
    d->shell_count = 48;
    const float cy = cosf(yaw), sy = sinf(yaw), cp = cosf(pitch), sp = sinf(pitch);
    /* R = Rx(pitch) * Ry(yaw), column-major; model = R * T(-c) */
    const float R[9] = {cy, sp * sy, -cp * sy, 0, cp, sp, sy, -sp * cy, cp * cy}; /* columns */
    float m[16] = {R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1};
    for (int r = 0; r < 3; r++)
        m[12 + r] = -(R[r] * c[0] + R[3 + r] * c[1] + R[6 + r] * c[2]);
    memcpy(d->model, m, sizeof m);
    harness_ortho(d, half);
    /* the ortho camera sits at z = 5 with near 0.1, far 10: the Duck (under 2.5 units) fits */
}

/* Body pixels (base alone, alpha > 0.5) at least two pixels inside the silhouette; gap
 * pixels among them (shells alone, alpha < 0.5) and the largest 8-connected group of gaps. */
static view_result measure(const furrt_asset *a, float yaw, float pitch)
{
    furrt_asset_info info;
    furrt_asset_get_info(a, &info);
    furrt_draw_desc d;
    view_of(&info, yaw, pitch, &d);
    d.disable_shells = d.disable_fins = true;
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    unsigned char *base = malloc(SIZE * SIZE), *inner = calloc(SIZE * SIZE, 1), *gap = calloc(SIZE * SIZE, 1);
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
    view_of(&info, yaw, pitch, &d);
    d.disable_base = d.disable_fins = true;
    assert_int_equal(harness_render(rt, a, &d, NULL), FURRT_OK);
    view_result r = {0, 0, 0};
    for (int k = 0; k < SIZE * SIZE; k++)
        if (inner[k]) {
            r.body++;
            if (H.img[4 * k + 3] < 0.5f) {
                gap[k] = 1;
                r.gaps++;
            }
        }
    /* the largest 8-connected group of gap pixels (flood fill with an explicit stack) */
    int *stack = malloc(sizeof(int) * SIZE * SIZE);
    for (int s = 0; s < SIZE * SIZE; s++) {
        if (gap[s] != 1)
            continue;
        int n = 0, top = 0;
        stack[top++] = s;
        gap[s] = 2;
        while (top) {
            int q = stack[--top], qi = q % SIZE, qj = q / SIZE;
            n++;
            for (int dj = -1; dj <= 1; dj++)
                for (int di = -1; di <= 1; di++) {
                    int ni = qi + di, nj = qj + dj;
                    if (ni < 0 || nj < 0 || ni >= SIZE || nj >= SIZE || gap[nj * SIZE + ni] != 1)
                        continue;
                    gap[nj * SIZE + ni] = 2;
                    stack[top++] = nj * SIZE + ni;
                }
        }
        if (n > r.largest)
            r.largest = n;
    }
    free(stack);
    free(base);
    free(inner);
    free(gap);
    return r;
}

static void test_duck_fur_without_seams(void **state)
{
    (void)state;
    static const struct { const char *name; float yaw, pitch; } views[] = {
        {"front", 0.0f, 0.0f}, {"right", 1.5707963f, 0.0f}, {"back", 3.1415927f, 0.0f},
        {"left", -1.5707963f, 0.0f}, {"top", 0.0f, 1.5707963f},
    };
    /* the reference: the sphere's gaps over the five views */
    int ref_body = 0, ref_gaps = 0, ref_largest = 0;
    for (size_t v = 0; v < sizeof views / sizeof views[0]; v++) {
        view_result r = measure(sphere, views[v].yaw, views[v].pitch);
        ref_body += r.body;
        ref_gaps += r.gaps;
        if (r.largest > ref_largest)
            ref_largest = r.largest;
    }
    const double ref_frac = (double)ref_gaps / ref_body;
    print_message("sphere (its own UVs): %d body pixels, gaps %.4f, largest gap group %d px\n", ref_body, ref_frac,
                  ref_largest);
    for (size_t v = 0; v < sizeof views / sizeof views[0]; v++) {
        view_result r = measure(duck, views[v].yaw, views[v].pitch);
        const double frac = (double)r.gaps / r.body;
        print_message("duck %-5s: %d body pixels, %d gap pixels (%.4f), largest gap group %d px\n", views[v].name,
                      r.body, r.gaps, frac, r.largest);
        assert_true(r.body > 1500);            /* the Duck fills a good part of the view */
        assert_true(frac <= 2 * ref_frac + 0.005); /* fur over the whole body */
        assert_true(r.largest <= 3);            /* no seam: at most a few gap pixels together */
    }
}

static int setup(void **state)
{
    (void)state;
    char mesh[1200];
    snprintf(mesh, sizeof mesh, "%s/gltf/Duck/Duck.glb", data);
    /* The sphere of radius 1 at the Duck's hair: about the same length and radius per
     * unit of view (the Duck's box diagonal is 2.5, the sphere's 3.5). */
    if (bake(mesh, "duck.fur", "--hair-size 2048 --base-size 256", duck_path, sizeof duck_path) ||
        bake("builtin:sphere:48", "sphere.fur",
             "--hair-size 2048 --base-size 256 --length 0.07 --hair-radius 0.0035 --density 8300", sphere_path,
             sizeof sphere_path))
        return -1;
    if (furrt_create(NULL, &rt, NULL) || furrt_asset_load(rt, &(furrt_asset_desc){.path = duck_path}, &duck, NULL) ||
        furrt_asset_load(rt, &(furrt_asset_desc){.path = sphere_path}, &sphere, NULL))
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    furrt_destroy(rt);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_fur_uv_render FURBAKE WORKDIR\n");
        return 1;
    }
    TESTDATA_REQUIRE(dir);
    data = dir;
    harness_furbake = argv[1];
    if (harness_init(argv[2], SIZE))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_duck_fur_without_seams),
    };
    int rc = cmocka_run_group_tests(tests, setup, teardown);
    harness_free();
    return rc;
}
