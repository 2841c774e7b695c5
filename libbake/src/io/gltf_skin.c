/* gltf_skin.c — skins (glTF 2.0 §3.7.3): node parents, the skeleton's rest
 * pose, joint order (parents first), inverse bind matrices, and a skinned
 * instance's vertices placed by them. */
#include "gltf_import.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void gltf_skin_states_free(skin_state *s, uint32_t n)
{
    for (uint32_t i = 0; s && i < n; i++) {
        bake_free(s[i].skinning);
        bake_free(s[i].new_index);
        bake_free(s[i].joints);
    }
    bake_free(s);
}

/* Each node's parent (-1 for roots) and depth (its ancestors), refusing a node
 * with two parents and cycles (glTF 2.0 §3.5.2: the nodes form disjoint strict
 * trees). Linear: each node's depth is found once, walking up only to the
 * first node whose depth is known. */
bake_result gltf_node_parents(const ctx *c, int64_t **out, uint32_t **depth_out)
{
    const bake__gltf_doc *d = c->doc;
    int64_t *parent = bake__malloc(bake__mul_size(d->node_count, sizeof *parent));
    uint32_t *depth = bake__malloc(bake__mul_size(d->node_count, sizeof *depth));
    uint32_t *path = bake__malloc(bake__mul_size(d->node_count, sizeof *path));
    if (!parent || !depth || !path) {
        bake_free(parent);
        bake_free(depth);
        bake_free(path);
        return bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
    }
    bake_result r = BAKE_OK;
    for (uint32_t n = 0; n < d->node_count; n++)
        parent[n] = -1;
    for (uint32_t n = 0; r == BAKE_OK && n < d->node_count; n++)
        for (uint32_t k = 0; r == BAKE_OK && k < d->nodes[n].child_count; k++) {
            int ch = d->nodes[n].children[k];
            if (ch < 0 || (uint32_t)ch >= d->node_count)
                r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %u: child %d does not exist",
                                   c->name, n, ch);
            else if ((uint32_t)ch == n)
                r = bake__error_set(c->err, BAKE_ERR_DATA,
                                   "%s: node %u lists itself as a child (a cycle in the node hierarchy)",
                                   c->name, n);
            else if (parent[ch] >= 0)
                r = bake__error_set(c->err, BAKE_ERR_DATA,
                                   "%s: node %d has two parents (nodes %lld and %u): the node "
                                   "hierarchy must be a set of disjoint trees",
                                   c->name, ch, (long long)parent[ch], n);
            else
                parent[ch] = n;
        }
    /* depth UINT32_MAX: not known yet; UINT32_MAX - 1: on the walk now (met
     * again, the walk has gone round a cycle) */
    const uint32_t unknown = UINT32_MAX, walking = UINT32_MAX - 1;
    for (uint32_t n = 0; n < d->node_count; n++)
        depth[n] = unknown;
    for (uint32_t n = 0; r == BAKE_OK && n < d->node_count; n++) {
        uint32_t len = 0;
        int64_t p = n;
        while (p >= 0 && depth[p] == unknown) {
            depth[p] = walking;
            path[len++] = (uint32_t)p;
            p = parent[p];
        }
        if (p >= 0 && depth[p] == walking) {
            r = bake__error_set(c->err, BAKE_ERR_DATA,
                               "%s: node %lld: the node hierarchy has a cycle through it", c->name,
                               (long long)p);
            break;
        }
        uint32_t dd = p >= 0 ? depth[p] + 1 : 0;
        while (len > 0)
            depth[path[--len]] = dd++;
    }
    bake_free(path);
    if (r != BAKE_OK) {
        bake_free(parent);
        bake_free(depth);
        return r;
    }
    *out = parent;
    *depth_out = depth;
    return BAKE_OK;
}

/* The product of the local matrices of node `from`'s ancestors below `stop`
 * (exclusive; -1: up to the root), times from's own when with_self. */
static bake_result chain_matrix(const ctx *c, const int64_t *parent, int64_t from, int64_t stop,
                                int with_self, double out[16])
{
    double acc[16], local[16];
    gltf_mat_identity(acc);
    int64_t n = with_self ? from : parent[from];
    while (n >= 0 && n != stop) {
        bake_result r = gltf_node_local(c, n, local);
        if (r != BAKE_OK)
            return r;
        gltf_mat_mul(local, acc, acc); /* ancestors multiply from the left */
        n = parent[n];
    }
    memcpy(out, acc, sizeof acc);
    return BAKE_OK;
}

/* Whether v keeps its meaning as a 32-bit float (the asset's SKIN is f32):
 * finite, and not a non-zero value that underflows to a subnormal or zero. */
