# render --json writes one JSON document to stdout, and its text to stderr (issue 33, item 7):
# stdout alone must parse, and carry the frame time and the pixel check.
execute_process(COMMAND ${BK} render sphere_point -o ${OUT}/render_json.exr --width 160 --height 120
                        --compare --json
                OUTPUT_VARIABLE doc ERROR_VARIABLE text RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render --json exited ${rc}: ${text}")
endif()
string(JSON schema ERROR_VARIABLE bad GET "${doc}" schema)
if(bad)
  message(FATAL_ERROR "stdout is not one JSON document (${bad}):\n${doc}")
endif()
string(JSON passed GET "${doc}" pixel_check passed)
string(JSON frame GET "${doc}" frame_ms)
if(NOT passed STREQUAL "ON" AND NOT passed STREQUAL "true")
  message(FATAL_ERROR "pixel_check.passed is ${passed}")
endif()
if(NOT text MATCHES "image check \\(every covered pixel within its own tolerance\\): pass")
  message(FATAL_ERROR "the text did not go to stderr:\n${text}")
endif()
message(STATUS "render --json: ${schema}, frame ${frame} ms, pixel check ${passed}")
