#pragma once
/// The `ptnsb` subcommands, one file each; main.cpp only wires the command line to them.
///
/// Exit status: 0 success; 1 the run failed (non-finite value, I/O error); 2 bad input (scene,
/// options, output directory), nothing written; 130/143/129 interrupted by SIGINT/SIGTERM/SIGHUP
/// (outputs closed and valid).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "progress.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/render_plan.hpp"

namespace ptnsb::app {

/// The whole `ptnsb` command line: what main() does. The sweep engines also call it in a forked
/// child, so that a run of the same program skips exec and the dynamic loader (sweep_runner.cpp).
int command_line_main(int argc, char** argv);

/// The scene argument and the options that change it, shared by `run` and `check`.
struct SceneOptions {
  std::string scene;
  std::vector<std::string> sets;
  double dt = 0, duration = 0;
  /// The overrides in the order the command line gave them, as --set arguments ("gamma=6",
  /// "dt=5e-4" for --dt 5e-4); set by main.cpp. When empty: `sets`, then dt, then duration.
  std::vector<std::string> in_order;
};

/// The overrides of `o` as --set arguments, in the order they are applied (SceneOptions::in_order).
std::vector<std::string> override_texts(const SceneOptions& o);
/// The same, parsed. Throws SceneError on a --set without '='.
std::vector<Override> overrides(const SceneOptions& o);
/// The scene argument load() resolves: `o.scene`, or the built-in default when empty.
std::string scene_argument(const SceneOptions& o);

/// Loads the scene named by `o` (the built-in default when empty) with its overrides applied.
/// Throws SceneError.
Model load(const SceneOptions& o);

struct RunCommand {
  SceneOptions scene;
  std::string out;
  long every = 0;  ///< 0: every step, or fewer so that large swarms write about 1e6 rows
  bool no_trajectory = false;
  int threads = 1;
  bool force = false;
  bool strict = false;
  bool fail_on_contact = false;  ///< exit 1 when Box2D reported any contact (outputs still written)
  workflow::RenderRequest render;  ///< the video, frames and figures (workflow/render_plan.hpp)
  ProgressMode progress = ProgressMode::automatic;  ///< progress.hpp
  bool quiet = false;        ///< stderr: errors and warnings only (console.hpp)
  std::string command_line;  ///< argv, shell-quoted, for summary.json
};
/// `ptnsb run`: checks the scene, runs it and writes its outputs.
int run(const RunCommand& command);

struct CheckCommand {
  SceneOptions scene;
  bool json = false;
};
/// `ptnsb check`: prints the check of a scene against the paper's assumptions. With --json a scene
/// that cannot be read prints scene_error_json on stdout and exits 2.
int check(const CheckCommand& command);

/// {"error": {"message" (what()), "reason", "file", "line", "column", "path"}}; line and column
/// are null when unknown.
nlohmann::json scene_error_json(const SceneError& error);

struct RenderCommand {
  std::string dir;
  bool video = false, frames = false, figures = false, viewer = false;  ///< none: the viewer
  workflow::RenderRequest render;  ///< --fps, --width, --height, --camera
  bool quiet = false;
};
/// `ptnsb render DIR`: redraws a run folder's outputs from its files (workflow/render_folder.hpp).
int render(const RenderCommand& command);

/// `ptnsb figures DIR`: the paper's Figures 2-5 from a run directory's trajectory.csv.
int figures(const std::string& run_dir);

/// `ptnsb scene NAME`: prints a shipped scene's YAML (scenes/*.yaml, compiled in).
int print_scene(const std::string& name);

/// `ptnsb scene --list`: one line per shipped scene, its name and its `description`.
int list_scenes();

}  // namespace ptnsb::app
