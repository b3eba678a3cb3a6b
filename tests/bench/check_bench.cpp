// Check benchmark: the cost of `ptnsb check` (the scene's compile, with the generated pillars and
// their index, then check_scene()) on pillars-1k with 1e3 to 1e6 pillars, at pillars-1k's density
// (200 in 16 m x 20 m) over a square field that starts 12 m ahead of the swarm, so that the
// leader's 135 m path runs through it. Processor time (std::clock: the machine may be shared),
// medians of repeats, one thread. Not a test:
// `build/release/tests/bench/ptnsb_check_bench [--repeats R] [--counts 1000,10000]` prints a
// Markdown table (docs/obstacles.md); `--print-scene N` prints the scene of N pillars instead
// (the same pillars), for timing another build's `ptnsb check` on it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "ptnsb/scene/scene.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// pillars-1k without its pillars.
std::string swarm_text() {
  const std::string text = read_file(std::string(PTNSB_SCENES_DIR) + "/pillars-1k.yaml");
  return text.substr(0, text.find("  obstacles: {shape: pillars"));
}

// `count` pillars as pillars-1k's, over a square of its density whose near edge is at x = 12.
ptnsb::ObstaclePattern pillars(long count) {
  ptnsb::ObstaclePattern p;
  p.count = static_cast<int>(count);
  p.radius = 0.2;
  const double side = std::sqrt(16.0 * 20.0 / 200.0 * static_cast<double>(count));
  p.size = ptnsb::Vec2(side, side);
  p.center = ptnsb::Vec2(12 + side / 2, 0);
  p.min_gap = 0.6;
  p.clearance = 0.2;
  return p;
}

// The same scene as a file `ptnsb check` reads (the reader takes up to 1e5 generated pillars).
std::string scene_text(long count) {
  const ptnsb::ObstaclePattern p = pillars(count);
  char line[256];
  std::snprintf(line, sizeof line,
                "  obstacles: {shape: pillars, count: %ld, radius: 0.2, box: [%.17g, %.17g], "
                "center: [%.17g, 0], min_gap: 0.6, clearance: 0.2}\n",
                count, p.size.x(), p.size.y(), p.center.x());
  return swarm_text() + line;
}

// What compile() does with the scene's generate.obstacles (the same pillars, seed 1).
ptnsb::Model compile_scene(long count) {
  ptnsb::Model m = ptnsb::load_scene_text(swarm_text(), "check-bench.yaml");
  m.obstacles = ptnsb::generate_obstacles(pillars(count), m.followers, 1);
  m.obstacle_index = ptnsb::ObstacleIndex(m.obstacles, ptnsb::obstacle_cell_size(m));
  ptnsb::validate(m);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  std::vector<long> counts = {1000, 10000, 100000, 1000000};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--repeats" && a + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++a]));
    } else if (arg == "--counts" && a + 1 < argc) {
      counts.clear();
      std::stringstream list(argv[++a]);
      for (std::string item; std::getline(list, item, ',');) counts.push_back(std::stol(item));
    } else if (arg == "--print-scene" && a + 1 < argc) {
      std::fputs(scene_text(std::stol(argv[++a])).c_str(), stdout);
      return 0;
    } else {
      std::fprintf(stderr, "usage: %s [--repeats R] [--counts 1000,10000] [--print-scene N]\n",
                   argv[0]);
      return 2;
    }
  }
  auto seconds = [](std::clock_t from) {
    return static_cast<double>(std::clock() - from) / CLOCKS_PER_SEC;
  };
  std::printf("repeats: %d, 1 thread, processor time, medians\n\n", repeats);
  std::printf(
      "| pillars | compile (s) | check (s) | total (s) | blocked targets | narrow doorways |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const long count : counts) {
    std::vector<double> compile_s, check_s, total_s;
    std::size_t blocked = 0, doorways = 0;
    for (int r = 0; r < repeats; ++r) {
      const std::clock_t start = std::clock();
      const ptnsb::Model model = compile_scene(count);
      compile_s.push_back(seconds(start));
      const std::clock_t checked = std::clock();
      const ptnsb::CheckReport report = ptnsb::check_scene(model);
      check_s.push_back(seconds(checked));
      total_s.push_back(seconds(start));
      blocked = report.blocked_targets.size();
      doorways = report.narrow_doorways.size();
    }
    std::printf("| %ld | %.3f | %.3f | %.3f | %zu | %zu |\n", count, median(compile_s),
                median(check_s), median(total_s), blocked, doorways);
    std::fflush(stdout);
  }
  return 0;
}
