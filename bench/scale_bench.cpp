// ptnsb_scale_bench: cost per follower-step of bare Box2D and of the full closed loop, on the
// swarm scenes, with 1 and 2 threads; and peak memory per follower. Prints a Markdown table.
//
//   ptnsb_scale_bench [--steps K] [--repeats R] [--sizes 1k,10k,100k]
//
// bare Box2D: the scene's bodies in a Box2DPlant; each step every body's velocity is set to
//   u_L(t) + w_i(t) (what the swarm does with no controller) and the world steps. No controller.
// full loop: run_simulation() exactly as `ptnsb run` does it, minus recorders: u_L and w_i
//   evaluation, positions read from Box2D, neighbour grid, observer (5), NSB (6)-(8), velocities
//   set, World::Step with the contact listener.
// controller: compute_commands() alone on the scene's start positions (grid, observer, NSB).
// Both timed including world and body creation (a few ms at 100k, under 1% of the loop). Medians of
// R repeats. Memory: VmHWM after resetting it (/proc/self/clear_refs), minus the RSS before the
// run, divided by N: everything the run allocated (Box2D bodies, fixtures, broad-phase, contacts,
// model, state, commands, grid).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <box2d/b2_body.h>

#include "ptnsb/controller/controller.hpp"
#include "ptnsb/io/peak_memory.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/simulation.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Resets the peak RSS to the current RSS (Linux >= 4.0); returns false if it cannot.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out);
}

struct Memory {
  std::int64_t before = 0;
  void start() {
    reset_peak_rss();
    before = ptnsb::current_rss_bytes();
  }
  double per_follower(int n) const {
    return static_cast<double>(ptnsb::peak_rss_bytes() - before) / n;
  }
};

// Seconds for `steps` steps of bare Box2D.
double bare_box2d(const ptnsb::Model& model, long steps, Memory& memory) {
  memory.start();
  const auto start = Clock::now();
  ptnsb::Box2DPlant plant(model);
  const bool own =
      model.disturbance.x->depends_on_follower() || model.disturbance.y->depends_on_follower();
  for (long k = 0; k < steps; ++k) {
    const double t = model.time_at(k);
    const double vx = (*model.leader_input.x)(t) + (own ? 0.0 : (*model.disturbance.x)(t));
    const double vy = (*model.leader_input.y)(t) + (own ? 0.0 : (*model.disturbance.y)(t));
    const b2Vec2 v(static_cast<float>(vx), static_cast<float>(vy));
    for (b2Body* body : plant.bodies()) body->SetLinearVelocity(v);
    plant.step(model.dt);
  }
  return seconds_since(start);
}

double full_loop(const ptnsb::Model& model, int threads, Memory& memory, long* contacts) {
  memory.start();
  ptnsb::RunOptions options;
  options.threads = threads;
  const auto start = Clock::now();
  struct ContactCount : ptnsb::Monitor {
    long count = 0;
    std::string on_step(const ptnsb::Snapshot&) override { return {}; }
    void on_end(const ptnsb::Snapshot& s, const ptnsb::RunEnd&) override {
      count = static_cast<long>(s.contacts.size());
    }
  } counter;
  ptnsb::Monitor* monitors[] = {&counter};
  ptnsb::run_simulation(model, monitors, options);
  *contacts = counter.count;
  return seconds_since(start);
}

double controller_only(const ptnsb::Model& model, int threads, long steps) {
  const ptnsb::State state = ptnsb::State::initial(model);
  ptnsb::ControllerWorkspace workspace;
  if (threads > 1) workspace.pool = std::make_shared<ptnsb::ThreadPool>(threads);
  std::vector<ptnsb::FollowerCommand> commands(model.followers.size());
  const auto start = Clock::now();
  for (long k = 0; k < steps; ++k) ptnsb::compute_commands(model, state, workspace, commands);
  return seconds_since(start);
}

}  // namespace

int main(int argc, char** argv) {
  long steps = 200;
  int repeats = 3;
  std::vector<std::string> sizes = {"1k", "10k", "100k"};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--steps" && a + 1 < argc) {
      steps = std::stol(argv[++a]);
    } else if (arg == "--repeats" && a + 1 < argc) {
      repeats = std::stoi(argv[++a]);
    } else if (arg == "--sizes" && a + 1 < argc) {
      sizes.clear();
      std::string list = argv[++a];
      for (std::size_t p = 0; p != std::string::npos;) {
        const std::size_t q = list.find(',', p);
        sizes.push_back(list.substr(p, q == std::string::npos ? q : q - p));
        p = q == std::string::npos ? q : q + 1;
      }
    } else {
      std::fprintf(stderr, "usage: %s [--steps K] [--repeats R] [--sizes 1k,10k,100k]\n", argv[0]);
      return 2;
    }
  }
  std::printf("steps per run: %ld (from t0), repeats: %d, medians; ns per follower-step\n\n", steps,
              repeats);
  std::printf(
      "| N | bare Box2D | full, 1 thread | full, 2 threads | full/bare 1T | full/bare 2T "
      "| controller 1T | controller 2T | bytes/follower | contacts |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& size : sizes) {
    ptnsb::Model model = ptnsb::load_scene_file(
        std::string(PTNSB_SCENES_DIR) + "/swarm-" + size + ".yaml",
        std::vector<ptnsb::Override>{
            {"time.duration", std::to_string(static_cast<double>(steps) * 5e-3)}});
    model.duration = static_cast<double>(steps) * model.dt;
    const int n = model.follower_count();
    const double follower_steps = static_cast<double>(n) * static_cast<double>(steps);
    std::vector<double> bare, full1, full2, ctrl1, ctrl2;
    double memory_per_follower = 0;
    long contacts = 0;
    for (int r = 0; r < repeats; ++r) {
      Memory memory;
      bare.push_back(bare_box2d(model, steps, memory) / follower_steps * 1e9);
      full1.push_back(full_loop(model, 1, memory, &contacts) / follower_steps * 1e9);
      memory_per_follower = std::max(memory_per_follower, memory.per_follower(n));
      full2.push_back(full_loop(model, 2, memory, &contacts) / follower_steps * 1e9);
      memory_per_follower = std::max(memory_per_follower, memory.per_follower(n));
      ctrl1.push_back(controller_only(model, 1, steps) / follower_steps * 1e9);
      ctrl2.push_back(controller_only(model, 2, steps) / follower_steps * 1e9);
      std::fprintf(stderr, "  %s repeat %d: bare %.0f, full 1T %.0f, 2T %.0f ns\n", size.c_str(), r,
                   bare.back(), full1.back(), full2.back());
    }
    const double b = median(bare), f1 = median(full1), f2 = median(full2);
    std::printf("| %d | %.0f | %.0f | %.0f | %.2f | %.2f | %.0f | %.0f | %.0f | %ld |\n", n, b, f1,
                f2, f1 / b, f2 / b, median(ctrl1), median(ctrl2), memory_per_follower, contacts);
    std::fflush(stdout);
  }
  return 0;
}
