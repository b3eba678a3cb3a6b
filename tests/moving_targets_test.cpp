// Formations that change shape (offsets as formulas of t, or an offsets: schedule) with delta_i'
// fed forward in (7), and a leader that replays a recorded path (leader.path).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "ptnsb/base/shell_quote.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::contains;

// Four followers on a star (each hears the leader, so the observer lags by one step only), no
// disturbance and k_w = 0 (no sign() term to hide a missing feed-forward), the diamond of radius 1
// rotating at 1 rad/s while the leader moves at (1, 0.5): |delta_i'| = 1 m/s.
std::string rotating_scene(double dt) {
  return "time: {dt: " + std::to_string(dt) +
         ", duration: 5}\n"
         "parameters: {gamma: 2, k_w: 0, sign_mode: implicit}\n"
         "leader: {input: [\"1\", \"0.5\"]}\n"
         "followers:\n"
         "  - {start: [0.5, 0.3], offset: [\"cos(t)\", \"sin(t)\"]}\n"
         "  - {start: [0.0, 0.3], offset: [\"-cos(t)\", \"-sin(t)\"]}\n"
         "  - {start: [0.4, -0.2], offset: [\"sin(t)\", \"-cos(t)\"]}\n"
         "  - {start: [-0.3, -0.4], offset: [\"-sin(t)\", \"cos(t)\"]}\n"
         "graph: {edges: [[L, \"1\"], [L, \"2\"], [L, \"3\"], [L, \"4\"]]}\n";
}

// The paper's law with delta_i' taken out of (7): the same State but for offset_rate, zeroed.
class WithoutOffsetFeedForward final : public NominalController {
 public:
  explicit WithoutOffsetFeedForward(const Model& model) : law_(make_controller(model)) {}
  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override {
    State copy = state;
    std::fill(copy.offset_rate.begin(), copy.offset_rate.end(), Vec2::Zero());
    law_->compute(model, copy, workspace, out);
  }

 private:
  std::shared_ptr<NominalController> law_;
};

// The largest |p_i - p_L - delta_i(t)| over every follower and every step from t0 + 3T on,
// on the exact integrator (no Box2D float round-off in the way of the dt scaling).
double max_error_after_prescribed_time(const Model& model, bool feed_forward) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, 1,
                  feed_forward ? nullptr : std::make_shared<WithoutOffsetFeedForward>(model));
  const double tau = model.params.prescribed_time(3);
  double worst = 0;
  for (;;) {
    const State& s = stepper.state();
    if (s.time >= tau - 1e-12) {
      for (int i = 0; i < model.follower_count(); ++i) {
        worst = std::max(worst, formation_error(model, s, i));
      }
    }
    if (stepper.step({}).stop) break;
  }
  return worst;
}

TEST(MovingTargets, RotatingFormationIsTrackedWithinTheSampledBandAndTheErrorHalvesWithDt) {
  std::vector<double> errors;
  for (double dt : {4e-3, 2e-3, 1e-3}) {
    const Model model = load_scene_text(rotating_scene(dt), "rotating.yaml");
    ASSERT_TRUE(model.offsets_vary());
    const double error = max_error_after_prescribed_time(model, true);
    // The band: one step of the leader's and the shape's motion, (|u_L| + |delta'|) dt.
    EXPECT_LT(error, (std::hypot(1.0, 0.5) + 1.0) * dt) << "dt = " << dt;
    errors.push_back(error);
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double ratio = errors[k - 1] / errors[k];
    EXPECT_GT(ratio, 1.8) << "errors " << errors[k - 1] << " -> " << errors[k];
    EXPECT_LT(ratio, 2.2) << "errors " << errors[k - 1] << " -> " << errors[k];
  }
}

TEST(MovingTargets, WithoutTheOffsetFeedForwardTheRotatingFormationIsNotTracked) {
  const double dt = 1e-3;
  const Model model = load_scene_text(rotating_scene(dt), "rotating.yaml");
  const double with = max_error_after_prescribed_time(model, true);
  const double without = max_error_after_prescribed_time(model, false);
  // Without delta_i' the error settles where c_if e = |delta_i'|: 1 / 4.2 m.
  EXPECT_GT(without, 0.2);
  EXPECT_GT(without, 50 * with);
}

