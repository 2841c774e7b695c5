/* bake.c — bake_asset(): a table of stages run in order over one bake__run.
 *
 * Every stage is a function of one signature (bake__run *) -> bake_result that
 * reads what earlier stages left in the run and adds its own part; the driver
 * times each one into bake_stats.seconds[stage] and reports progress the same
 * way for all. Weld and adjacency are built inside validate (on its second
 * thread, beside the UV checks) and timed there. */
#define _POSIX_C_SOURCE 200809L
#include "bake/asset.h"
#include "bake/image.h"
#include "bake/tangents.h"
#include "bake_internal.h"
#include "blocks_internal.h"
#include "layout.h"
#include "seams.h"

#include <cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <xxhash.h>

#ifndef FURBAKE_VERSION
#define FURBAKE_VERSION "0.0.0"
#endif

#define PI 3.14159265358979323846

/* XXH64 of a file's bytes, streamed; 0 with *ok = 0 when it cannot be read. */
static uint64_t hash_file(const char *path, int *ok)
{
    *ok = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    XXH64_state_t *st = XXH64_createState();
    if (!st) {
        fclose(f);
        return 0;
    }
    XXH64_reset(st, 0);
    unsigned char buf[1 << 16];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        XXH64_update(st, buf, n);
    *ok = !ferror(f);
    fclose(f);
    uint64_t h = XXH64_digest(st);
    XXH64_freeState(st);
    return h;
}

/* The META chunk: who made the asset from what, with which options, and what validation said. */
/* META must be UTF-8 (FORMAT.md) but file names are any bytes: each byte that
 * is not part of a well-formed UTF-8 sequence becomes U+FFFD (inside a JSON
 * string, where cJSON put it). Takes text (cJSON's allocation); returns a
 * bake__malloc'd copy or NULL. */
static char *utf8_clean(char *text)
{
    size_t n = strlen(text);
    char *out = n < (SIZE_MAX - 1) / 3 ? bake__malloc(3 * n + 1) : NULL;
    if (out) {
        size_t k = 0;
        const unsigned char *p = (const unsigned char *)text, *e = p + n;
        while (p < e) {
            unsigned char c = *p;
            size_t len = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3
                       : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
            if (len > (size_t)(e - p))
                len = 0;
            for (size_t i = 1; i < len; i++)
                if ((p[i] & 0xC0) != 0x80)
                    len = 0;
            if (len > 1 && ((c == 0xE0 && p[1] < 0xA0) || (c == 0xED && p[1] > 0x9F) ||
                            (c == 0xF0 && p[1] < 0x90) || (c == 0xF4 && p[1] > 0x8F)))
                len = 0;
            if (len) {
                memcpy(out + k, p, len);
                k += len;
                p += len;
            } else {
                memcpy(out + k, "\xEF\xBF\xBD", 3);
                k += 3;
                p++;
            }
        }
        out[k] = 0;
    }
    cJSON_free(text);
    return out;
}

static char *meta_json(const bake_mesh *mesh, const bake_desc *d, const bake_hair_map *hair,
                       const bake_groom *groom, const bake_report *report, const bake_stats *stats)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *tool = cJSON_AddObjectToObject(root, "tool");
    cJSON_AddStringToObject(tool, "name", "furbake");
    cJSON_AddStringToObject(tool, "version", FURBAKE_VERSION);
    cJSON *src = cJSON_AddObjectToObject(root, "source");
    const char *slash = strrchr(mesh->source, '/');
    cJSON_AddStringToObject(src, "file", slash ? slash + 1 : mesh->source);
    int ok = 0;
    uint64_t h = hash_file(mesh->source, &ok);
    if (ok) {
        char hex[17];
        snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
        cJSON_AddStringToObject(src, "xxh64", hex);
    }
    cJSON_AddNumberToObject(src, "vertices", (double)mesh->source_vertex_count);
    cJSON *opt = cJSON_AddObjectToObject(root, "bake");
    cJSON_AddNumberToObject(opt, "uv_set", d->uv_set);
    cJSON_AddNumberToObject(opt, "density", hair->density);
    cJSON_AddNumberToObject(opt, "length", hair->hair_length);
    cJSON_AddNumberToObject(opt, "length_variation", d->hair.length_variation);
    cJSON_AddNumberToObject(opt, "hair_radius", hair->hair_radius);
    cJSON_AddNumberToObject(opt, "taper", d->hair.taper);
    cJSON_AddNumberToObject(opt, "seed", (double)d->hair.seed);
    cJSON_AddNumberToObject(opt, "hair_size", hair->size);
    cJSON_AddNumberToObject(opt, "base_size", stats->base_size);
    cJSON_AddNumberToObject(opt, "fin_segments", d->fin_segments);
    cJSON_AddNumberToObject(opt, "weld_epsilon", d->weld_epsilon);
    cJSON_AddBoolToObject(opt, "keep_nonmanifold_fins", d->keep_nonmanifold_fins);
    cJSON_AddBoolToObject(opt, "fix_tiles", d->fix_tiles);
    cJSON_AddBoolToObject(opt, "forced", d->force && report->failed);
    cJSON_AddBoolToObject(opt, "regen_tangents", d->regen_tangents);
    bake__groom_meta(opt, &d->groom, &d->hair, groom);
    /* The layout as made, not the mode asked for: a mesh that passes bakes to the
     * same bytes under auto and mesh. */
    cJSON_AddItemToObject(opt, "fur_uv", bake__fur_uv_describe(stats));
    cJSON *res = cJSON_AddObjectToObject(root, "result");
    cJSON_AddNumberToObject(res, "hairs", (double)hair->hair_count);
    cJSON_AddNumberToObject(res, "fins", stats->fins);
    cJSON_AddNumberToObject(res, "edges", stats->edges);
    cJSON_AddNumberToObject(res, "boundary_edges", stats->boundary_edges);
    cJSON_AddNumberToObject(res, "nonmanifold_edges", stats->nonmanifold_edges);
    cJSON_AddNumberToObject(res, "split_vertices", stats->split_vertices);
    cJSON_AddNumberToObject(res, "fixed_islands", stats->fixed_islands);
    cJSON *val = cJSON_AddObjectToObject(root, "validation");
    cJSON_AddStringToObject(val, "result", report->failed ? "fail" : "pass");
    cJSON_AddNumberToObject(val, "islands", report->island_count);
    cJSON_AddNumberToObject(val, "coverage", report->coverage);
    cJSON_AddNumberToObject(val, "overlap_percent", report->overlap_percent);
    cJSON_AddNumberToObject(val, "stretch_cv", isfinite(report->stretch.cv) ? report->stretch.cv : 0);
    cJSON *codes = cJSON_AddArrayToObject(val, "findings");
    for (uint32_t i = 0; i < report->finding_count; i++) {
        const bake_finding *f = &report->findings[i];
        if (f->severity == BAKE_SEVERITY_INFO)
            continue;
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "code", bake_check_code(f->check));
        cJSON_AddStringToObject(j, "severity", bake_severity_name(f->severity));
        cJSON_AddNumberToObject(j, "count", (double)f->count);
        cJSON_AddItemToArray(codes, j);
    }
    char *text = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return text ? utf8_clean(text) : NULL;
}

