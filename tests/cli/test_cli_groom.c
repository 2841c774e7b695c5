/* test_cli_groom.c — `furbake bake`'s groom and strand-shape options end to end: each range
 * refused before any work (exit 2, the option named, no asset written), the groom reported in
 * --json and META and written to GROM / GSHP, the soft-silhouette defaults recorded. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bake/image.h"
#include "fur/fur.h"
#include "furrt/clip.h"
#include "testutil.h"

static const char *furbake_exe;
static const char *work;

static int run(const char *args)
{
    char cmd[8192];
    if (snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s 2>stderr.txt", work, furbake_exe, args) >= (int)sizeof cmd)
        return -1;
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    return (char *)test_slurp(path, NULL);
}

static int exists_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    return access(path, F_OK) == 0;
}

/* Every bad groom value: exit 2, stderr naming the option, no output. */
static void test_range_refusals(void **state)
{
    (void)state;
    static const struct { const char *args, *named; } bad[] = {
        {"--comb 0,-1,0 --lean 86", "--lean"},
        {"--comb 0,-1,0 --lean -1", "--lean"},
        {"--lean 30", "--lean"},                /* no direction */
        {"--comb 0,0,0", "--comb"},
        {"--comb 1,2", "--comb"},
        {"--comb 1,2,3,4", "--comb"},
        {"--comb x,0,0", "--comb"},
        {"--comb 1,0,0 --comb-map nowhere.png", "--comb"},
        {"--clump 1.5", "--clump"},
        {"--clump -0.1", "--clump"},
        {"--clump-size -1", "--clump-size"},
        {"--curl 17", "--curl"},
        {"--curl -1", "--curl"},
        {"--curl-radius -0.1", "--curl-radius"},
        {"--length 0.1 --curl-radius 0.2", "--curl-radius"},
        {"--curl-radius 5", "--curl-radius"},   /* past the default length (2% of the diagonal) */
        {"--undercoat 0.5,0.5", "--undercoat"},
        {"--undercoat 17,0.5", "--undercoat"},
        {"--undercoat 2,0", "--undercoat"},
        {"--undercoat 2,1.5", "--undercoat"},
        {"--undercoat 2", "--undercoat"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char args[512];
        snprintf(args, sizeof args, "bake builtin:sphere:16 -o refused.fur --hair-size 64 -q %s", bad[i].args);
        int rc = run(args);
        char *err = slurp_in("stderr.txt");
        if (rc != 2 || !strstr(err, bad[i].named))
            fail_msg("'%s': exit %d, stderr '%s' (want 2 naming %s)", bad[i].args, rc, err, bad[i].named);
        free(err);
        assert_false(exists_in("refused.fur"));
    }
}

static const cJSON *at(const cJSON *j, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, a);
    return b ? cJSON_GetObjectItemCaseSensitive(x, b) : x;
}

/* The groom options reach --json, META and GSHP; a default bake has pointed tips and varied
 * lengths (taper 1, length variation 0.5) and straight hair. */
