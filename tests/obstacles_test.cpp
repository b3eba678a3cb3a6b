// Static obstacles (docs/obstacles.md): the geometry and its index, the loader's and compile()'s
// errors, the plant's obstacle contacts, the controller's and the safety layer's obstacle tasks,
// the deadlock rule at a trap, and the shipped obstacle scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/safety/safe_velocity.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::run_metrics;
using testing::scene;

// ---------------------------------------------------------------------------------------------
// Geometry

TEST(ObstacleGeometry, SignedDistanceAndNormal) {
  const Obstacle circle = Obstacle::circle(Vec2(1, 1), 0.5);
  EXPECT_DOUBLE_EQ(surface_point(circle, Vec2(3, 1)).distance, 1.5);
  EXPECT_DOUBLE_EQ(surface_point(circle, Vec2(1, 1.25)).distance, -0.25);
  EXPECT_TRUE(surface_point(circle, Vec2(1, 3)).normal.isApprox(Vec2(0, 1)));

  const Obstacle segment = Obstacle::segment(Vec2(0, 0), Vec2(2, 0));
  EXPECT_DOUBLE_EQ(surface_point(segment, Vec2(1, -0.5)).distance, 0.5);
  EXPECT_TRUE(surface_point(segment, Vec2(1, -0.5)).normal.isApprox(Vec2(0, -1)));
  EXPECT_DOUBLE_EQ(surface_point(segment, Vec2(3, 0)).distance, 1.0);  // past the end

  const Obstacle square =
      Obstacle::polygon({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)});  // counter-clockwise
  EXPECT_DOUBLE_EQ(surface_point(square, Vec2(2, 0.5)).distance, 1.0);
  EXPECT_DOUBLE_EQ(surface_point(square, Vec2(0.5, 0.9)).distance, -0.1 + 0.0 * 1);
  EXPECT_TRUE(surface_point(square, Vec2(0.5, 0.9)).normal.isApprox(Vec2(0, 1)));
  EXPECT_NEAR(surface_point(square, Vec2(2, 2)).distance, std::sqrt(2.0), 1e-15);
}

// The supporting-line property the safety layer's proof rests on: every point of the obstacle
// lies in normal.(x - p) <= -distance.
TEST(ObstacleGeometry, TheObstacleLiesBehindTheSupportingLine) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(-3, 3);
  const std::vector<Obstacle> obstacles = {
      Obstacle::circle(Vec2(0.3, -0.2), 0.7), Obstacle::segment(Vec2(-1, 0.5), Vec2(1.5, -0.4)),
      Obstacle::polygon(
          {Vec2(-1, -1), Vec2(1, -1.2), Vec2(1.4, 0.3), Vec2(0, 1.1), Vec2(-1.2, 0)})};
  for (const Obstacle& o : obstacles) {
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec2 p(u(random), u(random));
      const SurfacePoint sp = surface_point(o, p);
      // Points of the obstacle: its vertices and boundary samples (a circle: around it).
      std::vector<Vec2> samples;
      if (o.shape == ObstacleShape::circle) {
        for (int k = 0; k < 64; ++k) {
          samples.push_back(o.center + o.radius * Vec2(std::cos(k * 0.1), std::sin(k * 0.1)));
        }
      } else {
        samples = o.points;
      }
      for (const Vec2& x : samples) {
        EXPECT_LE(sp.normal.dot(x - p), -sp.distance + 1e-12) << to_string(o.shape);
      }
    }
  }
}

