// Scaling: neighbour queries against brute force, threads that change nothing, procedural
// scenes, and the 1k swarm closed loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <limits>
#include <random>
#include <set>

#include "base/thread_pool.hpp"
#include "ptnsb/controller/reference.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

// Every follower's within-R set and nearest neighbour, by brute force and by the grid (searched
// from scratch, and from a first guess).
void expect_grid_matches_brute_force(const std::vector<Vec2>& points, double R) {
  NeighbourGrid grid;
  grid.build(points, R);
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const NeighbourGrid::Nearest fast = grid.nearest(i);
    const NeighbourGrid::Nearest slow = reference::nearest_brute_force(points, i);
    ASSERT_EQ(fast.index, slow.index) << "point " << i;
    ASSERT_EQ(fast.distance, slow.distance) << "point " << i;
    // The scan the controller uses for a few followers: the grid's answer, bit for bit.
    const NeighbourGrid::Nearest scanned = nearest_by_scan(points, i);
    ASSERT_EQ(scanned.index, fast.index) << "point " << i;
    ASSERT_EQ(scanned.distance, fast.distance) << "point " << i;
    // Searched from a guess (none, itself, the answer, the second to fifth nearest, a neighbour in
    // index, a far one): the same point and distance, ties to the lowest index too (the lattices
    // below are full of ties).
    std::vector<int> by_distance;
    for (int j = 0; j < n; ++j) {
      if (j != i) by_distance.push_back(j);
    }
    std::sort(by_distance.begin(), by_distance.end(), [&](int a, int b) {
      return (points[a] - points[i]).squaredNorm() < (points[b] - points[i]).squaredNorm();
    });
    std::vector<int> hints = {-1, i, slow.index, (i + 1) % n, (i * 7919 + 13) % n, n - 1 - i};
    for (std::size_t r = 1; r < 5 && r < by_distance.size(); ++r) hints.push_back(by_distance[r]);
    for (int hint : hints) {
      const NeighbourGrid::Nearest guided = grid.nearest(i, hint);
      ASSERT_EQ(guided.index, slow.index) << "point " << i << " from " << hint;
      ASSERT_EQ(guided.distance, slow.distance) << "point " << i << " from " << hint;
    }
    std::set<int> within, expected;
    grid.for_each_within(i, R, [&](int j, double d) {
      EXPECT_EQ(d, (points[j] - points[i]).norm());
      within.insert(j);
    });
    for (int j = 0; j < n; ++j) {
      if (j != i && (points[j] - points[i]).norm() <= R) expected.insert(j);
    }
    ASSERT_EQ(within, expected) << "point " << i;
  }
}

TEST(NeighbourGrid, AgreesWithBruteForceOnRandomSets) {
  std::mt19937_64 random(42);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(random() % 400);
    const double side = 0.1 + static_cast<double>(random() % 1000) / 50.0;
    std::uniform_real_distribution<double> coordinate(-side, side);
    std::vector<Vec2> points;
    for (int i = 0; i < n; ++i) points.emplace_back(coordinate(random), coordinate(random));
    if (trial % 3 == 0 && n > 2) points[1] = points[0];  // coincident points
    expect_grid_matches_brute_force(points, 0.5);
  }
}

TEST(NeighbourGrid, AgreesWithBruteForceAtExactlyR) {
  // A lattice of pitch exactly R (0.5 and its multiples are exact in binary): every neighbour is at
  // distance exactly R, on a cell boundary; plus points exactly R apart along a diagonal-free line.
  std::vector<Vec2> points;
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 15; ++x) points.emplace_back(0.5 * x - 3.0, 0.5 * y + 1.0);
  }
  expect_grid_matches_brute_force(points, 0.5);
  std::vector<Vec2> line;
  for (int k = 0; k < 50; ++k) line.emplace_back(0.25 * k, -2.0);
  expect_grid_matches_brute_force(line, 0.5);
  // A sparse cloud far apart: the grid grows its cells but stays exact.
  std::vector<Vec2> sparse = {{0, 0}, {1e4, 0}, {1e4, 0.5}, {-3e3, 7e3}, {0.5, 0}};
  expect_grid_matches_brute_force(sparse, 0.5);
}

