// The obstacle checks (docs/obstacles.md, "The check") find targets inside obstacles and
// doorways through the obstacle index near the leader's path: here they are compared with a
// brute-force computation of the same definitions, which scans every obstacle and every pair
// at every sample, on a field far from the origin with pillars, blocks and walls on the path and
// thousands of pillars around it.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "checks/obstacle_checks.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/compile.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::scene;

// The doorway scene's four followers (a formation 2.2 m wide) behind a leader that weaves
// (sin) through a band of obstacles on a jittered grid, all moved to (5000, -3000), with 2000
// pillars scattered around the band.
Model far_field() {
  Model m = scene("doorway", {{"leader.input", "[\"0.8\", \"0.5*sin(0.7*t)\"]"},
                              {"time.dt", "1e-2"},
                              {"time.duration", "12"}});
  const Vec2 shift(5000, -3000);
  m.leader_start += shift;
  for (Follower& f : m.followers) {
    f.start += shift;
    f.initial_estimate += shift;
  }
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(0, 1);
  m.obstacles.clear();
  for (int gx = 0; gx < 26; ++gx) {
    for (int gy = 0; gy < 14; ++gy) {
      const Vec2 c =
          shift + Vec2(1.0 + 0.45 * gx + 0.1 * unit(random), -3.0 + 0.45 * gy + 0.1 * unit(random));
      const double kind = unit(random);
      if (kind < 0.12) {  // a small block
        const double h = 0.05 + 0.05 * unit(random);
        m.obstacles.push_back(Obstacle::polygon(
            {c + Vec2(-h, -h), c + Vec2(h, -h), c + Vec2(h, h), c + Vec2(-h, h)}));
      } else if (kind < 0.2) {  // a short wall
        m.obstacles.push_back(Obstacle::segment(c - Vec2(0.1, 0.05), c + Vec2(0.1, 0.05)));
      } else if (kind < 0.6) {  // a pillar; the rest of the cells stay open
        m.obstacles.push_back(Obstacle::circle(c, 0.04 + 0.08 * unit(random)));
      }
    }
  }
  while (m.obstacles.size() < 2600) {  // around the band, out of the formation's way
    const Vec2 c = shift + Vec2(-60 + 120 * unit(random), -60 + 120 * unit(random));
    if (c.y() - shift.y() > -6 && c.y() - shift.y() < 6) continue;
    m.obstacles.push_back(Obstacle::circle(c, 0.1));
  }
  m.obstacle_index = ObstacleIndex(m.obstacles, obstacle_cell_size(m));
  validate(m);
  return m;
}

// The definitions of docs/obstacles.md at the check's samples, by scanning everything.
struct BruteForce {
  std::vector<BlockedTarget> blocked;
  std::vector<NarrowDoorway> doorways;
};