// Generated pillars keep their gaps, their clearance from every start and their box, by a scan
// of every pair: in a crowded box (cells of the gap's width), in a box large for its count (wider
// cells) and in a long thin one (columns clamped).
TEST(ObstaclePattern, PillarsKeepTheirGapsClearanceAndBoxByBruteForce) {
  std::vector<Follower> followers(3);
  followers[0].start = Vec2(0, 0);
  followers[1].start = Vec2(3, 1);
  followers[2].start = Vec2(-200, 0);  // outside every box
  for (Follower& f : followers) f.radius = 0.1;
  struct Field {
    int count;
    Vec2 size;
    Vec2 center{0, 0};
  };
  // The last: a box of 1e300 m (the reader takes any finite box); under UBSan it catches an
  // unclamped conversion of a cell coordinate.
  for (const Field& field : {Field{250, Vec2(20, 20)}, Field{50, Vec2(2000, 1500)},
                             Field{400, Vec2(5000, 3)}, Field{5, Vec2(1e300, 1e300)}}) {
    ObstaclePattern pattern;
    pattern.count = field.count;
    pattern.size = field.size;
    pattern.center = field.center;
    pattern.radius = 0.2;
    pattern.min_gap = 0.5;
    pattern.clearance = 0.3;
    const std::vector<Obstacle> pillars = generate_obstacles(pattern, followers, 7);
    ASSERT_EQ(static_cast<int>(pillars.size()), field.count);
    int too_close = 0, on_a_start = 0, outside = 0;
    for (std::size_t a = 0; a < pillars.size(); ++a) {
      const Vec2 c = pillars[a].center;
      const Vec2 from_center = c - field.center;
      if (!(std::abs(from_center.x()) <= field.size.x() / 2 &&
            std::abs(from_center.y()) <= field.size.y() / 2)) {
        ++outside;
      }
      for (const Follower& f : followers) {
        if ((f.start - c).norm() < pattern.radius + pattern.clearance + f.radius) ++on_a_start;
      }
      for (std::size_t b = a + 1; b < pillars.size(); ++b) {
        if ((pillars[b].center - c).norm() < 2 * pattern.radius + pattern.min_gap) ++too_close;
      }
    }
    EXPECT_EQ(too_close, 0) << field.count << " pillars in " << field.size.transpose();
    EXPECT_EQ(on_a_start, 0) << field.count << " pillars in " << field.size.transpose();
    EXPECT_EQ(outside, 0) << field.count << " pillars in " << field.size.transpose();
  }
}

// The index reports exactly the obstacles a scan of them all finds within a radius, each once.
TEST(ObstacleGeometry, TheIndexFindsWhatAScanFinds) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> u(-20, 20), small(0.05, 1.5);
  std::vector<Obstacle> obstacles;
  for (int k = 0; k < 300; ++k) {
    const Vec2 c(u(random), u(random));
    if (k % 3 == 0) obstacles.push_back(Obstacle::circle(c, small(random)));
    if (k % 3 == 1) obstacles.push_back(Obstacle::segment(c, c + Vec2(small(random) * 5, 1)));
    if (k % 3 == 2) {
      const double s = small(random);
      obstacles.push_back(Obstacle::polygon({c, c + Vec2(s, 0), c + Vec2(s, s)}));
    }
  }
  const ObstacleIndex index(obstacles, 0.5);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec2 p(u(random) * 1.2, u(random) * 1.2);
    const double radius = small(random) * 2;
    std::vector<int> found;
    index.for_each_near(p, radius, [&](int k) {
      if (surface_point(obstacles[k], p).distance <= radius) found.push_back(k);
    });
    std::vector<int> scanned;
    for (int k = 0; k < static_cast<int>(obstacles.size()); ++k) {
      if (surface_point(obstacles[k], p).distance <= radius) scanned.push_back(k);
    }
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, scanned);
    EXPECT_EQ(std::set<int>(found.begin(), found.end()).size(), found.size());
    // The surface points it reports (from its own copies of the circles) are surface_point()'s,
    // bitwise, in the same order as for_each_near's.
    std::vector<int> order, surface_order;
    index.for_each_near(p, radius, [&](int k) { order.push_back(k); });
    index.for_each_surface_near(obstacles, p, radius,
                                [&](int k, ObstacleShape shape, const SurfacePoint& sp) {
                                  surface_order.push_back(k);
                                  const SurfacePoint expected = surface_point(obstacles[k], p);
                                  EXPECT_EQ(shape, obstacles[k].shape);
                                  EXPECT_EQ(sp.distance, expected.distance);
                                  EXPECT_EQ(sp.normal, expected.normal);
                                });
    EXPECT_EQ(surface_order, order);
  }
}

