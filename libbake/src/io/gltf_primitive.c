/* gltf_primitive.c — reading one primitive instance (plain or Draco) into the
 * output mesh: attributes, indices by mode, transforms, skinning, the comb. */
#include "gltf_import.h"

#include "draco_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Decodes a Draco primitive's stream and checks it against its accessors
 * (KHR_draco_mesh_compression: the accessors describe the decoded data). */
static bake_result draco_decode(const ctx *c, const plan *pl, const uint32_t *ids, uint32_t nids,
                                bake__gltf_draco_mesh *dm)
{
    char what[64];
    snprintf(what, sizeof what, "mesh %u primitive %u: Draco", pl->mi, pl->pi);
    const uint8_t *data;
    uint64_t len;
    bake_result r = gltf_view_bytes(c, what, pl->draco->view, &data, &len, NULL);
    if (r != BAKE_OK)
        return r;
    char label[BAKE_ERROR_MESSAGE_MAX / 2];
    snprintf(label, sizeof label, "%s: mesh %u primitive %u", c->name, pl->mi, pl->pi);
    /* the counts the stream declares, against its size, before Draco reserves memory for them */
    r = bake__draco_check_counts(label, data, (size_t)len, c->err);
    if (r != BAKE_OK)
        return r;
    r = bake__gltf_draco_decode(data, (size_t)len, ids, nids, label, dm, c->err);
    if (r != BAKE_OK)
        return r;
    if (dm->point_count != pl->vcount)
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              PFX "Draco stream has %u points, the POSITION accessor says %llu",
                              c->name, pl->mi, pl->pi, dm->point_count,
                              (unsigned long long)pl->vcount);
    if (3ull * dm->face_count != pl->icount)
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              PFX "Draco stream has %u triangles, the indices accessor says %llu "
                              "indices",
                              c->name, pl->mi, pl->pi, dm->face_count,
                              (unsigned long long)pl->icount);
    return BAKE_OK;
}

/* Reads one attribute of an instance into out (vcount * comps floats). */
static bake_result read_attr(const ctx *c, const plan *pl, const char *name, int64_t ai, sem s,
                             uint32_t comps, const bake__gltf_draco_mesh *dm, float *out)
{
    uint32_t id;
    if (gltf_draco_has(pl->draco, name, &id)) {
        for (uint32_t k = 0; k < dm->attribute_count; k++)
            if (dm->attributes[k].unique_id == id) {
                const bake__gltf_draco_attribute *da = &dm->attributes[k];
                if (da->components != comps)
                    return bake__error_set(c->err, BAKE_ERR_DATA,
                                          PFX "Draco attribute %u (%s) has %u components, %u "
                                          "expected",
                                          c->name, pl->mi, pl->pi, id, name, da->components, comps);
                memcpy(out, da->values, (size_t)pl->vcount * comps * sizeof(float));
                return BAKE_OK;
            }
        return bake__error_set(c->err, BAKE_ERR_INTERNAL, PFX "Draco attribute %u not decoded",
                              c->name, pl->mi, pl->pi, id);
    }
    acc_view v;
    bake_result r = gltf_check_accessor(c, pl->mi, pl->pi, ai, s, comps, 0, &v);
    if (r != BAKE_OK)
        return r;
    return gltf_read_floats(c, pl->mi, pl->pi, ai, &v, out);
}

/* Reads an instance's comb into out (3 per vertex) and carries it through the instance's
 * transform as a direction (the matrix's linear part, as tangents are), keeping each vector's
 * own length (the lean's sine); a skinned instance's (mtx NULL) is taken as written here and
 * carried into the rest pose with its vertex (gltf_skin_instance). Zero where
 * the primitive has none. Non-finite values are the file's fault. */
static bake_result read_comb(const ctx *c, const plan *pl, const bake__gltf_draco_mesh *dm, const double *mtx,
                             float *out)
{
    const size_t n = (size_t)pl->vcount;
    if (pl->comb < 0) {
        memset(out, 0, 3 * n * sizeof *out);
        return BAKE_OK;
    }
    bake_result r = read_attr(c, pl, "_FUR_COMB", pl->comb, SEM_COMB, 3, dm, out);
    for (size_t v = 0; r == BAKE_OK && v < n; v++) {
        float *q = out + 3 * v;
        const double x = q[0], y = q[1], z = q[2], len = sqrt(x * x + y * y + z * z);
        if (!isfinite(len))
            return bake__error_set(c->err, BAKE_ERR_DATA, PFX "_FUR_COMB (accessor %lld) of vertex %zu is not finite",
                                  c->name, pl->mi, pl->pi, (long long)pl->comb, v);
        if (!mtx || len == 0)
            continue;
        double o[3];
        for (int k = 0; k < 3; k++)
            o[k] = mtx[k] * x + mtx[4 + k] * y + mtx[8 + k] * z;
        const double ol = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        for (int k = 0; k < 3; k++)
            q[k] = ol > 0 ? (float)(o[k] * len / ol) : 0.0f;
    }
    return r;
}