TEST(NeighbourGrid, ScanAgreesWithTheGridOnPointsThatAreNotFinite) {
  // Not finite points are never nearest, and have none; ties (0 and 4 from 1) go to the lowest
  // index.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec2> points = {{0, 0}, {1, 0}, {nan, 0}, {inf, 1}, {2, 0}, {0.5, -inf}};
  NeighbourGrid grid;
  grid.build(points, 0.5);
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const NeighbourGrid::Nearest fast = grid.nearest(i);
    const NeighbourGrid::Nearest scanned = nearest_by_scan(points, i);
    EXPECT_EQ(scanned.index, fast.index) << "point " << i;
    EXPECT_EQ(scanned.distance, fast.distance) << "point " << i;
  }
  EXPECT_EQ(nearest_by_scan(points, 1).index, 0);
  EXPECT_EQ(nearest_by_scan(points, 2).index, -1);
}

TEST(ThreadPool, CoversEveryIndexOnceWithAStaticSplit) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (std::int64_t n : {0, 1, 2, 5, 1000, 5000}) {  // 5000: above the inline threshold
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
      for (int repeat = 0; repeat < 3; ++repeat) {
        pool.parallel_for(n, [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) ++hits[static_cast<std::size_t>(i)];
        });
      }
      for (std::int64_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 3) << threads << " " << n;
    }
    // n = 5000 was handed to the workers (3 repeats) whenever there are workers.
    EXPECT_EQ(pool.dispatches(), threads > 1 ? 3u : 0u) << threads;
  }
}

// Records every step's positions, estimates and commands, for a bit-exact comparison.
struct TrajectoryCopy : Monitor {
  std::vector<double> values;
  std::string on_step(const Snapshot& s) override {
    for (int i = 0; i < s.model.follower_count(); ++i) {
      const FollowerCommand& c = s.commands[i];
      for (double v : {s.state.position[i].x(), s.state.position[i].y(), s.state.estimate[i].x(),
                       s.state.estimate[i].y(), c.input.x(), c.input.y(), c.next_estimate.x(),
                       c.next_estimate.y(), c.nearest_distance}) {
        values.push_back(v);
      }
      values.push_back(c.nearest);
    }
    return {};
  }
};

TEST(Threads, OneAndTwoThreadsGiveIdenticalTrajectories) {
  // 2048 followers (the pool runs inline below 512 per thread) over the first 1.5 s: dense starts,
  // so avoidance and the latch are exercised.
  const Model model =
      testing::scene("swarm-1k", {{"time.duration", "1.5"}, {"generate.followers.count", "2048"}});
  ASSERT_EQ(model.follower_count(), 2048);
  std::vector<double> runs[2];
  for (int threads : {1, 2}) {
    TrajectoryCopy copy;
    Monitor* monitors[] = {&copy};
    RunOptions options;
    options.threads = threads;
    const RunEnd end = run_simulation(model, monitors, options);
    EXPECT_EQ(end.threads, threads);
    EXPECT_EQ(end.status, RunStatus::completed);
    runs[threads - 1] = std::move(copy.values);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  ASSERT_GT(runs[0].size(), 1000u * 300u);
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    // Bitwise: memcmp-equal doubles (NaN-safe, and -0 != +0).
    ASSERT_EQ(std::memcmp(&runs[0][k], &runs[1][k], sizeof(double)), 0)
        << "value " << k << ": " << runs[0][k] << " vs " << runs[1][k];
  }
}

TEST(Procedural, SameSeedSameSceneOtherSeedOtherScene) {
  const Model a = testing::scene("swarm-1k");
  const Model b = testing::scene("swarm-1k");
  const Model c = testing::scene("swarm-1k", {{"generate.seed", "2"}});
  ASSERT_EQ(a.follower_count(), 1000);
  bool differs = false;
  for (int i = 0; i < a.follower_count(); ++i) {
    EXPECT_EQ(a.followers[i].start, b.followers[i].start);
    EXPECT_EQ(a.followers[i].offset, b.followers[i].offset);
    differs = differs || a.followers[i].start != c.followers[i].start;
  }
  EXPECT_TRUE(differs);
  ASSERT_EQ(a.graph.edges().size(), 1000u);
  EXPECT_TRUE(a.graph.unreachable_from_leader().empty());
}

