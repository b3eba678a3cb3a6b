// The closed loop without Box2D: the Stepper on an IntegratorPlant, the one validating compiler,
// and the parameter table against the docs. This executable does not link the Box2D plant.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <latch>
#include <sstream>
#include <thread>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/model/parameter_table.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/simulation.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {
namespace {

Model paper_corrected(std::vector<Override> overrides = {}) {
  return load_scene("paper-corrected", overrides);
}

TEST(Stepper, ClosesThePapersLoopOnAnIntegratorPlantWithoutBox2D) {
  const Model model = paper_corrected();
  IntegratorPlant plant(model);
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics};
  const RunEnd end = run_simulation(model, plant, monitors);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(end.steps, model.step_count());
  const RunMetrics& m = metrics.metrics();
  ASSERT_TRUE(m.formation_error_at_prescribed_time.has_value());
  EXPECT_LT(*m.formation_error_at_prescribed_time, 0.05);
  EXPECT_LT(m.max_formation_error_after_prescribed_time, 0.05);
  EXPECT_EQ(m.nonfinite_values, 0);
  EXPECT_EQ(m.contacts, 0);  // the integrator has no contacts to report
  EXPECT_DOUBLE_EQ(m.final_time, model.time_at(model.step_count()));
}

TEST(Stepper, AfterAStepTheStateIsTheNextOneWithNothingDeferred) {
  const Model model = paper_corrected();
  IntegratorPlant plant(model);
  Stepper stepper(model, plant);
  const State before = stepper.state();
  ASSERT_FALSE(stepper.step({}).stop);
  const State& after = stepper.state();
  EXPECT_EQ(after.step, 1);
  EXPECT_DOUBLE_EQ(after.time, model.time_at(1));
  for (int i = 0; i < model.follower_count(); ++i) {
    const FollowerCommand& c = stepper.commands()[i];
    // The plant held u_i + w_i for dt; the observer's estimate of the step was committed.
    const Vec2 expected = before.position[i] + model.dt * (c.input + stepper.disturbance()[i]);
    EXPECT_EQ(after.position[i], expected) << i;
    EXPECT_EQ(after.estimate[i], c.next_estimate) << i;
  }
  EXPECT_EQ(after.leader_position, before.leader_position + model.dt * stepper.leader_input());
}

// What a run of `model` on an IntegratorPlant computed, step by step: every input and position.
std::vector<double> run_trace(const Model& model) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant);
  std::vector<double> trace;
  for (;;) {
    const Stepper::Outcome out = stepper.step({});
    trace.push_back(stepper.leader_input().x());
    trace.push_back(stepper.leader_input().y());
    for (const Vec2& w : stepper.disturbance()) trace.insert(trace.end(), {w.x(), w.y()});
    for (const Vec2& p : stepper.state().position) trace.insert(trace.end(), {p.x(), p.y()});
    if (out.stop) break;
  }
  return trace;
}

// A Model is shared by runs in several threads (Python's ptnsb.run releases the GIL): each run
// evaluates the formulas through its own state, so four runs at once equal the serial run bit
// for bit. With one parser per formula shared by every run, a run read another's t and i.
TEST(Stepper, RunsOfOneModelInFourThreadsEqualTheSerialRunBitForBit) {
  const std::vector<Override> inputs = {
      {"disturbance", R"x(["0.2*sin(50*t + i)", "0.2*cos(30*t*i)"])x"}, {"duration", "12"}};
  const Model model = paper_corrected(inputs);
  ASSERT_TRUE(model.disturbance_per_follower());
  const std::vector<double> serial = run_trace(model);
  std::vector<std::vector<double>> traces(4);
  std::latch start(4);
  {
    std::vector<std::jthread> threads;
    for (auto& trace : traces) {
      threads.emplace_back([&] {
        start.arrive_and_wait();
        trace = run_trace(model);
      });
    }
  }
  for (std::size_t k = 0; k < traces.size(); ++k) {
    ASSERT_EQ(traces[k].size(), serial.size()) << "thread " << k;
    EXPECT_EQ(std::memcmp(traces[k].data(), serial.data(), serial.size() * sizeof(double)), 0)
        << "thread " << k << " differs from the serial run";
  }
}

TEST(Stepper, ARunStoppedByAnInputEndsWhereThePlantIs) {
  // dt = 1/16 reaches t = 0.5 exactly at step 8, where u_L,x = 1/(t - 0.5) is infinite.
  const Model model =
      paper_corrected({{"time.dt", "0.0625"}, {"leader.input", "['1/(t-0.5)', '0']"}});
  IntegratorPlant plant(model);
  MetricsMonitor metrics;
  Monitor* monitors[] = {&metrics};
  const RunEnd end = run_simulation(model, plant, monitors);
  EXPECT_EQ(end.status, RunStatus::failed);
  EXPECT_NE(end.reason.find("at step 8 (t = 0.5)"), std::string::npos) << end.reason;
  EXPECT_EQ(end.steps, 8);
  EXPECT_DOUBLE_EQ(metrics.metrics().final_time, 0.5);  // the plant is at 0.5 too
}

