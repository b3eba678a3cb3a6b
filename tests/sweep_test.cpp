// Sweep files (include/ptnsb/scene/sweep.hpp): the runs they expand to, and their located errors.
#include <gtest/gtest.h>

#include <string>

#include "ptnsb/scene/sweep.hpp"

namespace ptnsb {
namespace {

SweepSpec parse(const std::string& yaml) {
  return parse_sweep_text(yaml, "s.yaml", PTNSB_SOURCE_DIR "/tests");
}

// The message of the SceneError `yaml` gives, or "" when it parses.
std::string sweep_error_of(const std::string& yaml) {
  try {
    validate_sweep(parse(yaml));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, ValuesStepsAndLogCountsExpandToCleanDecimals) {
  const SweepSpec s = parse(
      "scene: paper-corrected\n"
      "axes:\n"
      "  gamma: {values: [3, 6]}\n"
      "  c: {from: 0.1, to: 0.5, step: 0.1}\n"
      "  time.dt: {from: 1.0e-3, to: 1.0e-5, count: 3, log: true}\n");
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"3", "6"}));
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"}));
  EXPECT_EQ(s.axes[2].values, (std::vector<std::string>{"0.001", "1e-04", "1e-05"}));
  EXPECT_TRUE(s.axes[2].log);
  EXPECT_EQ(s.run_count(), 2 * 5 * 3);
}

TEST(Sweep, RunsAreTheCartesianProductLastAxisFastestThenRepeats) {
  const SweepSpec s = parse(
      "scene: ../scenes/paper-random-starts.yaml\n"
      "set: {time.duration: 2}\n"
      "axes:\n"
      "  gamma: [5, 6]\n"
      "  sign_mode: [sign, implicit]\n"
      "repeat: 3\n"
      "seed: generate.seed\n"
      "first_seed: 10\n");
  EXPECT_EQ(s.run_count(), 12);
  EXPECT_EQ(s.columns(), (std::vector<std::string>{"gamma", "sign_mode", "generate.seed"}));
  EXPECT_EQ(s.run_values(0), (std::vector<std::string>{"5", "sign", "10"}));
  EXPECT_EQ(s.run_values(2), (std::vector<std::string>{"5", "sign", "12"}));
  EXPECT_EQ(s.run_values(3), (std::vector<std::string>{"5", "implicit", "10"}));
  EXPECT_EQ(s.run_values(11), (std::vector<std::string>{"6", "implicit", "12"}));
  const std::vector<Override> o = s.run_overrides(7);
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].key + "=" + o[0].value, "time.duration=2");
  EXPECT_EQ(o[3].key + "=" + o[3].value, "generate.seed=11");
  EXPECT_TRUE(s.scene.ends_with("scenes/paper-random-starts.yaml")) << s.scene;
  EXPECT_NO_THROW(validate_sweep(s));
}

TEST(Sweep, SequenceValuesBecomeFlowText) {
  const SweepSpec s = parse(
      "scene: paper-corrected\n"
      "axes:\n"
      "  disturbance: {values: [['sin(t)', 'cos(t)'], [0, 0]]}\n");
  EXPECT_EQ(s.axes[0].values[0], "[\"sin(t)\", \"cos(t)\"]");
  EXPECT_EQ(s.axes[0].values[1], "[0, 0]");
  EXPECT_NO_THROW(validate_sweep(s));
}

TEST(Sweep, ErrorsNameFileLineColumnAndKey) {
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\naxes:\n  gamma: {valus: [1]}\n"),
            "s.yaml:3:11: axes.gamma.valus: unknown key; did you mean 'values'? expected one of: "
            "values, from, to, step, count, log");
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\naxes:\n  gamma: {from: 1, to: 2, step: -1}\n"),
            "s.yaml:3:33: axes.gamma.step: the step must be non-zero and go from 1 towards 2, got "
            "'-1'");
  EXPECT_EQ(sweep_error_of("scene: nowhere.yaml\naxes: {gamma: [1]}\n").substr(0, 28),
            "s.yaml:1:8: scene: no such s");
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\nrepeat: 4\n"),
            "s.yaml:2:9: repeat: repeat needs a seed key to vary (e.g. seed: generate.seed), or "
            "every repeat would be the same run");
  EXPECT_EQ(
      sweep_error_of("scene: paper-corrected\naxes: {time.dt: {from: 0, to: 1, count: 3, log: "
                     "true}}\n"),
      "s.yaml:2:17: axes.time.dt: log spacing needs from and to > 0");
  // A value the scene refuses: located at the value, with the scene's own message.
  const std::string bad = sweep_error_of("scene: paper-corrected\naxes:\n  gamma: [6, oops]\n");
  EXPECT_EQ(bad.substr(0, 43), "s.yaml:3:14: axes.gamma (gamma=oops): the s") << bad;
  EXPECT_NE(bad.find("expected a number"), std::string::npos) << bad;
  const std::string key = sweep_error_of("scene: paper-corrected\naxes:\n  gama: [6]\n");
  EXPECT_EQ(key.substr(0, 26), "s.yaml:3:10: axes.gama (ga") << key;
}

// `gamma` and `parameters.gamma` (or `dt` and `time.dt`) set one value: given twice, the sweep
// made runs that differ only in their labels. An error names both keys and their lines.
TEST(Sweep, AliasKeysAreOneKey) {
  EXPECT_EQ(
      sweep_error_of("scene: paper-corrected\naxes:\n  gamma: [3, 6]\n  parameters.gamma: [9, "
                     "12]\n"),
      "s.yaml:4:3: axes.parameters.gamma: the same key as axes.gamma (line 3) (both set "
      "parameters.gamma); give it once");
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\nset: {time.dt: 1.0e-3}\naxes:\n  dt: [1.0e-3, "
                           "5.0e-4]\n"),
            "s.yaml:4:3: axes.dt: the same key as set.time.dt (line 2) (both set time.dt); give "
            "it once");
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\naxes:\n  gamma: [3, 6]\n  gamma: [9]\n"),
            "s.yaml:4:3: axes.gamma: the same key as axes.gamma (line 3); give it once");
  EXPECT_EQ(sweep_error_of("scene: paper-corrected\naxes: {parameters.gamma: [3, 6]}\nrepeat: 2\n"
                           "seed: gamma\n"),
            "s.yaml:4:7: seed: 'gamma' is also axes.parameters.gamma (line 2) (both set "
            "parameters.gamma)");
  // Distinct keys are fine.
  EXPECT_EQ(parse("scene: paper-corrected\naxes: {gamma: [3, 6], time.dt: [1.0e-3]}\n").run_count(),
            2);
}

}  // namespace
}  // namespace ptnsb
