/* cmd_validate.c — `furbake validate`: the fur checks as a content-pipeline step. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "dir_walk.h"
#include "junit.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char validate_usage[] =
    "usage: furbake validate MESH|ASSET.fur... [options]\n"
    "\n"
    "Checks whether meshes can carry fur: UVs present and inside [0,1], no UV overlap\n"
    "(exact test), no NaN/Inf or bad indices; reports flips, degenerate triangles,\n"
    "coverage, islands, gutters, stretch, texel density and the welded topology.\n"
    "\n"
    "MESH is a .gltf .glb .obj .ply .off .stl or .drc file, a directory (every mesh\n"
    "and asset below it at any depth, one report each plus a total; each real folder and\n"
    "file once however links lead to it; hidden entries, dangling links and special files\n"
    "skipped and counted; none found is an error), or builtin:sphere[:N] / builtin:torus[:N].\n"
    "ASSET.fur (known by its magic bytes, whatever its name): a baked asset's fur UV\n"
    "layout (VUVF) gets the same checks, report and overlay; --uv 1 checks the mesh's\n"
    "own UVs it keeps (VUVM) where the bake laid the fur out anew. A damaged asset\n"
    "cannot be read (exit 3, the reader's reason).\n"
    "\n"
    "options:\n"
    "  --uv N                 UV set to check (default 0)\n"
    "  --size N               texture size for texel figures (default 2048)\n"
    "  --json FILE|-          write the JSON report (docs/validate-report.md) to FILE or stdout\n"
    "  --junit FILE|-         write a JUnit XML report for CI: a testcase per mesh, each failing\n"
    "                         check a <failure> (type and message: its code), warnings as\n"
    "                         <system-out>, a mesh that cannot be read an <error>\n"
    "  --overlay FILE.png     write the overlay picture; with several meshes, a directory\n"
    "  --overlay-size N       overlay picture size in pixels (default 1024)\n"
    "  --ignore CODE,...      drop these findings (the check still runs)\n"
    "  --severity CODE=SEV,...  override severities (SEV: error, warning, info)\n"
    "  --max-issues N         examples kept per finding (default 10)\n"
    "  --tolerance X          how far outside [0,1] a UV may lie (default 1e-4)\n"
    "  --overlap-threshold P  uv.overlap is an error above P percent of the UV area (default 0.1)\n"
    "  --weld-epsilon E       weld positions closer than E for topology (default 0: exact)\n"
    "  --allow-outside DIR    files a mesh refers to may also lie in DIR (default: only\n"
    "                         in the mesh file's folder); repeatable\n"
    "  -q, --quiet            no summary and no progress bar on stderr\n"
    "  -v, --verbose          every finding and each check's time on stderr\n"
    "  -h, --help             this text\n"
    "\n"
    "Overlay colours: stretch from blue (denser texels) over grey to orange (sparser);\n"
    "red outside [0,1] and not fixable, yellow outside but fixable by a whole-tile shift,\n"
    "magenta overlapping (overlaps add up), cyan flipped, white crosses degenerate.\n"
    "\n"
    "codes: uv.missing mesh.index_range mesh.nonfinite uv.outside_unfixable\n"
    "  uv.outside_fixable uv.overlap uv.flipped uv.degenerate mesh.degenerate\n"
    "  topo.nonmanifold_edges topo.nonmanifold_vertices topo.boundary_edges\n"
    "  topo.components uv.islands uv.gutter uv.coverage uv.stretch uv.texel_density\n"
    "  mesh.no_hair_area uv.low_coverage\n"
    "\n"
    "Outputs (--json, --junit, --overlay) must not name an input (a mesh or a file it refers to) or\n"
    "each other, and must be regular files where they exist: refused before any work.\n"
    "Numbers are decimal.\n"
    "\n"
    "exit status: 0 no errors, 1 errors found (validation errors, a mesh whose content\n"
    "             cannot be used: no triangles, an index out of range, an unsupported\n"
    "             primitive, or a directory with no mesh or asset below it), 2 usage error (bad option values, outputs refused, an\n"
    "             unknown builtin:), 3 an input cannot be read or an output not written\n";

typedef struct input {
    char *path;     /* as given or found */
    char *display;  /* name for reports and overlay file names */
} input;

