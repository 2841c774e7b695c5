# A game's asset build: two quads, each with its own texture, baked by the installed furbake
# through furbake_add_asset(). MESH_DIR (set by install_test.cmake) holds a/ and b/.
cmake_minimum_required(VERSION 3.25)
project(furbake_assets NONE) # no compiler: the package needs none to bake
find_package(furbake REQUIRED)
foreach(name a b)
  furbake_add_asset(fur_${name} ${MESH_DIR}/${name}/quad.obj assets/${name}.fur ALL
                    OPTIONS --hair-size 32 --base-size 16 --length 0.05)
endforeach()
get_target_property(asset fur_a FURBAKE_ASSET)
if(NOT asset STREQUAL "${CMAKE_CURRENT_BINARY_DIR}/assets/a.fur")
  message(FATAL_ERROR "fur_a's FURBAKE_ASSET is '${asset}'")
endif()
