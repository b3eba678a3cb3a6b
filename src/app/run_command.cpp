// `ptnsb run`: check, run, record; every output stays valid however the run ends.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace ptnsb::app {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

// The first SIGINT/SIGTERM asks the run to stop after its step; the handler then steps aside, so
// a second one terminates at once (for a step that never ends).
extern "C" void on_signal(int signal_number) {
  g_signal.store(signal_number);
  g_stop.store(true);
  std::signal(signal_number, SIG_DFL);
}

void print_findings(const std::vector<Finding>& findings) {
  for (const Finding& f : findings) {
    std::fprintf(stderr, "ptnsb: %s: %s\n", std::string(to_string(f.severity)).c_str(),
                 f.message.c_str());
  }
}

bool has(const std::vector<Finding>& findings, Severity severity) {
  for (const Finding& f : findings) {
    if (f.severity == severity) return true;
  }
  return false;
}

}  // namespace

int run(const RunCommand& c) {
  if (c.scene.scene.empty()) {
    std::fprintf(stderr,
                 "ptnsb: no scene given: running the built-in '%s' (Sec. IV of the paper with "
                 "gamma = 6); `ptnsb scene %s` prints it\n",
                 std::string(kDefaultScene).c_str(), std::string(kDefaultScene).c_str());
  }
  const Model model = load(c.scene);
  // Signals are caught from here on: one that arrives during the check stops before anything
  // is written.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const CheckReport report = check_scene(model);
  const std::vector<Finding>& findings = report.findings;
  print_findings(findings);
  if (has(findings, Severity::error)) {
    std::fprintf(stderr, "ptnsb: the scene has errors; nothing was run\n");
    return 2;
  }
  if (c.strict && has(findings, Severity::warning)) {
    std::fprintf(stderr,
                 "ptnsb: --strict: the scene violates the paper's assumptions; nothing was run\n");
    return 2;
  }

  if (g_stop.load()) {
    std::fprintf(stderr, "ptnsb: interrupted before the run; nothing was written\n");
    return 128 + g_signal.load();
  }

  const fs::path out = c.out.empty() ? fs::path("runs") / model.name : fs::path(c.out);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    std::fprintf(stderr, "ptnsb: --out %s exists and is not a directory\n", out.c_str());
    return 2;
  }
  if (fs::is_directory(out, ec) && !fs::is_empty(out, ec) && !c.force) {
    std::fprintf(stderr,
                 "ptnsb: output directory %s is not empty; pass --force to overwrite its files, or "
                 "choose another --out\n",
                 out.c_str());
    return 2;
  }
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "ptnsb: cannot create output directory %s: %s\n", out.c_str(),
                 ec.message().c_str());
    return 2;
  }

  MetricsMonitor metrics;
  TrajectoryRecorder trajectory(out / "trajectory.csv", c.every);
  ContactsRecorder contacts(out / "contacts.csv");
  ProgressMonitor progress;
  std::vector<Monitor*> monitors{&metrics, &trajectory, &contacts, &progress};

  std::fprintf(stderr, "ptnsb: running '%s': %d followers, dt = %g, %ld steps -> %s\n",
               model.name.c_str(), model.follower_count(), model.dt, model.step_count(),
               out.c_str());
  RunOptions options;
  options.stop_requested = &g_stop;
  RunEnd end = run_simulation(model, monitors, options);
  for (const std::string& error : {trajectory.error(), contacts.error()}) {
    if (!error.empty() && end.status == RunStatus::completed) {
      end.status = RunStatus::failed;
      end.reason = error;
    }
  }
  nlohmann::json summary = make_summary(model, metrics.metrics(), end, findings);
  summary["check"] = check_report_json(model, report);  // the numbers behind the findings
  try {
    write_summary(out / "summary.json", summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }

  const RunMetrics& m = metrics.metrics();
  std::fprintf(stderr, "ptnsb: %s after %ld steps in %.2f s%s%s\n",
               summary["status"].get<std::string>().c_str(), end.steps, end.wall_seconds,
               end.reason.empty() ? "" : ": ", end.reason.c_str());
  std::fprintf(stderr,
               "  contacts %ld, min distance %.4g (clearance %.4g), formation error at t0+3T %s, "
               "max after %s, max |u| %.4g\n",
               m.contacts, m.min_distance, m.min_clearance,
               summary["formation_error_at_prescribed_time"].dump().c_str(),
               summary["max_formation_error_after_prescribed_time"].dump().c_str(),
               m.max_input_norm);
  if (end.clipped_steps > 0) {
    std::fprintf(stderr,
                 "ptnsb: warning: in %ld steps a commanded move exceeded Box2D's 2 m per step "
                 "(largest %.3g m) and was clipped; reduce dt\n",
                 end.clipped_steps, end.max_step_displacement);
  }
  std::fprintf(stderr, "  outputs: %s/{trajectory.csv,contacts.csv,summary.json}\n", out.c_str());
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
