# cmake -P script: runs the belay CLI and checks its exit code and output.
#   -DCMD=<belay> -DARGS=<;-list> -DEXPECT=<exit code> -DREGEX=<;-list of regexes, all must match>
#   -DWORKDIR=<dir to run in>
execute_process(COMMAND ${CMD} ${ARGS}
  WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT rc STREQUAL "${EXPECT}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT}; output:\n${all}")
endif()
foreach(re ${REGEX})
  if(NOT all MATCHES "${re}")
    message(FATAL_ERROR "output does not match '${re}':\n${all}")
  endif()
endforeach()
message(STATUS "ok: ${all}")
