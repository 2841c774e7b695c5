/* common.c — mesh arguments, progress bar, number parsing, atomic text output. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "fur/fur.h"
#include "fur/message.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define BUILTIN_PREFIX "builtin:"

int cli_is_builtin(const char *arg) { return strncmp(arg, BUILTIN_PREFIX, strlen(BUILTIN_PREFIX)) == 0; }

/* --allow-outside folders, for every mesh this run imports. */
static const char *allow_outside[16];
static uint32_t allow_outside_count;

int cli_allow_outside(const char *dir)
{
    struct stat st;
    if (!dir || !*dir || allow_outside_count == sizeof allow_outside / sizeof *allow_outside ||
        stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "furbake: --allow-outside %s: not a folder (or more than 16)\n",
                dir ? dir : "");
        return -1;
    }
    allow_outside[allow_outside_count++] = dir;
    return 0;
}

bake_result cli_load_mesh(const char *arg, bake_mesh **out, bake_error *err)
{
    *out = NULL;
    if (!cli_is_builtin(arg)) {
        bake_import_desc desc = {0};
        desc.allow_outside = allow_outside;
        desc.allow_outside_count = allow_outside_count;
        return bake_import(arg, &desc, out, err);
    }
    char name[32];
    const char *spec = arg + strlen(BUILTIN_PREFIX);
    const char *colon = strchr(spec, ':');
    size_t n = colon ? (size_t)(colon - spec) : strlen(spec);
    if (n >= sizeof name)
        n = sizeof name - 1;
    memcpy(name, spec, n);
    name[n] = 0;
    bake_primitive_desc desc = {0};
    desc.kind = bake_primitive_kind_from_name(name);
    if (desc.kind == BAKE_PRIM_KIND_COUNT_)
        return cli_error(err, BAKE_ERR_ARGUMENT, "%s: unknown built-in mesh (sphere, torus)", arg);
    if (colon && cli_parse_u32(colon + 1, &desc.segments) != 0)
        return cli_error(err, BAKE_ERR_ARGUMENT, "%s: segments must be a number", arg);
    return bake_primitive_generate(&desc, out, err);
}

/* Decimal digits only: no sign, no spaces, no 0x (strtoul would take all three). */
int cli_parse_u32(const char *s, uint32_t *out)
{
    if (!s || !*s)
        return -1;
    for (const char *p = s; *p; p++)
        if (*p < '0' || *p > '9')
            return -1;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno || *end || v > UINT32_MAX)
        return -1;
    *out = (uint32_t)v;
    return 0;
}

/* The one number parser of every numeric option: a decimal number (digits, one
 * optional sign, point and exponent), wholly consumed, finite and in range of a
 * double. strtod alone also takes "0x10", "inf", "nan" and leading blanks. */
int cli_parse_double(const char *s, double *out)
{
    if (!s || !*s)
        return -1;
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (*p >= '0' && *p <= '9')
        p++, digits++;
    if (*p == '.')
        for (p++; *p >= '0' && *p <= '9'; p++)
            digits++;
    if (!digits)
        return -1;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (*p < '0' || *p > '9')
            return -1;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (*p)
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || *end || !isfinite(v))
        return -1; /* ERANGE: overflows, or underflows to (nearly) zero */
    *out = v;
    return 0;
}

bake_result cli_error(bake_error *err, bake_result code, const char *fmt, ...)
{
    if (err) {
        err->code = code;
        va_list ap;
        va_start(ap, fmt);
        fur_message_vformat(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

int cli_exit_code(bake_result r)
{
    switch (r) {
    case BAKE_OK: return EXIT_PASS;
    case BAKE_ERR_DATA:
    case BAKE_ERR_UNSUPPORTED:
    case BAKE_ERR_EMPTY:
    case BAKE_ERR_VALIDATION: return EXIT_ERRORS;
    case BAKE_ERR_ARGUMENT: return EXIT_USAGE;
    default: return EXIT_UNREADABLE; /* io, format, nomem, internal */
    }
}

void cli_progress_init(cli_progress *p, const char *label, uint64_t work_items)
{
    p->label = label;
    p->enabled = isatty(STDERR_FILENO) && work_items >= 200000;
    p->last_permille = -1;
    p->last_stage = NULL;
}

void cli_progress_update(void *user, const char *stage, double fraction)
{
    cli_progress *p = user;
    if (!p->enabled)
        return;
    int permille = (int)(fraction * 1000.0);
    if (permille < 0) permille = 0;
    if (permille > 1000) permille = 1000;
    if (permille / 10 == p->last_permille / 10 && stage == p->last_stage)
        return;
    p->last_permille = permille;
    p->last_stage = stage;
    enum { WIDTH = 30 };
    char bar[WIDTH + 1];
    int full = permille * WIDTH / 1000;
    for (int i = 0; i < WIDTH; i++)
        bar[i] = i < full ? '#' : '.';
    bar[WIDTH] = 0;
    fprintf(stderr, "\r%s [%s] %3d%% %-16s", p->label, bar, permille / 10, stage ? stage : "");
    fflush(stderr);
}

void cli_progress_done(cli_progress *p)
{
    if (p->enabled && p->last_permille >= 0)
        fprintf(stderr, "\r\033[K");
}

int cli_write_text(const char *path, const char *text, bake_error *err)
{
    if (strcmp(path, "-") == 0) {
        if (fputs(text, stdout) < 0 || fputc('\n', stdout) < 0 || fflush(stdout) != 0) {
            cli_error(err, BAKE_ERR_IO, "stdout: write failed");
            return -1;
        }
        return 0;
    }
    size_t n = strlen(text);
    char *line = malloc(n + 2);
    if (!line) {
        cli_error(err, BAKE_ERR_NOMEM, "%s: out of memory", path);
        return -1;
    }
    memcpy(line, text, n);
    line[n] = '\n';
    fur_error ferr = {0};
    int rc = fur_outfile_write_all(path, line, n + 1, &ferr) == FUR_OK ? 0 : -1;
    if (rc)
        cli_error(err, BAKE_ERR_IO, "%s", ferr.message);
    free(line);
    return rc;
}

void cli_json_add_string(cJSON *obj, const char *name, const char *s)
{
    char *clean = cli_utf8_clean(s ? s : "");
    cJSON_AddStringToObject(obj, name, clean ? clean : "");
    free(clean);
}

cJSON *cli_json_report(const bake_report *report)
{
    char *text = report ? bake_report_to_json(report) : NULL;
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    bake_free(text);
    return j ? j : cJSON_CreateNull();
}

int cli_write_json(const char *path, const cJSON *root, bake_error *err)
{
    char *text = cJSON_Print(root);
    if (!text) {
        cli_error(err, BAKE_ERR_NOMEM, "%s: out of memory", path);
        return -1;
    }
    int rc = cli_write_text(path, text, err);
    cJSON_free(text);
    return rc;
}
