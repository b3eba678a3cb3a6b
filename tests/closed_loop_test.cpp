// The paper's closed loop on Box2D: what Theorem 1 promises, measured as dt changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

RunMetrics corrected_at(double dt, const std::string& sign_mode = "sign") {
  return testing::run_metrics(testing::scene(
      "paper-corrected", {{"time.dt", std::to_string(dt)}, {"sign_mode", sign_mode}}));
}

// One follower from the origin to the offset (3, 4) or (0, 3) of a leader that stands still or
// moves along +x at `leader_speed`, under max_speed = 1, with no disturbance.
Model one_follower(const std::string& offset, double leader_speed, double duration) {
  return load_scene_text(
      "name: straight\n"
      "time: {dt: 1.0e-2, duration: " +
          std::to_string(duration) +
          "}\n"
          "parameters: {sign_mode: implicit, max_speed: 1, gamma: 3}\n"
          "leader: {start: [0, 0], input: [\"" +
          std::to_string(leader_speed) +
          "\", \"0\"]}\n"
          "disturbance: [\"0\", \"0\"]\n"
          "followers:\n"
          "  - {name: a, start: [0, 0], offset: " +
          offset +
          ", radius: 0.1}\n"
          "graph: {edges: [[L, a]]}\n",
      "straight.yaml");
}

// formation_lower_bound is the straight-line time at max_speed to within the tolerance (R / 10 =
// 0.05) of the target: (5 - 0.05) / 1 for a still leader, and for one moving at 0.5 m/s the root
// of |(0.5 t, 3)| - 0.05 = t, exact because the leader moves straight between samples. The run
// cannot beat it (efficiency >= 1), and time_to_formation is the follower's time_to_target.
TEST(Verdicts, TheStraightLineBoundIsExactAndTheRunDoesNotBeatIt) {
  const RunMetrics still = testing::run_metrics(one_follower("[3, 4]", 0, 10));
  ASSERT_TRUE(still.formation_lower_bound.has_value());
  EXPECT_NEAR(*still.formation_lower_bound, 4.95, 1e-12);
  ASSERT_TRUE(still.time_to_formation.has_value());
  ASSERT_EQ(still.follower_outcomes.size(), 1u);
  EXPECT_EQ(still.follower_outcomes[0].time_to_target, still.time_to_formation);
  ASSERT_TRUE(still.efficiency().has_value());
  EXPECT_GE(*still.efficiency(), 1.0);
  EXPECT_DOUBLE_EQ(*still.efficiency(), *still.time_to_formation / 4.95);

  const RunMetrics moving = testing::run_metrics(one_follower("[0, 3]", 0.5, 10));
  const double tol = 0.05;  // 0.75 t^2 + 2 tol t + tol^2 - 9 = 0
  const double expected = (-2 * tol + std::sqrt(4 * tol * tol - 3 * (tol * tol - 9))) / 1.5;
  ASSERT_TRUE(moving.formation_lower_bound.has_value());
  EXPECT_NEAR(*moving.formation_lower_bound, expected, 1e-9);
  ASSERT_TRUE(moving.efficiency().has_value());
  EXPECT_GE(*moving.efficiency(), 1.0);
}

// No bound when the target runs away faster than max_speed (then no efficiency either), when the
// run ends before the target is within reach, or without a speed limit.
TEST(Verdicts, TheBoundIsNullWhenItIsUnknownOrMeaningless) {
  const RunMetrics away = testing::run_metrics(one_follower("[0, 3]", 2, 3));
  EXPECT_FALSE(away.formation_lower_bound.has_value());
  EXPECT_FALSE(away.efficiency().has_value());
  EXPECT_FALSE(away.follower_outcomes.at(0).time_to_target.has_value());
  EXPECT_FALSE(testing::run_metrics(one_follower("[3, 4]", 0, 2)).formation_lower_bound);
  Model unlimited = one_follower("[3, 4]", 0, 1);
  unlimited.params.max_speed = kInfinity;
  EXPECT_FALSE(testing::run_metrics(unlimited).formation_lower_bound.has_value());
}

TEST(PaperCorrected, NoContactsAndTheFormationBandHalvesWithDt) {
  double previous_band = 0, first_input = 0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    const RunMetrics m = corrected_at(dt);
    EXPECT_EQ(m.contacts, 0) << "dt = " << dt;
    EXPECT_EQ(m.nonfinite_values, 0);
    EXPECT_EQ(m.controller_contact_samples, 0);
    EXPECT_GT(m.min_distance, 0.2) << "dt = " << dt;
    ASSERT_TRUE(m.formation_error_at_prescribed_time.has_value());
    ASSERT_TRUE(m.observer_error_at_T.has_value());
    const double band = m.max_formation_error_after_prescribed_time;
    EXPECT_LT(band, 40 * dt) << "dt = " << dt;
    EXPECT_LT(*m.formation_error_at_prescribed_time, 40 * dt);
    EXPECT_LT(*m.observer_error_at_T, 60 * dt);
    if (previous_band > 0) {
      EXPECT_GT(band / previous_band, 0.3) << "dt = " << dt;
      EXPECT_LT(band / previous_band, 0.7) << "dt = " << dt;
    }
    previous_band = band;
    // Bounded inputs: the bound does not grow as dt shrinks.
    if (first_input == 0) first_input = m.max_input_norm;
    EXPECT_LT(m.max_input_norm, 1.3 * first_input) << "dt = " << dt;
    EXPECT_LT(m.max_input_norm, 200);
  }
}

