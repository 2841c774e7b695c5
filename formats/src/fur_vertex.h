/* fur_vertex.h — checks of the per-vertex chunks (fur_vertex.c), for the reader. */
#ifndef FUR_VERTEX_H
#define FUR_VERTEX_H

#include "fur/fur.h"

#include <stdint.h>

/* A unit vector's length may differ from 1 by FUR_UNIT_TOLERANCE (fur.h). */

/* Each checks count vertices' records and returns 1 when all are as FORMAT.md says. */
int fur_vpos_block(const float *p, uint64_t count, float lo[3], float hi[3]); /* finite; widens lo, hi */
int fur_vnrm_block(const float *n, uint64_t count);                           /* unit */
int fur_vtan_block(const float *t, uint64_t count);                           /* unit xyz, w = ±1 */
int fur_finite_block(const float *f, uint64_t count);                         /* count floats finite */

/* The first vertex of chunk type (VPOS, VNRM, VTAN, VUVF) at fault, in *vertex, and
 * why; NULL when every vertex is right. */
const char *fur_vertex_fault(uint32_t type, const float *d, uint64_t V, uint64_t *vertex);

/* 2.3 compact VNRM (octahedral snorm16 x 2 a vertex) and VTAN (octahedral snorm16 x 2, i16 w = +1
 * or -1, i16 zero) into the f32 layouts (FORMAT.md "Compact vertex chunks"). The tangents'
 * returns NULL, or why vertex *vertex is wrong. */
void fur_vnrm_unpack(const int16_t *in, uint64_t V, float *out);
const char *fur_vtan_unpack(const int16_t *in, uint64_t V, float *out, uint64_t *vertex);

#endif
