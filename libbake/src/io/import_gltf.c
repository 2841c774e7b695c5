/* import_gltf.c — glTF 2.0 (.gltf, .glb, KHR_draco_mesh_compression) into a bake_mesh.
 *
 * The file is untrusted. gltf_container.c checks the GLB container and the
 * JSON, the bridge (gltf_bridge.cpp) turns tinygltf's model into gltf_doc.h,
 * and the importer's parts (gltf_import.h: accessors, transforms, the scene
 * walk, skins, clips, primitives, materials) check every index, size and
 * range they read before reading; this file runs them in order.
 *
 * What is read: every primitive instanced by the default scene (scene 0 when
 * the file names none; every mesh once, untransformed, when it has no
 * scenes), with node transforms applied. Per vertex: POSITION (required),
 * NORMAL, TANGENT and TEXCOORD_0..3. NORMAL and TANGENT are kept only when
 * every instanced primitive has them, so no vertex gets made-up values. UV
 * sets: each leading TEXCOORD_n that at least one instanced primitive has is
 * kept (a textured body beside untextured glass keeps its texture), and the
 * vertices of the primitives without it get NaN in that set: "this vertex
 * has no UV", which validation counts under uv.missing, the layout gives
 * surface charts and the base colour paints with the material's factor.
 * The groom's optional _FUR_COMB (VEC3 float, bake/groom.h) is kept when any
 * instanced primitive has it (0, straight, on the others), carried through the
 * node transform as a direction with its length kept (gltf_primitive.c).
 * Skinned primitives (glTF 2.0 §3.7.3): their vertices are placed in the
 * skeleton's rest pose (v' = sum_i w_i * jointWorld_i * inverseBind_i * v, the
 * mesh node's own transform ignored, as the spec says), and when every
 * instanced primitive is skinned by the same skin its JOINTS_n/WEIGHTS_n (the
 * strongest 4 influences, normalised), its joints (parents before children)
 * and the animation channels on those joints are kept (bake_mesh.skin).
 * Morph targets and channels on other nodes are left out and counted
 * (bake_mesh.left_out).
 */
