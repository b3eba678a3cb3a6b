// ptnsb_network_bench: the closed loop's cost per follower-step with the network off and with
// every imperfection of it on, on the swarm scenes, and the memory the network's buffers take per
// follower. Prints a Markdown table.
//
//   ptnsb_network_bench [--steps K] [--repeats R] [--sizes 1k,100k]
//
// off: the scene as shipped (no `network:`). on: every message delayed uniformly 5 to 20 ms
// (1 to 4 steps at dt = 5e-3), lost by a Gilbert-Elliott chain (5 % of messages into its bad
// state, 30 % out), broadcast at 200 Hz (every step) and cut beyond 3 m: every link draws a loss,
// a delay and a range test at every step. Both timed as run_simulation() runs them (Box2D
// included), 1 thread, medians of R repeats; the ratio is on / off.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/network_stage.hpp"

namespace {

constexpr const char* kEverythingOn =
    "{delay: {uniform: [0.005, 0.02]}, loss: {gilbert_elliott: {p_good_to_bad: 0.05, "
    "p_bad_to_good: 0.3}}, rate: 200, range: 3}";

ptnsb::Model swarm(const std::string& size, long steps, bool network) {
  std::vector<ptnsb::Override> o;
  if (network) o.push_back({"network", kEverythingOn});
  return ptnsb::bench::swarm_scene(size, steps, o);
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 100;
  args.sizes = {"1k", "100k"};
  if (!ptnsb::bench::read_shared_options(argc, argv, args)) return 2;
  std::printf("steps per run: %ld, repeats: %d, 1 thread, medians; ns per follower-step\n\n",
              args.steps, args.repeats);
  std::printf(
      "| N | network off | every imperfection on | on / off | messages per step | network "
      "buffers per follower |\n|---|---|---|---|---|---|\n");
  for (const std::string& size : args.sizes) {
    const ptnsb::Model off = swarm(size, args.steps, false);
    const ptnsb::Model on = swarm(size, args.steps, true);
    std::vector<double> off_ns, on_ns, ratio;
    long messages = 0;
    const double follower_steps =
        static_cast<double>(off.follower_count()) * static_cast<double>(off.step_count() + 1);
    for (int r = 0; r < args.repeats; ++r) {
      ptnsb::RunMetrics metrics;
      // Alternated, so that a drift of the machine's speed shows in both.
      const double a = ptnsb::bench::timed_run(off, &metrics);
      const double b = ptnsb::bench::timed_run(on, &metrics);
      off_ns.push_back(1e9 * a / follower_steps);
      on_ns.push_back(1e9 * b / follower_steps);
      ratio.push_back(b / a);
    }
    {
      ptnsb::RunEnd end;
      ptnsb::MetricsMonitor monitor;
      ptnsb::Monitor* monitors[] = {&monitor};
      end = ptnsb::run_simulation(on, monitors);
      messages = static_cast<long>(end.network.sent / std::max<std::int64_t>(1, end.network.steps));
    }
    const double bytes = static_cast<double>(ptnsb::NetworkStage::memory_estimate(on)) /
                         static_cast<double>(on.follower_count());
    std::printf("| %d | %.0f | %.0f | %.3f | %ld | %.0f bytes |\n", off.follower_count(),
                ptnsb::bench::median(off_ns), ptnsb::bench::median(on_ns),
                ptnsb::bench::median(ratio), messages, bytes);
  }
  return 0;
}
