// Way-finding benchmark: the cost of the whole closed loop per follower-step with the way-finding
// layer on and off (parameters.wayfinding), on pillars-1k as shipped (its first K steps, 30 s by
// default: the swarm crosses the field) and on swarm-1k with 10,000 pillars of radius 0.05 among
// and around the followers (200 steps), the safety layer and a 2 m/s limit on. Medians of
// repeats, one thread. Not a test: `build/release/tests/bench/ptnsb_wayfinding_bench [--steps K]
// [--repeats R]` prints a Markdown table (docs/obstacles.md, "Way-finding").
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/scene/procedural.hpp"

namespace {

constexpr long kSwarmSteps = 200;

ptnsb::Model pillars_1k(long steps, bool way) {
  const std::vector<ptnsb::Override> o = {{"parameters.wayfinding", way ? "true" : "false"}};
  ptnsb::Model model =
      ptnsb::load_scene_file(std::string(PTNSB_SCENES_DIR) + "/pillars-1k.yaml", o);
  model.duration = static_cast<double>(steps) * model.dt;
  return model;
}

// swarm-1k among 10k pillars over twice its extent (as ptnsb_obstacle_bench's "10k").
ptnsb::Model swarm_among_pillars(bool way) {
  ptnsb::Model model =
      ptnsb::bench::swarm_scene("1k", kSwarmSteps,
                                {{"parameters.safety", "true"},
                                 {"parameters.max_speed", "2"},
                                 {"parameters.wayfinding", way ? "true" : "false"}});
  ptnsb::bench::add_pillars(model, 10000);
  return model;
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 6000;
  if (!ptnsb::bench::read_shared_options(argc, argv, args)) return 2;
  std::printf("repeats: %d, 1 thread, medians; ns per follower-step\n\n", args.repeats);
  std::printf(
      "| scene | obstacles | steps | layer off | layer on | on / off | contacts (off / on) "
      "| obstacle contacts (off / on) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  struct Case {
    std::string name;
    ptnsb::Model off, on;
    long steps;
  };
  std::vector<Case> cases;
  cases.push_back(
      {"pillars-1k", pillars_1k(args.steps, false), pillars_1k(args.steps, true), args.steps});
  cases.push_back({"swarm-1k among 10k pillars", swarm_among_pillars(false),
                   swarm_among_pillars(true), kSwarmSteps});
  for (Case& c : cases) {
    const double follower_steps =
        static_cast<double>(c.off.follower_count()) * static_cast<double>(c.steps);
    std::vector<double> off, on;
    ptnsb::RunMetrics m_off, m_on;
    for (int r = 0; r < args.repeats; ++r) {
      off.push_back(ptnsb::bench::timed_run(c.off, &m_off) / follower_steps * 1e9);
      on.push_back(ptnsb::bench::timed_run(c.on, &m_on) / follower_steps * 1e9);
      std::fprintf(stderr, "  %s repeat %d: off %.0f, on %.0f ns\n", c.name.c_str(), r, off.back(),
                   on.back());
    }
    const double a = ptnsb::bench::median(off), b = ptnsb::bench::median(on);
    std::printf("| %s | %zu | %ld | %.0f | %.0f | %.2f | %ld / %ld | %ld / %ld |\n", c.name.c_str(),
                c.off.obstacles.size(), c.steps, a, b, b / a, m_off.contacts, m_on.contacts,
                m_off.obstacle_contacts, m_on.obstacle_contacts);
    std::fflush(stdout);
  }
  return 0;
}