#include "gltf_import.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bake_result build(const ctx *c0, const char *path, const bake_import_desc *desc,
                         bake_mesh **out)
{
    ctx cc = *c0;
    const ctx *c = &cc;
    int64_t *parent = NULL;
    uint32_t *node_depth = NULL;
    const bake__gltf_doc *d = c->doc;
    for (uint32_t i = 0; i < d->extensions_required_count; i++)
        if (!gltf_extension_supported(d->extensions_required[i]))
            return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                                  "%s: requires extension %s, which furbake does not support",
                                  c->name, d->extensions_required[i]);
    plans ps = {0};
    bake_result r = gltf_collect(c, &ps);
    bake_mesh *m = NULL;
    if (r != BAKE_OK)
        goto fail;
    uint64_t verts = 0, tris = 0, source_verts = 0;
    unsigned want = BAKE_MESH_NORMALS | BAKE_MESH_TANGENTS;
    uint32_t uv_sets = 0; /* the most leading TEXCOORD_n of any instance */
    for (size_t i = 0; i < ps.n; i++) {
        const plan *pl = &ps.p[i];
        verts += pl->vcount;
        tris += pl->tris;
        source_verts += pl->vcount;
        if (pl->nrm < 0)
            want &= ~(unsigned)BAKE_MESH_NORMALS;
        if (pl->tan < 0)
            want &= ~(unsigned)BAKE_MESH_TANGENTS;
        if (pl->uv_count > uv_sets)
            uv_sets = pl->uv_count;
        if (verts > GLTF_MAX_OUT_VERTICES || tris > GLTF_MAX_OUT_TRIANGLES) {
            r = bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                               "%s: the scene has more than %u vertices or triangles", c->name,
                               GLTF_MAX_OUT_VERTICES);
            goto fail;
        }
    }
    if (tris == 0) {
        r = bake__error_set(c->err, BAKE_ERR_EMPTY,
                           "%s: no triangles (%zu primitive instances in the %s)", c->name, ps.n,
                           d->scene_count ? "scene" : "file's meshes");
        goto fail;
    }
    m = bake_mesh_create(path, (uint32_t)verts, (uint32_t)tris, want, uv_sets, (uint32_t)ps.n,
                         d->material_count, d->image_count);
    if (!m) {
        r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto fail;
    }
    m->source_vertex_count = source_verts;
    for (size_t i = 0; i < ps.n && !m->comb; i++)
        if (ps.p[i].comb >= 0 && !(m->comb = bake__malloc(bake__mul_size(m->vertex_count, 3 * sizeof *m->comb)))) {
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
            goto fail;
        }
    /* Skins: every skin an instance uses places its vertices; one skin is kept
     * when every instance is skinned by it. */
    int any_skin = 0;
    cc.kept_skin = ps.n ? ps.p[0].skin : -1;
    for (size_t i = 0; i < ps.n; i++) {
        any_skin |= ps.p[i].skin >= 0;
        if (ps.p[i].skin != cc.kept_skin)
            cc.kept_skin = -1;
        m->left_out.morph_targets += ps.p[i].targets;
    }
    if (any_skin) {
        r = gltf_node_parents(c, &parent, &node_depth);
        if (r == BAKE_OK && !(cc.skins = bake__calloc(d->skin_count, sizeof *cc.skins)))
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        for (size_t i = 0; r == BAKE_OK && i < ps.n; i++)
            if (ps.p[i].skin >= 0 && !cc.skins[ps.p[i].skin].ready)
                r = gltf_skin_prepare(c, parent, node_depth, ps.p[i].skin, &cc.skins[ps.p[i].skin]);
        if (r != BAKE_OK)
            goto fail;
        if (cc.kept_skin < 0) {
            for (uint32_t k = 0; k < d->skin_count; k++)
                m->left_out.skins += cc.skins[k].ready;
        } else {
            m->joints = bake__malloc(bake__mul_size(m->vertex_count, 4 * sizeof *m->joints));
            m->weights = bake__malloc(bake__mul_size(m->vertex_count, 4 * sizeof *m->weights));
            m->skin = bake__calloc(1, sizeof *m->skin);
            if (!m->joints || !m->weights || !m->skin) {
                r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
                goto fail;
            }
            skin_state *st = &cc.skins[cc.kept_skin];
            m->skin->joint_count = st->joint_count;
            m->skin->joints = st->joints;
            st->joints = NULL;
            r = gltf_read_clips(c, cc.kept_skin, st, m);
            if (r != BAKE_OK)
                goto fail;
        }
    }
    if (cc.kept_skin < 0) /* animations only move kept joints */
        for (uint32_t a = 0; a < d->animation_count; a++)
            for (uint32_t k = 0; k < d->animations[a].channel_count; k++) {
                const char *pth = d->animations[a].channels[k].path;
                if (pth && strcmp(pth, "weights") == 0)
                    m->left_out.morph_channels++;
                else
                    m->left_out.other_channels++;
            }
    out_cursor oc = {m, 0, 0, 0};
    for (size_t i = 0; i < ps.n; i++) {
        r = gltf_read_instance(c, &ps.p[i], want, uv_sets, &oc);
        if (r != BAKE_OK)
            goto fail;
    }
    r = gltf_copy_materials(c, m);
    if (r == BAKE_OK)
        r = gltf_copy_images(c, !desc->skip_images, m);
    /* External buffers are files the mesh depends on (depfiles). */
    for (uint32_t i = 0; r == BAKE_OK && i < c->files->count; i++)
        if (bake__mesh_add_file(m, c->files->deps[i]) != BAKE_OK)
            r = BAKE_ERR_NOMEM;
    if (r != BAKE_OK)
        goto fail;
    bake_free(ps.p);
    bake_free(parent);
    bake_free(node_depth);
    gltf_skin_states_free(cc.skins, d->skin_count);
    *out = m;
    return BAKE_OK;
fail:
    bake_free(ps.p);
    bake_free(parent);
    bake_free(node_depth);
    gltf_skin_states_free(cc.skins, d->skin_count);
    bake_mesh_free(m);
    return r;
}

/* tinygltf's only way to a file: a buffer's uri, through the resolver. The
 * bytes are held until the document is loaded (the bridge copies them). */
static bake_result read_buffer_file(void *user, const char *uri, const uint8_t **data,
                                    size_t *size, bake_error *err)
{
    gltf_files *f = user;
    const size_t ml = sizeof GLTF_GLB_BIN_URI - 1;
    if (f->glb_bin && strncmp(uri, GLTF_GLB_BIN_URI, ml) == 0) {
        /* the BIN chunk itself (the pre-pass wrote this uri and the byteLength) */
        char *end = NULL;
        unsigned long long n = strtoull(uri + ml, &end, 10);
        if (end == uri + ml || *end || n > f->glb_bin_size)
            return bake__error_set(err, BAKE_ERR_FORMAT,
                                  "%s: a buffer's byteLength %s is more than the GLB's BIN chunk "
                                  "(%zu bytes)",
                                  f->name, uri + ml, f->glb_bin_size);
        *data = f->glb_bin;
        *size = (size_t)n;
        return BAKE_OK;
    }
    if (f->count == f->cap) {
        uint32_t cap = f->cap ? 2 * f->cap : 4;
        bake__resolved *h = cap < f->cap ? NULL : bake__realloc(f->held, bake__mul_size(cap, sizeof *h));
        char **d = h ? bake__realloc(f->deps, bake__mul_size(cap, sizeof *d)) : NULL;
        if (h)
            f->held = h;
        if (!d)
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", f->name);
        f->deps = d;
        f->cap = cap;
    }
    const bake_import_ref ref = {uri, "", f->name, "buffer uri", GLTF_MAX_FILE_SIZE, 0};
    bake__resolved *h = &f->held[f->count];
    bake_result r = bake__resolve_read(f->res, &ref, h, err);
    if (r != BAKE_OK)
        return r;
    f->deps[f->count++] = h->dep; /* a file the mesh depends on (depfiles) */
    h->dep = NULL;
    *data = h->data;
    *size = h->size;
    return BAKE_OK;
}

