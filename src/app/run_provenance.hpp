#pragma once
/// How `ptnsb run` names a run: the provenance in summary.json (the overrides, the command line)
/// and the label the run is shown under. The folder itself is workflow/run_folder.hpp's.
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "ptnsb/io/summary.hpp"

namespace ptnsb::app {

/// The scene as the banner and the video's overlay name it: scene_label(name, overrides).
std::string run_label(const SceneOptions& scene, const Model& model);

/// The overrides and command line of `command`, for make_summary.
RunProvenance run_provenance(const RunCommand& command);

}  // namespace ptnsb::app
