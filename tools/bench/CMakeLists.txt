# Benchmarks: programs that print figures and ratios; never run as tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  furbake_target(${name})
  # Benchmarks time internal stages too: they link the library's objects.
  target_link_libraries(${name} PRIVATE bake_objects m)
endforeach()
