// Many worlds in one process (ptnsb/runner/batch.hpp): each world of a batch is the scene run
// alone, bit for bit, at any thread count; per-world overrides and seeds are the world's own; bad
// input names the world and the key.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/runner/batch.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/scene/worlds.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/simulation.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {
namespace {

// Every follower's position at every sample of a run, as the monitors see them: sample k is the
// state after k steps.
class PositionRecorder : public Monitor {
 public:
  std::string on_step(const Snapshot& snapshot) override {
    std::vector<double> flat;
    for (const Vec2& p : snapshot.state.position) flat.insert(flat.end(), {p.x(), p.y()});
    samples.push_back(std::move(flat));
    return {};
  }
  std::vector<std::vector<double>> samples;
};

struct AloneRun {
  std::vector<std::vector<double>> samples;
  RunMetrics metrics;
  RunEnd end;
};

// `scene` with `overrides` run alone, as `ptnsb run` runs it (run_simulation on the plant).
AloneRun run_alone(const std::string& scene, const std::vector<Override>& overrides,
                   BatchPlant plant_kind) {
  const Model model = load_scene(scene, overrides);
  std::unique_ptr<Plant> plant;
  if (plant_kind == BatchPlant::box2d) {
    plant = std::make_unique<Box2DPlant>(model);
  } else {
    plant = std::make_unique<IntegratorPlant>(model);
  }
  PositionRecorder recorder;
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics, &recorder};
  AloneRun run;
  run.end = run_simulation(model, *plant, monitors);
  run.samples = std::move(recorder.samples);
  run.metrics = metrics.metrics();
  return run;
}

// The batch's positions of world w.
std::vector<double> world_positions(const Batch& batch, int w) {
  const std::size_t size = static_cast<std::size_t>(batch.followers()) * 2;
  const auto all = batch.positions();
  return {all.begin() + static_cast<std::ptrdiff_t>(w * size),
          all.begin() + static_cast<std::ptrdiff_t>((w + 1) * size)};
}

// The batch's positions and estimates of world w.
std::vector<double> world_state(const Batch& batch, int w) {
  std::vector<double> state = world_positions(batch, w);
  const std::size_t size = static_cast<std::size_t>(batch.followers()) * 2;
  const auto all = batch.estimates();
  state.insert(state.end(), all.begin() + static_cast<std::ptrdiff_t>(w * size),
               all.begin() + static_cast<std::ptrdiff_t>((w + 1) * size));
  return state;
}

// Worlds of `scene` with seeds 3, 11, 3 against the scene run alone with the seed keys those
// stand for (worlds/hpp: every section's seed) set by hand, compared at every step.
void expect_each_world_is_the_scene_alone(const std::string& scene,
                                          const std::vector<std::string>& seed_keys,
                                          BatchPlant plant, int threads) {
  const std::vector<std::uint64_t> seeds = {3, 11, 3};
  WorldsDef worlds;
  worlds.source = scene;
  worlds.worlds = static_cast<int>(seeds.size());
  worlds.seeds = seeds;
  Batch batch({compile_worlds(worlds), threads, plant});
  std::vector<AloneRun> alone;
  for (const std::uint64_t seed : seeds) {
    std::vector<Override> overrides;
    for (const std::string& key : seed_keys) overrides.push_back({key, std::to_string(seed)});
    alone.push_back(run_alone(scene, overrides, plant));
  }
  // The seeds change the run (its end may be the same: the formation is reached in every one).
  ASSERT_NE(alone[0].samples, alone[1].samples) << "the seeds change nothing";
  const std::size_t samples = alone[0].samples.size();
  for (std::size_t k = 0; k < samples; ++k) {
    for (int w = 0; w < batch.worlds(); ++w) {
      // Doubles compared exactly: the same operations in the same order.
      ASSERT_EQ(world_positions(batch, w), alone[w].samples[k])
          << scene << ", world " << w << ", step " << k << ", threads " << threads;
    }
    if (k + 1 < samples) {
      ASSERT_EQ(batch.step(1), batch.worlds()) << k;
    }
  }
  EXPECT_TRUE(batch.all_done());
  EXPECT_EQ(batch.step(1), 0);  // done worlds are not stepped again
  for (int w = 0; w < batch.worlds(); ++w) {
    const WorldVerdict verdict = batch.verdict(w);
    const RunMetrics& expected = alone[w].metrics;
    EXPECT_TRUE(verdict.done);
    EXPECT_EQ(verdict.end.status, alone[w].end.status);
    EXPECT_EQ(verdict.end.steps, alone[w].end.steps);
    EXPECT_EQ(verdict.metrics.contacts, expected.contacts) << w;
    EXPECT_EQ(verdict.metrics.time_to_formation, expected.time_to_formation) << w;
    EXPECT_EQ(verdict.metrics.max_formation_error_final, expected.max_formation_error_final) << w;
    EXPECT_EQ(verdict.metrics.min_distance, expected.min_distance) << w;
  }
}

