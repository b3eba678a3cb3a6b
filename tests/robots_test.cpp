// Robots that turn (docs/robots.md): unicycle and differential-drive followers steered through a
// point ahead of the axle, on Box2D bodies that rotate. What the theory promises for the
// controlled point, measured as dt changes; the wheel limit checked at every step on the
// velocities Box2D holds; the point robot left as it was.
#include <box2d/b2_body.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/controller/orca.hpp"
#include "ptnsb/model/model_error.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/safety/wheel_limit.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::run_metrics;
using testing::scene;

bool has_finding(const Model& model, const std::string& code) {
  for (const Finding& f : check_model(model)) {
    if (f.code == code) return true;
  }
  return false;
}

// Theorem 1 for the controlled point q_i: within the sampled band by t0 + 3T, the band halving
// with dt as for a point robot (closed_loop_test.cpp), and the body p_i within l of it.
TEST(Robots, TheUnicyclePaperSceneBringsEveryControlledPointInByThePrescribedTime) {
  double previous_band = 0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    const Model model = scene("paper-unicycle", {{"time.dt", std::to_string(dt)}});
    RunEnd end;
    const RunMetrics m = run_metrics(model, &end);
    EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
    EXPECT_EQ(m.contacts, 0) << "dt = " << dt;
    EXPECT_EQ(m.nonfinite_values, 0);
    EXPECT_EQ(m.nonfinite_headings, 0);
    EXPECT_EQ(end.clipped_steps, 0) << "dt = " << dt;  // no move or turn Box2D would clip
    ASSERT_TRUE(m.formation_error_at_prescribed_time.has_value());
    const double band = m.max_formation_error_after_prescribed_time;
    EXPECT_LT(*m.formation_error_at_prescribed_time, 40 * dt) << "dt = " << dt;
    EXPECT_LT(band, 40 * dt) << "dt = " << dt;
    if (previous_band > 0) {
      EXPECT_GT(band / previous_band, 0.3) << "dt = " << dt;
      EXPECT_LT(band / previous_band, 0.7) << "dt = " << dt;
    }
    previous_band = band;
    // The body is l behind the controlled point: its error is within l of q's, and it really
    // is a turning body (l away, not on top of q).
    const double l = model.followers[0].robot.lookahead;
    EXPECT_LE(m.max_body_formation_error_after_prescribed_time, band + l + 1e-6) << "dt = " << dt;
    EXPECT_GT(m.max_body_formation_error_after_prescribed_time, l - band - 1e-6);
    EXPECT_GT(m.max_angular_speed, 1.0);
    EXPECT_LT(m.max_input_norm, 200);
  }
}

// Coarse steps: the headings and everything else stay finite, the inputs bounded, and a turn
// Box2D clips is one the check warned of.
TEST(Robots, HeadingsStayFiniteAtCoarseDt) {
  for (double dt : {5e-3, 1e-2, 2e-2}) {
    const Model model = scene("paper-unicycle", {{"time.dt", std::to_string(dt)}});
    RunEnd end;
    const RunMetrics m = run_metrics(model, &end);
    // Box2D clips a turn of more than a quarter per step: only where the check said it could.
    if (end.clipped_turn_steps > 0) {
      EXPECT_TRUE(has_finding(model, "lookahead_too_small_for_dt")) << "dt = " << dt;
    }
    EXPECT_EQ(m.nonfinite_values, 0) << "dt = " << dt;
    EXPECT_EQ(m.nonfinite_headings, 0) << "dt = " << dt;
    EXPECT_LT(m.max_input_norm, 200) << "dt = " << dt;
    EXPECT_EQ(m.contacts, 0) << "dt = " << dt;
  }
}

