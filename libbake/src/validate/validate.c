/* validate.c — bake_validate(): runs the checks, turns what they found into
 * findings (default severity, then the caller's overrides, then ignores) and
 * times each check.
 *
 * Order: the data checks (uv.missing, mesh.index_range, mesh.nonfinite) first,
 * since they decide which triangles the others may touch; then per-triangle
 * areas. From there the topology checks run on a second thread (they share
 * nothing with the UV checks but the masks written before) while this thread
 * runs the UV checks: islands, outside, flipped, overlap + coverage, gutter,
 * stretch. Each side writes only its own fields, so the report is the same
 * with or without the second thread. Progress is reported from this thread.
 *
 * Time is charged per check (report->seconds): the per-triangle area pass to
 * mesh.degenerate (uv.degenerate reads it), the position+UV weld and island
 * labels to uv.islands, the position weld and edge build to
 * topo.boundary_edges, the outside test of both outside checks to
 * uv.outside_unfixable. With the second thread the checks overlap in time,
 * so their sum exceeds the wall time.
 */
#define _POSIX_C_SOURCE 200809L
#include "validate_internal.h"
#include "validate_stage.h"
#include "fur/message.h"

#include <pthread.h>
#include <stdarg.h>
#include <string.h>
#include <time.h>

double bv_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void bv_add_example(bv_examples *ex, const bake_example *e)
{
    if (ex->count >= ex->cap)
        return;
    if (ex->count == ex->capacity) {
        uint32_t want = ex->capacity ? 2 * ex->capacity : 8;
        if (want > ex->cap)
            want = ex->cap;
        bake_example *p = bake__realloc(ex->items, bake__mul_size(want, sizeof *p));
        if (!p) {
            ex->failed = 1;
            return;
        }
        ex->items = p;
        ex->capacity = want;
    }
    ex->items[ex->count++] = *e;
}

void bv_examples_free(bv_examples *ex)
{
    bake_free(ex->items);
    ex->items = NULL;
    ex->count = ex->capacity = 0;
}

void bv_note_set(bv_ctx *c, bake_check check, uint64_t count, bake_severity sev, const char *fmt,
                 ...)
{
    bv_note *n = &c->note[check];
    n->present = 1;
    n->count = count;
    n->severity = sev;
    va_list ap;
    va_start(ap, fmt);
    fur_message_vformat(n->message, sizeof n->message, fmt, ap);
    va_end(ap);
}

void bv_progress(bv_ctx *c, const char *stage, double fraction)
{
    if (c->d.progress)
        c->d.progress(c->d.progress_user, stage, fraction < 0 ? 0 : fraction > 1 ? 1 : fraction);
}

static bake_validate_desc resolve_desc(const bake_validate_desc *in)
{
    bake_validate_desc d;
    memset(&d, 0, sizeof d);
    if (in)
        d = *in;
    if (d.texture_size == 0)
        d.texture_size = 2048;
    if (!(d.uv_tolerance > 0))
        d.uv_tolerance = 1e-4;
    if (!(d.overlap_threshold > 0))
        d.overlap_threshold = 0.1;
    if (!(d.min_gutter_texels > 0))
        d.min_gutter_texels = 2;
    if (d.max_examples == 0)
        d.max_examples = 10;
    if (!(d.weld_epsilon > 0))
        d.weld_epsilon = 0;
    return d;
}

typedef struct topo_job {
    bv_ctx *c;
    bake_result result;
} topo_job;

static void *topo_thread(void *p)
{
    topo_job *j = p;
    j->result = bv_topology(j->c);
    return NULL;
}

