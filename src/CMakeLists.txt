# Libraries, one per layer (folder), each linking only the layers below it:
#   base <- geometry <- model <- safety <- controller <- sim <- {plant (the only one that sees
#   Box2D), checks}; model <- scene (yaml-cpp); checks <- io; {plant, io} <- runner;
#   {runner, scene} <- workflow; sim <- render (top-level render/); all <- app and the Python
#   module (python/).
# The direction is enforced by tests/layering/check_layers.cmake (the ctest `layering`), which
# fails on an include of a higher layer or of a third-party library outside its layer.

# The git commit is read at every build (cmake/git_commit.cmake), not only at configure time.
set(git_commit_cpp ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(ptnsb_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_commit_cpp}
    -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${git_commit_cpp}
  COMMENT "Reading the git commit" VERBATIM)

add_library(ptnsb_base STATIC base/atomic_file.cpp base/counter_random.cpp base/csv_reader.cpp base/file_name.cpp base/gnuplot_quote.cpp
  base/host.cpp base/number_format.cpp base/output_directory.cpp base/shell_quote.cpp base/suggest.cpp base/text_file.cpp
  base/thread_pool.cpp base/utf8.cpp base/version.cpp ${git_commit_cpp})
add_dependencies(ptnsb_base ptnsb_git_commit)
# Public headers: include/ptnsb/ (installed). Internal headers live next to their sources and are
# included as "<layer>/<file>.hpp" through the private include directory src/ (never installed).
target_include_directories(ptnsb_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ptnsb_base PUBLIC cxx_std_20)
target_include_directories(ptnsb_base SYSTEM PRIVATE ${PTNSB_RANDOM123_INCLUDE_DIR})
target_compile_definitions(ptnsb_base PRIVATE PTNSB_VERSION="${PROJECT_VERSION}")
target_link_libraries(ptnsb_base PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_geometry STATIC
  geometry/disc_overlap.cpp geometry/neighbour_grid.cpp geometry/obstacle.cpp
  geometry/way_planner.cpp)
target_link_libraries(ptnsb_geometry PUBLIC ptnsb_base Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_model STATIC
model/compile.cpp model/expression.cpp model/graph.cpp model/model.cpp model/moving_targets.cpp
  model/network.cpp model/parameter_table.cpp model/sensing.cpp model/actuation.cpp)
target_link_libraries(ptnsb_model PUBLIC ptnsb_geometry PRIVATE muparser::muparser
  $<BUILD_INTERFACE:ptnsb_warnings>)

# The sampled-data safety layer (docs/safety.md): its math, the safety stage the stepper runs after
# the nominal controller (with its own per-follower state), and the nearest-obstacle query; the
# controller's (6) uses that query and its `neighbours: all` the cone projection.
add_library(ptnsb_safety STATIC
  safety/nearest_obstacle.cpp safety/safe_commands.cpp safety/safe_velocity.cpp
  safety/safety_stage.cpp safety/wheel_limit.cpp safety/liveness_messages.cpp)
target_link_libraries(ptnsb_safety PUBLIC ptnsb_geometry ptnsb_model PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_controller STATIC
  controller/behaviours.cpp controller/controller.cpp controller/observer.cpp
  controller/nominal_controller.cpp controller/reference.cpp controller/scale.cpp
  controller/baseline.cpp controller/orca.cpp controller/cbf_qp.cpp controller/sparse_qp.cpp
  controller/wayfinding.cpp)
target_link_libraries(ptnsb_controller PUBLIC ptnsb_model ptnsb_safety Threads::Threads
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_sim STATIC sim/integrator_plant.cpp sim/network_stage.cpp
  sim/position_sensor.cpp sim/plant.cpp sim/simulation.cpp sim/stepper.cpp)
