/* cmd_info.c — `furbake info`: what a .fur asset holds, and whether it is whole. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "fur/fur.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char info_usage[] =
    "usage: furbake info ASSET.fur [--json]\n"
    "\n"
    "Lists every chunk of a .fur asset with its offset, size and checksum status, and\n"
    "the bake parameters; how normals, tangents and fins are stored; the textures' sizes\n"
    "and texel formats (RG8 or RGTC2, RGBA8 or BC1); a skinned asset's skin (joint count)\n"
    "and animation clips (name, duration, channel count); a groomed asset's strand shape\n"
    "(GSHP: clumps, curl, undercoat); says whether the runtime would load it.\n"
    "\n"
    "  --json       the same as JSON on stdout\n"
    "  -h, --help   this text\n"
    "\n"
    "exit status: 0 the asset is whole, 1 it is broken (with the reader's error),\n"
    "             2 usage error, 3 the file cannot be read\n";

static const char *status_name(int s)
{
    return s == FUR_CHUNK_OK ? "ok" : s == FUR_CHUNK_BAD_CHECKSUM ? "bad-checksum" : "out-of-bounds";
}

/* A clip's name as a NUL-terminated copy (the asset's bytes are not terminated). */
/* A texture's texel format as FORMAT.md names it. */
static const char *format_name(uint32_t f)
{
    return f == FUR_TEXTURE_RG8 ? "RG8" : f == FUR_TEXTURE_RGBA8 ? "RGBA8" : f == FUR_TEXTURE_RGTC2 ? "RGTC2"
         : f == FUR_TEXTURE_BC1 ? "BC1" : "unknown";
}

/* How the vertex and fin chunks are stored (FORMAT.md 2.3: compact VNRM, VTAN; an empty FINS). */
static void stream_encodings(const fur_inspection *in, const fur_view *v, const char **nrm, const char **tan,
                             const char **fins)
{
    const uint64_t V = v->params->vertex_count;
    *nrm = *tan = "f32";
    *fins = v->params->fin_count ? "stored" : "none";
    for (uint32_t i = 0; i < in->chunk_count; i++) {
        const fur_chunk_info *c = &in->chunks[i];
        if (c->type == FUR_CHUNK_VNRM && c->size == 4 * V)
            *nrm = "octahedral snorm16";
        if (c->type == FUR_CHUNK_VTAN && c->size == 8 * V)
            *tan = "octahedral snorm16";
        if (c->type == FUR_CHUNK_FINS && c->size == 0 && v->params->fin_count)
            *fins = "derived from EDGE";
    }
}

static char *clip_name(const fur_clip *c)
{
    char *s = malloc((size_t)c->name_size + 1);
    if (s) {
        memcpy(s, c->name, c->name_size);
        s[c->name_size] = 0;
    }
    return s;
}

static void print_text(const char *path, const fur_inspection *in, const fur_view *v)
{
    cli_print_safe(stdout, path);
    fputs(": ", stdout);
    cli_print_safe(stdout, in->verdict == FUR_OK ? "ok" : in->verdict_error.message);
    fputc('\n', stdout);
    if (in->header_read)
        printf("format %u.%u, %llu bytes (header says %llu), %u chunks\n", in->major, in->minor,
               (unsigned long long)in->actual_size, (unsigned long long)in->file_size, in->chunk_count);
    for (uint32_t i = 0; i < in->chunk_count; i++) {
        const fur_chunk_info *c = &in->chunks[i];
        char tag[5];
        printf("  %s %s offset %10llu size %10llu xxh64 %016llx %s\n", fur_fourcc_str(c->type, tag),
               (c->flags & FUR_CHUNK_REQUIRED) ? "req" : "opt", (unsigned long long)c->offset,
               (unsigned long long)c->size, (unsigned long long)c->checksum, status_name(in->chunk_status[i]));
    }
    if (in->has_params) {
        const fur_params *p = &in->params;
        printf("vertices %u, triangles %u, welded %u, edges %u, fins %u x %u segments\n", p->vertex_count,
               p->triangle_count, p->welded_count, p->edge_count, p->fin_count, p->fin_segments);
        printf("hair: length %g, radius %g, density %g /unit^2, variation %g, taper %g, seed %u\n",
               (double)p->hair_length, (double)p->hair_radius, (double)p->density,
               (double)p->length_variation, (double)p->taper, p->seed);
        printf("bounds: (%g %g %g) .. (%g %g %g)\n", (double)p->bounds_min[0], (double)p->bounds_min[1],
               (double)p->bounds_min[2], (double)p->bounds_max[0], (double)p->bounds_max[1],
               (double)p->bounds_max[2]);
    }
    if (v) {
        const char *nrm, *tan, *fins;
        stream_encodings(in, v, &nrm, &tan, &fins);
        printf("encoding: normals %s, tangents %s, fins %s\n", nrm, tan, fins);
    }
    if (v)
        printf("textures: HAIR %ux%u %s, %u levels; BASE %ux%u %s, %u levels\n", v->hair.width, v->hair.height,
               format_name(v->hair.format), v->hair.levels, v->base.width, v->base.height,
               format_name(v->base.format), v->base.levels);
    if (v && v->joints) {
        printf("skin: %u joints, %u clips\n", v->joint_count, v->clip_count);
        for (uint32_t i = 0; i < v->clip_count; i++) {
            char *name = clip_name(&v->clips[i]);
            printf("  clip %u: ", i);
            cli_print_safe(stdout, name ? name : "");
            printf(", %g s, %u channels\n", (double)v->clips[i].duration, v->clips[i].channel_count);
            free(name);
        }
    }
    if (v && v->shape) {
        const fur_shape *g = v->shape;
        printf("groom: %ux%u lean texels; clump size %g, clump %g, curl %g turns, curl radius %g, "
               "undercoat density x%g length x%g, %g UV/unit\n",
               v->groom.width, v->groom.height, (double)g->clump_size, (double)g->clump, (double)g->curl,
               (double)g->curl_radius, (double)g->undercoat_density, (double)g->undercoat_length,
               (double)g->uv_per_world);
    }
    if (in->meta) {
        /* META comes from the file: a broken asset's may hold anything (escape sequences). */
        fputs("meta: ", stdout);
        cli_print_safe(stdout, in->meta);
        fputc('\n', stdout);
    }
}

