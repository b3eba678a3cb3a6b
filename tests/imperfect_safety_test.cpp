// Late and noisy measurements of the neighbours and obstacles (`sensing.delay`,
// `sensing.position_noise`) and an imperfect actuation (`actuation:`), with the safety layer's
// guarantee built in (docs/imperfect-information.md, "Which guarantees survive sensing and
// actuation"): absent or all zero they change no bit; bounded, all together and at the adversary's
// worst, they leave no contact of either kind, and with the layer's inflation off the same runs
// touch; the thread count changes no bit and the seeds reproduce a run.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "test_support.hpp"
#include "workflow/output_estimate.hpp"

namespace ptnsb {
namespace {

// Every step's true positions, commands and the velocities the plant held, for the bit-exact
// comparisons.
struct BitsRecord : Monitor {
  std::vector<Vec2> positions, inputs, velocities;
  std::string on_step(const Snapshot& s) override {
    positions.insert(positions.end(), s.state.position.begin(), s.state.position.end());
    velocities.insert(velocities.end(), s.state.velocity.begin(), s.state.velocity.end());
    for (const FollowerCommand& c : s.commands) inputs.push_back(c.input);
    return {};
  }
};

BitsRecord record_bits(const Model& model, int threads = 1) {
  BitsRecord out;
  testing::run_recorded(model, out, threads);
  return out;
}

// Bitwise equality (memcmp: -0 and +0 differ).
bool same_bits(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec2)) == 0);
}

bool same_run(const BitsRecord& a, const BitsRecord& b) {
  return same_bits(a.positions, b.positions) && same_bits(a.inputs, b.inputs) &&
         same_bits(a.velocities, b.velocities);
}

// Without the sections, with them empty, and with every key at zero (a delay of 0 s, or half a
// step, which rounds to none; noise of radius 0, of sigma 0 or a worst case of 0; no lag, no
// actuation noise; other seeds; the inflation off), not a bit of the run changes, on the paper's
// scene, a crowd and the doorway.
TEST(ImperfectSafety, AbsentEmptyOrAllZeroSectionsChangeNoBit) {
  const std::vector<std::vector<Override>> zeros = {
      {{"sensing", "{}"}, {"actuation", "{}"}},
      {{"sensing", "{delay: 0, position_noise: 0, seed: 9, inflate: false}"},
       {"actuation", "{noise: 0, lag: 0, seed: 9}"}},
      {{"sensing.position_noise", "{gaussian: 0, bound: 0.1}"}},
      {{"sensing.position_noise", "{worst_case: 0}"}},
  };
  for (const char* name : {"paper-corrected", "crowd-antipodal", "doorway"}) {
    const std::vector<Override> shorter = {{"time.duration", "4"}};
    const BitsRecord absent = record_bits(testing::scene(name, shorter));
    for (std::vector<Override> zero : zeros) {
      zero.push_back(shorter[0]);
      EXPECT_TRUE(same_run(absent, record_bits(testing::scene(name, zero))))
          << name << " with " << zero[0].key << " = " << zero[0].value;
    }
    // Half a step of delay rounds to none.
    const double dt = testing::scene(name).dt;
    EXPECT_TRUE(
        same_run(absent, record_bits(testing::scene(
                             name, {shorter[0], {"sensing.delay", std::to_string(0.4 * dt)}}))))
        << name;
  }
}

// Every imperfection at once, bounded, with the position noise at the adversary's worst (every
// distance the layer reads too long at each end): the layer, widened by its inflation, keeps
// every follower off every other and off every obstacle, as the argument of
// docs/imperfect-information.md says; with the inflation off the same runs touch.
struct ImperfectRun {
  const char* scene;
  std::vector<Override> overrides;
};

void expect_no_contact_with_inflation_and_contact_without(const ImperfectRun& run) {
  std::vector<Override> on = run.overrides;
  std::vector<Override> off = run.overrides;
  off.push_back({"sensing.inflate", "false"});
  const Model inflated = testing::scene(run.scene, on);
  ASSERT_GT(sensing_inflation(inflated), 0) << run.scene;
  RunEnd end;
  const RunMetrics with = testing::run_metrics(inflated, &end);
  ASSERT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(with.contacts, 0) << run.scene;
  EXPECT_EQ(with.obstacle_contacts, 0) << run.scene;
  EXPECT_EQ(with.controller_contact_samples, 0) << run.scene;
  EXPECT_EQ(with.controller_obstacle_contact_samples, 0) << run.scene;
  const RunMetrics without = testing::run_metrics(testing::scene(run.scene, off), &end);
  ASSERT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_GT(without.contacts + without.obstacle_contacts, 0)
      << run.scene << ": without the inflation the adversary should make them touch";
}

const std::vector<Override> kStrongImperfections = {
    {"sensing", "{delay: 0.01, position_noise: {worst_case: 0.05}}"},
    {"actuation", "{lag: 0.03, noise: 0.2}"}};

