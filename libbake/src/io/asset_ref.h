/* asset_ref.h — the files a mesh refers to (glTF buffer and image URIs, OBJ
 * mtllib and map_Kd), resolved and read under one rule, and reading the mesh
 * file itself.
 *
 * Rule (every input is untrusted): a relative reference resolves inside the
 * asset's own folder (the real path of the mesh file's folder), after
 * normalising "." and ".." and after following symbolic links; absolute paths
 * and other URI schemes are refused. bake_import_desc.allow_outside widens the
 * rule by further folders (then an absolute path inside one is read too).
 * Only regular files are opened (never FIFOs, devices, directories, sockets),
 * and without blocking. A reference that leaves the allowed folders gets the
 * same message whether or not its target exists, and no length is told.
 */
#ifndef BAKE_ASSET_REF_H
#define BAKE_ASSET_REF_H

#include "bake/import.h"
#include "core.h"

#include <stddef.h>
#include <stdint.h>

#define BAKE_REFS_MAX_ALLOW 16

typedef struct bake__refs {
    char *root;                        /* real path of the asset's folder */
    char *allow[BAKE_REFS_MAX_ALLOW];  /* real paths of the extra folders */
    uint32_t allow_count;
} bake__refs;

/* The folders references of mesh_path may be read from. Fails (ARGUMENT)
 * when an allow_outside folder is not a folder. */
bake_result bake__refs_init(bake__refs *r, const char *mesh_path, const bake_import_desc *desc,
                           bake_error *err);
void bake__refs_free(bake__refs *r);

/* Resolves ref, written in file (for messages) whose folder is base_dir (as
 * the path was given; "" or NULL for the current folder), and reads it whole
 * (at most max bytes; one zero byte past *size). what names the referrer for
 * messages ("buffer 0", "mtllib"). dep_path (optional) gets base_dir/ref as
 * written, for depfiles. Results: IO for a file that is missing or
 * unreadable, DATA for a reference the rule refuses or one that names
 * something other than a regular file,
 * UNSUPPORTED when larger than max, EMPTY for an empty file. */
bake_result bake__refs_read(const bake__refs *r, const char *base_dir, const char *ref,
                           const char *file, const char *what, size_t max, uint8_t **data,
                           size_t *size, char **dep_path, bake_error *err);

/* Only the rule's check on the text of ref (no file is touched): whether it
 * could be read at all. BAKE_OK or DATA with the message. */
bake_result bake__refs_check_text(const bake__refs *r, const char *base_dir, const char *ref,
                                 const char *file, const char *what, bake_error *err);

/* Reads a mesh file: regular files only, opened without blocking, at most max
 * bytes. name is used in messages. Empty files are EMPTY. */
bake_result bake__read_regular_file(const char *path, const char *name, size_t max, uint8_t **data,
                                   size_t *size, bake_error *err);

/* ref with control bytes shown as '?', cut to fit out (for messages). */
const char *bake__ref_printable(const char *ref, char *out, size_t n);

#endif
