// The shipped 1000-follower obstacle scene (label `long`: about a minute in a release build, 90 s
// simulated).
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ptnsb {
namespace {

// Zero contacts of either kind, Box2D's and the controller's, and the margin kept; and the
// formation re-forms beyond the field with every deadlock resolved. On main before the deadlock
// rule's motion test in the leader's frame, this scene ended with about 500 followers in pairs
// that stood in each other's way and 80 unresolved (docs/obstacles.md).
TEST(ObstacleRunsLong, ThePillarSceneIsContactFreeAndReForms) {
  const Model model = testing::scene("pillars-1k");
  RunEnd end;
  const RunMetrics m = testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.obstacle_contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
  EXPECT_EQ(m.controller_obstacle_contact_samples, 0);
  // Not the full margin: steps where no command met every constraint (counted) give some up.
  EXPECT_GT(m.min_obstacle_clearance, 0);
  EXPECT_TRUE(m.time_to_formation.has_value());
  EXPECT_EQ(m.unresolved_deadlock_followers, 0);
}

}  // namespace
}  // namespace ptnsb
