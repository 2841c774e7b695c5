/* cmd_validate.c — `furbake validate`: the fur checks as a content-pipeline step. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char validate_usage[] =
    "usage: furbake validate MESH... [options]\n"
    "\n"
    "Checks whether meshes can carry fur: UVs present and inside [0,1], no UV overlap\n"
    "(exact test), no NaN/Inf or bad indices; reports flips, degenerate triangles,\n"
    "coverage, islands, gutters, stretch, texel density and the welded topology.\n"
    "\n"
    "MESH is a .gltf .glb .obj .ply .off .stl or .drc file, a directory (every mesh\n"
    "below it, one report each plus a total), or builtin:sphere[:N] / builtin:torus[:N].\n"
    "\n"
    "options:\n"
    "  --uv N                 UV set to check (default 0)\n"
    "  --size N               texture size for texel figures (default 2048)\n"
    "  --json FILE|-          write the JSON report (docs/validate-report.md) to FILE or stdout\n"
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
    "\n"
    "exit status: 0 no errors, 1 errors found, 2 usage error, 3 an input cannot be read\n";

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

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Adds every mesh file below dir, in sorted order (reports are reproducible). */
static int walk_dir(input_list *l, const char *dir, int depth)
{
    if (depth > 64)
        return 0;
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    char **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        if (n == cap) {
            cap = cap ? cap * 2 : 32;
            char **nn = realloc(names, cap * sizeof *nn);
            if (!nn)
                break;
            names = nn;
        }
        names[n++] = strdup(e->d_name);
    }
    closedir(d);
    if (n)
        qsort(names, n, sizeof *names, cmp_str);
    int rc = 0;
    for (size_t i = 0; i < n; i++) {
        size_t len = strlen(dir) + strlen(names[i]) + 2;
        char *p = malloc(len);
        if (!p) {
            rc = -1;
            break;
        }
        snprintf(p, len, "%s/%s", dir, names[i]);
        struct stat st;
        if (stat(p, &st) == 0) {
            if (S_ISDIR(st.st_mode))
                rc |= walk_dir(l, p, depth + 1);
            else if (S_ISREG(st.st_mode) && bake_file_kind_of(p) != BAKE_FILE_UNKNOWN)
                rc |= push_input(l, p, p);
        }
        free(p);
    }
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
    return rc;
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

/* JSON string escaping for the few strings the tool writes itself. */
void cli_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

