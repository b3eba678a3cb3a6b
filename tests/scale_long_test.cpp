// The 10k swarm, closed loop: excluded from the default ctest run (label `long`); run it with
// `ctest --preset long`.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ptnsb {
namespace {

TEST(Swarm10k, NoContactsAndFinite) {
  const Model model = testing::scene("swarm-10k");
  ASSERT_EQ(model.follower_count(), 10000);
  RunEnd end;
  const RunMetrics m = testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.nonfinite_values, 0);
  ASSERT_TRUE(m.converged_fraction_at_prescribed_time.has_value());
  EXPECT_GE(*m.converged_fraction_at_prescribed_time, 0.95);
}

}  // namespace
}  // namespace ptnsb
