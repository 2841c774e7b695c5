/* asset.c — bake_asset(): the bake stages in order, then the .fur file. */
#define _POSIX_C_SOURCE 200809L
#include "bake/asset.h"
#include "bake/image.h"
#include "bake/tangents.h"
#include "bake_internal.h"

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

static const char *const stage_names[BAKE_STAGE_COUNT_] = {
    "validate", "normals", "tangents", "weld", "adjacency", "fins", "hair", "base", "write",
};

const char *bake_stage_name(bake_stage s)
{
    return (unsigned)s < BAKE_STAGE_COUNT_ ? stage_names[s] : "unknown";
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct stage_clock {
    const bake_desc *desc;
    bake_stats *stats;
    double t0;
    bake_stage stage;
} stage_clock;

static void stage_begin(stage_clock *c, bake_stage s)
{
    c->stage = s;
    c->t0 = now();
    if (c->desc->progress)
        c->desc->progress(c->desc->progress_user, s, 0.0);
}

static void stage_end(stage_clock *c)
{
    c->stats->seconds[c->stage] += now() - c->t0;
    if (c->desc->progress)
        c->desc->progress(c->desc->progress_user, c->stage, 1.0);
}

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
 * bake_malloc'd copy or NULL. */
static char *utf8_clean(char *text)
{
    size_t n = strlen(text);
    char *out = n < (SIZE_MAX - 1) / 3 ? bake_malloc(3 * n + 1) : NULL;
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
                       const bake_report *report, const bake_stats *stats)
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

static bake_result write_maps(const char *dir, const bake_hair_map *hair, const bake_texture *base,
                              bake_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return bake_error_set(err, BAKE_ERR_IO, "%s: cannot create directory: %s", dir, strerror(errno));
    const uint32_t s = hair->size;
    uint8_t *img = bake_malloc((size_t)s * s * 4);
    if (!img)
        return bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", dir);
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
    return r;
}

/* A texture chunk (FORMAT.md "Textures") streamed into the writer: header and
 * level table, then each level at a 16-byte boundary; no copy of the texels. */
static fur_result add_texture(fur_writer *w, uint32_t type, uint32_t size, uint32_t levels,
                              uint32_t format, uint8_t *const *level, fur_error *ferr)
{
    static const uint8_t zeros[16];
    const uint64_t bpp = format == FUR_TEXTURE_RG8 ? 2 : 4;
    uint8_t head[32 + 16 * FUR_MAX_LEVELS + 16];
    memset(head, 0, sizeof head);
    uint64_t pos = (32 + 16ull * levels + 15) & ~(uint64_t)15;
    const uint64_t head_size = pos;
    uint32_t fields[4] = {size, size, levels, format};
    memcpy(head, fields, sizeof fields);
    uint32_t s = size;
    for (uint32_t l = 0; l < levels; l++) {
        uint64_t bytes = (uint64_t)s * s * bpp;
        uint64_t entry[2] = {pos, bytes};
        memcpy(head + 32 + 16 * l, entry, sizeof entry);
        pos = (pos + bytes + 15) & ~(uint64_t)15;
        s = s > 1 ? s / 2 : 1;
    }
    fur_result r = fur_writer_begin_chunk(w, type, FUR_CHUNK_REQUIRED, ferr);
    if (r == FUR_OK)
        r = fur_writer_append(w, head, head_size, ferr);
    s = size;
    for (uint32_t l = 0; r == FUR_OK && l < levels; l++) {
        uint64_t bytes = (uint64_t)s * s * bpp;
        r = fur_writer_append(w, level[l], bytes, ferr);
        if (r == FUR_OK && bytes % 16)
            r = fur_writer_append(w, zeros, 16 - bytes % 16, ferr);
        s = s > 1 ? s / 2 : 1;
    }
    return r;
}

/* EDGE then FINS, made block by block into one reusable buffer. */
static fur_result add_edges_and_fins(fur_writer *w, const bake_mesh *mesh, const bake_weld *weld, const bake_edges *edges, int keep_nm,
                                     const bake_fin_set *counts, double *fin_seconds, fur_error *ferr)
{
    enum { BLOCK = 16384 };
    fur_edge *buf = bake_malloc(BLOCK * sizeof *buf); /* 256 KiB, reused (a fin is as big as an edge) */
    if (!buf)
        return FUR_ERR_NOMEM;
    fur_result r = fur_writer_begin_chunk(w, FUR_CHUNK_EDGE, FUR_CHUNK_REQUIRED, ferr);
    for (uint32_t e = 0; r == FUR_OK && e < counts->edge_count; e += BLOCK) {
        uint32_t n = counts->edge_count - e < BLOCK ? counts->edge_count - e : BLOCK;
        bake_fins_emit(mesh, weld, edges, keep_nm, e, n, buf, NULL);
        r = fur_writer_append(w, buf, sizeof(fur_edge) * (uint64_t)n, ferr);
    }
    if (r == FUR_OK)
        r = fur_writer_begin_chunk(w, FUR_CHUNK_FINS, FUR_CHUNK_REQUIRED, ferr);
    uint32_t written = 0;
    for (uint32_t e = 0; r == FUR_OK && e < counts->edge_count; e += BLOCK) {
        uint32_t n = counts->edge_count - e < BLOCK ? counts->edge_count - e : BLOCK;
        double t0 = now();
        uint32_t f = bake_fins_emit(mesh, weld, edges, keep_nm, e, n, NULL, (fur_fin *)(void *)buf);
        *fin_seconds += now() - t0;
        written += f;
        r = fur_writer_append(w, buf, sizeof(fur_fin) * (uint64_t)f, ferr);
    }
    bake_free(buf);
    if (r == FUR_OK && written != counts->fin_count) { /* counted and made by one rule: cannot differ */
        ferr->code = r = FUR_ERR_ARGUMENT;
        snprintf(ferr->message, sizeof ferr->message, "fins: %u made, %u counted", written, counts->fin_count);
    }
    return r;
}

bake_result bake_asset(bake_mesh *mesh, const bake_desc *desc_in, const char *out_path,
                       bake_report **report_out, bake_stats *stats_out, bake_error *err)
{
    if (report_out)
        *report_out = NULL;
    if (!mesh || !desc_in || !out_path)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "bake_asset: mesh, desc and out_path are required");
    bake_desc d = *desc_in;
    bake_stats local_stats;
    bake_stats *stats = stats_out ? stats_out : &local_stats;
    memset(stats, 0, sizeof *stats);
    stats->tangent_mean_deg = stats->tangent_max_deg = NAN;
    if (d.fin_segments == 0)
        d.fin_segments = 4;
    if (d.fin_segments > FUR_MAX_FIN_SEGMENTS)
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "fin segments %u: at most %u", d.fin_segments,
                              FUR_MAX_FIN_SEGMENTS);
    d.hair.uv_set = d.uv_set;
    d.validate.uv_set = d.uv_set;
    /* Parameters this mesh cannot take: refused before any work. */
    if (!(d.weld_epsilon >= 0) || !isfinite(d.weld_epsilon))
        return bake_error_set(err, BAKE_ERR_ARGUMENT, "weld epsilon %g: must be finite and >= 0", d.weld_epsilon);
    if (d.weld_epsilon > 0 && mesh->positions && mesh->vertex_count) {
        double diag = bake_mesh_diagonal(mesh);
        if (isfinite(diag) && d.weld_epsilon >= diag)
            return bake_error_set(err, BAKE_ERR_ARGUMENT,
                                  "%s: weld epsilon %g is at least the mesh's size (bounding-box diagonal %g): "
                                  "every vertex would weld into one, leaving no edges and no fins",
                                  mesh->source, d.weld_epsilon, diag);
    }
    if (d.uv_set < mesh->uv_set_count && d.uv_set < BAKE_MAX_UV_SETS && mesh->uv[d.uv_set]) {
        bake_hair_plan plan;
        bake_error perr = {0};
        bake_result pr = bake_hair_plan_make(mesh, &d.hair, &plan, &perr);
        if (pr == BAKE_ERR_ARGUMENT) {
            if (err)
                *err = perr;
            return pr;
        }
        /* other faults (an index out of range) are the validation's to report */
    }
    stage_clock clk = {&d, stats, 0, BAKE_STAGE_VALIDATE};
    const double t_start = now();

    bake_report *report = NULL;
    bake_hair_map *hair = NULL;
    bake_texture base = {0};
    bake_weld weld = {0};
    bake_edges edges = {0};
    bake_fin_set fins = {0};
    char *meta = NULL;
    uint8_t *color = NULL;
    uint32_t color_w = 0, color_h = 0;
    uint32_t fur_uv = d.uv_set;
    bake_result r;

    /* validate (and fix tiles) */
    stage_begin(&clk, BAKE_STAGE_VALIDATE);
    r = bake_validate(mesh, &d.validate, &report, err);
    if (r == BAKE_OK && d.fix_tiles && report->fixable_islands) {
        /* The fur layout becomes a UV set of its own, so the mesh's stays as read. */
        if (mesh->uv_set_count >= BAKE_MAX_UV_SETS) {
            r = bake_error_set(err, BAKE_ERR_UNSUPPORTED,
                               "%s: --fix-tiles needs a free UV set slot (the mesh has %u)", mesh->source,
                               mesh->uv_set_count);
        } else {
            float *copy = bake_malloc(bake_mul_size(mesh->vertex_count, 2 * sizeof(float)));
            if (!copy) {
                r = bake_error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", mesh->source);
            } else {
                memcpy(copy, mesh->uv[d.uv_set], (size_t)mesh->vertex_count * 2 * sizeof(float));
                fur_uv = mesh->uv_set_count;
                mesh->uv[fur_uv] = copy;
                mesh->uv_set_count++;
                stats->fixed_islands = bake_fix_tiles(mesh, fur_uv, report);
                bake_report_free(report);
                report = NULL;
                d.validate.uv_set = fur_uv;
                r = bake_validate(mesh, &d.validate, &report, err);
            }
        }
    }
    stage_end(&clk);
    if (r != BAKE_OK)
        goto done;
    if (report->failed && !d.force) {
        r = bake_error_set(err, BAKE_ERR_VALIDATION,
                           "%s: validation errors: the mesh cannot carry fur as it is (bake --force to bake anyway)",
                           mesh->source);
        goto done;
    }
    if (fur_uv >= mesh->uv_set_count) {
        r = bake_error_set(err, BAKE_ERR_DATA, "%s: no UV set %u: fur needs a UV layout to live in (the mesh has %u UV sets)",
                           mesh->source, fur_uv, mesh->uv_set_count);
        goto done;
    }
    d.hair.uv_set = fur_uv;

    /* normals, tangents */
    stage_begin(&clk, BAKE_STAGE_NORMALS);
    if (!mesh->normals)
        r = bake_mesh_generate_normals(mesh, err);
    stage_end(&clk);
    if (r != BAKE_OK)
        goto done;
    stage_begin(&clk, BAKE_STAGE_TANGENTS);
    {
        const uint32_t before = mesh->vertex_count;
        float *file_tangents = NULL;
        if (mesh->tangents && d.regen_tangents) {
            file_tangents = mesh->tangents;
            mesh->tangents = NULL;
        }
        /* Tangents follow the layout the runtime samples (tile shifts do not change them). */
        if (!mesh->tangents)
            r = bake_mesh_generate_tangents(mesh, fur_uv, err);
        if (r == BAKE_OK && file_tangents) {
            /* Split vertices are appended: the first `before` still match the file's. */
            bake_tangents_compare(file_tangents, mesh->tangents, before, &stats->tangent_mean_deg,
                                  &stats->tangent_max_deg);
            stats->tangent_mean_deg *= 180.0 / PI;
            stats->tangent_max_deg *= 180.0 / PI;
        }
        bake_free(file_tangents);
        stats->split_vertices = mesh->vertex_count - before;
    }
    stage_end(&clk);
    if (r != BAKE_OK)
        goto done;

    /* weld, adjacency, fins */
    stage_begin(&clk, BAKE_STAGE_WELD);
    r = bake_weld_positions(mesh->positions, mesh->vertex_count, d.weld_epsilon, &weld);
    stage_end(&clk);
    if (r != BAKE_OK) {
        bake_error_set(err, r, "%s: weld: out of memory", mesh->source);
        goto done;
    }
    stage_begin(&clk, BAKE_STAGE_ADJACENCY);
    r = bake_edges_build(mesh->indices, mesh->triangle_count, &weld, NULL, &edges);
    stage_end(&clk);
    if (r != BAKE_OK) {
        bake_error_set(err, r, "%s: adjacency: out of memory", mesh->source);
        goto done;
    }
    /* Fins are counted here and their records made while they are written (in
     * blocks: no array of them all); the time of making them is charged here. */
    stage_begin(&clk, BAKE_STAGE_FINS);
    bake_fins_count(&edges, d.keep_nonmanifold_fins, &fins);
    stage_end(&clk);

    /* hair */
    stage_begin(&clk, BAKE_STAGE_HAIR);
    r = bake_hair_generate(mesh, &d.hair, &hair, err);
    stage_end(&clk);
    if (r != BAKE_OK)
        goto done;

    /* base colour */
    stage_begin(&clk, BAKE_STAGE_BASE);
    if (d.color_image) {
        r = bake_image_load(d.color_image, &color_w, &color_h, &color, err);
        if (r != BAKE_OK)
            goto done;
    }
    {
        uint32_t bs = d.base_size ? d.base_size : (hair->size < 2048 ? hair->size : 2048);
        r = bake_base_color(mesh, fur_uv, bs, color, color_w, color_h,
                            d.has_flat_color ? d.flat_color : NULL, &base, err);
    }
    stage_end(&clk);
    if (r != BAKE_OK)
        goto done;

    stats->vertices = mesh->vertex_count;
    stats->triangles = mesh->triangle_count;
    stats->welded_vertices = weld.welded_count;
    stats->edges = fins.edge_count;
    stats->boundary_edges = fins.boundary_edges;
    stats->nonmanifold_edges = fins.nonmanifold_edges;
    stats->fins = fins.fin_count;
    stats->hair_size = hair->size;
    stats->base_size = base.size;
    stats->hairs = hair->hair_count;

    if (d.write_maps_dir && (r = write_maps(d.write_maps_dir, hair, &base, err)) != BAKE_OK)
        goto done;

    /* write */
    stage_begin(&clk, BAKE_STAGE_WRITE);
    {
        fur_params p;
        memset(&p, 0, sizeof p);
        p.vertex_count = mesh->vertex_count;
        p.triangle_count = mesh->triangle_count;
        p.welded_count = weld.welded_count;
        p.edge_count = fins.edge_count;
        p.fin_count = fins.fin_count;
        p.fin_segments = d.fin_segments;
        p.hair_length = (float)hair->hair_length;
        p.hair_radius = (float)hair->hair_radius;
        p.density = (float)hair->density;
        p.length_variation = (float)d.hair.length_variation;
        p.taper = (float)d.hair.taper;
        p.seed = (uint32_t)d.hair.seed;
        for (int k = 0; k < 3; k++) {
            p.bounds_min[k] = INFINITY;
            p.bounds_max[k] = -INFINITY;
        }
        for (uint32_t v = 0; v < mesh->vertex_count; v++)
            for (int k = 0; k < 3; k++) {
                float x = mesh->positions[3 * (size_t)v + k];
                if (isfinite(x)) {
                    p.bounds_min[k] = fminf(p.bounds_min[k], x);
                    p.bounds_max[k] = fmaxf(p.bounds_max[k], x);
                }
            }
        for (int k = 0; k < 3; k++)
            if (p.bounds_min[k] > p.bounds_max[k])
                p.bounds_min[k] = p.bounds_max[k] = 0;
        p.flags = d.keep_nonmanifold_fins ? FUR_PARAMS_NONMANIFOLD_FINS : 0;
        meta = meta_json(mesh, &d, hair, report, stats);

        const uint64_t V = mesh->vertex_count, T = mesh->triangle_count;
        const struct { uint32_t type; uint32_t flags; const void *data; uint64_t size; } chunks[] = {
            {FUR_CHUNK_PARM, FUR_CHUNK_REQUIRED, &p, sizeof p},
            {FUR_CHUNK_VPOS, FUR_CHUNK_REQUIRED, mesh->positions, 12 * V},
            {FUR_CHUNK_VNRM, FUR_CHUNK_REQUIRED, mesh->normals, 12 * V},
            {FUR_CHUNK_VTAN, FUR_CHUNK_REQUIRED, mesh->tangents, 16 * V},
            {FUR_CHUNK_VUVF, FUR_CHUNK_REQUIRED, mesh->uv[fur_uv], 8 * V},
            {FUR_CHUNK_TIDX, FUR_CHUNK_REQUIRED, mesh->indices, 12 * T},
            {FUR_CHUNK_WELD, FUR_CHUNK_REQUIRED, weld.remap, 4 * V},
        };
        fur_writer *w = NULL;
        fur_error ferr = {0};
        fur_result fr = fur_writer_create(out_path, &w, &ferr);
        for (size_t i = 0; fr == FUR_OK && i < sizeof chunks / sizeof chunks[0]; i++) {
            fr = fur_writer_add(w, chunks[i].type, chunks[i].flags, chunks[i].data, chunks[i].size, &ferr);
            /* The mesh's own UVs, after VUVF, only where they differ from it (--fix-tiles
             * shifted islands): FORMAT.md "VUVM". */
            if (fr == FUR_OK && chunks[i].type == FUR_CHUNK_VUVF && fur_uv != d.uv_set &&
                memcmp(mesh->uv[d.uv_set], mesh->uv[fur_uv], 8 * V) != 0)
                fr = fur_writer_add(w, FUR_CHUNK_VUVM, 0, mesh->uv[d.uv_set], 8 * V, &ferr);
        }
        if (fr == FUR_OK)
            fr = add_edges_and_fins(w, mesh, &weld, &edges, d.keep_nonmanifold_fins, &fins,
                                    &stats->seconds[BAKE_STAGE_FINS], &ferr);
        if (fr == FUR_OK)
            fr = add_texture(w, FUR_CHUNK_HAIR, hair->size, hair->levels, FUR_TEXTURE_RG8, hair->level, &ferr);
        if (fr == FUR_OK)
            fr = add_texture(w, FUR_CHUNK_BASE, base.size, base.levels, FUR_TEXTURE_RGBA8, base.level, &ferr);
        if (fr == FUR_OK && meta)
            fr = fur_writer_add(w, FUR_CHUNK_META, 0, meta, strlen(meta), &ferr);
        if (fr == FUR_OK) {
            fr = fur_writer_commit(w, &ferr);
        } else if (w) {
            fur_writer_abort(w);
        }
        if (fr != FUR_OK)
            r = bake_error_set(err, fr == FUR_ERR_NOMEM ? BAKE_ERR_NOMEM : BAKE_ERR_IO, "%s",
                               ferr.message[0] ? ferr.message : "cannot write the asset");
        struct stat st;
        if (r == BAKE_OK && stat(out_path, &st) == 0)
            stats->asset_bytes = (uint64_t)st.st_size;
    }
    stage_end(&clk);

done:
    stats->total_seconds = now() - t_start;
    bake_free(meta);
    bake_free(color);
    bake_fin_set_free(&fins);
    bake_edges_free(&edges);
    bake_weld_free(&weld);
    bake_texture_free(&base);
    bake_hair_map_free(hair);
    if (report_out)
        *report_out = report;
    else
        bake_report_free(report);
    return r;
}
