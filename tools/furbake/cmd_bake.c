/* cmd_bake.c — `furbake bake`: a mesh into the one .fur asset the runtime needs. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "bake/asset.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char bake_usage[] =
    "usage: furbake bake MESH -o OUT.fur [options]\n"
    "\n"
    "Validates MESH for fur, then bakes everything that does not change per frame into\n"
    "one .fur asset (formats/FORMAT.md): vertex streams with tangent frames, welded edge\n"
    "adjacency and fin strips, the hair-height texture with its mips, the base colour in\n"
    "the fur UV layout, and the bake's parameters. Written atomically: an interrupted bake\n"
    "leaves no partial file and keeps the previous one. A mesh with validation errors is\n"
    "refused (the same report as furbake validate) unless --force; one whose only errors\n"
    "are its UVs' (missing, overlapping, outside [0,1]) gets a fur UV layout of the bake's\n"
    "own instead (--fur-uv auto), validated again before it is baked.\n"
    "A skinned glTF bakes in its skeleton's rest pose and keeps its joints, per-vertex\n"
    "joint weights and the animation clips on those joints; morph targets and channels\n"
    "on other nodes are left out (counted on stderr and in --json \"left_out\").\n"
    "\n"
    "MESH: .gltf .glb .obj .ply .off .stl .drc, or builtin:sphere[:N] / builtin:torus[:N].\n"
    "\n"
    "hair (defaults derived from the mesh's size):\n"
    "  --density D            hairs per world unit^2 of surface\n"
    "  --length L             longest hair, world units (default 2% of the bounding box diagonal)\n"
    "  --length-variation V   0..1: hairs are L * (1 - V * random) long (default 0.5)\n"
    "  --hair-radius R        hair radius, world units (default L / 20)\n"
    "  --taper T              0..1: how much a hair thins toward its tip (default 1: pointed)\n"
    "  --hair-size auto|N     hair-height texture side, a power of two (default auto)\n"
    "  --seed N               random seed (default 1)\n"
    "  --length-map IMG       grey image over the mesh's UVs scaling hair length\n"
    "  --density-map IMG      grey image over the mesh's UVs scaling hair density\n"
    "                         (read through the fur UV layout where the mesh has no UVs)\n"
    "  --undercoat D,L        a second, denser and shorter population in the same texture:\n"
    "                         D (1..16) times the density, L (0 < L <= 1) times the length\n"
    "groom (the way the hair lies; without a source it stands straight):\n"
    "  --comb X,Y,Z           object-space direction: each hair leans toward its projection\n"
    "                         onto the surface, standing straight where that vanishes (fading\n"
    "                         over the last 10 degrees to the normal)\n"
    "  --lean DEG             the lean from the normal, 0..85 (default 45); needs --comb or\n"
    "                         --comb-map\n"
    "  --comb-map IMG         tangent-space flow map over the mesh's UVs: R along +U (right),\n"
    "                         G up the image (\"green up\", as Flowmap Painter, Houdini and\n"
    "                         Unity paint them), 128 = none; the vector's length (at most 1)\n"
    "                         times --lean is the angle\n"
    "                         (a glTF vertex attribute _FUR_COMB, object space, its length the\n"
    "                         lean's sine, is used when neither --comb nor --comb-map is given)\n"
    "  --clump-size S         world units between clump centres (default 0: no clumps)\n"
    "  --clump C              0..1: how far the tips gather toward their clump's centre (default 0)\n"
    "  --curl N               turns per hair length, 0..16 (default 0)\n"
    "  --curl-radius R        world units, 0..the hair length (default 0)\n"
    "mesh:\n"
    "  --uv N                 UV set to use (default 0)\n"
    "  --fix-tiles            shift UV islands by whole tiles into [0,1] where that fixes them\n"
    "  --fur-uv auto|mesh|repack  the fur UV layout: auto (default) keeps the mesh's UVs when\n"
    "                         they pass the fur checks and lays the fur out anew when only UV\n"
    "                         checks fail (uv.missing, uv.overlap, uv.outside_unfixable, ...;\n"
    "                         said on stderr); mesh refuses such a mesh; repack always lays it\n"
    "                         out anew (charts from the mesh's UV islands, one texel density)\n"
    "  --gutter G             texels between charts of a new layout, at the hair texture's\n"
    "                         size and at least 2048 (default 4)\n"
    "  --fin-segments S       quads per fin strip for moving (bent) fur, 1..64 (default 4);\n"
    "                         without motion the straight fins are drawn as one quad\n"
    "  --weld-epsilon E       weld positions closer than E (default 0: exact)\n"
    "  --keep-nonmanifold-fins  keep fins on non-manifold edges (default: dropped)\n"
    "  --regen-tangents       compute tangents even where the file has them\n"
    "  --color IMG|#RRGGBB    base colour: an image read through the mesh's UVs, or a flat colour\n"
    "  --base-size N          base colour texture side (default: follows the input: the colour\n"
    "                         image's larger side rounded up to a power of two, at most the\n"
    "                         hair texture's and 2048; 4 for one flat colour)\n"
    "  --hair-format rgtc2|rg8  the hair texture's texels: block-compressed RGTC2 (BC5, 1 byte\n"
    "                         a texel; default) or RG8 (2 bytes)\n"
    "  --base-format bc1|rgba8  the base colour's: BC1 (half a byte a texel, no alpha;\n"
    "                         default) or RGBA8 (4 bytes)\n"
    "  --vertex-format compact|f32  normals and tangents as octahedral 16-bit pairs (4 and 8\n"
    "                         bytes a vertex, within 0.003 degrees; default) or f32 (12, 16)\n"
    "  --allow-outside DIR    files the mesh refers to may also lie in DIR (default: only\n"
    "                         in the mesh file's folder); repeatable\n"
    "  --force                bake despite validation errors (not triangles with an index\n"
    "                         out of range or a NaN/Inf position: no fur can stand on them)\n"
    "  --ignore CODE,...      --severity CODE=SEV,...   as in furbake validate\n"
    "output:\n"
    "  -o, --output OUT.fur   the asset (required)\n"
    "  --write-maps DIR       also write the hair, groom and base colour maps and the fur UV layout's\n"
    "                         overlay (layout.png) as PNGs for inspection\n"
    "  --json FILE|-          bake report: stage timings, counts, the validation report\n"
    "  --depfile FILE         Make-style dependencies of OUT.fur (the mesh, every file it read\n"
    "                         and the image options), read alike by GNU make and ninja; names\n"
    "                         neither can hold (control characters, \\ ; | = * ? [ ] & ^ ` < >\n"
    "                         quotes, a trailing ')', '%' in OUT.fur) are refused with exit 2\n"
    "  -q, --quiet            no summary;  -v, --verbose  stage timings on stderr\n"
    "  -h, --help             this text\n"
    "\n"
    "Outputs (-o, --json, --depfile, --write-maps) must not name an input (the mesh, a file\n"
    "it refers to, an image option) or each other, and must be regular files where they\n"
    "exist; such outputs are refused before any work. Numbers are decimal.\n"
    "\n"
    "exit status: 0 baked, 1 the mesh is at fault (validation errors, no triangles, an index\n"
    "             out of range, an unsupported primitive, a mesh even --force cannot bake,\n"
    "             e.g. without UVs under --fur-uv mesh), 2 usage error (bad option values,\n"
    "             outputs refused, parameters this mesh cannot take: no hair, too many\n"
    "             hairs, too much work),\n"
    "             3 an input cannot be read or the output cannot be written\n";

static int hex_digit(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10
         : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}

/* Exactly '#' and six hexadecimal digits (strtol would take signs and blanks). */
static int parse_hex_color(const char *s, float out[4])
{
    if (s[0] != '#' || strlen(s) != 7)
        return -1;
    for (int k = 0; k < 3; k++) {
        int hi = hex_digit(s[1 + 2 * k]), lo = hex_digit(s[2 + 2 * k]);
        if (hi < 0 || lo < 0)
            return -1;
        float c = (float)(16 * hi + lo) / 255.0f; /* sRGB in, linear out */
        out[k] = c <= 0.04045f ? c / 12.92f : powf((c + 0.055f) / 1.055f, 2.4f);
    }
    out[3] = 1.0f;
    return 0;
}

