# Google Benchmark programs. Speed is measured here, never in tests. Run e.g.
#   build/bench/bench_eval --benchmark_min_time=0.2
find_package(benchmark CONFIG REQUIRED)
find_package(Ceres CONFIG REQUIRED)
add_executable(bench_eval eval_bench.cpp)
target_link_libraries(bench_eval PRIVATE brdfkit::brdf benchmark::benchmark benchmark::benchmark_main
                      $<BUILD_INTERFACE:brdfkit_options>)
# The scalar loops are compiled like the library's batch kernel, so "scalar" means one call per
# pair and "batch" means the SoA kernel, not "unoptimised" versus "optimised".
target_compile_options(bench_eval PRIVATE -fno-math-errno)
add_executable(bench_checks checks_bench.cpp)
target_link_libraries(bench_checks PRIVATE brdfkit::montecarlo brdfkit::measured benchmark::benchmark
                      benchmark::benchmark_main $<BUILD_INTERFACE:brdfkit_options>)
add_executable(bench_fit fit_bench.cpp)
# its own main(): the run exits 1 when the two fits end at different errors
target_link_libraries(bench_fit PRIVATE brdfkit::fit Ceres::ceres benchmark::benchmark
                      $<BUILD_INTERFACE:brdfkit_options>)
add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE brdfkit::render brdfkit::tools benchmark::benchmark benchmark::benchmark_main
                      $<BUILD_INTERFACE:brdfkit_options>)
# the CLI path a user runs, stage by stage (fit_cli_bench.cpp)
add_executable(bench_fit_cli fit_cli_bench.cpp)
target_link_libraries(bench_fit_cli PRIVATE benchmark::benchmark benchmark::benchmark_main
                      $<BUILD_INTERFACE:brdfkit_options>)
# the paths as constants of a generated source, not -D flags (cmake/BrdfkitPaths.cmake: ccache)
brdfkit_path_constants(bench_fit_cli fit_cli_paths
  brdfkit_bench_cli "$<TARGET_FILE:brdfkit>"
  brdfkit_bench_data_dir "${CMAKE_SOURCE_DIR}/data")
add_dependencies(bench_fit_cli brdfkit)