typedef struct input_list {
    input *items;
    size_t count, cap;
} input_list;

static int push_input(input_list *l, const char *path, const char *display)
{
    if (l->count == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 16;
        input *n = realloc(l->items, cap * sizeof *n);
        if (!n)
            return -1;
        l->items = n;
        l->cap = cap;
    }
    l->items[l->count].path = strdup(path);
    l->items[l->count].display = strdup(display);
    if (!l->items[l->count].path || !l->items[l->count].display)
        return -1;
    l->count++;
    return 0;
}

static void free_inputs(input_list *l)
{
    for (size_t i = 0; i < l->count; i++) {
        free(l->items[i].path);
        free(l->items[i].display);
    }
    free(l->items);
    l->items = NULL;
    l->count = l->cap = 0;
}

/* dir_walk's callback: each mesh found goes on the input list. */
static int found_input(void *user, const char *path)
{
    return push_input(user, path, path);
}

/* Parses "a,b,c" codes into a mask; returns the bad code or NULL. */
const char *cli_parse_codes(char *list, uint32_t *mask)
{
    for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        bake_check c = bake_check_from_code(tok);
        if (c == BAKE_CHECK_COUNT_)
            return tok;
        *mask |= 1u << c;
    }
    return NULL;
}

const char *cli_parse_severities(char *list, bake_validate_desc *d)
{
    for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq)
            return tok;
        *eq = 0;
        bake_check c = bake_check_from_code(tok);
        bake_severity s = bake_severity_from_name(eq + 1);
        if (c == BAKE_CHECK_COUNT_ || s == BAKE_SEVERITY_COUNT_) {
            *eq = '=';
            return tok;
        }
        d->severity_override_mask |= 1u << c;
        d->severity_override[c] = s;
    }
    return NULL;
}

/* Length of the well-formed UTF-8 sequence at s (1..4), 0 if it is not one. */
static size_t utf8_len(const unsigned char *s)
{
    unsigned char c = s[0];
    if (c < 0x80)
        return 1;
    size_t len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    for (size_t i = 1; i < len; i++)
        if ((s[i] & 0xC0) != 0x80)
            return 0;
    if (len > 1 && ((c == 0xE0 && s[1] < 0xA0) || (c == 0xED && s[1] > 0x9F) || (c == 0xF0 && s[1] < 0x90) ||
                    (c == 0xF4 && s[1] > 0x8F)))
        return 0;
    return len;
}

/* The report item of an input that could not be validated. */
static cJSON *error_item(const char *source, const char *result, bake_result code, const char *message)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "schema", "furbake.validate/1");
    cli_json_add_string(j, "source", source);
    cJSON_AddStringToObject(j, "result", result);
    cJSON *e = cJSON_AddObjectToObject(j, "error");
    cJSON_AddStringToObject(e, "code", bake_result_name(code));
    cli_json_add_string(e, "message", message);
    return j;
}

char *cli_utf8_clean(const char *s)
{
    size_t n = strlen(s);
    char *out = malloc(3 * n + 1);
    if (!out)
        return NULL;
    size_t k = 0;
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        size_t len = utf8_len(p);
        if (len) {
            memcpy(out + k, p, len);
            k += len;
            p += len;
        } else {
            memcpy(out + k, "\xEF\xBF\xBD", 3); /* U+FFFD */
            k += 3;
            p++;
        }
    }
    out[k] = 0;
    return out;
}

/* Text for a terminal: printable UTF-8 as it is; control characters (C0, DEL,
 * C1: escape sequences) and bytes that are not UTF-8 as \xNN. */
void cli_print_safe(FILE *f, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        size_t n = utf8_len(p);
        if (n == 0 || *p < 0x20 || *p == 0x7f || (n == 2 && p[0] == 0xC2 && p[1] < 0xA0)) {
            size_t k = n ? n : 1;
            for (size_t i = 0; i < k; i++)
                fprintf(f, "\\x%02x", p[i]);
            p += k;
        } else {
            fwrite(p, 1, n, f);
            p += n;
        }
    }
}

