// Way-finding (docs/obstacles.md, "Way-finding"): the planner's ways against hand-computed
// shortest paths, and the shipped scenes where the way to a target is not straight (a room with
// an off-axis door, a serpentine, a fence of pillars with gaps narrower than a body): every
// follower forms, contact-free, with the layer on; the same scenes with it off do not form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "liveness_support.hpp"
#include "ptnsb/base/csv_reader.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/controller/wayfinding.hpp"
#include "ptnsb/geometry/way_planner.hpp"
#include "ptnsb/runner/record.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "test_support.hpp"
#include "workflow/output_estimate.hpp"

namespace ptnsb {
namespace {

using testing::expect_every_follower_forms;

WaySearch plan_among(const std::vector<Obstacle>& obstacles, double clearance, const Vec2& start,
                     const Vec2& goal) {
  const ObstacleIndex index(obstacles, 0.5);
  WayPlannerDef def;
  def.clearance = {clearance, clearance};
  def.cell = clearance / 2;
  def.piece = 0.5;
  return plan_way(obstacles, index, obstacles_bounding_box(obstacles), def, start, goal);
}

// Round the end of a wall from (2, -1) to (2, 1), from (0, 0) to (4, 0), with clearance c: the
// shortest way is the two tangents from the start and the goal to the circle of radius c about
// the end (2, 1), and the arc between them. With |E - S| = sqrt(5) and the angle SEG = acos(-3/5),
// the arc turns by pi - SEG + 2 asin(c / sqrt(5)).
TEST(WayPlanner, RoundAWallEndIsTheHandComputedGeodesic) {
  const double c = 0.12;
  const std::vector<Obstacle> wall = {Obstacle::segment({2, -1}, {2, 1})};
  const WaySearch way = plan_among(wall, c, {0, 0}, {4, 0});
  ASSERT_EQ(way.result, WaySearch::Result::found);
  const double arc = std::numbers::pi - std::acos(-0.6) + 2 * std::asin(c / std::sqrt(5.0));
  const double geodesic = 2 * std::sqrt(5.0 - c * c) + c * arc;
  EXPECT_GE(way.length, geodesic - 1e-9);
  EXPECT_LE(way.length, geodesic * 1.01) << "geodesic " << geodesic;
  // Every leg keeps the clearance, and the way ends at the goal.
  Vec2 from(0, 0);
  for (const Vec2& q : way.points) {
    EXPECT_GE(segment_obstacle_distance(wall[0], from, q), c - 1e-12);
    from = q;
  }
  EXPECT_EQ(way.points.back(), Vec2(4, 0));
}

// In the open, and past obstacles that do not come within the clearance, the way is the segment.
TEST(WayPlanner, AClearSegmentIsTheWay) {
  const std::vector<Obstacle> pillar = {Obstacle::circle({2, 1}, 0.5)};
  const WaySearch way = plan_among(pillar, 0.12, {0, 0}, {4, 0});
  ASSERT_EQ(way.result, WaySearch::Result::found);
  EXPECT_EQ(way.points, std::vector<Vec2>{Vec2(4, 0)});
  EXPECT_DOUBLE_EQ(way.length, 4.0);
  const ObstacleIndex index(pillar, 0.5);
  EXPECT_FALSE(way_blocked(pillar, index, {0.12, 0.12}, {0, 0}, {4, 0}, 0.5));
  EXPECT_TRUE(way_blocked(pillar, index, {0.12, 0.12}, {0, 0.5}, {4, 0.5}, 0.5));
}

// A diverged run's target (infinite, NaN or 1e300 m away) is neither steered round nor searched:
// the fuzzer found an infinite segment's piece count cast to an integer.
TEST(WayPlanner, NonFiniteOrFarEndsAreNotSearched) {
  const std::vector<Obstacle> pillar = {Obstacle::circle({2, 1}, 0.5)};
  const ObstacleIndex index(pillar, 0.5);
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec2& far : {Vec2(inf, 0), Vec2(0, std::nan("")), Vec2(1e300, 1e300)}) {
    EXPECT_FALSE(way_blocked(pillar, index, {0.12, 0.12}, {0, 0.5}, far, 0.5)) << far.transpose();
    EXPECT_EQ(plan_among(pillar, 0.12, {0, 0.5}, far).result, WaySearch::Result::budget)
        << far.transpose();
  }
  // 1e9 m is still walked, in at most 1e5 pieces.
  EXPECT_TRUE(way_blocked(pillar, index, {0.12, 0.12}, {0, 0.5}, {1e9, 0.5}, 0.5));
}

// The visibility tests' work is budgeted as well as the grid points: with a piece of 1 mm, each
// test from the start to a point of the search walks thousands of pieces, so a search round the
// wall that a wide budget finds stops once its visibility budget is spent, says so, and overruns
// it by at most one expansion's 18 tests. The fuzzer found a scene whose check ran past its time
// limit on the grid points' budget alone.
TEST(WayPlanner, TheVisibilityTestsKeepToTheirBudget) {
  const std::vector<Obstacle> wall = {Obstacle::segment({2, -1}, {2, 1})};
  const ObstacleIndex index(wall, 0.5);
  WayPlannerDef def;
  def.clearance = {0.12, 0.12};
  def.cell = 0.06;
  def.piece = 0.001;
  const Box box = obstacles_bounding_box(wall);
  const WaySearch wide = plan_way(wall, index, box, def, {0, 0}, {4, 0});
  ASSERT_EQ(wide.result, WaySearch::Result::found);
  ASSERT_GT(wide.visibility_work, 100'000u);
  for (const std::size_t budget : {std::size_t{0}, std::size_t{10'000}, wide.visibility_work / 2}) {
    def.visibility_budget = budget;
    const WaySearch cut = plan_way(wall, index, box, def, {0, 0}, {4, 0});
    EXPECT_EQ(cut.result, WaySearch::Result::budget) << budget;
    // One test in the searched region (4.4 m by 2.6 m) is at most 5000 pieces of 1 mm, each
    // measuring the wall at most once.
    EXPECT_LE(cut.visibility_work, budget + 18 * 2 * 5000) << budget;
  }
}

// The time bound of a run uses the geodesic: one follower at (0, 0) with its target at (4, 0)
// behind a wall from (2, -1) to (2, 1) (a segment: Box2D's skin makes its clearance r + 0.01 +
// margin = 0.12), a still leader and a 1 m/s limit. The bound is (geodesic - tolerance) / speed,
// to within one step and the planner's 1%; the straight segment would give 3.99 s.
TEST(WayBound, TheTimeBoundIsTheGeodesicOverTheSpeed) {
  const Model model = load_scene_text(R"(time: {dt: 0.001, duration: 8}
parameters: {gamma: 1, safety: true, max_speed: 1, convergence_tolerance: 0.01}
leader: {start: [4, 0], input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [0, 0], radius: 0.1}
graph: {edges: [[L, a]]}
obstacles:
  - {type: segment, from: [2, -1], to: [2, 1]}
)",
                                      "wall.yaml");
  const double c = 0.12;
  const double arc = std::numbers::pi - std::acos(-0.6) + 2 * std::asin(c / std::sqrt(5.0));
  const double geodesic = 2 * std::sqrt(5.0 - c * c) + c * arc;
  const RunMetrics m = testing::run_metrics(model);
  ASSERT_TRUE(m.formation_lower_bound.has_value());
  EXPECT_GE(*m.formation_lower_bound, geodesic - 0.01 - 1e-9);
  EXPECT_LE(*m.formation_lower_bound, (geodesic - 0.01) * 1.01 + 0.001);
  ASSERT_TRUE(m.time_to_formation.has_value());
  EXPECT_GE(*m.time_to_formation, *m.formation_lower_bound);
}

// The time to formation is the first sample from which every follower stays within the tolerance,
// so it cannot come before the last sample at which a target lies where no body can be within the
// tolerance of it. One follower starts on its target (-1, 0) behind a leader at 0.5 m/s along
// y = 0, whose target the leader carries through a pillar of radius 0.4 at (3, 0.1). With r = 0.1
// and the tolerance 0.05, no body is within the tolerance of a target nearer the centre than
// 0.4 + 0.1 - 0.05 = 0.45: until x = 3 + sqrt(0.45^2 - 0.1^2), at t = (4 + sqrt(0.1925)) / 0.5 =
// 8.8775 s, to within one step. The straight bound alone was 0 (it starts on its target).
TEST(WayBound, NoFormationBeforeTheTargetLeavesAnObstacle) {
  const Model model = load_scene_text(R"(time: {dt: 0.001, duration: 16}
parameters: {gamma: 1, safety: true, max_speed: 1, convergence_tolerance: 0.05}
leader: {start: [0, 0], input: ["0.5", "0"]}
followers:
  - {name: a, start: [-1, 0], offset: [-1, 0], radius: 0.1}
graph: {edges: [[L, a]]}
obstacles:
  - {type: circle, center: [3, 0.1], radius: 0.4}
)",
                                      "pillar.yaml");
  const double last_inside = (4 + std::sqrt(0.45 * 0.45 - 0.1 * 0.1)) / 0.5;
  const RunMetrics m = testing::run_metrics(model);
  ASSERT_TRUE(m.formation_lower_bound.has_value());
  EXPECT_LE(*m.formation_lower_bound, last_inside);
  EXPECT_GE(*m.formation_lower_bound, last_inside - 0.001);
  ASSERT_TRUE(m.time_to_formation.has_value());
  EXPECT_GE(*m.time_to_formation, *m.formation_lower_bound);
}

// A goal inside a closed box has no way; one within the clearance of a wall is refused as such.
TEST(WayPlanner, AClosedBoxIsUnreachable) {
  const std::vector<Obstacle> box = {
      Obstacle::segment({-1, -1}, {1, -1}), Obstacle::segment({1, -1}, {1, 1}),
      Obstacle::segment({1, 1}, {-1, 1}), Obstacle::segment({-1, 1}, {-1, -1})};
  EXPECT_EQ(plan_among(box, 0.12, {3, 0}, {0, 0}).result, WaySearch::Result::unreachable);
  EXPECT_EQ(plan_among(box, 0.12, {3, 0}, {0.95, 0}).result, WaySearch::Result::goal_blocked);
}

// `ptnsb check`: a target in a closed box is reported unreachable, with the follower and where;
// the other follower's, outside it, is not.
// The check's way searches share one budget: on pillars-1k (1000 followers, most of them across
// the field from their targets) it stops early and says how many it searched, where one search
// per follower took 30 s; the small scenes are searched whole and say nothing.
TEST(WayCheck, TheSearchForUnreachableTargetsKeepsToItsBudget) {
  const auto budget_note = [](const CheckReport& report) {
    for (const Finding& f : report.findings) {
      if (f.code == "target_search_budget") return f.message;
    }
    return std::string();
  };
  const std::string note = budget_note(check_scene(testing::scene("pillars-1k")));
  // docs/obstacles.md gives the count.
  EXPECT_TRUE(testing::contains(note, "after 2 of 1000 followers")) << note;
  EXPECT_EQ(budget_note(check_scene(testing::scene("pillars-gaps"))), "");
}

TEST(WayCheck, ATargetInAClosedBoxIsUnreachable) {
  const Model model = load_scene_text(R"(time: {dt: 0.01, duration: 5}
parameters: {gamma: 1, safety: true, max_speed: 1}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {name: a, start: [-3, 0], offset: [3, 0], radius: 0.1}
  - {name: b, start: [-3, 1], offset: [0, 1], radius: 0.1}
graph: {edges: [[L, a], [a, b]]}
obstacles:
  - {type: polygon, points: [[2, -1], [4, -1], [4, -0.8], [2, -0.8]]}
  - {type: polygon, points: [[2, 0.8], [4, 0.8], [4, 1], [2, 1]]}
  - {type: polygon, points: [[2, -1], [2.2, -1], [2.2, 1], [2, 1]]}
  - {type: polygon, points: [[3.8, -1], [4, -1], [4, 1], [3.8, 1]]}
)",
                                      "box.yaml");
  const CheckReport report = check_scene(model);
  ASSERT_EQ(report.unreachable_targets.size(), 1u);
  EXPECT_EQ(report.unreachable_targets[0].follower, 0);
  EXPECT_EQ(report.unreachable_targets[0].target, Vec2(3, 0));
  EXPECT_DOUBLE_EQ(report.unreachable_targets[0].time, 5.0);
  bool found = false;
  for (const Finding& f : report.findings) found = found || f.code == "target_unreachable";
  EXPECT_TRUE(found);
  // The shipped way-finding scenes have a way to every target.
  for (const char* name : {"room-door", "serpentine", "pillars-gaps"}) {
    EXPECT_TRUE(check_scene(testing::scene(name)).unreachable_targets.empty()) << name;
  }
}

// Steps `model` on the exact integrator with `threads` threads; every state's positions, step by
// step, and the number of steps (7) steered along a way.
std::pair<std::vector<double>, long> way_trace(const Model& model, long steps, int threads) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, threads);
  std::vector<double> trace;
  long steered = 0;
  for (long k = 0; k < steps; ++k) {
    if (stepper.step({}).stop) break;
    for (const Vec2& p : stepper.state().position) trace.insert(trace.end(), {p.x(), p.y()});
    for (const FollowerCommand& c : stepper.commands()) steered += c.way_steered ? 1 : 0;
  }
  return {trace, steered};
}

