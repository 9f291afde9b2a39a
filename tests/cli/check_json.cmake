# cmake -DBRDFKIT=... -DMATERIAL=... -P check_json.cmake
# `brdfkit check --json` must print one JSON document with every check's name, passed, value,
# std_error and threshold.
execute_process(COMMAND ${BRDFKIT} check ${MATERIAL} --json --samples 20000
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit code ${rc}\n${out}")
endif()
string(JSON schema GET "${out}" schema)
string(JSON passed GET "${out}" passed)
string(JSON n LENGTH "${out}" checks)
if(NOT schema STREQUAL "brdfkit.check/1" OR NOT passed OR n LESS 9)
  message(FATAL_ERROR "unexpected document: ${out}")
endif()
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  foreach(key name passed value std_error threshold rule)
    string(JSON v ERROR_VARIABLE err GET "${out}" checks ${i} ${key})
    if(err)
      message(FATAL_ERROR "check ${i} lacks \"${key}\": ${err}")
    endif()
  endforeach()
endforeach()
message(STATUS "ok: ${n} checks")
