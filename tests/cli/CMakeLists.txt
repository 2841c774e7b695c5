furbake_test(test_cli SOURCES test_cli.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_cli SYSTEM PRIVATE /usr/include/cjson)
# The fur UV layout the bake makes (--fur-uv): bakes, validates and measures real meshes.
furbake_test(test_fur_uv SOURCES test_fur_uv.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_fur_uv)
target_include_directories(test_fur_uv SYSTEM PRIVATE /usr/include/cjson)
# Skinned glTF files made in the test, baked and read back (furbake info).
furbake_test(test_cli_skin SOURCES test_cli_skin.c ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_skin)
# Exit codes bake and validate must agree on, and uv.low_coverage, on meshes written in the test.
furbake_test(test_cli_codes SOURCES test_cli_codes.c LIBS cjson ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_codes)
target_include_directories(test_cli_codes SYSTEM PRIVATE /usr/include/cjson)