/* The fur UV layout's overlay (bake_report_overlay of the report on it), layout.png. */
#define LAYOUT_OVERLAY_SIZE 1024u

static bake_result write_maps(const char *dir, const bake_hair_map *hair, const bake__texture *base,
                              const bake_mesh *mesh, const bake_report *report, bake_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return bake__error_set(err, BAKE_ERR_IO, "%s: cannot create directory: %s", dir, strerror(errno));
    const uint32_t s = hair->size;
    uint8_t *img = bake__malloc((size_t)s * s * 4);
    if (!img)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", dir);
    char path[4096];
    bake_result r = BAKE_OK;
    for (int ch = 0; ch < 2 && r == BAKE_OK; ch++) {
        /* Images are written top row first = v 0 first, like the mesh's own textures. */
        for (size_t i = 0; i < (size_t)s * s; i++) {
            uint8_t v = hair->level[0][2 * i + (size_t)ch];
            img[4 * i] = img[4 * i + 1] = img[4 * i + 2] = v;
            img[4 * i + 3] = 255;
        }
        snprintf(path, sizeof path, "%s/%s", dir, ch == 0 ? "hair-height.png" : "hair-distance.png");
        r = bake_image_write_png(path, s, s, img, err);
    }
    bake_free(img);
    if (r == BAKE_OK) {
        snprintf(path, sizeof path, "%s/base.png", dir);
        r = bake_image_write_png(path, base->size, base->size, base->level[0], err);
    }
    if (r == BAKE_OK) {
        const size_t n = (size_t)LAYOUT_OVERLAY_SIZE * LAYOUT_OVERLAY_SIZE * 4;
        uint8_t *ov = bake__malloc(n);
        if (!ov)
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", dir);
        snprintf(path, sizeof path, "%s/layout.png", dir);
        r = bake_report_overlay(mesh, report, LAYOUT_OVERLAY_SIZE, ov);
        if (r != BAKE_OK)
            bake__error_set(err, r, "%s: cannot draw the layout overlay", path);
        else
            r = bake_image_write_png(path, LAYOUT_OVERLAY_SIZE, LAYOUT_OVERLAY_SIZE, ov, err);
        bake_free(ov);
    }
    return r;
}


typedef struct bake__run {
    bake_mesh *mesh;
    bake_desc d;              /* the caller's desc with defaults filled in */
    const char *out_path;
    bake_stats *stats;
    bake_error *err;
    uint32_t fur_uv;          /* the UV set the fur is laid out in */
    int repack;               /* the layout stage makes the fur UV layout */
    bake__topology topo;       /* weld + adjacency: validation, normals and fins use it */
    bake_report *report;
    bake__fin_set fins;
    bake_hair_map *hair;      /* &hair_map once the hair stage ran */
    bake_hair_map hair_map;   /* its levels point into hair_texels */
    uint8_t *hair_texels;
    bake_groom *groom;
    bake__texture base;
    /* progress: the current stage's share of the whole */
    double progress_at, progress_share;
} bake__run;

typedef bake_result (*bake__stage_fn)(bake__run *run);

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void report_progress(bake__run *run, const char *stage, double fraction)
{
    if (run->d.progress)
        run->d.progress(run->d.progress_user, stage, run->progress_at + run->progress_share * fraction);
}

/* Validation's own progress, inside the validate stage's share. */
static void validate_progress(void *user, const char *stage, double fraction)
{
    report_progress(user, stage, fraction);
}

