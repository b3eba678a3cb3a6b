// ptnsb: run, check and inspect prescribed-time NSB formation scenes.
//
// This file only wires the command line to the subcommands (commands.hpp, one file each).
// Exit status: 0 success; 1 the run failed (non-finite value, I/O error); 2 bad input (scene,
// options, output directory), nothing written; 130/143 interrupted by SIGINT/SIGTERM (outputs
// closed and valid).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "ptnsb/scene/scene.hpp"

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

void add_scene_options(CLI::App* command, ptnsb::app::SceneOptions& o, bool scene_optional) {
  auto* scene = command->add_option(
      "scene", o.scene,
      "scene file, or a built-in scene name (paper, paper-corrected)" +
          std::string(scene_optional ? "; default: the built-in paper-corrected" : ""));
  if (!scene_optional) scene->required();
  command
      ->add_option("--set", o.sets, "override a scene value, e.g. --set gamma=6 --set time.dt=5e-4")
      ->type_name("KEY=VALUE");
  command->add_option("--dt", o.dt, "sampling period (same as --set time.dt=...)")
      ->check(kPositive);
  command
      ->add_option("--duration", o.duration,
                   "simulated time after t0 (same as --set time.duration=...)")
      ->check(kPositive);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ptnsb: prescribed-time formation tracking with null-space-based collision "
      "avoidance, on Box2D"};
  app.require_subcommand(1);

  ptnsb::app::RunCommand run_command;
  auto* run_app = app.add_subcommand("run", "run a scene headless and write its outputs");
  add_scene_options(run_app, run_command.scene, true);
  run_app->add_option("--out,-o", run_command.out, "output directory (default: runs/<scene name>)");
  run_app->add_option("--every", run_command.every, "record every K-th step in trajectory.csv")
      ->check(kPositive);
  run_app->add_flag("--force", run_command.force, "overwrite the files of a non-empty --out");
  run_app->add_flag("--strict", run_command.strict,
                    "refuse to run a scene that violates the paper's assumptions");

  ptnsb::app::CheckCommand check_command;
  auto* check_app = app.add_subcommand("check", "check a scene against the paper's assumptions");
  add_scene_options(check_app, check_command.scene, false);
  check_app->add_flag("--json", check_command.json, "print the findings as JSON");

  std::string scene_name;
  auto* scene_app = app.add_subcommand("scene", "print a built-in scene's YAML");
  scene_app->add_option("name", scene_name, "built-in scene name")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error is bad input: exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*run_app) return ptnsb::app::run(run_command);
    if (*check_app) return ptnsb::app::check(check_command);
    if (*scene_app) return ptnsb::app::print_scene(scene_name);
  } catch (const ptnsb::SceneError& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 1;
  }
  return 0;
}
