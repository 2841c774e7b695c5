add_subdirectory(common)
add_subdirectory(furbake)
add_subdirectory(furview)
add_subdirectory(bench)
