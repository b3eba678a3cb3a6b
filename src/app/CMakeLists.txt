add_executable(ptnsb main.cpp run_command.cpp check_command.cpp scene_command.cpp
  scene_options.cpp figures_command.cpp render_outputs.cpp run_folder.cpp command_line.cpp)
target_link_libraries(ptnsb PRIVATE ptnsb_core CLI11::CLI11 ptnsb_warnings)
target_include_directories(ptnsb PRIVATE ${PROJECT_SOURCE_DIR}/src)  # controller/thread_pool.hpp
if(TARGET ptnsb_render)
  target_link_libraries(ptnsb PRIVATE ptnsb_render)
  target_compile_definitions(ptnsb PRIVATE PTNSB_HAVE_RENDER=1)
endif()
set_target_properties(ptnsb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
