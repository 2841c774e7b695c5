/* bake/bake.h — furbake's bake library, all of it.
 *
 *   bake/mesh.h        the mesh model, result codes, errors
 *   bake/import.h      glTF/GLB (+Draco), OBJ, PLY, OFF, STL, DRC into a bake_mesh
 *   bake/image.h       image files in and out
 *   bake/validate.h    the UV and topology checks, JSON report, overlay picture
 *   bake/primitives.h  generated UV-mapped sphere and torus
 *   bake/export.h      write a bake_mesh as GLB
 */
#ifndef BAKE_BAKE_H
#define BAKE_BAKE_H
#include "bake/mesh.h"
#include "bake/import.h"
#include "bake/image.h"
#include "bake/validate.h"
#include "bake/primitives.h"
#include "bake/export.h"
#endif
