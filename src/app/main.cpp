// ptnsb: run, check and inspect prescribed-time NSB formation scenes.
//
// Exit status: 0 success; 1 the run failed (non-finite value, I/O error); 2 bad input (scene,
// options, output directory), nothing written; 130/143 interrupted by SIGINT/SIGTERM (outputs
// closed and valid).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <vector>

#include "progress.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int signal_number) {
  g_signal.store(signal_number);
  g_stop.store(true);
}

struct SceneOptions {
  std::string scene;
  std::vector<std::string> sets;
  double dt = 0, duration = 0;
};

void add_scene_options(CLI::App* command, SceneOptions& o, bool scene_optional) {
  auto* scene = command->add_option(
      "scene", o.scene,
      "scene file, or a built-in scene name (paper, paper-corrected)" +
          std::string(scene_optional ? "; default: the built-in paper-corrected" : ""));
  if (!scene_optional) scene->required();
  command->add_option("--set", o.sets, "override a scene value, e.g. --set gamma=6 --set time.dt=5e-4")
      ->type_name("KEY=VALUE");
  command->add_option("--dt", o.dt, "sampling period (same as --set time.dt=...)")
      ->check(CLI::PositiveNumber);
  command->add_option("--duration", o.duration, "simulated time after t0 (same as --set time.duration=...)")
      ->check(CLI::PositiveNumber);
}

ptnsb::Model load(const SceneOptions& o) {
  std::vector<ptnsb::Override> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ptnsb::parse_override(s));
  if (o.dt > 0) overrides.push_back({"time.dt", std::to_string(o.dt)});
  if (o.duration > 0) overrides.push_back({"time.duration", std::to_string(o.duration)});
  const std::string name = o.scene.empty() ? std::string(ptnsb::kDefaultScene) : o.scene;
  return ptnsb::load_scene(name, overrides);
}

void print_findings(const std::vector<ptnsb::Finding>& findings) {
  for (const ptnsb::Finding& f : findings) {
    std::fprintf(stderr, "ptnsb: %s: %s\n", std::string(ptnsb::to_string(f.severity)).c_str(),
                 f.message.c_str());
  }
}

bool has(const std::vector<ptnsb::Finding>& findings, ptnsb::Severity severity) {
  for (const ptnsb::Finding& f : findings) {
    if (f.severity == severity) return true;
  }
  return false;
}

struct RunCommand {
  SceneOptions scene;
  std::string out;
  long every = 0;  // 0: automatic (see --every)
  bool no_trajectory = false;
  int threads = 1;
  bool force = false;
  bool strict = false;
};

// Rows of trajectory.csv above which --every is chosen automatically (about 100 MB of CSV).
constexpr double kAutoTrajectoryRows = 1e6;

// The --every to record with; 0 records no trajectory. Says on stderr when it decimates by itself.
long trajectory_every(const ptnsb::Model& model, long requested, bool none) {
  if (none) return 0;
  if (requested > 0) return requested;
  const double rows = static_cast<double>(model.follower_count() + 1) *
                      static_cast<double>(model.step_count() + 1);
  const auto every = static_cast<long>(std::ceil(rows / kAutoTrajectoryRows));
  if (every > 1) {
    std::fprintf(stderr,
                 "ptnsb: %d followers x %ld steps: recording every %ld-th step in trajectory.csv "
                 "(choose with --every K, or --no-trajectory)\n",
                 model.follower_count(), model.step_count() + 1, every);
  }
  return std::max(1L, every);
}

