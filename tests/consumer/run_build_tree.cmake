# The build tree as a package: configures, builds and runs the same tiny project as
# run_consumer.cmake against this build (-Dbrdfkit_DIR=BUILD_DIR), with nothing installed.
#   cmake -DBUILD_DIR=... -DSOURCE=... -DWORK=... -P run_build_tree.cmake
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -Dbrdfkit_DIR=${BUILD_DIR}
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/consumer)
