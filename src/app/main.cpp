// ptnsb: run, check and inspect prescribed-time NSB formation scenes.
//
// This file only wires the command line to the subcommands (commands.hpp, one file each).
// Exit status: 0 success; 1 the run failed (non-finite value, I/O error); 2 bad input (scene,
// options, output directory), nothing written; 130/143/129 interrupted by SIGINT/SIGTERM/SIGHUP
// (outputs closed and valid).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "base/thread_pool.hpp"
#include "command_line.hpp"
#include "commands.hpp"
#include "enum_option.hpp"
#include "ptnsb/base/version.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/collect.hpp"
#include "workflow/process.hpp"
#include "workflow/sweep_engines.hpp"

namespace {

// CLI11's PositiveNumber prints the whole range of double on failure; say what was expected.
const CLI::Validator kPositive(
    [](const std::string& text) -> std::string {
      try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size() && value > 0 && value < HUGE_VAL) return {};
      } catch (const std::exception&) {
      }
      return "expected a number > 0, got '" + text + "'";
    },
    "POSITIVE");

// --threads: 0 (all hardware threads) up to the hardware threads; more would only contend for the
// same cores, and a typo like 100000 would start that many threads.
const CLI::Validator kThreadCount(
    [](const std::string& text) -> std::string {
      const int limit = ptnsb::ThreadPool::hardware_threads();
      long value = -1;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error == std::errc() && end == text.data() + text.size() && value >= 0 &&
          value <= limit) {
        return {};
      }
      return "expected 0 (all hardware threads) to " + std::to_string(limit) +
             " (the hardware threads of this machine), got '" + text + "'";
    },
    "0.." + std::to_string(ptnsb::ThreadPool::hardware_threads()));