TEST(ImperfectSafety, BoundedImperfectionsTogetherLeaveNoContactInTheCrowds) {
  for (const char* name : {"crowd-antipodal", "crowd-permutation"}) {
    expect_no_contact_with_inflation_and_contact_without({name, kStrongImperfections});
  }
}

TEST(ImperfectSafety, BoundedImperfectionsTogetherLeaveNoContactInTheDoorway) {
  expect_no_contact_with_inflation_and_contact_without({"doorway", kStrongImperfections});
}

// 5 s of the pillar field (1000 followers, a real disturbance of 0.1 m/s): smaller imperfections,
// as R = 0.25 leaves less room.
TEST(ImperfectSafety, BoundedImperfectionsTogetherLeaveNoContactAmongThePillars) {
  expect_no_contact_with_inflation_and_contact_without(
      {"pillars-1k",
       {{"time.duration", "5"},
        {"sensing", "{delay: 0.01, position_noise: {worst_case: 0.01}}"},
        {"actuation", "{lag: 0.02, noise: 0.1}"}}});
}

// A lag alone (50 ms, a = 0.82 a step): the constraints on the blended velocity
// v = a x + (1 - a) u keep the dense permutation free of contact; constraints on u alone, as
// without a lag, let one pair touch.
TEST(ImperfectSafety, TheConstraintsOnTheLaggedVelocityKeepTheCrowdApart) {
  RunEnd end;
  const RunMetrics m = testing::run_metrics(
      testing::scene("crowd-permutation", {{"actuation", "{lag: 0.05}"}}), &end);
  ASSERT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
}

// Everything random at once on 1100 followers of the swarm, neighbours within R from the start
// (two threads share the work): one thread or two,
// not a bit differs; the same seeds give the same bits, another sensing or actuation seed others.
TEST(ImperfectSafety, ThreadsChangeNoBitAndTheSeedsReproduceTheRun) {
  const std::vector<Override> random = {
      {"time.duration", "0.5"},
      {"generate.followers.count", "1100"},
      {"sensing", "{delay: 0.01, position_noise: {gaussian: 0.01, bound: 0.02}, seed: 3}"},
      {"actuation", "{lag: 0.02, noise: 0.1, seed: 5}"}};
  const Model model = testing::scene("swarm-1k", random);
  const BitsRecord one = record_bits(model, 1);
  EXPECT_TRUE(same_run(one, record_bits(model, 2)));
  EXPECT_TRUE(same_run(one, record_bits(model, 1)));
  std::vector<Override> other_sensing = random;
  other_sensing[2].value.replace(other_sensing[2].value.find("seed: 3"), 7, "seed: 4");
  EXPECT_FALSE(same_run(one, record_bits(testing::scene("swarm-1k", other_sensing), 1)));
  std::vector<Override> other_actuation = random;
  other_actuation[3].value.replace(other_actuation[3].value.find("seed: 5"), 7, "seed: 6");
  EXPECT_FALSE(same_run(one, record_bits(testing::scene("swarm-1k", other_actuation), 1)));
}

// A controller of one's own that records the positions it is given and commands nothing.
struct SeenPositionsRecorder : NominalController {
  std::vector<Vec2> seen, own;
  void compute(const Model&, const State& state, ControllerWorkspace&,
               std::span<FollowerCommand> out) override {
    seen.insert(seen.end(), state.position.begin(), state.position.end());
    for (int i = 0; i < static_cast<int>(state.position.size()); ++i) {
      own.push_back(own_position(state, i));
    }
    for (FollowerCommand& c : out) c = FollowerCommand{};
  }
};

// A controller (and so (6) and the safety layer, which read the same state) sees every follower
// where it was d steps ago (its start before t0 + d dt) plus noise within the bound, and its own
// position for (7) where it is; the judge's state keeps the true positions.
TEST(ImperfectSafety, ControllersSeeTheTruePositionDStepsAgoPlusBoundedNoise) {
  const Model model = testing::scene(
      "pillars-1k", {{"time.duration", "0.5"},
                     {"sensing", "{delay: 0.05, position_noise: {gaussian: 0.004, bound: 0.01}}"}});
  auto recorder = std::make_shared<SeenPositionsRecorder>();
  BitsRecord truth;
  Monitor* monitors[] = {&truth};
  RunOptions options;
  options.controller = recorder;
  ASSERT_EQ(run_simulation(model, monitors, options).status, RunStatus::completed);
  const std::size_t n = static_cast<std::size_t>(model.follower_count());
  const std::size_t steps = truth.positions.size() / n, d = 10;
  ASSERT_EQ(recorder->seen.size(), truth.positions.size());
  double largest = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const std::size_t from = k >= d ? k - d : 0;
    for (std::size_t i = 0; i < n; ++i) {
      largest =
          std::max(largest, (recorder->seen[k * n + i] - truth.positions[from * n + i]).norm());
      ASSERT_EQ(recorder->own[k * n + i], truth.positions[k * n + i]) << k << " " << i;
    }
  }
  EXPECT_LE(largest, 0.01 * (1 + 1e-9));
  EXPECT_GT(largest, 0.009);
}

