// The safety layer's math (docs/safety.md): the exact velocity program against brute force, the
// sampled-data guarantee of the pair constraints, the cone projection and degenerate inputs.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {
namespace {

struct Problem {
  std::vector<HalfPlane> constraints;
  Vec2 nominal;
  double max_speed;
};

SafeVelocity solve(const Problem& p) {
  return solve_safe_velocity(p.constraints, p.nominal, p.max_speed);
}

double largest_violation(const std::vector<HalfPlane>& constraints, const Vec2& u) {
  double worst = -kInfinity;
  for (const HalfPlane& h : constraints) worst = std::max(worst, h.offset - h.normal.dot(u));
  return worst;
}

// The relative scale every tolerance below multiplies: the sizes in n.u - b.
double size_of(const HalfPlane& h, const Vec2& u) {
  return 1 + std::abs(h.offset) + u.norm();
}

bool admissible(const Problem& p, const Vec2& u, double tolerance) {
  if (u.norm() > p.max_speed * (1 + tolerance)) return false;
  for (const HalfPlane& h : p.constraints) {
    if (h.normal.dot(u) - h.offset < -tolerance * size_of(h, u)) return false;
  }
  return true;
}

// The points of the line n.u = b at distance `radius` from the origin (none if it misses).
std::vector<Vec2> line_circle(const Vec2& n, double b, double radius) {
  const double length = n.norm();
  if (length == 0 || !std::isfinite(radius)) return {};
  const Vec2 unit = n / length;
  const double offset = b / length;
  const double room = radius * radius - offset * offset;
  if (room < 0) return {};
  const Vec2 foot = offset * unit, along(-unit.y(), unit.x());
  return {foot + std::sqrt(room) * along, foot - std::sqrt(room) * along};
}

// Brute force of the feasible program: the optimum lies in the interior (the nominal), inside an
// edge (the nominal's projection onto a line or onto the circle) or at a vertex (two lines, or a
// line and the circle); the admissible candidate closest to the nominal. O(k^2) candidates.
std::optional<Vec2> brute_force_projection(const Problem& p) {
  std::vector<Vec2> candidates = {p.nominal};
  if (std::isfinite(p.max_speed) && p.nominal.norm() > 0) {
    candidates.push_back(p.nominal * (p.max_speed / p.nominal.norm()));
  }
  const auto& hs = p.constraints;
  for (std::size_t a = 0; a < hs.size(); ++a) {
    const Vec2& n = hs[a].normal;
    candidates.push_back(p.nominal + (hs[a].offset - n.dot(p.nominal)) * n);
    for (const Vec2& q : line_circle(n, hs[a].offset, p.max_speed)) candidates.push_back(q);
    for (std::size_t b = a + 1; b < hs.size(); ++b) {
      Mat2 m;
      m << hs[a].normal.transpose(), hs[b].normal.transpose();
      if (std::abs(m.determinant()) < 1e-12) continue;
      candidates.push_back(m.inverse() * Vec2(hs[a].offset, hs[b].offset));
    }
  }
  std::optional<Vec2> best;
  for (const Vec2& c : candidates) {
    if (!admissible(p, c, 1e-10)) continue;
    if (!best || (c - p.nominal).norm() < (*best - p.nominal).norm()) best = c;
  }
  return best;
}

// Brute force of min over the disk of max_k (b_k - n_k.u): the minimisers' extreme points are
// where three pieces are equal (inside the disk), where two are equal on the circle, or the
// circle's furthest point along one normal. O(k^3) candidates.
double brute_force_least_violation(const Problem& p) {
  const auto& hs = p.constraints;
  std::vector<Vec2> candidates;
  const bool bounded = std::isfinite(p.max_speed);
  for (std::size_t a = 0; a < hs.size(); ++a) {
    if (bounded) candidates.push_back(p.max_speed * hs[a].normal);
    for (std::size_t b = a + 1; b < hs.size(); ++b) {
      for (const Vec2& q :
           line_circle(hs[a].normal - hs[b].normal, hs[a].offset - hs[b].offset, p.max_speed)) {
        candidates.push_back(q);
      }
      for (std::size_t c = b + 1; c < hs.size(); ++c) {
        Eigen::Matrix3d m;
        m << hs[a].normal.transpose(), 1, hs[b].normal.transpose(), 1, hs[c].normal.transpose(), 1;
        if (std::abs(m.determinant()) < 1e-12) continue;
        const Eigen::Vector3d x =
            m.inverse() * Eigen::Vector3d(hs[a].offset, hs[b].offset, hs[c].offset);
        candidates.push_back(x.head<2>());
      }
    }
  }
  double best = kInfinity;
  for (const Vec2& c : candidates) {
    if (c.norm() > p.max_speed * (1 + 1e-12)) continue;
    best = std::min(best, largest_violation(hs, c));
  }
  return best;
}

Vec2 unit(double angle) {
  return {std::cos(angle), std::sin(angle)};
}

// Random programs: k in [0, max_k] unit normals, offsets in [-1.5, 1.5], nominal in [-3, 3]^2,
// no speed limit one time in three, else a limit in [0.5, 3]. About half are infeasible.
Problem random_problem(std::mt19937_64& rng, int max_k) {
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), offset(-1.5, 1.5),
      coordinate(-3, 3), speed(0.5, 3);
  Problem p;
  const int k = std::uniform_int_distribution<int>(0, max_k)(rng);
  for (int i = 0; i < k; ++i) p.constraints.push_back({unit(angle(rng)), offset(rng)});
  p.nominal = Vec2(coordinate(rng), coordinate(rng));
  p.max_speed = std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? kInfinity : speed(rng);
  return p;
}

