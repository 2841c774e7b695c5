/* bench_clip.c — the runtime's clip sampler (furrt/clip.h) on a skin of 100 joints.
 *
 * The asset is made the way a user's would be: a skinned, animated glTF (written
 * here: a quad on a chain of 100 joints, one clip animating every joint's
 * translation, rotation and scale, LINEAR, 30 keys each: 300 channels) baked by
 * libbake into a .fur and opened by the formats reader. One row (bench_util.h):
 * furrt_clip_skinning (local TRS, world matrices, skinning matrices) at times spread
 * over the clip, the median of 15 batches of 2000 samples, against the 20 us target.
 * Usage: bench_clip [DIR] (scratch files go there; default out/bench)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bake/bake.h"
#include "fur/fur.h"
#include "furrt/clip.h"

#include "bench_util.h"

#define JOINTS 100
#define KEYS 30
#define BATCHES 15
#define SAMPLES 2000
#define TARGET_US 20.0

/* Appends to a growing text buffer. */
typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void put(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0)
            exit(1);
        if (t->s && t->n + (size_t)k < t->cap) {
            t->n += (size_t)k;
            return;
        }
        t->cap = t->cap ? 2 * t->cap + (size_t)k : 1 << 16;
        t->s = realloc(t->s, t->cap);
        if (!t->s)
            exit(1);
    }
}

/* The binary buffer: appended float/byte arrays, 4-byte aligned; each becomes a bufferView. */
typedef struct bin {
    unsigned char *b;
    size_t n, cap;
} bin;

static size_t add(bin *b, const void *p, size_t size)
{
    if (b->n + size + 4 > b->cap) {
        b->cap = 2 * (b->n + size + 4);
        b->b = realloc(b->b, b->cap);
        if (!b->b)
            exit(1);
    }
    while (b->n % 4)
        b->b[b->n++] = 0;
    memcpy(b->b + b->n, p, size);
    size_t at = b->n;
    b->n += size;
    return at;
}

/* The glTF being written: its buffer, bufferViews and accessors (one view per accessor). */
typedef struct doc {
    bin buf;
    text views, accs;
    int count;
} doc;

/* Appends bytes as a bufferView and an accessor over it (members: the accessor's
 * other members); returns the accessor's index. */