static int load_map(const char *path, uint8_t **rgba, uint32_t *w, uint32_t *h)
{
    bake_error err = {0};
    uint8_t *px = NULL;
    if (bake_image_load(path, w, h, &px, &err) != BAKE_OK) {
        fprintf(stderr, "furbake bake: %s\n", err.message);
        return -1;
    }
    *rgba = px;
    return 0;
}

/* --- the depfile: one Make rule that GNU make and ninja read alike ---
 *
 * Both were tried on every printable ASCII character (tests/cli/test_depfile.c
 * runs both on the names this accepts). Written escaped: a space and '#' as
 * "\ " and "\#", '$' as "$$", ':' as "\:", a leading '~' (make's home
 * folder) behind "./". Refused, as neither can hold them: control characters
 * (a newline would start a recipe line), '\', ';' (a recipe after it), '|'
 * (order-only), '=' (a target-specific variable), '*' '?' '[' ']' (make globs
 * them), '&' '^' '`' '<' '>' quotes (ninja ends a name there), a name ending in
 * ')' (make's archive members), and '%' in the target (a pattern rule). */
static int depfile_char_ok(unsigned char c, int target)
{
    if (c >= 0x80 || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))
        return 1;
    return strchr(target ? "+,-./_~(){}@!:#$ " : "+,-./_~(){}@!:#$ %", c) != NULL;
}

