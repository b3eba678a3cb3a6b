find_package(GTest REQUIRED)
include(GoogleTest)

# The test programs held half of the build's compile time and none of its hot loops: the code
# under test is the libraries', compiled as the preset says (-O3 in release). So the test sources
# are compiled at -O1 (it comes after the configuration's -O3/-O2 on the command line, and the last
# -O wins), besides the unity batches every target has (top-level CMakeLists.txt).
add_compile_options(-O1)

add_executable(ptnsb_tests
  controller_test.cpp
  observer_test.cpp
  graph_test.cpp
  scene_test.cpp
  bad_scenes_test.cpp
  check_test.cpp
  faults_test.cpp
  closed_loop_test.cpp
  plugin_test.cpp
  scale_test.cpp
  bounds_test.cpp
  crowd_scenes_test.cpp
  crowds_test.cpp
  outputs_test.cpp
  sweep_test.cpp
  obstacles_test.cpp
  obstacle_check_grid_test.cpp
  baselines_test.cpp
  baseline_scenes_test.cpp
  suggest_test.cpp
  indexed_overrides_test.cpp
  shipped_scenes_test.cpp
  liveness_test.cpp
  wayfinding_test.cpp
  robots_test.cpp
  finish_run_folder_test.cpp
  trajectory_reader_test.cpp
  moving_targets_test.cpp
  counter_random_test.cpp
  network_test.cpp
  sensing_test.cpp
  imperfect_safety_test.cpp
  liveness_network_test.cpp)
target_link_libraries(ptnsb_tests PRIVATE ptnsb_core rapidcheck_gtest rapidcheck GTest::gtest_main
  ptnsb_warnings)
