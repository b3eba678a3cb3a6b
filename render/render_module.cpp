// The render module's entry point (render_module.hpp): built only into the MODULE library
// ptnsb_render.so, which links the whole OSMesa renderer (ptnsb_render). Every other symbol of the
// module is hidden (-fvisibility=hidden, --exclude-libs,ALL), so its copies of the ptnsb
// libraries never interpose on the program's.
#include "render_module.hpp"

#include <exception>

#include "ptnsb/render/frame_recorder.hpp"

namespace ptnsb::render {
namespace {

Monitor* create_frame_recorder(const Model& model, const RenderOptions& options,
                               std::string* error) noexcept {
  try {
    return new FrameRecorder(model, options);
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "render: the frame recorder failed to start (unknown exception)";
  }
  return nullptr;
}

void destroy_frame_recorder(Monitor* recorder) noexcept {
  delete recorder;
}

void frame_recorder_error(const Monitor* recorder, std::string* error) noexcept {
  try {
    *error = static_cast<const FrameRecorder*>(recorder)->error();
  } catch (const std::exception& e) {
    *error = e.what();
  }
}

void finish_frame_recorder(Monitor* recorder, std::string* error) noexcept {
  try {
    *error = static_cast<FrameRecorder*>(recorder)->finish();
  } catch (const std::exception& e) {
    *error = e.what();
  }
}

}  // namespace
}  // namespace ptnsb::render

extern "C" __attribute__((visibility("default"))) const ptnsb::render::RenderModuleV1*
ptnsb_render_module_v1() {
  static const std::string build = ptnsb::render::render_module_build();
  static const ptnsb::render::RenderModuleV1 table = [] {
    ptnsb::render::RenderModuleV1 t;
    t.build = build.c_str();
    t.create_frame_recorder = &ptnsb::render::create_frame_recorder;
    t.destroy_frame_recorder = &ptnsb::render::destroy_frame_recorder;
    t.frame_recorder_error = &ptnsb::render::frame_recorder_error;
    t.finish_frame_recorder = &ptnsb::render::finish_frame_recorder;
    return t;
  }();
  return &table;
}