/* NULL when the depfile can hold name, else why not (a static string). */
static const char *depfile_refusal(const char *name, int target)
{
    static char why[64];
    size_t n = strlen(name);
    if (n == 0)
        return "an empty name";
    for (const unsigned char *p = (const unsigned char *)name; *p; p++)
        if (!depfile_char_ok(*p, target)) {
            if (*p < 0x20 || *p == 0x7f)
                snprintf(why, sizeof why, "control character 0x%02x", *p);
            else
                snprintf(why, sizeof why, "character '%c'", *p);
            return why;
        }
    if (name[n - 1] == ')')
        return "a name ending in ')'";
    return NULL;
}

/* 0, or EXIT_USAGE after saying which name the depfile cannot hold. */
static int depfile_check(const char *name, int target)
{
    const char *why = depfile_refusal(name, target);
    if (!why)
        return 0;
    /* the name as C would spell it: its control characters must not reach the terminal */
    fputs("furbake bake: --depfile: the file name \"", stderr);
    for (const unsigned char *p = (const unsigned char *)name; *p; p++)
        if (*p == '\n' || *p == '\t' || *p == '\\' || *p == '"')
            fprintf(stderr, "\\%c", *p == '\n' ? 'n' : *p == '\t' ? 't' : *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(stderr, "\\x%02x", *p);
        else
            fputc(*p, stderr);
    fprintf(stderr, "\" holds %s, which Make and ninja cannot read in a dependency: refusing\n", why);
    return EXIT_USAGE;
}

static void depfile_path(FILE *f, const char *p)
{
    fputc(' ', f);
    if (*p == '~')
        fputs("./", f);
    for (; *p; p++) {
        if (*p == ' ' || *p == '#' || *p == ':')
            fputc('\\', f);
        if (*p == '$')
            fputc('$', f);
        fputc(*p, f);
    }
}

static int write_depfile(const char *path, const char *out, const bake_mesh *mesh, const char *mesh_arg,
                         const char *const extra[], int nextra)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return -1;
    depfile_path(f, out);
    fputc(':', f);
    if (!cli_is_builtin(mesh_arg))
        depfile_path(f, mesh_arg);
    for (uint32_t i = 0; i < mesh->file_count; i++)
        depfile_path(f, mesh->files[i]);
    for (int i = 0; i < nextra; i++)
        if (extra[i])
            depfile_path(f, extra[i]);
    fclose(f);
    bake_error err = {0};
    /* The leading space before the target is dropped. */
    int rc = cli_write_text(path, buf + 1, &err);
    if (rc)
        fprintf(stderr, "furbake bake: %s\n", err.message);
    free(buf);
    return rc;
}

static void print_stats(const bake_stats *s)
{
    fprintf(stderr, "  stages:");
    for (int i = 0; i < BAKE_STAGE_COUNT_; i++)
        fprintf(stderr, " %s %.1f ms", bake_stage_name((bake_stage)i), 1e3 * s->seconds[i]);
    fprintf(stderr, "; total %.1f ms\n", 1e3 * s->total_seconds);
}

/* What the import left out, for the report: {name, count}. */
typedef struct left_item {
    const char *text, *key;
    uint32_t n;
} left_item;

static size_t left_out_items(const bake_mesh *mesh, left_item out[5])
{
    const bake_left_out *l = &mesh->left_out;
    const left_item all[5] = {
        {"morph targets", "morph_targets", l->morph_targets},
        {"morph weight animation channels", "morph_channels", l->morph_channels},
        {"animation channels on nodes that are not joints of a kept skin", "other_channels", l->other_channels},
        {"animation clips with no joint channel", "clips", l->clips},
        {"skins (the scene's primitives are not all skinned by one skin)", "skins", l->skins},
    };
    size_t n = 0;
    for (size_t i = 0; i < 5; i++)
        if (all[i].n)
            out[n++] = all[i];
    return n;
}