struct Counts {
  int feasible = 0, infeasible = 0;
};

// Solves `trials` random programs and checks them against brute force; returns how many of each.
Counts check_against_brute_force(std::uint64_t seed, int trials, int max_k) {
  std::mt19937_64 rng(seed);
  Counts counts;
  for (int trial = 0; trial < trials; ++trial) {
    const Problem p = random_problem(rng, max_k);
    const SafeVelocity s = solve(p);
    const Vec2& u = s.velocity;
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", k " << p.constraints.size());
    EXPECT_TRUE(std::isfinite(u.x()) && std::isfinite(u.y()));
    EXPECT_LE(u.norm(), p.max_speed);  // the speed disk, exactly
    EXPECT_EQ(s.changed, u != p.nominal);
    if (s.feasible) {
      ++counts.feasible;
      EXPECT_EQ(s.violation, 0);
      for (const HalfPlane& h : p.constraints) {
        EXPECT_GE(h.normal.dot(u) - h.offset, -1e-9 * size_of(h, u));
      }
      const std::optional<Vec2> reference = brute_force_projection(p);
      EXPECT_TRUE(reference.has_value()) << "the solver found a point brute force did not";
      if (!reference) continue;
      const double distance = (u - p.nominal).norm(), best = (*reference - p.nominal).norm();
      EXPECT_NEAR(distance, best, 1e-9 * (1 + best));
      EXPECT_NEAR((u - *reference).norm(), 0, 1e-6);
    } else {
      ++counts.infeasible;
      const double least = brute_force_least_violation(p);
      EXPECT_GT(least, 0) << "brute force found the program feasible";
      EXPECT_NEAR(s.violation, least, 1e-9 * (1 + least));
      EXPECT_NEAR(largest_violation(p.constraints, u), s.violation, 1e-12 * (1 + least));
      EXPECT_GE(s.active, 1);
      // Among the least violating velocities, the one closest to the nominal. (Where the set is
      // one point on the speed circle, widening it by 1e-12 moves the answer by ~sqrt(1e-12).)
      Problem least_violating = p;
      for (HalfPlane& h : least_violating.constraints) h.offset -= least + 1e-12 * (1 + least);
      const std::optional<Vec2> closest = brute_force_projection(least_violating);
      EXPECT_TRUE(closest.has_value());
      if (closest) {
        EXPECT_NEAR((u - *closest).norm(), 0, 1e-5);
      }
    }
  }
  return counts;
}

TEST(SafeVelocity, MatchesBruteForceOnRandomPrograms) {
  const Counts counts = check_against_brute_force(20240611, 6000, 10);
  // Both branches must actually be exercised.
  EXPECT_GT(counts.feasible, 1500);
  EXPECT_GT(counts.infeasible, 1500);
}

TEST(SafeVelocity, MatchesBruteForceAboveTheStackCapacity) {
  // 17..40 constraints take the heap path; offsets are mostly loose so many stay feasible.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), offset(-3, 0.3);
  int feasible = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Problem p{{}, Vec2(std::cos(trial), std::sin(3.0 * trial)) * 2, trial % 2 ? 2.5 : kInfinity};
    const int k = 17 + trial % 24;
    for (int i = 0; i < k; ++i) p.constraints.push_back({unit(angle(rng)), offset(rng)});
    const SafeVelocity s = solve(p);
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    if (s.feasible) {
      ++feasible;
      const std::optional<Vec2> reference = brute_force_projection(p);
      ASSERT_TRUE(reference.has_value());
      EXPECT_NEAR((s.velocity - *reference).norm(), 0, 1e-6);
    } else {
      EXPECT_NEAR(s.violation, brute_force_least_violation(p), 1e-9);
    }
  }
  EXPECT_GT(feasible, 50);
}

