/* make_fur_seeds.c — writes seed inputs for the .fur reader's fuzzer:
 * the valid sample asset, and variants with an unknown optional chunk, no META,
 * a skin with an animation clip (VJNT, VWGT, SKIN, ANIM), and a groom (GROM, GSHP). */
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
