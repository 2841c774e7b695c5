/* resolve.c — the one way the importers ask for a referenced file: through the
 * caller's bake_import_resolver (bake_import_memory), or through the path
 * import's, which applies asset_ref.h's rule around the mesh file's folder.
 * What the resolver hands back is checked here (size, emptiness, a message on
 * failure), so every importer and every resolver behave alike. */
#include "resolve.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* base + uri (uri alone when absolute), bake__malloc'ed. */
static char *join_ref(const char *base, const char *uri)
{
    size_t bl = uri[0] == '/' || !base ? 0 : strlen(base), ul = strlen(uri);
    char *s = bake__malloc(bl + ul + 1);
    if (s) {
        memcpy(s, base, bl);
        memcpy(s + bl, uri, ul + 1);
    }
    return s;
}

static bake_result ask(const bake_import_resolver *r, const bake_import_ref *ref,
                       bake_import_file *file, bake_error *err)
{
    char shown[160];
    bake__ref_printable(ref->uri, shown, sizeof shown);
    if (!r || !r->read)
        return bake__error_set(err, BAKE_ERR_IO,
                              "%s: %s \"%s\": not read (imported from memory without a resolver)",
                              ref->referrer, ref->what, shown);
    bake_error e;
    e.code = BAKE_OK;
    e.message[0] = 0;
    bake_result res = r->read(r->user, ref, file, &e);
    if (res == BAKE_OK)
        return BAKE_OK;
    if (!e.message[0])
        return bake__error_set(err, res, "%s: %s \"%s\": not read (%s)", ref->referrer, ref->what,
                              shown, bake_result_name(res));
    if (err) {
        *err = e;
        err->code = res;
    }
    return res;
}

bake_result bake__resolve_check(const bake_import_resolver *r, const bake_import_ref *ref,
                               bake_error *err)
{
    if (!r || !r->read)
        return BAKE_OK; /* without a resolver nothing is read, and nothing is refused */
    bake_import_ref q = *ref;
    q.check_only = 1;
    bake_import_file f;
    memset(&f, 0, sizeof f);
    bake_result res = ask(r, &q, &f, err);
    /* missing is not refused: the file would not be read either way */
    return res == BAKE_ERR_IO ? BAKE_OK : res;
}

void bake__resolve_release(const bake_import_resolver *r, bake__resolved *f)
{
    if (f->held && r && r->release)
        r->release(r->user, &f->file);
    bake_free(f->dep);
    memset(f, 0, sizeof *f);
}

bake_result bake__resolve_read(const bake_import_resolver *r, const bake_import_ref *ref,
                              bake__resolved *out, bake_error *err)
{
    memset(out, 0, sizeof *out);
    bake_import_ref q = *ref;
    q.check_only = 0;
    bake_result res = ask(r, &q, &out->file, err);
    if (res != BAKE_OK) {
        memset(&out->file, 0, sizeof out->file);
        return res;
    }
    out->held = 1;
    char shown[160];
    bake__ref_printable(ref->uri, shown, sizeof shown);
    if (out->file.size == 0 || !out->file.data)
        res = bake__error_set(err, BAKE_ERR_EMPTY, "%s: %s \"%s\" is empty", ref->referrer,
                             ref->what, shown);
    else if (out->file.size > ref->max_size)
        res = bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                             "%s: %s \"%s\": larger than furbake reads", ref->referrer, ref->what,
                             shown);
    else if (!(out->dep = out->file.path ? join_ref("", out->file.path)
                                         : join_ref(ref->base, ref->uri)))
        res = bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", ref->referrer);
    if (res != BAKE_OK) {
        bake__resolve_release(r, out);
        return res;
    }
    out->data = out->file.data;
    out->size = out->file.size;
    return BAKE_OK;
}

/* --- the path import's resolver ------------------------------------------ */

/* What one read of the file resolver holds until released. */
typedef struct held_file {
    uint8_t *data;
    char *dep;
} held_file;

static bake_result file_read(void *user, const bake_import_ref *ref, bake_import_file *file,
                             bake_error *err)
{
    bake__file_resolver *f = user;
    /* the referrer's folder as its path was given (an absolute base stays) */
    char *base_dir = ref->base[0] == '/' ? join_ref("", ref->base) : join_ref(f->dir, ref->base);
    if (!base_dir)
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", ref->referrer);
    if (ref->check_only) {
        bake_result r = bake__refs_check_text(&f->refs, base_dir, ref->uri, ref->referrer,
                                             ref->what, err);
        bake_free(base_dir);
        return r;
    }
    held_file *h = bake__calloc(1, sizeof *h);
    if (!h) {
        bake_free(base_dir);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", ref->referrer);
    }
    size_t size = 0;
    bake_result r = bake__refs_read(&f->refs, base_dir, ref->uri, ref->referrer, ref->what,
                                   ref->max_size, &h->data, &size, &h->dep, err);
    bake_free(base_dir);
    if (r != BAKE_OK) {
        bake_free(h);
        return r;
    }
    file->data = h->data;
    file->size = size;
    file->path = h->dep;
    file->handle = h;
    return BAKE_OK;
}

static void file_release(void *user, bake_import_file *file)
{
    (void)user;
    held_file *h = file->handle;
    if (!h)
        return;
    bake_free(h->data);
    bake_free(h->dep);
    bake_free(h);
}

bake_result bake__file_resolver_init(bake__file_resolver *f, const char *mesh_path,
                                    const bake_import_desc *desc, bake_error *err)
{
    memset(f, 0, sizeof *f);
    const char *slash = strrchr(mesh_path, '/');
    size_t dl = slash ? (size_t)(slash - mesh_path) + 1 : 0;
    f->dir = bake__malloc(dl + 1);
    if (!f->dir)
        return bake__error_set(err, BAKE_ERR_NOMEM, "out of memory");
    memcpy(f->dir, mesh_path, dl);
    f->dir[dl] = 0;
    bake_result r = bake__refs_init(&f->refs, mesh_path, desc, err);
    if (r != BAKE_OK) {
        bake__file_resolver_free(f);
        return r;
    }
    f->resolver.read = file_read;
    f->resolver.release = file_release;
    f->resolver.user = f;
    return BAKE_OK;
}

void bake__file_resolver_free(bake__file_resolver *f)
{
    bake__refs_free(&f->refs);
    bake_free(f->dir);
    memset(f, 0, sizeof *f);
}
