# The Python module `ptnsb` (docs/python.md): the compiled part ptnsb._core (pybind11) and the
# pure-Python package around it, assembled in ${CMAKE_CURRENT_BINARY_DIR}/ptnsb so that
# PYTHONPATH=build/release/python imports it. Configuring fails when Python's headers or pybind11
# are missing: pass -DPTNSB_BUILD_PYTHON=OFF to build without the module.

# The interpreter: the first python3 of PATH that can import NumPy, else /usr/bin/python3 (the one
# Debian's python3-numpy and python3-pytest are for). Without this, a python3 earlier in PATH
# (pyenv's shims, a virtualenv without NumPy) would be chosen, and the module's tests could not
# import it. Give -DPython3_EXECUTABLE=... to choose another.
if(NOT Python3_EXECUTABLE)
  set(candidates "")
  string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS path_dirs)
    if(dir AND EXISTS "${dir}/python3")
      list(APPEND candidates "${dir}/python3")
    endif()
  endforeach()
  list(APPEND candidates /usr/bin/python3)
  foreach(candidate IN LISTS candidates)
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE numpy_missing
      OUTPUT_QUIET ERROR_QUIET)
    if(numpy_missing EQUAL 0)
      set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "The Python of the ptnsb module")
      break()
    endif()
  endforeach()
  # None has NumPy yet (the README's first command installs only what the build needs; the test
  # command adds Debian's python3-numpy): Debian's python3 all the same, so that the module built
  # now is the one the tests import once NumPy is there, not pyenv's first on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the ptnsb module")
  endif()
endif()
# Development.Module: an extension module does not link libpython. NumPy is needed only at run
# time (pybind11's numpy.h imports it and uses no NumPy header), so a build for an interpreter
# without NumPy (a fresh venv, before pip installs the dependency) works.
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "PTNSB_BUILD_PYTHON is ON but pybind11 was not found: install it "
    "(Debian: apt-get install pybind11-dev, as .ci/setup does) or configure with "
    "-DPTNSB_BUILD_PYTHON=OFF")
endif()
message(STATUS "ptnsb Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
  "pybind11 ${pybind11_VERSION})")

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/ptnsb)
# NO_EXTRAS: no link-time optimisation of the module (the libraries are not built for it).
pybind11_add_module(ptnsb_python MODULE NO_EXTRAS src/module.cpp src/convert.cpp src/scene.cpp
  src/run.cpp src/simulation.cpp src/controller.cpp src/safety.cpp src/batch.cpp)
target_link_libraries(ptnsb_python PRIVATE ptnsb_core ptnsb_warnings)
# Internal headers of the layers it shares with the program (workflow/run_folder.hpp).
target_include_directories(ptnsb_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(ptnsb_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY
  ${package_dir})
# The render module beside _core, where its loader looks (render/render_loader.cpp: around the
# shared object it is linked into), so that ptnsb.run(video=...) draws from the build tree. A
# build without the renderer (the pip backend's) has none: video="auto" then makes no video.
if(TARGET ptnsb_render_module)
  add_custom_command(TARGET ptnsb_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:ptnsb_render_module> ${package_dir}/
    VERBATIM)
  add_dependencies(ptnsb_python ptnsb_render_module)
endif()

# The pure-Python files beside the module, copied at build time (an edit is picked up by the next
# build).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ptnsb/*.py)
set(package_copies "")
foreach(source IN LISTS package_sources)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
    DEPENDS ${source} VERBATIM)
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(ptnsb_python_package ALL DEPENDS ${package_copies})
add_dependencies(ptnsb_python ptnsb_python_package)

