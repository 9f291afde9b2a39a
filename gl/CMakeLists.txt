# brdfkit::gl: the headless OpenGL context (EGL surfaceless/device, or OSMesa loaded at run
# time), the GL entry points of the current context (api.hpp: no GL library is linked), and
# evaluation of a shader over direction pairs.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS EGL)
add_library(brdfkit_gl src/context.cpp)
add_library(brdfkit::gl ALIAS brdfkit_gl)
target_include_directories(brdfkit_gl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_gl PUBLIC brdfkit::core PRIVATE OpenGL::EGL ${CMAKE_DL_LIBS}
                      $<BUILD_INTERFACE:brdfkit_options>)
brdfkit_install_module(brdfkit_gl gl)
