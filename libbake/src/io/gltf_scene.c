/* gltf_scene.c — the primitive plans: which accessors each primitive reads,
 * checked, and the scene walk that instances them with their node matrices. */
#include "gltf_import.h"

#include <stdio.h>
#include <string.h>

static int64_t find_attr(const bake__gltf_primitive *p, const char *name)
{
    for (uint32_t i = 0; i < p->attribute_count; i++)
        if (p->attributes[i].name && strcmp(p->attributes[i].name, name) == 0)
            return p->attributes[i].accessor;
    return -1;
}

int gltf_draco_has(const gltf_draco_prim *d, const char *name, uint32_t *id)
{
    for (uint32_t i = 0; d && i < d->attribute_count; i++)
        if (strcmp(d->attributes[i].name, name) == 0) {
            if (id)
                *id = d->attributes[i].id;
            return 1;
        }
    return 0;
}

static const char *mode_name(int64_t mode)
{
    static const char *const names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    return mode >= 0 && mode < 4 ? names[mode] : "unknown";
}

/* Checks primitive (mi, pi) as far as it can without reading its data, and
 * counts its vertices and triangles. */

/* The groom's optional per-vertex comb, glTF attribute _FUR_COMB (bake/groom.h): VEC3 float in
 * the mesh's object space, its length the lean's sine; pl->comb its accessor or -1. */
static bake_result plan_comb(const ctx *c, uint32_t mi, uint32_t pi, const bake__gltf_primitive *p, plan *pl)
{
    acc_view v;
    pl->comb = find_attr(p, "_FUR_COMB");
    if (pl->comb < 0)
        return BAKE_OK;
    bake_result r = gltf_check_accessor(c, mi, pi, pl->comb, SEM_COMB, 3, gltf_draco_has(pl->draco, "_FUR_COMB", NULL), &v);
    if (r == BAKE_OK && v.a->count != pl->vcount)
        r = bake__error_set(c->err, BAKE_ERR_DATA, PFX "accessor %lld (_FUR_COMB) has %llu elements, POSITION has %llu",
                           c->name, mi, pi, (long long)pl->comb, (unsigned long long)v.a->count,
                           (unsigned long long)pl->vcount);
    return r;
}

