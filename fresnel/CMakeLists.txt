# brdfkit::fresnel: exact dielectric and conductor Fresnel, Schlick; plus the scalar helpers
# every module shares (header-only).
add_library(brdfkit_fresnel INTERFACE)
add_library(brdfkit::fresnel ALIAS brdfkit_fresnel)
target_include_directories(brdfkit_fresnel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_fresnel INTERFACE glm::glm)
# GLM's .x/.r/.s aliases are an anonymous union, which cannot hold a ceres::Jet (non-trivial
# copy). Plain x, y, z members let one Vec3<T> serve float, double and Jet.
target_compile_definitions(brdfkit_fresnel INTERFACE GLM_FORCE_XYZW_ONLY)
target_compile_features(brdfkit_fresnel INTERFACE cxx_std_20)
brdfkit_install_module(brdfkit_fresnel fresnel)
