/* cli.h — what furbake's commands share. */
#ifndef FURBAKE_CLI_H
#define FURBAKE_CLI_H

#include "outputs.h"
#include "bake/bake.h"

#include <cJSON.h>

#include <stdio.h>

/* Exit codes, documented in --help and the README. */
enum {
    EXIT_PASS = 0,       /* done, no errors */
    EXIT_ERRORS = 1,     /* the mesh (or asset) has errors: its content is at fault */
    EXIT_USAGE = 2,      /* bad command line or option values (checked before any work) */
    EXIT_UNREADABLE = 3  /* an input cannot be read (or an output cannot be written) */
};

/* The exit code for a library result: the mesh's content (data, unsupported,
 * empty, validation) 1; arguments 2; reading and writing (io, format, nomem,
 * internal) 3. */
int cli_exit_code(bake_result r);

/* bake__error_set for the tool (that one is hidden in the library): err (if not NULL) set to
 * code and a printf-formatted message, cut as fur/message.h says; returns code. */
bake_result cli_error(bake_error *err, bake_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Loads MESH: a file path, or builtin:NAME[:SEGMENTS] (sphere, torus). */
bake_result cli_load_mesh(const char *arg, bake_mesh **out, bake_error *err);
/* --allow-outside DIR: files a mesh refers to may also lie in dir (at most
 * 16; 0 on success). */
int cli_allow_outside(const char *dir);
/* fur_mesh.c: whether path is a .fur asset (its magic bytes, whatever its name), and
 * the asset as a mesh for validation: VUVF as UV set 0, VUVM (when the asset has
 * it: the mesh's own UVs) as set 1. A damaged asset is BAKE_ERR_FORMAT. */
int cli_is_fur_file(const char *path);
bake_result cli_load_fur(const char *path, bake_mesh **out, bake_error *err);
/* Whether arg names a built-in mesh. */
int cli_is_builtin(const char *arg);

/* Progress bar on stderr, only when stderr is a terminal and the job is big. */
typedef struct cli_progress {
    const char *label;
    int enabled;
    int last_permille;
    const char *last_stage;
} cli_progress;
void cli_progress_init(cli_progress *p, const char *label, uint64_t work_items);
void cli_progress_update(void *user, const char *stage, double fraction);
void cli_progress_done(cli_progress *p);

/* Parses a decimal non-negative integer / a finite decimal double, the whole
 * string (no hexadecimal, inf, nan or blanks); 0 on success. */
int cli_parse_u32(const char *s, uint32_t *out);
int cli_parse_double(const char *s, double *out);

/* Writes text to path ("-" = stdout) through a temporary file and rename. */
int cli_write_text(const char *path, const char *text, bake_error *err);

/* The validation summary on stderr: a line, then errors and warnings (all with verbose). */
void cli_print_report(const bake_report *r, const char *name, int verbose);
/* --ignore / --severity lists; return the offending item or NULL. */
const char *cli_parse_codes(char *list, uint32_t *mask);
const char *cli_parse_severities(char *list, bake_validate_desc *d);
/* s with every byte that is not part of well-formed UTF-8 replaced by U+FFFD (malloc'ed). */
char *cli_utf8_clean(const char *s);
/* JSON output through cJSON: a string member (cleaned to UTF-8), the validation
 * report as an object (null for NULL), and the document written to path ("-" =
 * stdout) through cli_write_text. */
void cli_json_add_string(cJSON *obj, const char *name, const char *s);
cJSON *cli_json_report(const bake_report *report);
int cli_write_json(const char *path, const cJSON *root, bake_error *err);
/* s for a terminal: control characters and bytes that are not UTF-8 as \xNN. */
void cli_print_safe(FILE *f, const char *s);

/* Outputs: tool_check_outputs (tools/common/outputs.h), shared with furview. */

int cmd_validate(int argc, char **argv);
int cmd_bake(int argc, char **argv);
int cmd_info(int argc, char **argv);

#endif
