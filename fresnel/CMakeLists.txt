# brdfkit::fresnel: exact dielectric and conductor Fresnel, Schlick, n,k tables (header-only).
add_library(brdfkit_fresnel INTERFACE)
add_library(brdfkit::fresnel ALIAS brdfkit_fresnel)
target_include_directories(brdfkit_fresnel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_fresnel INTERFACE brdfkit::core)
brdfkit_install_module(brdfkit_fresnel fresnel)