TEST(MovingTargets, TheFormulaDerivativeIsTheFormulas) {
  const Model model = load_scene_text(rotating_scene(1e-3), "rotating.yaml");
  for (double t : {0.0, 0.7, 3.0, 41.0}) {
    const Vec2 rate = model.offset_rate_at(0, t);  // delta_1 = (cos t, sin t)
    EXPECT_NEAR(rate.x(), -std::sin(t), 1e-10) << t;
    EXPECT_NEAR(rate.y(), std::cos(t), 1e-10) << t;
  }
}

// A square that becomes a column and a square again: the blend is exact at its ends, and its
// derivative is the derivative of the blend (compared with a central difference of it).
TEST(MovingTargets, ScheduleBlendsSmoothlyAndItsRateIsTheBlendsDerivative) {
  const std::string yaml =
      "time: {dt: 0.001, duration: 10}\n"
      "leader: {input: [\"0\", \"0\"]}\n"
      "offsets:\n"
      "  - {t: 0, shape: [[1, 1], [-1, 1]]}\n"
      "  - {t: 2, over: 2, shape: [[0, 1], [0, -1]]}\n"
      "  - {t: 6, over: 1, shape: [[1, 1], [-1, 1]]}\n"
      "followers:\n"
      "  - {start: [3, 0]}\n"
      "  - {start: [-3, 0]}\n"
      "graph: {type: chain}\n";
  const Model model = load_scene_text(yaml, "schedule.yaml");
  EXPECT_EQ(model.followers[1].offset, Vec2(-1, 1));  // delta_i(t0)
  EXPECT_EQ(model.offset_at(1, 1.9), Vec2(-1, 1));
  EXPECT_EQ(model.offset_at(1, 2.0), Vec2(-1, 1));
  EXPECT_EQ(model.offset_at(1, 4.0), Vec2(0, -1));
  EXPECT_EQ(model.offset_at(1, 5.0), Vec2(0, -1));
  EXPECT_NEAR(model.offset_at(1, 3.0).y(), 0.0, 1e-15);  // half-way
  EXPECT_EQ(model.offset_at(1, 9.0), Vec2(-1, 1));
  for (double t : {2.1, 2.5, 3.0, 3.9, 6.3, 6.8}) {
    const double h = 1e-5;
    const Vec2 numeric = (model.offset_at(1, t + h) - model.offset_at(1, t - h)) / (2 * h);
    EXPECT_NEAR((model.offset_rate_at(1, t) - numeric).norm(), 0.0, 1e-8) << t;
  }
  EXPECT_EQ(model.offset_rate_at(1, 1.0), Vec2(0, 0));
  EXPECT_EQ(model.offset_rate_at(1, 5.0), Vec2(0, 0));
  // The largest rate is 15/8 of the jump over the blend, half-way: 15/8 sqrt(5) / 2.
  EXPECT_NEAR(model.offset_rate_at(1, 3.0).norm(), 15.0 / 8.0 * std::sqrt(5.0) / 2, 1e-12);
}

TEST(MovingTargets, ScheduleErrorsNameTheKey) {
  const std::string head =
      "time: {dt: 0.001, duration: 1}\n"
      "leader: {input: [\"0\", \"0\"]}\n"
      "followers: [{start: [3, 0]}, {start: [-3, 0]}]\n"
      "graph: {type: chain}\n";
  EXPECT_PRED2(contains, testing::scene_error_of(head + "offsets: [{t: 0, shape: [[1, 0]]}]\n"),
               "offsets[0].shape: expected one offset [x, y] per follower (2), got 1");
  EXPECT_PRED2(contains,
               testing::scene_error_of(head + "offsets: [{t: 0, shape: [[1, 0], [-1, 0]]}, "
                                              "{t: 1, shape: [[1, 0], [-1, 0]]}]\n"),
               "offsets[1].over: expected a finite number of seconds > 0");
  EXPECT_PRED2(contains,
               testing::scene_error_of(head + "offsets: [{t: 0, shape: [[1, 0], [-1, 0]]}, "
                                              "{t: 1, over: 2, shape: [[1, 0], [-1, 0]]}, "
                                              "{t: 2, over: 1, shape: [[1, 0], [-1, 0]]}]\n"),
               "offsets[2].t: expected a time at or after 3");
  const std::string twice =
      "time: {dt: 0.001, duration: 1}\n"
      "leader: {input: [\"0\", \"0\"]}\n"
      "offsets: [{t: 0, shape: [[1, 0], [-1, 0]]}]\n"
      "followers: [{start: [3, 0], offset: [1, 0]}, {start: [-3, 0]}]\n"
      "graph: {type: chain}\n";
  EXPECT_PRED2(contains, testing::scene_error_of(twice),
               "bad.yaml:4:37: followers[0].offset: given twice");
}