void add_scene_options(CLI::App* command, ptnsb::app::SceneOptions& o, bool scene_optional) {
  std::string names;
  for (const ptnsb::EmbeddedScene& s : ptnsb::embedded_scenes()) {
    names += (names.empty() ? "" : ", ") + std::string(s.name);
  }
  auto* scene = command->add_option(
      "scene", o.scene,
      "scene file, or a shipped scene name (" + names + "; `ptnsb scene --list`)" +
          std::string(scene_optional ? "; default: the built-in paper-corrected" : ""));
  if (!scene_optional) scene->required();
  command
      ->add_option("--set", o.sets,
                   "override a scene value, e.g. --set gamma=6 --set time.dt=5e-4 (one per --set; "
                   "applied in the order given, with --dt and --duration)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command->add_option("--dt", o.dt, "sampling period (same as --set time.dt=...)")
      ->check(kPositive);
  command
      ->add_option("--duration", o.duration,
                   "simulated time after t0 (same as --set time.duration=...)")
      ->check(kPositive);
}

// The flags of `run` that set one Output (RunCommand) between them.
struct OutputFlags {
  bool video = false, no_video = false, figures = false, no_figures = false;
  bool viewer = false, no_viewer = false;
};

// --fps, --width, --height and --camera, shared by `run` and `render`.
void add_frame_options(CLI::App* app, ptnsb::workflow::RenderRequest& r) {
  app->add_option("--fps", r.fps,
                  "PNG frames (--frames) per simulated second (default 30); the video keeps 30 "
                  "frames per simulated second, played in real time")
      ->check(kPositive);
  app->add_flag("--axes", r.axes,
                "draw a grid in metres with its coordinates on the frames and the video (a scale "
                "bar is always drawn)");
  app->add_option("--way", r.way,
                  "draw this follower's planned way round the obstacles (its name, or its number "
                  "from 1) dashed on the frames and the video")
      ->type_name("FOLLOWER");
  app->add_option("--width", r.width, "frame width in pixels (default 1280)");
  app->add_option("--height", r.height, "frame height in pixels (default 720)");
  ptnsb::app::add_enum_option(app, "--camera", r.camera,
                              ptnsb::render::enum_names(ptnsb::render::CameraMode{}),
                              "fit (one view of the whole run, default) or follow (centred on the "
                              "formation)");
}

// Every option of `ptnsb run`: the subcommand's, and the parser a sweep's `options:` are checked
// with at load (check_run_options).
void add_run_options(CLI::App* run_app, ptnsb::app::RunCommand& c, OutputFlags& flags) {
  add_scene_options(run_app, c.scene, true);
  run_app->add_option("--out,-o", c.out, "output directory (default: runs/<scene name>)");
  run_app
      ->add_option("--every", c.every,
                   "record every K-th step in trajectory.csv (default: every step, or fewer so "
                   "that large swarms write about 1e6 rows)")
      ->check(kPositive);
  run_app->add_flag("--no-trajectory", c.no_trajectory, "do not write trajectory.csv");
  run_app
      ->add_option("--threads", c.threads,
                   "threads for the controller's loop over followers (0: all cores; at most the "
                   "hardware threads, and one per 512 followers are used); results are identical "
                   "for any value")
      ->check(kThreadCount);
  run_app->add_flag("--video", flags.video,
                    "write DIR/video.mp4 (default: on when ffmpeg is installed and the scene has "
                    "at most 200 followers)");
  run_app->add_flag("--no-video", flags.no_video, "do not write the video")->excludes("--video");
  run_app->add_flag("--figures", flags.figures,
                    "write the paper's Figures 2-5 to DIR/figures (default: on when gnuplot is "
                    "installed and the scene has at most 200 followers)");
  run_app->add_flag("--no-figures", flags.no_figures, "do not write the figures")
      ->excludes("--figures");
  run_app->add_flag("--frames", c.render.frames, "write PNG frames to DIR/frames/");
  run_app->add_flag("--viewer", flags.viewer,
                    "write DIR/viewer.html, the run replayed in a browser (default: on whenever "
                    "trajectory.csv is written)");
  run_app->add_flag("--no-viewer", flags.no_viewer, "do not write viewer.html")
      ->excludes("--viewer");
  add_frame_options(run_app, c.render);
  run_app->add_flag("--force", c.force, "overwrite the files of a non-empty --out");
  run_app->add_flag("--fail-on-contact", c.fail_on_contact,
                    "exit with status 1 when Box2D reported any contact; every output is still "
                    "written");
  run_app->add_flag("--strict", c.strict,
                    "refuse to run a scene that violates the paper's assumptions");
  ptnsb::app::add_enum_option(
      run_app, "--progress", c.progress, ptnsb::enum_names(ptnsb::ProgressMode{}),
      "auto (default): on a terminal one line updated in place, otherwise (a pipe, a log, nohup) "
      "a plain line about every 10 s; always: the in-place line even when stderr is not a "
      "terminal; never");
  run_app->add_flag("--quiet,-q", c.quiet,
                    "print only warnings and errors on stderr: no banner, notes, result lines or "
                    "progress (unless --progress always); summary.json has the results");
}

// "" if `options` are options `ptnsb run` takes, else CLI11's reason, e.g. "--threads: expected
// 0 (all hardware threads) to 2 ..., got '1000'".
std::string check_run_options(const std::vector<std::string>& options) {
  CLI::App app;
  ptnsb::app::RunCommand command;
  OutputFlags flags;
  auto* run_app = app.add_subcommand("run");
  add_run_options(run_app, command, flags);
  std::vector<std::string> args = options;
  args.insert(args.begin(), "run");
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector of arguments
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

// Every subcommand's parsed options, and the subcommand CLI11 matched (whose operator bool is
// true after parsing).
struct Subcommands {
  ptnsb::app::RunCommand run_command;
  OutputFlags output_flags;
  CLI::App* run_app = nullptr;
  ptnsb::app::RenderCommand render_command;
  CLI::App* render_app = nullptr;
  ptnsb::app::CheckCommand check_command;
  CLI::App* check_app = nullptr;
  std::string figures_dir;
  CLI::App* figures_app = nullptr;
  std::string scene_name;
  bool list_scenes = false;
  CLI::App* scene_app = nullptr;
  ptnsb::workflow::SweepDef sweep_command;
  bool jobs_over_cores = false;
  CLI::App* sweep_app = nullptr;
  ptnsb::workflow::SweepTaskDef task_command;
  CLI::App* task_app = nullptr;
  ptnsb::workflow::CollectDef collect_command;
  CLI::App* collect_app = nullptr;
};

// `run` and `render`.
void add_run_and_render(CLI::App& app, Subcommands& s) {
  s.run_app = app.add_subcommand("run", "run a scene headless and write its outputs");
  add_run_options(s.run_app, s.run_command, s.output_flags);
  s.run_app->footer(
      "Outputs (docs/outputs.md): DIR/scene.yaml (the scene after --set/--dt/--duration: "
      "`ptnsb run DIR/scene.yaml` runs it again), trajectory.csv, contacts.csv, followers.csv, "
      "summary.json, viewer.html "
      "(the run in a browser), and video.mp4, frames/, figures/ when asked for or by default; "
      "`ptnsb render DIR` draws them later.");

  ptnsb::app::RenderCommand& render_command = s.render_command;
  auto* render_app = s.render_app = app.add_subcommand(
      "render", "draw the video, frames, figures or viewer of an existing run folder");
  render_app->add_option("dir", render_command.dir, "the --out directory of a run")->required();
  render_app->add_flag("--video", render_command.video, "write DIR/video.mp4 (needs ffmpeg)");
  render_app->add_flag("--frames", render_command.frames, "write PNG frames to DIR/frames/");
  render_app->add_flag("--figures", render_command.figures,
                       "write the paper's Figures 2-5 to DIR/figures (needs gnuplot)");
  render_app->add_flag("--viewer", render_command.viewer,
                       "write DIR/viewer.html (the default when no output is named)");
  add_frame_options(render_app, render_command.render);
  render_app->add_flag("--quiet,-q", render_command.quiet, "print only errors");
  render_app->footer(
      "Reads scene.yaml, trajectory.csv, contacts.csv and summary.json; --video and --frames "
      "need scene.yaml and trajectory.csv, --figures and --viewer trajectory.csv. Each output is "
      "written beside its target and renamed over it.");
}

// `check`, `figures` and `scene`.
void add_check_figures_scene(CLI::App& app, Subcommands& s) {
  s.check_app = app.add_subcommand("check", "check a scene against the paper's assumptions");
  add_scene_options(s.check_app, s.check_command.scene, false);
  s.check_app->add_flag("--json", s.check_command.json,
                        "print the findings as JSON on stdout; a scene that cannot be read "
                        "prints {\"error\": {\"message\", \"file\", \"line\", \"column\", "
                        "\"path\"}} and exits 2");

  s.figures_app =
      app.add_subcommand("figures", "draw the paper's Figures 2-5 from a run's directory");
  s.figures_app->add_option("dir", s.figures_dir, "the --out directory of a run")->required();

  s.scene_app = app.add_subcommand("scene", "print a shipped scene's YAML, or list them (--list)");
  auto* name_option = s.scene_app->add_option("name", s.scene_name, "shipped scene name");
  s.scene_app->add_flag("--list,-l", s.list_scenes, "list the shipped scenes, one line each")
      ->excludes(name_option);
}

// `sweep`.
void add_sweep(CLI::App& app, Subcommands& s) {
  ptnsb::workflow::SweepDef& sweep_command = s.sweep_command;
  auto* sweep_app = s.sweep_app = app.add_subcommand(
      "sweep", "run a sweep file's runs (cartesian product of --set axes, repeats over a seed)");
  sweep_app->add_option("sweep", sweep_command.file, "sweep file (YAML; docs/sweeps.md)")
      ->required();
  sweep_app->add_option("--out,-o", sweep_command.out,
                        "sweep directory: runs go to DIR/runs/<index>/; re-running the same "
                        "command resumes (done runs are skipped)");
  sweep_app->add_flag("--dry-run", sweep_command.dry_run,
                      "print the number of runs and the first runs' command lines, and exit");
  ptnsb::app::add_enum_option(
      sweep_app, "--engine", sweep_command.engine,
      ptnsb::workflow::enum_names(ptnsb::workflow::SweepEngine{}),
      "serial (default), parallel (GNU parallel), slurm (a job array via sbatch) or batch (the "
      "runs as worlds of batches in this process; no trajectory, figures or video)");
  sweep_app
      ->add_option(
          "--jobs,-j", sweep_command.jobs,
          "parallel: simultaneous jobs (default or 0: the online CPUs); batch: threads the "
          "worlds are stepped on (default or 0: all hardware threads); at most the "
          "hardware threads unless --jobs-over-cores")
      ->check(CLI::Range(0, 4096));
  sweep_app->add_flag("--jobs-over-cores", s.jobs_over_cores,
                      "parallel: allow --jobs above the hardware threads (runs then contend for "
                      "the same cores)");
  sweep_app
      ->add_option("--chunk", sweep_command.chunk,
                   "runs per parallel job or Slurm array task (default 1; Slurm: enough for at "
                   "most 1000 tasks)")
      ->check(CLI::Range(1L, 1000000L));
  sweep_app->add_flag("--batch", sweep_command.batch,
                      "parallel, slurm: each job or array task runs its chunk of runs as one batch "
                      "(as --engine batch does), not one `ptnsb run` each");
  sweep_app->add_flag("--retry-failed", sweep_command.retry_failed,
                      "run the runs that failed again (completed runs are always skipped)");
  sweep_app->add_option("--partition", sweep_command.partition, "slurm: #SBATCH --partition");
  sweep_app->add_option("--time", sweep_command.time, "slurm: #SBATCH --time per array task");
  sweep_app->add_option("--mem", sweep_command.mem, "slurm: #SBATCH --mem per array task");
  sweep_app
      ->add_option("--max-running", sweep_command.max_running,
                   "slurm: at most K array tasks at once (--array=...%K)")
      ->check(CLI::Range(1, 1000000));
  sweep_app->add_flag("--emit-only", sweep_command.emit_only,
                      "slurm: write DIR/slurm/sweep.sbatch and print the sbatch line, do not "
                      "submit");
  sweep_app->add_flag("--wait", sweep_command.wait,
                      "slurm: wait for the array to finish (sbatch --wait), then report");
  sweep_app->add_option("--sbatch-arg", sweep_command.sbatch_args,
                        "slurm: another sbatch option (repeatable), e.g. --sbatch-arg=--qos=low");
}

// `sweep-task` and `collect`.
void add_sweep_task_and_collect(CLI::App& app, Subcommands& s) {
  ptnsb::workflow::SweepTaskDef& task_command = s.task_command;
  auto* task_app = s.task_app = app.add_subcommand(
      "sweep-task", "run some runs of a prepared sweep directory (what the sweep engines start)");
  task_app->add_option("dir", task_command.dir, "the sweep directory")->required();
  task_app->add_option("indices", task_command.indices, "run indices");
  task_app->add_option("--task", task_command.task, "array task number: runs T*C .. T*C+C-1")
      ->check(CLI::NonNegativeNumber);
  task_app->add_option("--chunk", task_command.chunk, "runs per array task (C)")
      ->check(CLI::Range(1L, 1000000L));
  task_app->add_flag("--batch", task_command.batch,
                     "run them as worlds of one batch on one thread (as --engine batch does)");

  ptnsb::workflow::CollectDef& collect_command = s.collect_command;
  auto* collect_app = s.collect_app = app.add_subcommand(
      "collect", "merge a sweep's summaries into DIR/results.csv and results.json");
  collect_app->add_option("dir", collect_command.dir, "the sweep directory")->required();
  collect_app
      ->add_option("--plot", collect_command.plots,
                   "draw METRIC against an axis (METRIC:AXIS), or one curve per value of a second "
                   "(METRIC:AXIS,AXIS2), into DIR/plots/ (repeatable)")
      ->type_name("METRIC:AXIS[,AXIS2]");
}

// Runs the subcommand that was parsed; its exit status.
int run_subcommand(Subcommands& s) {
  if (*s.run_app) {
    using ptnsb::workflow::Output;
    const OutputFlags& f = s.output_flags;
    ptnsb::workflow::RenderRequest& r = s.run_command.render;
    r.video = f.video ? Output::on : f.no_video ? Output::off : Output::automatic;
    r.figures = f.figures ? Output::on : f.no_figures ? Output::off : Output::automatic;
    r.viewer = f.viewer ? Output::on : f.no_viewer ? Output::off : Output::automatic;
    return ptnsb::app::run(s.run_command);
  }
  if (*s.figures_app) return ptnsb::app::figures(s.figures_dir);
  if (*s.render_app) return ptnsb::app::render(s.render_command);
  if (*s.check_app) return ptnsb::app::check(s.check_command);
  if (*s.scene_app) {
    if (s.list_scenes) return ptnsb::app::list_scenes();
    if (s.scene_name.empty()) {
      std::fprintf(stderr, "ptnsb: scene: expected a shipped scene name, or --list\n");
      return 2;
    }
    return ptnsb::app::print_scene(s.scene_name);
  }
  if (*s.sweep_app) {
    const int cores = ptnsb::ThreadPool::hardware_threads();
    if (s.sweep_command.jobs > cores && !s.jobs_over_cores) {
      std::fprintf(stderr,
                   "ptnsb: sweep: --jobs: expected 1 to %d (the hardware threads of this "
                   "machine; 0 for all of them; --jobs-over-cores allows more), got '%d'\n",
                   cores, s.sweep_command.jobs);
      return 2;
    }
    s.sweep_command.check_run_options = check_run_options;
    return ptnsb::workflow::run_sweep(s.sweep_command);
  }
  if (*s.task_app) return ptnsb::workflow::run_sweep_task(s.task_command);
  if (*s.collect_app) return ptnsb::workflow::collect(s.collect_command);
  return 0;
}

}  // namespace

int ptnsb::app::command_line_main(int argc, char** argv) {
  CLI::App app{
      "ptnsb: prescribed-time formation tracking with null-space-based collision "
      "avoidance, on Box2D"};
  app.require_subcommand(1);
  app.set_version_flag("--version", ptnsb::version_line(),
                       "print the version and git commit, and exit");
  Subcommands s;
  add_run_and_render(app, s);
  add_check_figures_scene(app, s);
  add_sweep(app, s);
  add_sweep_task_and_collect(app, s);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error is bad input: exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  const auto* const* args = argv;
  s.run_command.command_line = ptnsb::app::shell_command_line(argc, args);
  s.run_command.scene.in_order = ptnsb::app::overrides_in_order(*s.run_app);
  s.check_command.scene.in_order = ptnsb::app::overrides_in_order(*s.check_app);
  try {
    return run_subcommand(s);
  } catch (const ptnsb::SceneError& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }
}

int main(int argc, char** argv) {
  // A sweep's runs are this same command line in a forked child (workflow/process.hpp).
  ptnsb::workflow::set_program_main(ptnsb::app::command_line_main);
  return ptnsb::app::command_line_main(argc, argv);
}
