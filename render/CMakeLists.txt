# The renderer, in three parts, so that only drawing loads OpenGL (OSMesa, and with it LLVM: about
# 60 ms and 50 MB per process):
#   ptnsb_figures        no OpenGL: the gnuplot figures, the render options and their check, the
#                        frame schedule, finding and running ffmpeg/gnuplot. The program links it.
#   ptnsb_render         the OSMesa frames, PNG/MP4 sinks and the FrameRecorder (ptnsb::render,
#                        installed; the renderer tests link it directly).
#   ptnsb_render_module  ptnsb_render.so: ptnsb_render behind one C entry point
#                        (render_module.hpp), which the program dlopens the first time a frame is
#                        asked for (ptnsb_render_loader, render_loader.hpp).
# Depends on the model and the snapshot (sim/) only: never on Box2D (the plant).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(ZLIB REQUIRED)

add_library(ptnsb_figures STATIC
  external_program.cpp
  figures.cpp
  frame_schedule.cpp
  render_options.cpp
  trajectory_table.cpp
)
# Public headers in include/ptnsb/render/ (installed); internal ones (the frame writer's worker, the
# text overlay, the module's interface and loader) here, next to their sources.
target_include_directories(ptnsb_figures PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ptnsb_figures PUBLIC ptnsb_model Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:ptnsb_warnings>)
set_target_properties(ptnsb_figures PROPERTIES EXPORT_NAME figures)
add_library(ptnsb::figures ALIAS ptnsb_figures)

# GCC takes a type of an anonymous namespace in a source included by a unity file for one of a
# header, and warns (-Wsubobject-linkage) when a class of the renderer holds it: compiled alone.
set_source_files_properties(async_frame_writer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(ptnsb_render STATIC
  camera.cpp
  frame_geometry.cpp
  text_overlay.cpp
  offscreen_context.cpp
  png_sequence_writer.cpp
  video_encoder.cpp
  async_frame_writer.cpp
  frame_recorder.cpp
)
# stb is header-only and used in the sources alone: not a dependency of an installed ptnsb_render.
target_link_libraries(ptnsb_render
  PUBLIC ptnsb_figures ptnsb_sim Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::OSMESA $<BUILD_INTERFACE:PkgConfig::STB> ZLIB::ZLIB
    $<BUILD_INTERFACE:ptnsb_warnings>)
set_target_properties(ptnsb_render PROPERTIES EXPORT_NAME render)
add_library(ptnsb::render ALIAS ptnsb_render)

# The module and its loader serve the program (and the Python module): built with it only.
if(PTNSB_BUILD_APP)
  # ptnsb_render.so (no "lib": it is loaded by path, never linked). Only the entry point is
  # exported: the module's copies of the ptnsb libraries are hidden (--exclude-libs), so they
  # never interpose on the program's, nor the program's on them.
  add_library(ptnsb_render_module MODULE render_module.cpp)
  target_link_libraries(ptnsb_render_module PRIVATE ptnsb_render ptnsb_warnings)
  target_link_options(ptnsb_render_module PRIVATE -Wl,--exclude-libs,ALL)
  set_target_properties(ptnsb_render_module PROPERTIES OUTPUT_NAME ptnsb_render PREFIX ""
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})  # beside the ptnsb program

  # The loader: dlopen, the search beside the program and in its install prefix, the build check.
  # Internal: included as "render/render_loader.hpp".
  file(RELATIVE_PATH module_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
    ${CMAKE_INSTALL_FULL_LIBDIR}/ptnsb)
  set(PTNSB_RENDER_MODULE_FROM_BINDIR ${module_from_bindir} PARENT_SCOPE)  # for tests/app
  add_library(ptnsb_render_loader STATIC render_loader.cpp)
  target_link_libraries(ptnsb_render_loader PUBLIC ptnsb_sim PRIVATE ${CMAKE_DL_LIBS}
    ptnsb_warnings)
  target_include_directories(ptnsb_render_loader PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(ptnsb_render_loader PRIVATE
    PTNSB_RENDER_MODULE_FROM_BINDIR="${module_from_bindir}")
endif()
