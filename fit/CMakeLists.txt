# brdfkit::fit: Ceres fitting of analytic materials to measured data. The only module that
# links Ceres; its Ceres-facing header (residual.hpp) is included by nothing else.
find_package(Ceres CONFIG REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of the fitted data
add_library(brdfkit_fit
  src/block.cpp
  src/bounded_solve.cpp
  src/covariance.cpp
  src/fit.cpp
  src/layout.cpp
  src/metrics.cpp
  src/options.cpp
  src/published.cpp
  src/residual.cpp
  src/shape_lanes.cpp
  src/sha256.cpp
  src/slice.cpp)
add_library(brdfkit::fit ALIAS brdfkit_fit)
target_include_directories(brdfkit_fit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# shape_lanes.cpp re-includes itself once per instruction set (Highway's foreach_target)
target_include_directories(brdfkit_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(brdfkit_fit PUBLIC brdfkit::measured PRIVATE Ceres::ceres OpenSSL::Crypto hwy::hwy $<BUILD_INTERFACE:brdfkit_options>)
brdfkit_install_module(brdfkit_fit fit)
