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
  // 50 s: formed at 42.6 s; the layer as it was forms at 52.03 s (docs/liveness.md).
  expect_every_follower_forms(liveness_swap(128, "star", "0.1", 50));
}

TEST(LivenessLong, SwapOf128ChainMixedRadii) {
  // 52 s: formed at 45.8 s; the layer as it was forms at 56.16 s.
  expect_every_follower_forms(liveness_swap(128, "chain", "[0.05, 0.15]", 52));
}

TEST(LivenessLong, SwapOf256) {
  // 90 s: formed at 79.56 s; the layer as it was forms at 96.67 s.
  expect_every_follower_forms(liveness_swap(256, "star", "0.1", 90));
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