// The plans live in the state and are made from the snapshot alone: the run with two threads is
// the run with one, bit for bit, and the layer did steer.
TEST(Wayfinding, TheThreadCountChangesNoBit) {
  const Model model = testing::scene("pillars-gaps", {{"time.duration", "24"}});
  const auto [one, steered] = way_trace(model, 24000, 1);
  const auto [two, steered_two] = way_trace(model, 24000, 2);
  EXPECT_GT(steered, 0);
  EXPECT_EQ(steered, steered_two);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
}

class WayfindingScene : public ::testing::TestWithParam<const char*> {};

TEST_P(WayfindingScene, EveryFollowerFormsContactFree) {
  expect_every_follower_forms(testing::scene(GetParam()));
}

// The warehouse: nine followers cross rows of shelves by the cross-aisles, among 1000 shelves.
// It forms with the layer off too (sliding along the shelves finds the cross-aisles), so it is
// not among the scenes above.
TEST(Wayfinding, TheAisleGridFormsContactFree) {
  expect_every_follower_forms(testing::scene("aisle-grid"));
}

// The check can fail: with the layer off (the code before it) the same scenes do not form.
TEST_P(WayfindingScene, WithoutTheLayerItDoesNotForm) {
  const RunMetrics m =
      testing::run_metrics(testing::scene(GetParam(), {{"parameters.wayfinding", "false"}}));
  EXPECT_EQ(m.contacts + m.obstacle_contacts, 0);
  EXPECT_FALSE(m.time_to_formation.has_value());
  EXPECT_GT(m.followers_away_final, 0);
}