/* Whether every error of report is a UV check's (uv.*: the set is missing, overlaps,
 * lies outside [0,1], or a uv.* check raised to error): a layout of the bake's own
 * fixes those; mesh.nonfinite, mesh.index_range and the rest it cannot. */
static int only_uv_errors(const bake_report *report)
{
    int any = 0;
    for (uint32_t i = 0; i < report->finding_count; i++) {
        const bake_finding *f = &report->findings[i];
        if (f->severity != BAKE_SEVERITY_ERROR)
            continue;
        if (strncmp(bake_check_code(f->check), "uv.", 3) != 0)
            return 0;
        any = 1;
    }
    return any;
}

/* The first error of report (the reason a layout was made), BAKE_CHECK_COUNT_ for none. */
static bake_check first_error(const bake_report *report)
{
    for (uint32_t i = 0; i < report->finding_count; i++)
        if (report->findings[i].severity == BAKE_SEVERITY_ERROR)
            return report->findings[i].check;
    return BAKE_CHECK_COUNT_;
}

/* The fur checks through the validation block (blocks/block_validate.c) on the mesh's
 * arrays, with the weld and edges in run->topo (built by the first call, reused after). */
static bake_result validate_run(bake__run *run)
{
    const bake_arrays a = bake__arrays_of(run->mesh, run->d.validate.uv_set);
    return bake__arrays_validate_on(&a, run->d.validate.uv_set, run->mesh->uv_set_count, &run->d.validate,
                                   &run->topo, &run->report, run->err);
}

static bake_result stage_validate(bake__run *run)
{
    bake_mesh *mesh = run->mesh;
    bake_desc *d = &run->d;
    /* Validation welds and builds the edges on its second thread beside the UV
     * checks and hands them over; they are charged to weld and adjacency (and
     * overlap validate's own time). */
    bake_result r = validate_run(run);
    run->stats->seconds[BAKE_STAGE_WELD] = run->topo.weld_seconds;
    run->stats->seconds[BAKE_STAGE_ADJACENCY] = run->topo.edges_seconds;
    run->stats->welded_vertices = run->topo.weld.welded_count;
    if (r == BAKE_OK && d->fix_tiles && run->report->fixable_islands) {
        /* The fur layout becomes a UV set of its own, so the mesh's stays as read. */
        if (mesh->uv_set_count >= BAKE_MAX_UV_SETS)
            return bake__error_set(run->err, BAKE_ERR_UNSUPPORTED,
                                  "%s: --fix-tiles needs a free UV set slot (the mesh has %u)", mesh->source,
                                  mesh->uv_set_count);
        float *copy = bake__malloc(bake__mul_size(mesh->vertex_count, 2 * sizeof(float)));
        if (!copy)
            return bake__error_set(run->err, BAKE_ERR_NOMEM, "%s: out of memory", mesh->source);
        memcpy(copy, mesh->uv[d->uv_set], (size_t)mesh->vertex_count * 2 * sizeof(float));
        run->fur_uv = mesh->uv_set_count;
        mesh->uv[run->fur_uv] = copy;
        mesh->uv_set_count++;
        run->stats->fixed_islands = bake__fix_tiles(mesh, run->fur_uv, run->report);
        bake_report_free(run->report);
        run->report = NULL;
        d->validate.uv_set = run->fur_uv;
        r = validate_run(run); /* same topology */
    }
    if (r != BAKE_OK)
        return r;
    run->repack = d->fur_uv == BAKE_FUR_UV_REPACK ||
                  (d->fur_uv == BAKE_FUR_UV_AUTO && run->report->failed && only_uv_errors(run->report));
    if (run->report->failed && !run->repack && !d->force)
        return bake__error_set(run->err, BAKE_ERR_VALIDATION,
                              "%s: validation errors: the mesh cannot carry fur as it is (bake --force to bake anyway%s)",
                              mesh->source,
                              d->fur_uv == BAKE_FUR_UV_MESH && only_uv_errors(run->report)
                                  ? ", or --fur-uv auto to lay the fur out anew" : "");
    /* What no option bakes around: triangles topology had to leave out. */
    if (run->report->bad_index_triangles || run->report->nonfinite_triangles) {
        for (uint32_t t = 0; t < mesh->triangle_count; t++)
            if (run->topo.skip[t])
                return bake__error_set(run->err, BAKE_ERR_DATA,
                                      "%s: triangle %u: an index out of range or a NaN/Inf position: "
                                      "no bake, not even forced, can place fur on it",
                                      mesh->source, t);
    }
    if (run->fur_uv >= mesh->uv_set_count && !run->repack)
        return bake__error_set(run->err, BAKE_ERR_DATA,
                              "%s: no UV set %u: fur needs a UV layout to live in (the mesh has %u UV sets)",
                              mesh->source, run->fur_uv, mesh->uv_set_count);
    d->hair.uv_set = run->fur_uv;
    return BAKE_OK;
}

/* The fur UV layout of the bake's own (layout.h), when stage_validate chose one:
 * built over the weld and edges validation made, applied (layout seams split
 * vertices, which join their source's welded vertex like tangent splits), and
 * validated again on the same topology. The new report replaces the first; the
 * first one's leading error is kept as the reason. */
