/* obj_mtl.h — an OBJ's materials (obj_mtl.c): the .mtl files its mtllib lines
 * name and the usemtl material of each face, for import_poly.c. Private to libbake. */
#ifndef BAKE_IO_OBJ_MTL_H
#define BAKE_IO_OBJ_MTL_H

#include "resolve.h"
#include "core.h"

#include <stddef.h>
#include <stdint.h>

typedef struct obj_material {
    char *name;
    float color[4];
    char *map_kd;      /* as written, or NULL */
    char *map_kd_path; /* joined to the .mtl's folder (identifies the image) */
    char *map_kd_dir;  /* the .mtl's folder relative to the OBJ's: "" or ending in '/' */
    char *map_kd_mtl;  /* the .mtl's name, for messages */
} obj_material;

typedef struct obj_materials {
    obj_material *items;
    uint32_t count, cap;
    uint32_t *face_material; /* per face OpenMesh kept: material index, or UINT32_MAX */
    uint64_t faces;          /* faces our scan expects OpenMesh to have kept */
    int any_usemtl;
    char *mtl_files[16];     /* the .mtl files read (for depfiles) */
    uint32_t mtl_count;
    const bake_import_resolver *res; /* reads the references (NULL: none) */
} obj_materials;

/* Frees what om holds and zeroes it. */
void obj_materials_free(obj_materials *om);

/* Reads the OBJ's mtllib/usemtl lines (data, size: the whole file) into om,
 * whose res the caller sets: the .mtl files, read through it, and the
 * material of each face OpenMesh keeps (a face line with at least 3 distinct
 * vertex indices, as OpenMesh's reader counts them). Checks each v/vt/vn/f
 * line on the way (poly_check_obj_values, poly_check_obj_face). A missing .mtl
 * is not an error; a refused one, a bad line or no memory is. */
bake_result obj_scan_materials(const char *path, const uint8_t *data, size_t size,
                               obj_materials *om, bake_error *err);

/* Makes every mtllib line a comment for OpenMesh ("#tllib ..."). */
void obj_hide_mtllib(uint8_t *data, size_t size);

#endif
