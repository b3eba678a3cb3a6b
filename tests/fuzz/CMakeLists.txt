# libFuzzer targets (clang only; the `fuzz` preset): the scene loader and check_model, the whole
# front end of `ptnsb run` (scene, --set overrides, check, a bounded closed loop on Box2D), and
# sweep files with `collect` over generated run folders.
add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE ptnsb_scene ptnsb_checks ptnsb_warnings)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(scene_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(run_fuzzer run_fuzzer.cpp)
target_link_libraries(run_fuzzer PRIVATE ptnsb_scene ptnsb_checks ptnsb_plant ptnsb_io ptnsb_warnings)
target_link_options(run_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(run_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(sweep_fuzzer sweep_fuzzer.cpp)
target_link_libraries(sweep_fuzzer PRIVATE ptnsb_workflow ptnsb_warnings)
target_include_directories(sweep_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src)  # workflow/ internals
target_link_options(sweep_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(sweep_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
