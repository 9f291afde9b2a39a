# brdfkit::core: the ground floor every module stands on (header-only): scalar math that one
# body serves float, double and ceres::Jet with; the input error; atomic file output; JSON
# reading; Gauss-Legendre quadrature; erfinv; parallel_for; the number formatter.
find_package(Threads REQUIRED)
add_library(brdfkit_core INTERFACE)
add_library(brdfkit::core ALIAS brdfkit_core)
target_include_directories(brdfkit_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_core INTERFACE glm::glm nlohmann_json::nlohmann_json Threads::Threads)
# GLM's .x/.r/.s aliases are an anonymous union, which cannot hold a ceres::Jet (non-trivial
# copy). Plain x, y, z members let one Vec3<T> serve float, double and Jet.
target_compile_definitions(brdfkit_core INTERFACE GLM_FORCE_XYZW_ONLY)
target_compile_features(brdfkit_core INTERFACE cxx_std_20)
brdfkit_install_module(brdfkit_core core)
