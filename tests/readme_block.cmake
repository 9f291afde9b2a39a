# cmake -DSRC=<source dir> (-DSCRIPT=<script> | -DFILE=<file>) -P readme_block.cmake (paths
# relative to SRC). Passes when what SCRIPT prints, or FILE holds, appears in README.md as one
# block, line for line.
if(FILE)
  file(READ ${SRC}/${FILE} block)
  set(SCRIPT ${FILE})
else()
  execute_process(COMMAND ${SRC}/${SCRIPT} OUTPUT_VARIABLE block RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${SCRIPT} failed (exit ${rc})")
  endif()
endif()
file(READ ${SRC}/README.md readme)
string(FIND "${readme}" "\n${block}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md does not hold what ${SCRIPT} prints today:\n${block}")
endif()
message("README.md holds ${SCRIPT}'s output")
