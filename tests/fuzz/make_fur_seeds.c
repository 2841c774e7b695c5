/* make_fur_seeds.c — writes seed inputs for the .fur reader's fuzzer:
 * the valid sample asset, and variants with an unknown optional chunk, no META,
 * and a skin with an animation clip (VJNT, VWGT, SKIN, ANIM); a groom (GROM, GSHP); and assets that
 * break one promise of FORMAT.md each with valid checksums (a NaN position, a zero normal, a tangent
 * w of 0, an infinite fur UV, hair_length 0, bounds wider than VPOS), which the reader
 * refuses, so mutations start next to those checks. */
#include <math.h>
#include <stdio.h>

#include "fur_sample.h"

static fur_result add_optional(fur_writer *w, void *user)
{
    (void)user;
    return fur_writer_add(w, FUR_FOURCC('X', 'T', 'R', 'A'), 0, "extra", 5, NULL);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: make_fur_seeds DIR\n");
        return 2;
    }
    char p[4096];
    fur_sample s;
    fur_sample_init(&s);
    int bad = 0;
    snprintf(p, sizeof p, "%s/sample.fur", argv[1]);
    bad |= fur_sample_write(&s, p, 0, NULL, NULL) != FUR_OK;
    snprintf(p, sizeof p, "%s/sample-extra.fur", argv[1]);
    bad |= fur_sample_write(&s, p, 0, add_optional, NULL) != FUR_OK;
    snprintf(p, sizeof p, "%s/sample-nometa.fur", argv[1]);
    bad |= fur_sample_write(&s, p, FUR_CHUNK_META, NULL, NULL) != FUR_OK;
    static const char *const broken[] = {"nan-position", "zero-normal", "tangent-w0", "inf-fur-uv",
                                         "zero-hair-length", "wide-bounds"};
    for (int i = 0; i < 6; i++) {
        fur_sample b;
        fur_sample_init(&b);
        switch (i) {
        case 0: b.positions[4] = NAN; break;
        case 1: b.normals[3] = b.normals[4] = b.normals[5] = 0.0f; break;
        case 2: b.tangents[7] = 0.0f; break;
        case 3: b.uv[5] = INFINITY; break;
        case 4: b.params.hair_length = 0.0f; break;
        default: b.params.bounds_max[1] = 1.5f; break;
        }
        snprintf(p, sizeof p, "%s/bad-%s.fur", argv[1], broken[i]);
        bad |= fur_sample_write(&b, p, 0, NULL, NULL) != FUR_OK;
    }
    fur_sample_skin k;
    fur_sample_skin_init(&k);
    snprintf(p, sizeof p, "%s/sample-skin.fur", argv[1]);
    bad |= fur_sample_write(&s, p, 0, fur_sample_add_skin, &k) != FUR_OK;
    fur_sample_groom g;
    fur_sample_groom_init(&g);
    snprintf(p, sizeof p, "%s/sample-groom.fur", argv[1]);
    bad |= fur_sample_write(&s, p, 0, fur_sample_add_groom, &g) != FUR_OK;
    return bad;
}