TEST(SafeVelocity, ConstraintOrderDoesNotMatter) {
  std::mt19937_64 rng(99);
  int infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Problem p = random_problem(rng, 10);
    const SafeVelocity first = solve(p);
    infeasible += !first.feasible;
    for (int shuffle = 0; shuffle < 4; ++shuffle) {
      std::shuffle(p.constraints.begin(), p.constraints.end(), rng);
      const SafeVelocity again = solve(p);
      ASSERT_NEAR((again.velocity - first.velocity).norm(), 0, 1e-9 * (1 + first.velocity.norm()))
          << "trial " << trial;
      ASSERT_EQ(again.feasible, first.feasible) << "trial " << trial;
    }
  }
  EXPECT_GT(infeasible, 500);  // the least-violation tie-break is order-free too
}

TEST(SafeVelocity, NominalThatMeetsEverythingIsReturnedUnchanged) {
  const HalfPlane constraints[] = {{Vec2(1, 0), -1}, {Vec2(0, 1), 0.5}};
  const SafeVelocity s = solve_safe_velocity(constraints, Vec2(0.25, 0.75), 1);
  EXPECT_EQ(s.velocity, Vec2(0.25, 0.75));
  EXPECT_FALSE(s.changed);
  EXPECT_TRUE(s.feasible);
  EXPECT_EQ(s.active, 0);
  const SafeVelocity none = solve_safe_velocity({}, Vec2(3, 4), 2.5);  // only the speed limit
  EXPECT_NEAR((none.velocity - Vec2(1.5, 2)).norm(), 0, 1e-15);
  EXPECT_TRUE(none.changed);
}

TEST(SafeVelocity, UnboundedLeastViolationFarFromTheOriginIsExact) {
  // A thin wedge: the least-violating point is at y ~ 1/(2 sin 1e-6), far outside the first
  // working bound, so the unbounded case must grow it rather than settle on a disk's edge.
  const double e = 1e-6;
  const std::vector<HalfPlane> constraints = {
      {Vec2(1, 0), 0}, {unit(std::numbers::pi - e), 1}, {unit(std::numbers::pi + e), 0}};
  const Problem p{constraints, Vec2::Zero(), kInfinity};
  const SafeVelocity s = solve(p);
  ASSERT_FALSE(s.feasible);
  const double least = brute_force_least_violation(p);
  EXPECT_NEAR(s.violation, least, 1e-9);
  EXPECT_GT(s.velocity.norm(), 1e5);
  // A huge but finite limit gives the same answer.
  const SafeVelocity limited = solve_safe_velocity(constraints, Vec2::Zero(), 1e8);
  EXPECT_NEAR((limited.velocity - s.velocity).norm(), 0, 1e-6 * s.velocity.norm());
}

