#pragma once
// What the benchmark programs share: the options --steps K, --repeats R, --sizes a,b,c, and a
// timed run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "ptnsb/scene/scene.hpp"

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

/// Reads every argument as a shared option into `args` (its defaults as the caller set them);
/// false, with the usage on stderr, at the first that is not one.
inline bool read_shared_options(int argc, char** argv, Args& args) {
  for (int a = 1; a < argc; ++a) {
    if (!read_shared_option(argc, argv, &a, args)) {
      std::string sizes;
      for (const std::string& s : args.sizes) sizes += (sizes.empty() ? "" : ",") + s;
      std::fprintf(stderr, "usage: %s [--steps K] [--repeats R] [--sizes %s]\n", argv[0],
                   sizes.c_str());
      return false;
    }
  }
  return true;
}

/// The median of `values` (the mean of the middle two for an even count).
inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// scenes/swarm-SIZE.yaml with `overrides`, cut to `steps` steps.
inline Model swarm_scene(const std::string& size, long steps,
                         const std::vector<Override>& overrides) {
  Model model =
      load_scene_file(std::string(PTNSB_SCENES_DIR) + "/swarm-" + size + ".yaml", overrides);
  model.duration = static_cast<double>(steps) * model.dt;
  return model;
}

/// Adds `count` generated pillars (radius 5 cm, 5 cm apart and from every start) over twice the
/// followers' extent, centred on them, or with `beside` moved beside them, out of every
/// follower's reach for a short run (only the cost of having them is then measured).
inline void add_pillars(Model& model, int count, bool beside = false) {
  Vec2 lo = model.followers[0].start, hi = lo;
  for (const Follower& f : model.followers) {
    lo = lo.cwiseMin(f.start);
    hi = hi.cwiseMax(f.start);
  }
  ObstaclePattern pillars;
  pillars.count = count;
  pillars.radius = 0.05;
  pillars.min_gap = 0.05;
  pillars.clearance = 0.05;
  pillars.center = 0.5 * (lo + hi) + (beside ? Vec2(3 * (hi.x() - lo.x()) + 10, 0) : Vec2(0, 0));
  pillars.size = 2 * (hi - lo);
  model.obstacles = generate_obstacles(pillars, model.followers, 1);
  model.obstacle_index = ObstacleIndex(model.obstacles, obstacle_cell_size(model));
  validate(model);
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
