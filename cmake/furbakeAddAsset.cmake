# furbake_add_asset(): bake a mesh into a .fur asset as a step of the build.
#
#   furbake_add_asset(<target> <mesh> <output>
#                     [ALL]
#                     [OPTIONS <option>...]
#                     [DEPENDS <file>...]
#                     [COMMENT <text>])
#
# Adds a custom command that runs `furbake bake <mesh> -o <output> <option>... --depfile ...`
# (the imported executable furbake::furbake) and a custom target <target> that builds
# <output>. The bake's depfile lists the mesh and every file the bake read (glTF buffers
# and images, OBJ materials and textures, the image options), so Ninja and Make re-bake
# exactly the assets whose inputs changed, and run independent bakes in parallel. A
# newer furbake re-bakes every asset too.
#
#   <target>   the custom target's name; its FURBAKE_ASSET property holds <output>'s
#              absolute path.
#   <mesh>     the mesh file (any format furbake reads); relative to
#              CMAKE_CURRENT_SOURCE_DIR. A builtin:NAME[:N] mesh is passed as it is.
#   <output>   the .fur asset; relative to CMAKE_CURRENT_BINARY_DIR.
#   ALL        build the asset with the default target (as add_custom_target's ALL).
#   OPTIONS    furbake bake options, as on its command line (`furbake bake --help`).
#              The bake runs in CMAKE_CURRENT_BINARY_DIR, where CMake also reads the
#              depfile's relative names from: give file names in options as absolute
#              paths (${CMAKE_CURRENT_SOURCE_DIR}/len.png). -o and --depfile are set here.
#   DEPENDS    further files or targets the bake must wait for (a generated mesh).
#   COMMENT    what the build tool prints (default "Baking fur asset <output>").
#
# The depfile is <target>.fur.d in CMAKE_CURRENT_BINARY_DIR. Needs CMake 3.20 or later
# (DEPFILE with Makefile generators) and a Ninja or Makefile generator.
cmake_policy(PUSH)
cmake_policy(VERSION 3.20)
cmake_policy(SET CMP0116 NEW) # the depfile's relative names are from CMAKE_CURRENT_BINARY_DIR

function(furbake_add_asset target mesh output)
  cmake_parse_arguments(PARSE_ARGV 3 FA "ALL" "COMMENT" "OPTIONS;DEPENDS")
  if(FA_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "furbake_add_asset(${target}): unknown arguments: ${FA_UNPARSED_ARGUMENTS} "
                        "(furbake bake options go after OPTIONS)")
  endif()
  if(NOT TARGET furbake::furbake)
    message(FATAL_ERROR "furbake_add_asset(${target}): no furbake::furbake target (find_package(furbake))")
  endif()
  foreach(opt IN LISTS FA_OPTIONS)
    if(opt MATCHES "^(-o|--output|--depfile)(=.*)?$")
      message(FATAL_ERROR "furbake_add_asset(${target}): OPTIONS must not hold ${opt}: the function sets it")
    endif()
  endforeach()
  set(mesh_deps "")
  if(NOT mesh MATCHES "^builtin:")
    get_filename_component(mesh "${mesh}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    set(mesh_deps "${mesh}")
  endif()
  get_filename_component(output "${output}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(depfile "${CMAKE_CURRENT_BINARY_DIR}/${target}.fur.d")
  if(NOT FA_COMMENT)
    file(RELATIVE_PATH shown "${CMAKE_BINARY_DIR}" "${output}")
    set(FA_COMMENT "Baking fur asset ${shown}")
  endif()
  get_filename_component(outdir "${output}" DIRECTORY)
  add_custom_command(OUTPUT "${output}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${outdir}"
    COMMAND furbake::furbake bake "${mesh}" -o "${output}" ${FA_OPTIONS} --depfile "${depfile}" -q
    DEPENDS ${mesh_deps} furbake::furbake ${FA_DEPENDS}
    DEPFILE "${depfile}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    COMMENT "${FA_COMMENT}"
    VERBATIM)
  set(all "")
  if(FA_ALL)
    set(all ALL)
  endif()
  add_custom_target(${target} ${all} DEPENDS "${output}")
  set_target_properties(${target} PROPERTIES FURBAKE_ASSET "${output}")
endfunction()

cmake_policy(POP)