// The obstacle constraint's one-step guarantee (docs/obstacles.md): whatever the disturbance within
// w_max does, a velocity that meets it leaves the follower at least D from the surface.
TEST(ObstacleSafety, TheOneStepGuaranteeHolds) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Obstacle wall = Obstacle::polygon({Vec2(0, 0), Vec2(4, 0), Vec2(4, 0.2), Vec2(0, 0.2)});
  for (double dt : {1e-2, 1e-4}) {
    for (int trial = 0; trial < 5000; ++trial) {
      const Vec2 p(2 + 3 * u(random), 0.1 + 0.6 * u(random) + (u(random) > 0 ? 0.5 : -0.5));
      const SurfacePoint sp = surface_point(wall, p);
      const double r = 0.1, margin = 0.01, w_max = 0.5;
      if (sp.distance < r + margin) continue;  // starts outside the margin, as the layer keeps it
      const HalfPlane h = obstacle_constraint({.distance = sp.distance,
                                               .normal = sp.normal,
                                               .contact_distance = r,
                                               .margin = margin,
                                               .dt = dt,
                                               .disturbance = w_max});
      const Vec2 nominal(4 * u(random), 4 * u(random));
      const SafeVelocity safe = solve_safe_velocity(std::span(&h, 1), nominal, 1e3);
      ASSERT_TRUE(safe.feasible);
      const Vec2 w = w_max * Vec2(u(random), u(random)).normalized();
      const Vec2 next = p + dt * (safe.velocity + w);
      EXPECT_GE(surface_point(wall, next).distance, r + margin - 1e-12) << dt;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: exact messages, located in the file, and the same checks in compile().

const char* const kObstacleBase = R"(time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [1, 0], radius: 0.1}
  - {name: b, start: [1, 1], offset: [-1, 0]}
graph:
  edges: [[L, a], [a, b]]
obstacles:
)";

std::string with_obstacle(const std::string& line) {
  return std::string(kObstacleBase) + "  - " + line + "\n";
}

TEST(ObstacleScenes, BadObstaclesGiveExactMessages) {
  using testing::scene_error_of;
  EXPECT_EQ(scene_error_of(with_obstacle("{type: circle, center: [3, 0], radius: 0.5}")),
            "no error");
  EXPECT_EQ(scene_error_of(with_obstacle(
                "{type: polygon, points: [[3, 0], [4, 0], [3.2, 0.2], [4, 1], [3, 1]]}")),
            "bad.yaml:10:29: obstacles[0].points: not convex: the turn at point 2 goes the other "
            "way (split it into convex pieces)");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: polygon, points: [[3, 0], [4, 0], [5, 0]]}")),
            "bad.yaml:10:29: obstacles[0].points: degenerate polygon: its points are collinear "
            "or repeated (area 0)");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: polygon, points: [[3, 0], [4, 0]]}")),
            "bad.yaml:10:29: obstacles[0].points: expected at least 3 points, got 2");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: segment, from: [3, 0], to: [3, 0]}")),
            "bad.yaml:10:39: obstacles[0].to: degenerate segment: 'from' and 'to' are the same "
            "point");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: circle, center: [3, .nan], radius: 0.5}")),
            "bad.yaml:10:32: obstacles[0].center[1]: expected a finite number, got '.nan'");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: circle, center: [3, 0], radius: 0}")),
            "bad.yaml:10:44: obstacles[0].radius: expected a number > 0, got '0'");
  EXPECT_EQ(
      scene_error_of(with_obstacle("{type: circle, center: [0.2, 0], radius: 0.15}")),
      "bad.yaml:5:22: followers[0].start: follower 'a' starts overlapping obstacles[0] (circle): "
      "distance from its centre to the surface 0.05 <= r_i = 0.1");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: segment, from: [0.9, 1.105], to: [1.1, 1.105]}")),
            "bad.yaml:6:22: followers[1].start: follower 'b' starts overlapping obstacles[0] "
            "(segment): distance from its centre to the surface 0.105 <= r_i + Box2D's skin "
            "0.01 = 0.11");
  EXPECT_EQ(scene_error_of(
                with_obstacle("{type: polygon, points: [[-1, -1], [1, -1], [1, 1], [-1, 1]]}")),
            "bad.yaml:5:22: followers[0].start: follower 'a' starts inside obstacles[0] (polygon): "
            "distance from its centre to the surface -1 <= r_i + Box2D's skin 0.01 = 0.11");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: wall, from: [3, 0], to: [3, 1]}")),
            "bad.yaml:10:12: obstacles[0].type: expected circle, segment or polygon, got 'wall'");
  EXPECT_EQ(scene_error_of(with_obstacle("{type: circle, center: [3, 0], radius: 1, to: [1, 1]}")),
            "bad.yaml:10:47: obstacles[0].to: unknown key; expected one of: type, center, radius");
}