# `cmake --install`: the package (ptnsb/_core and the .py files) to
# <prefix>/${PTNSB_PYTHON_INSTALL_DIR}/ptnsb. The default is the interpreter's own site directory
# relative to its prefix (Debian's python3: lib/python3/dist-packages, on sys.path for prefix /usr);
# under another prefix, put <prefix>/${PTNSB_PYTHON_INSTALL_DIR} on PYTHONPATH.
if(PTNSB_INSTALL)
  if(NOT PTNSB_PYTHON_INSTALL_DIR)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.base_prefix)"
      OUTPUT_VARIABLE python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
    file(RELATIVE_PATH python_site "${python_prefix}" "${Python3_SITEARCH}")
    if(python_site MATCHES "^\\.\\." OR IS_ABSOLUTE "${python_site}")
      set(python_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
    endif()
    set(PTNSB_PYTHON_INSTALL_DIR ${python_site} CACHE STRING
      "Where cmake --install puts the Python package ptnsb, relative to the prefix")
  endif()
  install(TARGETS ptnsb_python LIBRARY DESTINATION ${PTNSB_PYTHON_INSTALL_DIR}/ptnsb)
  install(FILES ${package_sources} DESTINATION ${PTNSB_PYTHON_INSTALL_DIR}/ptnsb)
endif()

if(PTNSB_BUILD_TESTS)
  set(python_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PTNSB_BINARY=$<TARGET_FILE:ptnsb>"
    "PTNSB_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  # The pytest suite (python/tests); -p no:cacheprovider keeps .pytest_cache out of the sources.
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600)
  # Box2D's step timers are ptnsb's in the module too (src/plant/box2d_timer.cpp): opened by
  # dlopen, the module comes before its dependency libbox2d.so where that library's calls bind.
  add_test(NAME python.box2d_timers COMMAND bash ${PROJECT_SOURCE_DIR}/tests/app/box2d_timers.sh
    $<TARGET_FILE:ptnsb_python> ${Python3_EXECUTABLE} -c "import ptnsb")
  set_tests_properties(python.box2d_timers PROPERTIES ENVIRONMENT "${python_env}")
  # examples/plot_fig3.py, run so that it keeps working; it writes the PNG here.
  add_test(NAME example.plot_fig3
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/plot_fig3.py
      ${CMAKE_CURRENT_BINARY_DIR}/fig3_formation_error.png
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.plot_fig3 PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)

  # `pip install .` from a fresh clone into a venv, then import and a scene by name from another
  # directory (tests/package/pip_install.cmake). Through ccache (PTNSB_CCACHE) its compile is the
  # release build's objects; without, it compiles the module's libraries once more (Release,
  # -j2; measured in docs/python.md). COST starts it first. `ctest -L pip` runs it alone.
  # A python3 of PATH that is not Debian's (pyenv's, a python.org build: its base prefix is not
  # /usr), if there is one: the test also shows what pip says with it.
  set(other_python "")
  string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS path_dirs)
    if(dir AND EXISTS "${dir}/python3" AND NOT other_python)
      execute_process(COMMAND ${dir}/python3 -c "import sys; print(sys.base_prefix)"
        OUTPUT_VARIABLE base_prefix OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
      if(rc EQUAL 0 AND NOT base_prefix STREQUAL "/usr")
        set(other_python ${dir}/python3)
      endif()
    endif()
  endforeach()
  add_test(NAME package.pip_install COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-test-pip -DPYTHON=${Python3_EXECUTABLE}
    -DOTHER_PYTHON=${other_python} -DCCACHE=${PTNSB_CCACHE}
    -DCCACHE_BASEDIR=${PTNSB_CCACHE_BASEDIR}
    -P ${PROJECT_SOURCE_DIR}/tests/package/pip_install.cmake)
  set_tests_properties(package.pip_install PROPERTIES TIMEOUT 1800 LABELS "package;pip" COST 3000)
  if(PTNSB_INSTALL)
    # `cmake --install` of this build: the module imports from <prefix>/PTNSB_PYTHON_INSTALL_DIR
    # and the installed program and module run a shipped scene by name from another directory.
    add_test(NAME package.installed_python COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-test-installed
      -DPYTHON=${Python3_EXECUTABLE} -DSITE=${PTNSB_PYTHON_INSTALL_DIR}
      -DSCENES_DIR=${PROJECT_SOURCE_DIR}/scenes
      -P ${PROJECT_SOURCE_DIR}/tests/package/installed_python.cmake)
    set_tests_properties(package.installed_python PROPERTIES TIMEOUT 300 LABELS package)
  endif()
endif()
