// Scene files: the shipped scenes, overrides, and errors that point at the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace ptnsb {
namespace {

TEST(Scenes, PaperScenesDifferOnlyInGammaAndTheSignDiscretization) {
  const Model paper = testing::scene("paper");
  const Model corrected = testing::scene("paper-corrected");
  EXPECT_EQ(paper.params.gamma, 3);
  EXPECT_EQ(corrected.params.gamma, 6);
  EXPECT_EQ(paper.params.sign_mode, SignMode::sign);
  EXPECT_EQ(corrected.params.sign_mode, SignMode::implicit);
  for (const Model* m : {&paper, &corrected}) {
    const Parameters& p = m->params;
    EXPECT_EQ(m->follower_count(), 4);
    EXPECT_EQ(p.alpha, 13);
    EXPECT_EQ(p.c, 1.3);
    EXPECT_EQ(p.T, 1);
    EXPECT_EQ(p.c_io, 1.8);
    EXPECT_EQ(p.k_io, 2.5);
    EXPECT_EQ(p.R, 0.5);
    EXPECT_EQ(p.k_w, 2);
    EXPECT_EQ(p.c_if, 4.2);
    EXPECT_EQ(p.k_if, 3);
    EXPECT_EQ(m->followers[0].start, Vec2(0.5, 0.3));
    EXPECT_EQ(m->followers[3].offset, Vec2(0, 1));
    EXPECT_EQ(m->followers[2].radius, 0.1);
    EXPECT_NEAR((*m->leader_input.y)(1.5), 5 * std::cos(M_PI * 1.5 / 3), 1e-12);
    EXPECT_NEAR((*m->disturbance.x)(0.7), std::sin(0.7), 1e-12);
  }
}

// Only `paper`, the paper's values as printed, keeps the explicit sign(), whose inputs flip at
// every step (docs/implementation.md, "sign() modes"); every other shipped scene is legible.
TEST(Scenes, OnlyThePaperAsPrintedUsesTheChatteringSign) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::scenes_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    const std::string name = entry.path().stem().string();
    const Model model = load_scene_file(entry.path().string());
    EXPECT_EQ(model.params.sign_mode == SignMode::sign, name == "paper") << name;
  }
  EXPECT_GE(scenes, 12);
}

TEST(Scenes, BuiltInScenesAreTheFilesInScenes) {
  for (const EmbeddedScene& s : embedded_scenes()) {
    std::ifstream in(testing::scenes_dir() + "/" + std::string(s.file));
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), s.yaml) << s.name;
  }
  EXPECT_EQ(load_scene("paper-corrected").params.gamma, 6);
}

TEST(Scenes, OverridesAreCheckedLikeTheFile) {
  EXPECT_EQ(testing::scene("paper", {{"gamma", "6"}}).params.gamma, 6);
  EXPECT_EQ(testing::scene("paper", {{"dt", "5e-4"}}).dt, 5e-4);
  EXPECT_EQ(testing::scene("paper", {{"parameters.sign_mode", "implicit"}}).params.sign_mode,
            SignMode::implicit);
  EXPECT_THROW(testing::scene("paper", {{"gamma", "fast"}}), SceneError);
  EXPECT_THROW(testing::scene("paper", {{"gamm", "6"}}), SceneError);
  EXPECT_THROW(parse_override("gamma"), SceneError);
}

const char* const kMinimal = R"(time: {dt: 0.01, duration: 1}
leader: {input: ["0", "0"]}
followers:
  - {start: [0, 0], offset: [1, 0]}
  - {start: [1, 1], offset: [-1, 0]}
graph: {type: chain}
)";

TEST(SceneErrors, NameFileLineColumnAndKeyPath) {
  EXPECT_EQ(testing::scene_error_of(kMinimal), "no error");
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("offset: [-1, 0]"), 15, "offset: [-1]");
  EXPECT_EQ(testing::scene_error_of(yaml),
            "bad.yaml:5:29: followers[1].offset: expected a sequence of 2 numbers [x, y], got a "
            "sequence");
  yaml = kMinimal;
  yaml.replace(yaml.find("dt: 0.01"), 8, "dt: -1");
  EXPECT_EQ(testing::scene_error_of(yaml),
            "bad.yaml:1:12: time.dt: expected a number > 0, got '-1'");
  yaml = std::string(kMinimal) + "colour: red\n";
  EXPECT_NE(testing::scene_error_of(yaml).find("bad.yaml:7:1: colour: unknown key"),
            std::string::npos);
  yaml = kMinimal;
  yaml.replace(yaml.find("[\"0\", \"0\"]"), 10, "[\"0\", \"sin(q)\"]");
  EXPECT_NE(testing::scene_error_of(yaml).find(
                "bad.yaml:2:28: leader.input[1]: in formula 'sin(q)': unknown name 'q'"),
            std::string::npos)
      << testing::scene_error_of(yaml);
  yaml = kMinimal;
  yaml.replace(yaml.find("[1, 1]"), 6, "[0.1, 0]");
  EXPECT_NE(testing::scene_error_of(yaml).find(
                "followers[1].start: follower '2' starts overlapping follower '1'"),
            std::string::npos)
      << testing::scene_error_of(yaml);
  EXPECT_NE(testing::scene_error_of("time: [1\n").find("bad.yaml:"), std::string::npos);
}

}  // namespace
}  // namespace ptnsb