TEST(ObstacleScenes, AClockwisePolygonIsTurnedCounterClockwise) {
  const Model m = load_scene_text(
      with_obstacle("{type: polygon, points: [[3, 0], [3, 1], [4, 1], [4, 0]]}"), "cw.yaml");
  ASSERT_EQ(m.obstacles.size(), 1u);
  bool reversed = true;
  EXPECT_EQ(polygon_problem(m.obstacles[0].points, &reversed), "");
  EXPECT_FALSE(reversed);
  EXPECT_DOUBLE_EQ(surface_point(m.obstacles[0], Vec2(3.5, 0.5)).distance, -0.5);
}

// The plug-in API and hand-built models get the same checks, by key path.
TEST(ObstacleScenes, CompileNamesTheElementByKeyPath) {
  ModelDef def;
  Follower a;
  a.name = "a";
  a.offset = Vec2(1, 0);
  def.followers.push_back(a);
  def.edges = {{kLeader, 0, 1.0}};
  def.duration = 1;
  // The key path of the ModelError that `f` throws, or "no error".
  auto error_path = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ModelError& e) {
      return e.path();
    }
    return "no error";
  };
  def.obstacles = {Obstacle::circle(Vec2(5, 5), 1),
                   Obstacle::polygon({Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)})};
  EXPECT_EQ(error_path([&] { compile(def); }), "obstacles[1].points");
  def.obstacles = {Obstacle::circle(Vec2(0.05, 0), 0.01)};
  EXPECT_EQ(error_path([&] { compile(def); }), "followers[0].start");
  def.obstacles = {Obstacle::circle(Vec2(5, 5), 1)};
  Model m = compile(def);
  m.obstacles.push_back(Obstacle::circle(Vec2(8, 8), 1));  // not in the index
  EXPECT_EQ(error_path([&] { validate(m); }), "obstacles");
}

// The check: the doorway's targets 3 and 4 pass through the wall, and its 0.8 m doorway is
// narrower than the 2.2 m formation; moving the wall out of the way removes both findings.
TEST(ObstacleCheck, ReportsTargetsInsideObstaclesAndNarrowDoorways) {
  const CheckReport report = check_scene(scene("doorway"));
  ASSERT_EQ(report.blocked_targets.size(), 2u);
  EXPECT_EQ(report.blocked_targets[0].follower, 2);  // follower '3', offset (0, -1)
  EXPECT_EQ(report.blocked_targets[0].obstacle, 1);
  EXPECT_EQ(report.blocked_targets[1].follower, 3);  // follower '4', offset (0, 1)
  EXPECT_EQ(report.blocked_targets[1].obstacle, 0);
  // The target body (radius 0.1, skin 0.01) overlaps the 0.2 m wall over 0.42 m of the leader's
  // path at 0.8 m/s: 0.525 s, sampled every step.
  EXPECT_NEAR(report.blocked_targets[0].duration, 0.525, 2e-3);
  EXPECT_NEAR(report.blocked_targets[0].first_time, (3 - 0.11 + 2) / 0.8, 2e-3);
  ASSERT_EQ(report.narrow_doorways.size(), 1u);
  EXPECT_DOUBLE_EQ(report.narrow_doorways[0].gap, 0.8);
  EXPECT_DOUBLE_EQ(report.narrow_doorways[0].width, 2.2);
  int warnings = 0;
  for (const Finding& f : report.findings) warnings += f.code == "target_inside_obstacle";
  EXPECT_EQ(warnings, 2);

  const CheckReport moved = check_scene(
      scene("doorway", {{"obstacles", "[{type: circle, center: [3, 6], radius: 0.5}]"}}));
  EXPECT_TRUE(moved.blocked_targets.empty());
  EXPECT_TRUE(moved.narrow_doorways.empty());
}

