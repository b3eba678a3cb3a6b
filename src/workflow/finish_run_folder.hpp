#pragma once
/// The end of every run pipeline (`ptnsb run` and Python's `ptnsb.run(out=...)`): what is drawn
/// after a run's files are written (the video's last frames, the figures, viewer.html), and what
/// it adds to summary.json (a failure, `render_seconds`). One function, so that the program and the
/// module write the same folder and fail in the same way.
#include <filesystem>
#include <string>
#include <vector>

#include "ptnsb/runner/record.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb::workflow {

/// What to finish in a run folder that record_run() has written.
struct FinishDef {
  std::filesystem::path out;  ///< the run folder
  bool figures = false;       ///< figures/ (RenderPlan::figures; needs trajectory.csv)
  bool viewer = false;        ///< viewer.html (RenderPlan::viewer; needs trajectory.csv)
  std::string viewer_label;   ///< the run's name in the page ("": summary.json's scene_label)
  /// The video/frame recorder of the run (make_frame_recorder with finish_later), or nullptr: its
  /// last frames are drawn and the video finalized while the figures are made.
  Monitor* frames = nullptr;
};

/// What finishing did, for the caller's messages.
struct FinishResult {
  std::vector<std::string> written;  ///< outputs made: "figures/", "viewer.html"
  std::vector<std::string> errors;   ///< what failed, one message each, in order
  std::vector<std::string> notes;    ///< what the caller may say (the viewer's decimation)
  double render_seconds = 0;         ///< wall seconds this took: what drawing adds to the run
};

/// Marks `recorded` failed by `error` (status and reason, unless it had already stopped otherwise)
/// and, with a non-empty `key`, records the error under it in the summary (figures_error,
/// viewer_error). Does not write summary.json.
void fail_recorded_run(RecordedRun& recorded, const std::string& error, const std::string& key);

/// Waits for `def.frames` (the video), makes the figures meanwhile, then viewer.html (last: the
/// page shows the final summary). A failure of any of them loses no other output: it fails the
/// run in `recorded` (fail_recorded_run) and in summary.json, which is written again with
/// `render_seconds`. Never throws for a failed output; errors are returned.
FinishResult finish_run_folder(const FinishDef& def, RecordedRun& recorded);

}  // namespace ptnsb::workflow