/* Hands the buffers' bytes back to the resolver (their names stay). */
static void release_buffers(gltf_files *f)
{
    for (uint32_t i = 0; f->held && i < f->count; i++)
        bake__resolve_release(f->res, &f->held[i]);
    bake_free(f->held);
    f->held = NULL;
}

bake_result bake__import_gltf(const char *source, const uint8_t *file, size_t size,
                             const bake_import_desc *desc, const bake_import_resolver *res,
                             bake_mesh **out, bake_error *err)
{
    *out = NULL;
    const char *name = bake__path_basename(source);
    uint8_t *composed = NULL;
    char *rewritten = NULL;
    gltf_draco_table draco = {0};
    bake__gltf_doc *doc = NULL;
    gltf_files files = {res, name, NULL, 0, NULL, NULL, 0, 0};
    bake_result r = BAKE_OK;

    if (size > GLTF_MAX_FILE_SIZE)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: the file: larger than furbake reads",
                              name);
    /* The container is told by its magic; a .glb that is not one says so. */
    const int binary = gltf_is_glb(file, size);
    const size_t ext_len = strlen(name);
    if (!binary && bake_file_kind_of(source) == BAKE_FILE_GLTF && ext_len >= 4 &&
        (name[ext_len - 1] | 0x20) == 'b' && name[ext_len - 4] == '.') {
        r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a GLB file (bad magic)", name);
        goto done;
    }
    gltf_glb glb = {0};
    const uint8_t *json = file;
    size_t json_size = size;
    if (binary) {
        r = gltf_glb_split(name, file, size, &glb, err);
        if (r != BAKE_OK)
            goto done;
        json = glb.json;
        json_size = glb.json_size;
    }
    size_t rewritten_size = 0;
    /* The BIN chunk reaches tinygltf through read_buffer_file, not in the container. */
    const int glb_bin = binary && glb.has_bin && glb.bin_size > 0;
    if (glb_bin) {
        files.glb_bin = glb.bin;
        files.glb_bin_size = glb.bin_size;
    }
    r = gltf_json_prepass(name, json, json_size, glb_bin, &draco, &rewritten, &rewritten_size,
                          err);
    if (r != BAKE_OK)
        goto done;
    if (rewritten) {
        json = (const uint8_t *)rewritten;
        json_size = rewritten_size;
    }
    const uint8_t *bytes = json;
    size_t bytes_size = json_size;
    if (binary && !rewritten && gltf_glb_is_canonical(file, size, &glb)) {
        bytes = file; /* already canonical: no copy (the BIN chunk is most of a GLB) */
        bytes_size = size;
    } else if (binary) {
        /* tinygltf gets a canonical container: JSON, then BIN if not empty. */
        size_t bin_size = glb.has_bin && !glb_bin ? glb.bin_size : 0;
        r = gltf_glb_compose(name, json, json_size, glb.bin, bin_size, &composed, &bytes_size, err);
        if (r != BAKE_OK)
            goto done;
        bytes = composed;
    }
    r = bake__gltf_doc_load(bytes, bytes_size, binary, read_buffer_file, &files, name, &doc, err);
    release_buffers(&files);
    if (r != BAKE_OK)
        goto done;
    if (doc->mesh_count != draco.mesh_count || (doc->mesh_count && !draco.mesh_first)) {
        r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: meshes could not be read", name);
        goto done;
    }
    for (uint32_t mi = 0; mi < doc->mesh_count; mi++)
        if (doc->meshes[mi].primitive_count != draco.mesh_first[mi + 1] - draco.mesh_first[mi]) {
            r = bake__error_set(err, BAKE_ERR_FORMAT, "%s: mesh %u: primitives could not be read",
                               name, mi);
            goto done;
        }
    ctx c = {name, &files, doc, &draco, err, 0, NULL, -1};
    for (uint32_t i = 0; i < doc->extensions_used_count; i++)
        if (strcmp(doc->extensions_used[i], "KHR_mesh_quantization") == 0)
            c.quantized = 1;
    r = build(&c, source, desc, out);
done:
    release_buffers(&files);
    for (uint32_t i = 0; i < files.count; i++)
        bake_free(files.deps[i]);
    bake_free(files.deps);
    bake__gltf_doc_free(doc);
    gltf_draco_table_free(&draco);
    bake_free(rewritten);
    bake_free(composed);
    return r;
}
