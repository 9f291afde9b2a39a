# brdfkit::brdf: Lambert, Beckmann and Gaussian D, V-cavity and Smith G, Cook-Torrance,
# the Brdf interface, material JSON, and the batch (SoA) evaluator.
add_library(brdfkit_brdf
  src/analytic_brdf.cpp
  src/batch.cpp
  src/brdf.cpp
  src/material.cpp)
add_library(brdfkit::brdf ALIAS brdfkit_brdf)
target_include_directories(brdfkit_brdf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_brdf PUBLIC brdfkit::fresnel nlohmann_json::nlohmann_json
                      PRIVATE $<BUILD_INTERFACE:brdfkit_options>)
# The batch kernel vectorises only when sqrt need not set errno and both sides of a select
# may be computed (performance.md §2).
set(batch_options -fno-math-errno -fno-trapping-math)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # eval_batch inlines every term's loop into each of its target_clones (a call left out of line
  # runs the baseline target's code). The table's visit() makes those bodies larger than GCC
  # 12's default growth limits allow (-fopt-info-inline-missed: "large-function-growth limit
  # reached"), and the loops that keep a call do not vectorise (4-15x slower in bench_eval).
  list(APPEND batch_options --param=large-function-growth=400 --param=inline-unit-growth=200)
endif()
set_source_files_properties(src/batch.cpp PROPERTIES COMPILE_OPTIONS "${batch_options}")
brdfkit_install_module(brdfkit_brdf brdf)
