// Obstacle benchmark: the cost of the full closed loop per follower-step on the swarm scenes (the
// safety layer and a 2 m/s limit on) with 0, 100 and 10,000 static obstacles, side by side in one
// run (medians of repeats). The obstacles are pillars of radius 0.05 placed at random, clear of
// the starts, over twice the swarm's extent, so that followers meet them; "10k far" puts the
// same number beside the swarm, out of reach (the cost of having them only). Not a test:
// `build/release/tests/bench/ptnsb_obstacle_bench [--steps K] [--repeats R] [--sizes 1k,10k]`
// prints a Markdown table (docs/obstacles.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "ptnsb/scene/scene.hpp"

namespace {

// `far`: the same pillars moved beside the swarm, out of every follower's reach for the run, so
// that only the cost of having them (index queries, Box2D's broad phase) is measured, not that of
// going round them.
ptnsb::Model swarm(const std::string& size, long steps, int obstacles, bool far = false) {
  const std::vector<ptnsb::Override> o = {{"parameters.safety", "true"},
                                          {"parameters.max_speed", "2"}};
  ptnsb::Model model =
      ptnsb::load_scene_file(std::string(PTNSB_SCENES_DIR) + "/swarm-" + size + ".yaml", o);
  model.duration = static_cast<double>(steps) * model.dt;
  if (obstacles > 0) ptnsb::bench::add_pillars(model, obstacles, far);
  return model;
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 100;
  args.sizes = {"1k", "10k"};
  if (!ptnsb::bench::read_shared_options(argc, argv, args)) return 2;
  const int counts[] = {0, 100, 10000, 10000};  // the last one far from the swarm
  std::printf("steps per run: %ld, repeats: %d, 1 thread, medians; ns per follower-step\n\n",
              args.steps, args.repeats);
  std::printf(
      "| N | 0 obstacles | 100 | 10k | 10k far | 100 / 0 | 10k / 0 | 10k far / 0 "
      "| contacts (0 / 100 / 10k) | obstacle contacts (100 / 10k) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& size : args.sizes) {
    std::vector<ptnsb::Model> models;
    for (std::size_t k = 0; k < std::size(counts); ++k) {
      models.push_back(swarm(size, args.steps, counts[k], k == 3));
    }
    const double follower_steps =
        static_cast<double>(models[0].follower_count()) * static_cast<double>(args.steps);
    std::vector<std::vector<double>> times(models.size());
    std::vector<ptnsb::RunMetrics> metrics(models.size());
    for (int r = 0; r < args.repeats; ++r) {
      for (std::size_t k = 0; k < models.size(); ++k) {
        times[k].push_back(ptnsb::bench::timed_run(models[k], &metrics[k]) / follower_steps * 1e9);
      }
      std::fprintf(stderr, "  %s repeat %d: %.0f / %.0f / %.0f / %.0f ns\n", size.c_str(), r,
                   times[0].back(), times[1].back(), times[2].back(), times[3].back());
    }
    const double a = ptnsb::bench::median(times[0]), b = ptnsb::bench::median(times[1]),
                 c = ptnsb::bench::median(times[2]);
    const double d = ptnsb::bench::median(times[3]);
    std::printf(
        "| %d | %.0f | %.0f | %.0f | %.0f | %.2f | %.2f | %.2f | %ld / %ld / %ld | %ld / %ld |\n",
        models[0].follower_count(), a, b, c, d, b / a, c / a, d / a, metrics[0].contacts,
        metrics[1].contacts, metrics[2].contacts, metrics[1].obstacle_contacts,
        metrics[2].obstacle_contacts);
    std::fflush(stdout);
  }
  return 0;
}
