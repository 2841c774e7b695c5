/* meshgen.c — small synthetic meshes for the validation tests. */
#include "meshgen.h"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

mb *mb_new(void)
{
    mb *m = calloc(1, sizeof *m);
    assert_non_null(m);
    return m;
}

uint32_t mb_vertex(mb *m, float x, float y, float z, float u, float v)
{
    assert_true(m->nv < MB_MAX_V);
    uint32_t i = m->nv++;
    m->pos[3 * i] = x;
    m->pos[3 * i + 1] = y;
    m->pos[3 * i + 2] = z;
    m->uv[2 * i] = u;
    m->uv[2 * i + 1] = v;
    m->nrm[3 * i] = 0;
    m->nrm[3 * i + 1] = 0;
    m->nrm[3 * i + 2] = 1;
    return i;
}

void mb_tri(mb *m, uint32_t a, uint32_t b, uint32_t c)
{
    assert_true(m->nt < MB_MAX_T);
    m->idx[3 * m->nt] = a;
    m->idx[3 * m->nt + 1] = b;
    m->idx[3 * m->nt + 2] = c;
    m->nt++;
}

uint32_t mb_grid(mb *m, int nx, int ny, float x0, float y0, float z0, float w, float h, float u0,
                 float v0, float uw, float vh)
{
    uint32_t first = m->nv;
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++)
            mb_vertex(m, x0 + w * (float)i / (float)nx, y0 + h * (float)j / (float)ny, z0,
                      u0 + uw * (float)i / (float)nx, v0 + vh * (float)j / (float)ny);
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            uint32_t a = first + (uint32_t)(j * (nx + 1) + i), b = a + 1,
                     c = a + (uint32_t)(nx + 1) + 1, d = a + (uint32_t)(nx + 1);
            mb_tri(m, a, b, c);
            mb_tri(m, a, c, d);
        }
    return first;
}

void mb_cube(mb *m, float cx, float cy, float cz, float half, int skip_face, float margin,
             float jitter)
{
    /* normal n and axes u, v with u x v = n, so (00, 10, 11, 01) is CCW from outside */
    static const float F[6][3][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},   {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
    };
    static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int f = 0; f < 6; f++) {
        if (f == skip_face)
            continue;
        uint32_t v0 = m->nv;
        float cu = (float)(f % 3) / 3.0f, cv = (float)(f / 3) / 2.0f;
        for (int k = 0; k < 4; k++) {
            float p[3];
            for (int a = 0; a < 3; a++)
                p[a] = F[f][0][a] + corner[k][0] * F[f][1][a] + corner[k][1] * F[f][2][a];
            float u = corner[k][0] < 0 ? cu + margin : cu + 1.0f / 3.0f - margin;
            float v = corner[k][1] < 0 ? cv + margin : cv + 0.5f - margin;
            uint32_t i = mb_vertex(m, cx + half * p[0] + jitter * (float)f, cy + half * p[1],
                                   cz + half * p[2], u, v);
            for (int a = 0; a < 3; a++)
                m->nrm[3 * i + a] = F[f][0][a];
        }
        mb_tri(m, v0, v0 + 1, v0 + 2);
        mb_tri(m, v0, v0 + 2, v0 + 3);
    }
}

bake_mesh *mb_mesh(const mb *m, uint32_t uv_sets)
{
    bake_mesh *mesh = bake_mesh_create("test:synthetic", m->nv, m->nt, BAKE_MESH_NORMALS, uv_sets,
                                       1, 1, 0);
    assert_non_null(mesh);
    memcpy(mesh->positions, m->pos, sizeof(float) * 3 * m->nv);
    memcpy(mesh->normals, m->nrm, sizeof(float) * 3 * m->nv);
    if (uv_sets)
        memcpy(mesh->uv[0], m->uv, sizeof(float) * 2 * m->nv);
    memcpy(mesh->indices, m->idx, sizeof(uint32_t) * 3 * m->nt);
    mesh->primitives[0].triangle_count = m->nt;
    return mesh;
}

bake_report *validate_or_die(const bake_mesh *mesh, const bake_validate_desc *desc)
{
    bake_error err = {0};
    bake_report *r = NULL;
    bake_result res = bake_validate(mesh, desc, &r, &err);
    if (res != BAKE_OK)
        fail_msg("bake_validate: %s", err.message);
    assert_non_null(r);
    return r;
}

int finding_severity(const bake_report *r, bake_check check)
{
    const bake_finding *f = bake_report_finding(r, check);
    return f ? (int)f->severity : -1;
}

uint32_t problem_count(const bake_report *r)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < r->finding_count; i++)
        n += r->findings[i].severity != BAKE_SEVERITY_INFO;
    return n;
}