void cli_print_report(const bake_report *r, const char *name, int verbose)
{
    const bake_finding *isl = bake_report_finding(r, BAKE_CHECK_UV_ISLANDS);
    fprintf(stderr, "%s: %s  %u triangles, UV set %u", name, r->failed ? "FAIL" : "pass",
            r->triangle_count, r->uv_set);
    if (!bake_report_finding(r, BAKE_CHECK_UV_MISSING)) {
        fprintf(stderr, ", %u island%s, coverage %.1f%%", r->island_count, r->island_count == 1 ? "" : "s",
                100.0 * r->coverage);
        if (isfinite(r->stretch.cv))
            fprintf(stderr, ", stretch cv %.2f", r->stretch.cv);
        else
            fprintf(stderr, ", stretch n/a (no triangle has both 3D and UV area)");
    }
    (void)isl;
    fputc('\n', stderr);
    for (uint32_t i = 0; i < r->finding_count; i++) {
        const bake_finding *f = &r->findings[i];
        if (f->severity == BAKE_SEVERITY_INFO && !verbose)
            continue;
        fprintf(stderr, "  %-7s %-26s %s\n", bake_severity_name(f->severity),
                bake_check_code(f->check), f->message);
    }
    if (verbose) {
        double total = 0;
        fprintf(stderr, "  timings:");
        for (int c = 0; c < BAKE_CHECK_COUNT_; c++)
            if (r->seconds[c] > 0) {
                fprintf(stderr, " %s %.1f ms", bake_check_code((bake_check)c), 1e3 * r->seconds[c]);
                total += r->seconds[c];
            }
        fprintf(stderr, "; total %.1f ms\n", 1e3 * total);
    }
}

/* An overlay file name for input display inside dir. */
static char *overlay_name(const char *dir, const char *display)
{
    size_t n = strlen(dir) + strlen(display) + 8;
    char *p = malloc(n);
    if (!p)
        return NULL;
    int k = snprintf(p, n, "%s/", dir);
    for (const char *s = display; *s && k < (int)n - 5; s++)
        p[k++] = (*s == '/' || *s == ':' || *s == ' ') ? '_' : *s;
    snprintf(p + k, n - (size_t)k, ".png");
    return p;
}

/* The outputs of a whole run: --json and each mesh's overlay. */
typedef struct run_outputs {
    tool_output *outs;
    char **names; /* the overlay names of a batch, one per input */
    size_t count, nnames;
} run_outputs;

static void free_run_outputs(run_outputs *ro)
{
    for (size_t i = 0; ro->names && i < ro->nnames; i++)
        free(ro->names[i]);
    free(ro->names);
    free(ro->outs);
    memset(ro, 0, sizeof *ro);
}

/* Each referenced file of every mesh (materials, textures, buffers) against every
 * output of the run, before any is written: one mesh's overlay must not be another
 * mesh's texture. The meshes are imported for their file lists only (an import
 * that fails is reported by the run itself). Returns 0 or an exit status. */
static int check_referenced_files(const input_list *inputs, const run_outputs *ro)
{
    size_t n = 0, cap = 0;
    char **files = NULL, **notes = NULL;
    int rc = 0;
    for (size_t i = 0; i < inputs->count && !rc; i++) {
        const input *in = &inputs->items[i];
        if (cli_is_builtin(in->path))
            continue;
        bake_mesh *m = NULL;
        bake_error e = {0};
        bake_result lr = cli_is_fur_file(in->path) ? cli_load_fur(in->path, &m, &e) : cli_load_mesh(in->path, &m, &e);
        for (uint32_t k = 0; lr == BAKE_OK && k < m->file_count && !rc; k++) {
            if (n == cap) {
                size_t nc = cap ? 2 * cap : 64;
                char **f = realloc(files, nc * sizeof *f), **t = f ? realloc(notes, nc * sizeof *t) : NULL;
                if (f)
                    files = f;
                if (t)
                    notes = t;
                if (!f || !t) {
                    rc = EXIT_UNREADABLE;
                    break;
                }
                cap = nc;
            }
            size_t nl = strlen(in->display) + 32;
            files[n] = strdup(m->files[k]);
            notes[n] = malloc(nl);
            if (!files[n] || !notes[n]) {
                free(files[n]);
                free(notes[n]);
                rc = EXIT_UNREADABLE;
                break;
            }
            snprintf(notes[n], nl, "(a file %s refers to)", in->display);
            n++;
        }
        bake_mesh_free(m);
    }
    if (rc)
        fprintf(stderr, "furbake validate: out of memory\n");
    else
        rc = tool_check_outputs("furbake validate", ro->outs, ro->count, (const char *const *)files,
                                (const char *const *)notes, n);
    for (size_t i = 0; i < n; i++) {
        free(files[i]);
        free(notes[i]);
    }
    free(files);
    free(notes);
    return rc;
}