static int view_acc(doc *d, const void *p, size_t size, const char *members)
{
    size_t at = add(&d->buf, p, size);
    put(&d->views, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", d->count ? "," : "", at, size);
    put(&d->accs, "%s{\"bufferView\":%d,%s}", d->count ? "," : "", d->count, members);
    return d->count++;
}

/* Writes DIR/clip100.gltf and DIR/clip100.bin; returns the .gltf path (static). */
static const char *write_gltf(const char *dir)
{
    static char path[4096];
    doc d = {0};
    text json = {0};
    char m[256];
    /* A unit quad in the XY plane, UVs filling [0,1], all on joint 0: accessors 0..4. */
    const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const unsigned short joints[16] = {0};
    const float weights[16] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const unsigned short idx[6] = {0, 1, 2, 0, 2, 3};
    view_acc(&d, pos, sizeof pos, "\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]");
    view_acc(&d, uv, sizeof uv, "\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"");
    view_acc(&d, joints, sizeof joints, "\"componentType\":5123,\"count\":4,\"type\":\"VEC4\"");
    view_acc(&d, weights, sizeof weights, "\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"");
    view_acc(&d, idx, sizeof idx, "\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"");
    /* Accessor 5: identity inverse binds. Then the key times, then per joint T, R, S keys
     * (smooth, different per joint and key). */
    float *ibm = calloc(16 * JOINTS, sizeof *ibm);
    if (!ibm)
        return NULL;
    for (int j = 0; j < JOINTS; j++)
        for (int k = 0; k < 4; k++)
            ibm[16 * j + 5 * k] = 1;
    snprintf(m, sizeof m, "\"componentType\":5126,\"count\":%d,\"type\":\"MAT4\"", JOINTS);
    view_acc(&d, ibm, 16 * JOINTS * sizeof *ibm, m);
    free(ibm);
    float times[KEYS];
    for (int k = 0; k < KEYS; k++)
        times[k] = (float)k / 30.0f;
    snprintf(m, sizeof m, "\"componentType\":5126,\"count\":%d,\"type\":\"SCALAR\",\"min\":[0],\"max\":[%.9g]",
             KEYS, (double)times[KEYS - 1]);
    const int time_acc = view_acc(&d, times, sizeof times, m);
    const int first_out = d.count;
    for (int j = 0; j < JOINTS; j++) {
        float t[3 * KEYS], r[4 * KEYS], s[3 * KEYS];
        for (int k = 0; k < KEYS; k++) {
            double a = 0.1 * k + 0.01 * j;
            t[3 * k] = (float)(0.01 * sin(a));
            t[3 * k + 1] = 0.05f;
            t[3 * k + 2] = (float)(0.01 * cos(a));
            double half = 0.5 * 0.2 * sin(a);
            r[4 * k] = 0;
            r[4 * k + 1] = 0;
            r[4 * k + 2] = (float)sin(half);
            r[4 * k + 3] = (float)cos(half);
            s[3 * k] = s[3 * k + 1] = s[3 * k + 2] = (float)(1.0 + 0.01 * sin(a));
        }
        snprintf(m, sizeof m, "\"componentType\":5126,\"count\":%d,\"type\":\"VEC3\"", KEYS);
        view_acc(&d, t, sizeof t, m);
        snprintf(m, sizeof m, "\"componentType\":5126,\"count\":%d,\"type\":\"VEC4\"", KEYS);
        view_acc(&d, r, sizeof r, m);
        snprintf(m, sizeof m, "\"componentType\":5126,\"count\":%d,\"type\":\"VEC3\"", KEYS);
        view_acc(&d, s, sizeof s, m);
    }
    /* Nodes: 0 the mesh; 1..JOINTS a chain of joints, each the child of the one before. */
    put(&json, "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],\"nodes\":[");
    put(&json, "{\"mesh\":0,\"skin\":0}");
    for (int j = 0; j < JOINTS; j++) {
        put(&json, ",{\"name\":\"j%d\",\"translation\":[0,0.05,0]", j);
        if (j + 1 < JOINTS)
            put(&json, ",\"children\":[%d]", j + 2);
        put(&json, "}");
    }
    put(&json, "],\"skins\":[{\"inverseBindMatrices\":5,\"joints\":[");
    for (int j = 0; j < JOINTS; j++)
        put(&json, "%s%d", j ? "," : "", j + 1);
    put(&json, "]}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TEXCOORD_0\":1,"
               "\"JOINTS_0\":2,\"WEIGHTS_0\":3},\"indices\":4}]}],");
    put(&json, "\"animations\":[{\"name\":\"wave\",\"samplers\":[");
    for (int c = 0; c < 3 * JOINTS; c++)
        put(&json, "%s{\"input\":%d,\"output\":%d,\"interpolation\":\"LINEAR\"}", c ? "," : "", time_acc,
            first_out + c);
    put(&json, "],\"channels\":[");
    static const char *const paths[3] = {"translation", "rotation", "scale"};
    for (int c = 0; c < 3 * JOINTS; c++)
        put(&json, "%s{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"%s\"}}", c ? "," : "", c, c / 3 + 1,
            paths[c % 3]);
    put(&json, "]}],\"bufferViews\":[%s],\"accessors\":[%s],", d.views.s, d.accs.s);
    put(&json, "\"buffers\":[{\"byteLength\":%zu,\"uri\":\"clip100.bin\"}]}", d.buf.n);
    char binpath[4096];
    snprintf(binpath, sizeof binpath, "%s/clip100.bin", dir);
    snprintf(path, sizeof path, "%s/clip100.gltf", dir);
    FILE *f = fopen(binpath, "wb");
    int ok = f && fwrite(d.buf.b, 1, d.buf.n, f) == d.buf.n;
    ok = f && fclose(f) == 0 && ok;
    f = ok ? fopen(path, "wb") : NULL;
    ok = f && fwrite(json.s, 1, json.n, f) == json.n;
    ok = f && fclose(f) == 0 && ok;
    free(d.views.s);
    free(d.accs.s);
    free(json.s);
    free(d.buf.b);
    return ok ? path : NULL;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "out/bench";
    mkdir(dir, 0777);
    const char *gltf = write_gltf(dir);
    if (!gltf) {
        fprintf(stderr, "bench_clip: cannot write the glTF into %s\n", dir);
        return 1;
    }
    char fur[4096];
    snprintf(fur, sizeof fur, "%s/clip100.fur", dir);
    bake_mesh *mesh = NULL;
    bake_error err = {0};
    bake_desc d = {0};
    d.hair.size = 64;
    d.force = 1; /* a lone quad has open borders; the clips are what is measured */
    if (bake_import(gltf, NULL, &mesh, &err) != BAKE_OK || bake_asset(mesh, &d, fur, NULL, NULL, &err) != BAKE_OK) {
        fprintf(stderr, "bench_clip: %s\n", err.message);
        bake_mesh_free(mesh);
        return 1;
    }
    bake_mesh_free(mesh);
    fur_asset *a = NULL;
    fur_error ferr = {0};
    if (fur_open_file(fur, &a, &ferr) != FUR_OK) {
        fprintf(stderr, "bench_clip: %s\n", ferr.message);
        return 1;
    }
    const fur_view *v = fur_asset_view(a);
    if (v->joint_count != JOINTS || v->clip_count != 1 || v->clips[0].channel_count != 3 * JOINTS) {
        fprintf(stderr, "bench_clip: the asset has %u joints, %u clips (expected %d and 1 of %d channels)\n",
                v->joint_count, v->clip_count, JOINTS, 3 * JOINTS);
        fur_close(a);
        return 1;
    }
    furrt_trs *local = malloc(JOINTS * sizeof *local);
    float *world = malloc(16 * JOINTS * sizeof *world), *skin = malloc(16 * JOINTS * sizeof *skin);
    const float duration = v->clips[0].duration;
    double t[BATCHES], check = 0;
    for (int b = 0; b < BATCHES; b++) {
        double t0 = bench_now();
        for (int i = 0; i < SAMPLES; i++) {
            float time = duration * (float)((i * 7919) % SAMPLES) / SAMPLES;
            if (furrt_clip_skinning(v, 0, time, FURRT_CLIP_LOOP, local, world, skin) != FURRT_CLIP_OK) {
                fprintf(stderr, "bench_clip: sampling failed\n");
                return 1;
            }
            check += skin[16 * (JOINTS - 1) + 13];
        }
        t[b] = (bench_now() - t0) / SAMPLES * 1e6;
    }
    fprintf(stderr, "bench_clip: %d joints, %d channels of %d keys; checksum %g\n", JOINTS, 3 * JOINTS, KEYS,
            check);
    bench_row_runs("clip sampling: 100 joints, 300 channels (furrt_clip_skinning)", t, BATCHES, 1, "us", NULL,
                   NULL, 0, BENCH_AT_MOST, TARGET_US);
    free(local);
    free(world);
    free(skin);
    fur_close(a);
    return 0;
}
