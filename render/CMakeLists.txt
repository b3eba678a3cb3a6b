# ptnsb_render: OSMesa (llvmpipe) off-screen frames, PNG/MP4 sinks and gnuplot figures.
# Depends on the model and the snapshot (sim/) only: never on Box2D (the plant).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(ZLIB REQUIRED)

add_library(ptnsb_render STATIC
  camera.cpp
  frame_geometry.cpp
  text_overlay.cpp
  offscreen_context.cpp
  png_sequence_writer.cpp
  video_encoder.cpp
  external_program.cpp
  async_frame_writer.cpp
  frame_recorder.cpp
  render_options.cpp
  trajectory_table.cpp
  figures.cpp
)
# Public headers in include/ptnsb/render/ (installed); internal ones (the frame writer's worker, the
# text overlay) here, next to their sources, included by file name.
target_include_directories(ptnsb_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# stb is header-only and used in the sources alone: not a dependency of an installed ptnsb_render.
target_link_libraries(ptnsb_render
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::OSMESA $<BUILD_INTERFACE:PkgConfig::STB> ZLIB::ZLIB
    $<BUILD_INTERFACE:ptnsb_warnings>)
target_link_libraries(ptnsb_render PUBLIC ptnsb_sim)
set_target_properties(ptnsb_render PROPERTIES EXPORT_NAME render)
add_library(ptnsb::render ALIAS ptnsb_render)