BruteForce brute_force(const Model& m) {
  BruteForce out;
  const long steps = m.step_count();
  const long stride = std::max(1L, (steps + kMaxPathSamples - 1) / kMaxPathSamples);
  double reach = 0;
  for (const Follower& f : m.followers) reach = std::max(reach, 2 * (f.offset.norm() + f.extent()));
  std::map<int, std::size_t> listed;
  std::set<std::pair<int, int>> reported;
  Vec2 leader = m.leader_start;
  for (long k = 0; k <= steps; k += stride) {
    const double t = m.time_at(k);
    const double span = static_cast<double>(std::min(stride, std::max(1L, steps - k))) * m.dt;
    const Vec2 u((*m.leader_input.x)(t), (*m.leader_input.y)(t));
    for (int i = 0; i < m.follower_count(); ++i) {
      const Follower& f = m.followers[i];
      for (int o = 0; o < static_cast<int>(m.obstacles.size()); ++o) {
        const Obstacle& ob = m.obstacles[o];
        if (surface_point(ob, leader + f.offset).distance >
            obstacle_contact_distance(ob, f.extent())) {
          continue;
        }
        if (!listed.count(i)) {
          listed[i] = out.blocked.size();
          out.blocked.push_back({i, o, t, 0});
        }
        out.blocked[listed[i]].duration += span;
        break;
      }
    }
    const double speed = u.norm();
    std::vector<std::pair<int, SurfacePoint>> near;
    for (int o = 0; o < static_cast<int>(m.obstacles.size()); ++o) {
      const SurfacePoint sp = surface_point(m.obstacles[o], leader);
      if (sp.distance <= reach) near.push_back({o, sp});
    }
    struct Pair {
      double sum, gap;
      std::pair<int, int> key;
      std::size_t x, y;
    };
    std::vector<Pair> passing;
    for (std::size_t x = 0; x < near.size(); ++x) {
      for (std::size_t y = x + 1; y < near.size(); ++y) {
        const double gap = obstacle_gap(m.obstacles[near[x].first], m.obstacles[near[y].first]);
        const double sum = near[x].second.distance + near[y].second.distance;
        const std::pair<int, int> key = std::minmax(near[x].first, near[y].first);
        if (gap > 0 && sum <= gap + speed * span) passing.push_back({sum, gap, key, x, y});
      }
    }
    std::sort(passing.begin(), passing.end(), [](const Pair& l, const Pair& r) {
      return std::tie(l.sum, l.key) < std::tie(r.sum, r.key);
    });
    for (const Pair& c : passing) {
      const SurfacePoint& sx = near[c.x].second;
      const SurfacePoint& sy = near[c.y].second;
      const Vec2 from = leader - sx.distance * sx.normal;
      const Vec2 to = leader - sy.distance * sy.normal;
      bool crossed = false;
      for (std::size_t z = 0; z < near.size() && !crossed; ++z) {
        crossed = z != c.x && z != c.y &&
                  near[z].second.distance < std::max(sx.distance, sy.distance) &&
                  detail::crosses(m.obstacles[near[z].first], from, to);
      }
      if (crossed) continue;
      const Vec2 across(-u.y() / speed, u.x() / speed);
      double lo = kInfinity, hi = -kInfinity;
      for (const Follower& f : m.followers) {
        lo = std::min(lo, f.offset.dot(across) - f.extent());
        hi = std::max(hi, f.offset.dot(across) + f.extent());
      }
      if (c.gap < hi - lo && reported.insert(c.key).second) {
        out.doorways.push_back({c.key.first, c.key.second, c.gap, hi - lo, t, leader});
      }
      break;
    }
    leader += span * u;
  }
  return out;
}

TEST(ObstacleCheckGrid, TargetsAndDoorwaysFarFromTheOriginMatchABruteForceScan) {
  const Model m = far_field();
  const CheckReport report = check_scene(m);
  const BruteForce expected = brute_force(m);
  // The field is dense enough for both findings, many times over.
  ASSERT_GE(expected.blocked.size(), 4u);
  ASSERT_GE(expected.doorways.size(), 10u);
  ASSERT_EQ(report.blocked_targets.size(), expected.blocked.size());
  for (std::size_t k = 0; k < expected.blocked.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(report.blocked_targets[k].follower, expected.blocked[k].follower);
    EXPECT_EQ(report.blocked_targets[k].obstacle, expected.blocked[k].obstacle);
    EXPECT_EQ(report.blocked_targets[k].first_time, expected.blocked[k].first_time);
    EXPECT_EQ(report.blocked_targets[k].duration, expected.blocked[k].duration);
  }
  ASSERT_EQ(report.narrow_doorways.size(), expected.doorways.size());
  for (std::size_t k = 0; k < expected.doorways.size(); ++k) {
    SCOPED_TRACE(k);
    const NarrowDoorway& got = report.narrow_doorways[k];
    const NarrowDoorway& want = expected.doorways[k];
    EXPECT_EQ(std::make_pair(got.a, got.b), std::make_pair(want.a, want.b));
    EXPECT_EQ(got.gap, want.gap);
    EXPECT_NEAR(got.width, want.width, 1e-12);
    EXPECT_EQ(got.time, want.time);
    EXPECT_EQ(got.where, want.where);
  }
}

}  // namespace
}  // namespace ptnsb