static bake_result stage_layout(bake__run *run)
{
    bake_mesh *mesh = run->mesh;
    bake_desc *d = &run->d;
    bake_stats *stats = run->stats;
    if (!run->repack)
        return BAKE_OK;
    stats->layout_reason = d->fur_uv == BAKE_FUR_UV_AUTO ? first_error(run->report) : BAKE_CHECK_COUNT_;
    stats->layout_gutter_texels = d->gutter_texels;
    bake__layout_desc ld = {0};
    /* Charts start from the set the fur would have used (after --fix-tiles), where it exists. */
    if (run->fur_uv < mesh->uv_set_count && run->fur_uv < BAKE_MAX_UV_SETS)
        ld.uv = mesh->uv[run->fur_uv];
    /* Gutters in texels of the hair texture; at least the validation's size (2048 by
     * default), so that the revalidated layout meets them as furbake validate counts them. */
    uint32_t ts = d->validate.texture_size ? d->validate.texture_size : 2048;
    if (d->hair.size > ts)
        ts = d->hair.size;
    if (d->base_size > ts)
        ts = d->base_size;
    ld.texture_size = ts;
    ld.gutter_texels = d->gutter_texels;
    ld.skip = run->topo.skip;
    bake__layout layout;
    memset(&layout, 0, sizeof layout);
    /* through the layout block (blocks/block_layout.c) */
    bake_result r = bake__layout_arrays(mesh, &run->topo.weld, &run->topo.edges, &ld, &layout, run->err);
    if (r != BAKE_OK) {
        bake__layout_free(&layout);
        return r;
    }
    uint32_t fur_set = 0, split_count = 0, *split_src = NULL;
    r = bake__layout_apply(mesh, &layout, &fur_set, &split_src, &split_count, run->err);
    stats->charts = layout.chart_count;
    stats->efficiency = layout.efficiency;
    bake__layout_free(&layout);
    if (r == BAKE_OK) {
        stats->layout_split_vertices = split_count;
        /* Split vertices copy a vertex's position: they join its welded id, and the
         * edges (over welded ids and triangle corners) stay as they are: so do the fins. */
        if (bake__weld_extend(&run->topo.weld, mesh->vertex_count, split_src) != BAKE_OK)
            r = bake__error_set(run->err, BAKE_ERR_NOMEM, "%s: layout: out of memory", mesh->source);
    }
    bake_free(split_src);
    if (r != BAKE_OK)
        return r;
    stats->repacked = 1;
    /* Length and density maps were painted over the mesh's UVs, not a layout made now. */
    if (ld.uv) {
        d->hair.has_map_uv_set = 1;
        d->hair.map_uv_set = run->fur_uv;
    }
    run->fur_uv = fur_set;
    d->hair.uv_set = fur_set;
    d->validate.uv_set = fur_set;
    bake_report_free(run->report);
    run->report = NULL;
    r = validate_run(run); /* same topology */
    if (r != BAKE_OK)
        return r;
    if (run->report->failed && !d->force)
        return bake__error_set(run->err, BAKE_ERR_VALIDATION,
                              "%s: the fur UV layout the bake made (UV set %u, %u charts) fails the fur checks",
                              mesh->source, fur_set, stats->charts);
    return BAKE_OK;
}

static bake_result stage_normals(bake__run *run)
{
    bake_result r = run->mesh->normals ? BAKE_OK : bake__mesh_generate_normals(run->mesh, &run->topo.weld, run->err);
    if (r == BAKE_OK)
        bake__normals_conform(run->mesh); /* a file's zero or unnormalised normals (frames.c) */
    return r;
}

static bake_result stage_tangents(bake__run *run)
{
    bake_mesh *mesh = run->mesh;
    bake_stats *stats = run->stats;
    const uint32_t before = mesh->vertex_count;
    float *file_tangents = NULL;
    /* A layout of the bake's own turns and moves charts: the file's tangents (of its
     * own UVs) no longer follow the fur layout, so they are regenerated (and compared). */
    if (mesh->tangents && (run->d.regen_tangents || run->stats->repacked)) {
        file_tangents = mesh->tangents;
        mesh->tangents = NULL;
    }
    bake_result r = BAKE_OK;
    uint32_t *split_src = NULL;
    /* Tangents follow the layout the runtime samples (tile shifts do not change them). */
    if (!mesh->tangents)
        r = bake__tangents_generate(mesh, run->fur_uv, &run->topo.weld, &split_src, run->err);
    if (r == BAKE_OK && file_tangents) {
        /* Split vertices are appended: the first `before` still match the file's. */
        bake_tangents_compare(file_tangents, mesh->tangents, before, &stats->tangent_mean_deg,
                              &stats->tangent_max_deg);
        stats->tangent_mean_deg *= 180.0 / PI;
        stats->tangent_max_deg *= 180.0 / PI;
    }
    if (file_tangents && r != BAKE_OK)
        mesh->tangents = file_tangents; /* the mesh stays as it was */
    else
        bake_free(file_tangents);
    stats->split_vertices = mesh->vertex_count - before;
    /* Split vertices copy a vertex's position: they join its welded id, and the
     * edges (over welded ids and triangle corners) stay as they are. */
    if (r == BAKE_OK && bake__weld_extend(&run->topo.weld, mesh->vertex_count, split_src) != BAKE_OK)
        r = bake__error_set(run->err, BAKE_ERR_NOMEM, "%s: tangents: out of memory", mesh->source);
    bake_free(split_src);
    if (r == BAKE_OK)
        bake__tangents_conform(mesh); /* a file's, or a zero one where the UVs give none (frames.c) */
    return r;
}

