# brdfkit::tools, for the CLI, tests, benchmarks and notebooks (not installed): image files
# (written through OpenEXR and libpng, read through OpenImageIO in a module loaded at the first
# read), and SPIR-V instruction counts through glslangValidator.
find_package(OpenImageIO CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/FixOpenImageIO.cmake)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)

# The OpenImageIO reader as a module (dlopen): OpenImageIO brings some 260 shared libraries, which
# took 0.45 s to load at the start of every command that linked it.
add_library(brdfkit_image_reader MODULE src/image_reader_module.cpp)
target_include_directories(brdfkit_image_reader PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           $<TARGET_PROPERTY:brdfkit_render,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(brdfkit_image_reader PRIVATE OpenImageIO::OpenImageIO brdfkit_options)
set_target_properties(brdfkit_image_reader PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                      VISIBILITY_INLINES_HIDDEN ON)
set(BRDFKIT_IMAGE_READER_DIR ${CMAKE_INSTALL_LIBDIR}/brdfkit)
if(BRDFKIT_BUILD_CLI)  # the installed CLI finds it from its bin/
  install(TARGETS brdfkit_image_reader LIBRARY DESTINATION ${BRDFKIT_IMAGE_READER_DIR})
endif()
file(RELATIVE_PATH reader_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${BRDFKIT_IMAGE_READER_DIR})

add_library(brdfkit_tools STATIC src/image_io.cpp src/plot.cpp src/spirv.cpp)
add_library(brdfkit::tools ALIAS brdfkit_tools)
target_include_directories(brdfkit_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brdfkit_tools PUBLIC brdfkit::render PRIVATE OpenEXR::OpenEXR PNG::PNG
                      ${CMAKE_DL_LIBS} brdfkit_options)
add_dependencies(brdfkit_tools brdfkit_image_reader)
# the install layout's relative path on the one file that uses it; the build folder's path in a
# generated source, so that no source compiles a path of this clone (ccache)
set_property(SOURCE src/image_io.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  BRDFKIT_IMAGE_READER_FROM_BIN="${reader_from_bin}/$<TARGET_FILE_NAME:brdfkit_image_reader>")
brdfkit_path_constants(brdfkit_tools tools_paths
  brdfkit_image_reader_build "$<TARGET_FILE:brdfkit_image_reader>")
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_OPT spirv-opt)
target_compile_definitions(brdfkit_tools PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}"
                           SPIRV_OPT="$<IF:$<BOOL:${SPIRV_OPT}>,${SPIRV_OPT},>")
