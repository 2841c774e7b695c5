/* resolve.h — asking a bake_import_resolver (bake/import.h) for the files a
 * mesh refers to, the same way for every importer (resolve.c), and the path
 * import's resolver: asset_ref.h's rule around the mesh file's folder. */
#ifndef BAKE_IO_RESOLVE_H
#define BAKE_IO_RESOLVE_H

#include "asset_ref.h"
#include "core.h"

#include <stddef.h>
#include <stdint.h>

/* One file read through a resolver. */
typedef struct bake__resolved {
    const uint8_t *data;
    size_t size;
    char *dep;             /* bake__malloc'ed: the name for bake_mesh.files (take it, or
                            * bake__resolve_release frees it) */
    bake_import_file file; /* as the resolver filled it, for its release */
    int held;              /* release is owed */
} bake__resolved;

/* Asks r (NULL: no resolver, every reference missing) for ref. BAKE_OK with
 * *out filled (data non-NULL, 0 < size <= ref->max_size), or the code with err
 * set (a resolver that fails without a message gets one); nothing is owed
 * then. */
bake_result bake__resolve_read(const bake_import_resolver *r, const bake_import_ref *ref,
                              bake__resolved *out, bake_error *err);
/* ref->check_only's question: BAKE_OK (also for an answer of BAKE_ERR_IO:
 * missing), or the refusal with err set. */
bake_result bake__resolve_check(const bake_import_resolver *r, const bake_import_ref *ref,
                               bake_error *err);
/* Hands the bytes back to the resolver and frees dep; safe on a zeroed one. */
void bake__resolve_release(const bake_import_resolver *r, bake__resolved *f);

/* The path import's resolver: references read under bake__refs_read's rule,
 * relative to the mesh file's folder as its path gives it. */
typedef struct bake__file_resolver {
    bake__refs refs;
    char *dir;                     /* the mesh's folder as given: "" or ending in '/' */
    bake_import_resolver resolver; /* pass &resolver to the importers */
} bake__file_resolver;

/* Fails (ARGUMENT) when an allow_outside folder is not one, (IO) when the
 * mesh's folder cannot be resolved. */
bake_result bake__file_resolver_init(bake__file_resolver *f, const char *mesh_path,
                                    const bake_import_desc *desc, bake_error *err);
void bake__file_resolver_free(bake__file_resolver *f);

#endif