static bake_result stage_fins(bake__run *run)
{
    bake_result r = bake__fins_build(run->mesh, &run->topo.weld, &run->topo.edges,
                                    run->d.keep_nonmanifold_fins, &run->fins, run->err);
    if (r != BAKE_OK)
        return r;
    run->stats->edges = run->fins.edge_count;
    run->stats->boundary_edges = run->fins.boundary_edges;
    run->stats->nonmanifold_edges = run->fins.nonmanifold_edges;
    run->stats->fins = run->fins.fin_count;
    return BAKE_OK;
}

static bake_result stage_hair(bake__run *run)
{
    /* through the hair block (blocks/block_hair.c): run->hair's levels point into hair_texels */
    bake_result r = bake__hair_arrays(run->mesh, &run->d.hair, &run->hair_map, &run->hair_texels, run->err);
    if (r != BAKE_OK)
        return r;
    run->hair = &run->hair_map;
    /* A layout of the bake's own: its chart borders are cuts, the hair continues over them (seams.h). */
    if (run->stats->repacked) {
        r = bake__seams_hair(run->mesh, run->mesh->uv[run->fur_uv], &run->topo.weld, &run->topo.edges, run->topo.skip,
                            run->hair_map.level, run->hair_map.levels, run->hair_map.size, BAKE_SEAM_BAND, NULL,
                            NULL, run->err);
        if (r != BAKE_OK)
            return r;
    }
    run->stats->hair_size = run->hair->size;
    run->stats->hairs = run->hair->hair_count;
    /* The groom after the tangents, in the asset's final layout, at the hair's level-0 size;
     * a comb map is read through the hair maps' UV set (the mesh's own under a new layout). */
    bake_groom_desc g = run->d.groom;
    g.has_map_uv_set = run->d.hair.has_map_uv_set;
    g.map_uv_set = run->d.hair.map_uv_set;
    const bake__seam_cuts cuts = {run->mesh->uv[run->fur_uv], &run->topo.weld, &run->topo.edges, run->topo.skip,
                                 BAKE_SEAM_BAND};
    r = bake__groom_generate_cut(run->mesh, run->fur_uv, run->hair->size, &g, run->stats->repacked ? &cuts : NULL,
                                &run->groom, run->err);
    if (r != BAKE_OK)
        return r;
    run->stats->groom_source = run->groom->source;
    run->stats->groom_lean_deg = run->groom->lean_deg;
    run->stats->uv_per_world = run->groom->uv_per_world;
    run->stats->groom_leaning_texels = run->groom->leaning_texels;
    return BAKE_OK;
}

static bake_result stage_base(bake__run *run)
{
    const bake_desc *d = &run->d;
    uint8_t *color = NULL;
    uint32_t color_w = 0, color_h = 0;
    if (d->color_image) {
        bake_result r = bake_image_load(d->color_image, &color_w, &color_h, &color, run->err);
        if (r != BAKE_OK)
            return r;
    }
    uint32_t cap = run->hair->size < 2048 ? run->hair->size : 2048;
    uint32_t bs = d->base_size ? d->base_size
                               : bake__base_color_auto_size(run->mesh, color_w, color_h,
                                                           d->has_flat_color ? d->flat_color : NULL, cap);
    const bake__seam_cuts cuts = {run->mesh->uv[run->fur_uv], &run->topo.weld, &run->topo.edges, run->topo.skip,
                                 BAKE_SEAM_BAND};
    bake_result r = bake__base_color_cut(run->mesh, run->fur_uv, d->uv_set, bs, color, color_w, color_h,
                                        d->has_flat_color ? d->flat_color : NULL,
                                        run->stats->repacked ? &cuts : NULL, &run->base, run->err);
    bake_free(color);
    if (r == BAKE_OK) {
        run->stats->base_size = run->base.size;
        if (d->write_maps_dir)
            r = write_maps(d->write_maps_dir, run->hair, &run->base, run->mesh, run->report, run->err);
        if (r == BAKE_OK && d->write_maps_dir)
            r = bake__groom_write_png(d->write_maps_dir, run->groom, run->err);
    }
    return r;
}

static void bounds(const bake_mesh *mesh, float lo[3], float hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (uint32_t v = 0; v < mesh->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            float x = mesh->positions[3 * (size_t)v + k];
            if (isfinite(x)) {
                lo[k] = fminf(lo[k], x);
                hi[k] = fmaxf(hi[k], x);
            }
        }
    for (int k = 0; k < 3; k++)
        if (lo[k] > hi[k])
            lo[k] = hi[k] = 0;
}

