#pragma once
/// Loading the render module (render_module.hpp) the first time a frame is asked for, and its
/// frame recorder as a Monitor. Needs no OpenGL: the program and the Python module link this, and
/// load OSMesa only through the module.
#include <filesystem>
#include <string>
#include <vector>

#include "render_module.hpp"

namespace ptnsb::render {

/// Where the module is looked for, in order: beside the program (/proc/self/exe; the build tree
/// puts ptnsb_render.so next to ptnsb), then in the install prefix relative to the program
/// (<bin>/../<libdir>/ptnsb/, as `cmake --install` lays it out); then the same two places around
/// the shared object this loader is linked into, when that is not the program.
std::vector<std::filesystem::path> render_module_candidates();

/// The module's table, loaded on the first call (thread-safe; never unloaded). Throws RenderError
/// naming every path tried and dlerror(), or the two builds when the module is of another build
/// than the program; every later call throws the same error.
const RenderModuleV1& load_render_module();

/// The render module's FrameRecorder (ptnsb/render/frame_recorder.hpp) as a Monitor: every call
/// goes to the module's recorder.
class ModuleFrameRecorder final : public Monitor {
 public:
  /// Loads the module if needed and starts its recorder; throws RenderError (module not found,
  /// bad options, no OpenGL context, ffmpeg cannot start).
  ModuleFrameRecorder(const Model& model, const RenderOptions& options);
  ~ModuleFrameRecorder() override;
  ModuleFrameRecorder(const ModuleFrameRecorder&) = delete;
  ModuleFrameRecorder& operator=(const ModuleFrameRecorder&) = delete;

  std::string on_step(const Snapshot& snapshot) override;
  void on_end(const Snapshot& final_snapshot, const RunEnd& end) override;
  /// The recorder's first error ("" if none); final after finish().
  std::string error() const;
  /// Waits for the queued frames and the video (FrameRecorder::finish); returns error().
  std::string finish();

 private:
  const RenderModuleV1* module_;
  Monitor* recorder_ = nullptr;
};

}  // namespace ptnsb::render