static bake_result plan_primitive(const ctx *c, uint32_t mi, uint32_t pi, plan *pl)
{
    const bake__gltf_primitive *p = &c->doc->meshes[mi].primitives[pi];
    pl->mi = mi;
    pl->pi = pi;
    pl->mode = p->mode;
    pl->material = p->material;
    const gltf_draco_prim *info = gltf_prim_info(c->draco, mi, pi);
    if (!info)
        return bake__error_set(c->err, BAKE_ERR_INTERNAL, PFX "not in the JSON pre-pass", c->name,
                              mi, pi);
    pl->draco = info->present ? info : NULL;
    if (p->mode >= BAKE_GLTF_POINTS && p->mode <= BAKE_GLTF_LINE_STRIP)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "mode %s (%lld) is not supported: furbake reads TRIANGLES, "
                              "TRIANGLE_STRIP and TRIANGLE_FAN",
                              c->name, mi, pi, mode_name(p->mode), (long long)p->mode);
    if (p->mode < BAKE_GLTF_TRIANGLES || p->mode > BAKE_GLTF_TRIANGLE_FAN)
        return bake__error_set(c->err, BAKE_ERR_DATA, PFX "invalid mode %lld", c->name, mi, pi,
                              (long long)p->mode);
    if (pl->draco && p->mode != BAKE_GLTF_TRIANGLES)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "Draco-compressed primitive with mode %lld (furbake reads "
                              "TRIANGLES)",
                              c->name, mi, pi, (long long)p->mode);
    if (p->material < -1 || p->material >= (int64_t)c->doc->material_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, PFX "material %lld does not exist", c->name,
                              mi, pi, (long long)p->material);

    acc_view v;
    pl->pos = find_attr(p, "POSITION");
    if (pl->pos < 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, PFX "has no POSITION attribute", c->name, mi,
                              pi);
    bake_result r = gltf_check_accessor(c, mi, pi, pl->pos, SEM_POSITION, 3,
                                   gltf_draco_has(pl->draco, "POSITION", NULL), &v);
    if (r != BAKE_OK)
        return r;
    pl->vcount = v.a->count;

    struct {
        const char *name;
        sem s;
        uint32_t comps;
        int64_t *slot;
    } opt[2 + BAKE_MAX_UV_SETS] = {{"NORMAL", SEM_NORMAL, 3, &pl->nrm},
                                   {"TANGENT", SEM_TANGENT, 4, &pl->tan}};
    static const char *const uv_names[BAKE_MAX_UV_SETS] = {"TEXCOORD_0", "TEXCOORD_1",
                                                           "TEXCOORD_2", "TEXCOORD_3"};
    for (int s = 0; s < BAKE_MAX_UV_SETS; s++) {
        opt[2 + s].name = uv_names[s];
        opt[2 + s].s = SEM_TEXCOORD;
        opt[2 + s].comps = 2;
        opt[2 + s].slot = &pl->uv[s];
    }
    pl->uv_count = 0;
    int uv_gap = 0;
    for (int k = 0; k < 2 + BAKE_MAX_UV_SETS; k++) {
        int64_t ai = find_attr(p, opt[k].name);
        *opt[k].slot = ai;
        if (ai < 0) {
            if (k >= 2)
                uv_gap = 1;
            continue;
        }
        r = gltf_check_accessor(c, mi, pi, ai, opt[k].s, opt[k].comps,
                           gltf_draco_has(pl->draco, opt[k].name, NULL), &v);
        if (r != BAKE_OK)
            return r;
        /* glTF 2.0 §3.7.2.1: all attribute accessors of a primitive have the same count. */
        if (v.a->count != pl->vcount)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "accessor %lld (%s) has %llu elements, POSITION has %llu",
                                  c->name, mi, pi, (long long)ai, opt[k].name,
                                  (unsigned long long)v.a->count, (unsigned long long)pl->vcount);
        if (k >= 2 && !uv_gap)
            pl->uv_count++;
    }

    r = plan_comb(c, mi, pi, p, pl);
    if (r != BAKE_OK)
        return r;

    /* Skinning attributes: the leading JOINTS_n/WEIGHTS_n pairs. */
    pl->jw_sets = 0;
    pl->targets = p->target_count;
    for (uint32_t k = 0; k < GLTF_MAX_JOINT_SETS; k++) {
        char jn[24], wn[24];
        snprintf(jn, sizeof jn, "JOINTS_%u", k);
        snprintf(wn, sizeof wn, "WEIGHTS_%u", k);
        int64_t ja = find_attr(p, jn), wa = find_attr(p, wn);
        if (ja < 0 || wa < 0)
            break;
        const int64_t ai[2] = {ja, wa};
        const sem ss[2] = {SEM_JOINTS, SEM_WEIGHTS};
        for (int q = 0; q < 2; q++) {
            r = gltf_check_accessor(c, mi, pi, ai[q], ss[q], 4, gltf_draco_has(pl->draco, q ? wn : jn, NULL), &v);
            if (r != BAKE_OK)
                return r;
            if (v.a->count != pl->vcount)
                return bake__error_set(c->err, BAKE_ERR_DATA,
                                      PFX "accessor %lld (%s) has %llu elements, POSITION has %llu",
                                      c->name, mi, pi, (long long)ai[q], q ? wn : jn,
                                      (unsigned long long)v.a->count, (unsigned long long)pl->vcount);
        }
        pl->jnt[k] = ja;
        pl->wgt[k] = wa;
        pl->jw_sets++;
    }

    /* From the pre-pass, which may have hidden it from tinygltf. */
    pl->indices = info->indices;
    if (pl->draco && pl->indices < 0)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              PFX "Draco-compressed primitive without indices", c->name, mi, pi);
    if (pl->indices >= 0) {
        r = gltf_check_accessor(c, mi, pi, pl->indices, SEM_INDICES, 1, pl->draco != NULL, &v);
        if (r != BAKE_OK)
            return r;
        pl->icount = v.a->count;
    } else {
        pl->icount = pl->vcount;
    }
    /* glTF 2.0 §3.7.2.1 (topology types). Indices past the last whole
     * triangle are ignored, as GL draws them. */
    if (p->mode == BAKE_GLTF_TRIANGLES)
        pl->tris = pl->icount / 3;
    else
        pl->tris = pl->icount >= 3 ? pl->icount - 2 : 0;
    return BAKE_OK;
}