TEST(Procedural, ShapesKeepTheirSpacingAndGraphsSpanFromTheLeader) {
  for (auto shape :
       {OffsetPattern::Shape::grid, OffsetPattern::Shape::circle, OffsetPattern::Shape::rings}) {
    FollowerPattern f;
    f.count = 500;
    f.offsets = {shape, 0.7, 0};
    f.starts.shape = StartPattern::Shape::random_box;
    f.starts.size = Vec2(30, 30);
    f.starts.min_spacing = 0.3;
    const std::vector<Follower> followers = generate_followers(f, 7);
    std::vector<Vec2> offsets, starts;
    for (const Follower& x : followers) {
      offsets.push_back(x.offset);
      starts.push_back(x.start);
    }
    NeighbourGrid grid;
    grid.build(offsets, 0.5);
    for (int i = 0; i < f.count; ++i) EXPECT_GE(grid.nearest(i).distance, 0.7 - 1e-9);
    grid.build(starts, 0.5);
    for (int i = 0; i < f.count; ++i) EXPECT_GE(grid.nearest(i).distance, 0.3);
  }
  for (auto type : {GraphPattern::Type::chain, GraphPattern::Type::k_ary_tree,
                    GraphPattern::Type::random_tree}) {
    const std::vector<Edge> edges = generate_edges({type, 3}, 200, 5);
    EXPECT_TRUE(Graph(200, edges).unreachable_from_leader().empty());
    for (const Edge& e : edges) EXPECT_LT(e.sender, e.receiver);  // a tree in follower order
  }
  FollowerPattern crowded;
  crowded.count = 1000;
  crowded.starts.shape = StartPattern::Shape::random_box;
  crowded.starts.size = Vec2(2, 2);
  EXPECT_THROW(generate_followers(crowded, 1), PatternError);
}

TEST(Procedural, ErrorsNameTheLineAndKey) {
  const std::string yaml = R"(time: {dt: 0.01, duration: 1}
leader: {input: ["0", "0"]}
generate:
  followers:
    count: 10
    offsets: {shape: grid, spacing: 0.6}
    starts: {shape: jittered_offsets, jitter: 0.1, colour: red}
  graph: {type: chain}
)";
  try {
    load_scene_text(yaml, "bad.yaml");
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.path(), "generate.followers.starts.colour");
  }
  std::string overlapping = yaml;
  overlapping.replace(overlapping.find(", colour: red"), 13, "");
  overlapping.replace(overlapping.find("jitter: 0.1"), 11, "jitter: 0.2");
  try {
    load_scene_text(overlapping, "bad.yaml");
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(std::string(e.what()).find("overlapping"), std::string::npos) << e.what();
  }
  std::string twice = yaml;
  twice.replace(twice.find(", colour: red"), 13, "");
  twice += "graph: {type: chain}\n";
  EXPECT_THROW(load_scene_text(twice, "bad.yaml"), SceneError);
}

TEST(Swarm1k, NoContactsFiniteAndConvergedFractionReported) {
  const Model model = testing::scene("swarm-1k");
  EXPECT_EQ(model.follower_count(), 1000);
  for (const Finding& f : check_model(model)) {
    EXPECT_EQ(f.severity, Severity::note) << f.message;
  }
  RunEnd end;
  const RunMetrics m = testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.nonfinite_values, 0);
  EXPECT_GT(m.conflict_followers, 400);  // dense starts: avoidance was active
  ASSERT_TRUE(m.converged_fraction_at_prescribed_time.has_value());
  EXPECT_GE(*m.converged_fraction_at_prescribed_time, 0.95);
  EXPECT_EQ(m.convergence_tolerance, model.params.R / 10);
  const nlohmann::json summary = make_summary(model, m, end, check_model(model));
  EXPECT_EQ(summary["converged_fraction_at_prescribed_time"].get<double>(),
            *m.converged_fraction_at_prescribed_time);
  EXPECT_EQ(summary["conflict_followers"].get<long>(), m.conflict_followers);
  EXPECT_GT(summary["peak_rss_bytes"].get<long>(), 0);
  EXPECT_EQ(summary["threads"].get<int>(), 1);
}

}  // namespace
}  // namespace ptnsb
