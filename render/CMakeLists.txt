# brdfkit::render: scenes, the raster renderer (headless GL through brdfkit::glsl_gl), the CPU
# reference, scene-driven shader generation and pruning, and image-based BRDF samples.
find_package(tinyobjloader CONFIG REQUIRED)
add_library(brdfkit_render src/scene.cpp src/mesh.cpp src/shading.cpp src/reference.cpp src/raster.cpp
            src/scene_shader.cpp src/analysis.cpp)
add_library(brdfkit::render ALIAS brdfkit_render)
target_include_directories(brdfkit_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_render PUBLIC brdfkit::glsl_gl brdfkit::measured brdfkit::montecarlo
                      PRIVATE tinyobjloader::tinyobjloader $<BUILD_INTERFACE:brdfkit_options>)
brdfkit_install_module(brdfkit_render render)

# Tools for the CLI, tests, benchmarks and notebooks (not installed): image files through
# OpenImageIO, and SPIR-V instruction counts through glslangValidator.
find_package(OpenImageIO CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/FixOpenImageIO.cmake)
add_library(brdfkit_tools STATIC src/image_io.cpp src/spirv.cpp)
add_library(brdfkit::tools ALIAS brdfkit_tools)
target_include_directories(brdfkit_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(brdfkit_tools PUBLIC brdfkit::render PRIVATE OpenImageIO::OpenImageIO brdfkit_options)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_OPT spirv-opt)
target_compile_definitions(brdfkit_tools PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}"
                           SPIRV_OPT="$<IF:$<BOOL:${SPIRV_OPT}>,${SPIRV_OPT},>")
