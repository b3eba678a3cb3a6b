#pragma once
// Shared helpers for the tests: scenes as YAML text, runs through the library API.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::testing {

/// Whether `text` contains `part` (error messages, reports).
inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

inline std::string scenes_dir() {
  return PTNSB_SCENES_DIR;
}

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

/// Runs `model` headless on `threads` threads with `monitor` (which records what the test
/// compares), expecting it to complete; returns how it ended.
inline RunEnd run_recorded(const Model& model, Monitor& monitor, int threads = 1) {
  Monitor* monitors[] = {&monitor};
  RunOptions options;
  options.threads = threads;
  const RunEnd end = run_simulation(model, monitors, options);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  return end;
}

/// A fresh, empty directory for one test: TMPDIR/ptnsb_<name>_<pid>, so that suites of several
/// checkouts running at once never share one.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ptnsb_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole content of a file ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The SceneError message a scene gives (source "bad.yaml"), or "no error".
inline std::string scene_error_of(const std::string& yaml) {
  try {
    load_scene_text(yaml, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace ptnsb::testing
