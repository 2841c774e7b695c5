/* test_cli_skin.c — `furbake bake` of skinned glTF files made here, and `furbake
 * info` (the formats reader) on what it wrote: the bake refuses (exit 1, naming
 * the node) a skeleton whose joint matrices do not fit the asset's 32-bit
 * floats, and what it does write, the reader takes. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <cmocka.h>

#include "testutil.h"

static const char *furbake_exe;
static const char *work;

static int run(const char *args)
{
    char cmd[8192];
    if (snprintf(cmd, sizeof cmd, "'%s' %s 2>%s/stderr.txt", furbake_exe, args, work) >= (int)sizeof cmd)
        return -1;
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *last_stderr(void)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    char *t = (char *)test_slurp(path, NULL);
    assert_non_null(t);
    return t;
}

/* A unit quad (z = 0, normal +z, UVs [0,1]^2) whose vertices all follow joint
 * 0 (node 1, the root joint "A"), so the vertices stay where they are whatever
 * the other joints' transforms. nodes: JSON of nodes 1.. (node 0 is the mesh);
 * joints: the skin's joint list. Writes NAME.gltf and NAME.bin under work. */
typedef struct quad_bin {
    float pos[4][3], nrm[4][3], uv[4][2];
    uint8_t jnt[4][4];
    float wgt[4][4];
    uint16_t idx[6];
    uint16_t pad;
} quad_bin;

static void write_gltf(const char *name, const char *nodes, const char *joints)
{
    quad_bin b = {
        {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
        {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}},
        {{0, 0}, {1, 0}, {1, 1}, {0, 1}},
        {{0}, {0}, {0}, {0}},
        {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}},
        {0, 1, 2, 0, 2, 3},
        0,
    };
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.bin", work, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(&b, sizeof b, 1, f), 1);
    assert_int_equal(fclose(f), 0);
    const size_t o_nrm = offsetof(quad_bin, nrm), o_uv = offsetof(quad_bin, uv),
                 o_j = offsetof(quad_bin, jnt), o_w = offsetof(quad_bin, wgt),
                 o_i = offsetof(quad_bin, idx);
    snprintf(path, sizeof path, "%s/%s.gltf", work, name);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
            "\"nodes\":[{\"mesh\":0,\"skin\":0},%s],\"skins\":[{\"joints\":%s}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
            "\"TEXCOORD_0\":2,\"JOINTS_0\":3,\"WEIGHTS_0\":4},\"indices\":5}]}],"
            "\"buffers\":[{\"uri\":\"%s.bin\",\"byteLength\":%zu}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":32},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":16},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":64},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":12}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[1,1,0]},"
            "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":2,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
            "{\"bufferView\":3,\"componentType\":5121,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":4,\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":5,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}]}",
            nodes, joints, name, sizeof b, o_nrm, o_uv, o_j, o_w, o_i);
    assert_int_equal(fclose(f), 0);
}

/* Bakes NAME.gltf; returns the exit status. */
static int bake(const char *name)
{
    char args[4096];
    snprintf(args, sizeof args, "bake %s/%s.gltf -o %s/%s.fur --hair-size 256", work, name, work, name);
    return run(args);
}

static void expect_refused(const char *name, const char *what)
{
    assert_int_equal(bake(name), 1);
    char *err = last_stderr();
    if (!strstr(err, what) || !strstr(err, "32-bit floats"))
        fail_msg("%s: stderr should name '%s': %s", name, what, err);
    free(err);
    char path[1024];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s.fur", work, name);
    assert_int_not_equal(stat(path, &st), 0); /* nothing written */
}

/* Joint B (node 4) under two plain nodes (2, 3) scaled by s each below joint
 * A (node 1): B's base matrix (FORMAT.md "SKIN": the nodes between a joint and
 * its parent joint) scales by s^2, and B's inverse bind by 1/s^2. */
static void write_between(const char *name, const char *s)
{
    char nodes[1024];
    snprintf(nodes, sizeof nodes,
             "{\"name\":\"A\",\"children\":[2]},{\"scale\":[%s,%s,%s],\"children\":[3]},"
             "{\"scale\":[%s,%s,%s],\"children\":[4]},{\"name\":\"B\",\"translation\":[0,1,0]}",
             s, s, s, s, s, s);
    write_gltf(name, nodes, "[1,4]");
}

/* 1e30 twice: 1e60 overflows a float (FLT_MAX ~3.4e38), and the product
 * leaves the range at node 2 (1e30 at node 3 alone fits); 1e18 twice
 * (1e36, and 1e-36 above FLT_MIN ~1.2e-38) fits, and the reader takes it. */
static void test_scale_between_joints(void **state)
{
    (void)state;
    write_between("big", "1e30");
    expect_refused("big", "joint 1 (node 4): its base");
    char *err = last_stderr();
    assert_non_null(strstr(err, "at node 2"));
    free(err);

    write_between("fits", "1e18");
    assert_int_equal(bake("fits"), 0);
    char args[2048];
    snprintf(args, sizeof args, "info %s/fits.fur", work);
    assert_int_equal(run(args), 0);
}

/* A plain root (node 1) scaled 1e-40 (a float subnormal) above the only
 * joint (node 2): the joint's base matrix underflows, and its inverse bind
 * (1e40) would overflow. Then the same with 1e-20 twice (node 1, node 3). */
static void test_tiny_chain_scale(void **state)
{
    (void)state;
    write_gltf("tiny", "{\"scale\":[1e-40,1e-40,1e-40],\"children\":[2]},{\"name\":\"A\"}", "[2]");
    expect_refused("tiny", "joint 0 (node 2): its base");
    char *err = last_stderr();
    assert_non_null(strstr(err, "at node 1"));
    free(err);

    write_gltf("tiny2",
               "{\"scale\":[1e-20,1e-20,1e-20],\"children\":[3]},{\"name\":\"A\"},"
               "{\"scale\":[1e-20,1e-20,1e-20],\"children\":[2]}",
               "[2]");
    expect_refused("tiny2", "joint 0 (node 2): its base");

    /* the joint itself scaled 1e-20 twice over (node 1 and joint node 2):
     * its base (node 1 alone, 1e-20) fits; its inverse bind (1e40) does not */
    write_gltf("tiny3", "{\"scale\":[1e-20,1e-20,1e-20],\"children\":[2]},{\"name\":\"A\",\"scale\":[1e-20,1e-20,1e-20]}",
               "[2]");
    expect_refused("tiny3", "joint 0 (node 2): its inverse bind");
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s FURBAKE WORKDIR\n", argv[0]);
        return 2;
    }
    furbake_exe = argv[1];
    work = argv[2];
    mkdir(work, 0755);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scale_between_joints),
        cmocka_unit_test(test_tiny_chain_scale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
