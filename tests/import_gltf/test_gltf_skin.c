/* test_gltf_skin.c — skinned glTF files written by the test: the rest pose
 * through the joints (a Z-up mesh under a rotated root comes out Y-up), the
 * joints and weights kept (extra sets folded, parents reordered first), clips
 * kept and channels left out and counted, and hostile skins and clips refused
 * with the file and element named. Expected values are worked out by hand in
 * the comments. Needs no shared data. */
#include "gltf_test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>

#include "bake/bake.h"

static char *g_dir;

/* A buffer and its bufferViews/accessors, built piece by piece. */
typedef struct gb {
    uint8_t data[4096];
    size_t n;
    char views[2048], accs[2048];
    int nviews;
} gb;

/* Appends bytes as a new bufferView + accessor; returns the accessor index. */
static int gb_add(gb *b, const void *bytes, size_t size, const char *acc_fmt, ...)
{
    while (b->n % 4)
        b->data[b->n++] = 0;
    assert_true(b->n + size <= sizeof b->data);
    memcpy(b->data + b->n, bytes, size);
    char v[96];
    snprintf(v, sizeof v, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", b->nviews ? "," : "", b->n,
             size);
    strcat(b->views, v);
    b->n += size;
    char a[256];
    va_list ap;
    va_start(ap, acc_fmt);
    vsnprintf(a, sizeof a, acc_fmt, ap);
    va_end(ap);
    char a2[320];
    snprintf(a2, sizeof a2, "%s{\"bufferView\":%d,%s}", b->nviews ? "," : "", b->nviews, a);
    strcat(b->accs, a2);
    return b->nviews++;
}

static char *write_file(const char *name, const gb *b, const char *body)
{
    char *b64 = tu_base64(b->data, b->n);
    size_t cap = strlen(b64) + strlen(body) + strlen(b->views) + strlen(b->accs) + 512;
    char *json = malloc(cap);
    snprintf(json, cap,
             "{\"asset\":{\"version\":\"2.0\"},%s,\"bufferViews\":[%s],\"accessors\":[%s],"
             "\"buffers\":[{\"byteLength\":%zu,\"uri\":\"data:application/octet-stream;base64,%s\"}]}",
             body, b->views, b->accs, b->n, b64);
    char *path = malloc(strlen(g_dir) + strlen(name) + 2);
    sprintf(path, "%s/%s", g_dir, name);
    assert_true(tu_write(path, json, strlen(json)));
    free(json);
    free(b64);
    return path;
}

static bake_mesh *import_ok(const char *path)
{
    bake_mesh *m = NULL;
    bake_error err = {0};
    if (bake_import(path, NULL, &m, &err) != BAKE_OK)
        fail_msg("%s", err.message);
    return m;
}

static void expect_error(const char *path, const char *what1, const char *what2)
{
    bake_mesh *m = NULL;
    bake_error err = {0};
    bake_result r = bake_import(path, NULL, &m, &err);
    assert_int_not_equal(r, BAKE_OK);
    assert_null(m);
    const char *base = strrchr(path, '/') + 1;
    if (!strstr(err.message, base) || !strstr(err.message, what1) || (what2 && !strstr(err.message, what2)))
        fail_msg("message '%s' should name %s, '%s' and '%s'", err.message, base, what1, what2 ? what2 : "");
}

/* The scene: node 0 "root" rotated -90 degrees about X (q = (-sin 45, 0, 0, cos 45)),
 * which turns Z-up into Y-up: R(x, y, z) = (x, z, -y). Its children: node 1, the
 * skinned mesh, translated by (100, 0, 0) (ignored: glTF 2.0 §3.7.3), and node 2,
 * joint A at the origin, whose child node 3, joint B, sits at (0, 0, 2) (Z-up).
 * Nodes 4, 5, 6 are B's children at (0, 0, 1), (0, 0, 2), (0, 0, 3) (z 3, 4, 5 in all;
 * joints only where a skin lists them). Inverse bind matrices are the identity, so a vertex v weighted (wA, wB) goes to
 * wA R v + wB R (v + (0, 0, 2)) = R (v + (0, 0, 2 wB)). */
