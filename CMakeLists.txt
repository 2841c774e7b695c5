cmake_minimum_required(VERSION 3.25)
project(furbake VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Shell-and-fin fur: bake toolchain and lean GL runtime")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(FURBAKE_WERROR "Treat warnings in our own code as errors" OFF)
option(FURBAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FURBAKE_TESTS "Build the test suite" ON)
option(FURBAKE_BENCH "Build the benchmark programs (tools/bench)" ON)
option(FURBAKE_FUZZ "With clang: also build libFuzzer binaries for the importers" OFF)
set(FURBAKE_FUZZ_SECONDS 60 CACHE STRING "The most time each importer's libFuzzer test may take")
set(FURBAKE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Shared test data (tests that need it skip when it is absent)")

include(GNUInstallDirs)
include(cmake/warnings.cmake)

if(FURBAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # How an executable links (tests/install passes it on to an outside project).
  set(FURBAKE_SANITIZE_EXE_LINK_FLAGS -fsanitize=address,undefined)
  if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
    # clang links the sanitizer runtimes into each executable; libbake's C++ under UBSan
    # (vptr checks) needs their C++ part, and libstdc++, in the C programs too.
    set(cxx_runtime -fsanitize-link-c++-runtime -lstdc++)
    add_link_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:${cxx_runtime}>")
    list(APPEND FURBAKE_SANITIZE_EXE_LINK_FLAGS ${cxx_runtime})
  endif()
endif()

# libFuzzer builds: the code the fuzz targets reach (the .fur reader in formats/, the
# importers: libbake's core, import and io folders) is instrumented for coverage, through
# FURBAKE_COVERAGE_FLAGS on those targets; the fuzz targets themselves link -fsanitize=fuzzer
# (tests/fuzz/CMakeLists.txt). Nothing else is: the sanitizer tests share this tree, and
# coverage on the bake's stages (the layout, the hair map, the base colour) doubled their time.
set(FURBAKE_COVERAGE_FLAGS)
if(FURBAKE_FUZZ AND CMAKE_C_COMPILER_ID STREQUAL "Clang")
  set(FURBAKE_COVERAGE_FLAGS -fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(formats)
add_subdirectory(libbake)
add_subdirectory(runtime)
add_subdirectory(tools)

if(FURBAKE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- install: tools, public headers, CMake package, pkg-config --------------
include(CMakePackageConfigHelpers)
install(EXPORT furbakeTargets NAMESPACE furbake::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furbake)
configure_package_config_file(cmake/furbakeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/furbakeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furbake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/furbakeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/furbakeConfig.cmake
              ${PROJECT_BINARY_DIR}/furbakeConfigVersion.cmake
              cmake/furbakeAddAsset.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furbake)
