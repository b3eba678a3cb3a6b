# step(NAME COMMAND...): runs one step of a package test, prints it with the seconds since this
# file was included, keeps its stdout in `step_output`, and on failure removes ${WORK} and fails
# with the command, its output and its errors. Shared by the package tests.
string(TIMESTAMP step_start "%s")

function(step name)
  string(TIMESTAMP now "%s")
  math(EXPR elapsed "${now} - ${step_start}")
  message(STATUS "[${elapsed} s] ${name}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(step_output "${out}" PARENT_SCOPE)
  if(NOT rc EQUAL 0)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "${name} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
endfunction()
