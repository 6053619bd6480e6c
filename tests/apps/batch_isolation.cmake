# batch_isolation.cmake — a bad line (a NaN or zero-length ray) in a batch of `snell refract` or
# `snell intersect` is answered by an error line in its place, and the other lines' answers are
# byte-identical to those of the batch without it (issue 8 §4).
#
#   cmake -DSNELL=<exe> -DCOMMAND=<sub-command> [-DARG=<mesh>] -DINPUT=<jsonl> -DOUTPUT=<prefix>
#         -DBAD_LINES=<n;...> -P batch_isolation.cmake
#
# Runs the batch as given, checks that exactly the BAD_LINES (1-based) are error lines naming their
# line, then runs the batch without them and compares the remaining answers.
foreach(var SNELL COMMAND INPUT OUTPUT BAD_LINES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "batch_isolation.cmake: ${var} is not set")
  endif()
endforeach()
set(arg)
if(DEFINED ARG)
  set(arg "${ARG}")
endif()

execute_process(COMMAND "${SNELL}" ${COMMAND} ${arg} INPUT_FILE "${INPUT}"
  OUTPUT_FILE "${OUTPUT}.with.jsonl" ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "snell ${COMMAND}: exit status ${rc} with bad lines, expected 1\n${err}")
endif()
file(STRINGS "${INPUT}" in_lines)
file(STRINGS "${OUTPUT}.with.jsonl" with_lines)
list(LENGTH in_lines n_in)
list(LENGTH with_lines n_with)
if(NOT n_in EQUAL n_with)
  message(FATAL_ERROR "snell ${COMMAND}: ${n_with} answers to ${n_in} lines")
endif()

set(good_in "")
set(good_out "")
math(EXPR last "${n_in} - 1")
foreach(i RANGE ${last})
  math(EXPR line "${i} + 1")
  list(GET in_lines ${i} in)
  list(GET with_lines ${i} answer)
  list(FIND BAD_LINES ${line} bad)
  if(bad GREATER -1)
    if(NOT answer MATCHES "^{\"line\": ${line}, \"error\": ")
      message(FATAL_ERROR "snell ${COMMAND}: line ${line} is bad but answered: ${answer}")
    endif()
  else()
    if(answer MATCHES "\"error\"")
      message(FATAL_ERROR "snell ${COMMAND}: line ${line} is good but refused: ${answer}")
    endif()
    string(APPEND good_in "${in}\n")
    string(APPEND good_out "${answer}\n")
  endif()
endforeach()

file(WRITE "${OUTPUT}.good.jsonl" "${good_in}")
execute_process(COMMAND "${SNELL}" ${COMMAND} ${arg} INPUT_FILE "${OUTPUT}.good.jsonl"
  OUTPUT_VARIABLE without ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "snell ${COMMAND}: exit status ${rc} without the bad lines\n${err}")
endif()
if(NOT without STREQUAL good_out)
  message(FATAL_ERROR "snell ${COMMAND}: the good lines' answers differ with and without the bad lines:\n"
                      "with:\n${good_out}\nwithout:\n${without}")
endif()
