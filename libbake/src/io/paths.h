/* paths.h — path helpers for the importers (paths.c); bake_file_kind_of is public (bake/import.h). */
#ifndef BAKE_IO_PATHS_H
#define BAKE_IO_PATHS_H

#include "bake/import.h"

/* The last path component, for messages. */
const char *bake__path_basename(const char *path);

#endif