static void print_json(const char *path, const fur_inspection *in, const fur_view *v)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "schema", "furbake.info/1");
    cli_json_add_string(root, "file", path);
    cJSON_AddBoolToObject(root, "ok", in->verdict == FUR_OK);
    if (in->verdict != FUR_OK) {
        cJSON *e = cJSON_AddObjectToObject(root, "error");
        cJSON_AddStringToObject(e, "code", fur_result_name(in->verdict));
        cli_json_add_string(e, "message", in->verdict_error.message);
    }
    cJSON_AddNumberToObject(root, "size", (double)in->actual_size);
    if (in->header_read) {
        const int version[2] = {(int)in->major, (int)in->minor};
        cJSON_AddItemToObject(root, "version", cJSON_CreateIntArray(version, 2));
    }
    cJSON *chunks = cJSON_AddArrayToObject(root, "chunks");
    for (uint32_t i = 0; i < in->chunk_count; i++) {
        const fur_chunk_info *c = &in->chunks[i];
        char tag[5], hash[17];
        cJSON *j = cJSON_CreateObject();
        cli_json_add_string(j, "type", fur_fourcc_str(c->type, tag));
        cJSON_AddBoolToObject(j, "required", (c->flags & FUR_CHUNK_REQUIRED) != 0);
        cJSON_AddNumberToObject(j, "offset", (double)c->offset);
        cJSON_AddNumberToObject(j, "size", (double)c->size);
        snprintf(hash, sizeof hash, "%016llx", (unsigned long long)c->checksum);
        cJSON_AddStringToObject(j, "xxh64", hash);
        cJSON_AddStringToObject(j, "status", status_name(in->chunk_status[i]));
        cJSON_AddItemToArray(chunks, j);
    }
    if (in->has_params) {
        const fur_params *p = &in->params;
        cJSON *j = cJSON_AddObjectToObject(root, "params");
        const struct { const char *name; double value; } fields[] = {
            {"vertices", p->vertex_count}, {"triangles", p->triangle_count},
            {"welded_vertices", p->welded_count}, {"edges", p->edge_count}, {"fins", p->fin_count},
            {"fin_segments", p->fin_segments}, {"hair_length", p->hair_length},
            {"hair_radius", p->hair_radius}, {"density", p->density},
            {"length_variation", p->length_variation}, {"taper", p->taper}, {"seed", p->seed},
        };
        for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
            cJSON_AddNumberToObject(j, fields[i].name, fields[i].value);
        const double lo[3] = {p->bounds_min[0], p->bounds_min[1], p->bounds_min[2]};
        const double hi[3] = {p->bounds_max[0], p->bounds_max[1], p->bounds_max[2]};
        cJSON_AddItemToObject(j, "bounds_min", cJSON_CreateDoubleArray(lo, 3));
        cJSON_AddItemToObject(j, "bounds_max", cJSON_CreateDoubleArray(hi, 3));
    }
    if (v) {
        const char *nrm, *tan, *fins;
        stream_encodings(in, v, &nrm, &tan, &fins);
        cJSON *enc = cJSON_AddObjectToObject(root, "encoding");
        cJSON_AddStringToObject(enc, "normals", nrm);
        cJSON_AddStringToObject(enc, "tangents", tan);
        cJSON_AddStringToObject(enc, "fins", fins);
        cJSON *tex = cJSON_AddObjectToObject(root, "textures");
        const fur_texture *t[2] = {&v->hair, &v->base};
        for (int i = 0; i < 2; i++) {
            cJSON *j = cJSON_AddObjectToObject(tex, i ? "base" : "hair");
            cJSON_AddNumberToObject(j, "width", t[i]->width);
            cJSON_AddNumberToObject(j, "height", t[i]->height);
            cJSON_AddNumberToObject(j, "levels", t[i]->levels);
            cJSON_AddStringToObject(j, "format", format_name(t[i]->format));
        }
    }
    if (v && v->joints) {
        cJSON *skin = cJSON_AddObjectToObject(root, "skin");
        cJSON_AddNumberToObject(skin, "joints", v->joint_count);
        cJSON *clips = cJSON_AddArrayToObject(root, "clips");
        for (uint32_t i = 0; i < v->clip_count; i++) {
            char *name = clip_name(&v->clips[i]);
            cJSON *j = cJSON_CreateObject();
            cli_json_add_string(j, "name", name ? name : "");
            cJSON_AddNumberToObject(j, "duration", v->clips[i].duration);
            cJSON_AddNumberToObject(j, "channels", v->clips[i].channel_count);
            cJSON_AddItemToArray(clips, j);
            free(name);
        }
    }
    if (v && v->shape) {
        const fur_shape *g = v->shape;
        cJSON *j = cJSON_AddObjectToObject(root, "groom");
        cJSON_AddNumberToObject(j, "width", v->groom.width);
        cJSON_AddNumberToObject(j, "height", v->groom.height);
        const struct { const char *name; double value; } fields[] = {
            {"clump_size", g->clump_size}, {"clump", g->clump}, {"curl", g->curl},
            {"curl_radius", g->curl_radius}, {"undercoat_density", g->undercoat_density},
            {"undercoat_length", g->undercoat_length}, {"uv_per_world", g->uv_per_world},
        };
        for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
            cJSON_AddNumberToObject(j, fields[i].name, fields[i].value);
    }
    /* The reader proves META is a UTF-8 JSON object when the asset is whole; a broken asset's may be
     * anything, so it is embedded only then. */
    if (in->meta && in->verdict == FUR_OK) {
        cJSON *meta = cJSON_Parse(in->meta);
        if (meta)
            cJSON_AddItemToObject(root, "meta", meta);
    }
    bake_error err = {0};
    if (cli_write_json("-", root, &err) != 0)
        fprintf(stderr, "furbake info: %s\n", err.message);
    cJSON_Delete(root);
}

