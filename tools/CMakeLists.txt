add_subdirectory(furbake)
add_subdirectory(bench)
