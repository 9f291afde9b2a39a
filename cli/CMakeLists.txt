# The brdfkit command-line tool.
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/FixOpenImageIO.cmake)
add_executable(brdfkit
  main.cpp
  check_command.cpp
  eval_command.cpp
  fit_command.cpp
  glsl_command.cpp
  image_io.cpp
  measure_command.cpp
  output.cpp)
target_link_libraries(brdfkit PRIVATE brdfkit::fit brdfkit::glsl OpenImageIO::OpenImageIO CLI11::CLI11 $<BUILD_INTERFACE:brdfkit_options>)
target_compile_definitions(brdfkit PRIVATE BRDFKIT_VERSION="${PROJECT_VERSION}")
install(TARGETS brdfkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