/* SKIN and ANIM (FORMAT.md) of a skinned mesh, into the writer. */
static fur_result write_skin(fur_writer *w, const bake_skin *skin, fur_error *err)
{
    const uint32_t head[4] = {skin->joint_count, 0, 0, 0};
    fur_result fr = fur_writer_begin_chunk(w, FUR_CHUNK_SKIN, 0, err);
    if (fr == FUR_OK)
        fr = fur_writer_append(w, head, sizeof head, err);
    for (uint32_t j = 0; fr == FUR_OK && j < skin->joint_count; j++) {
        const bake_joint *b = &skin->joints[j];
        fur_joint o;
        memset(&o, 0, sizeof o);
        o.parent = b->parent;
        memcpy(o.translation, b->translation, sizeof o.translation);
        memcpy(o.rotation, b->rotation, sizeof o.rotation);
        memcpy(o.scale, b->scale, sizeof o.scale);
        memcpy(o.base, b->base, sizeof o.base);
        memcpy(o.inverse_bind, b->inverse_bind, sizeof o.inverse_bind);
        fr = fur_writer_append(w, &o, sizeof o, err);
    }
    if (fr != FUR_OK || skin->clip_count == 0)
        return fr;
    const uint32_t ahead[4] = {skin->clip_count, 0, 0, 0};
    fr = fur_writer_begin_chunk(w, FUR_CHUNK_ANIM, 0, err);
    if (fr == FUR_OK)
        fr = fur_writer_append(w, ahead, sizeof ahead, err);
    for (uint32_t c = 0; fr == FUR_OK && c < skin->clip_count; c++) {
        const bake_anim_clip *clip = &skin->clips[c];
        size_t n = strlen(clip->name);
        if (n > FUR_MAX_CLIP_NAME) {
            n = FUR_MAX_CLIP_NAME;
            while (n > 0 && (clip->name[n] & 0xC0) == 0x80)
                n--; /* cut a long name at a character boundary */
        }
        uint32_t ch[4] = {(uint32_t)n, clip->channel_count, 0, 0};
        memcpy(&ch[2], &clip->duration, 4);
        const uint8_t zero[4] = {0, 0, 0, 0};
        fr = fur_writer_append(w, ch, sizeof ch, err);
        if (fr == FUR_OK && n)
            fr = fur_writer_append(w, clip->name, n, err);
        if (fr == FUR_OK && n % 4)
            fr = fur_writer_append(w, zero, 4 - n % 4, err);
        for (uint32_t k = 0; fr == FUR_OK && k < clip->channel_count; k++) {
            const bake_anim_channel *a = &clip->channels[k];
            const uint32_t rec[4] = {a->joint, a->path, a->interpolation, a->key_count};
            const uint64_t nv = (uint64_t)a->key_count * (a->path == BAKE_ANIM_ROTATION ? 4 : 3) *
                                (a->interpolation == BAKE_ANIM_CUBICSPLINE ? 3 : 1);
            fr = fur_writer_append(w, rec, sizeof rec, err);
            if (fr == FUR_OK)
                fr = fur_writer_append(w, a->times, 4 * (uint64_t)a->key_count, err);
            if (fr == FUR_OK)
                fr = fur_writer_append(w, a->values, 4 * nv, err);
        }
    }
    return fr;
}