enum { OPT_UV = 256, OPT_SIZE, OPT_JSON, OPT_OVERLAY, OPT_OVERLAY_SIZE, OPT_IGNORE, OPT_SEVERITY,
       OPT_MAX_ISSUES, OPT_TOLERANCE, OPT_OVERLAP, OPT_WELD, OPT_ALLOW_OUTSIDE, OPT_JUNIT };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int cmd_validate(int argc, char **argv)
{
    static const struct option opts[] = {
        {"uv", required_argument, 0, OPT_UV},
        {"size", required_argument, 0, OPT_SIZE},
        {"json", required_argument, 0, OPT_JSON},
        {"overlay", required_argument, 0, OPT_OVERLAY},
        {"overlay-size", required_argument, 0, OPT_OVERLAY_SIZE},
        {"ignore", required_argument, 0, OPT_IGNORE},
        {"severity", required_argument, 0, OPT_SEVERITY},
        {"max-issues", required_argument, 0, OPT_MAX_ISSUES},
        {"tolerance", required_argument, 0, OPT_TOLERANCE},
        {"overlap-threshold", required_argument, 0, OPT_OVERLAP},
        {"weld-epsilon", required_argument, 0, OPT_WELD},
        {"allow-outside", required_argument, 0, OPT_ALLOW_OUTSIDE},
        {"junit", required_argument, 0, OPT_JUNIT},
        {"quiet", no_argument, 0, 'q'},
        {"verbose", no_argument, 0, 'v'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    bake_validate_desc desc = {0};
    const char *json_path = NULL, *overlay_path = NULL, *junit_path = NULL;
    uint32_t overlay_size = 1024;
    int quiet = 0, verbose = 0, c, li = 0;
    const char *bad;
    optind = 1;
    while ((c = getopt_long(argc, argv, "qvh", opts, &li)) != -1) {
        switch (c) {
        case OPT_UV:
            if (cli_parse_u32(optarg, &desc.uv_set) || desc.uv_set >= BAKE_MAX_UV_SETS)
                goto usage_bad;
            break;
        case OPT_SIZE:
            if (cli_parse_u32(optarg, &desc.texture_size) || desc.texture_size < 1 ||
                desc.texture_size > 65536)
                goto usage_bad;
            break;
        case OPT_JSON: json_path = optarg; break;
        case OPT_JUNIT: junit_path = optarg; break;
        case OPT_OVERLAY: overlay_path = optarg; break;
        case OPT_OVERLAY_SIZE:
            if (cli_parse_u32(optarg, &overlay_size) || overlay_size < 16 || overlay_size > 16384)
                goto usage_bad;
            break;
        case OPT_IGNORE:
            if ((bad = cli_parse_codes(optarg, &desc.ignore_mask))) {
                fprintf(stderr, "furbake validate: --ignore: unknown code '%s'\n", bad);
                return EXIT_USAGE;
            }
            break;
        case OPT_SEVERITY:
            if ((bad = cli_parse_severities(optarg, &desc))) {
                fprintf(stderr, "furbake validate: --severity: expected CODE=error|warning|info, got '%s'\n", bad);
                return EXIT_USAGE;
            }
            break;
        case OPT_MAX_ISSUES:
            if (cli_parse_u32(optarg, &desc.max_examples) || desc.max_examples < 1)
                goto usage_bad;
            break;
        case OPT_TOLERANCE:
            if (cli_parse_double(optarg, &desc.uv_tolerance) || desc.uv_tolerance < 0)
                goto usage_bad;
            break;
        case OPT_OVERLAP:
            if (cli_parse_double(optarg, &desc.overlap_threshold) || desc.overlap_threshold < 0)
                goto usage_bad;
            break;
        case OPT_WELD:
            if (cli_parse_double(optarg, &desc.weld_epsilon) || desc.weld_epsilon < 0)
                goto usage_bad;
            break;
        case OPT_ALLOW_OUTSIDE:
            if (cli_allow_outside(optarg))
                goto usage_bad;
            break;
        case 'q': quiet = 1; break;
        case 'v': verbose = 1; break;
        case 'h': fputs(validate_usage, stdout); return EXIT_PASS;
        default: fputs(validate_usage, stderr); return EXIT_USAGE;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, "furbake validate: no mesh given\n\n%s", validate_usage);
        return EXIT_USAGE;
    }
    if (json_path && junit_path && !strcmp(json_path, "-") && !strcmp(junit_path, "-")) {
        fprintf(stderr, "furbake validate: --json - and --junit -: only one report can go to stdout\n");
        return EXIT_USAGE;
    }

    input_list inputs = {0};
    int batch = argc - optind > 1, any_unreadable = 0, empty_dirs = 0;
    for (int i = optind; i < argc; i++) {
        struct stat st;
        if (!cli_is_builtin(argv[i]) && stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            batch = 1;
            size_t before = inputs.count;
            dir_walk_stats w;
            int wr = dir_walk(argv[i], verbose, found_input, &inputs, &w);
            if (wr == -1) {
                fprintf(stderr, "furbake validate: %s: out of memory\n", argv[i]);
                any_unreadable = 1;
            } else if (wr != 0) {
                any_unreadable = 1; /* dir_walk named the folder or entry */
            } else if (inputs.count == before) {
                /* a folder given to check that holds nothing to check is an error: a pipeline
                 * must not pass having checked nothing */
                fprintf(stderr, "furbake validate: %s: no meshes found (in %zu folder%s)\n", argv[i], w.folders,
                        w.folders == 1 ? "" : "s");
                empty_dirs++;
            }
            if (!quiet && (w.hidden || w.dangling || w.revisits || w.other))
                fprintf(stderr,
                        "furbake validate: %s: skipped %zu hidden entr%s, %zu dangling link%s, %zu folder%s or "
                        "file%s already visited (links), %zu special file%s%s\n",
                        argv[i], w.hidden, w.hidden == 1 ? "y" : "ies", w.dangling, w.dangling == 1 ? "" : "s",
                        w.revisits, w.revisits == 1 ? "" : "s", w.revisits == 1 ? "" : "s", w.other,
                        w.other == 1 ? "" : "s", verbose ? "" : " (-v lists them)");
        } else if (push_input(&inputs, argv[i], argv[i]) != 0) {
            fprintf(stderr, "furbake validate: out of memory\n");
            return EXIT_UNREADABLE;
        }
    }
    /* A builtin: that does not exist is a usage error, found before any mesh is read. */
    for (size_t i = 0; i < inputs.count; i++) {
        if (!cli_is_builtin(inputs.items[i].path))
            continue;
        bake_mesh *m = NULL;
        bake_error e = {0};
        bake_result br = cli_load_mesh(inputs.items[i].path, &m, &e);
        bake_mesh_free(m);
        if (br != BAKE_OK) {
            fprintf(stderr, "furbake validate: %s\n", e.message);
            free_inputs(&inputs);
            return cli_exit_code(br);
        }
    }
    /* Outputs that would destroy an input or each other: refused before any work. */
    run_outputs ro = {0};
    {
        size_t nin = inputs.count;
        const char **ins = malloc((nin ? nin : 1) * sizeof *ins);
        ro.outs = malloc((nin + 3) * sizeof *ro.outs);
        ro.names = calloc(nin ? nin : 1, sizeof *ro.names);
        ro.nnames = nin;
        int bad_out = !ins || !ro.outs || !ro.names ? EXIT_UNREADABLE : 0;
        if (!bad_out) {
            for (size_t i = 0; i < nin; i++)
                ins[i] = cli_is_builtin(inputs.items[i].path) ? NULL : inputs.items[i].path;
            ro.outs[ro.count++] = (tool_output){"--json", json_path, 1};
            ro.outs[ro.count++] = (tool_output){"--junit", junit_path, 1};
            if (overlay_path && !batch)
                ro.outs[ro.count++] = (tool_output){"--overlay", overlay_path, 0};
            if (overlay_path && batch) {
                struct stat st;
                if (!*overlay_path || (stat(overlay_path, &st) == 0 && !S_ISDIR(st.st_mode))) {
                    fprintf(stderr, "furbake validate: --overlay '%s': with several meshes, a directory\n",
                            overlay_path);
                    bad_out = EXIT_USAGE;
                }
                for (size_t i = 0; i < nin && !bad_out; i++)
                    if ((ro.names[i] = overlay_name(overlay_path, inputs.items[i].display)))
                        ro.outs[ro.count++] = (tool_output){"--overlay", ro.names[i], 0};
            }
        }
        if (!bad_out)
            bad_out = tool_check_outputs("furbake validate", ro.outs, ro.count, ins, NULL, nin);
        /* A batch's overlays are written one mesh at a time: every mesh's files are checked first. */
        if (!bad_out && overlay_path && batch)
            bad_out = check_referenced_files(&inputs, &ro);
        free(ins);
        if (bad_out) {
            free_run_outputs(&ro);
            free_inputs(&inputs);
            return bad_out;
        }
    }
    if (overlay_path && batch) {
        size_t n = strlen(overlay_path);
        if (n >= 4 && strcmp(overlay_path + n - 4, ".png") == 0) {
            fprintf(stderr, "furbake validate: with several meshes, --overlay names a directory\n");
            free_run_outputs(&ro);
            return EXIT_USAGE;
        }
        if (mkdir(overlay_path, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "furbake validate: %s: cannot create directory: %s\n", overlay_path,
                    strerror(errno));
            free_run_outputs(&ro);
            return EXIT_UNREADABLE;
        }
    }

    /* The JSON is assembled in memory (cJSON), then written in one go (atomically for files):
     * one report, or with several inputs a batch of them. */
    cJSON *files = json_path ? cJSON_CreateArray() : NULL;
    const int json = files != NULL;
    cli_junit *junit = junit_path ? cli_junit_new() : NULL;
    if (junit_path && !junit) {
        fprintf(stderr, "furbake validate: out of memory\n");
        cJSON_Delete(files);
        free_run_outputs(&ro);
        free_inputs(&inputs);
        return EXIT_UNREADABLE;
    }

    size_t passed = 0, failed = 0, unreadable = 0;
    int write_failed = 0, usage_fault = 0;
    for (size_t i = 0; i < inputs.count; i++) {
        const input *in = &inputs.items[i];
        bake_error err = {0};
        bake_mesh *mesh = NULL;
        bake_report *report = NULL;
        double t0 = now_seconds();
        /* A baked asset (its magic bytes, whatever its name): its fur UV layout. */
        bake_result lr = cli_is_fur_file(in->path) ? cli_load_fur(in->path, &mesh, &err)
                                                   : cli_load_mesh(in->path, &mesh, &err);
        if (lr != BAKE_OK) {
            /* The mesh's content at fault (no triangles, a bad index) fails it; a
             * file that cannot be read is unreadable; a bad builtin: is usage. */
            int code = cli_exit_code(lr);
            const char *result = code == EXIT_ERRORS ? "fail" : code == EXIT_USAGE ? "usage" : "unreadable";
            if (code == EXIT_ERRORS)
                failed++;
            else if (code == EXIT_USAGE)
                usage_fault = 1;
            else
                unreadable++;
            fprintf(stderr, "furbake validate: %s\n", err.message);
            if (json)
                cJSON_AddItemToArray(files, error_item(in->display, result, lr, err.message));
            if (junit && code != EXIT_USAGE &&
                cli_junit_problem(junit, in->display, code == EXIT_ERRORS, bake_result_name(lr), err.message,
                                  now_seconds() - t0))
                write_failed = 1;
            continue;
        }
        if (mesh->file_count) {
            /* The files the mesh refers to (materials, textures, buffers) are inputs too. */
            int bad_out = tool_check_outputs("furbake validate", ro.outs, ro.count,
                                             (const char *const *)mesh->files, NULL, mesh->file_count);
            if (bad_out) {
                bake_mesh_free(mesh);
                usage_fault = 1;
                break;
            }
        }
        cli_progress prog;
        cli_progress_init(&prog, in->display, mesh->triangle_count);
        prog.enabled = prog.enabled && !quiet;
        desc.progress = cli_progress_update;
        desc.progress_user = &prog;
        bake_result r = bake_validate(mesh, &desc, &report, &err);
        cli_progress_done(&prog);
        if (r != BAKE_OK) {
            unreadable++;
            fprintf(stderr, "furbake validate: %s: %s\n", in->display, err.message);
            if (json)
                cJSON_AddItemToArray(files, error_item(in->display, "unreadable", r, err.message));
            if (junit && cli_junit_problem(junit, in->display, 0, bake_result_name(r), err.message,
                                           now_seconds() - t0))
                write_failed = 1;
            bake_mesh_free(mesh);
            continue;
        }
        report->source = in->display;
        if (junit && cli_junit_report(junit, in->display, report, now_seconds() - t0))
            write_failed = 1;
        if (report->failed)
            failed++;
        else
            passed++;
        if (!quiet)
            cli_print_report(report, in->display, verbose);
        if (json) {
            cJSON *item = cli_json_report(report);
            if (cJSON_IsNull(item))
                write_failed = 1;
            cJSON_AddItemToArray(files, item);
        }
        if (overlay_path) {
            char *path = batch ? overlay_name(overlay_path, in->display) : strdup(overlay_path);
            uint8_t *rgba = malloc((size_t)overlay_size * overlay_size * 4);
            if (!path || !rgba ||
                bake_report_overlay(mesh, report, overlay_size, rgba) != BAKE_OK ||
                bake_image_write_png(path, overlay_size, overlay_size, rgba, &err) != BAKE_OK) {
                fprintf(stderr, "furbake validate: %s: overlay: %s\n", in->display,
                        err.message[0] ? err.message : "out of memory");
                write_failed = 1;
            }
            free(rgba);
            free(path);
        }
        bake_report_free(report);
        bake_mesh_free(mesh);
    }
    if (json && !usage_fault) {
        cJSON *doc;
        if (batch) {
            doc = cJSON_CreateObject();
            cJSON_AddStringToObject(doc, "schema", "furbake.validate-batch/1");
            cJSON_AddItemToObject(doc, "files", files);
            cJSON *total = cJSON_AddObjectToObject(doc, "total");
            cJSON_AddNumberToObject(total, "files", (double)inputs.count);
            cJSON_AddNumberToObject(total, "passed", (double)passed);
            cJSON_AddNumberToObject(total, "failed", (double)failed);
            cJSON_AddNumberToObject(total, "unreadable", (double)unreadable);
        } else {
            doc = cJSON_DetachItemFromArray(files, 0);
            cJSON_Delete(files);
        }
        files = NULL;
        bake_error err = {0};
        if (!doc || cli_write_json(json_path, doc, &err) != 0) {
            fprintf(stderr, "furbake validate: %s\n", err.message[0] ? err.message : "out of memory");
            write_failed = 1;
        }
        cJSON_Delete(doc);
    }
    cJSON_Delete(files);
    if (junit && !usage_fault) {
        bake_error err = {0};
        if (cli_junit_write(junit, junit_path, &err) != 0) {
            fprintf(stderr, "furbake validate: %s\n", err.message);
            write_failed = 1;
        }
    }
    cli_junit_free(junit);
    if (batch && !quiet)
        fprintf(stderr, "%zu mesh%s: %zu passed, %zu failed, %zu unreadable\n", inputs.count,
                inputs.count == 1 ? "" : "es", passed, failed, unreadable);
    free_run_outputs(&ro);
    free_inputs(&inputs);
    if (usage_fault)
        return EXIT_USAGE;
    if (unreadable || any_unreadable || write_failed)
        return EXIT_UNREADABLE;
    return failed || empty_dirs ? EXIT_ERRORS : EXIT_PASS;

usage_bad:
    fprintf(stderr, "furbake validate: bad value '%s' for --%s\n", optarg, opts[li].name);
    return EXIT_USAGE;
}
