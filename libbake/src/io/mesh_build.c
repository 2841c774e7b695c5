/* mesh_build.c — polygons with per-corner attributes into a bake_mesh.
 *
 * Triangulation. A polygon's plane is the one through its Newell normal
 * (M. E. Newell's method; F. Tampieri, "Newell's Method for Computing the Plane
 * Equation of a Polygon", Graphics Gems III, 1992): robust for non-planar and
 * partly collinear polygons, and its direction follows the polygon's winding,
 * so the polygon projected onto the plane's (u, v) basis (u x v = normal) is
 * counter-clockwise. Convex polygons (no right turn) become a fan. Concave ones
 * are ear-clipped (G. H. Meisters, "Polygons have ears", Amer. Math. Monthly 82,
 * 1975; D. Eberly, "Triangulation by Ear Clipping", Geometric Tools, 2002): a
 * vertex is an ear when it turns left and no other remaining vertex lies in or on
 * the triangle it forms with its neighbours; clip it, repeat. When no ear exists
 * (self-intersecting or degenerate input, NaN), a collinear vertex is clipped if
 * there is one (a zero-area triangle, nothing lost), else any: every polygon of
 * n corners gives exactly n - 2 triangles, in the polygon's winding. Worst case
 * O(n^3) for an n-corner concave polygon; file polygons are small.
 */
#include "mesh_build.h"

#include "asset_ref.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- triangulation ------------------------------------------------------- */

size_t bake__triangulate_work_size(size_t n)
{
    size_t a = bake__mul_size(n, 2 * sizeof(double));
    size_t b = bake__mul_size(n, 2 * sizeof(uint32_t));
    return (a == SIZE_MAX || b == SIZE_MAX || a > SIZE_MAX - b) ? SIZE_MAX : a + b;
}

/* Twice the signed area of 2D triangle (a, b, c): > 0 for a left turn. */
static double cross2(const double *x, const double *y, uint32_t a, uint32_t b, uint32_t c)
{
    return (x[b] - x[a]) * (y[c] - y[a]) - (y[b] - y[a]) * (x[c] - x[a]);
}

void bake__triangulate_polygon(const float *const *pts, uint32_t n, uint32_t *tris, void *work)
{
    uint32_t t = 0;
    if (n < 3)
        return;
    if (n == 3) {
        tris[0] = 0, tris[1] = 1, tris[2] = 2;
        return;
    }
    double *x = work, *y = x + n;
    uint32_t *prev = (uint32_t *)(y + n), *next = prev + n;

    double nrm[3] = {0, 0, 0};
    for (uint32_t i = 0; i < n; i++) {
        const float *a = pts[i], *b = pts[(i + 1) % n];
        nrm[0] += ((double)a[1] - b[1]) * ((double)a[2] + b[2]);
        nrm[1] += ((double)a[2] - b[2]) * ((double)a[0] + b[0]);
        nrm[2] += ((double)a[0] - b[0]) * ((double)a[1] + b[1]);
    }
    double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    int fan = !(len > 0) || !isfinite(len);
    if (!fan) {
        for (int k = 0; k < 3; k++)
            nrm[k] /= len;
        /* u: perpendicular to the normal, built from the axis it leans on least. */
        int k = fabs(nrm[0]) <= fabs(nrm[1]) ? (fabs(nrm[0]) <= fabs(nrm[2]) ? 0 : 2)
                                             : (fabs(nrm[1]) <= fabs(nrm[2]) ? 1 : 2);
        double h[3] = {0, 0, 0};
        h[k] = 1;
        double u[3] = {h[1] * nrm[2] - h[2] * nrm[1], h[2] * nrm[0] - h[0] * nrm[2],
                       h[0] * nrm[1] - h[1] * nrm[0]};
        double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (int j = 0; j < 3; j++)
            u[j] /= ul;
        double v[3] = {nrm[1] * u[2] - nrm[2] * u[1], nrm[2] * u[0] - nrm[0] * u[2],
                       nrm[0] * u[1] - nrm[1] * u[0]};
        for (uint32_t i = 0; i < n; i++) {
            double d[3] = {(double)pts[i][0] - pts[0][0], (double)pts[i][1] - pts[0][1],
                           (double)pts[i][2] - pts[0][2]};
            x[i] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
            y[i] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
        }
        fan = 1;
        for (uint32_t i = 0; i < n && fan; i++)
            if (!(cross2(x, y, (i + n - 1) % n, i, (i + 1) % n) >= 0))
                fan = 0;
    }
    if (fan) {
        for (uint32_t i = 1; i + 1 < n; i++) {
            tris[t++] = 0;
            tris[t++] = i;
            tris[t++] = i + 1;
        }
        return;
    }

    for (uint32_t i = 0; i < n; i++) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    uint32_t remaining = n, i = 0;
    while (remaining > 3) {
        int clipped = 0;
        uint32_t flat = UINT32_MAX;
        for (uint32_t k = 0; k < remaining; k++, i = next[i]) {
            uint32_t a = prev[i], c = next[i];
            double turn = cross2(x, y, a, i, c);
            if (turn == 0 && flat == UINT32_MAX)
                flat = i;
            if (!(turn > 0))
                continue;
            int blocked = 0;
            for (uint32_t j = next[c]; j != a && !blocked; j = next[j]) {
                if ((x[j] == x[a] && y[j] == y[a]) || (x[j] == x[i] && y[j] == y[i]) ||
                    (x[j] == x[c] && y[j] == y[c]))
                    continue; /* a repeated point is not inside its own copy's ear */
                blocked = cross2(x, y, a, i, j) >= 0 && cross2(x, y, i, c, j) >= 0 &&
                          cross2(x, y, c, a, j) >= 0;
            }
            if (!blocked) {
                clipped = 1;
                break;
            }
        }
        if (!clipped && flat != UINT32_MAX)
            i = flat;
        /* clip i (an ear, or the fallback described above) */
        uint32_t a = prev[i], c = next[i];
        tris[t++] = a;
        tris[t++] = i;
        tris[t++] = c;
        next[a] = c;
        prev[c] = a;
        remaining--;
        i = c;
    }
    tris[t++] = prev[i];
    tris[t++] = i;
    tris[t++] = next[i];
}

