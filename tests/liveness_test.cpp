// Liveness (docs/liveness.md): at the paper's R = 0.5 and a 1 m/s limit, every follower of the
// benchmark's crowd and obstacle scenes forms, with zero contacts, the speed limit exact and no
// deadlock left. The larger scenes are in liveness_long_test.cpp (label `long`).
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "liveness_support.hpp"

namespace ptnsb {
namespace {

using testing::expect_every_follower_forms;
using testing::liveness_scene;
using testing::liveness_swap;

// N, graph, radius, duration (s).
class LivenessSwap
    : public ::testing::TestWithParam<std::tuple<int, const char*, const char*, double>> {};

TEST_P(LivenessSwap, EveryFollowerFormsContactFree) {
  const auto [n, graph, radius, duration] = GetParam();
  expect_every_follower_forms(liveness_swap(n, graph, radius, duration));
}

INSTANTIATE_TEST_SUITE_P(Liveness, LivenessSwap,
                         ::testing::Values(std::tuple{8, "star", "0.1", 12.0},
                                           std::tuple{16, "chain", "[0.05, 0.15]", 12.0},
                                           std::tuple{64, "star", "0.1", 30.0},
                                           std::tuple{64, "chain", "[0.05, 0.15]", 30.0}));

// The check can fail: the layer as it was (symmetric shares, the full R) leaves the swap of 64
// unformed in the same 30 s.
TEST(Liveness, WithoutTheRuleTheSwapOf64DoesNotForm) {
  const RunMetrics m = testing::run_metrics(
      liveness_swap(64, "star", "0.1", 30, {{"parameters.liveness", "false"}}));
  EXPECT_EQ(m.contacts, 0);
  EXPECT_FALSE(m.time_to_formation.has_value());
  EXPECT_GT(m.followers_away_final, 0);
}

TEST(Liveness, TwoSquadsCrossing) {
  expect_every_follower_forms(testing::scene(
      "crowd-crossing",
      {{"parameters.max_speed", "1"}, {"parameters.neighbours", "all"}, {"time.duration", "20"}}));
}

TEST(Liveness, FourSquadsCrossing) {
  // 20 s: formed at 16.41 s; the layer as it was forms at 23.73 s (docs/liveness.md).
  expect_every_follower_forms(liveness_scene("crossing-4", {{"time.duration", "20"}}));
}

class LivenessPermutation : public ::testing::TestWithParam<double> {};

TEST_P(LivenessPermutation, OfOneHundredForms) {
  expect_every_follower_forms(
      testing::scene("crowd-permutation", {{"parameters.R", std::to_string(GetParam())},
                                           {"parameters.max_speed", "1"},
                                           {"parameters.neighbours", "all"},
                                           {"time.duration", "30"}}));
}

INSTANTIATE_TEST_SUITE_P(Liveness, LivenessPermutation, ::testing::Values(0.4, 0.5));

TEST(Liveness, NarrowDoorway) {
  expect_every_follower_forms(liveness_scene("doorway-narrow"));
}

TEST(Liveness, SingleFileCorridor) {
  expect_every_follower_forms(liveness_scene("corridor-single-file"));
}

TEST(Liveness, UTrap) {
  expect_every_follower_forms(liveness_scene("u-trap"));
}

}  // namespace
}  // namespace ptnsb
