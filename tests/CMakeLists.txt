# Tests mirror the modules. One executable per module; CTest labels: quick (every CI run),
# wide (long sweeps: `ctest -L wide`).
find_package(GTest CONFIG REQUIRED)
find_package(rapidcheck CONFIG REQUIRED)
find_package(Ceres CONFIG REQUIRED)
include(GoogleTest)

# BRDFKIT_DATA_DIR (data/) and BRDFKIT_TEST_FILES (tests/data: test meshes; tests/data/fuzz: inputs
# the fuzzers found) are constants of one generated source (cmake/BrdfkitPaths.cmake), declared by
# common/test_paths.hpp: no test source compiles a path of this clone, so ccache finds them all.
add_library(brdfkit_test_paths STATIC)
brdfkit_path_constants(brdfkit_test_paths test_paths
  brdfkit_test_data_dir "${CMAKE_SOURCE_DIR}/data"
  brdfkit_test_files_dir "${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(brdfkit_test_paths PRIVATE brdfkit_options)

# The sanitizer build gives every test the LeakSanitizer suppressions of cmake/lsan.supp (leaks
# inside Mesa, named by library); brdfkit_sanitizer_env() sets it on a folder's add_test tests.
# intercept_tls_get_addr=0 (a common flag, read from LSAN_OPTIONS too): GCC 12's libsanitizer records each dynamic TLS block that
# __tls_get_addr returns, and takes a block whose address is 16 mod 4096 for glibc 2.19's layout,
# reading its start and size from the 16 bytes before it. A block ASan's allocator placed there
# (in a GL render, Mesa's block for TLS module 18 at 0x6030000e1010: "glibc >=2.19 suspected;
# tls={0x1dd5 0x1800001102}" at verbosity=2) becomes a range starting at 0x1dd5, and
# LeakSanitizer's exit check crashed reading it ("Tracer caught signal 11: addr=0x1dd8 ...
# LeakSanitizer has encountered a fatal error"), every run of cli.render_material_swap. Where a
# block lands depends on every allocation before it, so any change could move the crash to another
# test. Without the interception the blocks are what they are, heap chunks that glibc's DTV points
# to, and LeakSanitizer still scans them as memory reachable from the thread's TLS.
set(BRDFKIT_TEST_ENV "")
if(BRDFKIT_SANITIZE)
  set(BRDFKIT_TEST_ENV
      "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/cmake/lsan.supp:print_suppressions=0:intercept_tls_get_addr=0")
endif()
function(brdfkit_sanitizer_env)
  get_property(tests DIRECTORY PROPERTY TESTS)
  if(BRDFKIT_TEST_ENV AND tests)
    set_property(TEST ${tests} APPEND PROPERTY ENVIRONMENT "${BRDFKIT_TEST_ENV}")
  endif()
endfunction()

function(brdfkit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main rapidcheck_gtest
                        rapidcheck brdfkit_test_paths $<BUILD_INTERFACE:brdfkit_options>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  set(env "")
  if(BRDFKIT_TEST_ENV)
    set(env ENVIRONMENT "${BRDFKIT_TEST_ENV}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS quick ${env})
endfunction()

brdfkit_test(core_tests
  SOURCES core/scalar_test.cpp core/io_test.cpp core/erfinv_test.cpp
  LIBS brdfkit::core)

brdfkit_test(fresnel_tests
  SOURCES fresnel/dielectric_test.cpp fresnel/conductor_test.cpp fresnel/schlick_test.cpp
          fresnel/f82_tint_test.cpp
  LIBS brdfkit::fresnel)

brdfkit_test(brdf_tests
  SOURCES brdf/beckmann_test.cpp brdf/gaussian_test.cpp brdf/smith_test.cpp brdf/v_cavity_test.cpp
          brdf/cook_torrance_test.cpp brdf/material_test.cpp brdf/batch_test.cpp
          brdf/sampling_test.cpp brdf/stress_test.cpp brdf/scalar_types_test.cpp brdf/model_test.cpp brdf/ggx_test.cpp
          brdf/lobes_test.cpp
  LIBS brdfkit::brdf Ceres::ceres)

brdfkit_test(montecarlo_tests
  SOURCES montecarlo/random_test.cpp montecarlo/convergence_test.cpp montecarlo/quadrature_test.cpp
          montecarlo/special_test.cpp montecarlo/chi2_test.cpp montecarlo/checks_test.cpp
          montecarlo/albedo_test.cpp
  LIBS brdfkit::montecarlo)

brdfkit_test(measured_tests
  SOURCES measured/merl_test.cpp measured/formats_test.cpp measured/checks_test.cpp measured/fuzz_test.cpp
          measured/merl_reference_test.cpp measured/nbrdf_test.cpp measured/metal_test.cpp
  LIBS brdfkit::measured PkgConfig::BRDFKIT_HDF5)

brdfkit_test(fit_tests
  SOURCES fit/residual_test.cpp fit/roundtrip_test.cpp fit/real_data_test.cpp fit/published_test.cpp
          fit/coverage_test.cpp fit/bounds_test.cpp fit/quality_test.cpp fit/layout_test.cpp
          fit/linear_convergence_test.cpp fit/weighted_median_test.cpp
          fit/covariance_test.cpp fit/merl_selection_test.cpp fit/shape_lanes_test.cpp
          fit/slice_test.cpp
  LIBS brdfkit::fit Ceres::ceres hwy::hwy)
target_include_directories(fit_tests PRIVATE ${CMAKE_SOURCE_DIR}/fit/src)  # shape_lanes.hpp
# the blocks' scalar Jets, which a CPU without AVX2 runs: the residual tests once more on them
add_test(NAME quick.fit_blocks_on_scalar_jets COMMAND fit_tests --gtest_filter=BlockResidual.*)
set_tests_properties(quick.fit_blocks_on_scalar_jets PROPERTIES LABELS quick
                     ENVIRONMENT "BRDFKIT_SCALAR_JACOBIANS=1")
# the lanes on AVX2 where the CPU would choose AVX-512 (on an AVX2 CPU the same as the plain run)
add_test(NAME quick.fit_lanes_on_avx2
         COMMAND fit_tests --gtest_filter=SimdShapes.*:BlockResidual.*)
set_tests_properties(quick.fit_lanes_on_avx2 PROPERTIES LABELS quick
                     ENVIRONMENT "BRDFKIT_TEST_LANES=AVX2")

add_subdirectory(cli)
add_subdirectory(consumer)

# GLSL: glslangValidator for every target, and parity with the C++ code on headless GL
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
brdfkit_test(glsl_tests
  SOURCES glsl/validate_test.cpp glsl/parity_test.cpp
  LIBS brdfkit::glsl brdfkit::gl brdfkit::montecarlo)
target_compile_definitions(glsl_tests PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")

# render: scenes, raster vs CPU reference, pruning, and the closed loop through the fitter
brdfkit_test(render_tests
  SOURCES render/scene_test.cpp render/raster_test.cpp render/closed_loop_test.cpp render/spirv_test.cpp
          render/tools_test.cpp
  LIBS brdfkit::render brdfkit::tools brdfkit::fit)

# BRDFKIT_REQUIRE_GL=1 turns a missing GL context into a failure, and without it the same test
# skips. A context that cannot exist on any machine: GLES through OSMesa (desktop GL only).
add_test(NAME quick.require_gl_fails_without_context COMMAND glsl_tests --gtest_filter=GlParity.Gles32RunsGlslEs300)
set_tests_properties(quick.require_gl_fails_without_context PROPERTIES LABELS quick
                     ENVIRONMENT "BRDFKIT_REQUIRE_GL=1;BRDFKIT_GL_BACKEND=osmesa"
                     PASS_REGULAR_EXPRESSION "BRDFKIT_REQUIRE_GL=1 and no headless GL context.*\\[  FAILED  \\] GlParity.Gles32RunsGlslEs300")
add_test(NAME quick.no_gl_context_skips COMMAND glsl_tests --gtest_filter=GlParity.Gles32RunsGlslEs300)
set_tests_properties(quick.no_gl_context_skips PROPERTIES LABELS quick
                     ENVIRONMENT "BRDFKIT_REQUIRE_GL=0;BRDFKIT_GL_BACKEND=osmesa"
                     PASS_REGULAR_EXPRESSION "\\[  SKIPPED \\] GlParity.Gles32RunsGlslEs300")


# wide: the long sweeps, not run by CI's quick suite (ctest -L wide)
add_test(NAME wide.glsl_alpha_sweep COMMAND glsl_tests --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_Wide*)
add_test(NAME wide.render_full_resolution_and_shadow_sweep
         COMMAND render_tests --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_Wide*)
add_test(NAME wide.fit_sigma_coverage COMMAND fit_tests --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_Wide*)
set_tests_properties(wide.glsl_alpha_sweep wide.render_full_resolution_and_shadow_sweep wide.fit_sigma_coverage
                     PROPERTIES LABELS wide TIMEOUT 1800)
# every fast path against the general composition on 1e6 pairs per variant (quick runs 1e5)
add_test(NAME wide.fast_paths_1e6 COMMAND brdf_tests --gtest_filter=FastPaths.AgreeWithTheGeneralComposition*)
set_tests_properties(wide.fast_paths_1e6 PROPERTIES LABELS wide TIMEOUT 1800 ENVIRONMENT BRDFKIT_FAST_PATH_PAIRS=1000000)

# Every sh block of the README (and docs/) but the set-up commands runs as written, in order
add_test(NAME readme.commands
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme_commands
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.cmake)
# COST: it fits a MERL table; started among the first, it does not end the suite alone
set_tests_properties(readme.commands PROPERTIES LABELS quick TIMEOUT 900 COST 1000)

# The README's scene example is data/scenes/demo.json, which readme.commands renders
add_test(NAME readme.scene_json
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DFILE=data/scenes/demo.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_block.cmake)
set_tests_properties(readme.scene_json PROPERTIES LABELS quick)

# docs/layout.md's "What a term touches" table is what scripts/term-files.sh prints today (the script
# lists the files through git: only in a git checkout)
if(EXISTS ${CMAKE_SOURCE_DIR}/.git)
  add_test(NAME readme.term_files
           COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DSCRIPT=scripts/term-files.sh
                   -DDOC=docs/layout.md -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_block.cmake)
  set_tests_properties(readme.term_files PROPERTIES LABELS quick)
endif()

brdfkit_sanitizer_env()
