// Solver benchmark: what one solve_safe_velocity() costs (docs/safety.md, "The solver", "Cost").
// Each program is 8 shares of random neighbours (radius 0.1, like the follower's, margin 0.01, in
// random directions at centre distances in [D, D + 0.3]), dt = 1e-3, w_max = 2, a nominal drawn
// in the speed disk and max_speed = 4. The programs are sorted by what the solver did with the
// nominal: kept it (admissible), moved it (feasible), or met no velocity (least violation). Each
// case is timed over up to 1000 of its programs in turn: the median over R repetitions of K
// solves, in ns per solve. Not a test: `ptnsb_solver_bench [--repeats R] [--solves K]` prints a
// Markdown table.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "ptnsb/safety/safe_velocity.hpp"

namespace {

constexpr int kShares = 8;
constexpr double kMaxSpeed = 4;

struct Program {
  std::array<ptnsb::HalfPlane, kShares> shares;
  ptnsb::Vec2 nominal;
};

enum class Outcome { admissible, moved, infeasible };

Program random_program(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), gap(0, 0.3), unit(0, 1);
  Program p;
  for (ptnsb::HalfPlane& share : p.shares) {
    ptnsb::PairConstraintDef def;
    def.radius = def.other_radius = 0.1;
    def.margin = 0.01;
    def.dt = 1e-3;
    def.disturbance = 2;
    const double a = angle(rng), d = def.radius + def.other_radius + def.margin + gap(rng);
    def.other_position = ptnsb::Vec2(d * std::cos(a), d * std::sin(a));
    share = ptnsb::pair_constraint(def);
  }
  const double a = angle(rng), r = kMaxSpeed * std::sqrt(unit(rng));  // uniform in the disk
  p.nominal = ptnsb::Vec2(r * std::cos(a), r * std::sin(a));
  return p;
}

Outcome outcome(const Program& p) {
  const ptnsb::SafeVelocity v = ptnsb::solve_safe_velocity(p.shares, p.nominal, kMaxSpeed);
  if (!v.feasible) return Outcome::infeasible;
  return v.changed ? Outcome::moved : Outcome::admissible;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// ns per solve of `solves` solves of `programs` in turn, the median of `repeats`.
double time_per_solve(const std::vector<Program>& programs, long solves, int repeats) {
  std::vector<double> ns;
  double sink = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < solves; ++k) {
      const Program& p = programs[static_cast<std::size_t>(k) % programs.size()];
      sink += ptnsb::solve_safe_velocity(p.shares, p.nominal, kMaxSpeed).velocity.x();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ns.push_back(seconds / static_cast<double>(solves) * 1e9);
  }
  if (sink == 12345.678) std::printf("%g\n", sink);  // keeps the solves
  return median(ns);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 31;
  long solves = 100000;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++a]));
    } else if (!std::strcmp(argv[a], "--solves") && a + 1 < argc) {
      solves = std::max(1L, std::atol(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: %s [--repeats R] [--solves K]\n", argv[0]);
      return 2;
    }
  }
  // Draw programs until every case has 1000 (or 10^7 draws): least violation is the rarest.
  std::mt19937_64 rng(1);
  std::array<std::vector<Program>, 3> cases;
  std::array<long, 3> counts{};
  for (long draw = 0; draw < 10000000; ++draw) {
    const Program p = random_program(rng);
    const auto k = static_cast<std::size_t>(outcome(p));
    ++counts[k];
    if (cases[k].size() < 1000) cases[k].push_back(p);
    if (std::all_of(cases.begin(), cases.end(), [](const auto& c) { return c.size() == 1000; }))
      break;
  }
  const long draws = counts[0] + counts[1] + counts[2];
  std::printf(
      "%d shares, dt = 1e-3, w_max = 2, max_speed = %g; %ld programs drawn; median of %d "
      "repetitions of %ld solves\n\n",
      kShares, kMaxSpeed, draws, repeats, solves);
  std::printf("| case | per solve (ns) | share of the programs drawn |\n|---|---|---|\n");
  const char* names[] = {"nominal admissible", "nominal moved (feasible)",
                         "infeasible (least violation)"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    if (cases[k].empty()) {
      std::printf("| %s | - | 0 |\n", names[k]);
      continue;
    }
    std::printf("| %s | %.0f | %.3g %% |\n", names[k], time_per_solve(cases[k], solves, repeats),
                100.0 * static_cast<double>(counts[k]) / static_cast<double>(draws));
    std::fflush(stdout);
  }
  return 0;
}