TEST(PaperCorrected, ImplicitSignRemovesChattering) {
  const RunMetrics sign = corrected_at(1e-3, "sign");
  const RunMetrics implicit = corrected_at(1e-3, "implicit");
  EXPECT_EQ(implicit.contacts, 0);
  EXPECT_EQ(implicit.nonfinite_values, 0);
  EXPECT_LT(implicit.max_formation_error_after_prescribed_time,
            sign.max_formation_error_after_prescribed_time);
}

TEST(PaperCorrected, CoarseDtStaysStableAndFinite) {
  for (double dt : {1e-2, 2e-2}) {
    const RunMetrics m = corrected_at(dt);
    EXPECT_EQ(m.nonfinite_values, 0);
    EXPECT_LT(m.max_input_norm, 200) << "dt = " << dt;
    EXPECT_LT(m.max_formation_error_after_prescribed_time, 40 * dt) << "dt = " << dt;
  }
}

TEST(Paper, GammaViolationIsReportedAndTheObserverDoesNotConverge) {
  const Model paper = testing::scene("paper");
  bool flagged = false;
  for (const Finding& f : check_model(paper))
    flagged = flagged || f.code == "gamma_below_leader_input";
  EXPECT_TRUE(flagged);
  bool corrected_flagged = false;
  for (const Finding& f : check_model(testing::scene("paper-corrected"))) {
    corrected_flagged = corrected_flagged || f.severity != Severity::note;
  }
  EXPECT_FALSE(corrected_flagged);
  const RunMetrics m = testing::run_metrics(paper);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_GT(m.max_formation_error_after_prescribed_time, 0.1);
}

// Two followers whose formation targets overlap: with (6) off, Box2D must report contacts.
const char* const kCollisionCourse = R"(name: collision-course
time: {dt: 1.0e-3, duration: 3}
parameters: {R: 0.5, avoidance: %s}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {start: [-1, 0], offset: [0, 0], radius: 0.1, initial_estimate: [0, 0]}
  - {start: [1, 0], offset: [0.05, 0], radius: 0.1, initial_estimate: [0, 0]}
graph: {edges: [[L, "1"], [L, "2"]]}
)";

Model collision_course(bool avoidance) {
  char yaml[1024];
  std::snprintf(yaml, sizeof yaml, kCollisionCourse, avoidance ? "true" : "false");
  return load_scene_text(yaml, "collision-course");
}

TEST(CollisionCheck, BoxTwoDReportsContactsWhenAvoidanceIsOff) {
  const RunMetrics off = testing::run_metrics(collision_course(false));
  EXPECT_GT(off.contacts, 0);
  EXPECT_LT(off.min_distance, 0.2 + 1e-3);
  const RunMetrics on = testing::run_metrics(collision_course(true));
  EXPECT_EQ(on.contacts, 0);
  EXPECT_GT(on.min_distance, 0.2);
}

TEST(Program, SameSceneTwiceGivesIdenticalTrajectories) {
  const std::string base = testing::fresh_directory("determinism").string() + "/";
  for (const char* run : {"a", "b"}) {
    const std::string command = std::string(PTNSB_BINARY) + " run --duration 1.5 --force --out " +
                                base + run + " 2>/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  const std::string a = testing::read_file(base + "a/trajectory.csv");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, testing::read_file(base + "b/trajectory.csv"));
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict");
}

// The refactors of the loop must not change a bit of the default scene's trajectory: the hash was
// taken before the Stepper replaced the plug-in's deferred commit, and is checked in.
TEST(Program, PaperCorrectedTrajectoryMatchesTheCheckedInHash) {
  const std::string out = testing::fresh_directory("hash").string();
  const std::string command =
      std::string(PTNSB_BINARY) + " run --no-video --no-figures --force --out " + out +
      " 2>/dev/null && cd " + out + " && sha256sum trajectory.csv > sha256.txt";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string expected =
      testing::read_file(PTNSB_SOURCE_DIR "/tests/data/paper-corrected.trajectory.sha256");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(testing::read_file(out + "/sha256.txt"), expected);
}

// Box2D integrates in float; the exact integrator in double. Both must close the same loop.
TEST(PaperCorrected, Box2DAndTheExactIntegratorAgree) {
  const Model model = testing::scene("paper-corrected");
  const RunMetrics box2d = testing::run_metrics(model);
  IntegratorPlant exact(model);
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics};
  run_simulation(model, exact, monitors);
  const RunMetrics& m = metrics.metrics();
  ASSERT_TRUE(m.formation_error_at_prescribed_time && box2d.formation_error_at_prescribed_time);
  EXPECT_NEAR(*m.formation_error_at_prescribed_time, *box2d.formation_error_at_prescribed_time,
              5e-3);
  EXPECT_NEAR(m.min_distance, box2d.min_distance, 1e-3);
  EXPECT_NEAR(m.max_input_norm, box2d.max_input_norm, 0.05 * box2d.max_input_norm);
}

}  // namespace
}  // namespace ptnsb
