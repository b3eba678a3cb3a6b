// Liveness at scale (docs/liveness.md; label `long`): the swaps of 128 and 256, the permutation of
// 400, pillars-1k and swarm-100k, at the paper's R = 0.5 (and 0.4) with the scenes' speed limits.
#include <gtest/gtest.h>

#include <string>

#include "liveness_support.hpp"

namespace ptnsb {
namespace {

using testing::expect_every_follower_forms;
using testing::liveness_swap;

TEST(LivenessLong, SwapOf128) {
  expect_every_follower_forms(liveness_swap(128, "star", "0.1", 60));
}

TEST(LivenessLong, SwapOf128ChainMixedRadii) {
  expect_every_follower_forms(liveness_swap(128, "chain", "[0.05, 0.15]", 60));
}

TEST(LivenessLong, SwapOf256) {
  expect_every_follower_forms(liveness_swap(256, "star", "0.1", 120));
}

class LivenessPermutationLong : public ::testing::TestWithParam<double> {};

TEST_P(LivenessPermutationLong, OfFourHundredForms) {
  expect_every_follower_forms(
      testing::scene("crowd-permutation", {{"generate.followers.count", "400"},
                                           {"parameters.R", std::to_string(GetParam())},
                                           {"parameters.max_speed", "1"},
                                           {"parameters.neighbours", "all"},
                                           {"time.duration", "60"}}));
}

INSTANTIATE_TEST_SUITE_P(LivenessLong, LivenessPermutationLong, ::testing::Values(0.4, 0.5));

TEST(LivenessLong, PillarsAtThePapersR) {
  expect_every_follower_forms(testing::scene("pillars-1k", {{"parameters.R", "0.5"}}));
}

TEST(LivenessLong, Swarm100k) {
  expect_every_follower_forms(testing::scene("swarm-100k"));
}

}  // namespace
}  // namespace ptnsb
