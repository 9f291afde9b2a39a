# A tiny separate project (project/) that finds brdfkit with find_package(brdfkit CONFIG
# REQUIRED) and runs the property checks on a BRDF type of its own: against the installed tree,
# moved after installing (it must be relocatable), and against the build tree itself, nothing
# installed (-Dbrdfkit_DIR=<build>).
foreach(mode IN ITEMS install build_tree)
  set(name consumer.find_package)
  if(mode STREQUAL "build_tree")
    set(name consumer.build_tree)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_${mode} -DMODE=${mode}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(${name} PROPERTIES LABELS quick TIMEOUT 600)
endforeach()
# The Quick start's 10-line consumer (examples/check_material), built without CMake: the
# installed tree moved, then c++ main.cpp $(pkg-config --cflags --libs brdfkit)
add_test(NAME consumer.pkg_config
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE=${CMAKE_SOURCE_DIR}/examples/check_material
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_pkg_config -DMODE=pkg_config
                 -DARGS=${CMAKE_SOURCE_DIR}/data/materials/gold_ggx.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# (the program exits 0 only when every check is as expected)
set_tests_properties(consumer.pkg_config PROPERTIES LABELS quick TIMEOUT 600)
brdfkit_sanitizer_env()
