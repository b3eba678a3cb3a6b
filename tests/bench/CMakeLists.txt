# Benchmarks. The renderer benchmark exists only when the render target does.
if(TARGET ptnsb_render)
  add_executable(ptnsb_render_bench render_bench.cpp)
  target_link_libraries(ptnsb_render_bench PRIVATE ptnsb_render ptnsb_warnings)
endif()

# Scaling benchmark: a plain program that prints a table; not a test.
add_executable(ptnsb_scale_bench scale_bench.cpp)
target_link_libraries(ptnsb_scale_bench PRIVATE ptnsb_core ptnsb_warnings)
target_include_directories(ptnsb_scale_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # thread_pool
target_compile_definitions(ptnsb_scale_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Safety-layer benchmark: the loop with the layer off and on, side by side (docs/benchmarks.md).
add_executable(ptnsb_safety_bench safety_bench.cpp)
target_link_libraries(ptnsb_safety_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_safety_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Obstacle benchmark: the loop with 0, 100 and 10k obstacles, side by side (docs/obstacles.md).
add_executable(ptnsb_obstacle_bench obstacle_bench.cpp)
target_link_libraries(ptnsb_obstacle_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_obstacle_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Way-finding benchmark: the loop with the way-finding layer on and off (docs/obstacles.md).
add_executable(ptnsb_wayfinding_bench wayfinding_bench.cpp)
target_link_libraries(ptnsb_wayfinding_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_wayfinding_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Check benchmark: `ptnsb check` (compile and check_scene) with 1e3 to 1e6 generated pillars
# (docs/obstacles.md).
add_executable(ptnsb_check_bench check_bench.cpp)
target_link_libraries(ptnsb_check_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_check_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Solver benchmark: one solve_safe_velocity() per case, kept, moved or infeasible (docs/safety.md,
# "Cost").
add_executable(ptnsb_solver_bench solver_bench.cpp)
target_link_libraries(ptnsb_solver_bench PRIVATE ptnsb_core ptnsb_warnings)

# Imperfections benchmark: the loop with every imperfection off and on (network, sensing,
# actuation)
# (docs/imperfect-information.md).
add_executable(ptnsb_network_bench network_bench.cpp)
target_link_libraries(ptnsb_network_bench PRIVATE ptnsb_core ptnsb_warnings)
target_include_directories(ptnsb_network_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the estimate
target_compile_definitions(ptnsb_network_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# Many worlds in one process: a Batch's env steps per second at 1 to 1024 worlds, 1 and 2 threads,
# both plants (docs/benchmarks.md, "Many worlds in one process").
add_executable(ptnsb_batch_bench batch_bench.cpp)
target_link_libraries(ptnsb_batch_bench PRIVATE ptnsb_core ptnsb_warnings)
target_compile_definitions(ptnsb_batch_bench PRIVATE
  PTNSB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
