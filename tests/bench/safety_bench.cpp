// Safety-layer benchmark: the cost of the full closed loop per follower-step on the swarm scenes
// with the safety layer and speed limit off and on, and with the liveness rule (docs/liveness.md)
// off and on, side by side in one run (medians of repeats, interleaved).
// Not a test: `build/release/tests/bench/ptnsb_safety_bench [--steps K] [--repeats R]
// [--sizes 1k,10k,100k]` prints a Markdown table (docs/benchmarks.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/scene.hpp"

namespace {

using ptnsb::bench::median;

// The swarm scene with the layer off (the paper's law alone), the speed limit alone, the safety
// layer with the same limit as it was before the liveness rule (liveness: false), or with it: the
// second separates the layer's own cost from the slower motion a limit brings (fewer Box2D
// contacts and broad-phase updates).
enum class Mode { off, limit_only, safety, liveness };

ptnsb::Model swarm(const std::string& size, long steps, Mode mode) {
  std::vector<ptnsb::Override> o = {
      {"time.duration", std::to_string(static_cast<double>(steps) * 5e-3)},
      {"parameters.safety", mode >= Mode::safety ? "true" : "false"},
      {"parameters.liveness", mode == Mode::liveness ? "true" : "false"}};
  // The swarm scenes set a limit and the layer; off means neither (1e300 m/s: no limit binds).
  o.push_back({"parameters.max_speed", mode == Mode::off ? "1e300" : "2"});
  return ptnsb::bench::swarm_scene(size, steps, o);
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 100;
  if (!ptnsb::bench::read_shared_options(argc, argv, args)) return 2;
  const long steps = args.steps;
  const int repeats = args.repeats;
  const std::vector<std::string>& sizes = args.sizes;
  std::printf("steps per run: %ld, repeats: %d, 1 thread, medians; ns per follower-step\n\n", steps,
              repeats);
  std::printf(
      "| N | layer off | max_speed 2 only | safety + max_speed 2 | + liveness | safety / limit "
      "only | safety / off | liveness / safety | contacts off | contacts limit only | contacts "
      "safety | contacts liveness |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& size : sizes) {
    const ptnsb::Model off = swarm(size, steps, Mode::off);
    const ptnsb::Model limit = swarm(size, steps, Mode::limit_only);
    const ptnsb::Model on = swarm(size, steps, Mode::safety);
    const ptnsb::Model live = swarm(size, steps, Mode::liveness);
    const double follower_steps =
        static_cast<double>(off.follower_count()) * static_cast<double>(steps);
    std::vector<double> t_off, t_limit, t_on, t_live;
    ptnsb::RunMetrics m_off, m_limit, m_on, m_live;
    for (int r = 0; r < repeats; ++r) {
      t_off.push_back(ptnsb::bench::timed_run(off, &m_off) / follower_steps * 1e9);
      t_limit.push_back(ptnsb::bench::timed_run(limit, &m_limit) / follower_steps * 1e9);
      t_on.push_back(ptnsb::bench::timed_run(on, &m_on) / follower_steps * 1e9);
      t_live.push_back(ptnsb::bench::timed_run(live, &m_live) / follower_steps * 1e9);
      std::fprintf(stderr,
                   "  %s repeat %d: off %.0f ns, limit %.0f ns, safety %.0f ns, liveness %.0f ns\n",
                   size.c_str(), r, t_off.back(), t_limit.back(), t_on.back(), t_live.back());
    }
    const double a = median(t_off), b = median(t_limit), c = median(t_on), d = median(t_live);
    std::printf("| %d | %.0f | %.0f | %.0f | %.0f | %.2f | %.2f | %.2f | %ld | %ld | %ld | %ld |\n",
                off.follower_count(), a, b, c, d, c / b, c / a, d / c, m_off.contacts,
                m_limit.contacts, m_on.contacts, m_live.contacts);
    std::fflush(stdout);
  }
  return 0;
}