int run(const RunCommand& c) {
  if (c.scene.scene.empty()) {
    std::fprintf(stderr,
                 "ptnsb: no scene given: running the built-in '%s' (Sec. IV of the paper with "
                 "gamma = 6); `ptnsb scene %s` prints it\n",
                 std::string(ptnsb::kDefaultScene).c_str(),
                 std::string(ptnsb::kDefaultScene).c_str());
  }
  const ptnsb::Model model = load(c.scene);
  const std::vector<ptnsb::Finding> findings = ptnsb::check_model(model);
  print_findings(findings);
  if (has(findings, ptnsb::Severity::error)) {
    std::fprintf(stderr, "ptnsb: the scene has errors; nothing was run\n");
    return 2;
  }
  if (c.strict && has(findings, ptnsb::Severity::warning)) {
    std::fprintf(stderr, "ptnsb: --strict: the scene violates the paper's assumptions; nothing was run\n");
    return 2;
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

  ptnsb::MetricsMonitor metrics;
  const long every = trajectory_every(model, c.every, c.no_trajectory);
  std::optional<ptnsb::TrajectoryRecorder> trajectory;
  if (every > 0) trajectory.emplace(out / "trajectory.csv", every);
  ptnsb::ContactsRecorder contacts(out / "contacts.csv");
  ptnsb::ProgressMonitor progress;
  std::vector<ptnsb::Monitor*> monitors{&metrics, &contacts, &progress};
  if (trajectory) monitors.insert(monitors.begin() + 1, &*trajectory);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "ptnsb: running '%s': %d followers, dt = %g, %ld steps -> %s\n",
               model.name.c_str(), model.follower_count(), model.dt, model.step_count(),
               out.c_str());
  ptnsb::RunOptions options;
  options.stop_requested = &g_stop;
  options.threads = c.threads;
  ptnsb::RunEnd end = ptnsb::run_simulation(model, monitors, options);
  for (const std::string& error :
       {trajectory ? trajectory->error() : std::string(), contacts.error()}) {
    if (!error.empty() && end.status == ptnsb::RunStatus::completed) {
      end.status = ptnsb::RunStatus::failed;
      end.reason = error;
    }
  }
  const nlohmann::json summary = ptnsb::make_summary(model, metrics.metrics(), end, findings);
  try {
    ptnsb::write_summary(out / "summary.json", summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }

  const ptnsb::RunMetrics& m = metrics.metrics();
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
  std::fprintf(stderr, "  outputs: %s/{%scontacts.csv,summary.json}\n", out.c_str(),
               trajectory ? "trajectory.csv," : "");
  switch (end.status) {
    case ptnsb::RunStatus::completed: return 0;
    case ptnsb::RunStatus::failed: return 1;
    case ptnsb::RunStatus::interrupted: return 128 + g_signal.load();
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ptnsb: prescribed-time formation tracking with null-space-based collision "
               "avoidance, on Box2D"};
  app.require_subcommand(1);

  RunCommand run_command;
  auto* run_app = app.add_subcommand("run", "run a scene headless and write its outputs");
  add_scene_options(run_app, run_command.scene, true);
  run_app->add_option("--out,-o", run_command.out, "output directory (default: runs/<scene name>)");
  run_app->add_option("--every", run_command.every,
                      "record every K-th step in trajectory.csv (default: every step, or fewer so "
                      "that large swarms write about 1e6 rows)")
      ->check(CLI::PositiveNumber);
  run_app->add_flag("--no-trajectory", run_command.no_trajectory, "do not write trajectory.csv");
  run_app->add_option("--threads", run_command.threads,
                      "threads for the controller's loop over followers (0: all cores); results "
                      "are identical for any value")
      ->check(CLI::NonNegativeNumber);
  run_app->add_flag("--force", run_command.force, "overwrite the files of a non-empty --out");
  run_app->add_flag("--strict", run_command.strict,
                    "refuse to run a scene that violates the paper's assumptions");

  SceneOptions check_options;
  bool check_json = false;
  auto* check_app = app.add_subcommand("check", "check a scene against the paper's assumptions");
  add_scene_options(check_app, check_options, false);
  check_app->add_flag("--json", check_json, "print the findings as JSON");

  std::string scene_name;
  auto* scene_app = app.add_subcommand("scene", "print a built-in scene's YAML");
  scene_app->add_option("name", scene_name, "built-in scene name")->required();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run_app) return run(run_command);
    if (*check_app) {
      const ptnsb::Model model = load(check_options);
      const std::vector<ptnsb::Finding> findings = ptnsb::check_model(model);
      if (check_json) {
        nlohmann::json j = nlohmann::json::array();
        for (const ptnsb::Finding& f : findings) {
          j.push_back({{"severity", ptnsb::to_string(f.severity)}, {"code", f.code},
                       {"message", f.message}});
        }
        std::cout << j.dump(2) << "\n";
      } else {
        for (const ptnsb::Finding& f : findings) {
          std::cout << ptnsb::to_string(f.severity) << ": " << f.message << "\n";
        }
        if (findings.empty()) std::cout << "ok: no findings\n";
      }
      return has(findings, ptnsb::Severity::error) ? 2 : 0;
    }
    if (*scene_app) {
      for (const ptnsb::EmbeddedScene& s : ptnsb::embedded_scenes()) {
        if (s.name == scene_name) {
          std::cout << s.yaml;
          return 0;
        }
      }
      std::fprintf(stderr, "ptnsb: no built-in scene '%s'\n", scene_name.c_str());
      return 2;
    }
  } catch (const ptnsb::SceneError& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }
  return 0;
}
