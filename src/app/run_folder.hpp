#pragma once
/// What makes a run folder self-describing: scene.yaml (the effective scene) and the provenance in
/// summary.json (the overrides, the command line), and the label the run is shown under.
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "ptnsb/io/summary.hpp"

namespace ptnsb::app {

/// Writes `out`/scene.yaml: the scene after the run's overrides, from which `ptnsb run
/// out/scene.yaml` reproduces the run. Returns "" or the error.
std::string write_scene_yaml(const RunCommand& command, const std::filesystem::path& out);

/// The scene as the banner and the video's overlay name it: scene_label(name, overrides).
std::string run_label(const SceneOptions& scene, const Model& model);

/// The overrides and command line of `command`, for make_summary.
RunProvenance run_provenance(const RunCommand& command);

}  // namespace ptnsb::app
