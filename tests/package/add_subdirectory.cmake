# The ctest `package.add_subdirectory`: tests/package/subdirectory includes ptnsb's sources with
# add_subdirectory, with CLI11, GoogleTest and RapidCheck disabled (configure fails if ptnsb asks
# for them: PTNSB_BUILD_APP, tests and benchmarks must default to off there) and an empty
# CMAKE_BUILD_TYPE (which ptnsb must not change), then builds docs/examples/own_world.cpp against
# ptnsb::ptnsb and runs it. WORK is removed before and after.
# The consumer's CMAKE_CXX_FLAGS are the release configuration's (-O3 -DNDEBUG), its copy of
# ptnsb's binary tree is WORK itself, and WORK is a sibling of the release build directory: with
# CCACHE=ON (the release preset's PTNSB_CCACHE) each of ptnsb's compile lines is then the release
# build's, relative to ccache's base directory, and the objects are cache hits.
#   cmake -DSOURCE_DIR=... -DWORK=... -DCXX=... [-DCCACHE=ON -DCCACHE_BASEDIR=...] -P ...
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR WORK CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "add_subdirectory.cmake: pass -D${var}=...")
  endif()
endforeach()
if(NOT WORK MATCHES "package-test")
  message(FATAL_ERROR "WORK (${WORK}) must be a package-test directory: it is deleted")
endif()
file(REMOVE_RECURSE ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)

set(ccache_args "")
if(CCACHE)
  set(ccache_args -DPTNSB_CCACHE=ON -DPTNSB_CCACHE_BASEDIR=${CCACHE_BASEDIR})
endif()
step("configure (add_subdirectory, PTNSB_BUILD_APP defaulted off)" ${CMAKE_COMMAND}
  -S ${SOURCE_DIR}/tests/package/subdirectory -B ${WORK}/consumer
  -DCMAKE_BUILD_TYPE= "-DCMAKE_CXX_FLAGS=-O3 -DNDEBUG" -DCMAKE_CXX_COMPILER=${CXX}
  -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_rapidcheck=ON ${ccache_args}
  -DPTNSB_SOURCE_DIR=${SOURCE_DIR} -DPTNSB_BINARY_DIR=${WORK}
  -DPTNSB_EXAMPLE=${SOURCE_DIR}/docs/examples/own_world.cpp)
step("build own_world (add_subdirectory)" ${CMAKE_COMMAND} --build ${WORK}/consumer
  --target own_world -j2)
step("run own_world (add_subdirectory)" ${WORK}/consumer/own_world)
message(STATUS "  ${step_output}")
file(REMOVE_RECURSE ${WORK})
