/* bake/bake.h — furbake's bake library, all of it.
 *
 *   bake/mesh.h        the mesh model, result codes, errors
 *   bake/import.h      glTF/GLB (+Draco), OBJ, PLY, OFF, STL, DRC into a bake_mesh
 *   bake/export.h      write a bake_mesh as GLB
 *   bake/image.h       image files in and out
 *   bake/validate.h    the UV and topology checks, JSON report, overlay picture
 *   bake/primitives.h  generated UV-mapped sphere and torus
 *   bake/tangents.h    MikkTSpace-compatible tangent frames
 *   bake/hairmap.h     the hair-height texture
 *   bake/groom.h       the groom: hair direction per texel, strand shape
 *   bake/asset.h       the whole bake into a .fur asset
 */
#ifndef BAKE_BAKE_H
#define BAKE_BAKE_H
#include "bake/mesh.h"
#include "bake/import.h"
#include "bake/export.h"
#include "bake/image.h"
#include "bake/validate.h"
#include "bake/primitives.h"
#include "bake/tangents.h"
#include "bake/hairmap.h"
#include "bake/groom.h"
#include "bake/asset.h"
#endif