static int write_json(const char *path, const char *out, const bake_stats *s, const bake_report *report,
                      const bake_mesh *mesh, const bake_desc *d, int baked)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "schema", "furbake.bake/1");
    cli_json_add_string(root, "output", out);
    cJSON_AddStringToObject(root, "result", baked ? "baked" : "refused");
    if (baked) {
        cJSON *c = cJSON_AddObjectToObject(root, "counts");
        const struct { const char *name; double value; } counts[] = {
            {"vertices", s->vertices}, {"triangles", s->triangles}, {"welded_vertices", s->welded_vertices},
            {"edges", s->edges}, {"boundary_edges", s->boundary_edges}, {"nonmanifold_edges", s->nonmanifold_edges},
            {"fins", s->fins}, {"split_vertices", s->split_vertices}, {"fixed_islands", s->fixed_islands},
            {"hairs", (double)s->hairs}, {"hair_size", s->hair_size}, {"base_size", s->base_size},
            {"asset_bytes", (double)s->asset_bytes}, {"hair_bytes", (double)s->hair_bytes},
            {"base_bytes", (double)s->base_bytes},
        };
        for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++)
            cJSON_AddNumberToObject(c, counts[i].name, counts[i].value);
        if (isfinite(s->tangent_mean_deg)) {
            cJSON *t = cJSON_AddObjectToObject(root, "tangents_vs_file_deg");
            cJSON_AddNumberToObject(t, "mean", s->tangent_mean_deg);
            cJSON_AddNumberToObject(t, "max", s->tangent_max_deg);
        }
        cJSON *sec = cJSON_AddObjectToObject(root, "seconds");
        for (int i = 0; i < BAKE_STAGE_COUNT_; i++)
            cJSON_AddNumberToObject(sec, bake_stage_name((bake_stage)i), s->seconds[i]);
        cJSON_AddNumberToObject(sec, "total", s->total_seconds);
        /* the mode asked for, then the layout as made: META's description of it (bake/asset.h) */
        cJSON *fu = cJSON_AddObjectToObject(root, "fur_uv");
        cJSON_AddStringToObject(fu, "mode", bake_fur_uv_name(d->fur_uv));
        char *made = bake_stats_fur_uv_json(s);
        cJSON *desc = made ? cJSON_Parse(made) : NULL;
        bake_free(made);
        while (desc && desc->child) {
            cJSON *item = cJSON_DetachItemViaPointer(desc, desc->child);
            cJSON_AddItemToObject(fu, item->string, item);
        }
        cJSON_Delete(desc);
        cJSON *g = cJSON_AddObjectToObject(root, "groom");
        cJSON_AddStringToObject(g, "source", bake_groom_source_name(s->groom_source));
        if (d->groom.has_comb) {
            const double cv[3] = {d->groom.comb[0], d->groom.comb[1], d->groom.comb[2]};
            cJSON_AddItemToObject(g, "comb", cJSON_CreateDoubleArray(cv, 3));
        }
        if (s->groom_source == BAKE_GROOM_COMB || s->groom_source == BAKE_GROOM_COMB_MAP)
            cJSON_AddNumberToObject(g, "lean", s->groom_lean_deg);
        const struct { const char *name; double value; } gf[] = {
            {"clump_size", d->groom.clump_size}, {"clump", d->groom.clump}, {"curl", d->groom.curl},
            {"curl_radius", d->groom.curl_radius}, {"uv_per_world", s->uv_per_world},
            {"leaning_texels", (double)s->groom_leaning_texels}, {"bytes", (double)s->groom_bytes},
            {"bytes_per_hair_texel", s->hair_size ? (double)s->groom_bytes / ((double)s->hair_size * s->hair_size) : 0},
        };
        for (size_t i = 0; i < sizeof gf / sizeof gf[0]; i++)
            cJSON_AddNumberToObject(g, gf[i].name, gf[i].value);
        const double uc[2] = {d->hair.undercoat_density, d->hair.undercoat_length};
        cJSON_AddItemToObject(g, "undercoat", cJSON_CreateDoubleArray(uc, 2));
        cJSON *sk = cJSON_AddObjectToObject(root, "skin");
        cJSON_AddNumberToObject(sk, "joints", mesh->skin ? mesh->skin->joint_count : 0);
        cJSON_AddNumberToObject(sk, "clips", mesh->skin ? mesh->skin->clip_count : 0);
    }
    /* what the import left out, also when the bake was refused */
    cJSON *lo = cJSON_AddObjectToObject(root, "left_out");
    left_item items[5];
    size_t n = left_out_items(mesh, items);
    for (size_t i = 0; i < n; i++)
        cJSON_AddNumberToObject(lo, items[i].key, items[i].n);
    cJSON_AddItemToObject(root, "validation", cli_json_report(report));
    bake_error err = {0};
    int rc = cli_write_json(path, root, &err);
    if (rc)
        fprintf(stderr, "furbake bake: %s\n", err.message);
    cJSON_Delete(root);
    return rc;
}

enum { OPT_DENSITY = 300, OPT_LENGTH, OPT_VARIATION, OPT_RADIUS, OPT_TAPER, OPT_HAIR_SIZE, OPT_SEED,
       OPT_LENGTH_MAP, OPT_DENSITY_MAP, OPT_UV, OPT_FIX_TILES, OPT_FIN_SEGMENTS, OPT_WELD, OPT_KEEP_NM,
       OPT_REGEN, OPT_COLOR, OPT_BASE_SIZE, OPT_FORCE, OPT_IGNORE, OPT_SEVERITY, OPT_WRITE_MAPS, OPT_JSON,
       OPT_DEPFILE, OPT_ALLOW_OUTSIDE, OPT_FUR_UV, OPT_GUTTER, OPT_COMB, OPT_LEAN, OPT_COMB_MAP,
       OPT_CLUMP_SIZE, OPT_CLUMP, OPT_CURL, OPT_CURL_RADIUS, OPT_UNDERCOAT, OPT_HAIR_FORMAT, OPT_BASE_FORMAT,
       OPT_VERTEX_FORMAT };

