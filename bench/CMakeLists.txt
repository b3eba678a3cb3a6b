# Benchmarks. The renderer benchmark exists only when the render target does.
if(TARGET ptnsb_render)
  add_executable(ptnsb_render_bench render_bench.cpp)
  target_link_libraries(ptnsb_render_bench PRIVATE ptnsb_render ptnsb_warnings)
endif()