bake_result gltf_read_instance(const ctx *c, const plan *pl, unsigned want, uint32_t uv_sets,
                               out_cursor *oc)
{
    bake_mesh *m = oc->m;
    bake__gltf_draco_mesh dm = {0};
    uint32_t *raw = NULL;
    int raw_is_tri = 0; /* raw is the mesh's own indices (read in place), not ours to free */
    float *jsets = NULL;
    bake_result r = BAKE_OK;
    const uint32_t vcount = (uint32_t)pl->vcount;

    if (pl->draco) {
        uint32_t ids[4 + BAKE_MAX_UV_SETS + 2 * GLTF_MAX_JOINT_SETS], nids = 0, id;
        if (m->comb && gltf_draco_has(pl->draco, "_FUR_COMB", &id))
            ids[nids++] = id;
        if (gltf_draco_has(pl->draco, "POSITION", &id))
            ids[nids++] = id;
        if ((want & BAKE_MESH_NORMALS) && gltf_draco_has(pl->draco, "NORMAL", &id))
            ids[nids++] = id;
        if ((want & BAKE_MESH_TANGENTS) && gltf_draco_has(pl->draco, "TANGENT", &id))
            ids[nids++] = id;
        static const char *const uvn[] = {"TEXCOORD_0", "TEXCOORD_1", "TEXCOORD_2", "TEXCOORD_3"};
        for (uint32_t s = 0; s < uv_sets && s < pl->uv_count; s++)
            if (gltf_draco_has(pl->draco, uvn[s], &id))
                ids[nids++] = id;
        for (uint32_t s = 0; pl->skin >= 0 && s < pl->jw_sets; s++) {
            char jn[24], wn[24];
            snprintf(jn, sizeof jn, "JOINTS_%u", s);
            snprintf(wn, sizeof wn, "WEIGHTS_%u", s);
            if (gltf_draco_has(pl->draco, jn, &id))
                ids[nids++] = id;
            if (gltf_draco_has(pl->draco, wn, &id))
                ids[nids++] = id;
        }
        r = draco_decode(c, pl, ids, nids, &dm);
        if (r != BAKE_OK)
            goto done;
    }

    float *pos = m->positions + 3 * (size_t)oc->vbase;
    float *nrm = (want & BAKE_MESH_NORMALS) ? m->normals + 3 * (size_t)oc->vbase : NULL;
    float *tan = (want & BAKE_MESH_TANGENTS) ? m->tangents + 4 * (size_t)oc->vbase : NULL;
    r = read_attr(c, pl, "POSITION", pl->pos, SEM_POSITION, 3, &dm, pos);
    if (r == BAKE_OK && nrm)
        r = read_attr(c, pl, "NORMAL", pl->nrm, SEM_NORMAL, 3, &dm, nrm);
    if (r == BAKE_OK && tan)
        r = read_attr(c, pl, "TANGENT", pl->tan, SEM_TANGENT, 4, &dm, tan);
    static const char *const uvn[] = {"TEXCOORD_0", "TEXCOORD_1", "TEXCOORD_2", "TEXCOORD_3"};
    for (uint32_t s = 0; r == BAKE_OK && s < uv_sets; s++) {
        float *dst = m->uv[s] + 2 * (size_t)oc->vbase;
        if (s < pl->uv_count) {
            r = read_attr(c, pl, uvn[s], pl->uv[s], SEM_TEXCOORD, 2, &dm, dst);
        } else {
            /* a set this primitive lacks (or has after a gap): no UV here */
            for (size_t k = 0; k < 2 * (size_t)vcount; k++)
                dst[k] = NAN;
        }
    }
    if (r == BAKE_OK && m->comb)
        r = read_comb(c, pl, &dm, pl->skin >= 0 ? NULL : pl->m, m->comb + 3 * (size_t)oc->vbase);
    if (r != BAKE_OK)
        goto done;
    xform x;
    gltf_xform_init(&x, pl->m);
    if (pl->skin >= 0) {
        /* glTF 2.0 §3.7.3: the rest pose through the joints; the node's transform is ignored. */
        const size_t per_set = (size_t)vcount * 4;
        jsets = bake__malloc(bake__mul_size(per_set * pl->jw_sets, 2 * sizeof(float)));
        if (!jsets) {
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto done;
        }
        float *wsets = jsets + per_set * pl->jw_sets;
        for (uint32_t s = 0; r == BAKE_OK && s < pl->jw_sets; s++) {
            char jn[24], wn[24];
            snprintf(jn, sizeof jn, "JOINTS_%u", s);
            snprintf(wn, sizeof wn, "WEIGHTS_%u", s);
            r = read_attr(c, pl, jn, pl->jnt[s], SEM_JOINTS, 4, &dm, jsets + per_set * s);
            if (r == BAKE_OK)
                r = read_attr(c, pl, wn, pl->wgt[s], SEM_WEIGHTS, 4, &dm, wsets + per_set * s);
        }
        if (r == BAKE_OK)
            r = gltf_skin_instance(c, pl, jsets, wsets, pl->skin == c->kept_skin, oc->vbase, m, pos, nrm, tan,
                                   m->comb ? m->comb + 3 * (size_t)oc->vbase : NULL);
        if (r != BAKE_OK)
            goto done;
    } else {
        gltf_xform_apply(&x, vcount, pos, nrm, tan);
    }

    /* Indices as the primitive lists them, then triangles by mode. A list of triangles is read
     * straight into the mesh's indices (then shifted and turned in place): no scratch copy. */
    uint32_t *tri = m->indices + 3 * (size_t)oc->tbase;
    const int in_place = !pl->draco && pl->indices >= 0 && pl->mode == BAKE_GLTF_TRIANGLES &&
                         pl->icount == 3 * pl->tris;
    if (pl->draco) {
        raw = dm.faces;
        dm.faces = NULL;
    } else if (pl->indices >= 0) {
        raw = in_place ? tri : bake__malloc(bake__mul_size(pl->icount, sizeof *raw));
        raw_is_tri = in_place;
        if (!raw) {
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto done;
        }
        acc_view v;
        r = gltf_check_accessor(c, pl->mi, pl->pi, pl->indices, SEM_INDICES, 1, 0, &v);
        if (r == BAKE_OK)
            r = gltf_read_u32(c, pl->mi, pl->pi, pl->indices, &v, raw);
        if (r != BAKE_OK)
            goto done;
    }
    if (raw)
        for (uint64_t i = 0; i < pl->icount; i++)
            if (raw[i] >= vcount) {
                r = bake__error_set(c->err, BAKE_ERR_DATA,
                                   PFX "index %u (entry %llu of accessor %lld) is out of range: "
                                   "the primitive has %u vertices",
                                   c->name, pl->mi, pl->pi, raw[i], (unsigned long long)i,
                                   (long long)pl->indices, vcount);
                goto done;
            }
    const int flip = x.det < 0; /* a mirroring transform turns the winding around */
    for (uint64_t t = 0; t < pl->tris; t++) { /* in place: triangle t reads only its own three */
        uint64_t k[3];
        if (pl->mode == BAKE_GLTF_TRIANGLES) {
            k[0] = 3 * t, k[1] = 3 * t + 1, k[2] = 3 * t + 2;
        } else if (pl->mode == BAKE_GLTF_TRIANGLE_STRIP) {
            /* p_i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))} */
            k[0] = t, k[1] = t + 1 + t % 2, k[2] = t + 2 - t % 2;
        } else {
            /* fan: p_i = {v_(i+1), v_(i+2), v_0} */
            k[0] = t + 1, k[1] = t + 2, k[2] = 0;
        }
        uint32_t v[3];
        for (int j = 0; j < 3; j++)
            v[j] = (raw ? raw[k[j]] : (uint32_t)k[j]) + oc->vbase;
        tri[3 * t] = v[0];
        tri[3 * t + 1] = flip ? v[2] : v[1];
        tri[3 * t + 2] = flip ? v[1] : v[2];
        m->triangle_primitive[oc->tbase + t] = oc->prim;
    }
    bake_primitive *bp = &m->primitives[oc->prim];
    bp->mesh = (int32_t)pl->mi;
    bp->primitive = (int32_t)pl->pi;
    bp->node = (int32_t)pl->node;
    bp->material = (int32_t)pl->material;
    bp->first_triangle = oc->tbase;
    bp->triangle_count = (uint32_t)pl->tris;
    oc->vbase += vcount;
    oc->tbase += (uint32_t)pl->tris;
    oc->prim++;
done:
    bake_free(jsets);
    if (!raw_is_tri)
        bake_free(raw);
    bake__gltf_draco_mesh_free(&dm);
    return r;
}