/* n comma-separated decimal numbers, exactly. */
static int parse_list(const char *s, int n, double *out)
{
    char buf[256];
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    char *p = buf;
    for (int i = 0; i < n; i++) {
        char *end = strchr(p, ',');
        if ((i < n - 1) != (end != NULL))
            return -1;
        if (end)
            *end = 0;
        if (cli_parse_double(p, &out[i]))
            return -1;
        p = end ? end + 1 : p;
    }
    return 0;
}

int cmd_bake(int argc, char **argv)
{
    static const struct option opts[] = {
        {"density", required_argument, 0, OPT_DENSITY},
        {"length", required_argument, 0, OPT_LENGTH},
        {"length-variation", required_argument, 0, OPT_VARIATION},
        {"hair-radius", required_argument, 0, OPT_RADIUS},
        {"taper", required_argument, 0, OPT_TAPER},
        {"hair-size", required_argument, 0, OPT_HAIR_SIZE},
        {"seed", required_argument, 0, OPT_SEED},
        {"length-map", required_argument, 0, OPT_LENGTH_MAP},
        {"density-map", required_argument, 0, OPT_DENSITY_MAP},
        {"uv", required_argument, 0, OPT_UV},
        {"fix-tiles", no_argument, 0, OPT_FIX_TILES},
        {"fur-uv", required_argument, 0, OPT_FUR_UV},
        {"gutter", required_argument, 0, OPT_GUTTER},
        {"fin-segments", required_argument, 0, OPT_FIN_SEGMENTS},
        {"weld-epsilon", required_argument, 0, OPT_WELD},
        {"keep-nonmanifold-fins", no_argument, 0, OPT_KEEP_NM},
        {"regen-tangents", no_argument, 0, OPT_REGEN},
        {"color", required_argument, 0, OPT_COLOR},
        {"base-size", required_argument, 0, OPT_BASE_SIZE},
        {"force", no_argument, 0, OPT_FORCE},
        {"ignore", required_argument, 0, OPT_IGNORE},
        {"severity", required_argument, 0, OPT_SEVERITY},
        {"write-maps", required_argument, 0, OPT_WRITE_MAPS},
        {"json", required_argument, 0, OPT_JSON},
        {"depfile", required_argument, 0, OPT_DEPFILE},
        {"allow-outside", required_argument, 0, OPT_ALLOW_OUTSIDE},
        {"comb", required_argument, 0, OPT_COMB},
        {"lean", required_argument, 0, OPT_LEAN},
        {"comb-map", required_argument, 0, OPT_COMB_MAP},
        {"clump-size", required_argument, 0, OPT_CLUMP_SIZE},
        {"clump", required_argument, 0, OPT_CLUMP},
        {"curl", required_argument, 0, OPT_CURL},
        {"curl-radius", required_argument, 0, OPT_CURL_RADIUS},
        {"undercoat", required_argument, 0, OPT_UNDERCOAT},
        {"hair-format", required_argument, 0, OPT_HAIR_FORMAT},
        {"base-format", required_argument, 0, OPT_BASE_FORMAT},
        {"vertex-format", required_argument, 0, OPT_VERTEX_FORMAT},
        {"output", required_argument, 0, 'o'},
        {"quiet", no_argument, 0, 'q'},
        {"verbose", no_argument, 0, 'v'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    bake_desc d = {0};
    /* Pointed tips and lengths varied by half: a soft silhouette by default (README "Defaults"). */
    d.hair.taper = 1.0;
    d.hair.length_variation = 0.5;
    d.hair.seed = 1;
    d.groom.use_attribute = 1;
    /* Block-compressed textures by default (README "Asset size"). */
    d.compress_hair = d.compress_base = 1;
    d.compact_vertices = 1;
    const char *out = NULL, *json = NULL, *depfile = NULL, *length_map = NULL, *density_map = NULL;
    const char *comb_map = NULL;
    double pair[3];
    int quiet = 0, verbose = 0, c, li = 0;
    const char *bad;
    double x;
    uint32_t u;
    optind = 1;
    while ((c = getopt_long(argc, argv, "o:qvh", opts, &li)) != -1) {
        switch (c) {
        case OPT_DENSITY:
            if (cli_parse_double(optarg, &d.hair.density) || d.hair.density <= 0) goto usage_bad;
            break;
        case OPT_LENGTH:
            if (cli_parse_double(optarg, &d.hair.length) || d.hair.length <= 0) goto usage_bad;
            break;
        case OPT_VARIATION:
            if (cli_parse_double(optarg, &x) || x < 0 || x > 1) goto usage_bad;
            d.hair.length_variation = x;
            break;
        case OPT_RADIUS:
            if (cli_parse_double(optarg, &d.hair.radius) || d.hair.radius <= 0) goto usage_bad;
            break;
        case OPT_TAPER:
            if (cli_parse_double(optarg, &x) || x < 0 || x > 1) goto usage_bad;
            d.hair.taper = x;
            break;
        case OPT_HAIR_SIZE:
            if (strcmp(optarg, "auto") == 0)
                d.hair.size = 0;
            else if (cli_parse_u32(optarg, &u) || u < 16 || u > 16384 || (u & (u - 1)))
                goto usage_bad;
            else
                d.hair.size = u;
            break;
        case OPT_SEED:
            if (cli_parse_u32(optarg, &u)) goto usage_bad;
            d.hair.seed = u;
            break;
        case OPT_COMB:
            if (parse_list(optarg, 3, d.groom.comb) ||
                !(fabs(d.groom.comb[0]) + fabs(d.groom.comb[1]) + fabs(d.groom.comb[2]) > 0) ||
                !isfinite(d.groom.comb[0] + d.groom.comb[1] + d.groom.comb[2]))
                goto usage_bad;
            d.groom.has_comb = 1;
            break;
        case OPT_LEAN:
            if (cli_parse_double(optarg, &d.groom.lean_deg) || d.groom.lean_deg < 0 || d.groom.lean_deg > 85)
                goto usage_bad;
            d.groom.has_lean = 1;
            break;
        case OPT_COMB_MAP: comb_map = optarg; break;
        case OPT_CLUMP_SIZE:
            if (cli_parse_double(optarg, &d.groom.clump_size) || d.groom.clump_size < 0) goto usage_bad;
            break;
        case OPT_CLUMP:
            if (cli_parse_double(optarg, &d.groom.clump) || d.groom.clump < 0 || d.groom.clump > 1) goto usage_bad;
            break;
        case OPT_CURL:
            if (cli_parse_double(optarg, &d.groom.curl) || d.groom.curl < 0 || d.groom.curl > 16) goto usage_bad;
            break;
        case OPT_CURL_RADIUS:
            if (cli_parse_double(optarg, &d.groom.curl_radius) || d.groom.curl_radius < 0) goto usage_bad;
            break;
        case OPT_UNDERCOAT:
            if (parse_list(optarg, 2, pair) || pair[0] < 1 || pair[0] > 16 || !(pair[1] > 0) || pair[1] > 1)
                goto usage_bad;
            d.hair.undercoat_density = pair[0];
            d.hair.undercoat_length = pair[1];
            break;
        case OPT_LENGTH_MAP: length_map = optarg; break;
        case OPT_DENSITY_MAP: density_map = optarg; break;
        case OPT_UV:
            if (cli_parse_u32(optarg, &d.uv_set) || d.uv_set >= BAKE_MAX_UV_SETS) goto usage_bad;
            break;
        case OPT_FIX_TILES: d.fix_tiles = 1; break;
        case OPT_FUR_UV:
            if (strcmp(optarg, "auto") == 0) d.fur_uv = BAKE_FUR_UV_AUTO;
            else if (strcmp(optarg, "mesh") == 0) d.fur_uv = BAKE_FUR_UV_MESH;
            else if (strcmp(optarg, "repack") == 0) d.fur_uv = BAKE_FUR_UV_REPACK;
            else goto usage_bad;
            break;
        case OPT_GUTTER:
            if (cli_parse_double(optarg, &d.gutter_texels) || d.gutter_texels < 1 || d.gutter_texels > 256)
                goto usage_bad;
            break;
        case OPT_FIN_SEGMENTS:
            if (cli_parse_u32(optarg, &d.fin_segments) || d.fin_segments < 1 || d.fin_segments > 64)
                goto usage_bad;
            break;
        case OPT_WELD:
            if (cli_parse_double(optarg, &d.weld_epsilon) || d.weld_epsilon < 0) goto usage_bad;
            break;
        case OPT_KEEP_NM: d.keep_nonmanifold_fins = 1; break;
        case OPT_REGEN: d.regen_tangents = 1; break;
        case OPT_COLOR:
            if (optarg[0] == '#') {
                if (parse_hex_color(optarg, d.flat_color)) goto usage_bad;
                d.has_flat_color = 1;
            } else {
                d.color_image = optarg;
            }
            break;
        case OPT_BASE_SIZE:
            if (cli_parse_u32(optarg, &d.base_size) || d.base_size < 1 || d.base_size > 16384 ||
                (d.base_size & (d.base_size - 1)))
                goto usage_bad;
            break;
        case OPT_HAIR_FORMAT:
            if (strcmp(optarg, "rgtc2") && strcmp(optarg, "rg8")) goto usage_bad;
            d.compress_hair = strcmp(optarg, "rgtc2") == 0;
            break;
        case OPT_BASE_FORMAT:
            if (strcmp(optarg, "bc1") && strcmp(optarg, "rgba8")) goto usage_bad;
            d.compress_base = strcmp(optarg, "bc1") == 0;
            break;
        case OPT_VERTEX_FORMAT:
            if (strcmp(optarg, "compact") && strcmp(optarg, "f32")) goto usage_bad;
            d.compact_vertices = strcmp(optarg, "compact") == 0;
            break;
        case OPT_FORCE: d.force = 1; break;
        case OPT_IGNORE:
            if ((bad = cli_parse_codes(optarg, &d.validate.ignore_mask))) {
                fprintf(stderr, "furbake bake: --ignore: unknown code '%s'\n", bad);
                return EXIT_USAGE;
            }
            break;
        case OPT_SEVERITY:
            if ((bad = cli_parse_severities(optarg, &d.validate))) {
                fprintf(stderr, "furbake bake: --severity: expected CODE=error|warning|info, got '%s'\n", bad);
                return EXIT_USAGE;
            }
            break;
        case OPT_WRITE_MAPS: d.write_maps_dir = optarg; break;
        case OPT_JSON: json = optarg; break;
        case OPT_DEPFILE: depfile = optarg; break;
        case OPT_ALLOW_OUTSIDE: if (cli_allow_outside(optarg)) goto usage_bad; break;
        case 'o': out = optarg; break;
        case 'q': quiet = 1; break;
        case 'v': verbose = 1; break;
        case 'h': fputs(bake_usage, stdout); return EXIT_PASS;
        default: fputs(bake_usage, stderr); return EXIT_USAGE;
        }
    }
    if (optind != argc - 1 || !out) {
        fprintf(stderr, "furbake bake: %s\n\n%s", !out ? "no output given (-o OUT.fur)" : "expected one MESH",
                bake_usage);
        return EXIT_USAGE;
    }
    const char *mesh_arg = argv[optind];
    /* The groom's combinations and the curl radius against a given length, before any work. */
    if (d.groom.has_lean && !d.groom.has_comb && !comb_map) {
        fprintf(stderr, "furbake bake: --lean needs a direction: give --comb or --comb-map\n");
        return EXIT_USAGE;
    }
    if (d.groom.has_comb && comb_map) {
        fprintf(stderr, "furbake bake: --comb and --comb-map: give one of them\n");
        return EXIT_USAGE;
    }
    if (d.hair.length > 0 && d.groom.curl_radius > d.hair.length) {
        fprintf(stderr, "furbake bake: --curl-radius %g: at most the hair length (--length %g)\n",
                d.groom.curl_radius, d.hair.length);
        return EXIT_USAGE;
    }
    /* Outputs that would destroy an input or each other: refused before any work. */
    char maps[5][4200];
    static const char *const map_names[5] = {"hair-height.png", "hair-distance.png", "base.png", "layout.png",
                                             "groom.png"};
    for (int i = 0; i < 5; i++)
        snprintf(maps[i], sizeof maps[i], "%s/%s", d.write_maps_dir ? d.write_maps_dir : ".", map_names[i]);
    tool_output outs[] = {
        {"-o", out, 0},
        {"--json", json, 1},
        {"--depfile", depfile, 1},
        {"--write-maps", d.write_maps_dir ? maps[0] : NULL, 0},
        {"--write-maps", d.write_maps_dir ? maps[1] : NULL, 0},
        {"--write-maps", d.write_maps_dir ? maps[2] : NULL, 0},
        {"--write-maps", d.write_maps_dir ? maps[3] : NULL, 0},
        {"--write-maps", d.write_maps_dir ? maps[4] : NULL, 0},
    };
    const size_t nouts = sizeof outs / sizeof outs[0];
    if (strcmp(out, "-") == 0) {
        fprintf(stderr, "furbake bake: -o -: the asset cannot go to standard output; name a file\n");
        return EXIT_USAGE;
    }
    if (d.write_maps_dir) {
        struct stat st;
        if (!*d.write_maps_dir || (stat(d.write_maps_dir, &st) == 0 && !S_ISDIR(st.st_mode))) {
            fprintf(stderr, "furbake bake: --write-maps '%s': not a directory\n", d.write_maps_dir);
            return EXIT_USAGE;
        }
    }
    {
        const char *ins[] = {cli_is_builtin(mesh_arg) ? NULL : mesh_arg, length_map, density_map, d.color_image,
                             comb_map};
        int bad_out = tool_check_outputs("furbake bake", outs, nouts, ins, NULL, 5);
        if (bad_out)
            return bad_out;
    }
    if (depfile) {
        /* The names a depfile would hold, as far as they are known before the import. */
        const char *names[] = {cli_is_builtin(mesh_arg) ? NULL : mesh_arg, length_map, density_map,
                               d.color_image, comb_map};
        int bad_name = depfile_check(out, 1);
        for (size_t i = 0; !bad_name && i < sizeof names / sizeof names[0]; i++)
            if (names[i])
                bad_name = depfile_check(names[i], 0);
        if (bad_name)
            return bad_name;
    }
    uint8_t *lmap = NULL, *dmap = NULL;
    if (length_map && load_map(length_map, &lmap, &d.hair.length_map_w, &d.hair.length_map_h))
        return EXIT_UNREADABLE;
    if (density_map && load_map(density_map, &dmap, &d.hair.density_map_w, &d.hair.density_map_h)) {
        bake_free(lmap);
        return EXIT_UNREADABLE;
    }
    uint8_t *cmap = NULL;
    if (comb_map && load_map(comb_map, &cmap, &d.groom.comb_map_w, &d.groom.comb_map_h)) {
        bake_free(lmap);
        bake_free(dmap);
        return EXIT_UNREADABLE;
    }
    d.hair.length_map = lmap;
    d.hair.density_map = dmap;
    d.groom.comb_map = cmap;

    int rc = EXIT_PASS;
    bake_error err = {0};
    bake_mesh *mesh = NULL;
    bake_report *report = NULL;
    bake_stats stats;
    bake_result lr = cli_load_mesh(mesh_arg, &mesh, &err);
    if (lr != BAKE_OK) {
        fprintf(stderr, "furbake bake: %s\n", err.message);
        rc = cli_exit_code(lr);
        goto done;
    }
    /* The files the mesh referenced (materials, textures, buffers) are inputs too. */
    if (mesh->file_count && (rc = tool_check_outputs("furbake bake", outs, nouts,
                                                     (const char *const *)mesh->files, NULL, mesh->file_count)))
        goto done;
    /* ... and the names of those files, before the bake writes anything. */
    for (uint32_t i = 0; depfile && !rc && i < mesh->file_count; i++)
        rc = depfile_check(mesh->files[i], 0);
    if (rc)
        goto done;
    cli_progress prog;
    left_item items[5];
    const size_t nleft = left_out_items(mesh, items);
    for (size_t i = 0; !quiet && i < nleft; i++)
        fprintf(stderr, "furbake bake: note: %u %s left out\n", items[i].n, items[i].text);
    cli_progress_init(&prog, "bake", quiet ? 0 : mesh->triangle_count);
    d.progress = cli_progress_update;
    d.progress_user = &prog;
    bake_result r = bake_asset(mesh, &d, out, &report, &stats, &err);
    cli_progress_done(&prog);
    if (report && !quiet && (r == BAKE_ERR_VALIDATION || verbose))
        cli_print_report(report, mesh_arg, verbose);
    if (r != BAKE_OK) {
        fprintf(stderr, "furbake bake: %s\n", err.message);
        /* The mesh's own faults exit 1; parameters the mesh cannot take, 2; files, 3. */
        rc = cli_exit_code(r);
        if (json)
            write_json(json, out, &stats, report, mesh, &d, 0);
        goto done;
    }
    if (!quiet && stats.fins == 0)
        fprintf(stderr, "furbake bake: warning: the asset has no fins (%s)\n",
                stats.edges == 0 ? "the welded mesh has no edges" : "every edge is non-manifold; see --keep-nonmanifold-fins");
    if (!quiet && stats.hairs == 0)
        fprintf(stderr, "furbake bake: warning: the asset has no hairs (none landed inside the texture, or the "
                        "density and length maps removed them all)\n");
    if (!quiet && stats.repacked)
        fprintf(stderr, "furbake bake: %s: %s%s: the fur is laid out anew: %u charts, packing efficiency %.1f%%\n",
                mesh_arg, stats.layout_reason < BAKE_CHECK_COUNT_ ? "the mesh's UVs fail " : "--fur-uv repack",
                stats.layout_reason < BAKE_CHECK_COUNT_ ? bake_check_code(stats.layout_reason) : "",
                stats.charts, 100.0 * stats.efficiency);
    if (!quiet && mesh->skin)
        fprintf(stderr, "furbake bake: skin of %u joints and %u animation clips kept\n", mesh->skin->joint_count,
                mesh->skin->clip_count);
    if (!quiet) {
        fprintf(stderr, "%s: baked %s: %u triangles, %u fins, %llu hairs on a %ux%u hair map, %.1f MB in %.2f s\n",
                mesh_arg, out, stats.triangles, stats.fins, (unsigned long long)stats.hairs, stats.hair_size,
                stats.hair_size, stats.asset_bytes / 1e6, stats.total_seconds);
        if (verbose)
            print_stats(&stats);
    }
    if (json && write_json(json, out, &stats, report, mesh, &d, 1))
        rc = EXIT_UNREADABLE;
    if (depfile) {
        const char *extra[] = {length_map, density_map, d.color_image, comb_map};
        if (write_depfile(depfile, out, mesh, mesh_arg, extra, 4))
            rc = EXIT_UNREADABLE;
    }

done:
    bake_report_free(report);
    bake_mesh_free(mesh);
    bake_free(lmap);
    bake_free(dmap);
    bake_free(cmap);
    return rc;

usage_bad:
    fprintf(stderr, "furbake bake: bad value '%s' for --%s\n", optarg, opts[li].name);
    return EXIT_USAGE;
}
