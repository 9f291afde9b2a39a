# One fuzz test (fuzz/CMakeLists.txt): copies the seeds into the corpus folder in the build tree,
# then runs the fuzzer on it for SECONDS. Fails when the fuzzer stops with a finding; the input
# that caused it is in ARTIFACTS.
#   cmake -DFUZZER=... -DSEEDS="glob|glob" -DCORPUS=... -DARTIFACTS=... [-DDICT=...] -DMAX_LEN=...
#         -DSECONDS=... -P run_fuzzer.cmake
file(MAKE_DIRECTORY ${CORPUS} ${ARTIFACTS})
string(REPLACE "|" ";" globs "${SEEDS}")
file(GLOB seeds LIST_DIRECTORIES false ${globs})
if(NOT seeds)
  message(FATAL_ERROR "no seed files match ${SEEDS}")
endif()
foreach(seed IN LISTS seeds)
  # the folder in the name: two folders may hold files of the same name
  get_filename_component(dir ${seed} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  get_filename_component(name ${seed} NAME)
  file(COPY_FILE ${seed} ${CORPUS}/seed-${dir}-${name} ONLY_IF_DIFFERENT)
endforeach()
set(args ${CORPUS} -max_total_time=${SECONDS} -print_final_stats=1 -max_len=${MAX_LEN}
    -timeout=60 -artifact_prefix=${ARTIFACTS}/)
if(DICT)
  list(APPEND args -dict=${DICT})
endif()
list(LENGTH seeds n)
message(STATUS "${FUZZER}: ${n} seeds, ${SECONDS} s")
execute_process(COMMAND ${FUZZER} ${args} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} stopped with a finding (exit ${rc}); the input is in ${ARTIFACTS}/ "
                      "(rerun one with: ${FUZZER} <file>)")
endif()
