# brdfkit::brdf: Lambert, Beckmann and Gaussian D, V-cavity and Smith G, Cook-Torrance,
# the Brdf interface, material JSON, and the batch (SoA) evaluator.
add_library(brdfkit_brdf
  src/analytic_brdf.cpp
  src/batch.cpp
  src/segment_table.cpp
  src/brdf.cpp
  src/material.cpp)
add_library(brdfkit::brdf ALIAS brdfkit_brdf)
target_include_directories(brdfkit_brdf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_brdf PUBLIC brdfkit::fresnel nlohmann_json::nlohmann_json
                      PRIVATE $<BUILD_INTERFACE:brdfkit_options>)
# The batch evaluator (batch.cpp) is compiled once per Highway target; foreach_target.h finds
# the file again through this directory.
target_include_directories(brdfkit_brdf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(brdfkit_brdf PRIVATE hwy::hwy)
brdfkit_install_module(brdfkit_brdf brdf)