static int f32_fits(double v)
{
    const float f = (float)v;
    return isfinite(f) && (v == 0 || fabsf(f) >= FLT_MIN);
}

static int f32_fits_all(const double *v, int n)
{
    for (int k = 0; k < n; k++)
        if (!f32_fits(v[k]))
            return 0;
    return 1;
}

/* A node's rest translation, rotation and scale (a matrix is decomposed; glTF
 * 2.0 §3.5.3: animated nodes use TRS, so a matrix is a rest pose only). */
static bake_result node_trs(const ctx *c, int64_t ni, float t[3], float q[4], float s[3])
{
    const bake__gltf_node *n = &c->doc->nodes[ni];
    double m[16];
    bake_result r = gltf_node_local(c, ni, m);
    if (r != BAKE_OK)
        return r;
    if (!n->matrix_len) {
        double tt[3] = {0, 0, 0}, ss[3] = {1, 1, 1}, qq[4] = {0, 0, 0, 1};
        if (n->translation_len)
            memcpy(tt, n->translation, sizeof tt);
        if (n->scale_len)
            memcpy(ss, n->scale, sizeof ss);
        if (n->rotation_len)
            memcpy(qq, n->rotation, sizeof qq);
        double ql = sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
        if (!(ql > 0.0) || !isfinite(ql))
            return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: rotation is not a unit quaternion",
                                  c->name, (long long)ni);
        for (int k = 0; k < 3; k++) {
            t[k] = (float)tt[k];
            s[k] = (float)ss[k];
        }
        for (int k = 0; k < 4; k++)
            q[k] = (float)(qq[k] / ql);
    } else {
        double sc[3];
        for (int col = 0; col < 3; col++)
            sc[col] = sqrt(m[col * 4] * m[col * 4] + m[col * 4 + 1] * m[col * 4 + 1] +
                           m[col * 4 + 2] * m[col * 4 + 2]);
        const double det = m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
                           m[8] * (m[1] * m[6] - m[5] * m[2]);
        if (det < 0)
            sc[0] = -sc[0];
        if (!(sc[0] != 0 && sc[1] != 0 && sc[2] != 0))
            return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: matrix has a zero scale",
                                  c->name, (long long)ni);
        double R[9];
        for (int col = 0; col < 3; col++)
            for (int row = 0; row < 3; row++)
                R[col * 3 + row] = m[col * 4 + row] / sc[col];
        /* rotation matrix (column-major) to quaternion (Shepperd) */
        double w, x, y, z, tr = R[0] + R[4] + R[8];
        if (tr > 0) {
            double k = 2 * sqrt(tr + 1);
            w = k / 4, x = (R[5] - R[7]) / k, y = (R[6] - R[2]) / k, z = (R[1] - R[3]) / k;
        } else if (R[0] > R[4] && R[0] > R[8]) {
            double k = 2 * sqrt(1 + R[0] - R[4] - R[8]);
            w = (R[5] - R[7]) / k, x = k / 4, y = (R[3] + R[1]) / k, z = (R[6] + R[2]) / k;
        } else if (R[4] > R[8]) {
            double k = 2 * sqrt(1 + R[4] - R[0] - R[8]);
            w = (R[6] - R[2]) / k, x = (R[3] + R[1]) / k, y = k / 4, z = (R[7] + R[5]) / k;
        } else {
            double k = 2 * sqrt(1 + R[8] - R[0] - R[4]);
            w = (R[1] - R[3]) / k, x = (R[6] + R[2]) / k, y = (R[7] + R[5]) / k, z = k / 4;
        }
        double ql = sqrt(w * w + x * x + y * y + z * z);
        q[0] = (float)(x / ql), q[1] = (float)(y / ql), q[2] = (float)(z / ql), q[3] = (float)(w / ql);
        for (int k = 0; k < 3; k++) {
            t[k] = (float)m[12 + k];
            s[k] = (float)sc[k];
        }
    }
    for (int k = 0; k < 3; k++)
        if (!isfinite(t[k]) || !f32_fits(s[k]))
            return bake__error_set(c->err, BAKE_ERR_DATA,
                                  "%s: node %lld: translation or scale is not finite in 32-bit floats",
                                  c->name, (long long)ni);
    const double ql = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    if (!(fabs(ql - 1) <= 1e-3))
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: rotation is not a unit quaternion",
                              c->name, (long long)ni);
    return BAKE_OK;
}


