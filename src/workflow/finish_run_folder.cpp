#include "workflow/finish_run_folder.hpp"

#include <chrono>
#include <exception>
#include <future>

#include "ptnsb/io/summary.hpp"
#include "workflow/render_plan.hpp"
#include "workflow/viewer.hpp"

namespace ptnsb::workflow {
namespace {

// summary.json again, after an amendment; a failure to write it is one more error.
void rewrite_summary(const FinishDef& def, const RecordedRun& recorded, FinishResult& result) {
  try {
    write_summary(def.out / "summary.json", recorded.summary);
  } catch (const std::exception& e) {
    result.errors.emplace_back(e.what());
  }
}

// The figures on a thread of their own: gnuplot runs while the video is finished.
std::future<std::string> start_figures(const FinishDef& def, const RecordedRun& recorded,
                                       FinishResult& result) {
  if (!def.figures) return {};
  if (!recorded.trajectory_written) {
    result.errors.emplace_back("no figures: trajectory.csv could not be written");
    return {};
  }
  return std::async(std::launch::async, [out = def.out] { return make_run_figures(out); });
}

// The video's last frames and its end; an error that came only now fails the run as one during
// it did (record_run's monitor_error).
bool finish_video(const FinishDef& def, RecordedRun& recorded) {
  if (def.frames == nullptr) return false;
  const std::string error = finish_frame_recorder(def.frames);
  if (error.empty() || recorded.end.status != RunStatus::completed) return false;
  fail_recorded_run(recorded, error, "");
  return true;
}

bool collect_figures(std::future<std::string>& figures, RecordedRun& recorded,
                     FinishResult& result) {
  if (!figures.valid()) return false;
  const std::string error = figures.get();
  if (error.empty()) {
    result.written.emplace_back("figures/");
    return false;
  }
  result.errors.push_back(error);
  fail_recorded_run(recorded, error, "figures_error");
  return true;
}

bool make_viewer(const FinishDef& def, RecordedRun& recorded, FinishResult& result) {
  if (!def.viewer || !recorded.trajectory_written) return false;
  try {
    const ViewerResult viewer = write_viewer(def.out, def.viewer_label);
    result.written.emplace_back("viewer.html");
    if (viewer.frames < viewer.recorded_samples) {
      result.notes.push_back("viewer.html keeps " + std::to_string(viewer.frames) + " of the " +
                             std::to_string(viewer.recorded_samples) +
                             " recorded samples (at most " +
                             std::to_string(static_cast<long>(kMaxViewerBytes / 1e6)) + " MB)");
    }
    return false;
  } catch (const std::exception& e) {
    result.errors.emplace_back(e.what());
    fail_recorded_run(recorded, e.what(), "viewer_error");
    return true;
  }
}

}  // namespace

void fail_recorded_run(RecordedRun& recorded, const std::string& error, const std::string& key) {
  // The summary said "completed": say in it what failed, so scripts do not see success.
  if (recorded.end.status == RunStatus::completed) {
    recorded.end.status = RunStatus::failed;
    recorded.end.reason = error;
    recorded.summary["status"] = std::string(to_string(RunStatus::failed));
    recorded.summary["reason"] = error;
  }
  if (!key.empty()) recorded.summary[key] = error;
}

FinishResult finish_run_folder(const FinishDef& def, RecordedRun& recorded) {
  const auto start = std::chrono::steady_clock::now();
  FinishResult result;
  // Nothing to draw: summary.json stays as record_run() wrote it (render_seconds 0).
  if (def.frames == nullptr && !(def.figures || (def.viewer && recorded.trajectory_written))) {
    return result;
  }
  std::future<std::string> figures = start_figures(def, recorded, result);
  bool amended = finish_video(def, recorded);
  amended = collect_figures(figures, recorded, result) || amended;
  // The page embeds summary.json: it is written first when the video or the figures failed.
  if (amended && def.viewer) rewrite_summary(def, recorded, result);
  make_viewer(def, recorded, result);
  result.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorded.summary["render_seconds"] = result.render_seconds;
  rewrite_summary(def, recorded, result);
  return result;
}

}  // namespace ptnsb::workflow
