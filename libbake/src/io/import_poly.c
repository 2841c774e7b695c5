/* import_poly.c — OBJ, PLY, OFF and STL into a bake_mesh, over the OpenMesh
 * bridge (polymesh.h: the file's polygons on the file's vertices). The file is
 * checked before OpenMesh reads it (poly_check.c), an OBJ's materials read
 * through the import's resolver (obj_mtl.c); here what OpenMesh read becomes the mesh: normals and
 * texcoords per corner, usemtl groups as primitives, materials and their images.
 *
 * What each format gives:
 *   OBJ  positions; per-corner normals (vn) and texcoords (vt); polygons
 *        triangulated; usemtl groups become primitives, their .mtl materials
 *        (newmtl, Kd, d/Tr, map_Kd) materials, map_Kd the base colour image.
 *        OpenMesh's OBJ reader removes a face's repeated vertices and skips faces
 *        left with fewer than 3; we follow it. It exposes no material name per
 *        face, so we read the usemtl/mtllib lines and the .mtl files ourselves
 *        (obj_mtl.c) and check that our face count matches OpenMesh's.
 *   PLY  positions; vertex normals (nx ny nz); vertex texcoords (u v / s t) or
 *        per-face "texcoord" lists (one (u, v) per corner). Header counts are
 *        checked against what was read (OpenMesh's ascii reader stops early on a
 *        short file without failing). Lone-CR (old Mac) header line ends are
 *        read as line ends; OpenMesh itself would refuse such a header.
 *   OFF  positions, vertex normals, vertex texcoords (NOFF/STOFF); '#' comments.
 *        Checked in full before OpenMesh reads it (see poly_check_off()).
 *   STL  positions only. OpenMesh welds STL corners by exact position and skips
 *        facets whose corners weld together; facet normals are face data, not
 *        vertex normals, so they are not kept. source_vertex_count for STL is the
 *        number of vertex records the file stores: 3 per facet.
 * Texcoords are stored with v flipped (v' = 1 - v): OBJ/PLY/OFF put v = 0 at the
 * bottom of the image, the bake mesh (glTF convention) at the top.
 * Vertex indices in messages are as the file writes them (OBJ 1-based, PLY/OFF
 * 0-based); face numbers count the file's faces from 0.
 */
#include "import_internal.h"
#include "mesh_build.h"
#include "obj_mtl.h"
#include "poly_check.h"
#include "poly_text.h"
#include "polymesh.h"

#include "bake/image.h"

#include <ctype.h>
#include <string.h>

/* The largest map_Kd image file read. */
#define OBJ_MAX_IMAGE_FILE ((size_t)1 << 30)

static float *expand_per_corner(const float *per_vertex, const int64_t *corner_vertex,
                                uint64_t corners, int comps)
{
    float *out = bake__malloc(bake__mul_size(corners, (size_t)comps * sizeof(float)));
    if (!out)
        return NULL;
    for (uint64_t c = 0; c < corners; c++)
        memcpy(&out[c * (uint64_t)comps], &per_vertex[(uint64_t)corner_vertex[c] * (uint64_t)comps],
               (size_t)comps * sizeof(float));
    return out;
}

