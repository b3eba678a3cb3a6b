add_executable(ptnsb main.cpp run_command.cpp check_command.cpp scene_command.cpp
  scene_options.cpp figures_command.cpp render_command.cpp run_provenance.cpp command_line.cpp)
target_link_libraries(ptnsb PRIVATE ptnsb_core CLI11::CLI11 ptnsb_warnings)
target_include_directories(ptnsb PRIVATE ${PROJECT_SOURCE_DIR}/src)  # base/thread_pool.hpp, workflow/
# Never ptnsb_render itself: the program must not link OSMesa. Figures and the render options are
# in-process (ptnsb_figures, through the workflow layer's render plan); frames go through the
# module ptnsb_render.so, loaded on first use (render/render_loader.hpp), and built whenever the
# program is, so the two always match.
if(TARGET ptnsb_render)
  add_dependencies(ptnsb ptnsb_render_module)
endif()
set_target_properties(ptnsb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
