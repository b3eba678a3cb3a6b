// ptnsb_scale_bench: cost per follower-step of bare Box2D and of the full closed loop, on the
// swarm scenes, with 1 and 2 threads; and peak memory per follower. Prints a Markdown table.
//
//   ptnsb_scale_bench [--steps K] [--repeats R] [--sizes 1k,10k,100k]
//
// bare Box2D, rigid: the scene's bodies in a Box2DPlant; each step every body's velocity is set to
//   u_L(t) + w_i(t) (the swarm translating as a rigid body) and the world steps. No controller.
// bare Box2D, replayed: the same bodies; each step every body's velocity is set to the u_i + w_i
//   that the full loop commanded at that step (recorded in an untimed run), and the world steps.
//   No controller, but the same motion, so Box2D does the same broad-phase and contact work as in
//   the full loop. full / replayed is the cost of the controller relative to the physics it drives;
//   full / rigid also counts the extra contact pairs that the formation's relative motion makes.
// full loop: run_simulation() exactly as `ptnsb run` does it, minus recorders: u_L and w_i
//   evaluation, positions read from Box2D, neighbour grid, observer (5), NSB (6)-(8), velocities
//   set, World::Step with the contact listener.
// controller: compute_commands() alone on the scene's start positions (grid, observer, NSB).
// Both timed including world and body creation (a few ms at 100k, under 1% of the loop). Medians of
// R repeats. Memory: in a fresh child process (--memory-child), after a warm-up run of the paper
// scene, the peak RSS (VmHWM) minus the RSS after the warm-up, divided by N: everything loading the
// scene and running the full loop on 2 threads allocated (model, Box2D bodies, fixtures,
// broad-phase, contacts, state, commands, grid, threads).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <box2d/b2_body.h>

#include "base/thread_pool.hpp"
#include "bench_args.hpp"
#include "ptnsb/controller/controller.hpp"
#include "ptnsb/io/peak_memory.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Seconds for `steps` steps of bare Box2D.
double bare_box2d(const ptnsb::Model& model, long steps) {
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
    plant.step(model.dt, k, model.time_at(k + 1));
  }
  return seconds_since(start);
}

// The velocities u_i + w_i of every step of the full loop (1 thread), for the replayed bare run.
std::vector<b2Vec2> record_velocities(const ptnsb::Model& model) {
  struct Recorder : ptnsb::Monitor {
    std::vector<b2Vec2> velocities;
    std::string on_step(const ptnsb::Snapshot& s) override {
      for (std::size_t i = 0; i < s.commands.size(); ++i) {
        const ptnsb::Vec2 v = s.commands[i].input + s.disturbance[i];
        velocities.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()));
      }
      return {};
    }
  } recorder;
  ptnsb::Monitor* monitors[] = {&recorder};
  ptnsb::run_simulation(model, monitors);
  return std::move(recorder.velocities);
}

// Seconds for `steps` steps of bare Box2D replaying `velocities`.
double bare_replay(const ptnsb::Model& model, long steps, const std::vector<b2Vec2>& velocities) {
  const auto start = Clock::now();
  ptnsb::Box2DPlant plant(model);
  const std::size_t n = plant.bodies().size();
  for (long k = 0; k < steps; ++k) {
    const b2Vec2* v = velocities.data() + static_cast<std::size_t>(k) * n;
    for (std::size_t i = 0; i < n; ++i) plant.bodies()[i]->SetLinearVelocity(v[i]);
    plant.step(model.dt, k, model.time_at(k + 1));
  }
  return seconds_since(start);
}

