/* A program built against the installed furbake package. */
#include <bake/bake.h>
#include <fur/fur.h>
#include <stdio.h>

int main(void)
{
    bake_primitive_desc d = {.kind = BAKE_PRIM_SPHERE, .segments = 16, .rings = 8};
    bake_mesh *m = NULL;
    if (bake_primitive_generate(&d, &m, NULL) != BAKE_OK)
        return 1;
    printf("furbake %s: triangles %u, .fur %d.%d, xxh64 %016llx\n", bake_version(), m->triangle_count,
           FUR_VERSION_MAJOR, FUR_VERSION_MINOR, (unsigned long long)fur_checksum("fur", 3));
    bake_mesh_free(m);
    return 0;
}