// The body's velocity is the lagged command plus noise within its bound: checked through the
// velocities the plant held (v = x + w + n, x = a x_prev + (1 - a) u; w = 0 in this scene).
TEST(ImperfectSafety, TheBodyVelocityIsTheLaggedCommandPlusBoundedNoise) {
  const Model model = testing::scene(
      "crowd-antipodal", {{"time.duration", "2"}, {"actuation", "{lag: 0.03, noise: 0.2}"}});
  const BitsRecord r = record_bits(model);
  const double a = lag_factor(model.actuation, model.dt);
  ASSERT_GT(a, 0.7);
  const std::size_t n = static_cast<std::size_t>(model.follower_count());
  std::vector<Vec2> x(n, Vec2::Zero());
  double largest = 0;
  // velocities[k] is what the plant held over step k - 1; inputs[k] the command of step k.
  for (std::size_t k = 0; k + 1 < r.inputs.size() / n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = a * x[i] + (1 - a) * r.inputs[k * n + i];
      largest = std::max(largest, (r.velocities[(k + 1) * n + i] - x[i]).norm());
    }
  }
  EXPECT_LE(largest, 0.2 * (1 + 1e-9));
  EXPECT_GT(largest, 0.19);
}

// The check reports the inflation it applies, warns when it is off or has no bound to use, and
// when the separation it keeps reaches beyond R.
TEST(ImperfectSafety, TheCheckReportsTheInflation) {
  const Model model = testing::scene("crowd-antipodal", kStrongImperfections);
  const CheckReport report = check_scene(model);
  // E = b + d dt (S + k_w + actuation noise) = 0.05 + 1 * 0.01 * (2 + 2 + 0.2).
  EXPECT_NEAR(report.sensing.inflation, 0.05 + 0.01 * 4.2, 1e-12);
  EXPECT_EQ(report.sensing.neighbour_delay_steps, 1);
  const auto has = [](const CheckReport& r, const std::string& code) {
    for (const Finding& f : r.findings) {
      if (f.code == code) return true;
    }
    return false;
  };
  EXPECT_FALSE(has(report, "sensing_inflation_off"));
  std::vector<Override> off = kStrongImperfections;
  off.push_back({"sensing.inflate", "false"});
  EXPECT_TRUE(has(check_scene(testing::scene("crowd-antipodal", off)), "sensing_inflation_off"));
  EXPECT_TRUE(has(check_scene(testing::scene("crowd-antipodal",
                                             {{"sensing.position_noise", "{gaussian: 0.01}"}})),
                  "position_noise_unbounded"));
  EXPECT_TRUE(has(check_scene(testing::scene("crowd-antipodal", {{"sensing.delay", "0.1"}})),
                  "sensing_inflation_beyond_R"));
}

// Bad values name their key path.
TEST(ImperfectSafety, BadValuesNameTheirKeyPath) {
  const auto error_of = [](const std::vector<Override>& overrides) {
    try {
      testing::scene("crowd-antipodal", overrides);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(testing::contains(error_of({{"sensing.delay", "-1"}}), "sensing.delay"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.position_noise", "{worst_case: -1}"}}),
                                "sensing.position_noise.worst_case"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.position_noise", "{gauss: 1}"}}),
                                "sensing.position_noise.gauss"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.inflate", "maybe"}}), "sensing.inflate"));
  EXPECT_TRUE(testing::contains(error_of({{"actuation.lag", "-0.1"}}), "actuation.lag"));
  EXPECT_TRUE(testing::contains(error_of({{"actuation.noise", "-1"}}), "actuation.noise"));
  EXPECT_TRUE(testing::contains(error_of({{"actuation", "{drift: 1}"}}), "actuation.drift"));
}

// The run's memory estimate counts the seen-position sensor's ring (d + 1 positions per
// follower) and the rest the seen positions take at no less than measured: 1963 bytes per follower
// at a delay of 80 steps (output_estimate.cpp says how).
TEST(ImperfectSafety, TheMemoryEstimateCountsTheSeenPositions) {
  const Model plain = testing::scene("swarm-1k");
  const Model late =
      testing::scene("swarm-1k", {{"sensing", "{delay: 0.4, position_noise: 0.001}"}});
  ASSERT_EQ(sensing_delay_steps(late.sensing, late.dt), 80);
  const double without = workflow::estimate_outputs(workflow::run_size_of(plain)).memory_bytes;
  const double with = workflow::estimate_outputs(workflow::run_size_of(late)).memory_bytes;
  EXPECT_GE(with - without, 1963.0 * late.follower_count());
}

}  // namespace
}  // namespace ptnsb