void cli_print_report(const bake_report *r, const char *name, int verbose)
{
    const bake_finding *isl = bake_report_finding(r, BAKE_CHECK_UV_ISLANDS);
    fprintf(stderr, "%s: %s  %u triangles, UV set %u", name, r->failed ? "FAIL" : "pass",
            r->triangle_count, r->uv_set);
    if (!bake_report_finding(r, BAKE_CHECK_UV_MISSING))
        fprintf(stderr, ", %u island%s, coverage %.1f%%, stretch cv %.2f", r->island_count,
                r->island_count == 1 ? "" : "s", 100.0 * r->coverage, r->stretch.cv);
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

enum { OPT_UV = 256, OPT_SIZE, OPT_JSON, OPT_OVERLAY, OPT_OVERLAY_SIZE, OPT_IGNORE, OPT_SEVERITY,
       OPT_MAX_ISSUES, OPT_TOLERANCE, OPT_OVERLAP, OPT_WELD, OPT_ALLOW_OUTSIDE };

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
        {"quiet", no_argument, 0, 'q'},
        {"verbose", no_argument, 0, 'v'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    bake_validate_desc desc = {0};
    const char *json_path = NULL, *overlay_path = NULL;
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

    input_list inputs = {0};
    int batch = argc - optind > 1, any_unreadable = 0;
    for (int i = optind; i < argc; i++) {
        struct stat st;
        if (!cli_is_builtin(argv[i]) && stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            batch = 1;
            size_t before = inputs.count;
            if (walk_dir(&inputs, argv[i], 0) != 0) {
                fprintf(stderr, "furbake validate: %s: cannot read directory\n", argv[i]);
                any_unreadable = 1;
            } else if (inputs.count == before && !quiet)
                fprintf(stderr, "furbake validate: %s: no meshes found\n", argv[i]);
        } else if (push_input(&inputs, argv[i], argv[i]) != 0) {
            fprintf(stderr, "furbake validate: out of memory\n");
            return EXIT_UNREADABLE;
        }
    }
    if (overlay_path && batch) {
        size_t n = strlen(overlay_path);
        if (n >= 4 && strcmp(overlay_path + n - 4, ".png") == 0) {
            fprintf(stderr, "furbake validate: with several meshes, --overlay names a directory\n");
            return EXIT_USAGE;
        }
        if (mkdir(overlay_path, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "furbake validate: %s: cannot create directory: %s\n", overlay_path,
                    strerror(errno));
            return EXIT_UNREADABLE;
        }
    }

    /* The JSON is assembled in memory, then written in one go (atomically for files). */
    char *json_buf = NULL;
    size_t json_len = 0;
    FILE *json = json_path ? open_memstream(&json_buf, &json_len) : NULL;
    if (json && batch)
        fputs("{\n\"schema\": \"furbake.validate-batch/1\",\n\"files\": [\n", json);

    size_t passed = 0, failed = 0, unreadable = 0;
    int write_failed = 0;
    for (size_t i = 0; i < inputs.count; i++) {
        const input *in = &inputs.items[i];
        bake_error err = {0};
        bake_mesh *mesh = NULL;
        bake_report *report = NULL;
        if (json && batch && i > 0)
            fputs(",\n", json);
        if (cli_load_mesh(in->path, &mesh, &err) != BAKE_OK) {
            unreadable++;
            fprintf(stderr, "furbake validate: %s\n", err.message);
            if (json) {
                fputs("{\"schema\": \"furbake.validate/1\", \"source\": ", json);
                cli_json_string(json, in->display);
                fprintf(json, ", \"result\": \"unreadable\", \"error\": {\"code\": \"%s\", \"message\": ",
                        bake_result_name(err.code));
                cli_json_string(json, err.message);
                fputs("}}", json);
            }
            continue;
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
            bake_mesh_free(mesh);
            continue;
        }
        report->source = in->display;
        if (report->failed)
            failed++;
        else
            passed++;
        if (!quiet)
            cli_print_report(report, in->display, verbose);
        if (json) {
            char *text = bake_report_to_json(report);
            if (text)
                fputs(text, json);
            else
                write_failed = 1;
            bake_free(text);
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
    if (json) {
        if (batch)
            fprintf(json, "\n],\n\"total\": {\"files\": %zu, \"passed\": %zu, \"failed\": %zu, "
                          "\"unreadable\": %zu}\n}",
                    inputs.count, passed, failed, unreadable);
        fclose(json);
        bake_error err = {0};
        if (!json_buf || cli_write_text(json_path, json_buf, &err) != 0) {
            fprintf(stderr, "furbake validate: %s\n", err.message[0] ? err.message : "out of memory");
            write_failed = 1;
        }
        free(json_buf);
    }
    if (batch && !quiet)
        fprintf(stderr, "%zu mesh%s: %zu passed, %zu failed, %zu unreadable\n", inputs.count,
                inputs.count == 1 ? "" : "es", passed, failed, unreadable);
    for (size_t i = 0; i < inputs.count; i++) {
        free(inputs.items[i].path);
        free(inputs.items[i].display);
    }
    free(inputs.items);
    if (unreadable || any_unreadable || write_failed)
        return EXIT_UNREADABLE;
    return failed ? EXIT_ERRORS : EXIT_PASS;

usage_bad:
    fprintf(stderr, "furbake validate: bad value '%s' for --%s\n", optarg, opts[li].name);
    return EXIT_USAGE;
}
