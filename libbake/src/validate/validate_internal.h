/* validate_internal.h — what the validation checks share: the run's context,
 * per-triangle masks, example buffers and small geometry helpers. */
#ifndef BAKE_VALIDATE_INTERNAL_H
#define BAKE_VALIDATE_INTERNAL_H

#include "bake/validate.h"
#include "core.h"
#include "geom.h"
#include "topology.h"

#include <math.h>

/* Capped example list of one check; failed is set when growing it ran out of memory. */
typedef struct bv_examples {
    bake_example *items;
    uint32_t count, capacity, cap;
    int failed;
} bv_examples;

/* What a check has to say; validate.c turns these into findings. */
typedef struct bv_note {
    int present;             /* the check has something to say */
    uint64_t count;
    bake_severity severity;  /* default severity (before overrides) */
    char message[256];
    bv_examples ex;
} bv_note;

/* skip masks (bv_ctx.skip_topo / skip_uv) */
enum { BV_SKIP = 1 };

typedef struct bv_ctx {
    const bake_mesh *mesh;
    bake_validate_desc d; /* desc with the defaults filled in */
    bake_report *r;
    uint32_t T, V;
    const float *pos;
    const float *uv;      /* the chosen UV set, NULL when missing */

    uint8_t *skip_topo;   /* T: index out of range or non-finite position */
    uint8_t *skip_uv;     /* T: skip_topo, no UV set or non-finite UV */
    double *uv_area;      /* T: signed UV area (0 for skipped triangles) */
    double *world_area;   /* T: 3D area (0 for skipped triangles) */
    double uv_area_pos, uv_area_neg; /* sums of positive / negative signed UV areas */

    bake__weld uv_weld;    /* position + UV weld for islands (uv_islands.c, uv_gutter.c) */
    bake__topology *topo;  /* the position weld and edges: the caller's when topo->weld.remap
                           * is set, else built here into it (NULL: built and freed here) */

    bv_note note[BAKE_CHECK_COUNT_];
    int nomem;
} bv_ctx;

/* An example with every field "does not apply". */
static inline bake_example bv_example(void)
{
    bake_example e;
    e.triangle = e.other = e.island = -1;
    e.value = e.u = e.v = NAN;
    e.shift_u = e.shift_v = 0;
    return e;
}

/* Appends e when the list is not full (max_examples). */
void bv_add_example(bv_examples *ex, const bake_example *e);
void bv_examples_free(bv_examples *ex);
/* Sets note check's present flag, count, default severity and message. */
void bv_note_set(bv_ctx *c, bake_check check, uint64_t count, bake_severity sev, const char *fmt,
                 ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
/* Reports progress (main thread only). */
void bv_progress(bv_ctx *c, const char *stage, double fraction);
double bv_now(void);

/* data_checks.c */
bake_result bv_check_indices(bv_ctx *c);
bake_result bv_check_nonfinite(bv_ctx *c);
/* uv_stats.c */
bake_result bv_areas(bv_ctx *c);
bake_result bv_flipped(bv_ctx *c);
bake_result bv_stretch(bv_ctx *c);
/* uv_islands.c */
bake_result bv_islands(bv_ctx *c);
bake_result bv_outside(bv_ctx *c);
/* uv_overlap.c: overlap and coverage */
bake_result bv_overlap(bv_ctx *c, double *coverage_seconds);
/* uv_gutter.c */
bake_result bv_gutter(bv_ctx *c);
/* topo_checks.c: on c->topo when given (its skip mask must equal skip_topo), else
 * on a weld and edges it builds (kept in c->topo when there is one) */
bake_result bv_topology(bv_ctx *c);

/* Summary (min, max, p05, p50, p95, mean, cv) of v[0..n), which it reorders;
 * all NAN when n is 0. Percentiles interpolate linearly between order
 * statistics (position p * (n - 1)), found by selection, not a sort. */
bake_summary bv_summarize(double *v, size_t n);

#endif
