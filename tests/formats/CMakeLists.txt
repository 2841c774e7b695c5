furbake_test(test_formats SOURCES test_formats.c LIBS furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_formats PRIVATE ${PROJECT_SOURCE_DIR}/formats/src)
furbake_test(test_format_groom SOURCES test_format_groom.c LIBS furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-groom)
target_include_directories(test_format_groom PRIVATE ${PROJECT_SOURCE_DIR}/formats/src)
furbake_test(test_fur_promises SOURCES test_fur_promises.c LIBS furbake::formats
             ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-promises)
furbake_test(test_outfile_blocks SOURCES test_outfile_blocks.c LIBS furbake::formats
             ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-outfile)