static void test_groom_reported(void **state)
{
    (void)state;
    assert_int_equal(run("bake builtin:sphere:16 -o g.fur --hair-size 64 -q --comb 1,0,0 --lean 30 --clump-size 0.05 "
                         "--clump 0.6 --curl 2 --curl-radius 0.01 --undercoat 2,0.5 --json g.json --write-maps ."), 0);
    char *text = slurp_in("g.json");
    cJSON *j = cJSON_Parse(text);
    free(text);
    const cJSON *g = at(j, "groom", NULL);
    assert_string_equal(at(g, "source", NULL)->valuestring, "comb");
    assert_true(at(g, "lean", NULL)->valuedouble == 30);
    assert_true(at(g, "clump", NULL)->valuedouble == 0.6);
    assert_true(at(g, "curl_radius", NULL)->valuedouble == 0.01);
    assert_true(cJSON_GetArrayItem(at(g, "undercoat", NULL), 0)->valuedouble == 2);
    assert_true(cJSON_GetArrayItem(at(g, "comb", NULL), 0)->valuedouble == 1);
    /* 2 bytes per texel of the 64 x 64 hair texture, plus GROM's 48-byte header and GSHP */
    assert_true(at(g, "bytes", NULL)->valuedouble == 64 * 64 * 2 + 48 + 64);
    cJSON_Delete(j);
    char path[1024];
    snprintf(path, sizeof path, "%s/g.fur", work);
    fur_asset *a = NULL;
    fur_error err = {0};
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    const fur_view *v = fur_asset_view(a);
    assert_non_null(v->shape);
    assert_true(v->shape->clump_size == 0.05f && v->shape->curl == 2.0f && v->shape->undercoat_length == 0.5f);
    cJSON *meta = cJSON_ParseWithLength(v->meta, v->meta_size);
    const cJSON *mg = at(at(meta, "bake", NULL), "groom", NULL);
    assert_string_equal(at(mg, "source", NULL)->valuestring, "comb");
    assert_true(at(mg, "curl", NULL)->valuedouble == 2);
    cJSON_Delete(meta);
    /* --write-maps: groom.png holds GROM's texels (R, G; B 128), row 0 = v 0 */
    snprintf(path, sizeof path, "%s/groom.png", work);
    uint32_t w = 0, h = 0;
    uint8_t *px = NULL;
    assert_int_equal(bake_image_load(path, &w, &h, &px, NULL), BAKE_OK);
    assert_int_equal(w, v->groom.width);
    assert_int_equal(h, v->groom.height);
    size_t leaning = 0;
    for (size_t i = 0; i < (size_t)w * h; i++) {
        assert_int_equal(px[4 * i], v->groom.level_data[0][2 * i]);
        assert_int_equal(px[4 * i + 1], v->groom.level_data[0][2 * i + 1]);
        assert_int_equal(px[4 * i + 2], 128);
        leaning += px[4 * i] != 128 || px[4 * i + 1] != 128;
    }
    assert_true(leaning > (size_t)w * h / 2);
    bake_free(px);
    fur_close(a);

    /* defaults */
    assert_int_equal(run("bake builtin:sphere:16 -o d.fur --hair-size 64 -q --json d.json"), 0);
    snprintf(path, sizeof path, "%s/d.fur", work);
    assert_int_equal(fur_open_file(path, &a, &err), FUR_OK);
    v = fur_asset_view(a);
    assert_true(v->params->taper == 1.0f);
    assert_true(v->params->length_variation == 0.5f);
    for (size_t i = 0; i < v->groom.level_size[0]; i++)
        assert_int_equal(v->groom.level_data[0][i], 128);
    fur_close(a);
    text = slurp_in("d.json");
    j = cJSON_Parse(text);
    free(text);
    assert_string_equal(at(at(j, "groom", NULL), "source", NULL)->valuestring, "none");
    cJSON_Delete(j);
    /* --help documents the options and the comb map's convention */
    assert_int_equal(run("bake --help > help.txt"), 0);
    text = slurp_in("help.txt");
    const char *words[] = {"--comb X,Y,Z", "--lean DEG", "--comb-map IMG", "green up", "--clump-size", "--curl-radius",
                           "--undercoat D,L", "_FUR_COMB", "(default 1: pointed)", "(default 0.5)"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (!strstr(text, words[i]))
            fail_msg("--help lacks '%s'", words[i]);
    free(text);
}

/* A unit quad in z = 0 (normal +z, UVs v down the image) with a _FUR_COMB of (0.3, 0.4, 0)
 * (length 0.5: a lean of 30 degrees) on every vertex, under a node scaling x by 2 and turning
 * 90 degrees about z. */
enum { COMB_NONE, COMB_GOOD, COMB_BYTES, COMB_NAN };
static void write_comb_gltf(const char *name, int with_comb)
{
    float buf[4 * 3 + 4 * 3 + 4 * 2 + 4 * 3];
    const float P[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, N[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float UV[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    memcpy(buf, P, sizeof P);
    memcpy(buf + 12, N, sizeof N);
    memcpy(buf + 24, UV, sizeof UV);
    for (int v = 0; v < 4; v++) {
        buf[32 + 3 * v] = with_comb == COMB_NAN && v == 2 ? NAN : 0.3f;
        buf[33 + 3 * v] = 0.4f;
        buf[34 + 3 * v] = 0.0f;
    }
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.bin", work, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(buf, sizeof buf, 1, f);
    fwrite(idx, sizeof idx, 1, f);
    fclose(f);
    snprintf(path, sizeof path, "%s/%s.gltf", work, name);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
            "\"nodes\":[{\"mesh\":0,\"scale\":[2,1,1],\"rotation\":[0,0,0.70710678,0.70710678]}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2%s},"
            "\"indices\":4}]}],"
            "\"buffers\":[{\"uri\":\"%s.bin\",\"byteLength\":%zu}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":%zu},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":12}],"
            "\"accessors\":[{\"bufferView\":0,\"byteOffset\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[1,1,0]},"
            "{\"bufferView\":0,\"byteOffset\":48,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":0,\"byteOffset\":96,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
            "{\"bufferView\":0,\"byteOffset\":128,\"componentType\":%d,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":1,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}]}\n",
            with_comb ? ",\"_FUR_COMB\":3" : "", name, sizeof buf + sizeof idx, sizeof buf, sizeof buf,
            with_comb == COMB_BYTES ? 5121 : 5126);
    fclose(f);
}

