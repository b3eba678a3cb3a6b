#pragma once
// Shared helpers for the tests: scenes as YAML text, runs through the library API.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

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

/// How a program run by run_program() ended: its exit status (-1 when a signal ended it), stdout
/// and stderr.
struct ProgramResult {
  int status = -1;
  std::string out, err;
};

/// Runs `binary` with `args` (no shell) and waits for it, its stdout and stderr to files in
/// `dir`; `env` is added to the environment of the child only.
inline ProgramResult run_program(const std::string& binary, const std::filesystem::path& dir,
                                 std::vector<std::string> args,
                                 const std::map<std::string, std::string>& env = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen((dir / "stdout.txt").c_str(), "w", stdout) ||
        !std::freopen((dir / "stderr.txt").c_str(), "w", stderr)) {
      ::_exit(127);
    }
    for (const auto& [key, value] : env) ::setenv(key.c_str(), value.c_str(), 1);
    std::string program = binary;
    std::vector<char*> argv{program.data()};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir / "stdout.txt"),
          read_file(dir / "stderr.txt")};
}

}  // namespace ptnsb::testing
