/* report_json.c — a bake_report as JSON (schema: docs/validate-report.md). */
#include "bake/validate.h"
#include "core.h"

#include <cJSON.h>
#include <math.h>
#include <string.h>

#ifndef FURBAKE_VERSION
#define FURBAKE_VERSION "0.0.0"
#endif

/* JSON has no NaN/Infinity: those become null. */
static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static void add_num(cJSON *o, const char *k, double v) { cJSON_AddItemToObject(o, k, num(v)); }

static void add_summary(cJSON *o, const char *k, const bake_summary *s)
{
    cJSON *j = cJSON_AddObjectToObject(o, k);
    add_num(j, "min", s->min);
    add_num(j, "max", s->max);
    add_num(j, "p05", s->p05);
    add_num(j, "p50", s->p50);
    add_num(j, "p95", s->p95);
    add_num(j, "mean", s->mean);
    add_num(j, "cv", s->cv);
}

static cJSON *pair(double a, double b)
{
    cJSON *arr = cJSON_CreateArray();
    cJSON_AddItemToArray(arr, num(a));
    cJSON_AddItemToArray(arr, num(b));
    return arr;
}

static cJSON *example_json(bake_check check, const bake_example *e)
{
    cJSON *j = cJSON_CreateObject();
    if (e->triangle >= 0)
        add_num(j, "triangle", (double)e->triangle);
    if (e->other >= 0)
        add_num(j, check == BAKE_CHECK_UV_OVERLAP ? "other_triangle" : "other", (double)e->other);
    if (e->island >= 0)
        add_num(j, "island", (double)e->island);
    if (isfinite(e->value))
        add_num(j, "value", e->value);
    if (isfinite(e->u) && isfinite(e->v))
        cJSON_AddItemToObject(j, "uv", pair(e->u, e->v));
    if (check == BAKE_CHECK_UV_OUTSIDE_FIXABLE)
        cJSON_AddItemToObject(j, "shift", pair(e->shift_u, e->shift_v));
    return j;
}

