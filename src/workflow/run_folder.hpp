#pragma once
// Before a run writes anything: the pipeline `ptnsb run`, the sweep's runs and Python's
// ptnsb.run() all go through, so that they refuse the same scenes and folders with the same
// reasons, and leave the same self-describing folder (docs/outputs.md):
//
//   1. check_gate: the paper's assumptions and the plant's limits (check_scene); errors refuse
//      the run, and warnings too with strict;
//   2. prepare_run_folder: the output directory's rules (a directory; empty unless forced), the
//      disk and memory estimate against what the machine has, the directory, and scene.yaml (the
//      effective scene, with a header saying how it was made).
//
// Nothing is written before step 2 has passed its checks: a refused run leaves no trace.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/directory_lock.hpp"

namespace ptnsb::workflow {

/// How a refusal names the options that change it: the command line's flags, or Python's
/// keyword arguments.
struct OptionWords {
  std::string prefix;                             ///< before every message: "" or "out: "
  std::string out = "--out";                      ///< the output directory's option
  std::string force = "pass --force";             ///< what overwrites a non-empty one
  std::string strict = "--strict";                ///< what refuses warnings
  std::string every = "--every K";                ///< what records fewer trajectory rows
  std::string no_trajectory = "--no-trajectory";  ///< what records none
};
/// Python's words (ptnsb.run's keyword arguments).
OptionWords python_words();

/// Why a run was refused; the command line exits 2 for all but cannot_write_scene (1).
enum class Refusal {
  scene_errors,        ///< the check found errors
  strict,              ///< strict, and the check found warnings
  out_not_directory,   ///< the output path exists and is no directory
  out_not_empty,       ///< a non-empty output directory without force
  no_space,            ///< the outputs would not fit on the disk
  no_memory,           ///< the run would not fit in the memory available
  cannot_create,       ///< the output directory cannot be made
  cannot_write_scene,  ///< scene.yaml cannot be written
  busy,                ///< another run holds the output directory
};

/// A refused run: what() says why, and what would change it.
class RunRefused : public std::runtime_error {
 public:
  RunRefused(Refusal why, const std::string& message, std::vector<Finding> check_findings = {})
      : std::runtime_error(message), refusal(why), findings(std::move(check_findings)) {}
  Refusal refusal;
  std::vector<Finding> findings;  ///< the check's, for scene_errors and strict
};

/// Step 1. check_scene(model), shown to `show` (when set) before it is judged; throws RunRefused
/// (scene_errors, strict) quoting the first error or warning.
CheckReport check_gate(const Model& model, bool strict, const OptionWords& words = {},
                       const std::function<void(const CheckReport&)>& show = {});

/// What a run will write, for the estimate (output_estimate.hpp).
struct OutputPlan {
  long every = 1;        ///< trajectory.csv records one step in `every`; 0: no trajectory.csv
  bool figures = false;  ///< figures/
  long frames = 0;       ///< frames drawn, for the video and/or frames/
  bool video = false;    ///< video.mp4
  bool png = false;      ///< frames/*.png
  int width = 0, height = 0;
  bool viewer = false;  ///< viewer.html
  /// Flags that shrink the outputs beyond the trajectory's, for the refusal's advice
  /// ("--no-figures", ...), in order.
  std::vector<std::string> shrink;
};

/// Step 2's input.
struct RunFolderDef {
  std::filesystem::path out;
  bool force = false;
  OutputPlan outputs;
  /// scene.yaml is the scene `scene_source` (a file or built-in name) after `overrides`; no
  /// scene.yaml is written when scene_source is empty (a scene made in code).
  std::string scene_source;
  std::vector<Override> overrides;
  std::string origin;  ///< how the run was started, for scene.yaml's header: "ptnsb run", ...
  OptionWords words;
};

/// Step 2. Returns the lock on the output directory, to hold for the whole run (a second run into
/// it is refused, naming this one). Throws RunRefused; on any refusal but cannot_write_scene
/// nothing was written.
[[nodiscard]] DirectoryLock prepare_run_folder(const Model& model, const RunFolderDef& def);

/// The output directory of a run given none: runs/<the scene's name as one path component>. The
/// name comes from the scene file, which may be someone else's: only letters, digits, '-', '_'
/// and inner '.' are kept (every other byte becomes '_'), at most 100 of them, so that no name
/// leaves runs/ ("..", "/", an absolute path) or hides a control character; "scene" if nothing is
/// left.
std::filesystem::path default_run_folder(std::string_view scene_name);

/// What `--fail-on-contact` says of a run that completed with `contacts` (> 0) Box2D contacts, and
/// exits 1 for: "--fail-on-contact: Box2D reported 3 contact(s)". `ptnsb run` prints it last (so
/// it is a sweep run's reason), and the sweep's batch engine writes it last in such a run's
/// run.log.
std::string fail_on_contact_message(long contacts);

/// "gamma=6": an override as the command line's --set takes it.
std::string override_text(const Override& o);

}  // namespace ptnsb::workflow