/* The GROM texel at the middle of the asset's texture, as a world vector through its VTAN/VNRM
 * (every vertex of the quad has the same frame). */
static void lean_at_centre(const char *name, double L[3])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, name);
    fur_asset *a = NULL;
    fur_error err = {0};
    if (fur_open_file(path, &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    const fur_view *v = fur_asset_view(a);
    /* a groom the same everywhere is one texel (FORMAT.md, 2.3) */
    const uint32_t W = v->groom.width, x = W > 1 ? W / 2 + 3 : 0, y = W > 1 ? W / 2 - 5 : 0;
    const uint8_t *q = v->groom.level_data[0] + 2 * ((size_t)y * W + x);
    const double gx = (q[0] - 128.0) / 127.0, gy = (q[1] - 128.0) / 127.0;
    const float *T = v->tangents, *N = v->normals;
    const double w = T[3];
    const double B[3] = {w * (N[1] * T[2] - N[2] * T[1]), w * (N[2] * T[0] - N[0] * T[2]),
                         w * (N[0] * T[1] - N[1] * T[0])};
    for (int k = 0; k < 3; k++)
        L[k] = gx * T[k] + gy * B[k];
    fur_close(a);
}

/* _FUR_COMB from a glTF: carried through the node as a direction (the linear part: x scaled by 2,
 * then turned 90 degrees about z: (0.3, 0.4, 0) -> (0.6, 0.4, 0) -> (-0.4, 0.6, 0)), its length
 * (the lean's sine, 0.5) kept; --comb takes precedence over it; a file without it: straight. */
static void test_comb_attribute(void **state)
{
    (void)state;
    write_comb_gltf("combed", COMB_GOOD);
    write_comb_gltf("plain", COMB_NONE);
    assert_int_equal(run("bake combed.gltf -o combed.fur --hair-size 64 -q --json combed.json"), 0);
    char *text = slurp_in("combed.json");
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_string_equal(at(at(j, "groom", NULL), "source", NULL)->valuestring, "attribute");
    cJSON_Delete(j);
    double L[3];
    lean_at_centre("combed.fur", L);
    const double n = sqrt(0.4 * 0.4 + 0.6 * 0.6), want[3] = {-0.4 / n * 0.5, 0.6 / n * 0.5, 0};
    const double tol = 1.5 / 127;
    for (int k = 0; k < 3; k++)
        if (fabs(L[k] - want[k]) > tol)
            fail_msg("lean (%g %g %g), want (%g %g %g)", L[0], L[1], L[2], want[0], want[1], want[2]);
    /* --comb over the attribute */
    assert_int_equal(run("bake combed.gltf -o over.fur --hair-size 64 -q --comb 1,0,0 --lean 60"), 0);
    lean_at_centre("over.fur", L);
    if (fabs(L[0] - sin(60 * 3.14159265358979 / 180)) > tol || fabs(L[1]) > tol)
        fail_msg("--comb 1,0,0 --lean 60: lean (%g %g %g)", L[0], L[1], L[2]);
    assert_int_equal(run("bake plain.gltf -o plain.fur --hair-size 64 -q"), 0);
    lean_at_centre("plain.fur", L);
    assert_true(L[0] == 0 && L[1] == 0 && L[2] == 0);
    /* a _FUR_COMB that is not VEC3 float, or not finite: the file's fault, named */
    write_comb_gltf("bytes", COMB_BYTES);
    write_comb_gltf("nan", COMB_NAN);
    static const char *const bad[2][2] = {{"bytes", "_FUR_COMB"}, {"nan", "_FUR_COMB (accessor 3) of vertex 2 is not finite"}};
    for (int i = 0; i < 2; i++) {
        char args[256];
        snprintf(args, sizeof args, "bake %s.gltf -o bad.fur --hair-size 64 -q", bad[i][0]);
        int rc = run(args);
        char *err = slurp_in("stderr.txt");
        if (rc != 1 || !strstr(err, bad[i][1]))
            fail_msg("%s: exit %d, '%s' (want 1 naming '%s')", bad[i][0], rc, err, bad[i][1]);
        free(err);
    }
}

/* A two-joint bar along x (0..2, 0.2 across: four long faces of their own vertices, each its own
 * UV strip), rings at x = 0, 0.5 and 1 on joint 0, at 1.5 and 2 on joint 1, every vertex combed
 * _FUR_COMB (0.5, 0, 0): along the bar, a lean of 30 degrees. Joint 0 (the root, at the origin)
 * rests turned 90 degrees about z, joint 1 sits at x = 1 under it; the inverse binds are those of
 * the bar unturned (joint 0 the identity, joint 1 a shift by -1 in x), so the rest pose (the
 * asset's) is the bar along +y. One clip turns joint 1 90 degrees about z from t = 0 to t = 1. */
static void write_skinned_bar(const char *name)
{
    enum { NV = 40, NT = 32 };
    float pos[NV * 3], nrm[NV * 3], uv[NV * 2], comb[NV * 3], wgt[NV * 4];
    uint8_t jnt[NV * 4];
    uint16_t idx[NT * 3];
    const float h = 0.1f;
    /* the faces' normals and their across directions */
    static const float fn[4][3] = {{0, 0, 1}, {0, 0, -1}, {0, 1, 0}, {0, -1, 0}};
    static const float fa[4][3] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
    int nt = 0;
    for (int f = 0; f < 4; f++)
        for (int i = 0; i < 5; i++)
            for (int j = 0; j < 2; j++) {
                const int v = f * 10 + i * 2 + j;
                const float c = j ? h : -h;
                for (int k = 0; k < 3; k++) {
                    pos[3 * v + k] = (k == 0 ? 0.5f * i : 0) + h * fn[f][k] + c * fa[f][k];
                    nrm[3 * v + k] = fn[f][k];
                    comb[3 * v + k] = k == 0 ? 0.5f : 0;
                }
                uv[2 * v] = 0.25f * f + 0.02f + 0.21f * j;
                uv[2 * v + 1] = 0.05f + 0.225f * i;
                for (int k = 0; k < 4; k++) {
                    wgt[4 * v + k] = k == 0;
                    jnt[4 * v + k] = (uint8_t)(k == 0 && i >= 3);
                }
            }
    for (int f = 0; f < 4; f++)
        for (int i = 0; i < 4; i++) {
            const int a = f * 10 + i * 2, q[2][3] = {{a, a + 2, a + 3}, {a, a + 3, a + 1}};
            for (int t = 0; t < 2; t++) {
                int x = q[t][0], y = q[t][1], z = q[t][2];
                float e1[3], e2[3];
                for (int k = 0; k < 3; k++) {
                    e1[k] = pos[3 * y + k] - pos[3 * x + k];
                    e2[k] = pos[3 * z + k] - pos[3 * x + k];
                }
                const float cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                     e1[0] * e2[1] - e1[1] * e2[0]};
                if (cr[0] * fn[f][0] + cr[1] * fn[f][1] + cr[2] * fn[f][2] < 0) {
                    int tmp = y;
                    y = z;
                    z = tmp;
                }
                idx[nt++] = (uint16_t)x, idx[nt++] = (uint16_t)y, idx[nt++] = (uint16_t)z;
            }
        }
    const float ibm[32] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                           1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1};
    const float times[2] = {0, 1}, rot[8] = {0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f};
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.bin", work, name);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fwrite(pos, sizeof pos, 1, fp);   /* 0 */
    fwrite(nrm, sizeof nrm, 1, fp);   /* 480 */
    fwrite(uv, sizeof uv, 1, fp);     /* 960 */
    fwrite(comb, sizeof comb, 1, fp); /* 1280 */
    fwrite(wgt, sizeof wgt, 1, fp);   /* 1760 */
    fwrite(jnt, sizeof jnt, 1, fp);   /* 2400 */
    fwrite(idx, sizeof idx, 1, fp);   /* 2560 */
    fwrite(ibm, sizeof ibm, 1, fp);   /* 2752 */
    fwrite(times, sizeof times, 1, fp); /* 2880 */
    fwrite(rot, sizeof rot, 1, fp);   /* 2888 */
    fclose(fp);
    snprintf(path, sizeof path, "%s/%s.gltf", work, name);
    fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
            "\"nodes\":[{\"mesh\":0,\"skin\":0},{\"rotation\":[0,0,0.70710678,0.70710678],\"children\":[2]},"
            "{\"translation\":[1,0,0]}],"
            "\"skins\":[{\"joints\":[1,2],\"inverseBindMatrices\":7}],"
            "\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"rotation\"}}],"
            "\"samplers\":[{\"input\":8,\"output\":9,\"interpolation\":\"LINEAR\"}]}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2,"
            "\"_FUR_COMB\":3,\"WEIGHTS_0\":4,\"JOINTS_0\":5},\"indices\":6}]}],"
            "\"buffers\":[{\"uri\":\"%s.bin\",\"byteLength\":2920}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":2560},"
            "{\"buffer\":0,\"byteOffset\":2560,\"byteLength\":192},"
            "{\"buffer\":0,\"byteOffset\":2752,\"byteLength\":128},"
            "{\"buffer\":0,\"byteOffset\":2880,\"byteLength\":40}],"
            "\"accessors\":[{\"bufferView\":0,\"byteOffset\":0,\"componentType\":5126,\"count\":40,\"type\":\"VEC3\","
            "\"min\":[0,-0.1,-0.1],\"max\":[2,0.1,0.1]},"
            "{\"bufferView\":0,\"byteOffset\":480,\"componentType\":5126,\"count\":40,\"type\":\"VEC3\"},"
            "{\"bufferView\":0,\"byteOffset\":960,\"componentType\":5126,\"count\":40,\"type\":\"VEC2\"},"
            "{\"bufferView\":0,\"byteOffset\":1280,\"componentType\":5126,\"count\":40,\"type\":\"VEC3\"},"
            "{\"bufferView\":0,\"byteOffset\":1760,\"componentType\":5126,\"count\":40,\"type\":\"VEC4\"},"
            "{\"bufferView\":0,\"byteOffset\":2400,\"componentType\":5121,\"count\":40,\"type\":\"VEC4\"},"
            "{\"bufferView\":1,\"componentType\":5123,\"count\":96,\"type\":\"SCALAR\"},"
            "{\"bufferView\":2,\"componentType\":5126,\"count\":2,\"type\":\"MAT4\"},"
            "{\"bufferView\":3,\"byteOffset\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\","
            "\"min\":[0],\"max\":[1]},"
            "{\"bufferView\":3,\"byteOffset\":8,\"componentType\":5126,\"count\":2,\"type\":\"VEC4\"}]}\n",
            name);
    fclose(fp);
}

