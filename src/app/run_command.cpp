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
#include "run_provenance.hpp"
#include "workflow/finish_run_folder.hpp"
#include "workflow/run_folder.hpp"

namespace fs = std::filesystem;

namespace ptnsb::app {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

std::atomic<int> g_signal_count{0};

// A SIGINT/SIGTERM/SIGHUP asks the run to stop after its step and close every output. A second one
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

// The run's folder, ready to record into: the check gate, the render plan, the folder's rules,
// the estimate, the folder (locked) and scene.yaml. Returns an exit code when the run stops here.
struct PreparedRun {
  CheckReport report;
  workflow::RenderPlan plan;
  long every = 0;
  fs::path out;
  std::optional<workflow::DirectoryLock> folder_lock;  // held until the run's files are closed
};

std::optional<int> prepare(const RunCommand& c, const Model& model, PreparedRun& p) {
  p.out = c.out.empty() ? workflow::default_run_folder(model.name) : fs::path(c.out);
  try {
    p.report = workflow::check_gate(model, c.strict, {},
                                    [](const CheckReport& r) { print_findings(r.findings); });
    if (g_stop.load()) {
      std::fprintf(stderr, "ptnsb: interrupted before the run; nothing was written\n");
      return 128 + g_signal.load();
    }
    p.every = trajectory_every(model, c.every, c.no_trajectory);
    try {
      p.plan = workflow::plan_render(c.render, model, p.every > 0);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "ptnsb: %s; nothing was run\n", e.what());
      return 2;
    }
    for (const std::string& note : p.plan.notes) info("ptnsb: note: %s\n", note.c_str());
    workflow::RunFolderDef folder;
    folder.out = p.out;
    folder.force = c.force;
    folder.outputs = output_plan(c, p.plan, p.every);
    folder.scene_source = scene_argument(c.scene);
    folder.overrides = overrides(c.scene);
    folder.origin = "ptnsb run";
    p.folder_lock.emplace(workflow::prepare_run_folder(model, folder));
  } catch (const workflow::RunRefused& e) {
    if (e.refusal == workflow::Refusal::scene_errors) {
      std::fprintf(stderr, "ptnsb: the scene has errors; nothing was run\n");
    } else {
      std::fprintf(stderr, "ptnsb: %s\n", e.what());
    }
    return e.refusal == workflow::Refusal::cannot_write_scene ? 1 : 2;
  }
  return std::nullopt;
}

// The video/frame recorder, drawing beside the run; its video is finished by finish_run_folder
// while the figures are made. Throws when it cannot start.
std::unique_ptr<Monitor> start_frames(const RunCommand& c, const Model& model,
                                      const PreparedRun& p) {
  workflow::RenderRequest request = c.render;
  request.title = run_label(c.scene, model);  // the overlay names the overrides, as the banner
  request.finish_later = true;
  return workflow::make_frame_recorder(request, model, p.out, p.plan);
}

void print_result(const RecordedRun& recorded, const workflow::FinishResult& finished) {
  const RunEnd& end = recorded.end;
  const nlohmann::json& summary = recorded.summary;
  const RunMetrics& m = recorded.metrics;
  // The loop's time (wall_seconds), then what drawing added after it (render_seconds).
  char drawing[64] = "";
  if (finished.render_seconds >= 0.005) {
    std::snprintf(drawing, sizeof drawing, ", then %.2f s drawing", finished.render_seconds);
  }
  info("ptnsb: %s after %ld steps in %.2f s%s%s%s\n", summary["status"].get<std::string>().c_str(),
       end.steps, end.wall_seconds, drawing, end.reason.empty() ? "" : ": ", end.reason.c_str());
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
}

void print_outputs(const fs::path& out, const PreparedRun& p, const workflow::FinishResult& f) {
  std::string written =
      p.every > 0 ? "scene.yaml, trajectory.csv, contacts.csv, followers.csv, summary.json"
                  : "scene.yaml, contacts.csv, followers.csv, summary.json";
  std::error_code ec;
  // A leader that replays a recorded path: its copy, which scene.yaml names.
  if (fs::is_regular_file(out / "leader-path.csv", ec)) written += ", leader-path.csv";
  // A scene with a network: each link's counters (an earlier run's is removed by the run).
  if (fs::is_regular_file(out / "links.csv", ec)) written += ", links.csv";
  if (fs::is_regular_file(out / "received.csv", ec)) written += ", received.csv";
  if (fs::is_regular_file(out / "ways.csv", ec)) written += ", ways.csv";
  if (p.plan.video) written += ", video.mp4";
  if (p.plan.frames) written += ", frames/";
  for (const std::string& output : f.written) written += ", " + output;
  info("  outputs in %s: %s\n", out.c_str(), written.c_str());
}

int exit_code(const RunCommand& c, const RecordedRun& recorded) {
  const RunEnd& end = recorded.end;
  if (c.fail_on_contact && recorded.metrics.contacts > 0 && end.status == RunStatus::completed) {
    std::fprintf(stderr, "ptnsb: %s\n",
                 workflow::fail_on_contact_message(recorded.metrics.contacts).c_str());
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
  std::signal(SIGHUP, on_signal);  // a closed terminal or a dropped ssh session, as SIGTERM
  // The pipeline every run goes through (workflow/run_folder.hpp), then the recording, then
  // finish_run_folder (workflow/finish_run_folder.hpp), which Python's ptnsb.run() shares.
  PreparedRun prepared;
  if (const std::optional<int> stopped = prepare(c, model, prepared)) return *stopped;

  // The recorders, the run and summary.json are the runner's (ptnsb/runner/record.hpp, shared
  // with the Python module); the progress line and the video frames are this program's.
  RecordOptions options;
  options.out = prepared.out;
  options.every = prepared.every;
  options.threads = c.threads;
  options.stop_requested = &g_stop;
  options.provenance = run_provenance(c);
  ProgressMonitor progress(c.quiet && c.progress == ProgressMode::automatic ? ProgressMode::never
                                                                            : c.progress);
  options.monitors.push_back(&progress);
  std::unique_ptr<Monitor> frames;
  try {
    frames = start_frames(c, model, prepared);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: cannot start the video/frame recorder: %s\n", e.what());
    return 1;
  }
  if (frames) options.monitors.push_back(frames.get());
  options.monitor_error = [&] { return workflow::frame_recorder_error(frames.get()); };

  info("ptnsb: running '%s': %d followers, dt = %g, %ld steps -> %s\n",
       run_label(c.scene, model).c_str(), model.follower_count(), model.dt, model.step_count(),
       prepared.out.c_str());
  RecordedRun recorded;
  try {
    recorded = record_run(model, prepared.report, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }
  workflow::FinishDef finish;
  finish.out = prepared.out;
  finish.figures = prepared.plan.figures;
  finish.viewer = prepared.plan.viewer;
  finish.viewer_label = run_label(c.scene, model);
  finish.frames = frames.get();
  const workflow::FinishResult finished = workflow::finish_run_folder(finish, recorded);
  for (const std::string& error : finished.errors)
    std::fprintf(stderr, "ptnsb: %s\n", error.c_str());
  for (const std::string& note : finished.notes) info("ptnsb: note: %s\n", note.c_str());
  print_result(recorded, finished);
  print_outputs(prepared.out, prepared, finished);
  return exit_code(c, recorded);
}

}  // namespace ptnsb::app
