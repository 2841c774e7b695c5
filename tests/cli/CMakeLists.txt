furbake_test(test_cli SOURCES test_cli.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_cli SYSTEM PRIVATE /usr/include/cjson)
# The fur UV layout the bake makes (--fur-uv): bakes, validates and measures real meshes.
furbake_test(test_fur_uv SOURCES test_fur_uv.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_fur_uv)
target_include_directories(test_fur_uv SYSTEM PRIVATE /usr/include/cjson)
# The groom and strand-shape options of furbake bake.
furbake_test(test_cli_groom SOURCES test_cli_groom.c LIBS furbake::bake furbake::formats furbake::runtime cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_groom)
target_include_directories(test_cli_groom SYSTEM PRIVATE /usr/include/cjson)
# The JSON reports of validate, bake and info, field by field, on meshes with answers by hand.
furbake_test(test_reports SOURCES test_reports.c LIBS cjson xxhash
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_reports)
target_include_directories(test_reports SYSTEM PRIVATE /usr/include/cjson)
# --depfile read by a real GNU make and a real ninja (both in debian-packages.txt).
furbake_test(test_depfile SOURCES test_depfile.c LIBS furbake::bake
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_depfile)
# Outputs of real furbake processes: signals mid-write, a paused writer, write failures (EFBIG).
furbake_test(test_write_atomic SOURCES test_write_atomic.c LIBS furbake::formats
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_write_atomic)
set_tests_properties(test_write_atomic PROPERTIES TIMEOUT 120)
# Outputs never destroy inputs (validate --overlay over a whole run); failed writes exit 3.
furbake_test(test_outputs SOURCES test_outputs.c LIBS furbake::bake
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_outputs)
# validate DIR's walk: any depth, many folders (its (device, inode) set), empty folders an error.
furbake_test(test_validate_walk SOURCES test_validate_walk.c ${PROJECT_SOURCE_DIR}/tools/furbake/seen_set.c
             LIBS cjson ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_walk)
target_include_directories(test_validate_walk SYSTEM PRIVATE /usr/include/cjson)
target_include_directories(test_validate_walk PRIVATE ${PROJECT_SOURCE_DIR}/tools/furbake)
# Skinned glTF files made in the test, baked and read back (furbake info).
furbake_test(test_cli_skin SOURCES test_cli_skin.c LIBS cjson ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_skin)
target_include_directories(test_cli_skin SYSTEM PRIVATE /usr/include/cjson)
# Exit codes bake and validate must agree on, and uv.low_coverage, on meshes written in the test.
furbake_test(test_cli_codes SOURCES test_cli_codes.c LIBS cjson ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_codes
             $<TARGET_FILE:bake>)
target_include_directories(test_cli_codes SYSTEM PRIVATE /usr/include/cjson)
# validate --junit read back by Python's xml.etree.ElementTree, as CI plugins read it.
find_program(FURBAKE_PYTHON3 python3 REQUIRED)
add_test(NAME test_junit COMMAND ${FURBAKE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_junit.py
         $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_junit)
furbake_test_labels(test_junit)
