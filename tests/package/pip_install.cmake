# The ctest `package.pip_install`: the README's pip install from a fresh clone, used from
# somewhere else, as a new user would.
#   1. `git clone SOURCE_DIR WORK/clone`: the committed HEAD, so a file the build needs but git
#      does not hold fails here (uncommitted changes are not in the clone: a warning says so);
#   2. `PYTHON -m venv --system-site-packages WORK/venv` (NumPy from Debian's python3-numpy);
#   3. `WORK/venv/bin/pip install --no-build-isolation --no-index WORK/clone`: offline, with
#      Debian's setuptools and wheel; setup.py builds the one target ptnsb_python with CMake
#      (CMAKE_ARGS and CMAKE_CXX_COMPILER_LAUNCHER pass through from the environment);
#   4. in an empty WORK/elsewhere, `WORK/venv/bin/python -I tests/package/pip_check.py`: ptnsb
#      imports from the venv, lists every shipped scene, has them as package data, and runs
#      doorway by name into a run folder.
# WORK is removed before and after (also when a step fails).
#   cmake -DSOURCE_DIR=... -DWORK=... -DPYTHON=... -P pip_install.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR WORK PYTHON)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "pip_install.cmake: pass -D${var}=...")
  endif()
endforeach()
if(NOT WORK MATCHES "package-test")
  message(FATAL_ERROR "WORK (${WORK}) must be a package-test directory: it is deleted")
endif()
find_program(GIT git)
if(NOT GIT)
  message(FATAL_ERROR "package.pip_install needs git (Debian: apt-get install git; .ci/setup)")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/elsewhere)

include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)

execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} status --porcelain --untracked-files=no
  OUTPUT_VARIABLE changes ERROR_QUIET)
if(changes)
  message(WARNING "package.pip_install installs the committed HEAD of ${SOURCE_DIR}; these "
    "uncommitted changes are not in it:\n${changes}")
endif()
step("git clone ${SOURCE_DIR}" ${GIT} clone --quiet --no-hardlinks ${SOURCE_DIR} ${WORK}/clone)
step("the clone's commit" ${GIT} -C ${WORK}/clone log -1 --format=%H)
message(STATUS "  ${step_output}")

step("python3 -m venv --system-site-packages (${PYTHON})"
  ${PYTHON} -m venv --system-site-packages ${WORK}/venv)
step("pip install --no-build-isolation --no-index (CMake builds ptnsb_python)"
  ${CMAKE_COMMAND} -E env PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1
  ${WORK}/venv/bin/python -m pip install --no-build-isolation --no-index ${WORK}/clone)
step("import ptnsb and run doorway by name, from ${WORK}/elsewhere"
  ${CMAKE_COMMAND} -E chdir ${WORK}/elsewhere
  ${WORK}/venv/bin/python -I ${CMAKE_CURRENT_LIST_DIR}/pip_check.py ${WORK}/venv ${WORK}/clone)
message(STATUS "  ${step_output}")
step("done" ${CMAKE_COMMAND} -E true)
file(REMOVE_RECURSE ${WORK})
