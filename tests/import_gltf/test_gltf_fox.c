/* test_gltf_fox.c — the shared Fox (a 24-joint skin, clips Survey, Walk, Run):
 * its rest pose against skinning done here in double from the file's own
 * accessors and nodes (read with cJSON, not the importer), its feet at the
 * bottom and its head up (+Y), and the bake keeping the skin and the clips
 * (read back with the .fur reader). Skips (77) without the shared data. */
#include "gltf_test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>

#include "bake/bake.h"
#include "fur/fur.h"
#include "testdata.h"

static char g_fox[1024];

static void mat_trs(const cJSON *n, double m[16])
{
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    const cJSON *a;
    if ((a = cJSON_GetObjectItem(n, "translation")))
        for (int i = 0; i < 3; i++)
            t[i] = cJSON_GetArrayItem(a, i)->valuedouble;
    if ((a = cJSON_GetObjectItem(n, "rotation")))
        for (int i = 0; i < 4; i++)
            q[i] = cJSON_GetArrayItem(a, i)->valuedouble;
    if ((a = cJSON_GetObjectItem(n, "scale")))
        for (int i = 0; i < 3; i++)
            s[i] = cJSON_GetArrayItem(a, i)->valuedouble;
    assert_null(cJSON_GetObjectItem(n, "matrix")); /* Fox uses TRS only */
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    /* the rotation matrix of a unit quaternion, row r column c */
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    memset(m, 0, 16 * sizeof *m);
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++)
            m[c * 4 + r] = R[r][c] * s[c];
    m[12] = t[0], m[13] = t[1], m[14] = t[2], m[15] = 1;
}

static void mul(const double a[16], const double b[16], double o[16])
{
    double r[16];
    for (int c = 0; c < 4; c++)
        for (int rr = 0; rr < 4; rr++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    memcpy(o, r, sizeof r);
}

/* An accessor's first byte in the .bin (Fox: tightly packed, no sparse). */
static const uint8_t *acc_data(const cJSON *j, const uint8_t *bin, int ai, int elem, int *count)
{
    const cJSON *a = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "accessors"), ai);
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "bufferViews"), tu_int(a, "bufferView", -1));
    const int stride = tu_int(v, "byteStride", 0);
    assert_true(stride == 0 || stride == elem);
    *count = tu_int(a, "count", 0);
    return bin + tu_int(v, "byteOffset", 0) + tu_int(a, "byteOffset", 0);
}