/* BAKE_ERR_NOMEM, or another code with err set (a refused map_Kd). */
static bake_result fill_materials(bake_mesh *m, const obj_materials *om, const uint32_t *group_mat,
                                  const bake_import_desc *desc, bake_error *err)
{
    for (uint32_t g = 0; g < m->primitive_count; g++)
        m->primitives[g].material = group_mat[g] == UINT32_MAX ? -1 : (int32_t)group_mat[g];
    for (uint32_t i = 0; i < om->mtl_count; i++)
        if (bake__mesh_add_file(m, om->mtl_files[i]) != BAKE_OK)
            return BAKE_ERR_NOMEM;
    uint32_t images = 0;
    for (uint32_t i = 0; i < om->count; i++) {
        const obj_material *src = &om->items[i];
        bake_material *dst = &m->materials[i];
        if (bake_mesh_set_string(&dst->name, src->name) != BAKE_OK)
            return BAKE_ERR_NOMEM;
        memcpy(dst->base_color, src->color, sizeof dst->base_color);
        if (!src->map_kd_path)
            continue;
        /* one image per distinct file */
        uint32_t k = 0;
        for (; k < i; k++)
            if (om->items[k].map_kd_path && strcmp(om->items[k].map_kd_path, src->map_kd_path) == 0)
                break;
        if (k < i) {
            dst->base_color_image = m->materials[k].base_color_image;
            continue;
        }
        bake_image *img = &m->images[images];
        if (bake_mesh_set_string(&img->uri, src->map_kd) != BAKE_OK)
            return BAKE_ERR_NOMEM;
        dst->base_color_image = (int32_t)images;
        char *ref = poly_join_path("", src->map_kd); /* '\\' made '/' */
        if (!ref)
            return BAKE_ERR_NOMEM;
        const bake_import_ref q = {ref, src->map_kd_dir, src->map_kd_mtl, "map_Kd",
                                   OBJ_MAX_IMAGE_FILE, desc->skip_images};
        if (desc->skip_images) {
            /* not read, but a reference the resolver refuses is still the asset's fault */
            bake_result r = bake__resolve_check(om->res, &q, err);
            bake_free(ref);
            if (r != BAKE_OK)
                return r;
        } else {
            uint32_t w = 0, h = 0;
            uint8_t *rgba = NULL;
            bake__resolved file;
            bake_error ierr = {0};
            bake_result r = bake__resolve_read(om->res, &q, &file, &ierr);
            bake_free(ref);
            if (r == BAKE_ERR_DATA || r == BAKE_ERR_NOMEM) {
                if (err)
                    *err = ierr;
                return r;
            }
            /* A missing or broken image keeps its reference with width 0. */
            if (r == BAKE_OK)
                r = bake_image_load_memory(file.data, file.size, src->map_kd_path, &w, &h, &rgba,
                                           &ierr);
            if (r == BAKE_OK) {
                bake_mesh_set_image_pixels(m, images, w, h, rgba);
                r = bake__mesh_add_file(m, file.dep);
            } else if (ierr.code == BAKE_ERR_NOMEM || ierr.code == BAKE_ERR_INTERNAL) {
                /* out of memory, or no image reader at all (an installation fault, not the
                 * image's): the import fails with the reason */
                r = ierr.code;
                if (err)
                    *err = ierr;
            } else {
                r = BAKE_OK;
            }
            bake__resolve_release(om->res, &file);
            if (r != BAKE_OK)
                return r == BAKE_ERR_INTERNAL ? r : BAKE_ERR_NOMEM;
        }
        images++;
    }
    return BAKE_OK;
}

