/* validate_stage.h — what the bake's stages (and the validation block) call of validation
 * beyond the public bake_validate(): the run that hands its weld and edges on, and the tile
 * fix. Below the bake stage: it includes nothing of src/bake/. */
#ifndef BAKE_VALIDATE_STAGE_H
#define BAKE_VALIDATE_STAGE_H

#include "bake/validate.h"
#include "core.h"
#include "topology.h"

/* validate.c: bake_validate() that hands its position weld and edges to the
 * caller's stages: with topo->weld.remap set, validation uses topo as given
 * (built with the desc's weld_epsilon and bake_topology_skip's mask); else it
 * builds them (on its second thread, beside the UV checks) and leaves them in
 * *topo for the caller to free with bake__topology_free. */
bake_result bake__validate_on(const bake_mesh *mesh, const bake_validate_desc *desc,
                             bake__topology *topo, bake_report **out, bake_error *err);

/* fix_tiles.c: shifts every fixable island of report into [0,1]; returns how many. */
uint32_t bake__fix_tiles(bake_mesh *mesh, uint32_t uv_set, const bake_report *report);

#endif
