# libFuzzer targets, one per reader; built only by a BRDFKIT_FUZZ=ON build (Clang), in which the
# libraries carry the coverage instrumentation and ASan + UBSan (top-level CMakeLists.txt).
# Build them all with `cmake --build build-fuzz --target fuzz_all`, or use scripts/fuzz.sh.
#
# Each target catches InputError, the one error a reader may throw for bad input; anything else
# (a crash, a sanitizer report, another exception, a failed invariant on what a reader returned)
# aborts, and libFuzzer saves the input under <build>/fuzz/artifacts/<reader>/.
#
# CTest (label fuzz): one test per target, running it BRDFKIT_FUZZ_SECONDS on a corpus in the build
# tree (<build>/fuzz/corpus/<reader>/) into which the seeds (real files of the format from data/,
# tests/ and fuzz/seeds/) are copied first; the source tree is never written.
add_custom_target(fuzz_all)

set(SRC ${CMAKE_SOURCE_DIR})
set(SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(DICTS ${CMAKE_CURRENT_SOURCE_DIR}/dict)

# brdfkit_fuzzer(<reader> LIBS ... SEEDS <globs> [DICT <file>] [SOURCES ...] [MAX_LEN <bytes>])
function(brdfkit_fuzzer reader)
  cmake_parse_arguments(F "" "DICT;MAX_LEN" "SOURCES;LIBS;SEEDS" ${ARGN})
  set(target fuzz_${reader})
  add_executable(${target} ${target}.cpp ${F_SOURCES})
  target_link_libraries(${target} PRIVATE ${F_LIBS} brdfkit_options)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${target})
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 16384)  # the large seeds are cut to this; a reader's cost grows with the input
  endif()
  # and the reproducers of fixed findings, which tests/data/fuzz/<reader>/ keeps for the gtests
  list(APPEND F_SEEDS ${SRC}/tests/data/fuzz/${reader}/*)
  string(REPLACE ";" "|" seeds "${F_SEEDS}")  # a list cannot pass through add_test's COMMAND
  add_test(NAME fuzz.${reader}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> "-DSEEDS=${seeds}"
                   -DCORPUS=${CMAKE_CURRENT_BINARY_DIR}/corpus/${reader}
                   -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${reader}
                   -DDICT=${F_DICT} -DMAX_LEN=${F_MAX_LEN} -DSECONDS=${BRDFKIT_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  math(EXPR timeout "${BRDFKIT_FUZZ_SECONDS} + 300")  # start-up, the seeds, the final report
  set(options ${sanitizer_options})
  if(reader STREQUAL "image")
    # OpenImageIO's leak (lsan.supp) is allocated in libstdc++ called from OpenImageIO, neither
    # built with frame pointers: the fast unwinder's stack ends in libstdc++ and the suppression
    # never matches (the module loaded by dlopen since 941aa1a). The full unwinder finds
    # libOpenImageIO.so; the target runs as many inputs a second (OpenImageIO dominates).
    list(TRANSFORM options REPLACE "^ASAN_OPTIONS=(.*)$" "ASAN_OPTIONS=\\1:fast_unwind_on_malloc=0")
  elseif(reader MATCHES "^nbrdf(_pair)?$")
    # libhdf5 allocates sizes a damaged file states (one of 0xec00000000000128 bytes was found)
    # and reports a failed allocation as a failed open, which read_nbrdf turns into an
    # InputError (the release CLI: exit 2, "cannot be opened as HDF5"). ASan's default aborts on
    # such a request instead of returning null as malloc does.
    list(TRANSFORM options REPLACE "^ASAN_OPTIONS=(.*)$" "ASAN_OPTIONS=\\1:allocator_may_return_null=1")
  endif()
  # TMPDIR: the targets' private folders (fuzz_support.hpp), in the build tree
  set_tests_properties(fuzz.${reader} PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                       ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp;${options}")
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
# leak_check_at_exit=0: libFuzzer checks each input that allocates more than it frees for leaks
# (-detect_leaks, on); the whole process's check at exit only adds the global state, and its
# tracer crashed once here after fuzz_scene's 338,447 runs ("Tracer caught signal 11 ...
# LeakSanitizer has encountered a fatal error", an empty input: a failed run with no finding)
set(sanitizer_options
    "ASAN_OPTIONS=detect_stack_use_after_return=1:strict_string_checks=1:leak_check_at_exit=0"
    "UBSAN_OPTIONS=print_stacktrace=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

brdfkit_fuzzer(merl LIBS brdfkit::measured DICT ${DICTS}/merl.dict
  SEEDS ${SRC}/tests/cli/bad/*.binary ${SEEDS}/merl/*)
brdfkit_fuzzer(astm LIBS brdfkit::measured DICT ${DICTS}/astm.dict
  SEEDS ${SRC}/data/measured/*.astm ${SRC}/tests/cli/bad/*.astm ${SEEDS}/astm/*)
brdfkit_fuzzer(csv LIBS brdfkit::measured DICT ${DICTS}/csv.dict
  SEEDS ${SEEDS}/csv/*)
brdfkit_fuzzer(alta LIBS brdfkit::measured DICT ${DICTS}/alta.dict
  SEEDS ${SRC}/data/measured/*.dat ${SRC}/data/measured/*.alta ${SRC}/tests/cli/bad/*.alta
        ${SEEDS}/alta/*)
brdfkit_fuzzer(material LIBS brdfkit::brdf DICT ${DICTS}/json.dict MAX_LEN 4096
  SEEDS ${SRC}/data/materials/*.json ${SRC}/data/materials/course_notes/*.json
        ${SRC}/tests/cli/bad/*.json ${SRC}/tests/cli/*.json ${SEEDS}/material/*)
brdfkit_fuzzer(scene LIBS brdfkit::render brdfkit::tools DICT ${DICTS}/json.dict MAX_LEN 4096
  SEEDS ${SRC}/tests/cli/bad/*scene*.json ${SRC}/tests/cli/sphere_measure.json ${SEEDS}/scene/*)
find_package(tinyobjloader CONFIG REQUIRED)  # its header, for tinyobj_instrumented.cpp
brdfkit_fuzzer(obj LIBS brdfkit::render tinyobjloader::tinyobjloader DICT ${DICTS}/obj.dict
  SOURCES tinyobj_instrumented.cpp
  SEEDS ${SRC}/tests/data/*.obj ${SRC}/tests/cli/bad/*.obj ${SEEDS}/obj/*)
brdfkit_fuzzer(fit LIBS brdfkit::fit DICT ${DICTS}/fit.dict
  SEEDS ${SRC}/data/published_fits/*.fit ${SRC}/tests/cli/bad/*.fit)
# a network is 18.7 kB: MAX_LEN keeps the seeds whole
brdfkit_fuzzer(nbrdf LIBS brdfkit::measured DICT ${DICTS}/nbrdf.dict MAX_LEN 32768
  SEEDS ${SRC}/data/nbrdf/*.h5 ${SRC}/tests/cli/bad/*.h5)
# the Keras sidecar alone, in this process (fast), and a whole network with its sidecar
brdfkit_fuzzer(nbrdf_sidecar LIBS brdfkit::measured DICT ${DICTS}/json.dict MAX_LEN 8192
  SEEDS ${SRC}/data/nbrdf/*.json)
brdfkit_fuzzer(nbrdf_pair LIBS brdfkit::measured DICT ${DICTS}/nbrdf.dict MAX_LEN 32768
  SEEDS ${SEEDS}/nbrdf_pair/*)
brdfkit_fuzzer(image LIBS brdfkit::tools DICT ${DICTS}/image.dict
  SEEDS ${SRC}/tests/cli/bad/*.ppm ${SEEDS}/image/*)