bake_result bake__import_poly(const char *path, uint8_t *data, size_t size,
                             const bake_import_desc *desc, const bake_import_resolver *res,
                             bake_mesh **out, bake_error *err)
{
    *out = NULL;
    const char *name = bake__path_basename(path);
    const char *dot = strrchr(name, '.');
    bake__poly_format fmt;
    if (dot && tolower((unsigned char)dot[1]) == 'o' && tolower((unsigned char)dot[2]) == 'b')
        fmt = BAKE_POLY_OBJ;
    else if (dot && tolower((unsigned char)dot[1]) == 'p')
        fmt = BAKE_POLY_PLY;
    else if (dot && tolower((unsigned char)dot[1]) == 'o')
        fmt = BAKE_POLY_OFF;
    else
        fmt = BAKE_POLY_STL_ASCII;

    bake_result r = BAKE_OK;
    uint64_t stl_facets = 0;
    if (fmt == BAKE_POLY_STL_ASCII)
        r = poly_check_stl(name, data, size, &fmt, &stl_facets, err);
    else if (fmt == BAKE_POLY_PLY)
        r = poly_check_ply(name, data, size, err);
    else if (fmt == BAKE_POLY_OFF)
        r = poly_check_off(name, data, size, err);

    bake__polymesh pm;
    memset(&pm, 0, sizeof pm);
    obj_materials om;
    memset(&om, 0, sizeof om);
    float *normals = NULL, *uvs = NULL;
    uint32_t *face_group = NULL, *group_mat = NULL;
    bake_mesh *m = NULL;

    if (r == BAKE_OK && fmt == BAKE_POLY_OBJ) {
        /* before OpenMesh: it would open the mtllib files itself, by name,
         * anywhere (and block on a FIFO); we read them through the resolver,
         * then hide the lines from it */
        /* lone CR line ends made LF: OpenMesh reads lines to LF only */
        for (size_t i = 0; i < size; i++)
            if (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'))
                data[i] = '\n';
        om.res = res;
        r = obj_scan_materials(path, data, size, &om, err);
        if (r == BAKE_OK)
            obj_hide_mtllib(data, size);
    }
    if (r == BAKE_OK)
        r = bake__polymesh_read(name, data, size, fmt, &pm, err);
    if (r != BAKE_OK)
        goto done;

    /* What the file promised against what was read. */
    if (fmt == BAKE_POLY_PLY && pm.has_declared &&
        (pm.vertex_count < pm.declared_vertices || pm.face_count < pm.declared_faces)) {
        r = bake__error_set(err, BAKE_ERR_FORMAT,
                           "%s: truncated: header declares %llu vertices and %llu faces, file "
                           "holds %llu and %llu",
                           name, (unsigned long long)pm.declared_vertices,
                           (unsigned long long)pm.declared_faces, (unsigned long long)pm.vertex_count,
                           (unsigned long long)pm.face_count);
        goto done;
    }
    if (fmt == BAKE_POLY_PLY && pm.stream_failed) {
        r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: truncated or malformed PLY data: a value cannot be read",
                           name);
        goto done;
    }
    if (pm.face_count == 0) {
        r = bake__error_set(err, pm.vertex_count ? BAKE_ERR_EMPTY : BAKE_ERR_FORMAT,
                           pm.vertex_count ? "%s: no faces (%llu vertices, a point cloud?)"
                                           : "%s: no vertices and no faces",
                           name, (unsigned long long)pm.vertex_count);
        goto done;
    }
    for (uint64_t f = 0; f < pm.face_count; f++)
        for (uint64_t c = pm.face_first[f]; c < pm.face_first[f + 1]; c++)
            if (pm.corner_vertex[c] < 0 || (uint64_t)pm.corner_vertex[c] >= pm.vertex_count) {
                long long shown = (long long)pm.corner_vertex[c] + (fmt == BAKE_POLY_OBJ);
                r = bake__error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: vertex index %lld out of range (%llu vertices)",
                                   name, (unsigned long long)f, shown,
                                   (unsigned long long)pm.vertex_count);
                goto done;
            }

    /* Normals and texcoords per corner. */
    const uint64_t corners = pm.corner_count;
    const float *corner_normals = NULL;
    if (fmt == BAKE_POLY_OBJ)
        corner_normals = pm.corner_normals;
    else if ((fmt == BAKE_POLY_PLY || fmt == BAKE_POLY_OFF) && pm.vertex_normals) {
        if (!(normals = expand_per_corner(pm.vertex_normals, pm.corner_vertex, corners, 3))) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        corner_normals = normals;
    }
    if (pm.corner_uvs && pm.face_uv_count) {
        for (uint64_t f = 0; f < pm.face_count; f++) {
            uint64_t n = pm.face_first[f + 1] - pm.face_first[f];
            uint32_t given = pm.face_uv_count[f];
            if (given == BAKE_POLY_UV_COUNT_ODD) {
                r = bake__error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: texcoord list has an odd number of values",
                                   name, (unsigned long long)f);
                goto done;
            }
            if (given != 0 && given != n) {
                r = bake__error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: %u texture coordinates for %llu corners (a corner "
                                   "without one, or a texcoord index out of range)",
                                   name, (unsigned long long)f, given, (unsigned long long)n);
                goto done;
            }
        }
        uvs = bake__malloc(bake__mul_size(corners, 2 * sizeof(float)));
        if (uvs)
            memcpy(uvs, pm.corner_uvs, corners * 2 * sizeof(float));
    } else if (pm.vertex_uvs && fmt != BAKE_POLY_OBJ) {
        uvs = expand_per_corner(pm.vertex_uvs, pm.corner_vertex, corners, 2);
    }
    if ((pm.corner_uvs || (pm.vertex_uvs && fmt != BAKE_POLY_OBJ)) && !uvs) {
        r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        goto done;
    }
    if (uvs)
        for (uint64_t c = 0; c < corners; c++)
            uvs[2 * c + 1] = 1.0f - uvs[2 * c + 1]; /* NaN stays NaN */

    /* Groups: OBJ usemtl materials in order of first use; else one group. */
    uint32_t groups = 1;
    if (fmt == BAKE_POLY_OBJ && om.any_usemtl) {
        if (om.faces != pm.face_count) {
            r = bake__error_set(err, BAKE_ERR_FORMAT,
                               "%s: cannot match usemtl groups to faces: %llu face lines with 3 "
                               "or more vertices, OpenMesh read %llu faces",
                               name, (unsigned long long)om.faces, (unsigned long long)pm.face_count);
            goto done;
        }
        face_group = bake__malloc(bake__mul_size(pm.face_count, sizeof *face_group));
        group_mat = bake__malloc(bake__mul_size((size_t)om.count + 1, sizeof *group_mat));
        uint32_t *mat_group = bake__malloc(bake__mul_size((size_t)om.count + 1, sizeof *mat_group));
        if (!face_group || !group_mat || !mat_group) {
            bake_free(mat_group);
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        for (uint32_t i = 0; i <= om.count; i++)
            mat_group[i] = UINT32_MAX;
        groups = 0;
        for (uint64_t f = 0; f < pm.face_count; f++) {
            uint32_t mi = om.face_material[f];
            uint32_t slot = mi == UINT32_MAX ? om.count : mi;
            if (mat_group[slot] == UINT32_MAX) {
                group_mat[groups] = mi;
                mat_group[slot] = groups++;
            }
            face_group[f] = mat_group[slot];
        }
        bake_free(mat_group);
    } else {
        group_mat = bake__malloc(sizeof *group_mat);
        if (!group_mat) {
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            goto done;
        }
        group_mat[0] = UINT32_MAX;
    }

    bake__corner_input in;
    memset(&in, 0, sizeof in);
    in.name = name;
    in.source = path;
    in.one_based = fmt == BAKE_POLY_OBJ;
    in.position_count = pm.vertex_count;
    in.positions = pm.positions;
    in.face_count = pm.face_count;
    in.face_first = pm.face_first;
    in.corner_position = pm.corner_vertex;
    in.corner_normals = corner_normals;
    in.uv_sets = uvs ? 1 : 0;
    in.corner_uvs[0] = uvs;
    in.face_group = face_group;
    in.group_count = groups;
    in.source_vertex_count =
        (fmt == BAKE_POLY_STL_ASCII || fmt == BAKE_POLY_STL_BINARY) ? 3 * stl_facets : pm.vertex_count;

    uint32_t image_slots = 0; /* distinct map_Kd files, as fill_materials() numbers them */
    for (uint32_t i = 0; i < om.count; i++) {
        if (!om.items[i].map_kd_path)
            continue;
        uint32_t k = 0;
        while (k < i && !(om.items[k].map_kd_path &&
                          strcmp(om.items[k].map_kd_path, om.items[i].map_kd_path) == 0))
            k++;
        image_slots += k == i;
    }
    r = bake__build_from_corners(&in, om.count, image_slots, &m, err);
    if (r == BAKE_OK) {
        r = fill_materials(m, &om, group_mat, desc, err);
        if (r == BAKE_ERR_NOMEM)
            bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }

done:
    if (r != BAKE_OK) {
        bake_mesh_free(m);
        m = NULL;
    }
    bake__polymesh_free(&pm);
    obj_materials_free(&om);
    bake_free(normals);
    bake_free(uvs);
    bake_free(face_group);
    bake_free(group_mat);
    *out = m;
    return r;
}