int cmd_info(int argc, char **argv)
{
    static const struct option opts[] = {
        {"json", no_argument, 0, 'j'}, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int json = 0, c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'j': json = 1; break;
        case 'h': fputs(info_usage, stdout); return EXIT_PASS;
        default: fputs(info_usage, stderr); return EXIT_USAGE;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "furbake info: expected one ASSET.fur\n\n%s", info_usage);
        return EXIT_USAGE;
    }
    const char *path = argv[optind];
    fur_inspection in;
    fur_error err = {0};
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        fprintf(stderr, "furbake info: %s: is a directory, not a .fur asset\n", path);
        return EXIT_UNREADABLE;
    }
    /* One read: the inspection, and a whole asset's view for what only the full reader lays out
     * (textures, the skin and clips, the groom). */
    fur_asset *asset = NULL;
    if (fur_inspect_file_asset(path, &in, &asset, &err) != FUR_OK) {
        fprintf(stderr, "furbake info: %s\n", err.message);
        return EXIT_UNREADABLE;
    }
    const fur_view *v = asset ? fur_asset_view(asset) : NULL;
    if (json)
        print_json(path, &in, v);
    else
        print_text(path, &in, v);
    fur_close(asset);
    if (in.verdict != FUR_OK && !json) {
        fputs("furbake info: ", stderr);
        cli_print_safe(stderr, in.verdict_error.message);
        fputc('\n', stderr);
    }
    int rc = in.verdict == FUR_OK ? EXIT_PASS : EXIT_ERRORS;
    fur_inspection_free(&in);
    return rc;
}
