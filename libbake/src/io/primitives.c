/* primitives.c — generated UV-mapped sphere and torus.
 *
 * Both are latitude/longitude grids with the seam column duplicated, so the
 * UVs tile [0,1]^2 without overlap; the sphere's poles get one vertex per
 * segment (at the segment's middle u) so no UV triangle is degenerate.
 * Front faces are counter-clockwise seen from outside.
 */
#include "bake/primitives.h"
#include "core.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static const char *const kind_names[BAKE_PRIM_KIND_COUNT_] = {"sphere", "torus"};

bake_primitive_kind bake_primitive_kind_from_name(const char *name)
{
    for (int k = 0; k < BAKE_PRIM_KIND_COUNT_; k++)
        if (name && strcmp(name, kind_names[k]) == 0)
            return (bake_primitive_kind)k;
    return BAKE_PRIM_KIND_COUNT_;
}

const char *bake_primitive_kind_name(bake_primitive_kind kind)
{
    return (unsigned)kind < BAKE_PRIM_KIND_COUNT_ ? kind_names[kind] : "unknown";
}

void bake_primitive_desc_for_triangles(bake_primitive_desc *desc, uint64_t triangles)
{
    /* Both kinds have about segments^2 triangles with rings = segments / 2. */
    double s = sqrt((double)triangles);
    if (s < 4)
        s = 4;
    if (s > 40000)
        s = 40000;
    desc->segments = (uint32_t)(s + 0.5);
    desc->rings = desc->segments / 2;
}

static void put3(float *d, double x, double y, double z)
{
    d[0] = (float)x;
    d[1] = (float)y;
    d[2] = (float)z;
}

static void put_tri(uint32_t *d, uint32_t a, uint32_t b, uint32_t c)
{
    d[0] = a;
    d[1] = b;
    d[2] = c;
}

static bake_mesh *make_sphere(uint32_t S, uint32_t R, double radius)
{
    /* Rows j = 1..R-1 carry S+1 vertices; each pole S vertices. */
    uint64_t nv = (uint64_t)(R - 1) * (S + 1) + 2ull * S;
    uint64_t nt = 2ull * S * (R - 1);
    if (nv > BAKE_MAX_VERTICES || nt > UINT32_MAX / 3)
        return NULL;
    bake_mesh *m = bake_mesh_create("builtin:sphere", (uint32_t)nv, (uint32_t)nt, BAKE_MESH_NORMALS,
                                    1, 1, 1, 0);
    if (!m)
        return NULL;
    uint32_t v = 0;
    const uint32_t top = v;
    for (uint32_t i = 0; i < S; i++, v++) {
        put3(&m->positions[3 * v], 0, radius, 0);
        put3(&m->normals[3 * v], 0, 1, 0);
        m->uv[0][2 * v] = (float)((i + 0.5) / S);
        m->uv[0][2 * v + 1] = 0.0f;
    }
    const uint32_t row0 = v;
    for (uint32_t j = 1; j < R; j++) {
        double theta = PI * j / R;
        for (uint32_t i = 0; i <= S; i++, v++) {
            double phi = 2 * PI * (i % S) / S;
            double x = sin(theta) * cos(phi), y = cos(theta), z = -sin(theta) * sin(phi);
            put3(&m->positions[3 * v], radius * x, radius * y, radius * z);
            put3(&m->normals[3 * v], x, y, z);
            m->uv[0][2 * v] = (float)((double)i / S);
            m->uv[0][2 * v + 1] = (float)((double)j / R);
        }
    }
    const uint32_t bottom = v;
    for (uint32_t i = 0; i < S; i++, v++) {
        put3(&m->positions[3 * v], 0, -radius, 0);
        put3(&m->normals[3 * v], 0, -1, 0);
        m->uv[0][2 * v] = (float)((i + 0.5) / S);
        m->uv[0][2 * v + 1] = 1.0f;
    }
#define ROW(j, i) (row0 + ((j) - 1) * (S + 1) + (i))
    uint32_t *t = m->indices;
    for (uint32_t i = 0; i < S; i++, t += 3)
        put_tri(t, top + i, ROW(1, i), ROW(1, i + 1));
    for (uint32_t j = 1; j + 1 < R; j++)
        for (uint32_t i = 0; i < S; i++) {
            uint32_t a = ROW(j, i), b = ROW(j + 1, i), c = ROW(j + 1, i + 1), d = ROW(j, i + 1);
            put_tri(t, a, b, c);
            put_tri(t + 3, a, c, d);
            t += 6;
        }
    for (uint32_t i = 0; i < S; i++, t += 3)
        put_tri(t, ROW(R - 1, i), bottom + i, ROW(R - 1, i + 1));
#undef ROW
    return m;
}