static void test_rest_pose(void **state)
{
    (void)state;
    uint8_t *file = NULL;
    cJSON *j = tu_gltf_json(g_fox, &file, NULL, NULL);
    assert_non_null(j);
    char binpath[1100];
    snprintf(binpath, sizeof binpath, "%.*s/Fox.bin", (int)(strrchr(g_fox, '/') - g_fox), g_fox);
    size_t bn = 0;
    uint8_t *bin = tu_read(binpath, &bn);
    assert_non_null(bin);

    const cJSON *nodes = cJSON_GetObjectItem(j, "nodes");
    const int N = cJSON_GetArraySize(nodes);
    int parent[64];
    assert_true(N <= 64);
    for (int i = 0; i < N; i++)
        parent[i] = -1;
    for (int i = 0; i < N; i++) {
        const cJSON *ch = cJSON_GetObjectItem(cJSON_GetArrayItem(nodes, i), "children");
        for (int k = 0; ch && k < cJSON_GetArraySize(ch); k++)
            parent[(int)cJSON_GetArrayItem(ch, k)->valuedouble] = i;
    }
    double world[64][16];
    for (int i = 0; i < N; i++) {
        double m[16];
        mat_trs(cJSON_GetArrayItem(nodes, i), world[i]);
        for (int p = parent[i]; p >= 0; p = parent[p]) {
            mat_trs(cJSON_GetArrayItem(nodes, p), m);
            mul(m, world[i], world[i]);
        }
    }
    const cJSON *skin = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "skins"), 0);
    const cJSON *joints = cJSON_GetObjectItem(skin, "joints");
    const int J = cJSON_GetArraySize(joints);
    assert_int_equal(J, 24);
    int nib = 0;
    const float *ib = (const float *)(const void *)acc_data(j, bin, tu_int(skin, "inverseBindMatrices", -1), 64, &nib);
    assert_int_equal(nib, J);
    double S[24][16];
    for (int k = 0; k < J; k++) {
        double inv[16];
        for (int e = 0; e < 16; e++)
            inv[e] = ib[16 * k + e];
        mul(world[(int)cJSON_GetArrayItem(joints, k)->valuedouble], inv, S[k]);
    }
    const cJSON *attrs = cJSON_GetObjectItem(
        cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(j, "meshes"), 0), "primitives"), 0),
        "attributes");
    int nv = 0, nj = 0, nw = 0;
    const float *pos = (const float *)(const void *)acc_data(j, bin, tu_int(attrs, "POSITION", -1), 12, &nv);
    const uint16_t *jn = (const uint16_t *)(const void *)acc_data(j, bin, tu_int(attrs, "JOINTS_0", -1), 8, &nj);
    const float *wt = (const float *)(const void *)acc_data(j, bin, tu_int(attrs, "WEIGHTS_0", -1), 16, &nw);
    assert_int_equal(nv, nj);
    assert_int_equal(nv, nw);

    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double *sk = malloc(sizeof(double) * 3 * (size_t)nv);
    for (int v = 0; v < nv; v++) {
        double o[3] = {0, 0, 0}, ws = 0;
        for (int i = 0; i < 4; i++)
            ws += wt[4 * v + i];
        for (int i = 0; i < 4; i++) {
            const double *M = S[jn[4 * v + i]];
            const double w = wt[4 * v + i] / ws;
            for (int r = 0; r < 3; r++)
                o[r] += w * (M[r] * pos[3 * v] + M[4 + r] * pos[3 * v + 1] + M[8 + r] * pos[3 * v + 2] + M[12 + r]);
        }
        for (int r = 0; r < 3; r++) {
            sk[3 * v + r] = o[r];
            lo[r] = fmin(lo[r], o[r]);
            hi[r] = fmax(hi[r], o[r]);
        }
    }
    const double height = hi[1] - lo[1];
    /* Upright, as a viewer shows it: the feet at the bottom, the head in the upper half. */
    double foot_min = INFINITY, foot_sum = 0, head_sum = 0;
    int feet = 0, heads = 0;
    for (int v = 0; v < nv; v++) {
        int best = 0;
        for (int i = 1; i < 4; i++)
            if (wt[4 * v + i] > wt[4 * v + best])
                best = i;
        const char *name = cJSON_GetObjectItem(
            cJSON_GetArrayItem(nodes, (int)cJSON_GetArrayItem(joints, jn[4 * v + best])->valuedouble), "name")->valuestring;
        if (strstr(name, "Foot")) {
            foot_min = fmin(foot_min, sk[3 * v + 1]);
            foot_sum += sk[3 * v + 1];
            feet++;
        } else if (strstr(name, "Head")) {
            head_sum += sk[3 * v + 1];
            heads++;
        }
    }
    assert_true(feet > 0 && heads > 0);
    assert_true(foot_min - lo[1] < 0.01 * height);           /* the lowest point is a foot */
    assert_true(foot_sum / feet - lo[1] < 0.2 * height);     /* feet near the ground */
    assert_true(head_sum / heads - lo[1] > 0.5 * height);    /* the head up (+Y) */

    bake_mesh *m = NULL;
    bake_error err = {0};
    if (bake_import(g_fox, NULL, &m, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    assert_int_equal(m->vertex_count, (uint32_t)nv);
    double mlo[3] = {INFINITY, INFINITY, INFINITY}, mhi[3] = {-INFINITY, -INFINITY, -INFINITY}, maxd = 0;
    for (int v = 0; v < nv; v++)
        for (int r = 0; r < 3; r++) {
            mlo[r] = fmin(mlo[r], m->positions[3 * v + r]);
            mhi[r] = fmax(mhi[r], m->positions[3 * v + r]);
            maxd = fmax(maxd, fabs(m->positions[3 * v + r] - sk[3 * v + r]));
        }
    for (int r = 0; r < 3; r++)
        if (fabs(mlo[r] - lo[r]) > 1e-3 * height || fabs(mhi[r] - hi[r]) > 1e-3 * height)
            fail_msg("axis %d: imported %g..%g, rest pose %g..%g", r, mlo[r], mhi[r], lo[r], hi[r]);
    assert_true(maxd < 1e-4 * height);
    printf("Fox rest pose: y %g..%g, feet lowest at %g, largest vertex difference %g\n", lo[1], hi[1], foot_min, maxd);
    assert_non_null(m->skin);
    assert_int_equal(m->skin->joint_count, 24);
    for (uint32_t k = 0; k < m->skin->joint_count; k++)
        assert_true(m->skin->joints[k].parent < (int32_t)k);
    bake_mesh_free(m);
    free(sk);
    free(bin);
    free(file);
    cJSON_Delete(j);
}

static void test_bake_keeps_skin_and_clips(void **state)
{
    (void)state;
    bake_mesh *m = NULL;
    bake_error err = {0};
    assert_int_equal(bake_import(g_fox, NULL, &m, &err), BAKE_OK);
    char *dir = tu_tempdir();
    char out[600];
    snprintf(out, sizeof out, "%s/fox.fur", dir);
    bake_desc d;
    memset(&d, 0, sizeof d);
    d.hair.size = 256;
    d.base_size = 64;
    if (bake_asset(m, &d, out, NULL, NULL, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(out, &a, &ferr) != FUR_OK)
        fail_msg("%s", ferr.message);
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->joint_count, 24);
    assert_int_equal(v->clip_count, 3);
    static const char *const names[3] = {"Survey", "Walk", "Run"};
    for (int c = 0; c < 3; c++) {
        assert_int_equal(v->clips[c].name_size, strlen(names[c]));
        assert_memory_equal(v->clips[c].name, names[c], strlen(names[c]));
        assert_int_equal(v->clips[c].channel_count, 21); /* the file's channels, all on joints */
    }
    /* The rest pose skins onto itself: world (parent * base * T * R * S, in double here) times
     * the kept inverse bind is the identity for every joint. */
    double W[24][16];
    for (uint32_t k = 0; k < v->joint_count; k++) {
        const fur_joint *jt = &v->joints[k];
        cJSON *n = cJSON_CreateObject();
        cJSON_AddItemToObject(n, "translation", cJSON_CreateFloatArray(jt->translation, 3));
        cJSON_AddItemToObject(n, "rotation", cJSON_CreateFloatArray(jt->rotation, 4));
        cJSON_AddItemToObject(n, "scale", cJSON_CreateFloatArray(jt->scale, 3));
        double trs[16], base[16], bt[16], ib[16], id[16];
        mat_trs(n, trs);
        cJSON_Delete(n);
        for (int e = 0; e < 16; e++) {
            base[e] = jt->base[e];
            ib[e] = jt->inverse_bind[e];
        }
        mul(base, trs, bt);
        if (jt->parent >= 0)
            mul(W[jt->parent], bt, W[k]);
        else
            memcpy(W[k], bt, sizeof bt);
        mul(W[k], ib, id);
        for (int e = 0; e < 16; e++)
            if (fabs(id[e] - (e % 5 == 0 ? 1.0 : 0.0)) > (e >= 12 ? 1e-3 : 1e-5))
                fail_msg("joint %u: world * inverse bind [%d] = %g", k, e, id[e]);
    }
    /* the mesh's weights as the file has them (Fox: WEIGHTS_0 only, already normalised) */
    for (uint32_t i = 0; i < v->params->vertex_count; i++) {
        double s = 0;
        for (int k = 0; k < 4; k++)
            s += v->vertex_weights[4 * i + k];
        assert_true(fabs(s - 1) < 1e-5);
    }
    fur_close(a);
    remove(out);
    rmdir(dir);
    free(dir);
    bake_mesh_free(m);
}

int main(void)
{
    TESTDATA_REQUIRE(data);
    snprintf(g_fox, sizeof g_fox, "%s/gltf/Fox/Fox.gltf", data);
    struct stat st;
    if (stat(g_fox, &st) != 0) {
        fprintf(stderr, "SKIP: %s not found\n", g_fox);
        return 77;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_pose),
        cmocka_unit_test(test_bake_keeps_skin_and_clips),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
