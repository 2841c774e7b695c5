/* poly_check.h — OBJ, PLY, OFF and STL files checked before OpenMesh reads them
 * (poly_check.c). Each returns BAKE_OK or sets err naming the file (name) and
 * the line or element at fault. Private to libbake. */
#ifndef BAKE_IO_POLY_CHECK_H
#define BAKE_IO_POLY_CHECK_H

#include "core.h"
#include "polymesh.h"

#include <stddef.h>
#include <stdint.h>

/* An OBJ v/vt/vn line's values (kw: "v", "vt" or "vn"; rest, rn: the line
 * after it): numbers, at least 3 (vt: 1). */
bake_result poly_check_obj_values(const char *name, uint64_t line_no, const char *kw,
                                  const char *rest, size_t rn, bake_error *err);
/* An OBJ f line's corners (rest, rn: the line after "f"): at least one, each
 * v, v/vt, v//vn or v/vt/vn with nonzero integers. */
bake_result poly_check_obj_face(const char *name, uint64_t line_no, const char *rest,
                                size_t rn, bake_error *err);

/* STL: binary (its size matching its facet count) or ASCII ("solid"); *fmt and
 * the *facets the file stores. */
bake_result poly_check_stl(const char *name, const uint8_t *data, size_t size,
                           bake__poly_format *fmt, uint64_t *facets, bake_error *err);
/* PLY: the header and every value of the body. Makes the header's lone-CR line
 * ends LF in data. */
bake_result poly_check_ply(const char *name, uint8_t *data, size_t size, bake_error *err);
/* OFF: the header and every vertex and face line. Makes lone-CR line ends LF
 * and blanks '#' comments in data. */
bake_result poly_check_off(const char *name, uint8_t *data, size_t size, bake_error *err);

#endif
