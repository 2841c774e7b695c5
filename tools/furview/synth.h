/* synth.h — a generated furry UV sphere written as a .fur with the formats writer.
 *
 * furview --bench draws it (a 100k-triangle mesh without libbake: furview may use only
 * the runtime and formats). The hair-height texture follows FORMAT.md "HAIR" the way the
 * bake describes it (bake/hairmap.h): hairs placed uniformly by surface area, each a
 * round disc of world radius `hair_radius` drawn into UV through the sphere's metric,
 * R = height, G = distance to the axis / radius, the taller hair wins, mips keep the
 * tallest of four. Empty texels are R = 0, G = 255. */
#ifndef FURVIEW_SYNTH_H
#define FURVIEW_SYNTH_H

#include <stddef.h>
#include <stdint.h>

typedef struct synth_sphere_desc {
    uint32_t segments;      /* around the axis (default 48) */
    uint32_t rings;         /* pole to pole (default segments / 2) */
    float radius;           /* default 1 */
    float hair_length;      /* default 0.15 * radius */
    float hair_radius;      /* default 0.012 * radius */
    float coverage;         /* fraction of the surface under hair discs (default 0.33) */
    float length_variation; /* default 0.3 */
    float taper;            /* default 0.6 */
    uint32_t hair_size;     /* hair texture side, power of two (default 1024) */
    uint32_t fin_segments;  /* default 4 */
    uint32_t seed;
    /* Base colour (sRGB bytes): color_a everywhere, or, with two_colors, color_a on the
     * northern half (v < 0.5, y > 0) and color_b on the southern. Defaults: brown / white. */
    int two_colors;
    uint8_t color_a[4], color_b[4];
} synth_sphere_desc;

/* Writes the sphere to path. Returns 0, or -1 with a message in err. */
int synth_sphere_write(const synth_sphere_desc *desc, const char *path, char *err, size_t err_size);

#endif
