// ptnsb_batch_bench: environment steps per second (world-steps/s) of a Batch of the paper scene
// (4 followers) or another at W worlds, on 1 and 2 threads, on both plants. Prints a Markdown
// table.
//
//   ptnsb_batch_bench [--steps K] [--repeats R] [--sizes 1,64,1024] [--plants box2d,integrator]
//                     [--threads 1,2] [--scene paper] [--one-step-calls]
//
// --sizes are the world counts, --plants the plants and --threads the thread counts measured;
// --scene a shipped scene or a file (its every world the same).
// --one-step-calls times K calls of Batch::step(1) instead of one Batch::step(K): a learning
// loop's env.step, which python/bench/batch_step_bench.py times from Python in the same way. Each
// cell makes the batch (not timed: compiling the worlds and making their plants), then times one
// Batch::step(K) of every world (K below the scene's step count, so no world ends); medians of R
// repeats, each a new batch. env steps/s is by the wall clock; env steps per CPU-s by the process's
// CPU time (all threads), which a shared machine's other jobs do not inflate: at T threads on T
// free cores, env steps/s would be about T times it.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "ptnsb/runner/batch.hpp"
#include "ptnsb/scene/worlds.hpp"

namespace {

// The process's CPU time (every thread's), s: on a shared machine the wall time also counts the
// time the other jobs had the cores.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timing {
  double wall = 0, cpu = 0;
};

// Wall and CPU seconds of one step(steps), or of `steps` calls of step(1), of a new batch of
// `worlds` worlds of `scene`.
Timing timed_batch(const std::string& scene, int worlds, int threads, ptnsb::BatchPlant plant,
                   long steps, bool one_step_calls) {
  ptnsb::WorldsDef def;
  def.source = scene;
  def.worlds = worlds;
  ptnsb::Batch batch({ptnsb::compile_worlds(def), threads, plant});
  const double cpu_start = cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  long taken = 0;
  if (one_step_calls) {
    for (long k = 0; k < steps; ++k) taken += batch.step(1);
  } else {
    taken = batch.step(steps);
  }
  Timing timing;
  timing.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.cpu = cpu_seconds() - cpu_start;
  if (taken != steps * worlds) std::fprintf(stderr, "a world ended early: %ld steps\n", taken);
  return timing;
}

// The comma-separated items of `list`.
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  for (std::size_t p = 0; p != std::string::npos;) {
    const std::size_t q = list.find(',', p);
    items.push_back(list.substr(p, q == std::string::npos ? q : q - p));
    p = q == std::string::npos ? q : q + 1;
  }
  return items;
}

}  // namespace

int main(int argc, char** argv) {
  ptnsb::bench::Args args;
  args.steps = 1000;
  args.repeats = 1;
  args.sizes = {"1", "64", "1024"};
  std::vector<ptnsb::BatchPlant> plants = {ptnsb::BatchPlant::box2d, ptnsb::BatchPlant::integrator};
  std::vector<int> thread_counts = {1, 2};
  bool one_step_calls = false;
  std::string scene = "paper";
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    bool known = true;
    if (arg == "--plants" && a + 1 < argc) {
      plants.clear();
      for (const std::string& plant : split_list(argv[++a])) {
        if (plant == "box2d") {
          plants.push_back(ptnsb::BatchPlant::box2d);
        } else if (plant == "integrator") {
          plants.push_back(ptnsb::BatchPlant::integrator);
        } else {
          std::fprintf(stderr, "--plants: expected box2d or integrator, got '%s'\n", plant.c_str());
          known = false;
        }
      }
    } else if (arg == "--threads" && a + 1 < argc) {
      thread_counts.clear();
      for (const std::string& t : split_list(argv[++a])) thread_counts.push_back(std::stoi(t));
    } else if (arg == "--scene" && a + 1 < argc) {
      scene = argv[++a];
    } else if (arg == "--one-step-calls") {
      one_step_calls = true;
    } else {
      known = ptnsb::bench::read_shared_option(argc, argv, &a, args);
    }
    if (!known) {
      std::fprintf(stderr,
                   "usage: %s [--steps K] [--repeats R] [--sizes 1,64,1024] "
                   "[--plants box2d,integrator] [--threads 1,2] [--scene paper] "
                   "[--one-step-calls]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "scene %s, %ld steps per world%s, repeats: %d, medians; "
      "env steps/s = world-steps per second of Batch::step\n\n",
      scene.c_str(), args.steps,
      one_step_calls ? " as that many calls of step(1)" : " in one step()", args.repeats);
  std::printf(
      "| plant | worlds | threads | env steps/s | ns per env step | env steps per CPU-s |\n"
      "|---|---|---|---|---|---|\n");
  for (const ptnsb::BatchPlant plant : plants) {
    for (const std::string& size : args.sizes) {
      const int worlds = std::stoi(size);
      for (const int threads : thread_counts) {
        std::vector<double> wall, cpu;
        for (int r = 0; r < args.repeats; ++r) {
          const Timing timing =
              timed_batch(scene, worlds, threads, plant, args.steps, one_step_calls);
          wall.push_back(timing.wall);
          cpu.push_back(timing.cpu);
        }
        const double env_steps = static_cast<double>(worlds) * static_cast<double>(args.steps);
        const double rate = env_steps / ptnsb::bench::median(wall);
        std::printf("| %s | %d | %d | %.3g | %.0f | %.3g |\n",
                    plant == ptnsb::BatchPlant::box2d ? "box2d" : "integrator", worlds, threads,
                    rate, 1e9 / rate, env_steps / ptnsb::bench::median(cpu));
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