/* ---- vertex splitting ---------------------------------------------------- */

typedef struct split_ctx {
    const bake__corner_input *in;
    uint64_t *rep;     /* vertex -> a corner that made it */
    uint32_t *table;   /* open addressing: vertex + 1, 0 empty */
    uint64_t mask;
} split_ctx;

static uint32_t fbits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static uint64_t mix(uint64_t h, uint64_t v)
{
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h;
}

static uint64_t corner_hash(const bake__corner_input *in, uint64_t c)
{
    uint64_t h = mix(0x84222325cbf29ce4ull, (uint64_t)in->corner_position[c]);
    if (in->corner_normals)
        for (int k = 0; k < 3; k++)
            h = mix(h, fbits(in->corner_normals[3 * c + (uint64_t)k]));
    for (uint32_t s = 0; s < in->uv_sets; s++)
        for (int k = 0; k < 2; k++)
            h = mix(h, fbits(in->corner_uvs[s][2 * c + (uint64_t)k]));
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return h;
}

static int corner_equal(const bake__corner_input *in, uint64_t a, uint64_t b)
{
    if (in->corner_position[a] != in->corner_position[b])
        return 0;
    if (in->corner_normals &&
        memcmp(&in->corner_normals[3 * a], &in->corner_normals[3 * b], 3 * sizeof(float)) != 0)
        return 0;
    for (uint32_t s = 0; s < in->uv_sets; s++)
        if (memcmp(&in->corner_uvs[s][2 * a], &in->corner_uvs[s][2 * b], 2 * sizeof(float)) != 0)
            return 0;
    return 1;
}

/* ---- the build ----------------------------------------------------------- */