// A doorway is the gap the leader passes through, not every pair of obstacles on either side of
// its path: with a third pillar beyond one side (a field of pillars) only the near pair counts.
TEST(ObstacleCheck, ADoorwayIsTheNearestPairTheLeaderPassesBetween) {
  const std::string pillars =
      "[{type: circle, center: [3, 0.6], radius: 0.1}, {type: circle, center: [3, -0.6], radius: "
      "0.1}, {type: circle, center: [3, 1.4], radius: 0.1}]";
  const CheckReport report = check_scene(scene("doorway", {{"obstacles", pillars}}));
  ASSERT_EQ(report.narrow_doorways.size(), 1u);  // not also (1, 2), 1.8 m apart
  EXPECT_EQ(report.narrow_doorways[0].a, 0);
  EXPECT_EQ(report.narrow_doorways[0].b, 1);
  EXPECT_NEAR(report.narrow_doorways[0].gap, 1.0, 1e-12);
}

// The doorway's 0.8 m gap fits a body (0.23 m with the skins and the margin) but not two zones
// of R = 0.5: R closes it (docs/liveness.md). The check says what the run will do: a
// note with the safety layer on (the zone yields), a warning with it off (nothing does); with
// R = 0.3 the zones leave it open.
TEST(ObstacleCheck, AGapWiderThanTheBodiesButNarrowerThan2RIsClosedByR) {
  const CheckReport report = check_scene(scene("doorway"));
  ASSERT_EQ(report.gaps_closed_by_zone.size(), 1u);
  const ObstacleGap& g = report.gaps_closed_by_zone[0];
  EXPECT_EQ(g.a, 0);
  EXPECT_EQ(g.b, 1);
  EXPECT_DOUBLE_EQ(g.gap, 0.8);
  EXPECT_NEAR(g.body_width, 2 * (0.1 + kPolygonSkin) + 0.01, 1e-12);
  EXPECT_NEAR(g.where.y(), 0, 1e-9);
  EXPECT_TRUE(g.where.x() >= 3 && g.where.x() <= 3.2) << g.where.x();
  EXPECT_TRUE(g.on_leader_path);
  EXPECT_EQ(g.first_follower, -1);  // the targets at t0 + 3T are still short of the wall
  EXPECT_TRUE(report.impassable_gaps.empty());
  auto finding = [](const CheckReport& r) -> const Finding* {
    for (const Finding& f : r.findings) {
      if (f.code == "gap_closed_by_R") return &f;
    }
    return nullptr;
  };
  ASSERT_NE(finding(report), nullptr);
  EXPECT_EQ(finding(report)->severity, Severity::note);
  EXPECT_NE(finding(report)->message.find("R closes it: followers pass it only when (6)'s zone "
                                          "yields (docs/liveness.md); with the safety "
                                          "layer on, the liveness rule lets the zone yield"),
            std::string::npos)
      << finding(report)->message;

  Model unfiltered = scene("doorway", {{"safety", "false"}});
  unfiltered.params.max_speed = kInfinity;  // a scene file says so by leaving it out
  const CheckReport off = check_scene(unfiltered);
  ASSERT_NE(finding(off), nullptr);
  EXPECT_EQ(finding(off)->severity, Severity::warning);
  EXPECT_NE(finding(off)->message.find("with the safety layer off nothing lets the zone yield"),
            std::string::npos)
      << finding(off)->message;

  EXPECT_TRUE(check_scene(scene("doorway", {{"R", "0.3"}})).gaps_closed_by_zone.empty());
}