char *bake_report_to_json(const bake_report *r)
{
    if (!r)
        return NULL;
    cJSON *root = cJSON_CreateObject();
    if (!root)
        return NULL;
    cJSON_AddStringToObject(root, "schema", "furbake.validate/1");
    cJSON *tool = cJSON_AddObjectToObject(root, "tool");
    cJSON_AddStringToObject(tool, "name", "furbake");
    cJSON_AddStringToObject(tool, "version", FURBAKE_VERSION);
    cJSON_AddStringToObject(root, "source", r->source ? r->source : "");
    cJSON_AddStringToObject(root, "result", r->failed ? "fail" : "pass");
    add_num(root, "uv_set", r->uv_set);
    add_num(root, "texture_size", r->texture_size);

    unsigned by_sev[BAKE_SEVERITY_COUNT_] = {0};
    for (uint32_t i = 0; i < r->finding_count; i++)
        if ((unsigned)r->findings[i].severity < BAKE_SEVERITY_COUNT_)
            by_sev[r->findings[i].severity]++;
    cJSON *counts = cJSON_AddObjectToObject(root, "counts");
    add_num(counts, "vertices", r->vertex_count);
    add_num(counts, "triangles", r->triangle_count);
    add_num(counts, "errors", by_sev[BAKE_SEVERITY_ERROR]);
    add_num(counts, "warnings", by_sev[BAKE_SEVERITY_WARNING]);
    add_num(counts, "infos", by_sev[BAKE_SEVERITY_INFO]);

    cJSON *stats = cJSON_AddObjectToObject(root, "stats");
    cJSON *data = cJSON_AddObjectToObject(stats, "data");
    add_num(data, "bad_index_triangles", (double)r->bad_index_triangles);
    add_num(data, "nonfinite_values", (double)r->nonfinite_values);
    add_num(data, "nonfinite_triangles", (double)r->nonfinite_triangles);
    add_num(data, "no_uv_triangles", (double)r->no_uv_triangles);
    add_num(data, "degenerate_uv_triangles", (double)r->degenerate_uv);
    add_num(data, "degenerate_3d_triangles", (double)r->degenerate_3d);
    add_num(data, "flipped_triangles", (double)r->flipped);
    cJSON *outside = cJSON_AddObjectToObject(stats, "outside");
    add_num(outside, "triangles", (double)r->outside_triangles);
    add_num(outside, "islands", (double)r->outside_islands);
    add_num(outside, "fixable_islands", (double)r->fixable_islands);
    cJSON *overlap = cJSON_AddObjectToObject(stats, "overlap");
    add_num(overlap, "pairs", (double)r->overlap_pairs);
    add_num(overlap, "triangles", (double)r->overlap_triangles);
    add_num(overlap, "area", r->overlap_area);
    add_num(overlap, "percent", r->overlap_percent);
    cJSON *cov = cJSON_AddObjectToObject(stats, "coverage");
    add_num(cov, "uv_area", r->uv_area);
    add_num(cov, "covered_fraction", r->coverage);
    add_num(cov, "islands", r->island_count);
    add_num(cov, "min_gutter_texels", r->min_gutter_texels);
    if (r->gutter_islands[0] >= 0)
        cJSON_AddItemToObject(cov, "gutter_islands",
                              pair((double)r->gutter_islands[0], (double)r->gutter_islands[1]));
    add_summary(stats, "stretch", &r->stretch);
    add_summary(stats, "texel_density", &r->texel_density);
    add_num(stats, "world_area", r->world_area);
    cJSON *topo = cJSON_AddObjectToObject(stats, "topology");
    add_num(topo, "welded_vertices", r->welded_vertices);
    add_num(topo, "edges", (double)r->edges);
    add_num(topo, "boundary_edges", (double)r->boundary_edges);
    add_num(topo, "nonmanifold_edges", (double)r->nonmanifold_edges);
    add_num(topo, "nonmanifold_vertices", r->nonmanifold_vertices);
    add_num(topo, "components", r->components);

    /* Islands outside [0,1] are listed whole (the fix needs them); the others are counted. */
    cJSON *islands = cJSON_AddArrayToObject(root, "islands_outside");
    for (uint32_t i = 0; r->islands && i < r->island_count; i++) {
        const bake_island *is = &r->islands[i];
        if (!is->outside)
            continue;
        cJSON *j = cJSON_CreateObject();
        add_num(j, "island", i);
        add_num(j, "triangles", is->triangle_count);
        cJSON_AddItemToObject(j, "uv_min", pair(is->uv_min[0], is->uv_min[1]));
        cJSON_AddItemToObject(j, "uv_max", pair(is->uv_max[0], is->uv_max[1]));
        add_num(j, "uv_area", is->uv_area);
        cJSON_AddBoolToObject(j, "fixable", is->fixable);
        if (is->fixable)
            cJSON_AddItemToObject(j, "shift", pair(is->shift_u, is->shift_v));
        cJSON_AddItemToArray(islands, j);
    }

    cJSON *findings = cJSON_AddArrayToObject(root, "findings");
    for (uint32_t i = 0; i < r->finding_count; i++) {
        const bake_finding *f = &r->findings[i];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "code", bake_check_code(f->check));
        cJSON_AddStringToObject(j, "severity", bake_severity_name(f->severity));
        add_num(j, "count", (double)f->count);
        cJSON_AddStringToObject(j, "message", f->message);
        cJSON *ex = cJSON_AddArrayToObject(j, "examples");
        for (uint32_t k = 0; k < f->example_count; k++)
            cJSON_AddItemToArray(ex, example_json(f->check, &f->examples[k]));
        cJSON_AddItemToArray(findings, j);
    }

    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text)
        return NULL;
    /* Hand back memory the caller frees with bake_free(). */
    size_t n = strlen(text);
    char *out = bake__malloc(n + 1);
    if (out)
        memcpy(out, text, n + 1);
    cJSON_free(text);
    return out;
}