static bake_mesh *make_torus(uint32_t S, uint32_t R, double major, double minor)
{
    uint64_t nv = (uint64_t)(S + 1) * (R + 1);
    uint64_t nt = 2ull * S * R;
    if (nv > BAKE_MAX_VERTICES || nt > UINT32_MAX / 3)
        return NULL;
    bake_mesh *m = bake_mesh_create("builtin:torus", (uint32_t)nv, (uint32_t)nt, BAKE_MESH_NORMALS,
                                    1, 1, 1, 0);
    if (!m)
        return NULL;
    uint32_t v = 0;
    for (uint32_t j = 0; j <= R; j++) {
        double b = 2 * PI * (j % R) / R;
        for (uint32_t i = 0; i <= S; i++, v++) {
            double a = 2 * PI * (i % S) / S;
            double ring = major + minor * cos(b);
            put3(&m->positions[3 * v], ring * cos(a), minor * sin(b), -ring * sin(a));
            put3(&m->normals[3 * v], cos(b) * cos(a), sin(b), -cos(b) * sin(a));
            m->uv[0][2 * v] = (float)((double)i / S);
            m->uv[0][2 * v + 1] = (float)((double)j / R);
        }
    }
    uint32_t *t = m->indices;
    for (uint32_t j = 0; j < R; j++)
        for (uint32_t i = 0; i < S; i++) {
            uint32_t a = j * (S + 1) + i, d = a + 1, b = a + (S + 1), c = b + 1;
            /* here +i runs towards -z and +j upwards on the outside: (a, d, c) faces out */
            put_tri(t, a, d, c);
            put_tri(t + 3, a, c, b);
            t += 6;
        }
    return m;
}

bake_result bake_primitive_generate(const bake_primitive_desc *desc, bake_mesh **out,
                                    bake_error *err)
{
    if (!desc || !out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_primitive_generate: bad arguments");
    *out = NULL;
    uint32_t S = desc->segments ? desc->segments : 64;
    uint32_t R = desc->rings ? desc->rings : S / 2;
    double radius = desc->radius > 0 ? desc->radius : 1.0;
    if (S < 3 || R < 2 || S > 100000 || R > 100000)
        return bake__error_set(err, BAKE_ERR_ARGUMENT,
                              "builtin:%s: segments %u / rings %u out of range (3..100000, 2..100000)",
                              bake_primitive_kind_name(desc->kind), S, R);
    bake_mesh *m;
    switch (desc->kind) {
    case BAKE_PRIM_SPHERE: m = make_sphere(S, R, radius); break;
    case BAKE_PRIM_TORUS:
        m = make_torus(S, R, radius, desc->minor_radius > 0 ? desc->minor_radius : radius / 3);
        break;
    default: return bake__error_set(err, BAKE_ERR_ARGUMENT, "unknown primitive kind %d", (int)desc->kind);
    }
    if (!m)
        return bake__error_set(err, BAKE_ERR_NOMEM, "builtin:%s: %ux%u: out of memory or too large",
                              bake_primitive_kind_name(desc->kind), S, R);
    m->primitives[0].triangle_count = m->triangle_count;
    m->primitives[0].material = 0;
    bake_mesh_set_string(&m->materials[0].name, bake_primitive_kind_name(desc->kind));
    m->source_vertex_count = m->vertex_count;
    *out = m;
    return BAKE_OK;
}
