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
brdfkit_sanitizer_env()
