// `ptnsb run`: check, run, record; every output stays valid however the run ends.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "commands.hpp"
#include "console.hpp"
#include "progress.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/runner/record.hpp"
#include "ptnsb/scene/scene.hpp"
#include "run_folder.hpp"
#include "workflow/run_folder.hpp"
#include "workflow/viewer.hpp"

namespace fs = std::filesystem;

namespace ptnsb::app {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

std::atomic<int> g_signal_count{0};

// A SIGINT/SIGTERM asks the run to stop after its step and close every output. A second one
// (a user pressing Ctrl-C twice, a terminal signalling the group) asks the same: the outputs are
// still written; only then does the handler step aside, so that a third terminates at once (for
// a step that never ends).
extern "C" void on_signal(int signal_number) {
  g_signal.store(signal_number);
  g_stop.store(true);
  if (g_signal_count.fetch_add(1) + 1 >= 2) std::signal(signal_number, SIG_DFL);
}

void print_findings(const std::vector<Finding>& findings) {
  for (const Finding& f : findings) {
    if (f.severity == Severity::note && quiet()) continue;
    std::fprintf(stderr, "ptnsb: %s: %s\n", std::string(to_string(f.severity)).c_str(),
                 f.message.c_str());
  }
}

// A summary number for the terminal: 4 significant digits and the unit, or why there is none.
std::string brief(const nlohmann::json& value, const char* unit) {
  if (!value.is_number()) return "(not reached)";
  char text[48];
  std::snprintf(text, sizeof text, "%.4g %s", value.get<double>(), unit);
  return text;
}

// Rows of trajectory.csv above which --every is chosen automatically (about 100 MB of CSV).
constexpr double kAutoTrajectoryRows = 1e6;

// The --every to record with; 0 records no trajectory. Says on stderr when it decimates by itself.
long trajectory_every(const Model& model, long requested, bool none) {
  if (none) return 0;
  if (requested > 0) return requested;
  const double rows =
      static_cast<double>(model.follower_count() + 1) * static_cast<double>(model.step_count() + 1);
  const auto every = static_cast<long>(std::ceil(rows / kAutoTrajectoryRows));
  if (every > 1) {
    info(
        "ptnsb: %d followers x %ld samples: trajectory.csv records one step in %ld "
        "(choose with --every K, or --no-trajectory)\n",
        model.follower_count(), model.step_count() + 1, every);
  }
  return std::max(1L, every);
}

// What the estimate needs of the planned outputs, and the flags that shrink them.
workflow::OutputPlan output_plan(const RunCommand& c, const workflow::RenderPlan& plan,
                                 long every) {
  workflow::OutputPlan o;
  o.every = every;
  o.figures = plan.figures;
  o.frames = plan.frame_count;
  o.video = plan.video;
  o.png = plan.frames;
  o.width = c.render.width;
  o.height = c.render.height;
  o.viewer = plan.viewer;
  if (plan.figures) o.shrink.emplace_back("--no-figures");
  if (plan.viewer) o.shrink.emplace_back("--no-viewer");
  if (plan.video) o.shrink.emplace_back("--no-video");
  if (plan.frames) o.shrink.emplace_back("no --frames");
  if (plan.video || plan.frames) o.shrink.emplace_back("a lower --fps, --width or --height");
  return o;
}

}  // namespace