TEST(Stepper, RefusesAModelThatDidNotComeThroughCompile) {
  Model model = paper_corrected();
  model.leader_input = {};  // a hand-built Model without formulas
  IntegratorPlant plant(model);
  try {
    Stepper stepper(model, plant);
    FAIL() << "a model without u_L was accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.path(), "leader.input");
  }
  EXPECT_THROW(check_scene(model), ModelError);
  Model other = paper_corrected();
  other.followers[1].radius = 0;
  EXPECT_THROW(check_model(other), ModelError);
}

TEST(Stepper, RefusesAPlantOfAnotherSize) {
  const Model model = paper_corrected();
  ModelDef def;
  def.followers.resize(1);
  def.edges = {{kLeader, 0}};
  const Model one = compile(def);
  IntegratorPlant plant(one);
  EXPECT_THROW(Stepper(model, plant), std::invalid_argument);
}

TEST(Compile, TheSameChecksForEveryPathWithTheElementNamed) {
  ModelDef def;
  def.followers.resize(2);
  def.followers[1].start = Vec2(1, 0);
  def.edges = {{kLeader, 0}, {0, 1}};
  EXPECT_NO_THROW(compile(def));
  auto path_of = [](ModelDef d) {
    try {
      compile(std::move(d));
    } catch (const ModelError& e) {
      return e.path() + ": " + e.expected() + (e.got().empty() ? "" : " | " + e.got());
    }
    return std::string("no error");
  };
  ModelDef bad = def;
  bad.params.R = 0;
  EXPECT_EQ(path_of(bad), "parameters.R: expected a number > 0 | 0");
  bad = def;
  bad.params.k_io = -1;
  EXPECT_EQ(path_of(bad), "parameters.k_io: expected a number >= 0 | -1");
  bad = def;
  bad.edges.push_back({1, 1});
  EXPECT_EQ(path_of(bad), "graph.edges[2]: self-loop: a follower cannot receive itself");
  bad = def;
  bad.edges.push_back({0, 1});
  EXPECT_EQ(path_of(bad), "graph.edges[2]: edge given twice");
  bad = def;
  bad.edges.push_back({0, kLeader});
  EXPECT_EQ(path_of(bad), "graph.edges[2].to: the leader receives nothing: expected a follower");
  bad = def;
  bad.followers[1].start = Vec2(0.1, 0);
  EXPECT_EQ(path_of(bad),
            "followers[1].start: follower '2' starts overlapping follower '1': distance 0.1 <= "
            "r_i + r_j = 0.2");
  bad = def;
  bad.dt = 0;
  EXPECT_EQ(path_of(bad), "time.dt: expected a number > 0 | 0");
  bad = def;
  bad.followers.clear();
  bad.edges.clear();
  EXPECT_EQ(path_of(bad), "followers: expected at least one follower");
  // Default formulas are never null.
  const Model model = compile(def);
  ASSERT_TRUE(model.leader_input.x && model.leader_input.y);
  ASSERT_TRUE(model.disturbance.x && model.disturbance.y);
  EXPECT_EQ((*model.leader_input.x)(1.0), 0.0);
}

TEST(Compile, ComputeCommandsChecksItsSpans) {
  const Model model = paper_corrected();
  const State state = State::initial(model);
  ControllerWorkspace workspace;
  std::vector<FollowerCommand> too_few(3);
  EXPECT_THROW(compute_commands(model, state, workspace, too_few), std::invalid_argument);
  std::vector<FollowerCommand> right(4);
  State short_state = state;
  short_state.estimate.pop_back();
  EXPECT_THROW(compute_commands(model, short_state, workspace, right), std::invalid_argument);
  EXPECT_NO_THROW(compute_commands(model, state, workspace, right));
}

TEST(ParameterTable, DocsScenesListsEveryParameterAsTheTableDoes) {
  std::ifstream in(PTNSB_SOURCE_DIR "/docs/scenes.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  const std::string begin = "<!-- parameter-table:begin -->\n",
                    end = "<!-- parameter-table:end -->";
  const auto from = docs.find(begin), to = docs.find(end);
  ASSERT_NE(from, std::string::npos) << "docs/scenes.md has no parameter-table markers";
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(docs.substr(from + begin.size(), to - from - begin.size()), parameter_table_markdown())
      << "docs/scenes.md's parameter table differs from parameter_table(); paste the expected "
         "text above between the markers";
}

TEST(ParameterTable, EveryRowIsReadFromAScene) {
  // One override per row: a value that differs from the default must reach the model.
  for (const ParameterSpec& spec : parameter_table()) {
    std::string value = "0.123";
    if (std::holds_alternative<bool Parameters::*>(spec.member)) value = "false";
    if (std::holds_alternative<SignMode Parameters::*>(spec.member)) value = "implicit";
    if (std::holds_alternative<NeighbourRule Parameters::*>(spec.member)) value = "all";
    if (std::holds_alternative<ControllerKind Parameters::*>(spec.member)) value = "orca";
    if (std::holds_alternative<RobotModel Parameters::*>(spec.member)) value = "unicycle";
    const Model model = paper_corrected({{"parameters." + std::string(spec.name), value}});
    EXPECT_EQ(parameter_text(spec, model.params), value) << spec.name;
  }
}

}  // namespace
}  // namespace ptnsb
