# Literate programs: each answers one question against the library and writes report.md plus
# plots (gnuplot) into notebooks_cpp/<name>/report/. Build and run them all with
#   cmake --build build --target notebooks
# or one with  build/notebooks_cpp/<name> [output_dir].
add_custom_target(notebooks)
function(brdfkit_notebook name)
  cmake_parse_arguments(N "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE ${N_LIBS} brdfkit::tools $<BUILD_INTERFACE:brdfkit_options>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  # the paths as constants of a generated source (common/paths.hpp), not -D flags (ccache)
  brdfkit_path_constants(${name} ${name}_paths
    brdfkit_notebook_data_dir "${CMAKE_SOURCE_DIR}/data"
    brdfkit_notebook_report_dir "${CMAKE_CURRENT_SOURCE_DIR}/${name}/report")
  add_custom_target(run_${name} COMMAND ${name} DEPENDS ${name}
                    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} USES_TERMINAL)
  add_dependencies(notebooks run_${name})
endfunction()

brdfkit_notebook(fresnel_exact_vs_schlick LIBS brdfkit::brdf)
brdfkit_notebook(beckmann_vs_ggx LIBS brdfkit::montecarlo)
brdfkit_notebook(montecarlo_convergence LIBS brdfkit::montecarlo)
brdfkit_notebook(property_checks LIBS brdfkit::montecarlo)
target_include_directories(property_checks PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)  # the mutants
brdfkit_notebook(fit_measured LIBS brdfkit::fit)
brdfkit_notebook(glsl_scenes LIBS brdfkit::render brdfkit::fit)
