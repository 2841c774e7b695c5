# Warnings for our own code. Third-party headers come in as system headers
# (imported targets' include directories are SYSTEM by default), so they stay quiet.
add_library(furbake_warnings INTERFACE)
target_compile_options(furbake_warnings INTERFACE
  -Wall -Wextra -Wshadow -Wpointer-arith -Wcast-qual -Wformat=2 -Wundef
  -Wvla -Wnull-dereference
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes -Wold-style-definition>
  $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Woverloaded-virtual>
  # The C++ libraries' templates, inlined into our bridges at -O2, trip GCC 12's
  # maybe-uninitialized heuristics inside libstdc++ headers: false positives.
  $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>
  $<$<BOOL:${FURBAKE_WERROR}>:-Werror>)

# furbake_target(NAME): our warnings on an own target.
function(furbake_target name)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:furbake_warnings>)
endfunction()