// Steps `model` on Box2D and, after every step, reads back the velocities the bodies held and
// returns the largest |v| + |omega| b / 2 of a follower, with b = `wheel_base` (what the wheels
// of a diff_drive robot turned at: Box2D's own numbers, not the controller's).
struct WheelRun {
  double max_wheel_speed = 0;
  long contacts = 0;
  long followers_away_final = 0;
  long steps = 0;
};
WheelRun run_reading_wheels(const Model& model, double wheel_base) {
  Box2DPlant plant(model);
  Stepper stepper(model, plant);
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics};
  WheelRun out;
  for (;;) {
    const Stepper::Outcome outcome = stepper.step(monitors);
    if (outcome.stop) break;
    ++out.steps;
    for (std::size_t i = 0; i < plant.bodies().size(); ++i) {
      const b2Body* body = plant.bodies()[i];
      const b2Vec2 v = body->GetLinearVelocity();
      const double speed = std::hypot(v.x, v.y);  // w_i = 0: the body moves along its heading
      const double omega = body->GetAngularVelocity();
      out.max_wheel_speed = std::max(out.max_wheel_speed, speed + std::abs(omega) * wheel_base / 2);
    }
  }
  out.contacts = metrics.metrics().contacts + metrics.metrics().obstacle_contacts;
  out.followers_away_final = metrics.metrics().followers_away_final;
  return out;
}

// The differential-drive crowd: contact-free, formed, and the wheel limit held at every step,
// by the controller's account (metrics, per step) and by Box2D's (the bodies' velocities).
TEST(Robots, TheDiffDriveCrowdIsContactFreeWithinTheWheelLimitAtEveryStep) {
  for (double dt : {1e-2, 5e-3}) {
    const Model model = scene("crowd-antipodal-diff-drive", {{"time.dt", std::to_string(dt)}});
    const double limit = model.followers[0].robot.max_wheel_speed;
    const RunMetrics m = run_metrics(model);
    EXPECT_EQ(m.contacts, 0) << "dt = " << dt;
    EXPECT_EQ(m.controller_contact_samples, 0) << "dt = " << dt;
    EXPECT_EQ(m.followers_away_final, 0) << "dt = " << dt;
    EXPECT_EQ(m.wheel_limit_exceeded_samples, 0) << "dt = " << dt;
    EXPECT_LE(m.max_wheel_speed_used, limit * (1 + 1e-9)) << "dt = " << dt;
    EXPECT_GT(m.max_wheel_speed_used, 0.9 * limit) << "dt = " << dt;  // the limit is reached
    EXPECT_EQ(m.nonfinite_headings, 0);
    const WheelRun box2d = run_reading_wheels(model, model.followers[0].robot.wheel_base);
    EXPECT_GT(box2d.steps, 0);
    EXPECT_EQ(box2d.contacts, 0);
    EXPECT_LE(box2d.max_wheel_speed, limit * (1 + 1e-5)) << "dt = " << dt;  // Box2D's floats
  }
}

// The per-step wheel check can fail: the same robots as unicycles (no wheel limit in the program)
// under the same speed limit ask more of wheels 0.1 m apart than 1 m/s.
TEST(Robots, WithoutTheWheelLimitTheSameCrowdExceedsIt) {
  const Model model = scene("crowd-antipodal-diff-drive", {{"robot", "unicycle"}});
  const WheelRun box2d = run_reading_wheels(model, 0.1);
  EXPECT_GT(box2d.max_wheel_speed, 1.05);
}

// The arena: walls, the deadlock rule and the liveness rule with diff_drive robots.
TEST(Robots, TheArenaFormsContactFreeWithinTheWheelLimit) {
  const Model model = scene("robotarium-arena");
  const RunMetrics m = run_metrics(model);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.obstacle_contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
  EXPECT_EQ(m.followers_away_final, 0);
  EXPECT_EQ(m.unresolved_deadlock_followers, 0);
  EXPECT_EQ(m.wheel_limit_exceeded_samples, 0);
  EXPECT_LE(m.max_wheel_speed_used, 0.2 * (1 + 1e-9));
  EXPECT_TRUE(m.time_to_formation.has_value());
}

