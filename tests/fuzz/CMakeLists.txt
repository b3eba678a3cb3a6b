# libFuzzer target for the scene loader and check_model (clang only; the `fuzz` preset).
add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE ptnsb_scene ptnsb_checks ptnsb_warnings)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(scene_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
