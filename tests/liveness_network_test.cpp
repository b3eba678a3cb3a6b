// The liveness rule's broadcasts over a network (safety/liveness_messages.hpp,
// docs/liveness.md "Over a network"): whatever is delayed, lost or out of range, the two shares
// of every pair's allowance sum to at most one (a property of the lease protocol, over random
// networks and an adversary that grants at random), so crowds stay contact-free with every
// broadcast lost; an ideal network changes no bit.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "ptnsb/model/compile.hpp"
#include "ptnsb/safety/liveness_messages.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

// Two followers 1 m apart (within any range below) with `network` as the scene's section.
Model pair_model(const std::string& network) {
  const std::string yaml =
      "time: {t0: 0, dt: 1.0e-3, duration: 1}\nparameters: {safety: true}\n"
      "leader: {start: [0, 0], input: [\"0\", \"0\"]}\n"
      "followers:\n  - {start: [0, 1], offset: [0, 1]}\n  - {start: [1, 1], offset: [1, 1]}\n"
      "graph:\n  edges: [[L, \"1\"], [\"1\", \"2\"]]\n" +
      network;
  return load_scene_text(yaml, "pair.yaml");
}

// Whatever each side grants and whatever the network delivers, late or not at all, the two
// shares of the pair sum to at most one at every step. Each follower's record of the other
// goes through the stage's own receive(), grant(), share() and publish().
RC_GTEST_PROP(LivenessMessages, SharesNeverSumAboveOneWhateverIsDelivered, ()) {
  const int max_delay = *rc::gen::inRange(0, 30);
  const int min_delay = *rc::gen::inRange(0, max_delay + 1);
  const int loss_percent = *rc::gen::inRange(0, 101);
  const int rate_period = *rc::gen::inRange(1, 5);
  const auto seed = *rc::gen::inRange<unsigned>(1, 1000000);
  const std::string network =
      "network: {delay: {uniform: [" + std::to_string(min_delay * 1e-3) + ", " +
      std::to_string(max_delay * 1e-3) + "]}, loss: " + std::to_string(loss_percent / 100.0) +
      ", rate: " + std::to_string(1000.0 / rate_period) + ", seed: " + std::to_string(seed) + "}\n";
  const Model model = pair_model(network);
  LivenessMessages messages(model);
  RC_ASSERT(messages.active() == (max_delay > 0 || loss_percent > 0 || rate_period > 1));
  if (!messages.active()) return;
  // The adversary: at each broadcast, each side grants or not at random, as if its view of the
  // other were anything at all.
  const std::vector<bool> grants_of_1 =
      *rc::gen::container<std::vector<bool>>(400, rc::gen::arbitrary<bool>());
  const std::vector<bool> grants_of_2 =
      *rc::gen::container<std::vector<bool>>(400, rc::gen::arbitrary<bool>());
  PeerRecord one_of_two, two_of_one;
  one_of_two.neighbour = 1;
  two_of_one.neighbour = 0;
  const Vec2 p1(0, 1), p2(1, 1);
  for (long k = 0; k < 400; ++k) {
    messages.receive(0, 1, k, p2, p1, one_of_two);
    messages.receive(1, 0, k, p1, p2, two_of_one);
    std::vector<int> granted_by_1, granted_by_2;
    if (messages.broadcasts(k)) {
      if (grants_of_1[static_cast<std::size_t>(k)]) messages.grant(one_of_two, k, granted_by_1);
      if (grants_of_2[static_cast<std::size_t>(k)]) messages.grant(two_of_one, k, granted_by_2);
    }
    const double s1 = LivenessMessages::share(one_of_two, k);
    const double s2 = LivenessMessages::share(two_of_one, k);
    RC_ASSERT(s1 + s2 <= 1.0);
    if (messages.broadcasts(k)) {
      messages.publish(0, k, {}, granted_by_1);
      messages.publish(1, k, {}, granted_by_2);
    }
  }
}

// Not vacuous: a follower that grants at every broadcast lets the other take the larger share
// at nearly every step once the first lease has arrived, over delays of up to 20 steps and 20 %
// loss; the one that grants keeps the smaller share at every step.
TEST(LivenessMessages, LeasesGrantedAtEveryBroadcastAreUsedByTheirHolder) {
  const Model model = pair_model("network: {delay: {uniform: [0, 0.02]}, loss: 0.2, seed: 3}\n");
  LivenessMessages messages(model);
  ASSERT_TRUE(messages.active());
  ASSERT_EQ(messages.lease_steps(), 22);  // the longest delay, one period, one step
  PeerRecord one_of_two, two_of_one;
  one_of_two.neighbour = 1;
  two_of_one.neighbour = 0;
  long larger = 0;
  const long steps = 1000;
  for (long k = 0; k < steps; ++k) {
    messages.receive(0, 1, k, Vec2(1, 1), Vec2(0, 1), one_of_two);
    messages.receive(1, 0, k, Vec2(0, 1), Vec2(1, 1), two_of_one);
    std::vector<int> granted;
    messages.grant(one_of_two, k, granted);
    EXPECT_EQ(LivenessMessages::share(one_of_two, k), kLowerShare);
    if (LivenessMessages::share(two_of_one, k) == 1.0 - kLowerShare) ++larger;
    messages.publish(0, k, {}, granted);
    messages.publish(1, k, {}, {});
  }
  EXPECT_GT(larger, steps - 30) << "steps the holder took the larger share";
}

// An ideal network (no delay, loss, thinning or range) delivers every committed state a step
// later, what the stage reads without one: the lease protocol is not needed and not a bit of
// the run changes.
TEST(LivenessMessages, AnIdealNetworkChangesNoBitOfACrowd) {
  const std::vector<Override> shorter = {{"time.duration", "6"}};
  std::vector<Override> ideal = shorter;
  ideal.push_back({"network", "{delay: 0, loss: 0}"});
  RunEnd plain_end, ideal_end;
  const RunMetrics plain =
      testing::run_metrics(testing::scene("crowd-antipodal", shorter), &plain_end);
  const RunMetrics with =
      testing::run_metrics(testing::scene("crowd-antipodal", ideal), &ideal_end);
  EXPECT_FALSE(LivenessMessages(testing::scene("crowd-antipodal", ideal)).active());
  EXPECT_EQ(plain.min_distance, with.min_distance);
  EXPECT_EQ(plain.max_formation_error_final, with.max_formation_error_final);
}

// Delayed, lost and out-of-range broadcasts cost progress, never a contact: crowds of the
// liveness rule with every broadcast lost, and with random delays, loss and a range.
TEST(LivenessMessages, CrowdsStayContactFreeWhateverTheBroadcastsDeliver) {
  for (const char* scene : {"crowd-antipodal", "crowd-permutation"}) {
    for (const char* network : {"{loss: 1}", "{delay: {uniform: [0, 0.05]}, loss: 0.3, seed: 4}",
                                "{range: 1.5, delay: 0.02}"}) {
      SCOPED_TRACE(std::string(scene) + " with network = " + network);
      const Model model = testing::scene(scene, {{"network", network}});
      ASSERT_TRUE(LivenessMessages(model).active());
      RunEnd end;
      const RunMetrics m = testing::run_metrics(model, &end);
      EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
      EXPECT_EQ(m.contacts, 0);
      EXPECT_EQ(m.obstacle_contacts, 0);
    }
  }
}

}  // namespace
}  // namespace ptnsb
