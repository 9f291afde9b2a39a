# cmake -DBUILD_DIR=... -DSOURCE=... -DWORK=... -DMODE=install|build_tree|pkg_config
#       [-DARGS=...] -P run_consumer.cmake
# Configures, builds and runs the tiny project in SOURCE against brdfkit:
#   install:    installed from BUILD_DIR, the install tree then moved (it must be relocatable),
#               found through CMAKE_PREFIX_PATH;
#   build_tree: BUILD_DIR itself, nothing installed (-Dbrdfkit_DIR=BUILD_DIR);
#   pkg_config: installed and moved as for install, SOURCE/main.cpp compiled by c++ with
#               `pkg-config --cflags --libs brdfkit` from the moved tree, no CMake.
# The program runs with ARGS (a ;-list) and must exit 0.
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()
if(MODE STREQUAL "install" OR MODE STREQUAL "pkg_config")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/staging)
  file(RENAME ${WORK}/staging ${WORK}/moved)
  set(find -DCMAKE_PREFIX_PATH=${WORK}/moved)
endif()
if(MODE STREQUAL "pkg_config")
  file(GLOB_RECURSE pc ${WORK}/moved/brdfkit.pc)
  if(NOT pc)
    message(FATAL_ERROR "no brdfkit.pc under ${WORK}/moved")
  endif()
  get_filename_component(pc_dir ${pc} DIRECTORY)
  set(ENV{PKG_CONFIG_PATH} ${pc_dir})
  run(pkg-config --cflags --libs brdfkit)
  separate_arguments(flags UNIX_COMMAND "${run_out}")
  file(MAKE_DIRECTORY ${WORK}/build)
  run(c++ -O2 ${SOURCE}/main.cpp ${flags} -o ${WORK}/build/consumer)
  run(${WORK}/build/consumer ${ARGS})
  return()
endif()
if(MODE STREQUAL "build_tree")
  set(find -Dbrdfkit_DIR=${BUILD_DIR})
elseif(NOT MODE STREQUAL "install")
  message(FATAL_ERROR "MODE must be install, build_tree or pkg_config, not '${MODE}'")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build ${find} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/consumer ${ARGS})
