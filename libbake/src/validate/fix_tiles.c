/* fix_tiles.c — `--fix-tiles`: shift UV islands by whole tiles into [0,1].
 * Under REPEAT wrapping a whole-tile shift leaves the look unchanged, so an
 * island that validation found fixable (bake_island.fixable, with its shift)
 * is moved; islands that straddle a tile border are left for the report. */
#include "validate_stage.h"

uint32_t bake__fix_tiles(bake_mesh *m, uint32_t uv_set, const bake_report *report)
{
    if (uv_set >= m->uv_set_count || !report->islands || !report->triangle_island)
        return 0;
    uint8_t *moved = bake__calloc(m->vertex_count, 1);
    if (!moved)
        return 0;
    float *uv = m->uv[uv_set];
    uint32_t fixed = 0;
    for (uint32_t i = 0; i < report->island_count; i++)
        fixed += report->islands[i].fixable != 0;
    for (uint32_t t = 0; t < m->triangle_count; t++) {
        uint32_t isl = report->triangle_island[t];
        if (isl >= report->island_count || !report->islands[isl].fixable)
            continue;
        const bake_island *is = &report->islands[isl];
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->indices[3 * (size_t)t + k];
            if (moved[v])
                continue;
            moved[v] = 1;
            uv[2 * (size_t)v] += (float)is->shift_u;
            uv[2 * (size_t)v + 1] += (float)is->shift_v;
        }
    }
    bake_free(moved);
    return fixed;
}
