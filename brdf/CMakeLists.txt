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
set_source_files_properties(src/batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
brdfkit_install_module(brdfkit_brdf brdf)
