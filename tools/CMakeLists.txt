# brdfkit::tools, for the CLI, tests, benchmarks and notebooks (not installed): image files
# through OpenImageIO, and SPIR-V instruction counts through glslangValidator.
find_package(OpenImageIO CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/FixOpenImageIO.cmake)
add_library(brdfkit_tools STATIC src/image_io.cpp src/plot.cpp src/spirv.cpp)
add_library(brdfkit::tools ALIAS brdfkit_tools)
target_include_directories(brdfkit_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brdfkit_tools PUBLIC brdfkit::render PRIVATE OpenImageIO::OpenImageIO brdfkit_options)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_OPT spirv-opt)
target_compile_definitions(brdfkit_tools PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}"
                           SPIRV_OPT="$<IF:$<BOOL:${SPIRV_OPT}>,${SPIRV_OPT},>")