TEST(Batch, EachWorldOfALossyNetworkIsTheSceneRunAloneAtOneAndTwoThreads) {
  for (const BatchPlant plant : {BatchPlant::box2d, BatchPlant::integrator}) {
    for (const int threads : {1, 2}) {
      expect_each_world_is_the_scene_alone("paper-lossy", {"network.seed"}, plant, threads);
    }
  }
}

TEST(Batch, EachWorldOfANoisyCrowdIsTheSceneRunAloneAtOneAndTwoThreads) {
  for (const int threads : {1, 2}) {
    expect_each_world_is_the_scene_alone("crowd-noisy",
                                         {"generate.seed", "sensing.seed", "actuation.seed"},
                                         BatchPlant::box2d, threads);
  }
}

TEST(Batch, WorldsThatShareAModelAreEachTheSceneRunAlone) {
  // Four worlds of one Model share its per-step values (u_L(t) and w(t) of the paper's formulas,
  // the prescribed gains): whichever reaches a step first computes them for the others. Stepped
  // in uneven chunks, so that one world is many steps ahead of another on two threads, every
  // world is still the scene alone, bit for bit, at every sample compared.
  const AloneRun alone = run_alone("paper", {}, BatchPlant::integrator);
  for (const BatchPlant plant : {BatchPlant::box2d, BatchPlant::integrator}) {
    const AloneRun& expected =
        plant == BatchPlant::integrator ? alone : run_alone("paper", {}, BatchPlant::box2d);
    for (const int threads : {1, 2}) {
      WorldsDef def;
      def.source = "paper";
      def.worlds = 4;
      const auto models = compile_worlds(def);
      ASSERT_EQ(models[0], models[3]);  // one Model
      Batch batch({models, threads, plant});
      long step = 0;
      for (const long chunk : {1L, 7L, 500L, 1L, 1492L, 3999L}) {
        batch.step(chunk);
        step += chunk;
        for (int w = 0; w < batch.worlds(); ++w) {
          ASSERT_EQ(world_positions(batch, w), expected.samples[static_cast<std::size_t>(step)])
              << "world " << w << ", step " << step << ", threads " << threads;
        }
      }
      ASSERT_TRUE(batch.all_done());
      for (int w = 0; w < batch.worlds(); ++w) {
        EXPECT_EQ(batch.verdict(w).metrics.max_formation_error_final,
                  expected.metrics.max_formation_error_final);
      }
    }
  }
}

TEST(Batch, AWorldsSeedSetsTheSeedOfEverySectionTheSceneHasAndAddsNone) {
  WorldsDef lossy;
  lossy.source = "paper-lossy";
  std::vector<std::string> keys;
  for (const Override& o : seed_overrides(lossy, {}, 7)) keys.push_back(o.key + "=" + o.value);
  EXPECT_EQ(keys, std::vector<std::string>{"network.seed=7"});
  WorldsDef crowd;
  crowd.source = "crowd-noisy";
  keys.clear();
  for (const Override& o : seed_overrides(crowd, {}, 7)) keys.push_back(o.key + "=" + o.value);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"generate.seed=7", "sensing.seed=7", "actuation.seed=7"}));
  // An override's section counts as the scene's.
  WorldsDef paper;
  paper.source = "paper";
  const Override noise{"actuation.noise", "0.01"};
  keys.clear();
  for (const Override& o : seed_overrides(paper, {&noise, 1}, 7)) keys.push_back(o.key);
  EXPECT_EQ(keys, std::vector<std::string>{"actuation.seed"});
  EXPECT_TRUE(seed_overrides(paper, {}, 7).empty());
}

TEST(Batch, PerWorldOverridesAreTheWorldsOwn) {
  WorldsDef def;
  def.source = "paper-corrected";
  def.worlds = 3;
  def.overrides = {{"time.duration", "0.5"}};
  def.world_overrides = {{{"gamma", "6"}}, {{"gamma", "9"}}, {{"parameters.gamma", "6"}}};
  const auto models = compile_worlds(def);
  EXPECT_EQ(models[0]->params.gamma, 6);
  EXPECT_EQ(models[1]->params.gamma, 9);
  Batch batch({models, 2, BatchPlant::box2d});
  EXPECT_EQ(batch.threads(), 2);
  // Compared at every step: gamma is the observer's gain (5), and the estimates of both gammas
  // reach the leader's position exactly by T; in this scene the positions do not show it.
  long differing_steps = 0;
  while (batch.step(1) > 0) {
    ASSERT_EQ(world_state(batch, 0), world_state(batch, 2)) << batch.stepper(0).state().step;
    if (world_state(batch, 0) != world_state(batch, 1)) ++differing_steps;
  }
  EXPECT_GT(differing_steps, 10);
  // Worlds of the same overrides share one Model.
  def.world_overrides = {{{"gamma", "6"}}, {{"gamma", "9"}}, {{"gamma", "6"}}};
  const auto shared = compile_worlds(def);
  EXPECT_EQ(shared[0], shared[2]);
  EXPECT_NE(shared[0], shared[1]);
}