// Followers i (index 0) and j (index 1) apart by d along a random direction, each solving its own
// program with its share, then both stepped with the worst disturbance, w = w_max towards the
// other (and, separately, a random one of the same norm): the new distance is >= D, and indeed
// >= D + (1 - mean kappa) (d - D). One trial in two gives the followers their own w_max and kappa.
void check_one_step_guarantee(double dt, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1), angle(0, 2 * std::numbers::pi);
  int pushed_out = 0, in_band = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double r_i = 0.05 + 0.5 * uniform(rng), r_j = 0.05 + 0.5 * uniform(rng);
    const double margin = 0.05 * uniform(rng), w_max_i = 2 * uniform(rng);
    const double kappa_i = trial % 3 == 0 ? 1.0 : 0.05 + 0.95 * uniform(rng);
    const bool own_bounds = trial % 2 == 1;
    const double w_max_j = own_bounds ? 2 * uniform(rng) : w_max_i;
    const double kappa_j = own_bounds ? 0.05 + 0.95 * uniform(rng) : kappa_i;
    const double D = r_i + r_j + margin, band = dt * (w_max_i + w_max_j);
    double d = 3 * D * uniform(rng);
    if (trial % 7 == 0) d = D + band * uniform(rng);  // the band where 0 is not enough
    if (trial % 11 == 0) d = 0;                       // coincident centres
    if (trial % 13 == 0) d = D;
    const Vec2 n = unit(angle(rng));
    const Vec2 p_i = Vec2(20 * uniform(rng) - 10, 20 * uniform(rng) - 10), p_j = p_i - d * n;
    // Nominal commands up to 5 m/s, half of them straight at each other.
    Vec2 nominal_i = 5 * uniform(rng) * unit(angle(rng)),
         nominal_j = 5 * uniform(rng) * unit(angle(rng));
    if (trial % 4 < 2) {
      nominal_i = -5 * uniform(rng) * n;
      nominal_j = 5 * uniform(rng) * n;
    }
    const HalfPlane share_i = pair_constraint({.position = p_i,
                                               .other_position = p_j,
                                               .radius = r_i,
                                               .other_radius = r_j,
                                               .margin = margin,
                                               .dt = dt,
                                               .disturbance = w_max_i,
                                               .index = 0,
                                               .other_index = 1,
                                               .kappa = kappa_i});
    const HalfPlane share_j = pair_constraint({.position = p_j,
                                               .other_position = p_i,
                                               .radius = r_j,
                                               .other_radius = r_i,
                                               .margin = margin,
                                               .dt = dt,
                                               .disturbance = w_max_j,
                                               .index = 1,
                                               .other_index = 0,
                                               .kappa = kappa_j});
    const SafeVelocity u_i = solve_safe_velocity({&share_i, 1}, nominal_i);
    const SafeVelocity u_j = solve_safe_velocity({&share_j, 1}, nominal_j);
    ASSERT_TRUE(u_i.feasible && u_j.feasible);
    const Vec2 towards_j = -share_i.normal;  // also right for coincident centres
    const double mean_kappa = d > D ? (kappa_i + kappa_j) / 2 : 1;
    const double bound = D + (1 - mean_kappa) * (d - D);
    const Vec2 w_random_i = w_max_i * unit(angle(rng)), w_random_j = w_max_j * unit(angle(rng));
    for (const auto& [w_i, w_j] : {std::pair{Vec2(w_max_i * towards_j), Vec2(-w_max_j * towards_j)},
                                   std::pair{w_random_i, w_random_j}}) {
      const Vec2 next_i = p_i + dt * (u_i.velocity + w_i), next_j = p_j + dt * (u_j.velocity + w_j);
      ASSERT_GE((next_i - next_j).norm(), bound - 1e-12 * D)
          << "trial " << trial << ": d " << d << ", D " << D << ", dt " << dt;
    }
    pushed_out += d < D;
    in_band += d >= D && d < D + band;
  }
  EXPECT_GT(pushed_out, 2000);
  EXPECT_GT(in_band, 1000);
}

TEST(PairConstraint, OneStepKeepsThePairApartAtDt1e2) {
  check_one_step_guarantee(1e-2, 1);
}
TEST(PairConstraint, OneStepKeepsThePairApartAtDt1e4) {
  check_one_step_guarantee(1e-4, 2);
}

TEST(PairConstraint, OneStepKeepsASwarmApart) {
  // Eight followers in a crowd, each with its shares against every other and a nominal pulling it
  // to the centre; when every program is feasible, no pair ends closer than D after a step with
  // arbitrary disturbances of norm w_max.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(0, 1), angle(0, 2 * std::numbers::pi);
  const double dt = 1e-2, w_max = 1, radius = 0.2, margin = 0.02, D = 2 * radius + margin;
  int feasible_steps = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Vec2> p;
    while (p.size() < 8) {
      const Vec2 q(2.4 * uniform(rng), 2.4 * uniform(rng));
      if (std::all_of(p.begin(), p.end(), [&](const Vec2& o) { return (q - o).norm() >= D; })) {
        p.push_back(q);
      }
    }
    std::vector<Vec2> u(p.size());
    bool all_feasible = true;
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::vector<HalfPlane> shares;
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (j == i) continue;
        shares.push_back(pair_constraint({.position = p[i],
                                          .other_position = p[j],
                                          .radius = radius,
                                          .other_radius = radius,
                                          .margin = margin,
                                          .dt = dt,
                                          .disturbance = w_max,
                                          .index = static_cast<int>(i),
                                          .other_index = static_cast<int>(j),
                                          .kappa = 0.5}));
      }
      const SafeVelocity s = solve_safe_velocity(shares, 3 * (Vec2(1.2, 1.2) - p[i]), 4);
      all_feasible = all_feasible && s.feasible;
      u[i] = s.velocity;
    }
    if (!all_feasible) continue;
    ++feasible_steps;
    std::vector<Vec2> next(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      next[i] = p[i] + dt * (u[i] + w_max * unit(angle(rng)));
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        ASSERT_GE((next[i] - next[j]).norm(), D * (1 - 1e-12)) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(feasible_steps, 400);
}

