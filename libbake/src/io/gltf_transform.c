/* gltf_transform.c — node transforms (glTF 2.0 §3.5.3) and what a primitive
 * instance's matrix does to its positions, normals and tangents. */
#include "gltf_import.h"

#include <math.h>
#include <string.h>

/* 4x4 column-major, as glTF stores node.matrix. */
void gltf_mat_identity(double m[16])
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = m[15] = 1.0;
}

void gltf_mat_mul(const double a[16], const double b[16], double out[16])
{
    double r[16];
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + row] * b[col * 4 + k];
            r[col * 4 + row] = s;
        }
    memcpy(out, r, sizeof r);
}

static int mat_is_identity(const double m[16])
{
    double id[16];
    gltf_mat_identity(id);
    return memcmp(m, id, sizeof id) == 0;
}

/* glTF 2.0 §3.5.3 (transformations): matrix, or T * R * S. */
bake_result gltf_node_local(const ctx *c, int64_t ni, double m[16])
{
    const bake__gltf_node *n = &c->doc->nodes[ni];
    gltf_mat_identity(m);
    if (n->matrix_len) {
        if (n->matrix_len != 16)
            return bake__error_set(c->err, BAKE_ERR_DATA, "%s: node %lld: matrix has %u numbers, not 16",
                                  c->name, (long long)ni, n->matrix_len);
        memcpy(m, n->matrix, 16 * sizeof *m);
        return BAKE_OK;
    }
    if ((n->translation_len && n->translation_len != 3) || (n->scale_len && n->scale_len != 3) ||
        (n->rotation_len && n->rotation_len != 4))
        return bake__error_set(c->err, BAKE_ERR_DATA,
                              "%s: node %lld: translation, rotation or scale has the wrong length",
                              c->name, (long long)ni);
    double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
    if (n->translation_len)
        memcpy(t, n->translation, sizeof t);
    if (n->scale_len)
        memcpy(s, n->scale, sizeof s);
    if (n->rotation_len) {
        memcpy(q, n->rotation, sizeof q);
        /* Unit quaternions are required; renormalize what rounding left. */
        double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (len > 0.0 && isfinite(len))
            for (int i = 0; i < 4; i++)
                q[i] /= len;
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double r[9] = {/* column-major rotation from (x, y, z, w) */
                         1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int col = 0; col < 3; col++)
        for (int row = 0; row < 3; row++)
            m[col * 4 + row] = r[col * 3 + row] * s[col];
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    return BAKE_OK;
}

void gltf_xform_init(xform *x, const double m[16])
{
    memcpy(x->m, m, sizeof x->m);
    x->identity = mat_is_identity(m);
    const double a = m[0], b = m[4], cc = m[8];
    const double d = m[1], e = m[5], f = m[9];
    const double g = m[2], h = m[6], i = m[10];
    /* The cofactor matrix C = det(M) * M^-T, defined even when M is singular;
     * listed here column by column, as nrm is stored. */
    const double cof[9] = {e * i - f * h,    -(b * i - cc * h), b * f - cc * e,
                           -(d * i - f * g), a * i - cc * g,    -(a * f - cc * d),
                           d * h - e * g,    -(a * h - b * g),  a * e - b * d};
    x->det = a * (e * i - f * h) - b * (d * i - f * g) + cc * (d * h - e * g);
    const double sign = x->det < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 9; k++)
        x->nrm[k] = sign * cof[k];
}

static void normalize3(float *v)
{
    double l = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]);
    if (l > 0.0) {
        v[0] = (float)(v[0] / l);
        v[1] = (float)(v[1] / l);
        v[2] = (float)(v[2] / l);
    }
}

void gltf_xform_apply(const xform *x, uint32_t n, float *pos, float *nrm, float *tan)
{
    if (x->identity)
        return;
    const double *m = x->m;
    for (uint32_t v = 0; v < n; v++) {
        float *p = pos + 3 * (size_t)v;
        double px = p[0], py = p[1], pz = p[2];
        p[0] = (float)(m[0] * px + m[4] * py + m[8] * pz + m[12]);
        p[1] = (float)(m[1] * px + m[5] * py + m[9] * pz + m[13]);
        p[2] = (float)(m[2] * px + m[6] * py + m[10] * pz + m[14]);
        if (nrm) {
            float *q = nrm + 3 * (size_t)v;
            double nx = q[0], ny = q[1], nz = q[2];
            const double *k = x->nrm;
            q[0] = (float)(k[0] * nx + k[3] * ny + k[6] * nz);
            q[1] = (float)(k[1] * nx + k[4] * ny + k[7] * nz);
            q[2] = (float)(k[2] * nx + k[5] * ny + k[8] * nz);
            normalize3(q);
        }
        if (tan) {
            float *t = tan + 4 * (size_t)v;
            double tx = t[0], ty = t[1], tz = t[2];
            t[0] = (float)(m[0] * tx + m[4] * ty + m[8] * tz);
            t[1] = (float)(m[1] * tx + m[5] * ty + m[9] * tz);
            t[2] = (float)(m[2] * tx + m[6] * ty + m[10] * tz);
            normalize3(t);
            /* A mirroring transform turns the bitangent cross(N, T) * w
             * around relative to the mirrored surface: keep it by flipping w. */
            if (x->det < 0)
                t[3] = -t[3];
        }
    }
}
