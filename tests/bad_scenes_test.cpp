// The table of bad scenes: each hand-editing mistake gives one message with file, line, column and
// key path (what was wrong, what was expected), `ptnsb run` exits 2 and creates no output.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ptnsb/base/utf8.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/scene/sweep.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

const char* const kBase = R"(time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [1, 0], radius: 0.1}
  - {name: b, start: [1, 1], offset: [-1, 0]}
  - {name: c, start: [2, 2], offset: [0, 1]}
graph:
  edges: [[L, a], [a, b], [b, c]]
)";

/// kBase with the first occurrence of `from` replaced by `to` (must occur).
std::string edit(const std::string& from, const std::string& to) {
  std::string yaml = kBase;
  const auto at = yaml.find(from);
  if (at == std::string::npos) throw std::logic_error("not in the base scene: " + from);
  return yaml.replace(at, from.size(), to);
}

struct BadScene {
  const char* name;
  std::string yaml;
  const char* expected;  ///< SceneError::what() for a file named bad.yaml
};

std::vector<BadScene> bad_scenes() {
  return {
      {"unclosed_bracket", edit("[1, 0], radius", "[1, 0, radius"),
       "bad.yaml:5:56: illegal flow end (a ']' or '}' that does not match the bracket it closes)"},
      {"key_misindented", edit("{gamma: 1, R: 0.5}", "\n  gamma: 1\n   R: 0.5"),
       "bad.yaml:4:5: illegal map value (a ':' where YAML does not expect one: check the "
       "indentation, or quote a value that contains ': ')"},
      {"list_item_misindented", edit("  - {name: b", "   - {name: b"),
       "bad.yaml:6:4: end of sequence not found (a '[' without its ']', or a '- ' item indented "
       "differently from the items before it)"},
      {"flow_key_misindented", edit("[\"0\", \"0\"]}", "[\"0\", \"0\"]}\n  start: [0, 0]"),
       "bad.yaml:4:3: end of map not found (a '{' without its '}', or a key indented differently "
       "from the keys before it)"},
      {"tab_indentation", edit("graph:\n  edges", "graph:\n\tedges"),
       "bad.yaml:9:1: tab character in indentation: YAML indents with spaces only"},
      {"nul_byte", edit("leader", std::string("le\0ader", 7)),
       "bad.yaml:3:3: NUL byte: a scene file is UTF-8 text"},
      {"deep_nesting", std::string(3000, '[') + std::string(3000, ']') + "\n",
       "bad.yaml:1:65: nesting deeper than 64 levels of [ ] and { }; a scene nests at most 4"},
      {"deep_nesting_in_a_value", edit("offset: [1, 0]", "offset: " + std::string(100, '{')),
       "bad.yaml:5:101: nesting deeper than 64 levels of [ ] and { }; a scene nests at most 4"},
      {"empty_file", "",
       "bad.yaml:1:1: the scene is empty; expected a mapping with at least time, leader, followers "
       "and graph (`ptnsb scene paper` prints a complete one)"},
      {"top_level_sequence", "- 1\n- 2\n",
       "bad.yaml:1:1: expected a mapping at the top of the scene, got a sequence"},
      {"unknown_top_key", std::string(kBase) + "colour: red\n",
       "bad.yaml:10:1: colour: unknown key; expected one of: name, description, time, parameters, "
       "leader, disturbance, followers, graph, generate, obstacles, offsets, network, sensing, "
       "actuation"},
      {"unknown_parameter", edit("gamma: 1", "gama: 1"),
       "bad.yaml:2:14: parameters.gama: unknown key; did you mean 'gamma'? expected one of: T, h, "
       "alpha, c, gamma, c_io, k_io, R, k_w, c_if, k_if, sign_mode, boundary_layer, avoidance, "
       "convergence_tolerance, "
       "neighbours, safety, safety_margin, safety_gain, max_speed, deadlock_window, "
       "deadlock_speed, deadlock_turn, liveness, yield_time, wayfinding, controller, "
       "orca_time_horizon, "
       "cbf_gamma, robot, lookahead, wheel_base, max_wheel_speed"},
      {"unknown_follower_key", edit("offset: [-1, 0]", "ofset: [-1, 0]"),
       "bad.yaml:6:30: followers[1].ofset: unknown key; did you mean 'offset'? expected one of: "
       "name, start, offset, radius, initial_estimate, disturbance, robot, lookahead, heading, "
       "wheel_base, max_wheel_speed"},
      {"key_given_twice", edit("gamma: 1", "gamma: 1, gamma: 2"),
       "bad.yaml:2:24: parameters.gamma: key given twice"},
      {"dt_not_a_number", edit("dt: 0.01", "dt: fast"),
       "bad.yaml:1:12: time.dt: expected a number, got 'fast'"},
      {"offset_scalar", edit("offset: [-1, 0]", "offset: 1"),
       "bad.yaml:6:38: followers[1].offset: expected a sequence of 2 numbers [x, y], got '1'"},
      {"offset_three_numbers", edit("offset: [-1, 0]", "offset: [-1, 0, 0]"),
       "bad.yaml:6:38: followers[1].offset: expected a sequence of 2 numbers [x, y], got a "
       "sequence"},
      {"followers_mapping",
       "time: {dt: 1, duration: 1}\nleader: {input: [\"0\", \"0\"]}\n"
       "followers: {a: 1}\ngraph: {type: chain}\n",
       "bad.yaml:3:12: followers: expected a non-empty sequence of followers, got a mapping"},
      {"followers_empty",
       "time: {dt: 1, duration: 1}\nleader: {input: [\"0\", \"0\"]}\n"
       "followers: []\ngraph: {type: chain}\n",
       "bad.yaml:3:12: followers: expected a non-empty sequence of followers, got a sequence"},
      {"missing_time", edit("time: {dt: 0.01, duration: 1}\n", ""),
       "bad.yaml:1:1: time: missing required key 'time'"},
      {"missing_dt", edit("dt: 0.01, ", ""), "bad.yaml:1:7: time.dt: missing required key 'dt'"},
      {"missing_start", edit("start: [1, 1], ", ""),
       "bad.yaml:6:5: followers[1].start: missing required key 'start'"},
      {"missing_leader_input", edit("{input: [\"0\", \"0\"]}", "{start: [0, 0]}"),
       "bad.yaml:3:9: leader.input: missing required key 'input'"},
      {"nan", edit("gamma: 1", "gamma: .nan"),
       "bad.yaml:2:21: parameters.gamma: expected a finite number, got '.nan'"},
      {"infinity", edit("[2, 2]", "[2, .inf]"),
       "bad.yaml:7:26: followers[2].start[1]: expected a finite number, got '.inf'"},
      {"negative_radius", edit("radius: 0.1", "radius: -0.1"),
       "bad.yaml:5:54: followers[0].radius: expected a number > 0, got '-0.1'"},
      {"zero_radius", edit("radius: 0.1", "radius: 0"),
       "bad.yaml:5:54: followers[0].radius: expected a number > 0, got '0'"},
      {"zero_dt", edit("dt: 0.01", "dt: 0"),
       "bad.yaml:1:12: time.dt: expected a number > 0, got '0'"},
      {"negative_dt", edit("dt: 0.01", "dt: -1e-3"),
       "bad.yaml:1:12: time.dt: expected a number > 0, got '-1e-3'"},
      {"too_many_steps", edit("dt: 0.01, duration: 1", "dt: 1e-9, duration: 10"),
       "bad.yaml:1:28: time.duration: duration / dt is 1e+10 steps, more than 1e9: expected a "
       "duration <= 1 s for time.dt = 1e-09 s, got '10'"},
      {"zero_R", edit("R: 0.5", "R: 0"),
       "bad.yaml:2:27: parameters.R: expected a number > 0, got '0'"},
      {"negative_gain", edit("gamma: 1", "gamma: 1, alpha: -13"),
       "bad.yaml:2:31: parameters.alpha: expected a number >= 0, got '-13'"},
      {"bad_sign_mode", edit("gamma: 1", "gamma: 1, sign_mode: smooth"),
       "bad.yaml:2:35: parameters.sign_mode: expected sign, implicit or boundary_layer, got "
       "'smooth'"},
      {"bad_boolean", edit("gamma: 1", "gamma: 1, avoidance: maybe"),
       "bad.yaml:2:35: parameters.avoidance: expected true or false, got 'maybe'"},
      {"duplicate_follower", edit("name: c", "name: a"),
       "bad.yaml:7:12: followers[2].name: duplicate follower name 'a' (also followers[0])"},
      {"follower_named_L", edit("name: c", "name: L"),
       "bad.yaml:7:12: followers[2].name: the name 'L' is reserved for the leader"},
      {"overlapping_starts", edit("[1, 1]", "[0.15, 0]"),
       "bad.yaml:6:22: followers[1].start: follower 'b' starts overlapping follower 'a': distance "
       "0.15 <= r_i + r_j = 0.2"},
      {"edge_unknown_follower", edit("[b, c]", "[b, d]"),
       "bad.yaml:9:31: graph.edges[2].to: unknown follower 'd' (followers are named by their "
       "'name', 1-based position by default; the leader is 'L')"},
      {"self_loop", edit("[a, b]", "[a, a]"),
       "bad.yaml:9:19: graph.edges[1]: self-loop: a follower cannot receive itself"},
      {"edge_to_leader", edit("[a, b]", "[a, L]"),
       "bad.yaml:9:23: graph.edges[1].to: the leader receives nothing: expected a follower"},
      {"edge_twice", edit("[b, c]", "[a, b]"), "bad.yaml:9:27: graph.edges[2]: edge given twice"},
      {"edge_bad_weight", edit("[b, c]", "[b, c, 0]"),
       "bad.yaml:9:34: graph.edges[2].weight: expected a number > 0, got '0'"},
      {"graph_type_and_edges", edit("graph:\n", "graph:\n  type: chain\n"),
       "bad.yaml:9:3: graph: expected exactly one of 'type' (chain) or 'edges'"},
      {"formula_syntax", edit("[\"0\", \"0\"]", "[\"0\", \"sin(t\"]"),
       "bad.yaml:3:29: leader.input[1]: in formula 'sin(t': Missing parenthesis"},
      {"formula_unknown_variable", edit("[\"0\", \"0\"]", "[\"x*t\", \"0\"]"),
       "bad.yaml:3:19: leader.input[0]: in formula 'x*t': unknown name 'x' (a formula may use t, "
       "i, pi, e and muparser's functions)"},
      {"formula_comma", edit("[\"0\", \"0\"]", "[\"1,2\", \"0\"]"),
       "bad.yaml:3:20: leader.input[0]: in formula '1,2': one formula is one expression, but ',' "
       "separates 2 here (a vector is a YAML list: [\"1\", \"2\"])"},
      {"formula_not_a_string", edit("[\"0\", \"0\"]", "[[0], \"0\"]"),
       "bad.yaml:3:18: leader.input[0]: expected a formula of t, got a sequence"},
      // The network (docs/imperfect-information.md).
      {"network_negative_delay", std::string(kBase) + "network: {delay: -0.1}\n",
       "bad.yaml:10:18: network.delay: expected a delay in seconds >= 0, got '-0.1'"},
      {"network_delay_range_reversed",
       std::string(kBase) + "network: {delay: {uniform: [0.05, 0.01]}}\n",
       "bad.yaml:10:28: network.delay.uniform: expected [a, b] with a <= b, got [0.05, 0.01]"},
      {"network_loss_above_one", std::string(kBase) + "network: {loss: 1.5}\n",
       "bad.yaml:10:17: network.loss: expected a probability in [0, 1], got '1.5'"},
      {"network_loss_model_misspelt",
       std::string(kBase) + "network: {loss: {gilbert_elliot: {p_good_to_bad: 0.1}}}\n",
       "bad.yaml:10:18: network.loss.gilbert_elliot: unknown key; did you mean 'gilbert_elliott'? "
       "expected one of: gilbert_elliott"},
      {"network_edge_not_in_graph",
       std::string(kBase) + "network: {edges: [{from: a, to: c, delay: 0.1}]}\n",
       "bad.yaml:10:19: network.edges[0]: expected an edge of the graph (from -> to), got a -> c, "
       "which the graph does not have"},
      {"network_edge_twice",
       std::string(kBase) +
           "network: {edges: [{from: a, to: b, loss: 0.1}, {from: a, to: b, delay: 0.1}]}\n",
       "bad.yaml:10:48: network.edges[1]: expected each edge once, got a -> b again (also "
       "network.edges[0])"},
      {"network_range_zero", std::string(kBase) + "network: {range: 0}\n",
       "bad.yaml:10:18: network.range: expected a distance in m > 0 (absent: any distance), got "
       "'0'"},
  };
}

