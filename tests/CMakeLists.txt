find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ptnsb_tests
  controller_test.cpp
  observer_test.cpp
  graph_test.cpp
  scene_test.cpp
  closed_loop_test.cpp
  plugin_test.cpp)
target_link_libraries(ptnsb_tests PRIVATE ptnsb_core GTest::gtest_main ptnsb_warnings)
target_compile_definitions(ptnsb_tests PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  PTNSB_BINARY="$<TARGET_FILE:ptnsb>")
add_dependencies(ptnsb_tests ptnsb)
gtest_discover_tests(ptnsb_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