TEST(Batch, AWorldIsDoneAtItsOwnEndAndThenCostsNothing) {
  WorldsDef def;
  def.source = "paper-corrected";
  def.worlds = 2;
  def.world_overrides = {{{"time.duration", "0.01"}}, {{"time.duration", "0.03"}}};
  Batch batch({compile_worlds(def), 2, BatchPlant::integrator});
  const long steps0 = batch.model(0).step_count(), steps1 = batch.model(1).step_count();
  ASSERT_LT(steps0, 15);
  ASSERT_GT(steps1, 15);
  EXPECT_EQ(batch.step(15), steps0 + 15);
  EXPECT_EQ(batch.done()[0], 1);
  EXPECT_EQ(batch.done()[1], 0);
  EXPECT_EQ(batch.stepper(0).state().step, steps0);
  EXPECT_EQ(batch.step(100), steps1 - 15);
  EXPECT_TRUE(batch.all_done());
  EXPECT_TRUE(batch.verdict(0).done);
  batch.reset();
  EXPECT_EQ(batch.done()[0], 0);
  EXPECT_EQ(batch.stepper(1).state().step, 0);
}

TEST(Batch, CommandsReplaceEveryWorldsLawForTheirSteps) {
  WorldsDef def;
  def.source = "paper-corrected";
  def.worlds = 2;
  def.overrides = {{"time.duration", "0.1"}};
  Batch batch({compile_worlds(def), 2, BatchPlant::integrator});
  const int n = batch.followers();
  std::vector<Vec2> commands;
  for (int w = 0; w < 2; ++w) {
    for (int i = 0; i < n; ++i) commands.emplace_back(0.1 * (w + 1), -0.2 * i);
  }
  batch.step(5, commands);
  // Alone: the same commands as the law of a stepper for 5 steps, on the same plant.
  for (int w = 0; w < 2; ++w) {
    const Model model = load_scene("paper-corrected", def.overrides);
    IntegratorPlant plant(model);
    Stepper stepper(model, plant);
    auto external = std::make_shared<ExternalCommands>(n);
    external->set(std::span<const Vec2>(commands).subspan(static_cast<std::size_t>(w * n), n));
    stepper.set_controller(external);
    for (int k = 0; k < 5; ++k) stepper.step({});
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(batch.positions()[2 * (w * n + i)], stepper.state().position[i].x());
      EXPECT_EQ(batch.positions()[2 * (w * n + i) + 1], stepper.state().position[i].y());
    }
  }
  // The law is back for the next steps.
  EXPECT_NE(batch.stepper(0).controller(), nullptr);
  EXPECT_EQ(std::dynamic_pointer_cast<ExternalCommands>(batch.stepper(0).controller()), nullptr);
  commands[3] = Vec2(kInfinity, 0);
  try {
    batch.step(1, commands);
    FAIL() << "a non-finite command was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world 0, follower 3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(batch.stepper(0).state().step, 5);  // nothing moved
}

// what() of the exception `make` throws, "" if it throws none.
template <class Make>
std::string error_of(Make make) {
  try {
    make();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

TEST(Batch, BadInputNamesTheWorldAndTheKey) {
  WorldsDef def;
  def.source = "paper";
  def.worlds = 0;
  EXPECT_EQ(error_of([&] { compile_worlds(def); }), "batch: expected worlds >= 1, got 0");
  def.worlds = 3;
  def.world_overrides = {{}, {}};
  EXPECT_EQ(error_of([&] { compile_worlds(def); }),
            "batch: expected one entry of overrides per world (3), got 2");
  def.world_overrides = {{}, {}, {}};
  def.seeds = {1};
  EXPECT_EQ(error_of([&] { compile_worlds(def); }),
            "batch: expected one entry of seeds per world (3), got 1");
  def.seeds.clear();
  def.world_overrides = {{}, {}, {{"parameters.gama", "6"}}};
  const std::string bad_key = error_of([&] { compile_worlds(def); });
  EXPECT_EQ(bad_key.rfind("world 2: --set parameters.gama=6: parameters.gama: ", 0), 0) << bad_key;
  def.world_overrides = {{}, {{"followers[*].radius", "-1"}}, {}};
  const std::string bad_value = error_of([&] { compile_worlds(def); });
  EXPECT_EQ(bad_value.rfind("world 1: ", 0), 0) << bad_value;
  EXPECT_NE(bad_value.find("followers[0].radius"), std::string::npos) << bad_value;
  WorldsDef crowds;
  crowds.source = "crowd-noisy";
  crowds.worlds = 2;
  crowds.world_overrides = {{}, {{"generate.followers.count", "8"}}};
  EXPECT_EQ(
      error_of([&] { compile_worlds(crowds); }).rfind("world 1: followers: has 8 followers", 0), 0);
  EXPECT_EQ(error_of([] { Batch batch(BatchDef{}); }),
            "Batch: expected at least one world, got none");
  def.world_overrides.clear();
  EXPECT_EQ(error_of([&] {
              Batch batch({compile_worlds(def), -1});
            }),
            "Batch: expected threads >= 0 (0: all hardware threads), got -1");
}

}  // namespace
}  // namespace ptnsb