target_link_libraries(ptnsb_sim PUBLIC ptnsb_controller PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

# The shipped scenes: every scenes/*.yaml and scenes/liveness/*.yaml (the liveness benchmark's,
# docs/liveness.md) compiled into the scene library by the file's stem, so that a name
# (`ptnsb run doorway`, `ptnsb run u-trap`, ptnsb.load_scene("doorway")) works the same from the
# build tree, an install, a pip-installed module and a library user's program, with no file to
# find at run time. A new file in either folder is picked up at the next build (CONFIGURE_DEPENDS);
# two files of one stem are refused here.
file(GLOB scene_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.yaml
  ${PROJECT_SOURCE_DIR}/scenes/liveness/*.yaml)
set(PTNSB_EMBEDDED_SCENES "")
foreach(scene_file IN LISTS scene_files)
  get_filename_component(scene ${scene_file} NAME_WLE)
  if(DEFINED scene_file_of_${scene})
    message(FATAL_ERROR "two shipped scenes are called '${scene}': ${scene_file_of_${scene}} and "
      "${scene_file}; rename one (a shipped scene is found by its file's stem)")
  endif()
  file(RELATIVE_PATH scene_file_of_${scene} ${PROJECT_SOURCE_DIR}/scenes ${scene_file})
  list(APPEND PTNSB_EMBEDDED_SCENES ${scene})
endforeach()
list(SORT PTNSB_EMBEDDED_SCENES)  # by name: paper before paper-corrected
set(embedded_entries "")
foreach(scene IN LISTS PTNSB_EMBEDDED_SCENES)
  set(scene_file ${PROJECT_SOURCE_DIR}/scenes/${scene_file_of_${scene}})
  file(READ ${scene_file} scene_yaml)
  string(APPEND embedded_entries
    "    {\"${scene}\", R\"ptnsb_yaml(${scene_yaml})ptnsb_yaml\", \"${scene_file_of_${scene}}\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene_file})
endforeach()
# The data files shipped beside them (scenes/*.csv: a leader's recorded path), compiled in the
# same way, so that a shipped scene's `leader.path.file` is found wherever the scene is.
file(GLOB scene_data_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.csv)
list(SORT scene_data_files)
set(embedded_files "")
foreach(data_file IN LISTS scene_data_files)
  get_filename_component(data_name ${data_file} NAME)
  file(READ ${data_file} data_text)
  string(APPEND embedded_files "    {\"${data_name}\", R\"ptnsb_data(${data_text})ptnsb_data\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${data_file})
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp CONTENT
"// Generated by src/CMakeLists.txt from scenes/*.yaml. Do not edit.
#include \"ptnsb/scene/scene.hpp\"
namespace ptnsb {
std::span<const EmbeddedScene> embedded_scenes() {
  static constexpr EmbeddedScene kScenes[] = {
${embedded_entries}  };
  return kScenes;
}
std::span<const EmbeddedSceneFile> embedded_scene_files() {
  // One empty entry at the end, so that the array is never of size 0.
  static constexpr EmbeddedSceneFile kFiles[] = {
${embedded_files}    {\"\", \"\"}};
  return std::span<const EmbeddedSceneFile>(kFiles).first(std::size(kFiles) - 1);
}
}  // namespace ptnsb
" @ONLY)

add_library(ptnsb_scene STATIC scene/scene.cpp scene/procedural.cpp scene/sensing_reader.cpp scene/sweep.cpp
  scene/worlds.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp)
target_link_libraries(ptnsb_scene PUBLIC ptnsb_model PRIVATE yaml-cpp $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_checks STATIC checks/assumptions.cpp checks/leader_path.cpp
  checks/obstacle_checks.cpp checks/run_metrics.cpp checks/sensing_checks.cpp)
target_link_libraries(ptnsb_checks PUBLIC ptnsb_sim PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_plant STATIC
  plant/box2d_plant.cpp plant/box2d_simulation.cpp plant/box2d_timer.cpp plant/contact_listener.cpp
  plant/formation_plugin.cpp)
target_link_libraries(ptnsb_plant PUBLIC ptnsb_sim box2d::box2d PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

add_library(ptnsb_io STATIC io/check_report.cpp io/csv_recorder.cpp io/peak_memory.cpp
  io/summary.cpp)
target_link_libraries(ptnsb_io PUBLIC ptnsb_checks nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

# A recorded run (the recorders, the Box2D run, summary.json): what `ptnsb run` and the Python
# module's run() both call, so they write the same run folder.
add_library(ptnsb_runner STATIC runner/batch.cpp runner/record.cpp)
target_link_libraries(ptnsb_runner PUBLIC ptnsb_plant ptnsb_io
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)

# Run folders and sweeps: the pipeline before a run (the check gate, the output directory's rules
# and lock, the disk and memory estimate, scene.yaml), the sweep directory and its engines (child
# processes, GNU parallel, Slurm) and `collect`. What the program and the Python module share
# above a recorded run.
# The viewer's page (render/viewer/: the template and its code), embedded at build time.
set(viewer_sources ${PROJECT_SOURCE_DIR}/render/viewer/viewer.html.in
  ${PROJECT_SOURCE_DIR}/render/viewer/viewer.js)
set(embedded_viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_viewer.cpp)
add_custom_command(OUTPUT ${embedded_viewer_cpp}
  COMMAND ${CMAKE_COMMAND} -DHTML=${PROJECT_SOURCE_DIR}/render/viewer/viewer.html.in
    -DJS=${PROJECT_SOURCE_DIR}/render/viewer/viewer.js -DOUTPUT=${embedded_viewer_cpp}
    -P ${PROJECT_SOURCE_DIR}/render/viewer/embed_viewer.cmake
  DEPENDS ${viewer_sources} ${PROJECT_SOURCE_DIR}/render/viewer/embed_viewer.cmake
  COMMENT "Embedding the viewer's page" VERBATIM)
add_library(ptnsb_workflow STATIC workflow/batch_memory.cpp workflow/collect.cpp
  workflow/directory_lock.cpp workflow/output_estimate.cpp workflow/process.cpp workflow/render_plan.cpp workflow/run_folder.cpp
  workflow/sweep_directory.cpp workflow/sweep_engines.cpp workflow/folder_text.cpp
  workflow/render_folder.cpp workflow/viewer.cpp workflow/finish_run_folder.cpp
  workflow/batch_runs.cpp
  ${embedded_viewer_cpp})
target_link_libraries(ptnsb_workflow PUBLIC ptnsb_runner ptnsb_scene
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)
# The render plan (workflow/render_plan.cpp) uses the renderer's in-process parts only: the
# figures, the options' check, and the loader of the render module (render/CMakeLists.txt, which
# comes after this folder; the targets are resolved when the build is generated). Never OSMesa.
if(PTNSB_BUILD_RENDER AND PTNSB_BUILD_APP)
  target_link_libraries(ptnsb_workflow PRIVATE $<BUILD_INTERFACE:ptnsb_figures>
    $<BUILD_INTERFACE:ptnsb_render_loader>)
  # On the two files that read it only: the other files' compile lines stay those of a build
  # without the program (pip's, add_subdirectory's), so one ccache serves them all.
  set_property(SOURCE workflow/render_plan.cpp workflow/render_folder.cpp APPEND PROPERTY
    COMPILE_DEFINITIONS PTNSB_HAVE_RENDER=1)
endif()

# Everything but the renderer and the program: what tests and the plug-in example link.
add_library(ptnsb_core INTERFACE)
target_link_libraries(ptnsb_core INTERFACE ptnsb_base ptnsb_geometry ptnsb_model ptnsb_controller
  ptnsb_safety ptnsb_sim ptnsb_scene ptnsb_checks ptnsb_plant ptnsb_io ptnsb_runner ptnsb_workflow)

# The same names in-tree (add_subdirectory) as installed (find_package): ptnsb::ptnsb is
# ptnsb_core, ptnsb::<layer> each library.
set(PTNSB_LIBRARIES ptnsb_base ptnsb_geometry ptnsb_model ptnsb_safety ptnsb_controller ptnsb_sim
  ptnsb_scene ptnsb_checks ptnsb_plant ptnsb_io ptnsb_runner ptnsb_workflow PARENT_SCOPE)
foreach(layer base geometry model safety controller sim scene checks plant io runner workflow)
  target_include_directories(ptnsb_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(ptnsb_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(ptnsb::${layer} ALIAS ptnsb_${layer})
endforeach()
set_target_properties(ptnsb_core PROPERTIES EXPORT_NAME ptnsb)
add_library(ptnsb::ptnsb ALIAS ptnsb_core)