/* The inverse of an affine column-major matrix; 0 when it is singular or not finite. */
static int affine_inverse(const double m[16], double out[16])
{
    const double a = m[0], b = m[4], cc = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + cc * (d * h - e * g);
    if (!isfinite(det) || fabs(det) < 1e-300)
        return 0;
    const double inv[9] = {/* row-major inverse of the 3x3 part */
                           (e * i - f * h) / det,  (cc * h - b * i) / det, (b * f - cc * e) / det,
                           (f * g - d * i) / det,  (a * i - cc * g) / det, (cc * d - a * f) / det,
                           (d * h - e * g) / det,  (b * g - a * h) / det,  (a * e - b * d) / det};
    memset(out, 0, 16 * sizeof *out);
    for (int row = 0; row < 3; row++) {
        for (int col = 0; col < 3; col++)
            out[col * 4 + row] = inv[row * 3 + col];
        out[12 + row] = -(inv[row * 3] * m[12] + inv[row * 3 + 1] * m[13] + inv[row * 3 + 2] * m[14]);
    }
    out[15] = 1;
    for (int k = 0; k < 16; k++)
        if (!isfinite(out[k]))
            return 0;
    return 1;
}

/* For a chain product (chain_matrix's) that does not fit in 32-bit floats:
 * the node whose local matrix first takes the product up the chain (or, when
 * inverse, its inverse) out of that range; -1 when none does. */
static int64_t chain_culprit(const ctx *c, const int64_t *parent, int64_t from, int64_t stop,
                             int with_self, int inverse)
{
    double acc[16], local[16], inv[16];
    gltf_mat_identity(acc);
    for (int64_t n = with_self ? from : parent[from]; n >= 0 && n != stop; n = parent[n]) {
        if (gltf_node_local(c, n, local) != BAKE_OK)
            return n;
        gltf_mat_mul(local, acc, acc);
        if (!f32_fits_all(acc, 16) || (inverse && (!affine_inverse(acc, inv) || !f32_fits_all(inv, 16))))
            return n;
    }
    return -1;
}

