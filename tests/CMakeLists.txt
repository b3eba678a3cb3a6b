find_package(GTest REQUIRED)
include(GoogleTest)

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
  obstacles_test.cpp
  ${PROJECT_SOURCE_DIR}/src/app/output_estimate.cpp)
target_link_libraries(ptnsb_tests PRIVATE ptnsb_core GTest::gtest_main ptnsb_warnings)
target_include_directories(ptnsb_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/app)  # output_estimate.hpp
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
add_executable(ptnsb_sim_tests stepper_test.cpp)
target_link_libraries(ptnsb_sim_tests PRIVATE ptnsb_sim ptnsb_scene ptnsb_checks GTest::gtest_main
  ptnsb_warnings)
target_compile_definitions(ptnsb_sim_tests PRIVATE PTNSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ptnsb_sim_tests DISCOVERY_TIMEOUT 60)

# The layering rule (tests/layering/check_layers.cmake): a wrong include fails this test.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)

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
  add_executable(ptnsb_render_loop_tests render_loop_test.cpp)
  target_link_libraries(ptnsb_render_loop_tests PRIVATE ptnsb_core ptnsb_render GTest::gtest_main
    ptnsb_warnings)
  target_compile_definitions(ptnsb_render_loop_tests PRIVATE
    PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  gtest_discover_tests(ptnsb_render_loop_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()

# Properties of the controller on random models and states (RapidCheck, its GoogleTest glue).
find_package(rapidcheck REQUIRED)
add_executable(ptnsb_property_tests property_test.cpp)
target_link_libraries(ptnsb_property_tests PRIVATE ptnsb_controller rapidcheck_gtest rapidcheck
  GTest::gtest_main ptnsb_warnings)
gtest_discover_tests(ptnsb_property_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The 10k swarm and the largest antipodal swaps at dt = 1e-4: label `long`, excluded from
# `ctest --preset release`; `ctest --preset long` runs them.
add_executable(ptnsb_long_tests scale_long_test.cpp crowds_long_test.cpp obstacles_long_test.cpp)
target_link_libraries(ptnsb_long_tests PRIVATE ptnsb_core GTest::gtest_main ptnsb_warnings)
target_compile_definitions(ptnsb_long_tests PRIVATE PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(ptnsb_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)
