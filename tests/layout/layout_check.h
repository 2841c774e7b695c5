/* layout_check.h — what the layout's test programs share: synthetic meshes, the
 * weld and edges a layout is built over, and the two independent checks of a
 * layout (the validator on the applied mesh, and brute force here: every pair of
 * triangles of different charts at least the gutter apart, every triangle the
 * gutter from the border, the UV area summed again for the efficiency). */
#ifndef FURBAKE_LAYOUT_CHECK_H
#define FURBAKE_LAYOUT_CHECK_H

#include "bake/bake.h"
#include "layout.h"
#include "topology.h"

#define TEX 2048u
#define GUTTER 4.0

typedef struct topo {
    bake__weld weld;
    bake__edges edges;
} topo;

/* A mesh of nv vertices, nt triangles, uv_sets UV sets, one primitive (cmocka-asserted). */
bake_mesh *new_mesh(uint32_t nv, uint32_t nt, uint32_t uv_sets);
/* nx * ny quads on z = 0, x in [-1, 1], y in [0, 1]; uv: 0 none, 1 mirrored
 * (u = |x|, v = y), 2 plain (u = (x + 1) / 2, v = y / 2). Vertices shared. */
bake_mesh *grid_mesh(int nx, int ny, int uv);
void topo_build(const bake_mesh *m, topo *t);
void topo_free(topo *t);
/* bake__layout_build at TEX and GUTTER, from UV set 0 when use_uv; fails the test on an error. */
void build(const bake_mesh *m, const topo *tp, int use_uv, bake__layout *L);
/* Both checks (m is changed: the layout is applied); prints a line under name. */
void check_layout(bake_mesh *m, const bake__layout *L, const char *name);

#endif