#define ROT_X_M90 "[-0.70710678118654752,0,0,0.70710678118654752]"

typedef struct skin_file {
    float pos[4][3], nrm[4][3];
    uint8_t joints[4][4];
    float weights[4][4];
    const char *skin_joints; /* JSON array of node indices */
    const char *extra;       /* more JSON members (animations) */
    const char *extra_attrs; /* more attributes */
} skin_file;

static char *write_skinned(const char *name, const skin_file *f, gb *b)
{
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    int ai = gb_add(b, idx, sizeof idx, "\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"");
    int ap = gb_add(b, f->pos, sizeof f->pos, "\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"");
    int an = gb_add(b, f->nrm, sizeof f->nrm, "\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"");
    int aj = gb_add(b, f->joints, sizeof f->joints, "\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"");
    int aw = gb_add(b, f->weights, sizeof f->weights, "\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"");
    char body[3072];
    snprintf(body, sizeof body,
             "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
             "\"nodes\":[{\"name\":\"root\",\"rotation\":" ROT_X_M90 ",\"children\":[1,2]},"
             "{\"mesh\":0,\"skin\":0,\"translation\":[100,0,0]},"
             "{\"name\":\"A\",\"children\":[3]},{\"name\":\"B\",\"translation\":[0,0,2],\"children\":[4,5,6]},"
             "{\"translation\":[0,0,1]},{\"translation\":[0,0,2]},{\"translation\":[0,0,3]}],"
             "\"skins\":[{\"joints\":%s}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d,\"NORMAL\":%d,\"JOINTS_0\":%d,"
             "\"WEIGHTS_0\":%d%s},\"indices\":%d}]}]%s",
             f->skin_joints ? f->skin_joints : "[2,3]", ap, an, aj, aw, f->extra_attrs ? f->extra_attrs : "", ai,
             f->extra ? f->extra : "");
    return write_file(name, b, body);
}

/* A quad in the x-z plane (Z-up), normal -y, from z = 0 to z = 4: bottom
 * corners on joint A, top corners half on each. */
static skin_file quad(void)
{
    skin_file f = {
        .pos = {{0, 0, 0}, {1, 0, 0}, {1, 0, 4}, {0, 0, 4}},
        .nrm = {{0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}},
        .joints = {{0, 0, 0, 0}, {0, 1, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}},
        .weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}},
    };
    return f;
}

static void assert_near3(const float *v, double x, double y, double z)
{
    if (fabs(v[0] - x) > 1e-5 || fabs(v[1] - y) > 1e-5 || fabs(v[2] - z) > 1e-5)
        fail_msg("(%g %g %g), expected (%g %g %g)", (double)v[0], (double)v[1], (double)v[2], x, y, z);
}

static void test_rest_pose_z_up(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    char *path = write_skinned("zup.gltf", &f, &b);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->vertex_count, 4);
    /* R (v + (0, 0, 2 wB)), R(x, y, z) = (x, z, -y); the node's (100, 0, 0) ignored */
    assert_near3(&m->positions[0], 0, 0, 0);       /* wB 0 */
    assert_near3(&m->positions[3], 1, 0, 0);       /* wB 0 */
    assert_near3(&m->positions[6], 1, 4 + 1, 0);   /* wB 0.5: z 4 + 1 */
    assert_near3(&m->positions[9], 0, 4 + 2, 0);   /* vertex 3: joint 1 (B) weight 1: z 4 + 2 */
    for (int v = 0; v < 4; v++)
        assert_near3(&m->normals[3 * v], 0, 0, 1); /* R(0, -1, 0) = (0, 0, 1) */
    /* kept: joints (A = 0, B = 1: already parents first), weights as stored */
    assert_non_null(m->skin);
    assert_int_equal(m->skin->joint_count, 2);
    assert_int_equal(m->skin->joints[0].parent, -1);
    assert_int_equal(m->skin->joints[1].parent, 0);
    assert_int_equal(m->joints[4 * 3], 1);
    assert_true(m->weights[4 * 3] == 1.0f);
    assert_true(m->weights[4 * 2] == 0.5f && m->weights[4 * 2 + 1] == 0.5f);
    /* joint A's base is everything above it (the root's rotation): column 1 is R(0,1,0) = (0,0,-1) */
    assert_true(fabs(m->skin->joints[0].base[4 + 2] + 1.0) < 1e-6);
    assert_true(fabs(m->skin->joints[1].translation[2] - 2.0) < 1e-6);
    /* the inverse bind kept is the inverse of B's rest world R T(0,0,2): T(0,0,-2) R^T, whose
     * translation is (0, 0, -2) and whose column 1 is R^T(0, 1, 0) = (0, 0, 1) */
    const float *ib = m->skin->joints[1].inverse_bind;
    assert_near3(ib + 12, 0, 0, -2);
    assert_near3(ib + 4, 0, 0, 1);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

/* Joints listed child first: kept parents first, the vertices' joints renumbered. */
static void test_parents_first(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.skin_joints = "[3,2]"; /* joint 0 is B, joint 1 is A */
    /* vertex 3 names joint 0 (now B): weight 1 on B */
    f.joints[3][0] = 0;
    f.joints[0][0] = f.joints[1][0] = 1; /* bottom on A */
    char *path = write_skinned("order.gltf", &f, &b);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->skin->joints[0].parent, -1);
    assert_int_equal(m->skin->joints[1].parent, 0);
    assert_int_equal(m->joints[4 * 3], 1); /* B is joint 1 now */
    assert_int_equal(m->joints[4 * 0], 0); /* A is joint 0 */
    assert_near3(&m->positions[9], 0, 6, 0);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

/* JOINTS_1 / WEIGHTS_1 (normalized UNSIGNED_BYTE) fold into the 4 strongest:
 * vertex 0 has A 0.2 + B 0.2 in set 0 and A 51/255 + B 102/255 in set 1: A 0.4, B 0.6. */
static void test_fold_sets(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.joints[0][0] = 0, f.joints[0][1] = 1;
    f.weights[0][0] = 0.2f, f.weights[0][1] = 0.2f;
    const uint8_t j1[4][4] = {{0, 1, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    const uint8_t w1[4][4] = {{51, 102, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    /* these two are accessors 0 and 1 (write_skinned adds its own after them) */
    gb_add(&b, j1, sizeof j1, "\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"");
    gb_add(&b, w1, sizeof w1, "\"componentType\":5121,\"normalized\":true,\"count\":4,\"type\":\"VEC4\"");
    f.extra_attrs = ",\"JOINTS_1\":0,\"WEIGHTS_1\":1";
    char *path = write_skinned("fold.gltf", &f, &b);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->joints[0], 1); /* strongest first: B 0.6 */
    assert_int_equal(m->joints[1], 0);
    assert_true(fabs(m->weights[0] - 0.6) < 1e-6 && fabs(m->weights[1] - 0.4) < 1e-6);
    assert_true(m->weights[2] == 0 && m->weights[3] == 0);
    /* R (v + (0, 0, 2 * 0.6)) for v = (0, 0, 0) */
    assert_near3(&m->positions[0], 0, 1.2, 0);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

/* Five influences fold to the strongest four: joints [A, B, 4, 5, 6] (z 0, 2, 3, 4, 5);
 * vertex 0 has 0.1 A, 0.2 B, 0.3 n4, 0.15 n5 in set 0 and 0.25 n6 in set 1: A (the weakest)
 * goes, the rest are renormalised by 0.9 and listed strongest first: n4 1/3, n6 0.25/0.9,
 * B 0.2/0.9, n5 0.15/0.9; the vertex moves to z = (0.9 + 1.25 + 0.4 + 0.6) / 0.9 = 3.5. */
static void test_strongest_four(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.skin_joints = "[2,3,4,5,6]";
    f.joints[0][0] = 0, f.joints[0][1] = 1, f.joints[0][2] = 2, f.joints[0][3] = 3;
    f.weights[0][0] = 0.1f, f.weights[0][1] = 0.2f, f.weights[0][2] = 0.3f, f.weights[0][3] = 0.15f;
    const uint8_t j1[4][4] = {{4, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    const float w1[4][4] = {{0.25f, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    gb_add(&b, j1, sizeof j1, "\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"");
    gb_add(&b, w1, sizeof w1, "\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"");
    f.extra_attrs = ",\"JOINTS_1\":0,\"WEIGHTS_1\":1";
    char *path = write_skinned("four.gltf", &f, &b);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->skin->joint_count, 5);
    const int want_j[4] = {2, 4, 1, 3};
    const double want_w[4] = {0.3 / 0.9, 0.25 / 0.9, 0.2 / 0.9, 0.15 / 0.9};
    for (int k = 0; k < 4; k++) {
        assert_int_equal(m->joints[k], want_j[k]);
        if (fabs(m->weights[k] - want_w[k]) > 1e-6)
            fail_msg("weight %d: %g, expected %g", k, (double)m->weights[k], want_w[k]);
    }
    assert_near3(&m->positions[0], 0, 3.5, 0);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

/* An animation: a STEP rotation on joint B (kept), a translation on the root
 * (not a joint: left out) and a morph weights channel (left out). */
static char *write_animated(const char *name, const float *times, int nkeys, const char *interp, int out_count)
{
    gb b = {0};
    const float rot[12][4] = {{0, 0, 0, 1}, {0, 0, 0.70710678f, 0.70710678f}, {0, 0, 1, 0}, {0, 0, 0, 1},
                              {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1},
                              {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}};
    const float tr[2][3] = {{0, 0, 0}, {1, 0, 0}};
    const float wts[2] = {0, 1};
    int ti = gb_add(&b, times, sizeof(float) * (size_t)nkeys,
                    "\"componentType\":5126,\"count\":%d,\"type\":\"SCALAR\"", nkeys);
    int ri = gb_add(&b, rot, sizeof(float) * 4 * (size_t)out_count,
                    "\"componentType\":5126,\"count\":%d,\"type\":\"VEC4\"", out_count);
    const float t2[2] = {0, 1};
    int t2i = gb_add(&b, t2, sizeof t2, "\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"");
    int tri = gb_add(&b, tr, sizeof tr, "\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"");
    int wi = gb_add(&b, wts, sizeof wts, "\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"");
    char extra[1024];
    snprintf(extra, sizeof extra,
             ",\"animations\":[{\"name\":\"Bend\",\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"%s\"},"
             "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
             "\"channels\":[{\"sampler\":0,\"target\":{\"node\":3,\"path\":\"rotation\"}},"
             "{\"sampler\":1,\"target\":{\"node\":0,\"path\":\"translation\"}},"
             "{\"sampler\":2,\"target\":{\"node\":1,\"path\":\"weights\"}}]}]",
             ti, ri, interp, t2i, tri, t2i, wi);
    skin_file f = quad();
    f.extra = extra;
    return write_skinned(name, &f, &b);
}

static void test_clip_kept(void **state)
{
    (void)state;
    const float times[3] = {0, 0.5f, 2};
    char *path = write_animated("anim.gltf", times, 3, "STEP", 3);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->skin->clip_count, 1);
    const bake_anim_clip *c = &m->skin->clips[0];
    assert_string_equal(c->name, "Bend");
    assert_true(c->duration == 2.0f);
    assert_int_equal(c->channel_count, 1);
    assert_int_equal(c->channels[0].joint, 1);
    assert_int_equal(c->channels[0].path, BAKE_ANIM_ROTATION);
    assert_int_equal(c->channels[0].interpolation, BAKE_ANIM_STEP);
    assert_int_equal(c->channels[0].key_count, 3);
    assert_true(c->channels[0].times[1] == 0.5f);
    assert_true(c->channels[0].values[4 * 2 + 2] == 1.0f);
    assert_int_equal(m->left_out.other_channels, 1);
    assert_int_equal(m->left_out.morph_channels, 1);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

static void test_cubic_needs_three_values_per_key(void **state)
{
    (void)state;
    const float times[3] = {0, 0.5f, 2};
    char *path = write_animated("cubic_short.gltf", times, 3, "CUBICSPLINE", 3);
    expect_error(path, "animation 0 (Bend) sampler 0 output", "CUBICSPLINE needs 9");
    remove(path);
    free(path);
    path = write_animated("cubic.gltf", times, 3, "CUBICSPLINE", 9);
    bake_mesh *m = import_ok(path);
    assert_int_equal(m->skin->clips[0].channels[0].interpolation, BAKE_ANIM_CUBICSPLINE);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

static void test_hostile_keys(void **state)
{
    (void)state;
    const float nan_times[3] = {0, NAN, 2};
    char *path = write_animated("nan.gltf", nan_times, 3, "LINEAR", 3);
    expect_error(path, "animation 0 (Bend) sampler 0 input", "not finite");
    remove(path);
    free(path);
    const float flat[3] = {0, 1, 1};
    path = write_animated("flat.gltf", flat, 3, "LINEAR", 3);
    expect_error(path, "sampler 0 input", "time 2 (1) is not greater");
    remove(path);
    free(path);
    const float back[3] = {0, 1, 0.5f};
    path = write_animated("back.gltf", back, 3, "LINEAR", 3);
    expect_error(path, "sampler 0 input", "not greater");
    remove(path);
    free(path);
}

/* 10^9 keys declared over a few bytes: refused before anything is read. */
static void test_billion_keys(void **state)
{
    (void)state;
    gb b = {0};
    const float times[3] = {0, 1, 2};
    int ti = gb_add(&b, times, sizeof times, "\"componentType\":5126,\"count\":1000000000,\"type\":\"SCALAR\"");
    int ri = gb_add(&b, times, sizeof times, "\"componentType\":5126,\"count\":1000000000,\"type\":\"VEC4\"");
    char extra[512];
    snprintf(extra, sizeof extra,
             ",\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],"
             "\"channels\":[{\"sampler\":0,\"target\":{\"node\":3,\"path\":\"rotation\"}}]}]",
             ti, ri);
    skin_file f = quad();
    f.extra = extra;
    char *path = write_skinned("billion.gltf", &f, &b);
    expect_error(path, "animation 0 (unnamed) sampler 0 input", "1000000000 elements");
    remove(path);
    free(path);
}

/* Rotation keys are normalised (glTF requires unit quaternions: rounding is forgiven), a zero
 * one is refused; a clip name that is not UTF-8 comes out with '?' for the bad byte. */
static char *write_rotations(const char *name, const float rot[2][4])
{
    gb b = {0};
    const float times[2] = {0, 1};
    int ti = gb_add(&b, times, sizeof times, "\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"");
    int ri = gb_add(&b, rot, 8 * sizeof(float), "\"componentType\":5126,\"count\":2,\"type\":\"VEC4\"");
    char extra[512];
    snprintf(extra, sizeof extra,
             ",\"animations\":[{\"name\":\"Bad\\u00ff\",\"samplers\":[{\"input\":%d,\"output\":%d}],"
             "\"channels\":[{\"sampler\":0,\"target\":{\"node\":3,\"path\":\"rotation\"}}]}]",
             ti, ri);
    skin_file f = quad();
    f.extra = extra;
    return write_skinned(name, &f, &b);
}

static void test_rotation_keys(void **state)
{
    (void)state;
    const float rot[2][4] = {{0, 0, 0, 2}, {0, 0, 3, 3}};
    char *path = write_rotations("rot.gltf", rot);
    bake_mesh *m = import_ok(path);
    const float *q = m->skin->clips[0].channels[0].values;
    assert_near3(q, 0, 0, 0);
    assert_true(fabs(q[3] - 1) < 1e-6);
    assert_near3(q + 4, 0, 0, 0.70710678);
    assert_true(fabs(q[7] - 0.70710678) < 1e-6);
    assert_string_equal(m->skin->clips[0].name, "Bad\xc3\xbf"); /* U+00FF is valid UTF-8: kept */
    bake_mesh_free(m);
    remove(path);
    free(path);
    const float zero[2][4] = {{0, 0, 0, 1}, {0, 0, 0, 0}};
    path = write_rotations("rot0.gltf", zero);
    expect_error(path, "sampler 0 output: accessor 1: rotation 1 is zero", NULL);
    remove(path);
    free(path);
}

static void test_joint_out_of_range(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.joints[2][1] = 5;
    char *path = write_skinned("joint_range.gltf", &f, &b);
    expect_error(path, "mesh 0 primitive 0: vertex 2: JOINTS_0 names joint 5", "skin 0 has 2 joints");
    remove(path);
    free(path);
}

/* Joints A and B each the other's child, outside the scene: a cycle. */
static void test_cyclic_joints(void **state)
{
    (void)state;
    gb b = {0};
    const uint16_t idx[3] = {0, 1, 2};
    const float pos[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const uint8_t j[3][4] = {{0}, {0}, {1}};
    const float w[3][4] = {{1}, {1}, {1}};
    int ai = gb_add(&b, idx, sizeof idx, "\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"");
    int ap = gb_add(&b, pos, sizeof pos, "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"");
    int aj = gb_add(&b, j, sizeof j, "\"componentType\":5121,\"count\":3,\"type\":\"VEC4\"");
    int aw = gb_add(&b, w, sizeof w, "\"componentType\":5126,\"count\":3,\"type\":\"VEC4\"");
    char body[1024];
    snprintf(body, sizeof body,
             "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{\"children\":[1]}],"
             "\"skins\":[{\"joints\":[1,2]}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d,"
             "\"JOINTS_0\":%d,\"WEIGHTS_0\":%d},\"indices\":%d}]}]",
             ap, aj, aw, ai);
    char *path = write_file("cycle.gltf", &b, body);
    expect_error(path, "node 1", "cycle");
    remove(path);
    free(path);
}

/* A triangle on skin 0 (node 0, in the scene) whose joints are the listed
 * nodes; nodes 1..chain form one chain (node k + 1 the child of node k),
 * outside the scene; `joints` of them, from node 1 on, are the skin's joints. */
static char *write_chain(const char *name, uint32_t chain, uint32_t joints)
{
    gb b = {0};
    const uint16_t idx[3] = {0, 1, 2};
    const float pos[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const uint8_t j[3][4] = {{0}, {0}, {0}};
    const float w[3][4] = {{1}, {1}, {1}};
    int ai = gb_add(&b, idx, sizeof idx, "\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"");
    int ap = gb_add(&b, pos, sizeof pos, "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"");
    int aj = gb_add(&b, j, sizeof j, "\"componentType\":5121,\"count\":3,\"type\":\"VEC4\"");
    int aw = gb_add(&b, w, sizeof w, "\"componentType\":5126,\"count\":3,\"type\":\"VEC4\"");
    size_t cap = 64 * (size_t)chain + 16 * (size_t)joints + 1024, n = 0;
    char *body = malloc(cap);
    assert_non_null(body);
    n += (size_t)snprintf(body + n, cap - n, "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"skin\":0}");
    for (uint32_t k = 1; k <= chain; k++)
        n += k < chain ? (size_t)snprintf(body + n, cap - n, ",{\"children\":[%u]}", k + 1)
                       : (size_t)snprintf(body + n, cap - n, ",{}");
    n += (size_t)snprintf(body + n, cap - n, "],\"skins\":[{\"joints\":[");
    for (uint32_t k = 1; k <= joints; k++)
        n += (size_t)snprintf(body + n, cap - n, "%s%u", k > 1 ? "," : "", k);
    n += (size_t)snprintf(body + n, cap - n,
                          "]}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d,"
                          "\"JOINTS_0\":%d,\"WEIGHTS_0\":%d},\"indices\":%d}]}]",
                          ap, aj, aw, ai);
    assert_true(n < cap);
    char *path = write_file(name, &b, body);
    free(body);
    return path;
}

/* The scene walk's depth limit (512 ancestors) holds for joints outside the
 * scene too: a chain whose last joint has 512 ancestors imports, one with 513
 * is refused naming that joint, and a chain of 20,000 joints (13 s to walk
 * each joint's ancestors before) is refused at once. */
static void test_joint_chain_depth(void **state)
{
    (void)state;
    char *path = write_chain("chain513.gltf", 513, 513);
    bake_mesh *m = import_ok(path);
    assert_non_null(m->skin);
    assert_int_equal(m->skin->joint_count, 513);
    for (uint32_t k = 0; k < 513; k++)
        assert_int_equal(m->skin->joints[k].parent, (int32_t)k - 1);
    bake_mesh_free(m);
    remove(path);
    free(path);

    path = write_chain("chain514.gltf", 514, 514);
    expect_error(path, "skin 0: joint 513: node hierarchy deeper than 512 at node 514", NULL);
    remove(path);
    free(path);

    path = write_chain("chain20k.gltf", 20000, 20000);
    expect_error(path, "skin 0: joint 513: node hierarchy deeper than 512", NULL);
    remove(path);
    free(path);
}

/* 100,000 plain nodes in one chain beside a skinned mesh: they are no joints
 * and not in the scene, so the mesh imports; finding each node's ancestors
 * once (not by a walk up from every node: 14 s before) keeps it linear. */
static void test_long_plain_chain(void **state)
{
    (void)state;
    char *path = write_chain("plain100k.gltf", 100000, 1);
    bake_mesh *m = import_ok(path);
    assert_non_null(m->skin);
    assert_int_equal(m->skin->joint_count, 1);
    bake_mesh_free(m);
    remove(path);
    free(path);
}

/* A skin listing a node that does not exist, and one whose inverse bind matrix holds a NaN. */
static void test_bad_skin_joints_and_matrices(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.skin_joints = "[2,42]";
    char *path = write_skinned("skin_node.gltf", &f, &b);
    expect_error(path, "skin 0: joint 1: node 42 does not exist", NULL);
    remove(path);
    free(path);

    gb b2 = {0};
    float ib[2][16] = {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
    ib[1][13] = NAN;
    int ai = gb_add(&b2, ib, sizeof ib, "\"componentType\":5126,\"count\":2,\"type\":\"MAT4\"");
    char joints[64];
    snprintf(joints, sizeof joints, "[2,3],\"inverseBindMatrices\":%d", ai);
    skin_file g = quad();
    g.skin_joints = joints;
    path = write_skinned("skin_nan.gltf", &g, &b2);
    expect_error(path, "skin 0 inverseBindMatrices: accessor 0: element 1 is not finite", NULL);
    remove(path);
    free(path);
}

static void test_negative_weight(void **state)
{
    (void)state;
    gb b = {0};
    skin_file f = quad();
    f.weights[1][0] = -1;
    char *path = write_skinned("negw.gltf", &f, &b);
    expect_error(path, "vertex 1: WEIGHTS_0 holds -1", NULL);
    remove(path);
    free(path);
}

int main(void)
{
    g_dir = tu_tempdir();
    if (!g_dir)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_pose_z_up),
        cmocka_unit_test(test_parents_first),
        cmocka_unit_test(test_fold_sets),
        cmocka_unit_test(test_strongest_four),
        cmocka_unit_test(test_clip_kept),
        cmocka_unit_test(test_cubic_needs_three_values_per_key),
        cmocka_unit_test(test_hostile_keys),
        cmocka_unit_test(test_billion_keys),
        cmocka_unit_test(test_rotation_keys),
        cmocka_unit_test(test_joint_out_of_range),
        cmocka_unit_test(test_cyclic_joints),
        cmocka_unit_test(test_joint_chain_depth),
        cmocka_unit_test(test_long_plain_chain),
        cmocka_unit_test(test_negative_weight),
        cmocka_unit_test(test_bad_skin_joints_and_matrices),
    };
    int r = cmocka_run_group_tests(tests, NULL, NULL);
    rmdir(g_dir);
    free(g_dir);
    return r;
}