# GCC 12 warns maybe-uninitialized inside libstdc++'s std::regex (std::function in its NFA) when
# optimising with the sanitizers: a false positive in the library's code, not ours, which
# -Werror would turn into a failed build. Only the file that uses <regex> drops that warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(outputs_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# Internal headers: src/workflow/output_estimate.hpp, src/base/thread_pool.hpp.
target_include_directories(ptnsb_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(TARGET ptnsb_render)
  target_compile_definitions(ptnsb_tests PRIVATE PTNSB_HAVE_RENDER=1)
endif()
target_compile_definitions(ptnsb_tests PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  PTNSB_BINARY="$<TARGET_FILE:ptnsb>")
add_dependencies(ptnsb_tests ptnsb)
gtest_discover_tests(ptnsb_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
target_compile_definitions(ptnsb_tests PRIVATE PTNSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTNSB_HAVE_RENDER=$<BOOL:$<TARGET_EXISTS:ptnsb_render>>)

# The closed loop without Box2D: this executable does not link the plant.
add_executable(ptnsb_sim_tests stepper_test.cpp control_api_test.cpp)
target_link_libraries(ptnsb_sim_tests PRIVATE ptnsb_sim ptnsb_scene ptnsb_checks GTest::gtest_main
  ptnsb_warnings)
target_compile_definitions(ptnsb_sim_tests PRIVATE PTNSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ptnsb_sim_tests DISCOVERY_TIMEOUT 60)

# Many worlds in one process (ptnsb/runner/batch.hpp): its own small program, so that it builds
# without every other test.
add_executable(ptnsb_batch_tests batch_test.cpp box2d_timer_test.cpp)
target_link_libraries(ptnsb_batch_tests PRIVATE ptnsb_runner ptnsb_scene GTest::gtest_main
  ptnsb_warnings)
gtest_discover_tests(ptnsb_batch_tests DISCOVERY_TIMEOUT 60)

# The layering rule (tests/layering/check_layers.cmake): a wrong include fails this test.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)

# Box2D's step timers are ptnsb's (src/plant/box2d_timer.cpp) in the program and in the test
# programs that link the plant layer: libbox2d.so's calls to b2Timer bind to theirs
# (the Python module's: python/CMakeLists.txt, python.box2d_timers).
add_test(NAME box2d_timers.ptnsb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/box2d_timers.sh
  $<TARGET_FILE:ptnsb> $<TARGET_FILE:ptnsb> --version)
foreach(program ptnsb_tests ptnsb_batch_tests)
  add_test(NAME box2d_timers.${program} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/box2d_timers.sh
    $<TARGET_FILE:${program}> $<TARGET_FILE:${program}> --gtest_list_tests)
endforeach()

# `ptnsb --version`: exit 0 and the project's version.
add_test(NAME app.version COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:ptnsb>
  -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/app/version_check.cmake)

# The run folder against hostile scene names and a second run into the same --out.
add_test(NAME app.run_folder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/run_folder.sh $<TARGET_FILE:ptnsb>)
set_tests_properties(app.run_folder PROPERTIES TIMEOUT 300)
# A video run interrupted twice by group: needs the renderer (and ffmpeg, from .ci/setup).
if(TARGET ptnsb_render)
  add_test(NAME app.signals
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/signals.sh $<TARGET_FILE:ptnsb>)
  set_tests_properties(app.signals PROPERTIES TIMEOUT 300)
endif()

# The render module is loaded only to draw (tests/app/render_module_test.sh): nothing else loads
# it or OSMesa, and a missing, broken or foreign module is refused, only when frames are asked for.
if(TARGET ptnsb_render_module)
  set(fake_modules "")
  foreach(fake abi build no_entry)
    list(LENGTH fake_modules number)
    math(EXPR number "${number} + 1")
    add_library(ptnsb_fake_render_module_${fake} MODULE app/fake_render_module.cpp)
    target_compile_definitions(ptnsb_fake_render_module_${fake} PRIVATE FAKE_MODULE=${number})
    set_target_properties(ptnsb_fake_render_module_${fake} PROPERTIES CXX_VISIBILITY_PRESET hidden)
    list(APPEND fake_modules $<TARGET_FILE:ptnsb_fake_render_module_${fake}>)
  endforeach()
  set(python_extension "")
  if(PTNSB_BUILD_PYTHON)  # python/ comes after tests/: its target is not defined yet
    set(python_extension $<TARGET_FILE:ptnsb_python>)
  endif()
  add_test(NAME app.renderer_not_loaded COMMAND bash
    ${CMAKE_CURRENT_SOURCE_DIR}/app/render_module_test.sh not-loaded $<TARGET_FILE:ptnsb>
    $<TARGET_FILE:ptnsb_render_module> ${python_extension})
  add_test(NAME app.render_module_errors COMMAND bash
    ${CMAKE_CURRENT_SOURCE_DIR}/app/render_module_test.sh errors $<TARGET_FILE:ptnsb>
    $<TARGET_FILE:ptnsb_render_module> ${PTNSB_RENDER_MODULE_FROM_BINDIR} ${fake_modules})
  set_tests_properties(app.renderer_not_loaded app.render_module_errors PROPERTIES TIMEOUT 120)
endif()

# The installed package, used as a stranger would (tests/package/install_and_consume.cmake):
# install into a temporary prefix, find_package + own_world, every installed header alone, and
# pkg-config. The sanitizer builds pass their flags to the consumer, which links their
# instrumented static libraries. Then add_subdirectory with the program, tests and benchmarks
# defaulted off. Both work in build/*/package-test-*, removed before and after.
if(PTNSB_INSTALL)
  add_test(NAME package.install_and_consume COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-test-install -DCXX=${CMAKE_CXX_COMPILER}
    -DVERSION=${PROJECT_VERSION} "-DFLAGS=${PTNSB_SANITIZER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_consume.cmake)
  set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 600 LABELS package COST 1000)
endif()
# add_subdirectory builds its own copy of the sources with its own flags, the same in every preset:
# the release suite runs it, the sanitizer suites would only repeat it (3-4 minutes each).
if(NOT PTNSB_SANITIZE AND NOT PTNSB_SANITIZE_THREAD)
  # WORK beside the build directory, at its depth (tests/package/add_subdirectory.cmake says why).
  add_test(NAME package.add_subdirectory COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}-package-test-subdirectory
    -DCXX=${CMAKE_CXX_COMPILER} -DCCACHE=${PTNSB_CCACHE} -DCCACHE_BASEDIR=${PTNSB_CCACHE_BASEDIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/add_subdirectory.cmake)
  # Through ccache its objects are the release build's; without, it compiles the libraries
  # own_world needs once more: COST starts it first, beside the rest.
  set_tests_properties(package.add_subdirectory PROPERTIES TIMEOUT 600 LABELS package COST 2000)
endif()

# The safety layer's math on its own: fast, no scenes, no Box2D.
add_executable(ptnsb_safety_tests safety_test.cpp)
target_link_libraries(ptnsb_safety_tests PRIVATE ptnsb_safety GTest::gtest_main ptnsb_warnings)
gtest_discover_tests(ptnsb_safety_tests DISCOVERY_TIMEOUT 60)

# The README's plug-in example, built and run: it exits non-zero if the formation did not form.
add_executable(own_world_example ${PROJECT_SOURCE_DIR}/docs/examples/own_world.cpp)
target_link_libraries(own_world_example PRIVATE ptnsb_plant ptnsb_warnings)
add_test(NAME example.own_world COMMAND own_world_example)

if(TARGET ptnsb_render)
  add_subdirectory(render)
  # robot_frames_test.cpp decodes its frames with stb_image (render/render_test_support.hpp).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(STB_ROBOT_FRAMES REQUIRED IMPORTED_TARGET stb)
  add_executable(ptnsb_render_loop_tests render_loop_test.cpp robot_frames_test.cpp
    overlay_placement_test.cpp way_frames_test.cpp)
  target_link_libraries(ptnsb_render_loop_tests PRIVATE ptnsb_core ptnsb_render GTest::gtest_main
    PkgConfig::STB_ROBOT_FRAMES ptnsb_warnings)
  target_compile_definitions(ptnsb_render_loop_tests PRIVATE
    PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes" PTNSB_BINARY="$<TARGET_FILE:ptnsb>")
  add_dependencies(ptnsb_render_loop_tests ptnsb)
  gtest_discover_tests(ptnsb_render_loop_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()

# viewer.html in a real browser (tests/viewer/viewer_test.py; Debian's chromium, chromium-driver
# and python3-selenium from .ci/setup; it fails, never skips, without them): the drawn positions
# against trajectory.csv, the toggles, no console error. The release suite runs it; the sanitizer
# suites would only repeat it (the page does not depend on how ptnsb was built). The frame rate of
# 10 000 followers depends on the machine's load: label long, with its fps printed.
if(NOT PTNSB_SANITIZE AND NOT PTNSB_SANITIZE_THREAD)
  set(viewer_test ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.py)
  add_test(NAME viewer.browser COMMAND /usr/bin/python3 ${viewer_test} correctness
    $<TARGET_FILE:ptnsb> ${CMAKE_CURRENT_BINARY_DIR}/viewer-test)
  add_test(NAME viewer.frame_rate COMMAND /usr/bin/python3 ${viewer_test} frame-rate
    $<TARGET_FILE:ptnsb> ${CMAKE_CURRENT_BINARY_DIR}/viewer-frame-rate)
  set_tests_properties(viewer.browser PROPERTIES TIMEOUT 300 LABELS browser)
  set_tests_properties(viewer.frame_rate PROPERTIES TIMEOUT 600 LABELS "browser;long")
endif()

# Properties of the controller on random models and states (RapidCheck, its GoogleTest glue).
find_package(rapidcheck REQUIRED)
add_executable(ptnsb_property_tests property_test.cpp)
target_link_libraries(ptnsb_property_tests PRIVATE ptnsb_controller rapidcheck_gtest rapidcheck
  GTest::gtest_main ptnsb_warnings)
target_include_directories(ptnsb_property_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # thread_pool
gtest_discover_tests(ptnsb_property_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The 10k swarm and the largest antipodal swaps at dt = 1e-4: label `long`, excluded from
# `ctest --preset release`; `ctest --preset long` runs them.
if(PTNSB_BUILD_LONG_TESTS)
  add_executable(ptnsb_long_tests scale_long_test.cpp crowds_long_test.cpp obstacles_long_test.cpp
    baselines_long_test.cpp liveness_long_test.cpp)
  target_link_libraries(ptnsb_long_tests PRIVATE ptnsb_core GTest::gtest_main ptnsb_warnings)
  target_compile_definitions(ptnsb_long_tests PRIVATE PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  gtest_discover_tests(ptnsb_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)
endif()

# Sweeps (docs/sweeps.md) end to end through the ptnsb program: the serial engine with a failing
# run, SIGINT and resume; GNU parallel killed and resumed; a real Slurm cluster on localhost
# (munged, slurmctld, slurmd started and stopped by the script; it fails, never skips, when they
# cannot start).
add_test(NAME sweep.serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/serial_sweep.sh $<TARGET_FILE:ptnsb>)
add_test(NAME sweep.parallel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/parallel_sweep.sh $<TARGET_FILE:ptnsb>)
add_test(NAME sweep.untrusted
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/untrusted_sweep.sh $<TARGET_FILE:ptnsb>)
add_test(NAME sweep.plot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/plot_sweep.sh $<TARGET_FILE:ptnsb>)
# The batch engine (and parallel's --batch tasks) against the serial engine, resume, refusals,
# SIGINT.
add_test(NAME sweep.batch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/batch_sweep.sh $<TARGET_FILE:ptnsb>)
set_tests_properties(sweep.serial sweep.parallel sweep.untrusted sweep.plot sweep.batch PROPERTIES LABELS sweep
  TIMEOUT 300)
add_test(NAME slurm.sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep.sh $<TARGET_FILE:ptnsb>)
set_tests_properties(slurm.sweep PROPERTIES LABELS slurm TIMEOUT 600)

# Files from someone else (tests/hostile/): the hostile-name corpus through every writer of user
# text, and links planted in a run folder.
add_executable(ptnsb_untrusted_tests hostile/hostile_names_test.cpp
  hostile/planted_links_test.cpp hostile/corrupt_outputs_test.cpp
  hostile/crafted_run_folders_test.cpp)
target_link_libraries(ptnsb_untrusted_tests PRIVATE ptnsb_core nlohmann_json::nlohmann_json
  GTest::gtest_main ptnsb_warnings)
if(TARGET ptnsb_render)
  target_link_libraries(ptnsb_untrusted_tests PRIVATE ptnsb_render)
endif()
target_compile_definitions(ptnsb_untrusted_tests PRIVATE PTNSB_BINARY="$<TARGET_FILE:ptnsb>"
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  PTNSB_HAVE_RENDER=$<BOOL:$<TARGET_EXISTS:ptnsb_render>>)
add_dependencies(ptnsb_untrusted_tests ptnsb)
gtest_discover_tests(ptnsb_untrusted_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# Every table of measured numbers written by a script of docs/tables/ (docs/tables/doctable.py):
# the rows of seconds are run again and compared with the documents; the rest under `long`.
file(GLOB table_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/tables/*.py)
list(FILTER table_scripts EXCLUDE REGEX "doctable\\.py$")
foreach(script ${table_scripts})
  get_filename_component(table ${script} NAME_WE)
  add_test(NAME docs.tables.${table} COMMAND /usr/bin/python3 ${script} --check --rows cheap)
  add_test(NAME docs.tables.${table}.long COMMAND /usr/bin/python3 ${script} --check --rows all)
  set_tests_properties(docs.tables.${table} docs.tables.${table}.long PROPERTIES
    ENVIRONMENT PTNSB=$<TARGET_FILE:ptnsb> TIMEOUT 600)
  set_tests_properties(docs.tables.${table}.long PROPERTIES LABELS long TIMEOUT 3600)
endforeach()

# Two scripts that run the program with its renderer, gnuplot and ffmpeg for real:
# docs/tutorial.md runs as written and prints what it shows (tests/docs/tutorial_runs_as_written.py:
# its scene, checks, error message, run, jq and head blocks, wall times aside); a link planted at
# every name any command writes in a folder (the names recorded with strace from the commands
# themselves, tests/hostile/planted_links_every_name.py) is never written through.
if(TARGET ptnsb_render)
  add_test(NAME docs.tutorial COMMAND /usr/bin/python3
    ${CMAKE_CURRENT_SOURCE_DIR}/docs/tutorial_runs_as_written.py $<TARGET_FILE_DIR:ptnsb>
    ${CMAKE_CURRENT_BINARY_DIR}/tutorial_runs_as_written)
  add_test(NAME hostile.planted_links_every_name COMMAND /usr/bin/python3
    ${CMAKE_CURRENT_SOURCE_DIR}/hostile/planted_links_every_name.py $<TARGET_FILE:ptnsb>
    ${CMAKE_CURRENT_BINARY_DIR}/planted_links_every_name)
  set_tests_properties(docs.tutorial hostile.planted_links_every_name PROPERTIES TIMEOUT 600)
endif()
