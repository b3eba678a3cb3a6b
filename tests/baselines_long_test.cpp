// ORCA and the CBF-QP on the large scenes in full (label `long`; docs/baselines.md has the
// measured numbers): pillars-1k (90 s simulated) and swarm-10k. The runs complete and Box2D's
// contacts are counted; baselines may collide, so the counts are printed, not required to be zero.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "test_support.hpp"

namespace ptnsb {
namespace {

void run_full(const char* scene, const char* controller) {
  const Model model = testing::scene(scene, {{"parameters.controller", controller}});
  RunEnd end;
  const RunMetrics m = testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(end.steps, model.step_count());
  EXPECT_LT(m.min_clearance, kInfinity);
  EXPECT_GT(m.safety_active_samples, 0);  // the baseline acted
  EXPECT_EQ(m.nonfinite_values, 0);
  std::printf(
      "%s.%s: contacts %ld, obstacle contacts %ld, min clearance %.4g, time to formation "
      "%s, deadlock events %ld, %.1f s\n",
      scene, controller, m.contacts, m.obstacle_contacts, m.min_clearance,
      m.time_to_formation ? std::to_string(*m.time_to_formation).c_str() : "none",
      m.deadlock_events, end.wall_seconds);
}

TEST(BaselinesLong, OrcaRunsPillars1k) {
  run_full("pillars-1k", "orca");
}
TEST(BaselinesLong, CbfRunsPillars1k) {
  run_full("pillars-1k", "cbf");
}
TEST(BaselinesLong, OrcaRunsSwarm10k) {
  run_full("swarm-10k", "orca");
}
TEST(BaselinesLong, CbfRunsSwarm10k) {
  run_full("swarm-10k", "cbf");
}

}  // namespace
}  // namespace ptnsb
