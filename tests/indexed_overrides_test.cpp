// --set into sequences: followers[2].radius, followers[*].radius, and the errors of an index the
// scene does not have (they said "followers[0]: unknown key" and "cannot set a key inside a
// sequence").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ptnsb/scene/scene.hpp"

namespace ptnsb {
namespace {

const char* const kScene = R"(name: indexed
time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [1, 0], radius: 0.1}
  - {name: b, start: [1, 1], offset: [-1, 0]}
  - {name: c, start: [2, 2], offset: [0, 1]}
graph:
  edges: [[L, a], [a, b], [b, c, 2]]
obstacles:
  - {type: circle, center: [5, 5], radius: 0.5}
)";

Model load(std::vector<Override> overrides) {
  return load_scene_text(kScene, "indexed.yaml", overrides);
}

SceneError override_error_of(std::vector<Override> overrides) {
  try {
    load(overrides);
  } catch (const SceneError& e) {
    return e;
  }
  return SceneError("no error", 0, 0, "", "");
}

TEST(IndexedOverrides, AnIndexSetsOneItem) {
  const Model plain = load({});
  const Model m = load({{"followers[2].radius", "0.2"}});
  EXPECT_EQ(m.followers[2].radius, 0.2);
  EXPECT_EQ(m.followers[0].radius, plain.followers[0].radius);
  EXPECT_EQ(m.followers[1].radius, plain.followers[1].radius);
  // Nested indices, a whole item merged key by key, and other sequences of the scene.
  EXPECT_EQ(load({{"followers[0].offset[1]", "3"}}).followers[0].offset, Vec2(1, 3));
  const Model merged = load({{"followers[1]", "{radius: 0.15}"}});
  EXPECT_EQ(merged.followers[1].radius, 0.15);
  EXPECT_EQ(merged.followers[1].name, "b");
  EXPECT_EQ(load({{"obstacles[0].radius", "0.7"}}).obstacles[0].radius, 0.7);
  EXPECT_EQ(load({{"graph.edges[2]", "[b, c, 5]"}}).graph.in_weight(2), 5);  // b -> c
}

TEST(IndexedOverrides, AStarSetsEveryItem) {
  const Model m = load({{"followers[*].radius", "0.2"}});
  for (const Follower& f : m.followers) EXPECT_EQ(f.radius, 0.2) << f.name;
  // Every item gets a copy of its own: a later override of one leaves the others.
  const Model two = load({{"followers[*]", "{radius: 0.2}"}, {"followers[1].radius", "0.05"}});
  EXPECT_EQ(two.followers[0].radius, 0.2);
  EXPECT_EQ(two.followers[1].radius, 0.05);
  EXPECT_EQ(two.followers[2].radius, 0.2);
  const Model offsets = load({{"followers[*].offset[*]", "2"}});
  for (const Follower& f : offsets.followers) EXPECT_EQ(f.offset, Vec2(2, 2)) << f.name;
}

TEST(IndexedOverrides, AWrongValueNamesTheItemAndTheOverride) {
  const SceneError e = override_error_of({{"followers[*].radius", "-1"}});
  EXPECT_STREQ(e.what(),
               "--set followers[*].radius=-1: followers[0].radius: expected a number > 0, got "
               "'-1'");
}

TEST(IndexedOverrides, AnIndexTheSceneDoesNotHaveIsAKeyError) {
  SceneError e = override_error_of({{"followers[3].radius", "0.2"}});
  EXPECT_STREQ(e.what(),
               "--set followers[3].radius=0.2: followers[3]: index beyond the sequence: "
               "followers has 3 item(s), followers[0] to followers[2]");
  EXPECT_EQ(e.kind(), SceneError::Kind::key);
  e = override_error_of({{"folowers[0].radius", "0.2"}});
  EXPECT_STREQ(e.what(),
               "--set folowers[0].radius=0.2: folowers: is not in the scene, so it has no items "
               "to index; did you mean 'followers'?");
  EXPECT_EQ(e.kind(), SceneError::Kind::key);
  e = override_error_of({{"parameters[0]", "1"}});
  EXPECT_STREQ(e.what(),
               "--set parameters[0]=1: parameters: is a mapping, not a sequence to index");
  // The dotted spelling of an index says how to write it.
  e = override_error_of({{"followers.0.radius", "0.2"}});
  EXPECT_STREQ(e.what(),
               "--set followers.0.radius=0.2: followers: cannot set a key inside a sequence; "
               "index it as followers[N] (from 0) or followers[*] (every item)");
  for (const char* bad : {"followers[x].radius", "followers[].radius", "followers[1",
                          "followers[1]x.radius", "[0].radius"}) {
    e = override_error_of({{bad, "0.2"}});
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << bad << ": " << e.what();
    EXPECT_EQ(e.path(), bad);
  }
}

TEST(IndexedOverrides, GeneratedFollowersSayWhereToSetThem) {
  const SceneError e = [] {
    try {
      load_scene("swarm-1k", std::vector<Override>{{"followers[0].radius", "0.2"}});
    } catch (const SceneError& error) {
      return error;
    }
    return SceneError("no error", 0, 0, "", "");
  }();
  EXPECT_NE(std::string(e.what()).find("(the followers are generated: set generate.followers "
                                       "instead)"),
            std::string::npos)
      << e.what();
}

TEST(IndexedOverrides, CanonicalKeysKeepTheirIndices) {
  EXPECT_EQ(canonical_override_key({"followers[2].radius", "1"}), "followers[2].radius");
  EXPECT_EQ(canonical_override_key({"followers[*].offset[1]", "1"}), "followers[*].offset[1]");
  EXPECT_EQ(canonical_override_key({"gamma", "1"}), "parameters.gamma");
}

TEST(IndexedOverrides, TheEffectiveSceneHoldsTheIndexedValue) {
  const std::vector<Override> overrides = {{"followers[1].radius", "0.15"}};
  const std::string yaml = effective_scene_yaml("paper-corrected", overrides);
  const Model again = load_scene_text(yaml, "scene.yaml");
  EXPECT_EQ(again.followers[1].radius, 0.15);
  EXPECT_EQ(again.followers[0].radius, load_scene("paper-corrected").followers[0].radius);
}

}  // namespace
}  // namespace ptnsb
