# The ctest `package.installed_python`: `cmake --install BUILD_DIR --prefix WORK/prefix`, then,
# from an empty WORK/elsewhere:
#   1. share/ptnsb/scenes holds every shipped scene (the files of SCENES_DIR, byte for byte);
#   2. PYTHON with only <prefix>/SITE added to sys.path imports ptnsb from there and runs doorway
#      by name;
#   3. the installed bin/ptnsb lists every shipped scene and checks and runs doorway by name.
# WORK is removed before and after (also when a step fails).
#   cmake -DBUILD_DIR=... -DWORK=... -DPYTHON=... -DSITE=... -DSCENES_DIR=... -P ...
cmake_minimum_required(VERSION 3.25)
foreach(var BUILD_DIR WORK PYTHON SITE SCENES_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "installed_python.cmake: pass -D${var}=...")
  endif()
endforeach()
if(NOT WORK MATCHES "package-test")
  message(FATAL_ERROR "WORK (${WORK}) must be a package-test directory: it is deleted")
endif()
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/elsewhere)
unset(ENV{DESTDIR})
unset(ENV{PYTHONPATH})
include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)

step("install into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

file(GLOB shipped RELATIVE ${SCENES_DIR} ${SCENES_DIR}/*.yaml ${SCENES_DIR}/liveness/*.yaml)
file(GLOB installed RELATIVE ${prefix}/share/ptnsb/scenes ${prefix}/share/ptnsb/scenes/*.yaml
  ${prefix}/share/ptnsb/scenes/liveness/*.yaml)
if(NOT shipped STREQUAL installed)
  file(REMOVE_RECURSE ${WORK})
  message(FATAL_ERROR "share/ptnsb/scenes holds '${installed}', not the shipped '${shipped}'")
endif()
foreach(scene IN LISTS shipped)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${SCENES_DIR}/${scene}
    ${prefix}/share/ptnsb/scenes/${scene} RESULT_VARIABLE differs)
  if(differs)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "the installed share/ptnsb/scenes/${scene} differs from the source")
  endif()
endforeach()
list(LENGTH shipped shipped_count)

set(script "import sys; sys.path.insert(0, sys.argv[1]); import ptnsb, pathlib
where = pathlib.Path(ptnsb.__file__).resolve().parent
assert where == pathlib.Path(sys.argv[1], 'ptnsb').resolve(), where
assert len(ptnsb.shipped_scenes()) == ${shipped_count}, ptnsb.shipped_scenes()
r = ptnsb.run(ptnsb.load_scene('doorway', overrides={'duration': 0.05}), every=0)
assert r.summary['status'] == 'completed' and r.summary['steps'] == 50, r.summary
print(where)")
step("the installed module (${SITE}) runs doorway by name" ${CMAKE_COMMAND} -E chdir
  ${WORK}/elsewhere ${PYTHON} -I -c "${script}" ${prefix}/${SITE})
message(STATUS "  ${step_output}")

if(EXISTS ${prefix}/bin/ptnsb)
  step("installed ptnsb scene --list" ${CMAKE_COMMAND} -E chdir ${WORK}/elsewhere
    ${prefix}/bin/ptnsb scene --list)
  string(REGEX MATCHALL "\n" lines "${step_output}")
  list(LENGTH lines line_count)
  if(NOT line_count EQUAL shipped_count)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "ptnsb scene --list printed ${line_count} lines, not ${shipped_count}:\n"
      "${step_output}")
  endif()
  step("installed ptnsb check doorway" ${CMAKE_COMMAND} -E chdir ${WORK}/elsewhere
    ${prefix}/bin/ptnsb check doorway)
  step("installed ptnsb run doorway" ${CMAKE_COMMAND} -E chdir ${WORK}/elsewhere
    ${prefix}/bin/ptnsb run doorway --duration 0.05 --no-video --no-figures -q --out run)
  if(NOT EXISTS ${WORK}/elsewhere/run/summary.json)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "the installed ptnsb run doorway wrote no run/summary.json")
  endif()
endif()
file(REMOVE_RECURSE ${WORK})
