# untouched_output.cmake — a bad input file makes the snell command fail and leaves the output
# files it was asked to write as they were (snell writes outputs to a temporary file renamed over
# the target, and reads its input before writing anything).
#
#   cmake -DSNELL=<exe> -DCOMMAND=<sub-command> -DARG=<bad input> -DOPTION=<options;...>
#         -DEXISTING=<file;...> -DOUTPUT=<file> [-DSTDERR_REGEX=<re>] -P untouched_output.cmake
#
# Each EXISTING file is first written with known bytes; afterwards the exit status must be
# non-zero, each EXISTING file byte-identical, and no temporary file left beside it.
foreach(var SNELL COMMAND ARG EXISTING OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "untouched_output.cmake: ${var} is not set")
  endif()
endforeach()

set(hashes)
foreach(f IN LISTS EXISTING)
  get_filename_component(dir "${f}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(WRITE "${f}" "an existing output file, which a failed run must leave as it is: ${f}\n")
  file(SHA256 "${f}" h)
  list(APPEND hashes "${h}")
endforeach()

execute_process(COMMAND "${SNELL}" ${COMMAND} "${ARG}" ${OPTION}
  OUTPUT_FILE "${OUTPUT}" ERROR_VARIABLE err RESULT_VARIABLE rc)

if("${rc}" STREQUAL "0")
  message(FATAL_ERROR "snell ${COMMAND} ${ARG}: exit status 0 on a bad input file\nstderr:\n${err}")
endif()
if(DEFINED STDERR_REGEX AND NOT err MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "snell ${COMMAND}: stderr does not match '${STDERR_REGEX}':\n${err}")
endif()
set(i 0)
foreach(f IN LISTS EXISTING)
  list(GET hashes ${i} before)
  math(EXPR i "${i} + 1")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "snell ${COMMAND} ${ARG}: removed ${f}")
  endif()
  file(SHA256 "${f}" after)
  if(NOT after STREQUAL before)
    message(FATAL_ERROR "snell ${COMMAND} ${ARG}: changed ${f}")
  endif()
  get_filename_component(dir "${f}" DIRECTORY)
  get_filename_component(name "${f}" NAME)
  file(GLOB leftovers "${dir}/.${name}.tmp-*")
  if(leftovers)
    message(FATAL_ERROR "snell ${COMMAND} ${ARG}: left temporary files: ${leftovers}")
  endif()
endforeach()
