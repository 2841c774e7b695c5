/* outputs.h — the one rule of every tool's outputs (furbake, furview): an output never
 * destroys an input or another output, and never replaces what is not a regular file.
 * libc only (no libbake, no formats): both tools link it. */
#ifndef FURBAKE_TOOLS_OUTPUTS_H
#define FURBAKE_TOOLS_OUTPUTS_H

#include <stddef.h>

enum { TOOL_EXIT_USAGE = 2, TOOL_EXIT_IO = 3 };

/* An output file and the option that named it. */
typedef struct tool_output {
    const char *option; /* "-o", "--json", ... */
    const char *path;   /* NULL: not given */
    int may_be_stdout;  /* "-" means standard output */
} tool_output;

/* Refuses (message on stderr, returns TOOL_EXIT_USAGE) an output that is empty,
 * names an existing file that is not a regular file (a FIFO, a device, a
 * directory: stat only, never opened), names one of the inputs or another
 * output; 0 when all are fine, TOOL_EXIT_IO when out of memory. Existing files
 * are compared by device and inode (a symbolic or hard link to an input is that
 * input), others by normalised absolute path. NULL inputs are skipped; notes
 * (NULL, or one per input, each may be NULL) say where an input came from
 * ("(a file of m.obj)") in the message. */
int tool_check_outputs(const char *cmd, const tool_output *outs, size_t nout, const char *const *inputs,
                       const char *const *notes, size_t nin);

#endif