TEST(PairConstraint, ZeroCommandIsFeasibleOutsideTheBand) {
  // d >= D + 2 dt w_max / kappa for every neighbour: every offset is <= 0 (to round-off), so 0 is
  // admissible, and a velocity exists for any nominal within any speed limit.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(0, 1), angle(0, 2 * std::numbers::pi);
  for (const double dt : {1e-2, 1e-4}) {
    for (int trial = 0; trial < 2000; ++trial) {
      const double w_max = 2 * uniform(rng), kappa = trial % 2 ? 1.0 : 0.05 + 0.95 * uniform(rng);
      const Vec2 p_i(uniform(rng), uniform(rng));
      std::vector<HalfPlane> shares;
      for (int j = 1; j <= 8; ++j) {
        const double r_i = 0.3, r_j = 0.1 + 0.4 * uniform(rng), margin = 0.01;
        const double band = 2 * dt * w_max / kappa;
        const double d = r_i + r_j + margin + (j == 1 ? band : band + uniform(rng));
        shares.push_back(pair_constraint({.position = p_i,
                                          .other_position = p_i - d * unit(angle(rng)),
                                          .radius = r_i,
                                          .other_radius = r_j,
                                          .margin = margin,
                                          .dt = dt,
                                          .disturbance = w_max,
                                          .index = 0,
                                          .other_index = j,
                                          .kappa = kappa}));
        // (d - D) carries d's round-off, ~1e-16 m, which the offset divides by 2 dt.
        ASSERT_LE(shares.back().offset, 1e-10);
      }
      const SafeVelocity still = solve_safe_velocity(shares, Vec2::Zero(), 0.5);
      ASSERT_TRUE(still.feasible) << "trial " << trial;
      ASSERT_LE(still.velocity.norm(), 1e-10);
      const Vec2 nominal = 10 * uniform(rng) * unit(angle(rng));
      const SafeVelocity moving = solve_safe_velocity(shares, nominal, 0.1 + uniform(rng));
      ASSERT_TRUE(moving.feasible) << "trial " << trial;
      ASSERT_TRUE(std::isfinite(moving.velocity.norm()));
    }
  }
  // Strictly outside the band the zero command is returned as is.
  const HalfPlane share = pair_constraint({.position = Vec2(0, 0),
                                           .other_position = Vec2(1, 0),
                                           .radius = 0.2,
                                           .other_radius = 0.2,
                                           .margin = 0.1,
                                           .dt = 1e-2,
                                           .disturbance = 1,
                                           .index = 0,
                                           .other_index = 1});
  const SafeVelocity s = solve_safe_velocity({&share, 1}, Vec2::Zero(), 0);
  EXPECT_TRUE(s.feasible);
  EXPECT_FALSE(s.changed);
  // Inside the band it is not: the pair must separate actively.
  const HalfPlane close = pair_constraint({.position = Vec2(0, 0),
                                           .other_position = Vec2(0.51, 0),
                                           .radius = 0.2,
                                           .other_radius = 0.2,
                                           .margin = 0.1,
                                           .dt = 1e-2,
                                           .disturbance = 1,
                                           .index = 0,
                                           .other_index = 1});
  EXPECT_GT(close.offset, 0);
  EXPECT_FALSE(solve_safe_velocity({&close, 1}, Vec2::Zero(), 0).feasible);
}

TEST(PairConstraint, FarNeighboursAreImpliedByTheSpeedLimit) {
  // Beyond d = D + 2 dt (max_speed + w_max) / kappa every velocity within the limit meets the
  // share, so the stage may leave such neighbours out.
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> uniform(0, 1), angle(0, 2 * std::numbers::pi);
  for (int trial = 0; trial < 20000; ++trial) {
    const double dt = trial % 2 ? 1e-2 : 1e-4, w_max = 2 * uniform(rng), speed = 5 * uniform(rng);
    const double kappa = 0.05 + 0.95 * uniform(rng), D = 0.5;
    const double reach = D + 2 * dt * (speed + w_max) / kappa;
    const double d = reach * (1 + 1e-12) + (trial % 3 ? uniform(rng) : 0);
    const HalfPlane share = pair_constraint({.position = Vec2::Zero(),
                                             .other_position = -d * unit(angle(rng)),
                                             .radius = 0.2,
                                             .other_radius = 0.2,
                                             .margin = 0.1,
                                             .dt = dt,
                                             .disturbance = w_max,
                                             .index = 0,
                                             .other_index = 1,
                                             .kappa = kappa});
    const Vec2 u = speed * std::sqrt(uniform(rng)) * unit(angle(rng));
    ASSERT_GE(share.normal.dot(u), share.offset) << "trial " << trial;
  }
}

