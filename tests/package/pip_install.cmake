# The ctest `package.pip_install`: the documented pip install from a fresh clone, used from
# somewhere else, as a new user would.
#   1. `git clone SOURCE_DIR WORK/clone`: the committed HEAD, so a file the build needs but git
#      does not hold fails here (uncommitted changes are not in the clone: a warning says so);
#   2. `PYTHON -m venv --system-site-packages WORK/venv` (NumPy from Debian's python3-numpy);
#   3. `WORK/venv/bin/pip install --no-index WORK/clone`, with pip's isolated build environment:
#      the in-tree backend (python/packaging/ptnsb_backend.py) needs nothing from an index, so no
#      setuptools and no wheel either; it builds the one target ptnsb_python with CMake in
#      WORK/clone/build/python;
#   4. in an empty WORK/elsewhere, `WORK/venv/bin/python -I tests/package/pip_check.py`: ptnsb
#      imports from the venv, lists every shipped scene, has them as package data, and runs
#      doorway by name into a run folder.
# With CCACHE=ON (the release preset's PTNSB_CCACHE) the clone is built through ccache with its
# base directory at CCACHE_BASEDIR, which holds both trees: build/python lies as deep in the clone
# as build/release in SOURCE_DIR, so the objects the release build made are hits, and the test
# costs a link instead of a compile while still running every step a user's install does.
# OTHER_PYTHON (optional): a python3 that is not Debian's (pyenv's, say), without NumPy and without
# setuptools or wheel: its venv's `pip install --no-index WORK/clone` must fail naming numpy, the
# one thing it lacks, before anything is compiled (pip reads the backend's metadata first); then,
# with --no-deps, build, install, import and run doorway (NumPy lent from Debian's, below).
# WORK is removed before and after (also when a step fails).
#   cmake -DSOURCE_DIR=... -DWORK=... -DPYTHON=... [-DOTHER_PYTHON=...] [-DCCACHE=ON
#     -DCCACHE_BASEDIR=...] -P pip_install.cmake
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

set(pip_env --unset=PYTHONPATH PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1)
if(CCACHE)
  list(APPEND pip_env "CMAKE_ARGS=-DPTNSB_CCACHE=ON -DPTNSB_CCACHE_BASEDIR=${CCACHE_BASEDIR}")
endif()

if(OTHER_PYTHON)
  step("${OTHER_PYTHON} -m venv (not Debian's python3: no NumPy, setuptools or wheel in it)"
    ${OTHER_PYTHON} -m venv ${WORK}/other-venv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${pip_env}
    ${WORK}/other-venv/bin/python -m pip install --no-index ${WORK}/clone
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "No matching distribution found for numpy")
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "pip install with ${OTHER_PYTHON}, offline and without NumPy, should "
      "fail naming numpy (exit ${rc}):\n${out}\n${err}")
  endif()
  if("${out}${err}" MATCHES "bdist_wheel|setuptools|ptnsb_python")
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "pip install with ${OTHER_PYTHON} asked for a build tool or compiled "
      "before it found NumPy missing:\n${out}\n${err}")
  endif()
  message(STATUS "  ${OTHER_PYTHON}: pip says what is missing: "
    "No matching distribution found for numpy")
  # Then the install itself with that interpreter, NumPy left to the user (--no-deps): the wheel
  # builds with no setuptools or wheel, and the module, built against that interpreter's headers,
  # imports and runs doorway once NumPy is there. With no index to install it from, Debian's
  # NumPy (built for the same CPython minor version) is made visible to that venv alone, through
  # a .pth file naming a directory that holds only a link to it.
  step("pip install --no-deps --no-index with ${OTHER_PYTHON}"
    ${CMAKE_COMMAND} -E env ${pip_env}
    ${WORK}/other-venv/bin/python -m pip install --no-deps --no-index ${WORK}/clone)
  execute_process(COMMAND ${WORK}/other-venv/bin/python -c
    "import sys, sysconfig; print(sysconfig.get_paths()['purelib']); print('%d.%d' % sys.version_info[:2])"
    OUTPUT_VARIABLE other_info OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE "\n" ";" other_info "${other_info}")
  list(GET other_info 0 other_site)
  list(GET other_info 1 other_version)
  execute_process(COMMAND ${PYTHON} -c
    "import sys, numpy, os; print('%d.%d' % sys.version_info[:2]); print(os.path.dirname(numpy.__file__))"
    OUTPUT_VARIABLE debian_info OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE "\n" ";" debian_info "${debian_info}")
  list(GET debian_info 0 debian_version)
  list(GET debian_info 1 debian_numpy)
  if(NOT other_version STREQUAL debian_version)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "${OTHER_PYTHON} is Python ${other_version}, Debian's NumPy is for "
      "${debian_version}: this test cannot lend it NumPy offline")
  endif()
  file(MAKE_DIRECTORY ${WORK}/debian-numpy)
  file(CREATE_LINK ${debian_numpy} ${WORK}/debian-numpy/numpy SYMBOLIC)
  file(WRITE ${other_site}/debian-numpy.pth "${WORK}/debian-numpy\n")
  file(MAKE_DIRECTORY ${WORK}/other-elsewhere)
  step("import ptnsb and run doorway by name with ${OTHER_PYTHON}, from ${WORK}/other-elsewhere"
    ${CMAKE_COMMAND} -E chdir ${WORK}/other-elsewhere
    ${WORK}/other-venv/bin/python -I ${CMAKE_CURRENT_LIST_DIR}/pip_check.py ${WORK}/other-venv
    ${WORK}/clone)
  message(STATUS "  ${step_output}")
endif()

step("python3 -m venv --system-site-packages (${PYTHON})"
  ${PYTHON} -m venv --system-site-packages ${WORK}/venv)
step("pip install --no-index (isolated build; CMake builds ptnsb_python)"
  ${CMAKE_COMMAND} -E env ${pip_env}
  ${WORK}/venv/bin/python -m pip install --no-index ${WORK}/clone)
step("import ptnsb and run doorway by name, from ${WORK}/elsewhere"
  ${CMAKE_COMMAND} -E chdir ${WORK}/elsewhere
  ${WORK}/venv/bin/python -I ${CMAKE_CURRENT_LIST_DIR}/pip_check.py ${WORK}/venv ${WORK}/clone)
message(STATUS "  ${step_output}")
step("done" ${CMAKE_COMMAND} -E true)
file(REMOVE_RECURSE ${WORK})