// `robot: point` is the paper's disc: a scene that says so, with the robot keys of a turning one
// beside it (ignored for a point), runs the same steps bit for bit as the scene without them.
// (That the scenes without them run as before robots existed was compared against the build
// before, with cmp on trajectory.csv: docs/robots.md.)
TEST(Robots, PointRobotsAreAsBeforeBitForBit) {
  const Model plain = scene("crowd-permutation", {{"duration", "3"}});
  const Model said = scene("crowd-permutation", {{"duration", "3"},
                                                 {"robot", "point"},
                                                 {"lookahead", "0.2"},
                                                 {"wheel_base", "0.3"},
                                                 {"max_wheel_speed", "0.5"}});
  EXPECT_FALSE(said.has_turning_robots());
  EXPECT_EQ(said.followers[0].extent(), said.followers[0].radius);
  Box2DPlant box_a(plain), box_b(said);
  Stepper sa(plain, box_a), sb(said, box_b);
  for (int k = 0; k < 300; ++k) {
    sa.step({});
    sb.step({});
  }
  ASSERT_EQ(sa.state().position.size(), sb.state().position.size());
  for (std::size_t i = 0; i < sa.state().position.size(); ++i) {
    EXPECT_EQ(sa.state().position[i], sb.state().position[i]) << i;
    EXPECT_EQ(sa.state().heading[i], 0.0);
  }
  EXPECT_TRUE(sa.linear_speeds().empty());
}