TEST(PairConstraint, FormulaMirrorAndCoincidentCentres) {
  const Vec2 p_i(1, 2), p_j(4, 6);  // d = 5
  const PairConstraintDef pair{.position = p_i,
                               .other_position = p_j,
                               .radius = 1,
                               .other_radius = 1.5,
                               .margin = 0.5,
                               .dt = 0.1,
                               .disturbance = 0.25,
                               .index = 3,
                               .other_index = 7,
                               .kappa = 0.5};
  const HalfPlane i = pair_constraint(pair);
  const HalfPlane j = pair_constraint(pair.mirrored());
  // mirrored() is the same pair written from j's side.
  const HalfPlane j_by_hand = pair_constraint({.position = p_j,
                                               .other_position = p_i,
                                               .radius = 1.5,
                                               .other_radius = 1,
                                               .margin = 0.5,
                                               .dt = 0.1,
                                               .disturbance = 0.25,
                                               .index = 7,
                                               .other_index = 3,
                                               .kappa = 0.5});
  EXPECT_EQ(j.normal, j_by_hand.normal);
  EXPECT_EQ(j.offset, j_by_hand.offset);
  EXPECT_NEAR((i.normal - Vec2(-0.6, -0.8)).norm(), 0, 1e-15);
  EXPECT_NEAR(i.offset, -0.5 * (5 - 3) / 0.2 + 0.25, 1e-12);
  EXPECT_EQ(j.normal, Vec2(-i.normal));  // bitwise mirror
  EXPECT_EQ(j.offset, i.offset);
  // Overlapping: kappa is ignored, the push-out is full.
  const HalfPlane overlap = pair_constraint({.position = p_i,
                                             .other_position = p_j,
                                             .radius = 3,
                                             .other_radius = 2,
                                             .margin = 0,
                                             .dt = 0.1,
                                             .disturbance = 0.25,
                                             .index = 3,
                                             .other_index = 7,
                                             .kappa = 0.5});
  EXPECT_NEAR(overlap.offset, -(5 - 5) / 0.2 + 0.25, 1e-12);
  const HalfPlane deep = pair_constraint({.position = p_i,
                                          .other_position = p_j,
                                          .radius = 3,
                                          .other_radius = 3,
                                          .margin = 0,
                                          .dt = 0.1,
                                          .disturbance = 0.25,
                                          .index = 3,
                                          .other_index = 7,
                                          .kappa = 0.1});
  EXPECT_NEAR(deep.offset, (6 - 5) / 0.2 + 0.25, 1e-12);
  // Coincident: opposite axes by index, full push-out.
  const HalfPlane low = pair_constraint({.position = p_i,
                                         .other_position = p_i,
                                         .radius = 1,
                                         .other_radius = 1,
                                         .margin = 0,
                                         .dt = 0.1,
                                         .disturbance = 0,
                                         .index = 2,
                                         .other_index = 5});
  const HalfPlane high = pair_constraint({.position = p_i,
                                          .other_position = p_i,
                                          .radius = 1,
                                          .other_radius = 1,
                                          .margin = 0,
                                          .dt = 0.1,
                                          .disturbance = 0,
                                          .index = 5,
                                          .other_index = 2});
  EXPECT_EQ(low.normal, Vec2(1, 0));
  EXPECT_EQ(high.normal, Vec2(-1, 0));
  EXPECT_NEAR(low.offset, 2 / 0.2, 1e-12);
  EXPECT_EQ(high.offset, low.offset);
}

TEST(ProjectToCone, IdempotentAndInsideTheCone) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), coordinate(-2, 2);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Vec2> normals;
    const int k = trial % 5;
    for (int i = 0; i < k; ++i) normals.push_back((0.5 + trial % 3) * unit(angle(rng)));
    const Vec2 v(coordinate(rng), coordinate(rng));
    const Vec2 once = project_to_cone(normals, v), twice = project_to_cone(normals, once);
    ASSERT_NEAR((twice - once).norm(), 0, 1e-12 * (1 + v.norm())) << "trial " << trial;
    for (const Vec2& n : normals) ASSERT_GE(n.dot(once), -1e-12 * n.norm() * (1 + v.norm()));
    // Nothing in the cone is closer: compare with the cone's edge rays and the apex.
    double best = v.norm();
    const auto consider = [&](const Vec2& x) {
      for (const Vec2& n : normals) {
        if (n.dot(x) < -1e-12 * n.norm() * (1 + x.norm())) return;
      }
      best = std::min(best, (x - v).norm());
    };
    consider(v);
    for (const Vec2& n : normals) {
      const Vec2 edge = Vec2(-n.y(), n.x()).normalized();
      consider(std::max(0.0, edge.dot(v)) * edge);
      consider(std::max(0.0, -edge.dot(v)) * -edge);
    }
    ASSERT_NEAR((once - v).norm(), best, 1e-9 * (1 + v.norm())) << "trial " << trial;
  }
}

