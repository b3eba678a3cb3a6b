#pragma once
/// The `ptnsb` subcommands, one file each; main.cpp only wires the command line to them.
///
/// Exit status: 0 success; 1 the run failed (non-finite value, I/O error); 2 bad input (scene,
/// options, output directory), nothing written; 130/143 interrupted by SIGINT/SIGTERM (outputs
/// closed and valid).
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"

namespace ptnsb::app {

/// The scene argument and the options that change it, shared by `run` and `check`.
struct SceneOptions {
  std::string scene;
  std::vector<std::string> sets;
  double dt = 0, duration = 0;
};

/// Loads the scene named by `o` (the built-in default when empty) with its overrides applied.
/// Throws SceneError.
Model load(const SceneOptions& o);

/// Whether an output is made: by default (`automatic`) when the scene is small enough for it to be
/// useful and its tool (ffmpeg, gnuplot) is installed; `on` insists (and fails without the tool).
enum class Output { automatic, on, off };

struct RunCommand {
  SceneOptions scene;
  std::string out;
  long every = 0;  ///< 0: every step, or fewer so that large swarms write about 1e6 rows
  bool no_trajectory = false;
  int threads = 1;
  bool force = false;
  bool strict = false;
  bool fail_on_contact = false;  ///< exit 1 when Box2D reported any contact (outputs still written)
  Output video = Output::automatic;    ///< DIR/video.mp4
  Output figures = Output::automatic;  ///< DIR/figures/fig{2,3,4,5}_*.{png,svg}
  bool frames = false;                 ///< DIR/frames/frame_000000.png, ...
  double fps = 30;                     ///< frames per simulated second
  int width = 1280, height = 720;
  std::string camera = "fit";  ///< fit or follow
};
/// `ptnsb run`: checks the scene, runs it and writes its outputs.
int run(const RunCommand& command);

struct CheckCommand {
  SceneOptions scene;
  bool json = false;
};
/// `ptnsb check`: prints the check of a scene against the paper's assumptions.
int check(const CheckCommand& command);

/// `ptnsb figures DIR`: the paper's Figures 2-5 from a run directory's trajectory.csv.
int figures(const std::string& run_dir);

/// `ptnsb scene NAME`: prints a built-in scene's YAML.
int print_scene(const std::string& name);

}  // namespace ptnsb::app
