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
target_include_directories(ptnsb_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ptnsb_render
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::OSMESA PkgConfig::STB ZLIB::ZLIB ptnsb_warnings)
target_link_libraries(ptnsb_render PUBLIC ptnsb_sim)