// A gap narrower than a body plus the margin is impassable; a pillar pair on a follower's
// straight path (follower '1' from (-1.5, 0.3) to its target (1.4, 0) at t0 + 3T) is named by
// that follower; a pair far from every path is not reported.
TEST(ObstacleCheck, GapsOnTheWayAreImpassableOrClosedAndOthersAreLeftOut) {
  const CheckReport narrow = check_scene(scene(
      "doorway", {{"obstacles",
                   "[{type: polygon, points: [[3, 0.1], [3.2, 0.1], [3.2, 2.5], [3, 2.5]]}, "
                   "{type: polygon, points: [[3, -2.5], [3.2, -2.5], [3.2, -0.1], [3, -0.1]]}]"}}));
  ASSERT_EQ(narrow.impassable_gaps.size(), 1u);
  EXPECT_NEAR(narrow.impassable_gaps[0].gap, 0.2, 1e-12);
  EXPECT_TRUE(narrow.gaps_closed_by_zone.empty());
  EXPECT_TRUE(std::any_of(narrow.findings.begin(), narrow.findings.end(), [](const Finding& f) {
    return f.code == "gap_impassable" && f.severity == Severity::note &&
           f.message.find("impassable") != std::string::npos;
  }));

  const CheckReport pillars = check_scene(scene(
      "doorway", {{"obstacles",
                   "[{type: circle, center: [0, 0.6], radius: 0.1}, {type: circle, center: [0, "
                   "-0.3], radius: 0.1}, {type: circle, center: [0, 20], radius: 0.1}, {type: "
                   "circle, center: [0, 20.7], radius: 0.1}]"}}));
  ASSERT_EQ(pillars.gaps_closed_by_zone.size(), 1u);  // not (2, 3), far from every path
  const ObstacleGap& g = pillars.gaps_closed_by_zone[0];
  EXPECT_EQ(g.a, 0);
  EXPECT_EQ(g.b, 1);
  EXPECT_NEAR(g.gap, 0.7, 1e-12);
  EXPECT_NEAR(g.where.y(), 0.15, 1e-9);
  EXPECT_EQ(g.first_follower, 0);
  EXPECT_EQ(g.followers_passing, 1);
  EXPECT_TRUE(g.on_leader_path);
  const nlohmann::json j = check_report_json(scene("doorway"), pillars);
  EXPECT_EQ(j["obstacles"]["closed_gaps"][0]["first_follower"], "1");
  EXPECT_EQ(j["obstacles"]["closed_gaps"][0]["obstacles"], nlohmann::json({0, 1}));
}

// ---------------------------------------------------------------------------------------------
// Closed loop

/// The smallest surface distance less r_i over every follower, obstacle and sample, measured by
/// scanning them all (not through the index the controller uses).
class ObstacleClearance : public Monitor {
 public:
  std::string on_step(const Snapshot& s) override {
    for (int i = 0; i < s.model.follower_count(); ++i) {
      for (const Obstacle& o : s.model.obstacles) {
        min_ = std::min(
            min_, surface_point(o, s.state.position[i]).distance - s.model.followers[i].radius);
      }
    }
    return {};
  }
  double min() const { return min_; }

 private:
  double min_ = kInfinity;
};

struct Measured {
  RunMetrics metrics;
  RunEnd end;
  double clearance;
};

Measured measure(const Model& model) {
  MetricsMonitor metrics;
  ObstacleClearance clearance;
  Monitor* monitors[] = {&metrics, &clearance};
  Measured out{{}, run_simulation(model, monitors), 0};
  out.metrics = metrics.metrics();
  out.clearance = clearance.min();
  return out;
}

TEST(ObstacleRuns, TheShippedSmallScenesAreContactFreeAndReForm) {
  for (const char* name : {"doorway", "corridor"}) {
    const Model model = scene(name);
    const Measured m = measure(model);
    EXPECT_EQ(m.end.status, RunStatus::completed) << name << m.end.reason;
    EXPECT_EQ(m.metrics.contacts, 0) << name;
    EXPECT_EQ(m.metrics.obstacle_contacts, 0) << name;
    EXPECT_EQ(m.metrics.controller_obstacle_contact_samples, 0) << name;
    EXPECT_GE(m.clearance, model.params.safety_margin - 1e-5) << name;
    EXPECT_TRUE(m.metrics.time_to_formation.has_value()) << name;
    EXPECT_EQ(m.metrics.unresolved_deadlock_followers, 0) << name;
  }
}

/// Every follower's command u_i at every step, for measuring how much it jumps between steps.
class CommandLog : public Monitor {
 public:
  std::string on_step(const Snapshot& s) override {
    times.push_back(s.state.time);
    for (const FollowerCommand& c : s.commands) inputs.push_back(c.input);
    followers = s.commands.size();
    return {};
  }
  /// Mean over followers and steps from `from` on of |u_i(k+1) - u_i(k)| (m/s).
  double mean_step_change_from(double from) const {
    double total = 0;
    long count = 0;
    for (std::size_t k = 1; k < times.size(); ++k) {
      if (times[k - 1] < from) continue;
      for (std::size_t i = 0; i < followers; ++i)
        total += (inputs[k * followers + i] - inputs[(k - 1) * followers + i]).norm();
      count += static_cast<long>(followers);
    }
    return count > 0 ? total / static_cast<double>(count) : 0.0;
  }
  std::vector<double> times;
  std::vector<Vec2> inputs;
  std::size_t followers = 0;
};

