# Renderer and figure tests: synthetic models and snapshots, no Box2D.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB_TESTS REQUIRED IMPORTED_TARGET stb)

add_executable(ptnsb_render_tests
  camera_test.cpp
  frame_pixels_test.cpp
  png_sequence_test.cpp
  video_test.cpp
  figures_test.cpp
  options_test.cpp
  overlay_test.cpp
  readable_frames_test.cpp
)
target_link_libraries(ptnsb_render_tests PRIVATE ptnsb_render GTest::gtest GTest::gtest_main
  PkgConfig::STB_TESTS nlohmann_json::nlohmann_json ptnsb_warnings)
# overlay_test.cpp tests an internal header of render/.
target_include_directories(ptnsb_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render)
gtest_discover_tests(ptnsb_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
