# tools/common: what furbake and furview share, on libc only (furview never links libbake).
add_library(tool_common STATIC outputs.c)
furbake_target(tool_common)
target_include_directories(tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
