// Crowds: the safety layer, the speed limit and the deadlock rule on the antipodal swap (RVO2's
// Circle), where the paper's nearest-neighbour rule alone collides (docs/safety.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crowd_support.hpp"
#include "ptnsb/controller/controller.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {
namespace {

using testing::antipodal;

class AntipodalSwap : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(AntipodalSwap, IsContactFreeWithinTheSpeedLimitAndEveryFollowerForms) {
  const auto [n, dt] = GetParam();
  testing::expect_swap_forms_contact_free(antipodal(n, dt));
}

// N = 64 and 256 at dt = 1e-4 take minutes: they are in the long tests (crowds_long_test.cpp).
INSTANTIATE_TEST_SUITE_P(Crowds, AntipodalSwap,
                         ::testing::Values(std::tuple{2, 1e-2}, std::tuple{3, 1e-2},
                                           std::tuple{4, 1e-2}, std::tuple{8, 1e-2},
                                           std::tuple{16, 1e-2}, std::tuple{32, 1e-2},
                                           std::tuple{64, 1e-2}, std::tuple{256, 1e-2},
                                           std::tuple{2, 1e-4}, std::tuple{3, 1e-4},
                                           std::tuple{4, 1e-4}, std::tuple{8, 1e-4},
                                           std::tuple{16, 1e-4}, std::tuple{32, 1e-4}));

// The shipped crowd scenes as they are: the crossing squads and the dense permutation include
// followers that reach their targets early and stand on others' paths.
TEST(Crowds, EveryShippedCrowdSceneFormsContactFree) {
  for (const char* name :
       {"crowd-antipodal", "crowd-crossing", "crowd-permutation", "crowd-noisy"}) {
    SCOPED_TRACE(name);
    testing::expect_swap_forms_contact_free(testing::scene(name));
  }
}

TEST(Crowds, WithoutTheLayerTheSameSwapCollides) {
  // The paper's law alone, with no speed limit either.
  const RunMetrics m = testing::run_metrics(
      antipodal(16, 1e-2, {{"parameters.safety", "false"}, {"parameters.max_speed", "1e300"}}));
  EXPECT_GT(m.contacts, 0);
}

TEST(Crowds, TheDisturbanceAtExactlyItsBoundCannotPushThemTogether) {
  // |w_i| = k_w = 2 exactly, in a direction that turns with time and differs per follower. The
  // commands need authority beyond the disturbance: a speed limit of 3 k_w.
  // With the even split every share is met. With the liveness rule's 0.25 share, a follower
  // squeezed between two higher-ranked neighbours inside their bands cannot retreat from both at
  // the assumed worst disturbance on some steps (counted; docs/liveness.md): the margin still
  // holds against the real one.
  for (const char* liveness : {"false", "true"}) {
    SCOPED_TRACE(liveness);
    std::vector<Override> o = {{"disturbance", "['2*cos(5*t+i)', '2*sin(5*t+i)']"},
                               {"parameters.max_speed", "6"},
                               {"parameters.liveness", liveness}};
    const Model model = antipodal(16, 1e-2, o);
    const RunMetrics m = testing::run_metrics(model);
    EXPECT_EQ(m.contacts, 0);
    EXPECT_GE(m.min_clearance, model.params.safety_margin - 1e-5);
    if (std::string(liveness) == "false") {
      EXPECT_EQ(m.safety_infeasible_samples, 0);
    }
  }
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
// The deadlock rule's own tests run it without the liveness rule, which resolves this case too
// (Liveness.TheSymmetricSwapFormsWithTheLivenessRuleAlone).
Model face_to_face(double deadlock_window, bool liveness = false) {
  const std::string yaml = R"(time: {dt: 0.01, duration: 10}
parameters: {gamma: 1, k_w: 0, safety: true, max_speed: 2, deadlock_window: )" +
                           std::to_string(deadlock_window) +
                           ", liveness: " + (liveness ? "true" : "false") + R"(}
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

// The liveness rule alone (the deadlock rule's window longer than the run): the two are held face
// to face, the higher-ranked one keeps its way and the other gives way to it (docs/liveness.md).
TEST(Liveness, TheSymmetricSwapFormsWithTheLivenessRuleAlone) {
  const RunMetrics m = testing::run_metrics(face_to_face(1e6, true));
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.deadlock_events, 0);
  EXPECT_LE(m.max_formation_error_final, 0.05);
}

// The layers on where they never bind change nothing: the paper scenes keep every bit.
TEST(Crowds, ThePaperScenesAreBitIdenticalWithTheLayerOnWhereItNeverBinds) {
  for (const char* scene : {"paper", "paper-corrected"}) {
    std::string trajectories[2];
    for (int on = 0; on < 2; ++on) {
      const std::string out =
          testing::fresh_directory(std::string("layer_") + scene + std::to_string(on)).string();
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
  const std::string out = testing::fresh_directory("fail_on_contact").string();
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

// The safety stage's two phases: every follower's command and next stage state come from the
// snapshot and the committed stage state only, so applying the followers in reverse order gives
// bitwise what the stepper gave, and nothing changes before commit(). Checked at every step of a
// swap where the deadlock rule fires, and of the doorway, where it follows the wall.
bool same_stage_state(const SafetyFollowerState& a, const SafetyFollowerState& b) {
  return a.progress_reference == b.progress_reference &&
         a.progress_position == b.progress_position && a.progress_estimate == b.progress_estimate &&
         a.progress_since == b.progress_since && a.resolving_until == b.resolving_until &&
         a.follow_sense == b.follow_sense && a.zone_yield == b.zone_yield &&
         a.held_time == b.held_time && a.away_steps == b.away_steps && a.intent == b.intent &&
         a.priority.away_steps == b.priority.away_steps && a.priority.origin == b.priority.origin &&
         a.priority.depth == b.priority.depth && a.priority.self == b.priority.self;
}

void expect_stage_independent_of_follower_order(const Model& model, long* events,
                                                long* handovers = nullptr) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant);
  SafetyStage reversed(model);
  ControllerWorkspace workspace;
  const auto n = static_cast<std::size_t>(model.follower_count());
  std::vector<FollowerCommand> commands(n);
  for (long k = 0; k < model.step_count(); ++k) {
    const State snapshot = stepper.state();
    const std::vector<SafetyFollowerState> committed(stepper.safety_stage().followers().begin(),
                                                     stepper.safety_stage().followers().end());
    ASSERT_FALSE(stepper.step({}).stop);
    compute_commands(model, snapshot, workspace, commands);
    reversed.prepare(snapshot);
    for (std::size_t i = n; i-- > 0;) reversed.apply(snapshot, static_cast<int>(i), commands[i]);
    for (std::size_t i = 0; i < n; ++i) {
      const FollowerCommand& a = stepper.commands()[i];
      ASSERT_EQ(a.input, commands[i].input) << "step " << k << ", follower " << i;
      ASSERT_EQ(a.deadlock_event, commands[i].deadlock_event) << "step " << k << ", " << i;
      ASSERT_EQ(a.safety_changed, commands[i].safety_changed) << "step " << k << ", " << i;
      // Not committed yet: the stage state is still the one step k started from.
      ASSERT_TRUE(same_stage_state(reversed.followers()[i], committed[i])) << "step " << k;
      *events += a.deadlock_event ? 1 : 0;
    }
    reversed.commit();
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(same_stage_state(reversed.followers()[i], stepper.safety_stage().followers()[i]))
          << "step " << k << ", follower " << i;
      if (handovers != nullptr && reversed.followers()[i].priority.depth > 0) ++*handovers;
    }
  }
}

TEST(SafetyStage, FollowersInAnyOrderGiveTheSameCommandsAndStageState) {
  long events = 0;
  expect_stage_independent_of_follower_order(face_to_face(0.5), &events);
  EXPECT_GT(events, 0);  // the deadlock rule's state machine ran
  // The doorway without the way-finding layer (the rule fires there), and with it (its plans).
  long doorway_events = 0, way_events = 0;
  expect_stage_independent_of_follower_order(
      testing::scene("doorway", {{"parameters.wayfinding", "false"}}), &doorway_events);
  EXPECT_GT(doorway_events, 0);
  expect_stage_independent_of_follower_order(testing::scene("doorway"), &way_events);
  // The liveness rule's priorities and hand-overs (docs/liveness.md): the two squads crossing at
  // 1 m/s, where followers give way to held ones and inherit their priority.
  long crossing_events = 0, handovers = 0;
  expect_stage_independent_of_follower_order(
      testing::scene("crowd-crossing", {{"parameters.max_speed", "1"}, {"time.duration", "8"}}),
      &crossing_events, &handovers);
  EXPECT_GT(handovers, 0);
}

}  // namespace
}  // namespace ptnsb