// Fig. 4 of the doorway must be readable: once formed, the commands settle instead of flipping
// between +-1.7 m/s on every step as the explicit sign() made them (2.93 m/s mean step-to-step
// change with `sign_mode: sign`; the shipped `implicit` gives about 3e-4).
TEST(ObstacleRuns, TheDoorwaysCommandsDoNotChatterOnceFormed) {
  const Model model = scene("doorway");
  MetricsMonitor metrics;
  CommandLog log;
  Monitor* monitors[] = {&metrics, &log};
  const RunEnd end = run_simulation(model, monitors);
  ASSERT_EQ(end.status, RunStatus::completed) << end.reason;
  ASSERT_TRUE(metrics.metrics().time_to_formation.has_value());
  EXPECT_LE(log.mean_step_change_from(*metrics.metrics().time_to_formation), 0.2);
}

// Without (6) and the safety layer the doorway's wall is hit: the contacts above are not
// vacuous.
TEST(ObstacleRuns, WithoutAvoidanceAndSafetyTheDoorwayIsHit) {
  const Model model =
      scene("doorway", {{"parameters.avoidance", "false"}, {"parameters.safety", "false"}});
  const Measured m = measure(model);
  EXPECT_GT(m.metrics.obstacle_contacts, 0);
  EXPECT_LT(m.clearance, kPolygonSkin);  // Box2D keeps the bodies from sinking in: within its skin
}

// Never inside an obstacle, at a coarse and a fine step.
TEST(ObstacleRuns, NeverInsideAnObstacleAtCoarseAndFineSteps) {
  for (const char* dt : {"1e-2", "1e-4"}) {
    const Model model = scene("doorway", {{"time.dt", dt}});
    const Measured m = measure(model);
    EXPECT_EQ(m.end.status, RunStatus::completed) << dt << m.end.reason;
    EXPECT_GE(m.clearance, model.params.safety_margin - 1e-5) << dt;
    EXPECT_EQ(m.metrics.obstacle_contacts, 0) << dt;
  }
}

// A U-shaped trap of three convex pieces, open towards the follower, its target straight behind
// the trap's bottom: the follower runs in, is held, the deadlock rule fires (and is reported).
// Without the way-finding layer, which would steer round the trap's wall from the start.
const char* const kTrap = R"(time: {dt: 0.005, duration: 20}
parameters: {gamma: 1, safety: true, max_speed: 2, wayfinding: false}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {name: a, start: [-3, 0], offset: [3, 0], radius: 0.1}
graph:
  edges: [[L, a]]
obstacles:
  - {type: polygon, points: [[-1, -1], [-0.8, -1], [-0.8, 1], [-1, 1]]}
  - {type: polygon, points: [[-2.5, 1], [-0.8, 1], [-0.8, 1.2], [-2.5, 1.2]]}
  - {type: polygon, points: [[-2.5, -1.2], [-0.8, -1.2], [-0.8, -1], [-2.5, -1]]}
)";

TEST(ObstacleRuns, TheTrapExercisesTheDeadlockRule) {
  const Model model = load_scene_text(kTrap, "trap.yaml");
  const Measured m = measure(model);
  EXPECT_EQ(m.metrics.obstacle_contacts, 0);
  EXPECT_GE(m.clearance, model.params.safety_margin - 1e-5);
  EXPECT_GT(m.metrics.deadlock_events, 0);
  // Resolved exactly when the follower ends in formation; the summary never says otherwise.
  const bool formed =
      m.metrics.max_formation_error_final <= model.params.convergence_tolerance_or_default();
  EXPECT_EQ(m.metrics.unresolved_deadlock_followers == 0, formed);
  EXPECT_TRUE(formed) << "the boundary-following rule did not get out of the trap";
}

// The same trap with the rule's window so long that it never fires: the follower stays held.
TEST(ObstacleRuns, WithoutTheRuleTheTrapHolds) {
  const Model model =
      load_scene_text(kTrap, "trap.yaml", std::vector<Override>{{"deadlock_window", "100"}});
  const Measured m = measure(model);
  EXPECT_EQ(m.metrics.deadlock_events, 0);
  EXPECT_GT(m.metrics.max_formation_error_final, 1.0);
}

}  // namespace
}  // namespace ptnsb
