#pragma once
// Shared helpers for the tests: scenes as YAML text, runs through the library API.
#include <string>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/simulation.hpp"

namespace ptnsb::testing {

inline std::string scenes_dir() { return PTNSB_SCENES_DIR; }

inline Model scene(const std::string& name, std::vector<Override> overrides = {}) {
  return load_scene_file(scenes_dir() + "/" + name + ".yaml", overrides);
}

/// Runs `model` headless with a metrics monitor and returns what it measured.
inline RunMetrics run_metrics(const Model& model, RunEnd* end = nullptr) {
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics};
  const RunEnd e = run_simulation(model, monitors);
  if (end != nullptr) *end = e;
  return metrics.metrics();
}

}  // namespace ptnsb::testing
