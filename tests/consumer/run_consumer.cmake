# cmake -DBUILD_DIR=... -DSOURCE=... -DWORK=... -DMODE=install|build_tree -P run_consumer.cmake
# Configures, builds and runs the tiny project in SOURCE against brdfkit:
#   install:    installed from BUILD_DIR, the install tree then moved (it must be relocatable),
#               found through CMAKE_PREFIX_PATH;
#   build_tree: BUILD_DIR itself, nothing installed (-Dbrdfkit_DIR=BUILD_DIR).
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/staging)
  file(RENAME ${WORK}/staging ${WORK}/moved)
  set(find -DCMAKE_PREFIX_PATH=${WORK}/moved)
elseif(MODE STREQUAL "build_tree")
  set(find -Dbrdfkit_DIR=${BUILD_DIR})
else()
  message(FATAL_ERROR "MODE must be install or build_tree, not '${MODE}'")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build ${find} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/consumer)
