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
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>
  # clang (the sanitizer build): the same set as GCC's. Its -Wextra also flags a designated
  # element's positional initializer that leaves trailing members zero, and its -Wformat=2
  # a vprintf-style helper's format parameter, which GCC accepts.
  $<$<C_COMPILER_ID:Clang>:-Wno-missing-field-initializers -Wno-format-nonliteral>
  $<$<BOOL:${FURBAKE_WERROR}>:-Werror>)

# furbake_target(NAME): our warnings on an own target.
function(furbake_target name)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:furbake_warnings>)
endfunction()
