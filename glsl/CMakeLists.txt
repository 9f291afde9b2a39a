# brdfkit::glsl: GLSL code generation, and (brdfkit::glsl_gl) the headless OpenGL context and
# raster scenes that check it against the C++ code.
add_library(brdfkit_glsl src/codegen.cpp)
add_library(brdfkit::glsl ALIAS brdfkit_glsl)
target_include_directories(brdfkit_glsl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_glsl PUBLIC brdfkit::brdf PRIVATE $<BUILD_INTERFACE:brdfkit_options>)
target_compile_definitions(brdfkit_glsl PRIVATE BRDFKIT_VERSION_STRING="${PROJECT_VERSION}")
brdfkit_install_module(brdfkit_glsl glsl)

# The headless GL part: EGL surfaceless/device, or OSMesa loaded at run time; GL entry points
# come from the context's implementation (detail/gl_api.hpp), so no GL library is linked.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS EGL)
add_library(brdfkit_glsl_gl src/gl_context.cpp)
add_library(brdfkit::glsl_gl ALIAS brdfkit_glsl_gl)
target_link_libraries(brdfkit_glsl_gl PUBLIC brdfkit::glsl PRIVATE OpenGL::EGL ${CMAKE_DL_LIBS}
                      $<BUILD_INTERFACE:brdfkit_options>)
brdfkit_install_module(brdfkit_glsl_gl glsl_gl)
