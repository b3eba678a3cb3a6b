# The ctest `package.install_and_consume`: installs the build tree into a temporary prefix and uses
# it as a stranger would.
#   1. `cmake --install BUILD_DIR --prefix WORK/prefix` (never the real system: the prefix is
#      given, DESTDIR is cleared, and every install DESTINATION is relative);
#   2. the installed `bin/ptnsb --version` prints the project version and exits 0, and, when the
#      render module was built, the installed program draws a frame with the installed module
#      (lib*/ptnsb/ptnsb_render.so, found relative to bin/);
#   3. tests/package/consumer: find_package(ptnsb) + ptnsb::ptnsb builds docs/examples/own_world.cpp
#      unchanged and runs it (non-zero if the formation did not form), compiles every installed
#      header on its own, and links ptnsb::render;
#   4. pkg-config: `pkg-config --cflags --libs ptnsb` resolves into the prefix, and own_world.cpp
#      compiles and links with those flags alone, and runs.
# WORK is removed before and after (also when a step fails).
#   cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DWORK=... -DCXX=... -DVERSION=... [-DFLAGS=...] -P ...
# FLAGS: the sanitizer flags of the build (a consumer without them cannot link instrumented
# static libraries), for the consumer's compile and link lines.
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR BUILD_DIR WORK CXX VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_and_consume.cmake: pass -D${var}=...")
  endif()
endforeach()
if(NOT WORK MATCHES "package-test")
  message(FATAL_ERROR "WORK (${WORK}) must be a package-test directory: it is deleted")
endif()

set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
unset(ENV{DESTDIR})

include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)

step("install into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

step("installed ptnsb --version" ${prefix}/bin/ptnsb --version)
if(NOT step_output MATCHES "^ptnsb ${VERSION}[ \n]")
  file(REMOVE_RECURSE ${WORK})
  message(FATAL_ERROR "installed ptnsb --version printed '${step_output}', not ptnsb ${VERSION}")
endif()

file(GLOB_RECURSE installed_modules ${prefix}/*/ptnsb_render.so)
if(installed_modules)
  step("installed ptnsb draws a frame with the installed render module (${installed_modules})"
    ${prefix}/bin/ptnsb run paper-corrected --frames --no-video --no-figures --no-trajectory
    --duration 0.01 -q --out ${WORK}/frames)
  if(NOT EXISTS ${WORK}/frames/frames/frame_000000.png)
    file(REMOVE_RECURSE ${WORK})
    message(FATAL_ERROR "the installed ptnsb --frames wrote no frames/frame_000000.png")
  endif()
endif()

step("configure the find_package consumer" ${CMAKE_COMMAND}
  -S ${SOURCE_DIR}/tests/package/consumer -B ${WORK}/consumer
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX}
  "-DCMAKE_CXX_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}"
  -DPTNSB_EXAMPLE=${SOURCE_DIR}/docs/examples/own_world.cpp)
if(NOT step_output MATCHES "ptnsb ${VERSION} from ${prefix}/")
  file(REMOVE_RECURSE ${WORK})
  message(FATAL_ERROR "the consumer did not find ptnsb ${VERSION} in ${prefix}:\n${step_output}")
endif()
step("build the find_package consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer -j2)
step("run own_world (find_package)" ${WORK}/consumer/own_world)
message(STATUS "  ${step_output}")
if(EXISTS ${WORK}/consumer/render_check)
  step("run render_check (ptnsb::render)" ${WORK}/consumer/render_check)
  message(STATUS "  ${step_output}")
endif()

find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} "")
file(GLOB_RECURSE pc_files ${prefix}/*/ptnsb.pc)
list(LENGTH pc_files pc_count)
if(NOT pc_count EQUAL 1)
  file(REMOVE_RECURSE ${WORK})
  message(FATAL_ERROR "expected one installed ptnsb.pc, found: ${pc_files}")
endif()
get_filename_component(pc_dir ${pc_files} DIRECTORY)
set(ENV{PKG_CONFIG_PATH} ${pc_dir})
step("pkg-config --cflags --libs ptnsb" ${PKG_CONFIG} --cflags --libs ptnsb)
string(STRIP "${step_output}" pc_flags)
message(STATUS "  ${pc_flags}")
file(REAL_PATH ${prefix}/include real_include)
if(NOT pc_flags MATCHES "-I${prefix}[^ ]*/include|-I${real_include}")
  file(REMOVE_RECURSE ${WORK})
  message(FATAL_ERROR "pkg-config's flags do not point into ${prefix}: ${pc_flags}")
endif()
separate_arguments(pc_args UNIX_COMMAND "${pc_flags}")
separate_arguments(flag_args UNIX_COMMAND "${FLAGS}")
step("compile own_world.cpp with pkg-config's flags" ${CXX} -std=c++20 -O1 ${flag_args}
  ${SOURCE_DIR}/docs/examples/own_world.cpp ${pc_args} -o ${WORK}/own_world_pkgconfig)
step("run own_world (pkg-config)" ${WORK}/own_world_pkgconfig)

file(REMOVE_RECURSE ${WORK})
string(TIMESTAMP now "%s")
math(EXPR elapsed "${now} - ${step_start}")
message(STATUS "[${elapsed} s] package: installed, found, built and ran; ${WORK} removed")