/* Checks skin si and computes its skinning matrices and joint order. */
bake_result gltf_skin_prepare(const ctx *c, const int64_t *parent, const uint32_t *node_depth,
                              int64_t si, skin_state *st)
{
    const bake__gltf_doc *d = c->doc;
    const bake__gltf_skin *sk = &d->skins[si];
    const uint32_t J = sk->joint_count;
    if (J == 0)
        return bake__error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld has no joints", c->name, (long long)si);
    if (J > BAKE_MAX_JOINTS)
        return bake__error_set(c->err, BAKE_ERR_UNSUPPORTED, "%s: skin %lld has %u joints, more than %u",
                              c->name, (long long)si, J, BAKE_MAX_JOINTS);
    int32_t *joint_of = bake__malloc(bake__mul_size(d->node_count, sizeof *joint_of));
    uint32_t *depth = bake__calloc(J, sizeof *depth);
    float *ib = NULL;
    st->skinning = bake__malloc(bake__mul_size(J, 16 * sizeof(double)));
    st->new_index = bake__malloc(bake__mul_size(J, sizeof *st->new_index));
    st->joints = bake__calloc(J, sizeof *st->joints);
    st->joint_count = J;
    bake_result r = BAKE_OK;
    if (!joint_of || !depth || !st->skinning || !st->new_index || !st->joints) {
        r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto done;
    }
    for (uint32_t n = 0; n < d->node_count; n++)
        joint_of[n] = -1;
    for (uint32_t k = 0; k < J; k++) {
        int n = sk->joints[k];
        if (n < 0 || (uint32_t)n >= d->node_count) {
            r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld: joint %u: node %d does not exist",
                               c->name, (long long)si, k, n);
            goto done;
        }
        if (joint_of[n] >= 0) {
            r = bake__error_set(c->err, BAKE_ERR_DATA, "%s: skin %lld: node %d is joint %d and joint %u",
                               c->name, (long long)si, n, joint_of[n], k);
            goto done;
        }
        /* the scene walk's depth limit, also for joints outside the scene:
         * it bounds each joint's walk up to its ancestors */
        if (node_depth[n] > GLTF_MAX_NODE_DEPTH) {
            r = bake__error_set(c->err, BAKE_ERR_UNSUPPORTED,
                               "%s: skin %lld: joint %u: node hierarchy deeper than %u at node %d",
                               c->name, (long long)si, k, GLTF_MAX_NODE_DEPTH, n);
            goto done;
        }
        joint_of[n] = (int32_t)k;
    }
    if (sk->inverse_bind_matrices >= 0) {
        char what[64];
        snprintf(what, sizeof what, "skin %lld inverseBindMatrices", (long long)si);
        uint64_t n = 0;
        r = gltf_read_data(c, what, sk->inverse_bind_matrices, 16, 1, 0, &n, &ib);
        if (r != BAKE_OK)
            goto done;
        if (n < J) {
            r = bake__error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: inverseBindMatrices accessor %lld has %llu matrices for %u joints",
                               c->name, (long long)si, (long long)sk->inverse_bind_matrices,
                               (unsigned long long)n, J);
            goto done;
        }
    }
    /* per joint: parent joint, base (non-joint nodes between), rest TRS, skinning matrix */
    int32_t *parent_joint = bake__malloc(bake__mul_size(J, sizeof *parent_joint));
    if (!parent_joint) {
        r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        goto done;
    }
    for (uint32_t k = 0; r == BAKE_OK && k < J; k++) {
        const int64_t node = sk->joints[k];
        int64_t up = parent[node];
        while (up >= 0 && joint_of[up] < 0)
            up = parent[up];
        parent_joint[k] = up >= 0 ? joint_of[up] : -1;
        bake_joint *o = &st->joints[k]; /* file order for now */
        double base[16], world[16], inv[16];
        r = chain_matrix(c, parent, node, up, 0, base);
        if (r == BAKE_OK)
            r = chain_matrix(c, parent, node, -1, 1, world);
        if (r == BAKE_OK)
            r = node_trs(c, node, o->translation, o->rotation, o->scale);
        if (r != BAKE_OK)
            break;
        for (int e = 0; e < 16; e++) {
            o->base[e] = (float)base[e];
            inv[e] = ib ? ib[16 * (size_t)k + e] : (e % 5 == 0 ? 1.0 : 0.0);
        }
        gltf_mat_mul(world, inv, st->skinning + 16 * (size_t)k);
        /* The vertices are baked in the rest pose, so the asset's inverse bind matrix is
         * the inverse of the rest world matrix: the rest pose skins onto itself (FORMAT.md
         * "SKIN"); the file's bind matrices live on in the baked vertices. */
        double rest_inv[16];
        if (!affine_inverse(world, rest_inv)) {
            r = bake__error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: joint %u (node %lld): its rest transform cannot be inverted "
                               "(a zero or non-finite scale)",
                               c->name, (long long)si, k, (long long)node);
            break;
        }
        for (int e = 0; e < 16; e++)
            o->inverse_bind[e] = (float)rest_inv[e];
        /* FORMAT.md "SKIN": the asset holds these as 32-bit floats, which the
         * reader takes only finite: a scale along the chain that overflows
         * (or underflows) them is the file's, named here rather than written */
        const int base_bad = !f32_fits_all(base, 16), inv_bad = !f32_fits_all(rest_inv, 16);
        if (base_bad || inv_bad) {
            int64_t at = base_bad ? chain_culprit(c, parent, node, up, 0, 0)
                                  : chain_culprit(c, parent, node, -1, 1, 1);
            r = bake__error_set(c->err, BAKE_ERR_DATA,
                               "%s: skin %lld: joint %u (node %lld): its %s does not fit in "
                               "32-bit floats: the scale along its node chain is too large or too "
                               "small at node %lld",
                               c->name, (long long)si, k, (long long)node,
                               base_bad ? "base matrix (the nodes between it and its parent joint)"
                                        : "inverse bind matrix (the inverse of its rest transform)",
                               (long long)(at >= 0 ? at : node));
            break;
        }
    }
    /* depth = joint ancestors (acyclic: node_parents checked), then parents first, stable */
    uint32_t maxd = 0;
    for (uint32_t k = 0; r == BAKE_OK && k < J; k++) {
        uint32_t dd = 0;
        for (int32_t p = parent_joint[k]; p >= 0; p = parent_joint[p])
            dd++;
        depth[k] = dd;
        maxd = dd > maxd ? dd : maxd;
    }
    if (r == BAKE_OK) {
        uint32_t next = 0;
        for (uint32_t dd = 0; dd <= maxd; dd++)
            for (uint32_t k = 0; k < J; k++)
                if (depth[k] == dd)
                    st->new_index[k] = next++;
        bake_joint *sorted = bake__malloc(bake__mul_size(J, sizeof *sorted));
        if (!sorted) {
            r = bake__error_set(c->err, BAKE_ERR_NOMEM, "%s: out of memory", c->name);
        } else {
            for (uint32_t k = 0; k < J; k++) {
                sorted[st->new_index[k]] = st->joints[k];
                sorted[st->new_index[k]].parent =
                    parent_joint[k] >= 0 ? (int32_t)st->new_index[parent_joint[k]] : -1;
            }
            bake_free(st->joints);
            st->joints = sorted;
            st->ready = 1;
        }
    }
    bake_free(parent_joint);
