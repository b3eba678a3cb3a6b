# The ctest `app.version`: `ptnsb --version` exits 0 and prints "ptnsb VERSION" (and the commit).
#   cmake -DPROGRAM=... -DVERSION=... -P version_check.cmake
execute_process(COMMAND ${PROGRAM} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ptnsb --version exited ${rc}:\n${out}${err}")
endif()
if(NOT out MATCHES "^ptnsb ${VERSION}( \\(commit [0-9a-f]+(-dirty)?\\))?\n$")
  message(FATAL_ERROR "ptnsb --version printed '${out}', not 'ptnsb ${VERSION} (commit ...)'")
endif()
message(STATUS "${out}")
