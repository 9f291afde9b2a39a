# The brdfkit command-line tool.
find_package(CLI11 CONFIG REQUIRED)
add_executable(brdfkit
  main.cpp
  check_command.cpp
  eval_command.cpp
  fit_command.cpp
  glsl_command.cpp
  render_command.cpp
  measure_command.cpp
  metals_command.cpp
  output.cpp)
target_link_libraries(brdfkit PRIVATE brdfkit::fit brdfkit::glsl brdfkit::render brdfkit::tools CLI11::CLI11 $<BUILD_INTERFACE:brdfkit_options>)
target_compile_definitions(brdfkit PRIVATE BRDFKIT_VERSION="${PROJECT_VERSION}")
install(TARGETS brdfkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
