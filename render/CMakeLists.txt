# brdfkit::render: scenes, the raster renderer (headless GL through brdfkit::gl), the CPU
# reference, scene-driven shader generation and pruning, and image-based BRDF samples.
find_package(tinyobjloader CONFIG REQUIRED)
add_library(brdfkit_render src/scene.cpp src/mesh.cpp src/shading.cpp src/reference.cpp src/raster.cpp
            src/scene_shader.cpp src/analysis.cpp)
add_library(brdfkit::render ALIAS brdfkit_render)
target_include_directories(brdfkit_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_render PUBLIC brdfkit::glsl brdfkit::gl brdfkit::measured brdfkit::montecarlo
                      PRIVATE tinyobjloader::tinyobjloader $<BUILD_INTERFACE:brdfkit_options>)
brdfkit_install_module(brdfkit_render render)