/* _FUR_COMB on a skinned mesh is carried into the rest pose with its vertex, and the groom, kept
 * in the tangent frames, follows the skin: at each face of the bar that one joint moves, the
 * GROM texel at its centre, read through the face's VTAN/VNRM skinned by the runtime's own
 * matrices for the clip (furrt_clip_skinning), lies along the bar as posed there, 0.5 long (the
 * comb's sine): +y on joint 0 (at rest and posed: the root does not move), -x on joint 1 posed
 * at t = 1 (its 90 degrees on top of the root's). */
static void test_comb_follows_the_skin(void **state)
{
    (void)state;
    write_skinned_bar("bar");
    assert_int_equal(run("bake bar.gltf -o bar.fur --hair-size 64 -q --json bar.json"), 0);
    char *text = slurp_in("bar.json");
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_string_equal(at(at(j, "groom", NULL), "source", NULL)->valuestring, "attribute");
    cJSON_Delete(j);
    char path[1024];
    snprintf(path, sizeof path, "%s/bar.fur", work);
    fur_asset *a = NULL;
    fur_error err = {0};
    if (fur_open_file(path, &a, &err) != FUR_OK)
        fail_msg("%s", err.message);
    const fur_view *v = fur_asset_view(a);
    assert_int_equal(v->joint_count, 2);
    assert_true(v->clip_count == 1);
    furrt_trs local[2];
    float world[32], skin[2][32];
    assert_int_equal(furrt_clip_skinning(v, -1, 0, FURRT_CLIP_CLAMP, local, world, skin[0]), FURRT_CLIP_OK);
    assert_int_equal(furrt_clip_skinning(v, 0, 1, FURRT_CLIP_CLAMP, local, world, skin[1]), FURRT_CLIP_OK);
    const uint32_t W = v->groom.width;
    assert_true(W > 1);
    int checked[2] = {0, 0};
    for (uint32_t t = 0; t < v->params->triangle_count; t++) {
        const uint32_t *ix = &v->triangles[3 * (size_t)t];
        int jt = -1;
        for (int c = 0; c < 3; c++) {
            const uint32_t q = ix[c];
            const int jq = v->vertex_weights[4 * q] == 1.0f ? v->vertex_joints[4 * q] : -2;
            jt = c == 0 || jt == jq ? jq : -2;
        }
        if (jt < 0)
            continue; /* the faces between the joints bend with both */
        double u = 0, w = 0, T[3] = {0, 0, 0}, N[3] = {0, 0, 0}, hs = 0;
        for (int c = 0; c < 3; c++) {
            u += v->fur_uv[2 * ix[c]] / 3.0;
            w += v->fur_uv[2 * ix[c] + 1] / 3.0;
            hs += v->tangents[4 * ix[c] + 3];
            for (int k = 0; k < 3; k++) {
                T[k] += v->tangents[4 * ix[c] + k] / 3.0;
                N[k] += v->normals[3 * ix[c] + k] / 3.0;
            }
        }
        const uint8_t *g = v->groom.level_data[0] + 2 * ((size_t)(w * W) * W + (size_t)(u * W));
        const double gx = (g[0] - 128.0) / 127.0, gy = (g[1] - 128.0) / 127.0;
        for (int pose = 0; pose < 2; pose++) {
            /* the frame skinned (a rigid joint: its rotation carries T and N alike) */
            const float *M = skin[pose] + 16 * jt;
            double Tp[3], Np[3];
            for (int k = 0; k < 3; k++) {
                Tp[k] = M[k] * T[0] + M[4 + k] * T[1] + M[8 + k] * T[2];
                Np[k] = M[k] * N[0] + M[4 + k] * N[1] + M[8 + k] * N[2];
            }
            const double nn = sqrt(Np[0] * Np[0] + Np[1] * Np[1] + Np[2] * Np[2]);
            for (int k = 0; k < 3; k++)
                Np[k] /= nn;
            const double tn = Tp[0] * Np[0] + Tp[1] * Np[1] + Tp[2] * Np[2];
            for (int k = 0; k < 3; k++)
                Tp[k] -= tn * Np[k];
            const double tl = sqrt(Tp[0] * Tp[0] + Tp[1] * Tp[1] + Tp[2] * Tp[2]);
            for (int k = 0; k < 3; k++)
                Tp[k] /= tl;
            const double sg = hs < 0 ? -1 : 1;
            const double Bp[3] = {sg * (Np[1] * Tp[2] - Np[2] * Tp[1]), sg * (Np[2] * Tp[0] - Np[0] * Tp[2]),
                                  sg * (Np[0] * Tp[1] - Np[1] * Tp[0])};
            double L[3];
            for (int k = 0; k < 3; k++)
                L[k] = gx * Tp[k] + gy * Bp[k];
            /* the bar's direction there: +y at rest; joint 1 at t = 1 turned to -x */
            const double want[3] = {pose == 1 && jt == 1 ? -0.5 : 0, pose == 1 && jt == 1 ? 0 : 0.5, 0};
            const double tol = 2.5 / 127;
            for (int k = 0; k < 3; k++)
                if (fabs(L[k] - want[k]) > tol)
                    fail_msg("face %u (joint %d, %s): lean (%.3f %.3f %.3f), want (%.3f %.3f %.3f)", t, jt,
                             pose ? "posed" : "rest", L[0], L[1], L[2], want[0], want[1], want[2]);
        }
        checked[jt]++;
    }
    print_message("faces checked: %d on joint 0, %d on joint 1\n", checked[0], checked[1]);
    assert_true(checked[0] >= 8 && checked[1] >= 4);
    fur_close(a);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_cli_groom FURBAKE WORKDIR\n");
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    if (test_fresh_dir(work) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_range_refusals),
        cmocka_unit_test(test_groom_reported),
        cmocka_unit_test(test_comb_attribute),
        cmocka_unit_test(test_comb_follows_the_skin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
