# brdfkit::glsl: GLSL code generation (pure: strings out, no GL).
add_library(brdfkit_glsl src/codegen.cpp)
add_library(brdfkit::glsl ALIAS brdfkit_glsl)
target_include_directories(brdfkit_glsl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_glsl PUBLIC brdfkit::brdf PRIVATE $<BUILD_INTERFACE:brdfkit_options>)
target_compile_definitions(brdfkit_glsl PRIVATE BRDFKIT_VERSION_STRING="${PROJECT_VERSION}")
brdfkit_install_module(brdfkit_glsl glsl)
