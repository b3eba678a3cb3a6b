# Scaling benchmark (issue 4): a plain program that prints a table; not a test.
add_executable(ptnsb_scale_bench scale_bench.cpp)
target_link_libraries(ptnsb_scale_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_scale_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
