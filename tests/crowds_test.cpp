// Crowds: the safety layer, the speed limit and the deadlock rule on the antipodal swap (RVO2's
// Circle), where the paper's nearest-neighbour rule alone collides (docs/safety.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

namespace ptnsb {
namespace {

// The shipped antipodal scene, N followers of mixed radii on a circle roomy enough for them.
Model antipodal(int n, double dt, std::vector<Override> extra = {}) {
  const double circle = std::max(2.0, n * 0.3 / (2 * M_PI) * 1.6);
  std::vector<Override> o = {{"generate.followers.count", std::to_string(n)},
                             {"generate.followers.radius", "[0.05, 0.15]"},
                             {"generate.followers.starts.radius", std::to_string(circle)},
                             {"time.dt", std::to_string(dt)},
                             {"parameters.safety", "true"},
                             {"parameters.max_speed", "2"}};
  if (n == 2) {  // the perfectly symmetric case: no disturbance bound, nothing to break it
    o.push_back({"parameters.k_w", "0"});
    o.push_back({"parameters.gamma", "1"});
  }
  o.insert(o.end(), extra.begin(), extra.end());
  return testing::scene("crowd-antipodal", o);
}

class AntipodalSwap : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(AntipodalSwap, IsContactFreeWithinTheSpeedLimitAndEveryFollowerForms) {
  const auto [n, dt] = GetParam();
  const Model model = antipodal(n, dt);
  RunEnd end;
  const RunMetrics m = testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
  // Steps where a follower pinned from two sides could not meet every share at the assumed
  // disturbance k_w do occur (they are counted, docs/safety.md); with the real disturbance, here
  // none, the layer still keeps r_i + r_j + margin, less what Box2D's float positions eat.
  EXPECT_GE(m.min_clearance, model.params.safety_margin - 1e-5);
  EXPECT_LE(m.max_input_norm, model.params.max_speed * (1 + 1e-12));
  // No deadlock left: everyone is in formation at the end, and stays so from time_to_formation.
  EXPECT_LE(m.max_formation_error_final, model.params.convergence_tolerance_or_default());
  ASSERT_TRUE(m.time_to_formation.has_value());
  EXPECT_LT(*m.time_to_formation, model.duration);
  EXPECT_EQ(m.nonfinite_values, 0);
}

INSTANTIATE_TEST_SUITE_P(Crowds, AntipodalSwap,
                         ::testing::Combine(::testing::Values(2, 3, 4, 8, 16),
                                            ::testing::Values(1e-2, 1e-4)));

TEST(Crowds, WithoutTheLayerTheSameSwapCollides) {
  // The paper's law alone, with no speed limit either.
  const RunMetrics m = testing::run_metrics(
      antipodal(16, 1e-2, {{"parameters.safety", "false"}, {"parameters.max_speed", "1e300"}}));
  EXPECT_GT(m.contacts, 0);
}

TEST(Crowds, TheDisturbanceAtExactlyItsBoundCannotPushThemTogether) {
  // |w_i| = k_w = 2 exactly, in a direction that turns with time and differs per follower. The
  // commands need authority beyond the disturbance: a speed limit of 3 k_w.
  const Model model = antipodal(
      16, 1e-2,
      {{"disturbance", "['2*cos(5*t+i)', '2*sin(5*t+i)']"}, {"parameters.max_speed", "6"}});
  const RunMetrics m = testing::run_metrics(model);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_GE(m.min_clearance, model.params.safety_margin - 1e-5);
  EXPECT_EQ(m.safety_infeasible_samples, 0);
}

TEST(Crowds, TheSpeedLimitHoldsWithoutTheLayerToo) {
  const Model model =
      antipodal(8, 1e-2, {{"parameters.safety", "false"}, {"parameters.max_speed", "0.7"}});
  const RunMetrics m = testing::run_metrics(model);
  EXPECT_LE(m.max_input_norm, 0.7 * (1 + 1e-12));
  EXPECT_GT(m.saturated_samples, 0);
}

// Two followers exactly face to face on the x axis, swapping, with no disturbance: nothing but the
// deadlock rule can break the symmetry.
Model face_to_face(double deadlock_window) {
  const std::string yaml = R"(time: {dt: 0.01, duration: 10}
parameters: {gamma: 1, k_w: 0, safety: true, max_speed: 2, deadlock_window: )" +
                           std::to_string(deadlock_window) + R"(}
leader: {input: ["0", "0"]}
followers:
  - {start: [1, 0], offset: [-1, 0]}
  - {start: [-1, 0], offset: [1, 0]}
graph: {edges: [[L, "1"], [L, "2"]]}
)";
  return load_scene_text(yaml, "face-to-face.yaml");
}

TEST(Crowds, TheSymmetricSwapDeadlocksWithoutTheRuleAndFormsWithIt) {
  // A window longer than the run switches the rule off: the two stop face to face.
  const RunMetrics without = testing::run_metrics(face_to_face(1e6));
  EXPECT_EQ(without.contacts, 0);
  EXPECT_EQ(without.deadlock_events, 0);
  EXPECT_GT(without.max_formation_error_final, 1.0);
  const RunMetrics with = testing::run_metrics(face_to_face(0.5));
  EXPECT_EQ(with.contacts, 0);
  EXPECT_GT(with.deadlock_events, 0);
  EXPECT_LE(with.max_formation_error_final, 0.05);
}

// The layers on where they never bind change nothing: the paper scenes keep every bit.
TEST(Crowds, ThePaperScenesAreBitIdenticalWithTheLayerOnWhereItNeverBinds) {
  for (const char* scene : {"paper", "paper-corrected"}) {
    std::string trajectories[2];
    for (int on = 0; on < 2; ++on) {
      const std::string out = ::testing::TempDir() + "/ptnsb_layer_" + scene + std::to_string(on);
      const std::string command = std::string(PTNSB_BINARY) + " run " + scene +
                                  " --no-video --no-figures --force --out " + out +
                                  (on ? " --set safety=true" : "") + " 2>/dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
      trajectories[on] = testing::read_file(out + "/trajectory.csv");
    }
    EXPECT_GT(trajectories[0].size(), 10000u);
    EXPECT_EQ(trajectories[0], trajectories[1]) << scene;
  }
}

TEST(Crowds, FailOnContactExitsOneAndStillWritesEveryOutput) {
  const std::string out = ::testing::TempDir() + "/ptnsb_fail_on_contact";
  const std::string base =
      std::string(PTNSB_BINARY) + " run " + testing::scenes_dir() +
      "/crowd-antipodal.yaml --no-video --no-figures --force --fail-on-contact "
      "--duration 2 --out " +
      out;
  const int collided =
      std::system((base + " --set safety=false --set max_speed=1e300 2>/dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(collided));
  EXPECT_EQ(WEXITSTATUS(collided), 1);
  const nlohmann::json summary = nlohmann::json::parse(testing::read_file(out + "/summary.json"));
  EXPECT_GT(summary["contacts"].get<long>(), 0);
  EXPECT_EQ(summary["collision_free"], false);
  EXPECT_GT(testing::read_file(out + "/contacts.csv").size(), 100u);
  EXPECT_GT(testing::read_file(out + "/trajectory.csv").size(), 1000u);
  const int safe = std::system((base + " --set safety=true --set max_speed=2 2>/dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(safe));
  EXPECT_EQ(WEXITSTATUS(safe), 0);
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(out + "/summary.json"))["collision_free"],
            true);
}

}  // namespace
}  // namespace ptnsb