TEST(BadScenes, TheBaseSceneIsGood) {
  EXPECT_EQ(testing::scene_error_of(kBase), "no error");
}

TEST(BadScenes, EachGivesOneMessageWithLineColumnAndKeyPath) {
  const std::vector<BadScene> table = bad_scenes();
  EXPECT_GE(table.size(), 30u);
  for (const BadScene& bad : table) {
    EXPECT_EQ(testing::scene_error_of(bad.yaml), bad.expected) << bad.name;
  }
}

std::string error_of_load(const std::string& name, std::vector<Override> overrides = {}) {
  try {
    load_scene(name, overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BadScenes, OverridesNameTheOverrideNotAPositionInTheFile) {
  EXPECT_EQ(error_of_load("paper", {{"gamma", "nan"}}),
            "--set gamma=nan: parameters.gamma: expected a number, got 'nan'");
  EXPECT_EQ(error_of_load("paper", {{"time.dt", "-1"}}),
            "--set time.dt=-1: time.dt: expected a number > 0, got '-1'");
  EXPECT_EQ(error_of_load("paper", {{"gamm", "6"}}),
            "--set gamm=6: parameters.gamm: unknown key; did you mean 'gamma'? expected one of: "
            "T, h, alpha, c, gamma, "
            "c_io, k_io, R, k_w, c_if, k_if, sign_mode, boundary_layer, avoidance, "
            "convergence_tolerance, neighbours, safety, safety_margin, safety_gain, max_speed, "
            "deadlock_window, deadlock_speed, deadlock_turn, liveness, yield_time, wayfinding, "
            "controller, "
            "orca_time_horizon, cbf_gamma, robot, lookahead, wheel_base, max_wheel_speed");
  EXPECT_EQ(error_of_load("paper", {{"foo.bar", "1"}}),
            "--set foo.bar=1: foo: unknown key; expected one of: name, description, time, "
            "parameters, leader, disturbance, followers, graph, generate, obstacles, offsets, "
            "network, sensing, actuation");
  EXPECT_EQ(error_of_load("paper", {{"name.x", "1"}}),
            "--set name.x=1: name: cannot set a key inside 'paper'; expected a mapping");
  EXPECT_EQ(error_of_load("paper", {{"leader.input", "[\"sin(q)\", \"0\"]"}}),
            "--set leader.input=[\"sin(q)\", \"0\"]: leader.input[0]: in formula 'sin(q)': "
            "unknown name 'q' (a formula may use t, i, pi, e and muparser's functions)");
}

// A run of too many steps names the duration, which makes it long, not dt (dt has its own bounds).
TEST(BadScenes, TooManyStepsBlameTheDurationWithTheBound) {
  EXPECT_EQ(error_of_load("paper", {{"time.duration", "1e300"}}),
            "--set time.duration=1e300: time.duration: duration / dt is 1e+303 steps, more than "
            "1e9: expected a duration <= 1e+06 s for time.dt = 0.001 s, got '1e300'");
}

// Text from a scene is echoed in errors at most 200 characters long: a 100 kB formula was echoed
// whole. A multi-byte character is not cut.
TEST(BadScenes, LongTextInErrorsIsEchoedTruncated) {
  std::string formula;
  while (formula.size() < 100000) formula += "t+";
  formula += "q";
  const std::string error =
      testing::scene_error_of(edit("[\"0\", \"0\"]", "[\"" + formula + "\", \"0\"]"));
  EXPECT_LT(error.size(), 700u) << error.substr(0, 1000);
  EXPECT_TRUE(testing::contains(error, "in formula 't+t+t+")) << error.substr(0, 1000);
  EXPECT_TRUE(testing::contains(error, "... (100001 characters)': ")) << error.substr(0, 1000);
  const std::string accents = std::string(199, 'a') + "\xc3\xa9\xc3\xa9";  // 201 characters
  EXPECT_EQ(excerpt(accents), std::string(199, 'a') + "\xc3\xa9... (201 characters)");
  EXPECT_EQ(excerpt(accents.substr(0, 201)), accents.substr(0, 201));  // 200: whole
}

// A mapping given to --set (or Python's overrides) merges into the scene's mapping key by key:
// replacing the whole of `parameters` turned the safety layer off and the speed limit to none,
// without a word.
TEST(BadScenes, AMappingOverrideMergesIntoTheScenesMappingKeyByKey) {
  const std::string yaml =
      edit("parameters: {", "parameters: {safety: true, max_speed: 2.5, alpha: 13, ");
  const Override gamma{"parameters", "{gamma: 7}"};
  const Model merged = load_scene_text(yaml, "s.yaml", std::span(&gamma, 1));
  EXPECT_EQ(merged.params.gamma, 7);
  EXPECT_TRUE(merged.params.safety);
  EXPECT_EQ(merged.params.max_speed, 2.5);
  EXPECT_EQ(merged.params.alpha, 13);
  // The same for the built-in scene, and recursively; a mapping where the scene has none, and
  // a scalar or a sequence, replace as before.
  const Model paper =
      load_scene("paper-corrected", std::vector<Override>{{"parameters", "{gamma: 7}"}});
  const Model plain = load_scene("paper-corrected");
  EXPECT_EQ(paper.params.gamma, 7);
  EXPECT_EQ(paper.params.alpha, plain.params.alpha);
  EXPECT_EQ(paper.params.R, plain.params.R);
  EXPECT_EQ(paper.params.k_w, plain.params.k_w);
  const Model deep =
      load_scene("paper-corrected", std::vector<Override>{{"time", "{duration: 2}"}});
  EXPECT_EQ(deep.dt, plain.dt);
  EXPECT_EQ(deep.step_count(), std::lround(2 / plain.dt));
  // A key of the merged mapping that is wrong is named as the override's.
  EXPECT_EQ(error_of_load("paper-corrected", {{"parameters", "{gamma: 7, gama: 1}"}}).substr(0, 90),
            "--set parameters={gamma: 7, gama: 1}: parameters.gama: unknown key; did you mean "
            "'gamma'? ");
}

TEST(BadScenes, MissingFilesAndDirectoriesAreNamed) {
  EXPECT_EQ(
      error_of_load("no/such.yaml"),
      "no/such.yaml: no such scene file, and not a shipped scene (shipped: aisle-grid, corridor, "
      "corridor-single-file, crossing-4, crowd-antipodal, crowd-antipodal-diff-drive, "
      "crowd-crossing, crowd-noisy, crowd-permutation, doorway, doorway-narrow, "
      "doorway-squeeze, leader-from-data, paper, paper-corrected, paper-delay, paper-latency, "
      "paper-lossy, paper-random-starts, paper-rotating, paper-unicycle, pillars-1k, "
      "pillars-gaps, robotarium-arena, room-door, serpentine, swap-128, swarm-100k, "
      "swarm-10k, swarm-1k, swarm-1k-range, u-trap; `ptnsb scene --list` describes them)");
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_EQ(error_of_load(dir), dir + ": is a directory; expected a scene file (.yaml)");
}

// A scene path is read only if it is a regular file, and its size is checked first: /dev/zero
// was read for 1 GiB before it was refused, and a FIFO blocked the loader until someone wrote.
TEST(BadScenes, AScenePathThatIsNotARegularFileIsRefusedUnread) {
  EXPECT_EQ(error_of_load("/dev/zero"),
            "/dev/zero: is a character device, not a regular file; expected a scene file (.yaml)");
  const fs::path fifo = fs::temp_directory_path() / ("ptnsb_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of_load(fifo.string()),
            fifo.string() + ": is a FIFO, not a regular file; expected a scene file (.yaml)");
  try {
    load_sweep_file(fifo);
    ADD_FAILURE() << "a FIFO was read as a sweep file";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              fifo.string() + ": is a FIFO, not a regular file; expected a sweep file (.yaml)");
  }
  fs::remove(fifo);
}

TEST(BadScenes, AByteOrderMarkIsAccepted) {
  const fs::path path = fs::temp_directory_path() / ("ptnsb_bom_" + std::to_string(::getpid()));
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF" << kBase;
  EXPECT_EQ(load_scene_file(path).follower_count(), 3);
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF" << edit("dt: 0.01", "dt: 0");
  try {
    load_scene_file(path);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 1);  // the mark does not shift positions
    EXPECT_EQ(e.column(), 12);
  }
  fs::remove(path);
}

// Through the real program: exit status 2, the message on stderr, and no output directory.
TEST(BadScenes, RunExitsTwoAndCreatesNoOutputDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("ptnsb_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const BadScene& bad : bad_scenes()) {
    std::ofstream(dir / "bad.yaml", std::ios::binary) << bad.yaml;
    const std::string command =
        "cd '" + dir.string() + "' && '" PTNSB_BINARY "' run bad.yaml --out out 2> err.txt";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << bad.name;
    EXPECT_EQ(WEXITSTATUS(status), 2) << bad.name;
    EXPECT_FALSE(fs::exists(dir / "out")) << bad.name;
    std::ifstream err(dir / "err.txt");
    std::stringstream text;
    text << err.rdbuf();
    EXPECT_EQ(text.str(), "ptnsb: " + std::string(bad.expected) + "\n") << bad.name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ptnsb