// The check samples the shape: two targets that meet, and a shape faster than max_speed, each
// named with the followers and the time.
TEST(MovingTargets, CheckFindsTargetsThatMeetAndShapesFasterThanTheSpeedLimit) {
  const std::string yaml =
      "time: {dt: 0.001, duration: 6}\n"
      "parameters: {max_speed: 2}\n"
      "leader: {input: [\"0\", \"0\"]}\n"
      "offsets:\n"
      "  - {t: 0, shape: [[1, 0], [-1, 0]]}\n"
      "  - {t: 4, over: 0.5, shape: [[-1, 0], [1, 0]]}\n"
      "followers:\n"
      "  - {name: a, start: [3, 0]}\n"
      "  - {name: b, start: [-3, 0]}\n"
      "graph: {type: chain}\n";
  const std::vector<Finding> findings = check_model(load_scene_text(yaml, "swap.yaml"));
  const auto message = [&](const std::string& code) {
    for (const Finding& f : findings) {
      if (f.code == code) return f.message;
    }
    return std::string("no ") + code;
  };
  // The two targets cross at the blend's middle, t = 4.25.
  EXPECT_PRED2(contains, message("moving_targets_overlap"),
               "at t = 4.25 the shape puts the targets of followers 'a' and 'b' 0 m apart");
  EXPECT_PRED2(contains, message("moving_targets_within_radius"), "followers 'a' and 'b'");
  // 15/8 * 2 / 0.5 = 7.5 m/s half-way.
  EXPECT_PRED2(contains, message("moving_targets_faster_than_speed_limit"),
               "the target of follower 'a' moves at |u_L + delta_i'| = 7.5 m/s");
  // The shipped rotating diamond keeps its targets sqrt(2) apart: none of these.
  for (const Finding& f : check_model(testing::scene("paper-rotating"))) {
    EXPECT_FALSE(f.code.starts_with("moving_targets")) << f.message;
  }
}

// --- A leader from data ---

std::filesystem::path write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string path_scene(const std::string& interpolate) {
  return "time: {dt: 0.01, duration: 4}\n"
         "parameters: {sign_mode: implicit}\n"
         "leader: {path: {file: path.csv, columns: [time, px, py], interpolate: " +
         interpolate +
         "}}\n"
         "followers: [{start: [1, 1], offset: [0, 1]}]\n"
         "graph: {type: chain}\n";
}

TEST(LeaderPath, InterpolatesExactlyAtItsSamplesAndItsInputIsThePathsSlope) {
  const auto dir = testing::fresh_directory("leader_path");
  write_text(dir / "path.csv", "time,px,py,note\n0,0,0,1\n1,2,0,1\n2.5,2,3,1\n4,-1,3,1\n");
  const std::vector<double> t = {0, 1, 2.5, 4};
  const std::vector<Vec2> p = {{0, 0}, {2, 0}, {2, 3}, {-1, 3}};
  for (const char* how : {"linear", "cubic"}) {
    const Model model = load_scene_file(write_text(dir / "scene.yaml", path_scene(how)));
    ASSERT_TRUE(model.leader_path) << how;
    EXPECT_EQ(model.leader_start, Vec2(0, 0)) << how;
    for (std::size_t k = 0; k < t.size(); ++k) {
      EXPECT_EQ(model.leader_path->position(t[k]), p[k]) << how << " at t = " << t[k];
    }
  }
  const Model linear = load_scene_file(write_text(dir / "scene.yaml", path_scene("linear")));
  // u_L is each segment's slope, on the segment (and from its first sample on).
  EXPECT_EQ(linear.leader_velocity(0.5), Vec2(2, 0));
  EXPECT_EQ(linear.leader_velocity(1.0), Vec2(0, 2));
  EXPECT_EQ(linear.leader_velocity(3.9), Vec2(-2, 0));
  EXPECT_EQ(linear.leader_velocity(4.5), Vec2(0, 0));  // after the last sample it stays
  // The cubic spline's u_L is its derivative: a central difference of the spline agrees.
  const Model cubic = load_scene_file(write_text(dir / "scene.yaml", path_scene("cubic")));
  for (double s : {0.3, 1.0, 1.7, 2.5, 3.2}) {
    const double h = 1e-6;
    const Vec2 numeric =
        (cubic.leader_path->position(s + h) - cubic.leader_path->position(s - h)) / (2 * h);
    EXPECT_NEAR((cubic.leader_velocity(s) - numeric).norm(), 0.0, 1e-6) << s;
  }
  // The check's gamma test is against sup |u_L,k| of the path: 2 for the linear one.
  const CheckReport report = check_scene(linear);
  EXPECT_DOUBLE_EQ(report.bounds.leader_input_x, 2);
  EXPECT_DOUBLE_EQ(report.bounds.leader_input_y, 2);
  // A run puts the leader on the path at every step.
  IntegratorPlant plant(linear);
  Stepper stepper(linear, plant);
  for (int k = 0; k < 150; ++k) stepper.step({});
  EXPECT_EQ(stepper.state().leader_position, linear.leader_path->position(1.5));
  EXPECT_NEAR((stepper.state().leader_position - Vec2(2, 1)).norm(), 0.0, 1e-12);
}