static bake_result stage_write(bake__run *run)
{
    const bake_mesh *mesh = run->mesh;
    const bake_desc *d = &run->d;
    const bake_hair_map *hair = run->hair;
    bake_stats *stats = run->stats;
    stats->vertices = mesh->vertex_count;
    stats->triangles = mesh->triangle_count;
    bake_result sr = bake__skin_check(mesh, run->err);
    if (sr != BAKE_OK)
        return sr;

    fur_params p;
    memset(&p, 0, sizeof p);
    p.vertex_count = mesh->vertex_count;
    p.triangle_count = mesh->triangle_count;
    p.welded_count = run->topo.weld.welded_count;
    p.edge_count = run->fins.edge_count;
    p.fin_count = run->fins.fin_count;
    p.fin_segments = d->fin_segments;
    p.hair_length = (float)hair->hair_length;
    p.hair_radius = (float)hair->hair_radius;
    p.density = (float)hair->density;
    p.length_variation = (float)d->hair.length_variation;
    p.taper = (float)d->hair.taper;
    p.seed = (uint32_t)d->hair.seed;
    bounds(mesh, p.bounds_min, p.bounds_max);
    p.flags = d->keep_nonmanifold_fins ? FUR_PARAMS_NONMANIFOLD_FINS : 0;
    char *meta = meta_json(mesh, d, hair, run->groom, run->report, stats);
    fur_shape shape;
    bake__groom_shape(&d->groom, &d->hair, run->groom->uv_per_world, &shape);
    const uint8_t *groom_level[1] = {run->groom->texels};

    const uint64_t V = mesh->vertex_count, T = mesh->triangle_count;
    const int fins_derived = bake__fins_derivable(mesh, run->topo.weld.remap, &run->fins);
    int16_t *pn = NULL, *pt = NULL; /* compact VNRM, VTAN (FORMAT.md 2.3) */
    if (d->compact_vertices && bake__vertices_pack(mesh, &pn, &pt, run->err) != BAKE_OK) {
        bake_free(meta);
        return BAKE_ERR_NOMEM;
    }
    const int vuvm = run->fur_uv != d->uv_set && d->uv_set < mesh->uv_set_count && mesh->uv[d->uv_set] &&
                     memcmp(mesh->uv[d->uv_set], mesh->uv[run->fur_uv], 8 * V) != 0;
    const struct { uint32_t type; uint32_t flags; const void *data; uint64_t size; } chunks[] = {
        {FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &p, sizeof p},
        {FUR_CHUNK_VPOS, FUR_CHUNK_REQUIRED, mesh->positions, 12 * V},
        {FUR_CHUNK_VNRM, FUR_CHUNK_REQUIRED, pn ? (const void *)pn : mesh->normals, pn ? 4 * V : 12 * V},
        {FUR_CHUNK_VTAN, FUR_CHUNK_REQUIRED, pt ? (const void *)pt : mesh->tangents, pt ? 8 * V : 16 * V},
        {FUR_CHUNK_VUVF, FUR_CHUNK_REQUIRED, mesh->uv[run->fur_uv], 8 * V},
        /* the mesh's own UVs only where they differ from the fur layout (--fix-tiles
         * shifted islands, a layout of the bake's own): FORMAT.md "VUVM" */
        {FUR_CHUNK_VUVM, 0, vuvm ? mesh->uv[d->uv_set] : NULL, vuvm ? 8 * V : 0},
        {FUR_CHUNK_TIDX, FUR_CHUNK_REQUIRED, mesh->indices, 12 * T},
        {FUR_CHUNK_WELD, FUR_CHUNK_REQUIRED, run->topo.weld.remap, 4 * V},
        {FUR_CHUNK_EDGE, FUR_CHUNK_REQUIRED, run->fins.edges, sizeof *run->fins.edges * (uint64_t)run->fins.edge_count},
        /* empty where the reader derives every fin from EDGE (FORMAT.md "FINS entries", 2.3) */
        {FUR_CHUNK_FINS, FUR_CHUNK_REQUIRED, run->fins.fins,
         fins_derived ? 0 : sizeof *run->fins.fins * (uint64_t)run->fins.fin_count},
        /* skinned meshes: FORMAT.md "Skinning and clips" */
        {FUR_CHUNK_VJNT, 0, mesh->skin ? mesh->joints : NULL, 8 * V},
        {FUR_CHUNK_VWGT, 0, mesh->skin ? mesh->weights : NULL, 16 * V},
    };
    fur_writer *w = NULL;
    fur_error ferr = {0};
    fur_result fr = meta ? fur_writer_create(run->out_path, &w, &ferr) : FUR_ERR_NOMEM;
    for (size_t i = 0; fr == FUR_OK && i < sizeof chunks / sizeof chunks[0]; i++)
        if (chunks[i].data)
            fr = fur_writer_add(w, chunks[i].type, chunks[i].flags, chunks[i].data, chunks[i].size, &ferr);
    if (fr == FUR_OK)
        fr = bake__write_textures(w, hair, &run->base, d->compress_hair, d->compress_base, stats, &ferr);
    /* a groom the same everywhere (straight hair) is one texel (FORMAT.md "GROM", 2.3) */
    const uint32_t gs = bake__groom_uniform(run->groom) ? 1 : run->groom->size;
    if (fr == FUR_OK)
        fr = fur_writer_add_texture(w, FUR_CHUNK_GROM, 0, gs, gs, 1, FUR_TEXTURE_RG8, groom_level, &ferr);
    if (fr == FUR_OK)
        fr = fur_writer_add(w, FUR_CHUNK_GSHP, 0, &shape, sizeof shape, &ferr);
    stats->groom_bytes = fur_texture_encode(gs, gs, 1, FUR_TEXTURE_RG8, groom_level, NULL) + sizeof shape;
    if (fr == FUR_OK && mesh->skin && mesh->joints && mesh->weights)
        fr = write_skin(w, mesh->skin, &ferr);
    if (fr == FUR_OK)
        fr = fur_writer_add(w, FUR_CHUNK_META, 0, meta, strlen(meta), &ferr);
    if (fr == FUR_OK)
        fr = fur_writer_commit(w, &ferr);
    else if (w)
        fur_writer_abort(w);
    bake_free(meta);
    bake_free(pn);
    bake_free(pt);
    if (fr != FUR_OK)
        return bake__error_set(run->err, fr == FUR_ERR_NOMEM ? BAKE_ERR_NOMEM : BAKE_ERR_IO, "%s",
                              ferr.message[0] ? ferr.message : "cannot write the asset");
    struct stat st;
    if (stat(run->out_path, &st) == 0)
        stats->asset_bytes = (uint64_t)st.st_size;
    return BAKE_OK;
}

/* The bake, in order. share: the stage's part of the progress bar (a typical
 * bake's time, measured on meshes of 0.1-1M triangles; only the bar uses it). */
static const struct {
    bake_stage stage;
    bake__stage_fn run;
    double share;
} stages[] = {
    {BAKE_STAGE_VALIDATE, stage_validate, 0.30}, /* with weld and adjacency inside */
    {BAKE_STAGE_LAYOUT, stage_layout, 0.05},
    {BAKE_STAGE_NORMALS, stage_normals, 0.02},
    {BAKE_STAGE_TANGENTS, stage_tangents, 0.13},
    {BAKE_STAGE_FINS, stage_fins, 0.08},
    {BAKE_STAGE_HAIR, stage_hair, 0.15},
    {BAKE_STAGE_BASE, stage_base, 0.12},
    {BAKE_STAGE_WRITE, stage_write, 0.15},
};
_Static_assert(sizeof stages / sizeof stages[0] == BAKE_STAGE_COUNT_ - 2, "every stage runs once");

static const char *const stage_names[BAKE_STAGE_COUNT_] = {
    "validate", "weld", "adjacency", "layout", "normals", "tangents", "fins", "hair", "base", "write",
};

