# libbake's folders see only their own headers and those of the folders below them: the
# include path of each folder's object library (libbake/CMakeLists.txt) enforces it. A
# quoted include with a path would step around it ("../bake/bake_internal.h"), so here
# every quoted include in libbake/src and libbake/import is a bare file name (found in the
# file's own folder or on its include path) or a public header (bake/..., fur/...).
# -DROOT=<libbake>
cmake_minimum_required(VERSION 3.25)
file(GLOB_RECURSE files ${ROOT}/src/*.c ${ROOT}/src/*.h ${ROOT}/import/*.cpp ${ROOT}/import/*.h)
set(bad "")
foreach(f ${files})
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line ${lines})
    string(REGEX REPLACE "^[^\"]*\"([^\"]*)\".*$" "\\1" inc "${line}")
    if(inc MATCHES "/" AND NOT inc MATCHES "^(bake|fur)/[A-Za-z0-9_]+\\.h$")
      file(RELATIVE_PATH rel ${ROOT} ${f})
      list(APPEND bad "${rel}: \"${inc}\"")
    endif()
  endforeach()
endforeach()
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "${ROOT}: no sources found")
endif()
if(bad)
  list(JOIN bad "\n  " bad)
  message(FATAL_ERROR "includes with a path around the layers' include directories:\n  ${bad}")
endif()
message(STATUS "${n} files: every quoted include is a bare name or a public header")