TEST(ProjectToCone, ZeroWhenTheNormalsOppose) {
  const Vec2 v(0.3, -2);
  // Normals that positively span the plane: the cone is {0}.
  const Vec2 spanning[] = {unit(0.1), unit(0.1 + 2 * std::numbers::pi / 3),
                           unit(0.1 + 4 * std::numbers::pi / 3)};
  EXPECT_EQ(project_to_cone(spanning, v), Vec2::Zero());
  const Vec2 axes[] = {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 2), Vec2(0, -3)};
  EXPECT_EQ(project_to_cone(axes, v), Vec2::Zero());
  // A velocity straight against its only normal projects to 0 as well.
  const Vec2 against[] = {Vec2(0.6, 0.8)};
  EXPECT_NEAR(project_to_cone(against, Vec2(-1.2, -1.6)).norm(), 0, 1e-15);
  // Two opposite normals leave a line, not {0}: the projection onto it.
  const Vec2 opposite[] = {Vec2(1, 0), Vec2(-1, 0)};
  EXPECT_NEAR((project_to_cone(opposite, v) - Vec2(0, -2)).norm(), 0, 1e-15);
  // No normals, or only zero ones: v itself.
  const Vec2 zeros[] = {Vec2::Zero()};
  EXPECT_EQ(project_to_cone({}, v), v);
  EXPECT_EQ(project_to_cone(zeros, v), v);
}

bool finite(const SafeVelocity& s) {
  return std::isfinite(s.velocity.x()) && std::isfinite(s.velocity.y()) &&
         std::isfinite(s.violation);
}

TEST(SafeVelocity, DegenerateInputsStayFinite) {
  const Vec2 n(0.6, 0.8);
  // Parallel, same side: the tighter one wins.
  const HalfPlane parallel[] = {{n, 1}, {n, 2}, {n, 1.5}};
  SafeVelocity s = solve_safe_velocity(parallel, Vec2::Zero());
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_NEAR((s.velocity - 2 * n).norm(), 0, 1e-14);
  EXPECT_EQ(s.active, 1);
  // Opposite and consistent: a strip; opposite and inconsistent: the middle, violation (1+2)/2.
  const HalfPlane strip[] = {{n, -1}, {-n, -1}};
  s = solve_safe_velocity(strip, 3 * n);
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_NEAR((s.velocity - n).norm(), 0, 1e-14);
  const HalfPlane clash[] = {{n, 1}, {-n, 2}};
  s = solve_safe_velocity(clash, Vec2(-0.8, 0.6));
  EXPECT_TRUE(finite(s));
  EXPECT_FALSE(s.feasible);
  EXPECT_NEAR(s.violation, 1.5, 1e-12);
  EXPECT_NEAR((s.velocity - Vec2(-0.8, 0.6) + 0.5 * n).norm(), 0, 1e-9);  // the closest such point
  EXPECT_EQ(s.active, 2);
  // An equality (both sides), duplicated many times, past the stack capacity.
  std::vector<HalfPlane> duplicates;
  for (int i = 0; i < 20; ++i) {
    duplicates.push_back({n, 0.5});
    duplicates.push_back({-n, -0.5});
  }
  s = solve_safe_velocity(duplicates, Vec2(1, -1), 2);
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_NEAR(n.dot(s.velocity), 0.5, 1e-14);
  EXPECT_EQ(s.active, 40);
  // Zero nominal; max_speed = 0 (feasible and not); max_speed negative or NaN.
  const HalfPlane loose[] = {{n, -1}}, tight[] = {{n, 1}};
  s = solve_safe_velocity(tight, Vec2::Zero());
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_NEAR((s.velocity - n).norm(), 0, 1e-15);
  s = solve_safe_velocity(loose, Vec2(1, 1), 0);
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_EQ(s.velocity, Vec2::Zero());
  s = solve_safe_velocity(tight, Vec2(1, 1), 0);
  EXPECT_TRUE(finite(s));
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.velocity, Vec2::Zero());
  EXPECT_EQ(s.violation, 1);
  for (const double bad_speed : {-1.0, std::nan("")}) {
    s = solve_safe_velocity(tight, Vec2(1, 1), bad_speed);
    EXPECT_TRUE(finite(s));
    EXPECT_EQ(s.velocity, Vec2::Zero());
  }
  // A line that meets another only beyond the range of doubles (rate 1e-300): no NaN.
  const HalfPlane overflow[] = {{Vec2(1, 0), 1}, {Vec2(-1, 1e-300), 1e10}};
  s = solve_safe_velocity(overflow, Vec2::Zero());
  EXPECT_TRUE(finite(s));
  s = solve_safe_velocity(overflow, Vec2::Zero(), 5);
  EXPECT_TRUE(finite(s));
  EXPECT_LE(s.velocity.norm(), 5);
  // An answer beyond the range of doubles (y >= 1e10 x with x >= 1e300): stand still, finite.
  const HalfPlane beyond[] = {{Vec2(1, 0), 1e300}, {Vec2(-1, 1e-10), 0}};
  s = solve_safe_velocity(beyond, Vec2::Zero());
  EXPECT_TRUE(finite(s));
  // Opposite normals from cos/sin, so not bitwise opposite: a clash whose least-violating set is
  // a line up to round-off. Within a speed limit the answer is its point closest to the nominal,
  // not a far end of it. (With no limit the data are, exactly, feasible: the two lines meet
  // ~1e16 away, and that is the answer.)
  const HalfPlane almost_opposite[] = {{unit(0.3), 1}, {unit(0.3 + std::numbers::pi), 1}};
  const Vec2 along = unit(0.3 + std::numbers::pi / 2);
  s = solve_safe_velocity(almost_opposite, 2 * along, 10);
  EXPECT_TRUE(finite(s));
  EXPECT_FALSE(s.feasible);
  EXPECT_NEAR(s.violation, 1, 1e-12);
  EXPECT_NEAR((s.velocity - 2 * along).norm(), 0, 1e-9);
  s = solve_safe_velocity(almost_opposite, 2 * along);
  EXPECT_TRUE(finite(s) && s.feasible);
  EXPECT_GT(s.velocity.norm(), 1e15);
  // A zero normal: unmeetable with a positive offset, ignored otherwise.
  const HalfPlane zero_normal[] = {{Vec2::Zero(), 2}, {n, 1}};
  s = solve_safe_velocity(zero_normal, Vec2::Zero());
  EXPECT_TRUE(finite(s));
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.violation, 2);
  EXPECT_NEAR((s.velocity - n).norm(), 0, 1e-15);
  const HalfPlane harmless[] = {{Vec2::Zero(), -2}, {n, 1}};
  EXPECT_TRUE(solve_safe_velocity(harmless, Vec2::Zero()).feasible);
  // Non-finite data: stand still, report it.
  const HalfPlane not_a_number[] = {{n, std::nan("")}};
  s = solve_safe_velocity(not_a_number, Vec2(1, 0));
  EXPECT_EQ(s.velocity, Vec2::Zero());
  EXPECT_FALSE(s.feasible);
  EXPECT_TRUE(std::isfinite(s.velocity.norm()));
}