INSTANTIATE_TEST_SUITE_P(Wayfinding, WayfindingScene,
                         ::testing::Values("room-door", "serpentine", "pillars-gaps"),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

// ways.csv (the viewer's planned paths): at each recorded step, the corners still ahead of every
// follower the layer steers along a way, from the one it steers towards, exactly as its command
// had them; none for a follower steered straight. The disk estimate covers the file, and a run
// without obstacles in the same folder removes an earlier run's.
TEST(WaysCsv, HoldsTheCornersAheadOfEachFollowerSteeredAlongAWay) {
  const Model model = testing::scene("room-door", {{"time.duration", "4"}});
  // What the commands steered along, per step: follower, then its corners ahead.
  struct Expected : Monitor {
    std::vector<double> times;
    std::vector<std::vector<std::pair<int, std::vector<Vec2>>>> ways;
    std::string on_step(const Snapshot& s) override {
      times.push_back(s.state.time);
      auto& now = ways.emplace_back();
      for (int i = 0; i < s.model.follower_count(); ++i) {
        const FollowerCommand& c = s.commands[i];
        if (!c.way_steered) continue;
        const WayPlan& way =
            c.way_update == WayUpdate::planned ? *c.way_plan : *s.state.way_plan[i];
        now.emplace_back(i, std::vector<Vec2>(way.points.begin() + c.way_next, way.points.end()));
      }
      return {};
    }
  } expected;
  const std::filesystem::path out = testing::fresh_directory("ways-csv");
  RecordOptions options;
  options.out = out;
  options.monitors = {&expected};
  ASSERT_EQ(record_run(model, check_scene(model), options).end.status, RunStatus::completed);
  const csv::WaysFrames read =
      csv::read_ways_csv(out / "ways.csv", model.follower_count(), expected.times);
  ASSERT_EQ(read.starts.size(), expected.times.size() + 1);
  std::size_t steered = 0;
  for (std::size_t k = 0; k < expected.times.size(); ++k) {
    std::size_t r = read.starts[k];
    for (const auto& [i, corners] : expected.ways[k]) {
      for (const Vec2& c : corners) {
        ASSERT_LT(r, read.starts[k + 1]) << "t = " << expected.times[k];
        EXPECT_EQ(read.agents[r], static_cast<std::uint32_t>(i));
        EXPECT_EQ(read.points[2 * r], static_cast<float>(c.x()));
        EXPECT_EQ(read.points[2 * r + 1], static_cast<float>(c.y()));
        ++r;
      }
      ++steered;
    }
    EXPECT_EQ(r, read.starts[k + 1]) << "t = " << expected.times[k];
  }
  EXPECT_GT(steered, 100u) << "room-door's followers should be steered along ways";
  workflow::RunSize size = workflow::run_size_of(model);
  size.every = 1;
  EXPECT_GE(workflow::estimate_outputs(size).ways_bytes,
            static_cast<double>(std::filesystem::file_size(out / "ways.csv")));
  const Model open = testing::scene("paper-corrected", {{"time.duration", "1"}});
  RecordOptions again;
  again.out = out;
  ASSERT_EQ(record_run(open, check_scene(open), again).end.status, RunStatus::completed);
  EXPECT_FALSE(std::filesystem::exists(out / "ways.csv"));
}

// A ways.csv that is not what a run writes is refused with its line.
TEST(WaysCsv, AReadOfACorruptFileNamesTheLine) {
  const std::filesystem::path dir = testing::fresh_directory("ways-csv-corrupt");
  const std::vector<double> times = {0, 0.5};
  // The line and the reason, or {0, ""} when the file is read.
  const auto error_of = [&](const std::string& text) {
    std::ofstream(dir / "ways.csv") << text;
    try {
      (void)csv::read_ways_csv(dir / "ways.csv", 2, times);
    } catch (const csv::CsvError& e) {
      return std::pair{e.line(), e.reason()};
    }
    return std::pair{0L, std::string()};
  };
  const std::string header = "t,agent,corner,x,y\n";
  EXPECT_EQ(error_of(header + "0,1,0,1,2\n0,1,1,3,4\n0.5,2,0,1,1\n").second, "");
  const auto [agent_line, agent] = error_of(header + "0,1,0,1,2\n0,3,0,1,2\n");
  EXPECT_EQ(agent_line, 3);
  EXPECT_TRUE(testing::contains(agent, "from 1 to 2")) << agent;
  EXPECT_TRUE(testing::contains(error_of(header + "0,1,0,1,2\n0,1,2,1,2\n").second, "expected 1"));
  EXPECT_TRUE(testing::contains(error_of(header + "0.5,1,0,1,2\n0,1,0,1,2\n").second, "decreases"));
  EXPECT_TRUE(testing::contains(error_of(header + "0,1,0,nan,2\n").second, "x is"));
  EXPECT_EQ(error_of("t,agent,x,y\n").first, 1);
}

}  // namespace
}  // namespace ptnsb
