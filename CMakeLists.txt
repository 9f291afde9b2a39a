cmake_minimum_required(VERSION 3.25)
project(brdfkit VERSION 0.1.0 DESCRIPTION "BRDFs you can trust, proven by numbers, fast"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

set(BRDFKIT_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(BRDFKIT_BUILD_TESTS "Build the test suite" ${BRDFKIT_TOP_LEVEL})
option(BRDFKIT_BUILD_BENCH "Build the Google Benchmark programs in bench/" ${BRDFKIT_TOP_LEVEL})
option(BRDFKIT_BUILD_NOTEBOOKS "Build the literate programs in notebooks_cpp/" ${BRDFKIT_TOP_LEVEL})
option(BRDFKIT_BUILD_CLI "Build the brdfkit command-line tool" ON)
option(BRDFKIT_WARNINGS_AS_ERRORS "Treat warnings in brdfkit's own targets as errors" OFF)
set(BRDFKIT_SANITIZE "" CACHE STRING "Sanitizers for every target of this build, e.g. address,undefined")
option(BRDFKIT_FUZZ "Build only the libFuzzer targets in fuzz/ (Clang), with ASan and UBSan" OFF)
set(BRDFKIT_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz test (ctest -L fuzz) runs its target")

# ccache (Debian's ccache; scripts/install-deps.sh installs it): a second build of the same
# sources, in this folder or in a fresh clone elsewhere, compiles only what changed. base_dir is
# the source tree, so the compiler's paths are relative to it and two clones hash the same;
# hash_dir off, so that the -g1 of the sanitizer job does not put the build folder in the hash
# (its line tables then name the files relative to the folder that first compiled them).
option(BRDFKIT_CCACHE "Compile through ccache where it is installed" ON)
if(BRDFKIT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(BRDFKIT_CCACHE_PROGRAM ccache)
  if(BRDFKIT_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER /usr/bin/env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
        CCACHE_NOHASHDIR=1 ${BRDFKIT_CCACHE_PROGRAM})
  endif()
endif()

include(GNUInstallDirs)
include(cmake/BrdfkitPaths.cmake)
include(CMakePackageConfigHelpers)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
# the batch evaluator's SIMD: Google Highway (runtime dispatch)
find_package(hwy CONFIG REQUIRED)
# Neural-BRDF networks (Keras weights) are HDF5 files: Debian's libhdf5-dev, through pkg-config
# (CMake's FindHDF5 would need the C language enabled here and in every consumer)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BRDFKIT_HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)

# A sanitizer build instruments everything this project compiles (libraries, tests, CLI) and
# stops at the first report (-fno-sanitize-recover): `cmake -B build-asan -DBRDFKIT_SANITIZE=address,undefined`.
if(BRDFKIT_SANITIZE)
  add_compile_options(-fsanitize=${BRDFKIT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BRDFKIT_SANITIZE})
  if(BRDFKIT_SANITIZE MATCHES "address")
    # Eigen's Memory.h leaves plain malloc/free for its "handmade" allocator, which keeps the
    # malloc'ed pointer in the 8 bytes before each block, when __SANITIZE_ADDRESS__ is defined.
    # Debian's libceres is built without ASan: ceres::GradientChecker fills ProbeResults with
    # matrices malloc'ed inside libceres, whose inline destructor, compiled into our tests, then
    # read those 8 bytes ("heap-buffer-overflow 8 bytes before" a block allocated in
    # EvaluateCostFunction). This restores Eigen's choice without ASan for this build (16-byte
    # SSE2 alignment, which glibc's and ASan's malloc both give), the same on both sides.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

# A fuzzing build (scripts/fuzz.sh; the targets are in fuzz/): the libraries get libFuzzer's
# coverage instrumentation (fuzzer-no-link) and ASan and UBSan, so that the fuzzer is guided by,
# and the sanitizers watch, the readers themselves. It builds the libraries and fuzz targets only.
if(BRDFKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BRDFKIT_FUZZ=ON needs Clang (libFuzzer is part of Clang), found "
                        "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a fresh build "
                        "directory with CC=clang CXX=clang++, or run scripts/fuzz.sh.")
  endif()
  if(BRDFKIT_SANITIZE)
    message(FATAL_ERROR "BRDFKIT_FUZZ=ON already builds with address,undefined; leave "
                        "BRDFKIT_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings and flags for brdfkit's own code only; never exported to consumers.
add_library(brdfkit_options INTERFACE)
# -Wno-restrict: GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3
# (GCC bug 105651); Clang (the fuzzing build) has no such warning and would warn about the flag.
target_compile_options(brdfkit_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<BOOL:${BRDFKIT_WARNINGS_AS_ERRORS}>:-Werror>)

# brdfkit_module(<name> [INTERFACE]) defines brdfkit_<name>, exported as brdfkit::<name>.
function(brdfkit_install_module target)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARGV1})
  # a sanitizer build is instrumented code: whatever links it, installed or from the build tree,
  # needs the runtimes
  if(BRDFKIT_SANITIZE)
    target_link_options(${target} INTERFACE -fsanitize=${BRDFKIT_SANITIZE})
  endif()
  set_property(GLOBAL APPEND PROPERTY BRDFKIT_MODULES ${target})
  install(TARGETS ${target} EXPORT brdfkitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(fresnel)
add_subdirectory(brdf)
add_subdirectory(montecarlo)
add_subdirectory(measured)
add_subdirectory(fit)
add_subdirectory(glsl)
add_subdirectory(gl)
add_subdirectory(render)
add_subdirectory(tools)
if(BRDFKIT_BUILD_CLI AND NOT BRDFKIT_FUZZ)
  add_subdirectory(cli)
endif()

# data the library reads at run time (CIE tables, n,k tables, built-in materials)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brdfkit)

install(EXPORT brdfkitTargets NAMESPACE brdfkit::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brdfkit)
# The build tree is a package too (cmake -Dbrdfkit_DIR=<this build>): the same targets, from here,
# beside the same brdfkitConfig.cmake. The modules link brdfkit_options (brdfkit's own warning
# flags) privately, so it is exported with them; link-only, it reaches no consumer's compile line.
get_property(_modules GLOBAL PROPERTY BRDFKIT_MODULES)
export(TARGETS ${_modules} brdfkit_options NAMESPACE brdfkit::
       FILE ${CMAKE_CURRENT_BINARY_DIR}/brdfkitTargets.cmake)
configure_package_config_file(cmake/brdfkitConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/brdfkitConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brdfkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/brdfkitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/brdfkitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/brdfkitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brdfkit)
# pkg-config: brdfkit.pc for the models and the checks (tests/consumer: consumer.pkg_config)
file(RELATIVE_PATH BRDFKIT_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" BRDFKIT_PC_TO_PREFIX "${BRDFKIT_PC_TO_PREFIX}")
set(BRDFKIT_PC_SANITIZE "")
if(BRDFKIT_SANITIZE)  # instrumented code: whatever links it needs the runtimes
  set(BRDFKIT_PC_SANITIZE " -fsanitize=${BRDFKIT_SANITIZE}")
endif()
configure_file(cmake/brdfkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/brdfkit.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/brdfkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# A fuzzing build has the fuzz tests (ctest -L fuzz) and nothing else: the test suite,
# benchmarks, notebooks and CLI belong to the normal build.
if(BRDFKIT_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
else()
  if(BRDFKIT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(BRDFKIT_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  if(BRDFKIT_BUILD_NOTEBOOKS)
    add_subdirectory(notebooks_cpp)
  endif()
endif()