static bake_result add_instances(const ctx *c, plans *ps, uint32_t mi, int64_t node,
                                 int64_t skin, const double m[16])
{
    const bake__gltf_mesh *mesh = &c->doc->meshes[mi];
    for (uint32_t pi = 0; pi < mesh->primitive_count; pi++) {
        if (ps->n >= GLTF_MAX_INSTANCES)
            return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                                  "%s: more than %u primitive instances", c->name,
                                  GLTF_MAX_INSTANCES);
        if (ps->n == ps->cap) {
            size_t cap = ps->cap ? ps->cap * 2 : 16;
            plan *np = bake__realloc(ps->p, bake__mul_size(cap, sizeof *np));
            if (!np)
                return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            ps->p = np;
            ps->cap = cap;
        }
        plan *pl = &ps->p[ps->n];
        memset(pl, 0, sizeof *pl);
        bake_result r = plan_primitive(c, mi, pi, pl);
        if (r != BAKE_OK)
            return r;
        pl->node = node;
        pl->skin = skin;
        if (skin >= 0 && pl->jw_sets == 0)
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  PFX "is skinned by node %lld (skin %lld) but has no JOINTS_0 and "
                                  "WEIGHTS_0",
                                  c->name, mi, pi, (long long)node, (long long)skin);
        memcpy(pl->m, m, sizeof pl->m);
        ps->n++;
    }
    return BAKE_OK;
}

typedef struct walk {
    const ctx *c;
    plans *ps;
    uint8_t *visited;
} walk;

/* glTF 2.0 §3.5.2: nodes form disjoint strict trees. A node reached twice
 * (a cycle, or two parents) is refused, which also bounds the walk by the
 * node count; the depth limit bounds the recursion. */
static bake_result visit(walk *w, int64_t ni, const double parent[16], uint32_t depth)
{
    const ctx *c = w->c;
    if (ni < 0 || ni >= c->doc->node_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld does not exist", c->name,
                              (long long)ni);
    if (w->visited[ni])
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              "%s: node %lld is reached twice (the node hierarchy must be a set "
                              "of disjoint trees)",
                              c->name, (long long)ni);
    if (depth > GLTF_MAX_NODE_DEPTH)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                              "%s: node hierarchy deeper than %u at node %lld", c->name,
                              GLTF_MAX_NODE_DEPTH, (long long)ni);
    w->visited[ni] = 1;
    const bake__gltf_node *n = &c->doc->nodes[ni];
    double local[16], world[16];
    bake_result r = gltf_node_local(c, ni, local);
    if (r != BAKE_OK)
        return r;
    gltf_mat_mul(parent, local, world);
    if (n->mesh >= 0 || n->mesh < -1) {
        if (n->mesh >= c->doc->mesh_count || n->mesh < 0)
            return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: mesh %lld does not exist",
                                  c->name, (long long)ni, (long long)n->mesh);
        /* glTF 2.0 §3.7.3 (skins): the transform of a skinned mesh's node is
         * ignored; its joints place its vertices (read_instance). */
        if (n->skin < -1 || n->skin >= (int64_t)c->doc->skin_count)
            return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: skin %lld does not exist",
                                  c->name, (long long)ni, (long long)n->skin);
        double id[16];
        gltf_mat_identity(id);
        r = add_instances(c, w->ps, (uint32_t)n->mesh, ni, n->skin, n->skin >= 0 ? id : world);
        if (r != BAKE_OK)
            return r;
    }
    for (uint32_t k = 0; k < n->child_count; k++) {
        r = visit(w, n->children[k], world, depth + 1);
        if (r != BAKE_OK)
            return r;
    }
    return BAKE_OK;
}

bake_result gltf_collect(const ctx *c, plans *ps)
{
    const bake__gltf_doc *d = c->doc;
    double id[16];
    gltf_mat_identity(id);
    if (d->scene_count == 0) {
        for (uint32_t mi = 0; mi < d->mesh_count; mi++) {
            bake_result r = add_instances(c, ps, mi, -1, -1, id);
            if (r != BAKE_OK)
                return r;
        }
        return BAKE_OK;
    }
    int64_t si = d->default_scene >= 0 ? d->default_scene : 0;
    if (d->default_scene < -1 || si >= d->scene_count)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: scene %lld does not exist", c->name,
                              (long long)d->default_scene);
    walk w = {c, ps, bake__calloc(d->node_count, 1)};
    if (!w.visited)
        return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    bake_result r = BAKE_OK;
    const bake__gltf_scene *s = &d->scenes[si];
    for (uint32_t k = 0; r == BAKE_OK && k < s->node_count; k++)
        r = visit(&w, s->nodes[k], id, 0);
    bake_free(w.visited);
    return r;
}
