/* topology_placeholder.c — placeholder until weld/topology land (removed then). */
#include "topology.h"

bake_result bake_weld_positions(const float *positions, uint32_t vertex_count, double epsilon,
                                bake_weld *out)
{
    (void)positions; (void)vertex_count; (void)epsilon; (void)out;
    return BAKE_ERR_UNSUPPORTED;
}
void bake_weld_free(bake_weld *weld) { (void)weld; }
bake_result bake_edges_build(const uint32_t *indices, uint32_t triangle_count,
                             const bake_weld *weld, const uint8_t *skip, bake_edges *out)
{
    (void)indices; (void)triangle_count; (void)weld; (void)skip; (void)out;
    return BAKE_ERR_UNSUPPORTED;
}
void bake_edges_free(bake_edges *edges) { (void)edges; }
