/* main.c — furbake: bake meshes into .fur fur assets; validate them for fur. */
#include "cli.h"

#include "fur/fur.h"

#include <string.h>

static const char usage[] =
    "usage: furbake COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  validate MESH...      check whether meshes can carry fur (UVs, overlap, topology);\n"
    "                        JSON report and overlay picture; a baked ASSET.fur: its fur\n"
    "                        UV layout, the same checks; see furbake validate --help\n"
    "  bake MESH -o OUT.fur  bake a mesh into a .fur fur asset, laying the fur out anew\n"
    "                        where the mesh's UVs cannot carry it; see furbake bake --help\n"
    "  info ASSET.fur        list a .fur asset's chunks and parameters, and whether it is\n"
    "                        whole; see furbake info --help\n"
    "\n"
    "  furbake --version     print the version\n"
    "  furbake --help        this text\n"
    "\n"
    "exit status: 0 success, 1 the input has errors (the mesh's or asset's content is at\n"
    "fault), 2 usage error (bad options or values, refused outputs; checked before any work),\n"
    "3 an input cannot be read or an output cannot be written\n";

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage, stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "validate") == 0)
        return cmd_validate(argc - 1, argv + 1);
    if (strcmp(cmd, "bake") == 0)
        return cmd_bake(argc - 1, argv + 1);
    if (strcmp(cmd, "info") == 0)
        return cmd_info(argc - 1, argv + 1);
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        fputs(usage, stdout);
        return EXIT_PASS;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("furbake %s\n", bake_version());
        return EXIT_PASS;
    }
    fprintf(stderr, "furbake: unknown command '%s'\n\n%s", cmd, usage);
    return EXIT_USAGE;
}