TEST(SafeVelocity, ScalesWithTheData) {
  // The program is positively homogeneous: scaling offsets, nominal and limit by c scales the
  // answer by c, over the whole range of doubles. Bitwise for powers of two (the solver rescales
  // by one); for decimal c the data's own round-off moves the answer, by up to ~sqrt(1e-16) where
  // a constraint line is tangent to the speed disk.
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 500; ++trial) {
    const Problem p = random_problem(rng, 6);
    const SafeVelocity base = solve(p);
    for (const double c : {0x1p-900, 0x1p900, 1e-200, 1e200}) {
      Problem scaled = p;
      for (HalfPlane& h : scaled.constraints) h.offset *= c;
      scaled.nominal *= c;
      scaled.max_speed *= c;
      const SafeVelocity s = solve(scaled);
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", c " << c);
      ASSERT_TRUE(finite(s));
      if (std::ilogb(c) == std::log2(c)) {
        ASSERT_EQ(s.velocity, Vec2(c * base.velocity));
        ASSERT_EQ(s.feasible, base.feasible);
        ASSERT_EQ(s.violation, c * base.violation);
        ASSERT_EQ(s.active, base.active);
      } else {
        ASSERT_NEAR((s.velocity / c - base.velocity).norm(), 0, 1e-6 * (1 + base.velocity.norm()));
      }
    }
  }
}

TEST(RotateRight, RotatesClockwise) {
  EXPECT_NEAR((rotate_right(Vec2(1, 0), std::numbers::pi / 2) - Vec2(0, -1)).norm(), 0, 1e-15);
  EXPECT_NEAR((rotate_right(Vec2(0, 2), std::numbers::pi / 2) - Vec2(2, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((rotate_right(Vec2(1, 1), -std::numbers::pi / 4) - Vec2(0, std::sqrt(2.0))).norm(), 0,
              1e-15);
  EXPECT_EQ(rotate_right(Vec2(0.3, -0.7), 0), Vec2(0.3, -0.7));
}

}  // namespace
}  // namespace ptnsb
