#pragma once
/// `ptnsb render DIR`: the video, frames, figures and viewer of an existing run folder, drawn from
/// its files alone (scene.yaml, trajectory.csv, contacts.csv, summary.json), so that a run made
/// without them (`ptnsb run --no-video`, Python's `ptnsb.run(out=...)`) gets them later without
/// running again. What is there is never corrupted: each output is written beside its target and
/// renamed over it (base/atomic_file.hpp), under the folder's lock (no run writes meanwhile).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "workflow/render_plan.hpp"

namespace ptnsb::workflow {

/// What to draw. The request's video/figures/viewer Outputs and frames are ignored: the four
/// flags below say it.
struct RenderFolderDef {
  std::filesystem::path dir;
  bool video = false, frames = false, figures = false, viewer = false;
  RenderRequest render;  ///< fps, width, height, camera of the video and frames
};

/// Why nothing (bad_input: nothing was written) or not everything (failed) was drawn.
class RenderFolderError : public std::runtime_error {
 public:
  RenderFolderError(bool input_was_bad, const std::string& message)
      : std::runtime_error(message), bad_input(input_was_bad) {}
  bool bad_input;
};

/// Draws what `def` asks for; returns the outputs written ("video.mp4", "figures/", ...). Throws
/// RenderFolderError: bad_input when DIR is no run folder, misses a file an output needs (naming
/// it and what is expected), another run holds it, or the outputs would not fit on its disk;
/// failed when drawing failed (the outputs already there stay as they were).
std::vector<std::string> render_run_folder(const RenderFolderDef& def);

}  // namespace ptnsb::workflow
