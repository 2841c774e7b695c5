# formats/: the .fur container — spec (FORMAT.md), reader and writer. C on libc and POSIX:
# threads (large files are checked on two threads), open/fstat/ftruncate/fsync/rename for
# the atomic output files (O_TMPFILE, linkat, flock; src/fur_outfile.c), and on Linux madvise
# for huge pages under whole-file buffers (a hint);
# xxHash comes in as Debian's header, compiled inline (no library to link).
add_library(formats STATIC src/fur_read.c src/fur_table.c src/fur_scan.c src/fur_layout.c src/fur_skin.c
                           src/fur_result.c src/fur_json.c src/fur_vertex.c src/fur_write.c src/fur_outfile.c
                           src/fur_file.c src/fur_inspect.c src/checksum.c
                           src/fur_texcodec.c src/fur_blocks.c src/fur_message.c)
add_library(furbake::formats ALIAS formats)
target_compile_options(formats PRIVATE ${FURBAKE_COVERAGE_FLAGS})
set_target_properties(formats PROPERTIES OUTPUT_NAME furbake_formats EXPORT_NAME formats)
furbake_target(formats)
target_include_directories(formats
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formats PRIVATE m PUBLIC Threads::Threads)
install(TARGETS formats EXPORT furbakeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/fur DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(RELATIVE_PATH pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(furbake-formats.pc.in ${CMAKE_CURRENT_BINARY_DIR}/furbake-formats.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/furbake-formats.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
