/* gltf_internal.h — the container and JSON checks of the glTF importer (gltf_container.c), for its parts (gltf_import.h). */
#ifndef BAKE_GLTF_INTERNAL_H
#define BAKE_GLTF_INTERNAL_H

#include "gltf_doc.h"
#include "import_internal.h"

#include <stddef.h>
#include <stdint.h>

/* The uri the pre-pass gives an image tinygltf could not parse. */
#define GLTF_UNREADABLE_IMAGE "furbake:unreadable-image"

/* The uri the pre-pass gives a GLB buffer that lives in the BIN chunk, followed
 * by its byteLength in decimal: tinygltf then asks for the BIN bytes through
 * the buffer callback (one copy into its buffer) rather than zero-filling a
 * buffer and copying the chunk into it, and the container given to it needs
 * no BIN chunk (no copy of the file). */
#define GLTF_GLB_BIN_URI "furbake:glb-bin#"

/* A GLB container's chunks (pointers into the file's bytes). */
typedef struct gltf_glb {
    const uint8_t *json;
    size_t json_size;
    const uint8_t *bin;
    size_t bin_size;
    int has_bin;
} gltf_glb;

int gltf_is_glb(const uint8_t *bytes, size_t size);
bake_result gltf_glb_split(const char *name, const uint8_t *bytes, size_t size, gltf_glb *out,
                           bake_error *err);
/* Whether bytes, split into g, are already what gltf_glb_compose would make
 * of g (then tinygltf can be given them as they are). */
int gltf_glb_is_canonical(const uint8_t *bytes, size_t size, const gltf_glb *g);
/* A canonical GLB (header, JSON chunk, BIN chunk when bin_size > 0). */
bake_result gltf_glb_compose(const char *name, const uint8_t *json, size_t json_size,
                             const uint8_t *bin, size_t bin_size, uint8_t **bytes, size_t *size,
                             bake_error *err);

/* What the JSON says about one primitive: its indices accessor, and its
 * KHR_draco_mesh_compression object when present. */
typedef struct gltf_draco_attr {
    char *name;   /* "POSITION", ... */
    uint32_t id;  /* Draco attribute unique id */
} gltf_draco_attr;

typedef struct gltf_draco_prim {
    int present;      /* has KHR_draco_mesh_compression */
    int64_t view;     /* the compressed bufferView */
    int64_t indices;  /* the primitive's indices accessor, or -1 */
    gltf_draco_attr *attributes;
    uint32_t attribute_count;
} gltf_draco_prim;

typedef struct gltf_draco_table {
    uint32_t mesh_count;
    uint32_t *mesh_first;   /* mesh_count + 1 offsets into prims */
    uint32_t prim_count;
    gltf_draco_prim *prims;
} gltf_draco_table;

/* Parses the JSON with cJSON: refuses a BOM, invalid JSON, duplicate keys,
 * versions other than 2.0 and integer fields tinygltf would wrap (an index,
 * enum or sparse offset outside 0..INT32_MAX, a negative or fractional size); records every primitive's indices and Draco
 * extension in table and, when tinygltf would refuse an indices accessor
 * (Draco, or no bufferView), returns the JSON without those "indices" in
 * *rewritten (bake_free it). glb_bin: the JSON is a GLB's with a non-empty
 * BIN chunk; every buffer without a uri (and with a number for byteLength) is
 * then given GLTF_GLB_BIN_URI and its byteLength, and *rewritten is set. */
bake_result gltf_json_prepass(const char *name, const uint8_t *json, size_t size, int glb_bin,
                              gltf_draco_table *table, char **rewritten, size_t *rewritten_size,
                              bake_error *err);
const gltf_draco_prim *gltf_prim_info(const gltf_draco_table *t, uint32_t mesh, uint32_t prim);
void gltf_draco_table_free(gltf_draco_table *t);

#endif