int run(const RunCommand& c) {
  quiet_flag() = c.quiet;
  if (c.scene.scene.empty()) {
    info(
        "ptnsb: no scene given: running the built-in '%s' (Sec. IV of the paper with "
        "gamma = 6); `ptnsb scene %s` prints it\n",
        std::string(kDefaultScene).c_str(), std::string(kDefaultScene).c_str());
  }
  const Model model = load(c.scene);
  // Signals are caught from here on: one that arrives during the check stops before anything
  // is written.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The pipeline every run goes through (workflow/run_folder.hpp): the check gate, then, with the
  // outputs planned, the folder's rules, the estimate, the folder and scene.yaml.
  CheckReport report;
  workflow::RenderPlan plan;
  long every = 0;
  const fs::path out = c.out.empty() ? workflow::default_run_folder(model.name) : fs::path(c.out);
  std::optional<workflow::DirectoryLock> folder_lock;  // held until the run's files are closed
  try {
    report = workflow::check_gate(model, c.strict, {},
                                  [](const CheckReport& r) { print_findings(r.findings); });
    if (g_stop.load()) {
      std::fprintf(stderr, "ptnsb: interrupted before the run; nothing was written\n");
      return 128 + g_signal.load();
    }
    every = trajectory_every(model, c.every, c.no_trajectory);
    try {
      plan = workflow::plan_render(c.render, model, every > 0);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "ptnsb: %s; nothing was run\n", e.what());
      return 2;
    }
    for (const std::string& note : plan.notes) info("ptnsb: note: %s\n", note.c_str());
    workflow::RunFolderDef folder;
    folder.out = out;
    folder.force = c.force;
    folder.outputs = output_plan(c, plan, every);
    folder.scene_source = scene_argument(c.scene);
    folder.overrides = overrides(c.scene);
    folder.origin = "ptnsb run";
    folder_lock.emplace(workflow::prepare_run_folder(model, folder));
  } catch (const workflow::RunRefused& e) {
    if (e.refusal == workflow::Refusal::scene_errors) {
      std::fprintf(stderr, "ptnsb: the scene has errors; nothing was run\n");
    } else {
      std::fprintf(stderr, "ptnsb: %s\n", e.what());
    }
    return e.refusal == workflow::Refusal::cannot_write_scene ? 1 : 2;
  }

  // The recorders, the run and summary.json are the runner's (ptnsb/runner/record.hpp, shared
  // with the Python module); the progress line and the video frames are this program's.
  RecordOptions options;
  options.out = out;
  options.every = every;
  options.threads = c.threads;
  options.stop_requested = &g_stop;
  options.provenance = run_provenance(c);
  ProgressMonitor progress(c.quiet && c.progress == ProgressMode::automatic ? ProgressMode::never
                                                                            : c.progress);
  options.monitors.push_back(&progress);
  std::unique_ptr<Monitor> frames;
  try {
    workflow::RenderRequest request = c.render;
    request.title = run_label(c.scene, model);  // the overlay names the overrides, as the banner
    frames = workflow::make_frame_recorder(request, model, out, plan);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: cannot start the video/frame recorder: %s\n", e.what());
    return 1;
  }
  if (frames) options.monitors.push_back(frames.get());
  options.monitor_error = [&] { return workflow::frame_recorder_error(frames.get()); };

  info("ptnsb: running '%s': %d followers, dt = %g, %ld steps -> %s\n",
       run_label(c.scene, model).c_str(), model.follower_count(), model.dt, model.step_count(),
       out.c_str());
  RecordedRun recorded;
  try {
    recorded = record_run(model, report, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }
  RunEnd& end = recorded.end;
  nlohmann::json& summary = recorded.summary;

  const RunMetrics& m = recorded.metrics;
  info("ptnsb: %s after %ld steps in %.2f s%s%s\n", summary["status"].get<std::string>().c_str(),
       end.steps, end.wall_seconds, end.reason.empty() ? "" : ": ", end.reason.c_str());
  // The verdict first, then the paper's metrics (Theorem 1's errors, distances, inputs).
  info(
      "  %s; min distance %.4g m (clearance %.4g m), formation error at t0+3T %s, max after %s, "
      "final %.4g m, max |u| %.4g m/s\n",
      formation_verdict(m).c_str(), m.min_distance, m.min_clearance,
      brief(summary["formation_error_at_prescribed_time"], "m").c_str(),
      brief(summary["max_formation_error_after_prescribed_time"], "m").c_str(),
      m.max_formation_error_final, m.max_input_norm);
  if (end.clipped_steps > 0) {
    std::fprintf(stderr,
                 "ptnsb: warning: in %ld steps a commanded move exceeded Box2D's 2 m per step "
                 "(largest %.3g m) and was clipped; reduce dt\n",
                 end.clipped_steps, end.max_step_displacement);
  }
  if (end.clipped_turn_steps > 0) {
    std::fprintf(stderr,
                 "ptnsb: warning: in %ld steps a robot was asked to turn by more than Box2D's "
                 "quarter turn per step (largest %.3g rad) and the turn was clipped; use a longer "
                 "lookahead or a smaller dt (docs/robots.md)\n",
                 end.clipped_turn_steps, end.max_step_turn);
  }
  std::string written =
      every > 0 ? "scene.yaml, trajectory.csv, contacts.csv, followers.csv, summary.json"
                : "scene.yaml, contacts.csv, followers.csv, summary.json";
  if (plan.video) written += ", video.mp4";
  if (plan.frames) written += ", frames/";
  if (plan.figures && !recorded.trajectory_written) {
    std::fprintf(stderr, "ptnsb: no figures: trajectory.csv could not be written\n");
  } else if (plan.figures) {
    // After the summary: the figures read it, and a figure failure loses no other output.
    const std::string error = workflow::make_run_figures(out);
    if (error.empty()) {
      written += ", figures/";
    } else {
      std::fprintf(stderr, "ptnsb: %s\n", error.c_str());
      // The summary said "completed": say in it what failed, so scripts do not see success.
      if (end.status == RunStatus::completed) {
        end.status = RunStatus::failed;
        summary["status"] = "failed";
        summary["reason"] = error;
      }
      summary["figures_error"] = error;
      try {
        write_summary(out / "summary.json", summary);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "ptnsb: %s\n", e.what());
      }
    }
  }
  if (plan.viewer && recorded.trajectory_written) {
    // Last: the page shows the final summary. A failure loses no other output, and is said in
    // the summary as a figure failure is.
    try {
      const workflow::ViewerResult viewer = workflow::write_viewer(out, run_label(c.scene, model));
      written += ", viewer.html";
      if (viewer.frames < viewer.recorded_samples) {
        info("ptnsb: note: viewer.html keeps %ld of the %ld recorded samples (at most %.0f MB)\n",
             viewer.frames, viewer.recorded_samples, workflow::kMaxViewerBytes / 1e6);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ptnsb: %s\n", e.what());
      if (end.status == RunStatus::completed) {
        end.status = RunStatus::failed;
        summary["status"] = "failed";
        summary["reason"] = e.what();
      }
      summary["viewer_error"] = e.what();
      try {
        write_summary(out / "summary.json", summary);
      } catch (const std::exception& write_error) {
        std::fprintf(stderr, "ptnsb: %s\n", write_error.what());
      }
    }
  }
  info("  outputs in %s: %s\n", out.c_str(), written.c_str());
  if (c.fail_on_contact && m.contacts > 0 && end.status == RunStatus::completed) {
    std::fprintf(stderr, "ptnsb: --fail-on-contact: Box2D reported %ld contact(s)\n", m.contacts);
    return 1;
  }
  switch (end.status) {
    case RunStatus::completed:
      return 0;
    case RunStatus::failed:
      return 1;
    case RunStatus::interrupted:
      return 128 + g_signal.load();
  }
  return 1;
}

}  // namespace ptnsb::app
