/* A program built against the installed furbake package. */
#include <bake/bake.h>
#include <bake/blocks.h>
#include <fur/fur.h>
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    bake_primitive_desc d = {.kind = BAKE_PRIM_SPHERE, .segments = 16, .rings = 8};
    bake_mesh *m = NULL;
    if (bake_primitive_generate(&d, &m, NULL) != BAKE_OK)
        return 1;
    /* a building block (bake/blocks.h) on the mesh's arrays: the poles and the UV seam weld */
    const bake_arrays a = {.vertex_count = m->vertex_count, .positions = m->positions};
    uint32_t welded = 0, *remap = malloc(bake_arrays_weld_bound(m->vertex_count) * sizeof *remap);
    if (!remap || bake_arrays_weld(&a, 0, remap, NULL, &welded, NULL) != BAKE_OK)
        return 1;
    printf("furbake %s: triangles %u, welded %u, .fur %d.%d, xxh64 %016llx\n", bake_version(), m->triangle_count,
           welded, FUR_VERSION_MAJOR, FUR_VERSION_MINOR, (unsigned long long)fur_checksum("fur", 3));
    free(remap);
    bake_mesh_free(m);
    return 0;
}
