#pragma once
// What the benchmark programs share: the options --steps K, --repeats R, --sizes a,b,c, and a
// timed run.
#include <chrono>
#include <string>
#include <vector>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"

namespace ptnsb::bench {

struct Args {
  long steps = 0;
  int repeats = 3;
  std::vector<std::string> sizes = {"1k", "10k", "100k"};
};

/// Reads argv[*a] (and its value) into `args` if it is one of the shared options; advances *a
/// past the value and returns true, else returns false and leaves both alone.
inline bool read_shared_option(int argc, char** argv, int* a, Args& args) {
  const std::string arg = argv[*a];
  if (*a + 1 >= argc) return false;
  if (arg == "--steps") {
    args.steps = std::stol(argv[++*a]);
  } else if (arg == "--repeats") {
    args.repeats = std::stoi(argv[++*a]);
  } else if (arg == "--sizes") {
    args.sizes.clear();
    const std::string list = argv[++*a];
    for (std::size_t p = 0; p != std::string::npos;) {
      const std::size_t q = list.find(',', p);
      args.sizes.push_back(list.substr(p, q == std::string::npos ? q : q - p));
      p = q == std::string::npos ? q : q + 1;
    }
  } else {
    return false;
  }
  return true;
}

/// Runs `model` on Box2D with a metrics monitor: the wall-clock seconds of the whole run, and what
/// the monitor measured in *metrics.
inline double timed_run(const Model& model, RunMetrics* metrics) {
  MetricsMonitor monitor;
  Monitor* monitors[] = {&monitor};
  const auto start = std::chrono::steady_clock::now();
  run_simulation(model, monitors);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *metrics = monitor.metrics();
  return seconds;
}

}  // namespace ptnsb::bench
