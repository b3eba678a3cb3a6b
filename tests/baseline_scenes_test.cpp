// ORCA and the CBF-QP on every crowd and obstacle scene (docs/baselines.md), with Box2D as the
// judge: each run completes, its commands are the baseline's own (recomputed from the first
// snapshot), and Box2D's contacts are counted the same way as for the paper's law. Baselines may
// collide: the counts are recorded (RecordProperty, and printed), not required to be zero. The
// runs are shortened to keep the default suite fast; the full runs are docs/baselines.md's table.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/controller/orca.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::scene;

// Recomputes the first snapshot's commands with a fresh law of make_controller() (the baseline's
// NominalController) and compares them bitwise with the stepper's; counts Box2D's contacts from
// the snapshots on its own.
class BaselineCheck : public Monitor {
 public:
  std::string on_step(const Snapshot& s) override {
    if (s.state.step == 0) {
      std::vector<FollowerCommand> again(s.commands.size());
      const std::shared_ptr<NominalController> law = make_controller(s.model);
      EXPECT_EQ(law->output(), NominalController::Output::final_velocity);
      EXPECT_EQ(s.state.leader_input, s.leader_input);  // the snapshot carries u_L
      ControllerWorkspace workspace;
      law->compute(s.model, s.state, workspace, again);
      for (std::size_t i = 0; i < again.size(); ++i) {
        if (again[i].input != s.commands[i].input) ++first_step_mismatches;
      }
    }
    contacts_seen = static_cast<long>(s.contacts.size());
    return {};
  }
  long first_step_mismatches = 0;
  long contacts_seen = 0;
};

struct BaselineCase {
  const char* scene;
  const char* duration;  // shortened
};

void run_baseline(const BaselineCase& c, const char* controller) {
  const Model model =
      scene(c.scene, {{"parameters.controller", controller}, {"time.duration", c.duration}});
  MetricsMonitor metrics;
  BaselineCheck check;
  Monitor* monitors[] = {&metrics, &check};
  const RunEnd end = run_simulation(model, monitors);
  const RunMetrics& m = metrics.metrics();
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(check.first_step_mismatches, 0) << "the stepper did not run " << controller;
  // Box2D's contacts, follower-follower and follower-obstacle, all counted.
  EXPECT_EQ(m.contacts + m.obstacle_contacts, check.contacts_seen);
  EXPECT_LT(m.min_clearance, kInfinity);  // the closest approach was measured
  EXPECT_GT(m.safety_active_samples, 0);  // the baseline acted
  EXPECT_EQ(m.nonfinite_values, 0);
  const std::string name = std::string(c.scene) + "." + controller;
  ::testing::Test::RecordProperty(name + ".contacts", static_cast<int>(m.contacts));
  ::testing::Test::RecordProperty(name + ".obstacle_contacts",
                                  static_cast<int>(m.obstacle_contacts));
  std::printf(
      "%s over %s s: contacts %ld, obstacle contacts %ld, min clearance %.4g, deadlock "
      "events %ld\n",
      name.c_str(), c.duration, m.contacts, m.obstacle_contacts, m.min_clearance,
      m.deadlock_events);
}

// Every crowd and obstacle scene; pillars-1k briefly (its full run is in BaselineScenesLong).
constexpr BaselineCase kCases[] = {{"crowd-antipodal", "4"},   {"crowd-crossing", "4"},
                                   {"crowd-permutation", "2"}, {"doorway", "5"},
                                   {"corridor", "5"},          {"pillars-1k", "0.25"}};

class BaselineScenes : public ::testing::TestWithParam<BaselineCase> {};

TEST_P(BaselineScenes, OrcaRunsWithContactsCounted) {
  run_baseline(GetParam(), "orca");
}

TEST_P(BaselineScenes, CbfRunsWithContactsCounted) {
  run_baseline(GetParam(), "cbf");
}

// ORCA keeps no state of its own: every step's commands are OrcaController's of that step's
// snapshot, bit for bit, also at the steps where the safety stage's deadlock detection fires.
class EveryStepIsOrca : public Monitor {
 public:
  std::string on_step(const Snapshot& s) override {
    std::vector<FollowerCommand> again(s.commands.size());
    ControllerWorkspace workspace;
    OrcaController().compute(s.model, s.state, workspace, again);
    for (std::size_t i = 0; i < again.size(); ++i) {
      if (again[i].input != s.commands[i].input) ++mismatches;
      if (s.commands[i].deadlock_event) ++deadlock_events;
    }
    return {};
  }
  long mismatches = 0;
  long deadlock_events = 0;
};

TEST(BaselineDeadlocks, AreDetectedForALawOfFinalVelocitiesWithoutChangingItsCommands) {
  // crowd-permutation under ORCA leaves a follower deadlocked within 2 s (docs/baselines.md).
  const Model model =
      scene("crowd-permutation", {{"parameters.controller", "orca"}, {"time.duration", "2"}});
  MetricsMonitor metrics;
  EveryStepIsOrca check;
  Monitor* monitors[] = {&metrics, &check};
  const RunEnd end = run_simulation(model, monitors);
  ASSERT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_GT(check.deadlock_events, 0) << "the progress check did not run for the baseline";
  EXPECT_EQ(metrics.metrics().deadlock_events, check.deadlock_events);
  EXPECT_EQ(check.mismatches, 0) << "something after the law changed its commands";
}

INSTANTIATE_TEST_SUITE_P(Scenes, BaselineScenes, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BaselineCase>& param) {
                           std::string name = param.param.scene;
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace ptnsb
