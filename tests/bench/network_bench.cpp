// ptnsb_network_bench: the closed loop's cost per follower-step with every imperfection off and
// on, on the swarm scenes, and the memory their buffers take per follower. Prints a Markdown
// table.
//
//   ptnsb_network_bench [--steps K] [--repeats R] [--sizes 1k,100k] [--profile off|on]
//
// --profile runs only the one kind, R times, and prints nothing: for a profiler to see it alone.
//
// off: the scene as shipped (no `network:`, `sensing:` or `actuation:`). on:
//   network: every message delayed uniformly 5 to 20 ms (1 to 4 steps at dt = 5e-3), lost by a
//     Gilbert-Elliott chain (5 % of messages into its bad state, 30 % out), broadcast at 200 Hz
//     (every step) and cut beyond 3 m: every link draws a loss, a delay and a range test at every
//     step, and the liveness rule's broadcasts go with their leases;
//   sensing: neighbours and obstacles seen 10 ms (2 steps) late within 5 mm (a truncated
//     Gaussian), the own position within 2 mm;
//   actuation: a 10 ms lag and a 1 cm/s velocity error.
// Both timed as run_simulation() runs them (Box2D included), 1 thread, medians of R repeats; the
// ratio is on / off. Buffers: what the network stage and the liveness broadcasts allocate per
// follower, and what the run's memory estimate adds for every imperfection.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/safety/liveness_messages.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/network_stage.hpp"
#include "workflow/output_estimate.hpp"

namespace {

constexpr const char* kEverythingOn =
    "{delay: {uniform: [0.005, 0.02]}, loss: {gilbert_elliott: {p_good_to_bad: 0.05, "
    "p_bad_to_good: 0.3}}, rate: 200, range: 3}";

constexpr const char* kSensingOn =
    "{delay: 0.01, position_noise: {gaussian: 0.002, bound: 0.005}, localisation_noise: 0.002}";
constexpr const char* kActuationOn = "{lag: 0.01, noise: 0.01}";

ptnsb::Model swarm(const std::string& size, long steps, bool imperfect) {
  std::vector<ptnsb::Override> o;
  if (imperfect) {
    o.push_back({"network", kEverythingOn});
    o.push_back({"sensing", kSensingOn});
    o.push_back({"actuation", kActuationOn});
  }
  return ptnsb::bench::swarm_scene(size, steps, o);
}

double estimated_memory(const ptnsb::Model& model) {
  return ptnsb::workflow::estimate_outputs(ptnsb::workflow::run_size_of(model)).memory_bytes;
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 100;
  args.sizes = {"1k", "100k"};
  std::string profile;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--profile" && a + 1 < argc &&
        (std::string(argv[a + 1]) == "off" || std::string(argv[a + 1]) == "on")) {
      profile = argv[++a];
    } else if (!ptnsb::bench::read_shared_option(argc, argv, &a, args)) {
      std::fprintf(stderr,
                   "usage: %s [--steps K] [--repeats R] [--sizes 1k,100k] [--profile off|on]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!profile.empty()) {
    for (const std::string& size : args.sizes) {
      const ptnsb::Model model = swarm(size, args.steps, profile == "on");
      ptnsb::RunMetrics metrics;
      for (int r = 0; r < args.repeats; ++r) ptnsb::bench::timed_run(model, &metrics);
    }
    return 0;
  }
  std::printf("steps per run: %ld, repeats: %d, 1 thread, medians; ns per follower-step\n\n",
              args.steps, args.repeats);
  std::printf(
      "| N | every imperfection off | every imperfection on | on / off | messages per step | "
      "network and liveness buffers per follower | estimate's addition per follower "
      "|\n|---|---|---|---|---|---|---|\n");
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
    const auto followers = static_cast<double>(on.follower_count());
    const double bytes = static_cast<double>(ptnsb::NetworkStage::memory_estimate(on) +
                                             ptnsb::LivenessMessages::memory_estimate(on)) /
                         followers;
    const double estimated = (estimated_memory(on) - estimated_memory(off)) / followers;
    std::printf("| %d | %.0f | %.0f | %.3f | %ld | %.0f bytes | %.0f bytes |\n",
                off.follower_count(), ptnsb::bench::median(off_ns), ptnsb::bench::median(on_ns),
                ptnsb::bench::median(ratio), messages, bytes, estimated);
  }
  return 0;
}
