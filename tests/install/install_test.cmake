# Script mode: install, then configure/build/run a consumer of the installed package.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
foreach(f bin/furbake bin/furview include/bake/bake.h include/bake/validate.h include/fur/fur.h
          include/furrt/furrt.h)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# The game's asset, baked by the installed furbake.
set(asset ${WORK_DIR}/sphere.fur)
execute_process(COMMAND ${prefix}/bin/furbake bake builtin:sphere:24 -o ${asset} --hair-size 256
                        --base-size 64 --length 0.2 -q
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the installed furbake could not bake: ${rc}")
endif()
# Images go through the installed image module (loaded from beside the installed libbake).
file(MAKE_DIRECTORY ${WORK_DIR}/maps)
execute_process(COMMAND ${prefix}/bin/furbake bake builtin:sphere:12 -o ${WORK_DIR}/maps.fur --hair-size 64
                        --write-maps ${WORK_DIR}/maps -q
                RESULT_VARIABLE rc)
if(rc OR NOT EXISTS ${WORK_DIR}/maps/base.png)
  message(FATAL_ERROR "the installed furbake could not write its maps: ${rc}")
endif()
set(flags "")
if(SANITIZE)
  set(flags "-fsanitize=address,undefined")
endif()
foreach(mode cmake pkgconfig)
  set(b ${WORK_DIR}/build-${mode})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${b} -G ${GENERATOR}
                    -DCMAKE_PREFIX_PATH=${prefix} -DMODE=${mode}
                    "-DCMAKE_C_FLAGS=${flags}" "-DCMAKE_EXE_LINKER_FLAGS=${flags}"
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "consumer (${mode}) configure failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${b} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "consumer (${mode}) build failed")
  endif()
  execute_process(COMMAND ${b}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(rc OR NOT out MATCHES "triangles 224")
    message(FATAL_ERROR "consumer (${mode}) run failed: ${rc} ${out}")
  endif()
  message(STATUS "consumer (${mode}): ${out}")
  execute_process(COMMAND ${b}/runtime_consumer ${asset} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  # The unit sphere fills pi / (2 / 0.7)^2 = 38% of the view, its fur more: 1600 of 4096 pixels.
  if(rc OR NOT out MATCHES "covered ([0-9]+)")
    message(FATAL_ERROR "runtime consumer (${mode}) failed: ${rc} ${out} ${err}")
  endif()
  if(CMAKE_MATCH_1 LESS 1600)
    message(FATAL_ERROR "runtime consumer (${mode}) drew too little: ${out}")
  endif()
  message(STATUS "runtime consumer (${mode}): ${out}")
endforeach()