TEST(LeaderPath, RefusesDecreasingTimesAndNonFiniteValuesWithFileLineAndColumn) {
  const auto dir = testing::fresh_directory("leader_path_bad");
  const auto scene = write_text(dir / "scene.yaml", path_scene("linear"));
  const auto error_of = [&](const std::string& csv) {
    write_text(dir / "path.csv", csv);
    try {
      load_scene_file(scene);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = (dir / "path.csv").string();
  EXPECT_PRED2(contains, error_of("time,px,py\n0,0,0\n1,1,0\n0.5,2,0\n"),
               file + ":4:1: column 'time': the times must increase, but 0.5 follows 1");
  EXPECT_PRED2(contains, error_of("time,px,py\n0,0,0\n1,nan,0\n"),
               file + ":3:3: column 'px': expected a finite number, got 'nan'");
  EXPECT_PRED2(contains, error_of("time,px,py\n0,0,0\n1,1,inf\n"),
               file + ":3:5: column 'py': expected a finite number, got 'inf'");
  EXPECT_PRED2(contains, error_of("time,px,py\n0,0,0\n1,1,x\n"),
               file + ":3:5: column 'py': expected a number, got 'x'");
  EXPECT_PRED2(contains, error_of("t,x,y\n0,0,0\n1,1,0\n"),
               file + ":1:1: the header has no column 'time'");
  EXPECT_PRED2(contains, error_of("time,px,py\n0,0,0\n1,1\n"),
               file + ":3:1: expected 3 fields as the header has, got 2");
  std::filesystem::remove(dir / "path.csv");
  std::string missing = "no error";
  try {
    load_scene_file(scene);
  } catch (const SceneError& e) {
    missing = e.what();
  }
  EXPECT_PRED2(contains, missing, "leader.path.file: " + file);
}

// `ptnsb run` copies the recorded path into the run folder and scene.yaml names the copy: the
// folder reruns on its own, to the same trajectory.
TEST(LeaderPath, ARunFolderCarriesItsPathAndRerunsIt) {
  const auto dir = testing::fresh_directory("leader_path_run");
  const auto run = [&](const std::string& scene, const std::string& out) {
    const std::string command = "cd " + shell_quote(dir.string()) + " && " +
                                shell_quote(PTNSB_BINARY) + " run " + shell_quote(scene) +
                                " --duration 0.5 --no-video --no-figures --no-viewer --out " +
                                shell_quote(out) + " >/dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(run("leader-from-data", "first"), 0);
  EXPECT_EQ(testing::read_file(dir / "first" / "leader-path.csv"),
            testing::read_file(testing::scenes_dir() + "/leader-from-data.csv"));
  EXPECT_PRED2(contains, testing::read_file(dir / "first" / "scene.yaml"), "file: leader-path.csv");
  // From another directory, so that only the folder's own copy can be found.
  ASSERT_EQ(run((dir / "first" / "scene.yaml").string(), "second"), 0);
  EXPECT_EQ(testing::read_file(dir / "second" / "trajectory.csv"),
            testing::read_file(dir / "first" / "trajectory.csv"));
  EXPECT_FALSE(testing::read_file(dir / "first" / "trajectory.csv").empty());
}

}  // namespace
}  // namespace ptnsb
