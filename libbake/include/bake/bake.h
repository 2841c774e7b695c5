/* bake/bake.h — furbake's bake library (libfurbake_bake), all of it: include this one header.
 *
 * What it does: reads a mesh (glTF/GLB with Draco, OBJ, PLY, OFF, STL, .drc), checks whether
 * its UVs and topology can carry fur, and bakes everything shell-and-fin fur needs that does
 * not change per frame into one .fur asset (formats/FORMAT.md) for the runtime (furrt/furrt.h)
 * to draw. What it does not: draw anything, or read .fur files (formats' fur/fur.h does that).
 * C API; the C++ libraries it uses (tinygltf, Draco, OpenMesh, OpenImageIO) stay inside it.
 *
 * Step by step, what `furbake bake` does:
 *   1. bake_import(path, &desc, &mesh, &err): the file and the files it refers to, confined to
 *      its folder (bake/import.h); or bake_primitive_generate() for a built-in sphere or torus.
 *   2. bake_validate(mesh, &vdesc, &report, &err): the fur checks, optionally
 *      bake_report_to_json() and bake_report_overlay() for a pipeline's CI (bake/validate.h).
 *   3. bake_asset(mesh, &desc, "out.fur", &report, &stats, &err): validates again, lays the
 *      fur UV layout out where the mesh's UVs fail, welds, builds edges and fins, tangents,
 *      the hair-height texture and the base colour, and writes the asset atomically
 *      (bake/asset.h lists the stages). Zero fields of bake_desc take documented defaults.
 *   4. bake_report_free(report); bake_mesh_free(mesh).
 * Each stage is also callable alone: bake_mesh_generate_tangents (bake/tangents.h),
 * bake_hair_generate (bake/hairmap.h), bake_export_glb (bake/export.h), bake_image_load
 * (bake/image.h).
 *
 * Conventions: every fallible call returns a bake_result (BAKE_OK = 0) and fills a
 * bake_error whose message names the file and the element at fault; bake_result_name()
 * gives a stable name. What the library allocates for you is freed by the matching
 * *_free() or bake_free(). The library starts threads of its own only inside a call and
 * joins them before it returns; the image module (OpenImageIO, a library of its own beside
 * this one) is loaded on the first image read or write. Untrusted input is refused with an error, never a crash: the importers
 * are fuzzed (tests/fuzz).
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
 *   bake/blocks.h      the bake's algorithms on arrays you own (weld, adjacency and fins,
 *                      tangents, fur UV layout, hair-height map, validation): no bake_mesh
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
#include "bake/blocks.h"
#endif
