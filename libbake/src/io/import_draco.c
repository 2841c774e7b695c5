/* import_draco.c — a raw Draco .drc mesh into a bake_mesh, over the Draco
 * bridge (dracomesh.h).
 *
 * Draco's points are already split corners (one value index per attribute per
 * point). We build the corners of each face from the points' value indices of
 * POSITION, the first NORMAL and every TEX_COORD attribute (up to
 * BAKE_MAX_UV_SETS, in file order), then split vertices on (position value,
 * normal, UVs) like the other importers: points differing only in attributes we
 * do not keep (colour, generic) become one vertex. Texcoords get v' = 1 - v:
 * .drc files are made by draco_encoder from OBJ/PLY, whose v points up.
 * source_vertex_count is the POSITION attribute's value count.
 */
#include "draco_check.h"
#include "dracomesh.h"
#include "import_internal.h"
#include "mesh_build.h"

#include <string.h>

static const char *const type_names[] = {"POSITION", "NORMAL", "COLOR", "TEX_COORD", "GENERIC",
                                         "other"};

bake_result bake__import_draco(const char *path, const uint8_t *data, size_t size,
                              const bake_import_desc *desc, const bake_import_resolver *res,
                              bake_mesh **out, bake_error *err)
{
    (void)desc; /* a .drc file has no images, and refers to no file */
    (void)res;
    *out = NULL;
    const char *name = bake__path_basename(path);
    /* before Draco reserves memory from the counts (the bridge only converts) */
    bake_result r = bake__draco_check_counts(name, data, size, err);
    if (r != BAKE_OK)
        return r;
    bake__dracomesh dm;
    r = bake__dracomesh_decode(name, data, size, &dm, err);
    if (r != BAKE_OK)
        return r;

    const bake__draco_attribute *pos = NULL, *nrm = NULL, *uv[BAKE_MAX_UV_SETS] = {NULL};
    uint32_t uv_sets = 0;
    for (uint32_t a = 0; a < dm.attribute_count && r == BAKE_OK; a++) {
        const bake__draco_attribute *att = &dm.attributes[a];
        for (uint32_t p = 0; p < dm.point_count; p++)
            if (att->point_value[p] >= att->value_count) {
                r = bake__error_set(err, BAKE_ERR_DATA,
                                   "%s: attribute %u (%s): point %u maps to value %u of %u", name,
                                   a, type_names[att->type], p, att->point_value[p],
                                   att->value_count);
                break;
            }
        if (att->type == BAKE_DRACO_POSITION && !pos)
            pos = att;
        else if (att->type == BAKE_DRACO_NORMAL && !nrm && att->components == 3)
            nrm = att;
        else if (att->type == BAKE_DRACO_TEX_COORD && att->components >= 2 &&
                 uv_sets < BAKE_MAX_UV_SETS)
            uv[uv_sets++] = att;
    }
    if (r == BAKE_OK && !pos)
        r = bake__error_set(err, BAKE_ERR_DATA, "%s: mesh has no POSITION attribute", name);
    if (r == BAKE_OK && (pos->components < 1 || pos->components > 4))
        r = bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: POSITION has %u components", name,
                           pos->components);
    for (uint64_t i = 0; r == BAKE_OK && i < 3ull * dm.face_count; i++)
        if (dm.faces[i] >= dm.point_count)
            r = bake__error_set(err, BAKE_ERR_DATA, "%s: face %llu: point %u out of range (%u points)",
                               name, (unsigned long long)(i / 3), dm.faces[i], dm.point_count);
    if (r == BAKE_OK && dm.face_count == 0)
        r = bake__error_set(err, BAKE_ERR_EMPTY, "%s: mesh has no faces", name);
    if (r != BAKE_OK) {
        bake__dracomesh_free(&dm);
        return r;
    }

    const uint64_t corners = 3ull * dm.face_count;
    float *positions = bake__malloc(bake__mul_size(pos->value_count, 3 * sizeof(float)));
    uint64_t *face_first = bake__malloc(bake__mul_size((size_t)dm.face_count + 1, sizeof(uint64_t)));
    int64_t *corner_pos = bake__malloc(bake__mul_size(corners, sizeof(int64_t)));
    float *corner_nrm = nrm ? bake__malloc(bake__mul_size(corners, 3 * sizeof(float))) : NULL;
    float *corner_uv[BAKE_MAX_UV_SETS] = {NULL};
    int ok = positions && face_first && corner_pos && (!nrm || corner_nrm);
    for (uint32_t s = 0; s < uv_sets; s++)
        ok = ok && (corner_uv[s] = bake__malloc(bake__mul_size(corners, 2 * sizeof(float))));
    if (ok) {
        for (uint32_t v = 0; v < pos->value_count; v++)
            for (uint32_t k = 0; k < 3; k++)
                positions[3 * (uint64_t)v + k] =
                    k < pos->components ? pos->values[(uint64_t)v * pos->components + k] : 0.0f;
        for (uint64_t f = 0; f <= dm.face_count; f++)
            face_first[f] = 3 * f;
        for (uint64_t c = 0; c < corners; c++) {
            uint32_t p = dm.faces[c];
            corner_pos[c] = pos->point_value[p];
            if (nrm)
                memcpy(&corner_nrm[3 * c], &nrm->values[3 * (uint64_t)nrm->point_value[p]],
                       3 * sizeof(float));
            for (uint32_t s = 0; s < uv_sets; s++) {
                const float *t = &uv[s]->values[(uint64_t)uv[s]->point_value[p] * uv[s]->components];
                corner_uv[s][2 * c] = t[0];
                corner_uv[s][2 * c + 1] = 1.0f - t[1];
            }
        }
        bake__corner_input in;
        memset(&in, 0, sizeof in);
        in.name = name;
        in.source = path;
        in.position_count = pos->value_count;
        in.positions = positions;
        in.face_count = dm.face_count;
        in.face_first = face_first;
        in.corner_position = corner_pos;
        in.corner_normals = corner_nrm;
        in.uv_sets = uv_sets;
        for (uint32_t s = 0; s < uv_sets; s++)
            in.corner_uvs[s] = corner_uv[s];
        in.group_count = 1;
        in.source_vertex_count = pos->value_count;
        r = bake__build_from_corners(&in, 0, 0, out, err);
    } else {
        r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }
    bake_free(positions);
    bake_free(face_first);
    bake_free(corner_pos);
    bake_free(corner_nrm);
    for (uint32_t s = 0; s < uv_sets; s++)
        bake_free(corner_uv[s]);
    bake__dracomesh_free(&dm);
    return r;
}
