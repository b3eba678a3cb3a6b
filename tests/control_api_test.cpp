// The nominal-controller interface and the safety filter as a function, without Box2D: commands
// from outside go through the same safety stage as the paper's law, and safe_commands() is the
// stage's own filter, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/safety/safe_commands.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/simulation.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {
namespace {

Model antipodal(bool safety, std::vector<Override> more = {}) {
  std::vector<Override> overrides{{"safety", safety ? "true" : "false"}, {"duration", "2"}};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return load_scene(std::string(PTNSB_SOURCE_DIR) + "/scenes/crowd-antipodal.yaml", overrides);
}

// Every follower straight at its target at 2 m/s (slower within one step of it).
std::vector<Vec2> straight_to_target(const Model& model, const State& state) {
  std::vector<Vec2> u;
  for (int i = 0; i < model.follower_count(); ++i) {
    const Vec2 error = state.leader_position + model.followers[i].offset - state.position[i];
    const double d = error.norm();
    u.push_back(d > 0 ? Vec2(error * (std::min(2.0, d / model.dt) / d)) : Vec2::Zero());
  }
  return u;
}

std::vector<Vec2> positions_of(const State& state) {
  return state.position;
}

TEST(ControlApi, ExternalCommandsGoThroughTheSafetyStageAsSafeCommandsFilterThem) {
  // safe_commands() is the stage without the liveness rule, whose priorities are stage state
  // (docs/liveness.md): the stage with liveness: false gives its commands bit for bit.
  const Model model = antipodal(true, {{"liveness", "false"}});
  IntegratorPlant plant(model);
  auto external = std::make_shared<ExternalCommands>(model.follower_count());
  Stepper stepper(model, plant, 1, external);
  std::vector<double> radii;
  for (const Follower& f : model.followers) radii.push_back(f.radius);
  int changed = 0;
  // Before two deadlock windows no deadlock turn can have begun: the stage is the filter alone.
  while (stepper.state().time < 2 * model.params.deadlock_window - 1e-9) {
    const std::vector<Vec2> nominal = straight_to_target(model, stepper.state());
    external->set(nominal);
    const std::vector<SafeVelocity> expected =
        safe_commands(positions_of(stepper.state()), radii, nominal, safety_filter_def(model));
    const long k = stepper.state().step;
    ASSERT_FALSE(stepper.step({}).stop);
    for (int i = 0; i < model.follower_count(); ++i) {
      // Bit for bit: the same core, not a copy of it.
      ASSERT_EQ(stepper.commands()[i].input, expected[i].velocity) << "step " << k << ", " << i;
      if (expected[i].changed) ++changed;
    }
  }
  EXPECT_GT(changed, 10) << "the filter must have bound on some steps";
}

TEST(ControlApi, WithoutTheSafetyLayerExternalCommandsAreAppliedAsGivenPlusTheDisturbance) {
  const Model model = antipodal(false, {{"disturbance", "[\"0.2*sin(t)\", \"0.2*cos(t)\"]"}});
  IntegratorPlant plant(model);
  auto external = std::make_shared<ExternalCommands>(model.follower_count());
  Stepper stepper(model, plant, 1, external);
  for (int k = 0; k < 20; ++k) {
    std::vector<Vec2> u = straight_to_target(model, stepper.state());
    for (Vec2& v : u) v *= 0.75;  // 1.5 m/s, within max_speed = 2: the limit leaves it alone
    external->set(u);
    ASSERT_FALSE(stepper.step({}).stop);
    for (int i = 0; i < model.follower_count(); ++i) {
      ASSERT_EQ(stepper.commands()[i].input, u[i]) << k << ", " << i;
      ASSERT_EQ(stepper.velocities()[i], u[i] + stepper.disturbance()[i]) << k << ", " << i;
      ASSERT_NE(stepper.disturbance()[i], Vec2::Zero());
      // The snapshot of the next step carries them: what a law such as ORCA reads.
      ASSERT_EQ(stepper.state().velocity[i], stepper.velocities()[i]) << k << ", " << i;
    }
  }
}

// A law that gives final velocities (as ORCA does): the safety stage leaves them alone.
class Final final : public NominalController {
 public:
  Output output() const override { return Output::final_velocity; }
  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override {
    describe_followers(model, state, workspace, out);
    const std::vector<Vec2> u = straight_to_target(model, state);
    for (std::size_t i = 0; i < out.size(); ++i) out[i].input = 3 * u[i];  // above max_speed
  }
};

TEST(ControlApi, ALawOfFinalVelocitiesIsNotFilteredAndTheLawCanBeSwapped) {
  const Model model = antipodal(true);
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, 1, std::make_shared<Final>());
  ASSERT_FALSE(stepper.step({}).stop);
  EXPECT_DOUBLE_EQ(stepper.commands()[0].input.norm(), 6.0);  // not limited to max_speed
  stepper.set_controller(nullptr);  // the paper's law, filtered and limited again
  ASSERT_FALSE(stepper.step({}).stop);
  for (const FollowerCommand& c : stepper.commands()) EXPECT_LE(c.input.norm(), 2.0 + 1e-12);
}

