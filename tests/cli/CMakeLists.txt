furbake_test(test_cli SOURCES test_cli.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_cli SYSTEM PRIVATE /usr/include/cjson)
# The fur UV layout the bake makes (--fur-uv): bakes, validates and measures real meshes.
furbake_test(test_fur_uv SOURCES test_fur_uv.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_fur_uv)
target_include_directories(test_fur_uv SYSTEM PRIVATE /usr/include/cjson)
# validate DIR's walk: any depth, many folders (its (device, inode) set), empty folders an error.
furbake_test(test_validate_walk SOURCES test_validate_walk.c ${PROJECT_SOURCE_DIR}/tools/furbake/seen_set.c
             LIBS cjson ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_walk)
target_include_directories(test_validate_walk SYSTEM PRIVATE /usr/include/cjson)
target_include_directories(test_validate_walk PRIVATE ${PROJECT_SOURCE_DIR}/tools/furbake)
