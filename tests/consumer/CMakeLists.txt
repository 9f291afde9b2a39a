# Installs brdfkit, moves the install tree (it must be relocatable), then configures, builds and
# runs a tiny separate project that finds it with find_package(brdfkit CONFIG REQUIRED) and runs
# the property checks on a BRDF type of its own.
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer.find_package PROPERTIES LABELS quick TIMEOUT 600)
# The same project against the build tree itself, nothing installed (-Dbrdfkit_DIR=<build>)
add_test(NAME consumer.build_tree
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_build_tree
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_build_tree.cmake)
set_tests_properties(consumer.build_tree PROPERTIES LABELS quick TIMEOUT 600)
brdfkit_sanitizer_env()