// A monitor that keeps every step's commands.
class CommandLog final : public Monitor {
 public:
  std::string on_step(const Snapshot& s) override {
    for (const FollowerCommand& c : s.commands) inputs.push_back(c.input);
    return {};
  }
  std::vector<Vec2> inputs;
};

// run_simulation with RunOptions::controller runs that law (Python's ptnsb.run(controller=f)
// gives its own this way), and without it the one the scene names; run_end_of says where it
// ended.
TEST(ControlApi, RunSimulationRunsTheLawOfItsOptions) {
  const Model model = antipodal(false, {{"duration", "0.05"}});
  const auto run = [&](std::shared_ptr<NominalController> law) {
    IntegratorPlant plant(model);
    CommandLog log;
    Monitor* monitors[] = {&log};
    RunOptions options;
    options.controller = std::move(law);
    const RunEnd end = run_simulation(model, plant, monitors, options);
    EXPECT_EQ(end.status, RunStatus::completed);
    EXPECT_EQ(end.steps, model.step_count());
    return log.inputs;
  };
  auto still = std::make_shared<ExternalCommands>(model.follower_count());
  const std::vector<Vec2> external = run(still);
  ASSERT_EQ(external.size(), static_cast<std::size_t>(model.follower_count()) *
                                 static_cast<std::size_t>(model.step_count() + 1));
  for (const Vec2& u : external) ASSERT_EQ(u, Vec2::Zero());
  const std::vector<Vec2> law = run(nullptr);
  EXPECT_EQ(law, run(std::make_shared<PaperController>()));
  EXPECT_NE(law, external);
}

TEST(ControlApi, DescribeFollowersReportsNeighboursAndRunsTheObserver) {
  const Model model = antipodal(true);
  const State state = State::initial(model);
  ControllerWorkspace workspace;
  std::vector<FollowerCommand> described(model.followers.size()), paper(model.followers.size());
  describe_followers(model, state, workspace, described);
  compute_commands(model, state, workspace, paper);
  for (std::size_t i = 0; i < described.size(); ++i) {
    EXPECT_EQ(described[i].next_estimate, paper[i].next_estimate) << i;
    EXPECT_EQ(described[i].nearest, paper[i].nearest) << i;
    EXPECT_EQ(described[i].nearest_distance, paper[i].nearest_distance) << i;
    EXPECT_EQ(described[i].input, Vec2::Zero()) << i;
  }
}

TEST(ControlApi, ErrorsSayWhatWasExpected) {
  ExternalCommands external(2);
  const std::vector<Vec2> one(1, Vec2::Zero());
  EXPECT_THROW(external.set(one), std::invalid_argument);
  const std::vector<Vec2> nan{Vec2::Zero(), Vec2(std::nan(""), 0)};
  EXPECT_THROW(external.set(nan), std::invalid_argument);
  const std::vector<Vec2> p{Vec2::Zero(), Vec2(1, 0)};
  const std::vector<double> r{0.1};
  try {
    safe_commands(p, r, p, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one radius and one nominal command per position"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ptnsb