bake_result bake__build_from_corners(const bake__corner_input *in, uint32_t material_count,
                                    uint32_t image_count, bake_mesh **out, bake_error *err)
{
    *out = NULL;
    const char *name = in->name;
    const uint64_t corners = in->face_first[in->face_count];
    if (in->group_count == 0 || in->uv_sets > BAKE_MAX_UV_SETS)
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: bad build request", name);

    /* Pass 1: check indices, count triangles per group, find the largest polygon. */
    uint64_t *group_tris = bake__calloc(in->group_count, sizeof(uint64_t));
    if (!group_tris)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    uint64_t total_tris = 0, max_n = 3;
    bake_result r = BAKE_OK;
    for (uint64_t f = 0; f < in->face_count && r == BAKE_OK; f++) {
        uint64_t first = in->face_first[f], end = in->face_first[f + 1];
        if (end < first || end > corners) {
            r = bake__error_set(err, BAKE_ERR_INTERNAL, "%s: face %llu: bad corner range", name,
                               (unsigned long long)f);
            break;
        }
        for (uint64_t c = first; c < end; c++) {
            int64_t p = in->corner_position[c];
            if (p < 0 || (uint64_t)p >= in->position_count) {
                long long shown = in->one_based ? (long long)p + 1 : (long long)p;
                r = bake__error_set(err, BAKE_ERR_DATA,
                                   "%s: face %llu: vertex index %lld out of range (%llu vertices)",
                                   name, (unsigned long long)f, shown,
                                   (unsigned long long)in->position_count);
                break;
            }
        }
        uint64_t n = end - first;
        if (r != BAKE_OK || n < 3)
            continue;
        if (n > UINT32_MAX / 3) {
            r = bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: face %llu: %llu corners, too many",
                               name, (unsigned long long)f, (unsigned long long)n);
            break;
        }
        uint32_t g = in->face_group ? in->face_group[f] : 0;
        if (g >= in->group_count) {
            r = bake__error_set(err, BAKE_ERR_INTERNAL, "%s: face %llu: bad group", name,
                               (unsigned long long)f);
            break;
        }
        group_tris[g] += n - 2;
        total_tris += n - 2;
        if (n > max_n)
            max_n = n;
        if (total_tris > UINT32_MAX / 3)
            r = bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: more than %u triangles", name,
                               UINT32_MAX / 3);
    }
    if (r != BAKE_OK) {
        bake_free(group_tris);
        return r;
    }

    /* Pass 2: one vertex per distinct corner key, over the corners of real polygons. */
    uint64_t cap = 16;
    while (cap < 2 * corners)
        cap *= 2;
    split_ctx sc = {in, NULL, NULL, cap - 1};
    uint32_t *corner_vertex = bake__malloc(bake__mul_size(corners, sizeof(uint32_t)));
    sc.table = bake__calloc(cap, sizeof(uint32_t));
    sc.rep = bake__malloc(bake__mul_size(corners, sizeof(uint64_t)));
    if (!corner_vertex || !sc.table || !sc.rep)
        r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    uint64_t vertices = 0;
    for (uint64_t f = 0; f < in->face_count && r == BAKE_OK; f++) {
        uint64_t first = in->face_first[f], end = in->face_first[f + 1];
        if (end - first < 3)
            continue;
        for (uint64_t c = first; c < end; c++) {
            uint64_t slot = corner_hash(in, c) & sc.mask;
            for (;;) {
                uint32_t v = sc.table[slot];
                if (v == 0) {
                    if (vertices >= BAKE_MAX_VERTICES) {
                        r = bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: more than %u vertices",
                                           name, BAKE_MAX_VERTICES);
                        break;
                    }
                    sc.rep[vertices] = c;
                    sc.table[slot] = (uint32_t)(vertices + 1);
                    corner_vertex[c] = (uint32_t)vertices++;
                    break;
                }
                if (corner_equal(in, sc.rep[v - 1], c)) {
                    corner_vertex[c] = v - 1;
                    break;
                }
                slot = (slot + 1) & sc.mask;
            }
            if (r != BAKE_OK)
                break;
        }
    }
    bake_free(sc.table);

    bake_mesh *m = NULL;
    if (r == BAKE_OK) {
        m = bake_mesh_create(in->source, (uint32_t)vertices, (uint32_t)total_tris,
                             in->corner_normals ? BAKE_MESH_NORMALS : 0, in->uv_sets,
                             in->group_count, material_count, image_count);
        if (!m)
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }
    if (r == BAKE_OK) {
        m->source_vertex_count = in->source_vertex_count;
        for (uint64_t v = 0; v < vertices; v++) {
            uint64_t c = sc.rep[v];
            memcpy(&m->positions[3 * v], &in->positions[3 * (uint64_t)in->corner_position[c]],
                   3 * sizeof(float));
            if (m->normals)
                memcpy(&m->normals[3 * v], &in->corner_normals[3 * c], 3 * sizeof(float));
            for (uint32_t s = 0; s < in->uv_sets; s++)
                memcpy(&m->uv[s][2 * v], &in->corner_uvs[s][2 * c], 2 * sizeof(float));
        }
        uint64_t at = 0;
        for (uint32_t g = 0; g < in->group_count; g++) {
            m->primitives[g].first_triangle = (uint32_t)at;
            m->primitives[g].triangle_count = (uint32_t)group_tris[g];
            group_tris[g] = at; /* now: the group's write cursor */
            at += m->primitives[g].triangle_count;
        }
    }
    bake_free(sc.rep);

    /* Pass 3: triangulate into each group's slot. */
    const float **pts = NULL;
    uint32_t *tris = NULL;
    void *work = NULL;
    if (r == BAKE_OK) {
        pts = bake__malloc(bake__mul_size(max_n, sizeof *pts));
        tris = bake__malloc(bake__mul_size(max_n, 3 * sizeof(uint32_t)));
        work = bake__malloc(bake__triangulate_work_size(max_n));
        if (!pts || !tris || !work)
            r = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    }
    for (uint64_t f = 0; f < in->face_count && r == BAKE_OK; f++) {
        uint64_t first = in->face_first[f], end = in->face_first[f + 1];
        uint32_t n = (uint32_t)(end - first);
        if (n < 3)
            continue;
        for (uint32_t k = 0; k < n; k++)
            pts[k] = &in->positions[3 * (uint64_t)in->corner_position[first + k]];
        bake__triangulate_polygon(pts, n, tris, work);
        uint32_t g = in->face_group ? in->face_group[f] : 0;
        for (uint32_t t = 0; t < n - 2; t++) {
            uint64_t dst = group_tris[g]++;
            for (int k = 0; k < 3; k++)
                m->indices[3 * dst + (uint64_t)k] = corner_vertex[first + tris[3 * t + (uint32_t)k]];
            m->triangle_primitive[dst] = g;
        }
    }
    bake_free(pts);
    bake_free(tris);
    bake_free(work);
    bake_free(corner_vertex);
    bake_free(group_tris);
    if (r != BAKE_OK) {
        bake_mesh_free(m);
        return r;
    }
    *out = m;
    return BAKE_OK;
}