double full_loop(const ptnsb::Model& model, int threads, long* contacts) {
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

ptnsb::Model load_swarm(const std::string& size, long steps) {
  ptnsb::Model model = ptnsb::load_scene_file(
      std::string(PTNSB_SCENES_DIR) + "/swarm-" + size + ".yaml",
      std::vector<ptnsb::Override>{
          {"time.duration", std::to_string(static_cast<double>(steps) * 5e-3)}});
  model.duration = static_cast<double>(steps) * model.dt;
  return model;
}

// Child mode: a fresh process loads the scene and runs the full loop on 2 threads; prints the peak
// resident memory it added over its own start, in bytes.
int memory_child(const std::string& size, long steps) {
  // Warm up on the 4-follower paper scene first, so that code pages and one-time allocations of
  // the libraries (yaml-cpp, muparser, Box2D, the controller) are in the baseline: what remains
  // is the memory that grows with the swarm.
  {
    const ptnsb::Model warm_up = ptnsb::load_scene(
        "paper-corrected", std::vector<ptnsb::Override>{{"time.duration", "0.01"}});
    long ignored = 0;
    full_loop(warm_up, 2, &ignored);
  }
  const std::int64_t before = ptnsb::current_rss_bytes();
  const ptnsb::Model model = load_swarm(size, steps);
  long contacts = 0;
  full_loop(model, 2, &contacts);
  std::printf("%lld\n", static_cast<long long>(ptnsb::peak_rss_bytes() - before));
  return 0;
}

// Peak memory per follower of the full loop (scene, model, Box2D world, controller, state),
// measured in a fresh process so that memory freed by earlier measurements cannot hide it.
double measure_memory(const char* self, const std::string& size, long steps, int n) {
  const std::string command =
      std::string(self) + " --memory-child " + size + " --steps " + std::to_string(steps);
  std::FILE* child = popen(command.c_str(), "r");
  long long bytes = -1;
  if (child == nullptr || std::fscanf(child, "%lld", &bytes) != 1) bytes = -1;
  if (child != nullptr) pclose(child);
  return static_cast<double>(bytes) / n;
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 200;
  std::string memory_child_size;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--memory-child" && a + 1 < argc) {
      memory_child_size = argv[++a];
    } else if (!ptnsb::bench::read_shared_option(argc, argv, &a, args)) {
      std::fprintf(stderr, "usage: %s [--steps K] [--repeats R] [--sizes 1k,10k,100k]\n", argv[0]);
      return 2;
    }
  }
  const long steps = args.steps;
  const int repeats = args.repeats;
  const std::vector<std::string>& sizes = args.sizes;
  if (!memory_child_size.empty()) return memory_child(memory_child_size, steps);
  std::printf("steps per run: %ld (from t0), repeats: %d, medians; ns per follower-step\n\n", steps,
              repeats);
  std::printf(
      "| N | bare, rigid | bare, replayed | full, 1 thread | full, 2 threads "
      "| full/replayed 1T | full/replayed 2T | full/rigid 1T | full/rigid 2T "
      "| controller 1T | controller 2T | bytes/follower | contacts |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& size : sizes) {
    const ptnsb::Model model = load_swarm(size, steps);
    const int n = model.follower_count();
    const double follower_steps = static_cast<double>(n) * static_cast<double>(steps);
    std::vector<double> bare, replay, full1, full2, ctrl1, ctrl2;
    const std::vector<b2Vec2> velocities = record_velocities(model);
    const double memory_per_follower = measure_memory(argv[0], size, steps, n);
    long contacts = 0;
    for (int r = 0; r < repeats; ++r) {
      bare.push_back(bare_box2d(model, steps) / follower_steps * 1e9);
      replay.push_back(bare_replay(model, steps, velocities) / follower_steps * 1e9);
      full1.push_back(full_loop(model, 1, &contacts) / follower_steps * 1e9);
      full2.push_back(full_loop(model, 2, &contacts) / follower_steps * 1e9);
      ctrl1.push_back(controller_only(model, 1, steps) / follower_steps * 1e9);
      ctrl2.push_back(controller_only(model, 2, steps) / follower_steps * 1e9);
      std::fprintf(stderr, "  %s repeat %d: bare %.0f, replayed %.0f, full 1T %.0f, 2T %.0f ns\n",
                   size.c_str(), r, bare.back(), replay.back(), full1.back(), full2.back());
    }
    const double b = median(bare), rp = median(replay), f1 = median(full1), f2 = median(full2);
    std::printf(
        "| %d | %.0f | %.0f | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f | %.0f | %.0f | %.0f | %ld "
        "|\n",
        n, b, rp, f1, f2, f1 / rp, f2 / rp, f1 / b, f2 / b, median(ctrl1), median(ctrl2),
        memory_per_follower, contacts);
    std::fflush(stdout);
  }
  return 0;
}
