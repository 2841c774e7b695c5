/* gen_torus.c — a UV torus as a binary glTF (.glb), written without libbake.
 *
 *   gen_torus [--triangles N] [-o FILE]     (defaults: 1000000, torus.glb)
 *
 * A mesh the project's own generators and exporter did not make, for the
 * benchmarks: POSITION, NORMAL, TEXCOORD_0 (float32), u32 indices, one
 * primitive of about N triangles (exactly 2 x segments x rings). Like an
 * exporter's output, the vertices along the u = 1 and v = 1 seams are copies of
 * the ones at u = 0 and v = 0 (same position and normal, other UV), so the seams
 * are open in UV space and closed in position. Major radius 1, minor radius 0.3,
 * Y up, counter-clockwise seen from outside. The GLB writer is the minimum the
 * glTF 2.0 specification asks for: a JSON chunk and a BIN chunk, each padded to 4
 * bytes, POSITION with min/max.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAJOR_R 1.0
#define MINOR_R 0.3
#define PI 3.14159265358979323846

static int put_u32(FILE *f, uint32_t v)
{
    unsigned char b[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                          (unsigned char)(v >> 24)};
    return fwrite(b, 1, 4, f) == 4;
}

static int usage(void)
{
    fprintf(stderr, "usage: gen_torus [--triangles N] [-o FILE]\n");
    return 2;
}

int main(int argc, char **argv)
{
    unsigned long long want = 1000000;
    const char *path = "torus.glb";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--triangles") == 0 && i + 1 < argc) {
            char *end;
            want = strtoull(argv[++i], &end, 10);
            if (*end || want < 8 || want > 100000000ull) {
                fprintf(stderr, "gen_torus: --triangles %s: want 8 to 100000000\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
            path = argv[++i];
        } else {
            return usage();
        }
    }
    /* 2 x S x Q triangles with S (around the major circle) = 2 Q */
    uint32_t rings = (uint32_t)llround(sqrt((double)want / 4.0));
    if (rings < 2)
        rings = 2;
    uint32_t segs = (uint32_t)llround((double)want / (2.0 * rings));
    if (segs < 3)
        segs = 3;
    const uint32_t V = (segs + 1) * (rings + 1), T = 2 * segs * rings;
    float *pos = malloc((size_t)V * 12), *nrm = malloc((size_t)V * 12), *uv = malloc((size_t)V * 8);
    uint32_t *idx = malloc((size_t)T * 12);
    if (!pos || !nrm || !uv || !idx) {
        fprintf(stderr, "gen_torus: out of memory (%u vertices)\n", V);
        return 1;
    }
    for (uint32_t i = 0; i <= segs; i++) {
        /* the seam's copies take the angle 0 again, so they match bit for bit */
        double th = i == segs ? 0.0 : 2.0 * PI * i / segs;
        for (uint32_t j = 0; j <= rings; j++) {
            double ph = j == rings ? 0.0 : 2.0 * PI * j / rings;
            size_t v = (size_t)i * (rings + 1) + j;
            double ct = cos(th), st = sin(th), cp = cos(ph), sp = sin(ph);
            pos[3 * v + 0] = (float)((MAJOR_R + MINOR_R * cp) * ct);
            pos[3 * v + 1] = (float)(MINOR_R * sp);
            pos[3 * v + 2] = (float)((MAJOR_R + MINOR_R * cp) * st);
            nrm[3 * v + 0] = (float)(cp * ct);
            nrm[3 * v + 1] = (float)sp;
            nrm[3 * v + 2] = (float)(cp * st);
            uv[2 * v + 0] = (float)i / (float)segs;
            uv[2 * v + 1] = (float)j / (float)rings;
        }
    }
    /* (i,j) (i,j+1) (i+1,j): d/dphi x d/dtheta points along the outward normal */
    size_t k = 0;
    for (uint32_t i = 0; i < segs; i++)
        for (uint32_t j = 0; j < rings; j++) {
            uint32_t a = i * (rings + 1) + j, b = a + 1, c = a + rings + 1, d = c + 1;
            idx[k++] = a, idx[k++] = b, idx[k++] = c;
            idx[k++] = c, idx[k++] = b, idx[k++] = d;
        }
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t v = 0; v < V; v++)
        for (size_t a = 0; a < 3; a++) {
            lo[a] = fminf(lo[a], pos[3 * v + a]);
            hi[a] = fmaxf(hi[a], pos[3 * v + a]);
        }

    const uint64_t npos = (uint64_t)V * 12, nuv = (uint64_t)V * 8, nidx = (uint64_t)T * 12;
    const uint64_t bin = 2 * npos + nuv + nidx; /* each view a multiple of 4 bytes */
    char json[4096];
    int n = snprintf(json, sizeof json,
        "{\"asset\":{\"version\":\"2.0\",\"generator\":\"furbake tools/bench/gen_torus\"},"
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"name\":\"Torus\"}],"
        "\"meshes\":[{\"name\":\"Torus\",\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
        "\"TEXCOORD_0\":2},\"indices\":3,\"mode\":4}]}],"
        "\"accessors\":["
        "{\"bufferView\":0,\"componentType\":5126,\"count\":%u,\"type\":\"VEC3\","
        "\"min\":[%.9g,%.9g,%.9g],\"max\":[%.9g,%.9g,%.9g]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":%u,\"type\":\"VEC3\"},"
        "{\"bufferView\":2,\"componentType\":5126,\"count\":%u,\"type\":\"VEC2\"},"
        "{\"bufferView\":3,\"componentType\":5125,\"count\":%llu,\"type\":\"SCALAR\"}],"
        "\"bufferViews\":["
        "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":%llu,\"target\":34962},"
        "{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":34962},"
        "{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":34962},"
        "{\"buffer\":0,\"byteOffset\":%llu,\"byteLength\":%llu,\"target\":34963}],"
        "\"buffers\":[{\"byteLength\":%llu}]}",
        V, (double)lo[0], (double)lo[1], (double)lo[2], (double)hi[0], (double)hi[1], (double)hi[2],
        V, V, 3ull * T, (unsigned long long)npos, (unsigned long long)npos, (unsigned long long)npos,
        (unsigned long long)(2 * npos), (unsigned long long)nuv, (unsigned long long)(2 * npos + nuv),
        (unsigned long long)nidx, (unsigned long long)bin);
    if (n < 0 || (size_t)n >= sizeof json - 4) {
        fprintf(stderr, "gen_torus: JSON too long\n");
        return 1;
    }
    while (n % 4)
        json[n++] = ' '; /* the JSON chunk is padded with spaces */
    const uint64_t total = 12 + 8 + (uint64_t)n + 8 + bin;
    if (total > UINT32_MAX) {
        fprintf(stderr, "gen_torus: %llu bytes: too large for a GLB\n", (unsigned long long)total);
        return 1;
    }
    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        return 1;
    }
    /* floats and u32 are written in the machine's order: glTF is little-endian, so is x86 */
    int ok = put_u32(f, 0x46546C67u) && put_u32(f, 2) && put_u32(f, (uint32_t)total) &&
             put_u32(f, (uint32_t)n) && put_u32(f, 0x4E4F534Au) && fwrite(json, 1, (size_t)n, f) == (size_t)n &&
             put_u32(f, (uint32_t)bin) && put_u32(f, 0x004E4942u) &&
             fwrite(pos, 1, npos, f) == npos && fwrite(nrm, 1, npos, f) == npos &&
             fwrite(uv, 1, nuv, f) == nuv && fwrite(idx, 1, nidx, f) == nidx;
    ok = (fclose(f) == 0) && ok;
    free(pos), free(nrm), free(uv), free(idx);
    if (!ok) {
        fprintf(stderr, "gen_torus: writing %s failed\n", path);
        return 1;
    }
    printf("gen_torus: %s: %u x %u, %u triangles, %u vertices, %llu bytes\n", path, segs, rings, T, V,
           (unsigned long long)total);
    return 0;
}