done:
    bake_free(ib);
    bake_free(depth);
    bake_free(joint_of);
    return r;
}


/* A skinned instance's vertices in the rest pose, and (kept) its joints and weights. */
/* A comb vector (object space, its length the lean's sine) into the rest pose: the blend's
 * linear part, as a tangent, its own length kept. */
static void skin_comb(const double M[16], float *q)
{
    const double x = q[0], y = q[1], z = q[2], len = sqrt(x * x + y * y + z * z);
    if (!(len > 0))
        return;
    double o[3];
    for (int k = 0; k < 3; k++)
        o[k] = M[k] * x + M[4 + k] * y + M[8 + k] * z;
    const double ol = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
    for (int k = 0; k < 3; k++)
        q[k] = ol > 0 && isfinite(ol) ? (float)(o[k] * len / ol) : 0.0f;
}

bake_result gltf_skin_instance(const ctx *c, const plan *pl, const float *jsets, const float *wsets,
                               int keep, uint32_t vbase, bake_mesh *m, float *pos, float *nrm, float *tan,
                               float *comb)
{
    const skin_state *st = &c->skins[pl->skin];
    const uint32_t vcount = (uint32_t)pl->vcount;
    for (uint32_t v = 0; v < vcount; v++) {
        uint32_t jn[4 * GLTF_MAX_JOINT_SETS];
        double wt[4 * GLTF_MAX_JOINT_SETS];
        uint32_t n = 0;
        for (uint32_t s = 0; s < pl->jw_sets; s++)
            for (int k = 0; k < 4; k++) {
                const float jf = jsets[((size_t)s * vcount + v) * 4 + k];
                const float wf = wsets[((size_t)s * vcount + v) * 4 + k];
                if (!(jf >= 0) || jf != floorf(jf) || jf >= (float)st->joint_count)
                    return bake__error_set(c->err, BAKE_ERR_DATA,
                                          PFX "vertex %u: JOINTS_%u names joint %g, skin %lld has %u joints",
                                          c->name, pl->mi, pl->pi, v, s, (double)jf, (long long)pl->skin,
                                          st->joint_count);
                if (!(wf >= 0) || !isfinite(wf))
                    return bake__error_set(c->err, BAKE_ERR_DATA,
                                          PFX "vertex %u: WEIGHTS_%u holds %g (weights are finite and not negative)",
                                          c->name, pl->mi, pl->pi, v, s, (double)wf);
                if (wf == 0)
                    continue;
                uint32_t j = (uint32_t)jf, q = 0;
                while (q < n && jn[q] != j)
                    q++;
                if (q == n) {
                    jn[n] = j;
                    wt[n++] = 0;
                }
                wt[q] += wf;
            }
        /* the strongest 4 (selection by weight, ties to the earlier) */
        for (uint32_t a = 0; a < n && a < 4; a++) {
            uint32_t best = a;
            for (uint32_t b = a + 1; b < n; b++)
                if (wt[b] > wt[best])
                    best = b;
            uint32_t tj = jn[a];
            double tw = wt[a];
            jn[a] = jn[best], wt[a] = wt[best];
            jn[best] = tj, wt[best] = tw;
        }
        if (n > 4)
            n = 4;
        double sum = 0;
        for (uint32_t a = 0; a < n; a++)
            sum += wt[a];
        if (!(sum > 0)) { /* no influence: the first joint the vertex names holds it */
            n = 1;
            jn[0] = (uint32_t)jsets[(size_t)v * 4];
            wt[0] = sum = 1;
        }
        double M[16] = {0};
        for (uint32_t a = 0; a < n; a++) {
            wt[a] /= sum;
            const double *S = st->skinning + 16 * (size_t)jn[a];
            for (int e = 0; e < 16; e++)
                M[e] += wt[a] * S[e];
        }
        if (keep) {
            for (uint32_t a = 0; a < 4; a++) {
                m->joints[4 * ((size_t)vbase + v) + a] = (uint16_t)(a < n ? st->new_index[jn[a]] : 0);
                m->weights[4 * ((size_t)vbase + v) + a] = a < n ? (float)wt[a] : 0.0f;
            }
        }
        xform x;
        gltf_xform_init(&x, M);
        x.identity = 0;
        gltf_xform_apply(&x, 1, pos + 3 * (size_t)v, nrm ? nrm + 3 * (size_t)v : NULL,
                    tan ? tan + 4 * (size_t)v : NULL);
        if (comb)
            skin_comb(M, comb + 3 * (size_t)v);
    }
    return BAKE_OK;
}