const char *bake_stage_name(bake_stage s)
{
    return (unsigned)s < BAKE_STAGE_COUNT_ ? stage_names[s] : "unknown";
}

const char *bake_fur_uv_name(bake_fur_uv mode)
{
    static const char *const names[BAKE_FUR_UV_COUNT_] = {"auto", "mesh", "repack"};
    return (unsigned)mode < BAKE_FUR_UV_COUNT_ ? names[mode] : "unknown";
}

/* Parameters this mesh cannot take: refused before any work. */
static bake_result check_parameters(const bake_mesh *mesh, const bake_desc *d, bake_error *err)
{
    if ((unsigned)d->fur_uv >= BAKE_FUR_UV_COUNT_)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "fur_uv %d: auto, mesh or repack", (int)d->fur_uv);
    if (!(d->gutter_texels >= 0) || !isfinite(d->gutter_texels) || d->gutter_texels > 256)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "gutter %g texels: must be in 0..256", d->gutter_texels);
    if (d->fin_segments > FUR_MAX_FIN_SEGMENTS)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "fin segments %u: at most %u", d->fin_segments,
                              FUR_MAX_FIN_SEGMENTS);
    if (!(d->weld_epsilon >= 0) || !isfinite(d->weld_epsilon))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "weld epsilon %g: must be finite and >= 0", d->weld_epsilon);
    if (d->weld_epsilon > 0 && mesh->positions && mesh->vertex_count) {
        double diag = bake__mesh_diagonal(mesh);
        if (diag == 0) /* the content's fault, whatever the epsilon */
            return bake__error_set(err, BAKE_ERR_DATA,
                                  "%s: the mesh has no extent (it collapses to a point): nothing to weld",
                                  mesh->source);
        if (isfinite(diag) && d->weld_epsilon >= diag)
            return bake__error_set(err, BAKE_ERR_ARGUMENT,
                                  "%s: weld epsilon %g is at least the mesh's size (bounding-box diagonal %g): "
                                  "every vertex would weld into one, leaving no edges and no fins",
                                  mesh->source, d->weld_epsilon, diag);
    }
    {
        bake_hair_desc h = d->hair;
        bake_hair_defaults(mesh, &h);
        bake_result gr = bake_groom_check(&d->groom, h.length, err);
        if (gr != BAKE_OK)
            return gr;
    }
    if (d->uv_set < mesh->uv_set_count && d->uv_set < BAKE_MAX_UV_SETS && mesh->uv[d->uv_set]) {
        bake_hair_plan plan;
        bake_error perr = {0};
        bake_result pr = bake_hair_plan_make(mesh, &d->hair, &plan, &perr);
        if (pr == BAKE_ERR_ARGUMENT) {
            if (err)
                *err = perr;
            return pr;
        }
        /* other faults (an index out of range) are the validation's to report */
    }
    return BAKE_OK;
}

bake_result bake_asset(bake_mesh *mesh, const bake_desc *desc, const char *out_path,
                       bake_report **report_out, bake_stats *stats_out, bake_error *err)
{
    if (report_out)
        *report_out = NULL;
    if (!mesh || !desc || !out_path)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_asset: mesh, desc and out_path are required");
    if ((mesh->vertex_count && !mesh->positions) || (mesh->triangle_count && !mesh->indices))
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_asset: %s: no mesh data",
                              mesh->source ? mesh->source : "(null)");
    bake__run run;
    memset(&run, 0, sizeof run);
    bake_stats local_stats;
    run.mesh = mesh;
    run.out_path = out_path;
    run.err = err;
    run.stats = stats_out ? stats_out : &local_stats;
    memset(run.stats, 0, sizeof *run.stats);
    run.stats->tangent_mean_deg = run.stats->tangent_max_deg = NAN;
    run.d = *desc;
    bake_desc *d = &run.d;
    if (d->fin_segments == 0)
        d->fin_segments = 4;
    if (d->gutter_texels == 0)
        d->gutter_texels = 4;
    run.stats->layout_reason = BAKE_CHECK_COUNT_;
    run.fur_uv = d->uv_set;
    d->hair.uv_set = d->uv_set;
    d->validate.uv_set = d->uv_set;
    d->validate.weld_epsilon = d->weld_epsilon;
    d->validate.progress = d->progress ? validate_progress : NULL;
    d->validate.progress_user = &run;

    bake_result r = check_parameters(mesh, d, err);
    const double t_start = now();
    for (size_t i = 0; r == BAKE_OK && i < sizeof stages / sizeof stages[0]; i++) {
        const char *name = bake_stage_name(stages[i].stage);
        run.progress_share = stages[i].share;
        report_progress(&run, name, 0.0);
        const double t0 = now();
        r = stages[i].run(&run);
        run.stats->seconds[stages[i].stage] += now() - t0;
        report_progress(&run, name, 1.0);
        run.progress_at += stages[i].share;
    }
    run.stats->total_seconds = now() - t_start;

    bake__fin_set_free(&run.fins);
    bake__topology_free(&run.topo);
    bake__texture_free(&run.base);
    bake_free(run.hair_texels);
    bake_groom_free(run.groom);
    if (report_out)
        *report_out = run.report;
    else
        bake_report_free(run.report);
    return r;
}
