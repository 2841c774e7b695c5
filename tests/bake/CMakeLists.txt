furbake_test(test_bake SOURCES test_bake.c LIBS furbake::bake furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
furbake_test(test_adjacency SOURCES test_adjacency.c LIBS furbake::bake furbake::formats furbake::openmesh_baseline)
target_include_directories(test_adjacency PRIVATE ${PROJECT_SOURCE_DIR}/libbake/src)