// The heading defaults towards the first target; a scene may give it per follower, and the
// controlled point starts l ahead of the axle along it.
TEST(Robots, TheHeadingDefaultsTowardsTheFirstTargetAndQStartsAhead) {
  const Model model = load_scene_text(
      "time: {dt: 1.0e-3, duration: 1}\n"
      "parameters: {robot: unicycle, lookahead: 0.2}\n"
      "leader: {start: [0, 0], input: [\"0\", \"0\"]}\n"
      "followers:\n"
      "  - {name: a, start: [0, 0], offset: [0, 2]}\n"
      "  - {name: b, start: [1, 0], offset: [1, -2], heading: 3.14159265358979}\n"
      "  - {name: c, start: [-1, 0], offset: [-1, 1], robot: point}\n"
      "graph: {edges: [[L, a], [L, b], [L, c]]}\n",
      "headings.yaml");
  EXPECT_NEAR(model.followers[0].robot.heading, M_PI / 2, 1e-12);
  EXPECT_NEAR(model.followers[1].robot.heading, M_PI, 1e-12);
  EXPECT_FALSE(model.followers[2].robot.turns());
  EXPECT_EQ(model.followers[2].robot.lookahead, 0.0);
  const State s = State::initial(model);
  EXPECT_NEAR(s.position[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(s.position[0].y(), 0.2, 1e-12);
  EXPECT_NEAR(s.position[1].x(), 0.8, 1e-12);
  EXPECT_EQ(s.position[2], Vec2(-1, 0));
  EXPECT_NEAR(body_position(model, s, 1).x(), 1.0, 1e-12);
}

// On the exact integrator, one step of (v, omega) from u moves q_i by dt u to within the arc
// bound |u|^2 dt^2 / (2 l) that the safety layer adds (docs/robots.md), and by (e_perp.u)^2 dt^2
// / (2 l) to leading order: the bound is reached for a turn across the heading.
TEST(Robots, OneStepLeavesTheChordByAtMostTheArcBound) {
  const Model model = load_scene_text(
      "time: {dt: 1.0e-2, duration: 1}\n"
      "parameters: {robot: unicycle, lookahead: 0.05, max_speed: 1}\n"
      "leader: {start: [0, 0], input: [\"0\", \"0\"]}\n"
      "disturbance: [\"0\", \"0\"]\n"
      "followers:\n"
      "  - {name: a, start: [0, 0], offset: [0, 2], heading: 0}\n"
      "graph: {edges: [[L, a]]}\n",
      "arc.yaml");
  for (const Vec2& u : {Vec2(0, 1), Vec2(0.6, 0.8), Vec2(1, 0), Vec2(-0.7, 0.7)}) {
    IntegratorPlant plant(model);
    auto commands = std::make_shared<ExternalCommands>(1);
    commands->set(std::vector<Vec2>{u});
    Stepper stepper(model, plant, 1, commands);
    const Vec2 q0 = stepper.state().position[0];
    stepper.step({});
    const Vec2 applied = stepper.commands()[0].input;  // after the speed limit
    const double off_chord = (stepper.state().position[0] - (q0 + model.dt * applied)).norm();
    const double bound = applied.squaredNorm() * model.dt * model.dt / (2 * 0.05);
    EXPECT_LE(off_chord, bound * (1 + 1e-9)) << u.transpose();
    // To leading order the arc leaves the chord by (e_perp.u)^2 dt^2 / (2 l) (the next term is
    // (omega dt)^2 / 12 of it, 0.3 % here): the bound is tight for a turn across the heading.
    const double across = applied.y();  // the heading is +x
    const double leading = across * across * model.dt * model.dt / (2 * 0.05);
    EXPECT_NEAR(off_chord, leading, 0.01 * bound) << u.transpose();
  }
}

// What a scene gets wrong about its robots is named by key path.
TEST(Robots, BadRobotSettingsAreNamedByKeyPath) {
  const auto error_of = [](const std::string& parameters, const std::string& follower) {
    try {
      load_scene_text(
          "time: {dt: 1.0e-3, duration: 1}\n"
          "parameters: {" +
              parameters +
              "}\n"
              "leader: {start: [0, 0], input: [\"0\", \"0\"]}\n"
              "followers:\n"
              "  - {name: a, start: [0, 0], offset: [0, 2]" +
              follower +
              "}\n"
              "graph: {edges: [[L, a]]}\n",
          "bad.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("robot: tank", "").find("expected point, unicycle or diff_drive"),
            std::string::npos)
      << error_of("robot: tank", "");
  EXPECT_NE(error_of("robot: unicycle", ", lookahead: 0").find("followers[0].lookahead"),
            std::string::npos);
  EXPECT_NE(error_of("robot: unicycle, safety: true", "").find("parameters.max_speed"),
            std::string::npos);
  EXPECT_EQ(error_of("robot: diff_drive, safety: true, max_wheel_speed: 1", ""), "");
  EXPECT_NE(error_of("robot: diff_drive, controller: orca", "").find("parameters.controller"),
            std::string::npos);
  EXPECT_NE(error_of("", ", robot: diff_drive, wheel_base: -1").find("followers[0].wheel_base"),
            std::string::npos);
  // Beyond what float and the coordinates allow (omega = u / l): refused by compile(), so also
  // for Python and the C++ API, which do not run the check.
  EXPECT_NE(error_of("robot: unicycle, lookahead: 1.0e-9", "").find("parameters.lookahead"),
            std::string::npos);
  EXPECT_NE(error_of("robot: unicycle, lookahead: 1.0e+9", "").find("parameters.lookahead"),
            std::string::npos);
  EXPECT_NE(error_of("robot: diff_drive, max_wheel_speed: 1.0e+200", "")
                .find("parameters.max_wheel_speed"),
            std::string::npos);
}

// `ptnsb check` says when a lookahead is too short for dt (Box2D clips a turn of more than a
// quarter per step: an error with the safety layer, whose arc bound it voids), when the wheels
// cannot reach the targets by t0 + 3T, when the discs about the controlled points start
// overlapping, when the arc term leaves the layer no room, and it checks R against r + l.
TEST(Robots, TheCheckFlagsWhatTurningRobotsGetWrong) {
  EXPECT_FALSE(has_finding(scene("paper-unicycle"), "lookahead_too_small_for_dt"));
  EXPECT_TRUE(
      has_finding(scene("paper-unicycle", {{"lookahead", "0.001"}}), "lookahead_too_small_for_dt"));
  // A diff_drive robot turns at most 2 V_w / b whatever its lookahead: 3.8 rad/s here.
  EXPECT_FALSE(has_finding(scene("robotarium-arena", {{"lookahead", "0.001"}}),
                           "lookahead_too_small_for_dt"));
  const std::vector<Finding> unicycles = check_model(
      scene("crowd-antipodal-diff-drive", {{"robot", "unicycle"}, {"lookahead", "0.001"}}));
  bool error = false;
  for (const Finding& f : unicycles) {
    error = error || (f.code == "lookahead_too_small_for_dt" && f.severity == Severity::error);
  }
  EXPECT_TRUE(error) << "with the safety layer on, a clipped turn is an error";

  EXPECT_FALSE(has_finding(scene("robotarium-arena"), "wheel_limit_misses_prescribed_time"));
  EXPECT_TRUE(has_finding(scene("robotarium-arena", {{"T", "1"}, {"max_speed", "1"}}),
                          "wheel_limit_misses_prescribed_time"));

  EXPECT_FALSE(has_finding(scene("robotarium-arena"), "controlled_discs_overlap_at_start"));
  EXPECT_FALSE(has_finding(scene("robotarium-arena"), "R_not_above_rij"));
  const Model long_nose = scene("robotarium-arena", {{"lookahead", "0.2"}});
  EXPECT_TRUE(has_finding(long_nose, "controlled_discs_overlap_at_start"));
  EXPECT_TRUE(has_finding(long_nose, "R_not_above_rij"));  // 2 (0.055 + 0.2) > R = 0.25

  EXPECT_FALSE(has_finding(scene("crowd-antipodal-diff-drive"), "arc_bound_exceeds_speed"));
  EXPECT_TRUE(has_finding(scene("crowd-antipodal-diff-drive",
                                {{"robot", "unicycle"}, {"lookahead", "0.01"}, {"k_w", "0.5"}}),
                          "arc_bound_exceeds_speed"));
}

// The plant must turn its bodies, and a law of final velocities (which skips the safety stage)
// cannot drive wheels with a limit.
TEST(Robots, TheStepperRefusesWhatCannotKeepTheRobotsModel) {
  struct PointPlant final : Plant {
    explicit PointPlant(int count) : n(count) {}
    int follower_count() const override { return n; }
    void read_positions(std::span<Vec2> out) const override {
      std::fill(out.begin(), out.end(), Vec2::Zero());
    }
    void set_velocities(std::span<const Vec2>) override {}
    void step(double, long, double) override {}
    std::span<const ContactEvent> contacts() const override { return {}; }
    int n;
  };
  const Model unicycles = scene("paper-unicycle");
  PointPlant points(unicycles.follower_count());
  EXPECT_THROW(Stepper(unicycles, points), std::invalid_argument);
  const Model wheels = scene("crowd-antipodal-diff-drive");
  IntegratorPlant plant(wheels);
  EXPECT_THROW(Stepper(wheels, plant, 1, std::make_shared<OrcaController>()),
               std::invalid_argument);
  Stepper stepper(wheels, plant);
  EXPECT_THROW(stepper.set_controller(std::make_shared<OrcaController>()), std::invalid_argument);
}

// Any finite heading is kept in [-pi, pi] (Box2D stores the angle as a float).
TEST(Robots, AHeadingIsKeptWithinPlusMinusPi) {
  const Model model =
      scene("paper-unicycle", {{"followers[0].heading", "1e300"}, {"followers[1].heading", "7"}});
  EXPECT_LE(std::abs(model.followers[0].robot.heading), M_PI);
  EXPECT_NEAR(model.followers[1].robot.heading, 7 - 2 * M_PI, 1e-12);
}

}  // namespace
}  // namespace ptnsb
