/* report.c — check codes, severity names, and the bake_report allocation tree. */
#include "bake/validate.h"

#include <string.h>

static const char *const check_codes[BAKE_CHECK_COUNT_] = {
    [BAKE_CHECK_UV_MISSING] = "uv.missing",
    [BAKE_CHECK_INDEX_RANGE] = "mesh.index_range",
    [BAKE_CHECK_NONFINITE] = "mesh.nonfinite",
    [BAKE_CHECK_UV_OUTSIDE_UNFIXABLE] = "uv.outside_unfixable",
    [BAKE_CHECK_UV_OUTSIDE_FIXABLE] = "uv.outside_fixable",
    [BAKE_CHECK_UV_OVERLAP] = "uv.overlap",
    [BAKE_CHECK_UV_FLIPPED] = "uv.flipped",
    [BAKE_CHECK_UV_DEGENERATE] = "uv.degenerate",
    [BAKE_CHECK_MESH_DEGENERATE] = "mesh.degenerate",
    [BAKE_CHECK_TOPO_NONMANIFOLD_EDGE] = "topo.nonmanifold_edges",
    [BAKE_CHECK_TOPO_NONMANIFOLD_VERTEX] = "topo.nonmanifold_vertices",
    [BAKE_CHECK_TOPO_BOUNDARY] = "topo.boundary_edges",
    [BAKE_CHECK_TOPO_COMPONENTS] = "topo.components",
    [BAKE_CHECK_UV_ISLANDS] = "uv.islands",
    [BAKE_CHECK_UV_GUTTER] = "uv.gutter",
    [BAKE_CHECK_UV_COVERAGE] = "uv.coverage",
    [BAKE_CHECK_UV_STRETCH] = "uv.stretch",
    [BAKE_CHECK_UV_TEXEL_DENSITY] = "uv.texel_density",
    [BAKE_CHECK_NO_HAIR_AREA] = "mesh.no_hair_area",
    [BAKE_CHECK_UV_LOW_COVERAGE] = "uv.low_coverage",
};

static const char *const severity_names[BAKE_SEVERITY_COUNT_] = {"info", "warning", "error"};

const char *bake_check_code(bake_check check)
{
    return (unsigned)check < BAKE_CHECK_COUNT_ ? check_codes[check] : "unknown";
}

bake_check bake_check_from_code(const char *code)
{
    for (int c = 0; code && c < BAKE_CHECK_COUNT_; c++)
        if (strcmp(code, check_codes[c]) == 0)
            return (bake_check)c;
    return BAKE_CHECK_COUNT_;
}

const char *bake_severity_name(bake_severity s)
{
    return (unsigned)s < BAKE_SEVERITY_COUNT_ ? severity_names[s] : "unknown";
}

bake_severity bake_severity_from_name(const char *name)
{
    for (int s = 0; name && s < BAKE_SEVERITY_COUNT_; s++)
        if (strcmp(name, severity_names[s]) == 0)
            return (bake_severity)s;
    return BAKE_SEVERITY_COUNT_;
}

const bake_finding *bake_report_finding(const bake_report *report, bake_check check)
{
    for (uint32_t i = 0; report && i < report->finding_count; i++)
        if (report->findings[i].check == check)
            return &report->findings[i];
    return NULL;
}

void bake_report_free(bake_report *r)
{
    if (!r)
        return;
    for (uint32_t i = 0; r->findings && i < r->finding_count; i++)
        bake_free(r->findings[i].examples);
    bake_free(r->findings);
    bake_free(r->triangle_flags);
    bake_free(r->triangle_stretch);
    bake_free(r->triangle_island);
    bake_free(r->islands);
    bake_free(r);
}