static bake_report *report_alloc(uint32_t T)
{
    bake_report *r = bake__calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->triangle_flags = bake__calloc(T ? T : 1, sizeof *r->triangle_flags);
    r->triangle_stretch = bake__calloc(T ? T : 1, sizeof *r->triangle_stretch);
    r->triangle_island = bake__malloc(bake__mul_size(T ? T : 1, sizeof *r->triangle_island));
    if (!r->triangle_flags || !r->triangle_stretch || !r->triangle_island) {
        bake_report_free(r);
        return NULL;
    }
    r->min_gutter_texels = INFINITY;
    r->gutter_islands[0] = r->gutter_islands[1] = -1;
    bake_summary none = {NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    r->stretch = r->texel_density = none;
    return r;
}

/* Notes -> findings: severity overrides, ignores, failed. */
static bake_result make_findings(bv_ctx *c)
{
    bake_report *r = c->r;
    r->findings = bake__calloc(BAKE_CHECK_COUNT_, sizeof *r->findings);
    if (!r->findings)
        return BAKE_ERR_NOMEM;
    for (int k = 0; k < BAKE_CHECK_COUNT_; k++) {
        bv_note *n = &c->note[k];
        if (n->ex.failed)
            return BAKE_ERR_NOMEM;
        if (!n->present || (c->d.ignore_mask & (1u << k)))
            continue;
        bake_severity sev = n->severity;
        if ((c->d.severity_override_mask & (1u << k)) &&
            (unsigned)c->d.severity_override[k] < BAKE_SEVERITY_COUNT_)
            sev = c->d.severity_override[k];
        bake_finding *f = &r->findings[r->finding_count++];
        f->check = (bake_check)k;
        f->severity = sev;
        f->count = n->count;
        memcpy(f->message, n->message, sizeof f->message);
        f->example_count = n->ex.count;
        f->examples = n->ex.items; /* ownership moves to the report */
        n->ex.items = NULL;
        n->ex.count = n->ex.capacity = 0;
        if (sev == BAKE_SEVERITY_ERROR)
            r->failed = 1;
    }
    return BAKE_OK;
}

static void ctx_free(bv_ctx *c)
{
    bake_free(c->skip_topo);
    bake_free(c->skip_uv);
    bake_free(c->uv_area);
    bake_free(c->world_area);
    bake__weld_free(&c->uv_weld);
    for (int k = 0; k < BAKE_CHECK_COUNT_; k++)
        bv_examples_free(&c->note[k].ex);
}

#define TIMED(c, check, call)                                                                      \
    do {                                                                                           \
        double t0_ = bv_now();                                                                     \
        res = (call);                                                                              \
        (c)->r->seconds[check] += bv_now() - t0_;                                                  \
        if (res != BAKE_OK)                                                                        \
            goto fail;                                                                             \
    } while (0)

bake_result bake_validate(const bake_mesh *mesh, const bake_validate_desc *desc, bake_report **out,
                          bake_error *err)
{
    return bake__validate_on(mesh, desc, NULL, out, err);
}

bake_result bake__validate_on(const bake_mesh *mesh, const bake_validate_desc *desc,
                             bake__topology *topo, bake_report **out, bake_error *err)
{
    if (!out)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_validate: out is NULL");
    *out = NULL;
    if (!mesh || (mesh->vertex_count && !mesh->positions) ||
        (mesh->triangle_count && !mesh->indices) || mesh->triangle_count > UINT32_MAX / 3)
        return bake__error_set(err, BAKE_ERR_ARGUMENT, "bake_validate: %s: no mesh data",
                              mesh && mesh->source ? mesh->source : "(null)");
    const char *src = mesh->source ? mesh->source : "mesh";
    bv_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    bv_ctx *c = &ctx;
    c->mesh = mesh;
    c->d = resolve_desc(desc);
    c->T = mesh->triangle_count;
    c->V = mesh->vertex_count;
    c->pos = mesh->positions;
    c->topo = topo;
    for (int k = 0; k < BAKE_CHECK_COUNT_; k++)
        c->note[k].ex.cap = c->d.max_examples;
    bake_result res = BAKE_OK;
    int thread_started = 0;
    pthread_t thread;
    topo_job job = {c, BAKE_OK};

    c->r = report_alloc(c->T);
    const size_t T1 = c->T ? c->T : 1;
    c->skip_topo = bake__calloc(T1, 1);
    c->skip_uv = bake__calloc(T1, 1);
    c->uv_area = bake__malloc(bake__mul_size(T1, sizeof *c->uv_area));
    c->world_area = bake__malloc(bake__mul_size(T1, sizeof *c->world_area));
    if (!c->r || !c->skip_topo || !c->skip_uv || !c->uv_area || !c->world_area) {
        res = BAKE_ERR_NOMEM;
        goto fail;
    }
    bake_report *r = c->r;
    r->source = mesh->source;
    r->uv_set = c->d.uv_set;
    r->texture_size = c->d.texture_size;
    r->vertex_count = c->V;
    r->triangle_count = c->T;

    bv_progress(c, "mesh.index_range", 0);
    double t0 = bv_now();
    if (c->d.uv_set < mesh->uv_set_count && c->d.uv_set < BAKE_MAX_UV_SETS && mesh->uv[c->d.uv_set])
        c->uv = mesh->uv[c->d.uv_set];
    if (!c->uv) {
        memset(c->skip_uv, BV_SKIP, T1);
        bv_note_set(c, BAKE_CHECK_UV_MISSING, 1, BAKE_SEVERITY_ERROR,
                    "%s has %u UV set%s, so UV set %u (TEXCOORD_%u) is missing: the UV checks "
                    "were skipped",
                    src, mesh->uv_set_count, mesh->uv_set_count == 1 ? "" : "s", c->d.uv_set,
                    c->d.uv_set);
    }
    r->seconds[BAKE_CHECK_UV_MISSING] = bv_now() - t0;
    TIMED(c, BAKE_CHECK_INDEX_RANGE, bv_check_indices(c));
    bv_progress(c, "mesh.nonfinite", 0.02);
    TIMED(c, BAKE_CHECK_NONFINITE, bv_check_nonfinite(c));
    bv_progress(c, "mesh.degenerate", 0.05);
    TIMED(c, BAKE_CHECK_MESH_DEGENERATE, bv_areas(c));

    /* topology beside the UV checks; inline when no thread can be had */
    thread_started = pthread_create(&thread, NULL, topo_thread, &job) == 0;

    bv_progress(c, "uv.flipped", 0.12);
    TIMED(c, BAKE_CHECK_UV_FLIPPED, bv_flipped(c));
    bv_progress(c, "uv.islands", 0.15);
    TIMED(c, BAKE_CHECK_UV_ISLANDS, bv_islands(c));
    bv_progress(c, "uv.outside", 0.25);
    TIMED(c, BAKE_CHECK_UV_OUTSIDE_UNFIXABLE, bv_outside(c));
    bv_progress(c, "uv.overlap", 0.3);
    {
        double cov = 0, t1 = bv_now();
        res = bv_overlap(c, &cov);
        r->seconds[BAKE_CHECK_UV_OVERLAP] = bv_now() - t1 - cov;
        r->seconds[BAKE_CHECK_UV_COVERAGE] = cov;
        if (res != BAKE_OK)
            goto fail;
    }
    bv_progress(c, "uv.gutter", 0.75);
    TIMED(c, BAKE_CHECK_UV_GUTTER, bv_gutter(c));
    bv_progress(c, "uv.stretch", 0.8);
    TIMED(c, BAKE_CHECK_UV_STRETCH, bv_stretch(c));

    bv_progress(c, "topology", 0.9);
    if (thread_started) {
        pthread_join(thread, NULL);
        thread_started = 0;
    } else {
        topo_thread(&job);
    }
    res = job.result;
    if (res != BAKE_OK)
        goto fail;
    res = make_findings(c);
    if (res != BAKE_OK)
        goto fail;
    ctx_free(c);
    bv_progress(c, "done", 1);
    *out = r;
    return BAKE_OK;

fail:
    if (thread_started)
        pthread_join(thread, NULL);
    ctx_free(c);
    bake_report_free(c->r);
    return bake__error_set(err, res, "%s: validation: %s", src,
                          res == BAKE_ERR_NOMEM ? "out of memory" : bake_result_name(res));
}
