# brdfkit::montecarlo: point sets, hemisphere integrators with error bars, deterministic
# quadrature, the chi-square test, and the property-check suite.
add_library(brdfkit_montecarlo
  src/checks.cpp
  src/chi2.cpp
  src/integrate.cpp
  src/owen_lanes.cpp
  src/quadrature.cpp
  src/random.cpp
  src/special.cpp)
add_library(brdfkit::montecarlo ALIAS brdfkit_montecarlo)
target_include_directories(brdfkit_montecarlo PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_montecarlo PUBLIC brdfkit::brdf PRIVATE hwy::hwy $<BUILD_INTERFACE:brdfkit_options>)
# owen_lanes.cpp is compiled once per Highway target; foreach_target.h finds the file again
# through this directory.
target_include_directories(brdfkit_montecarlo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
brdfkit_install_module(brdfkit_montecarlo montecarlo)
