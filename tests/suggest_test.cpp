// "Did you mean": base/suggest.hpp's edit distance and closest name, and the errors that use them
// (an unknown key in a file, in a --set override, an unknown scene name).
#include "ptnsb/base/suggest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/scene/scene.hpp"

namespace ptnsb {
namespace {

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("gamma", "gamma"), 0u);
  EXPECT_EQ(edit_distance("gama", "gamma"), 1u);    // insertion
  EXPECT_EQ(edit_distance("gammma", "gamma"), 1u);  // deletion
  EXPECT_EQ(edit_distance("gamna", "gamma"), 1u);   // substitution
  EXPECT_EQ(edit_distance("gmama", "gamma"), 1u);   // adjacent swap
  EXPECT_EQ(edit_distance("dorway", "doorway"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // OSA: no edit of a swapped pair
}

TEST(Suggest, ClosestNameIsASlipNotAnyName) {
  const std::vector<std::string_view> keys = {"gamma", "alpha", "R", "max_speed", "safety"};
  EXPECT_EQ(closest_name("gama", keys), "gamma");
  EXPECT_EQ(closest_name("max_sped", keys), "max_speed");
  EXPECT_EQ(closest_name("maxspeed", keys), "max_speed");
  EXPECT_EQ(closest_name("r", keys), "");  // 1 character: a 1-edit neighbour only if shorter
  EXPECT_EQ(closest_name("zeta", keys), "");
  EXPECT_EQ(closest_name("gamma", keys), "");  // itself a name: nothing to suggest
  EXPECT_EQ(closest_name("anything", {}), "");
  EXPECT_EQ(did_you_mean("saftey", keys), "did you mean 'safety'? ");
  EXPECT_EQ(did_you_mean("completely_different", keys), "");
}

std::string load_error_of(const std::string& scene, std::vector<Override> overrides) {
  try {
    load_scene(scene, overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Suggest, UnknownKeysAndScenesSuggestTheNearest) {
  EXPECT_NE(load_error_of("paper", {{"gama", "6"}})
                .find("--set gama=6: parameters.gama: unknown key; did you mean 'gamma'? "
                      "expected one of: T, h, "),
            std::string::npos);
  EXPECT_NE(
      load_error_of("paper", {{"tme.dt", "1"}}).find("tme: unknown key; did you mean 'time'?"),
      std::string::npos);
  EXPECT_NE(load_error_of("paper", {{"leader.inptu", "[\"0\", \"0\"]"}})
                .find("leader.inptu: unknown key; did you mean 'input'?"),
            std::string::npos);
  const std::string scene = load_error_of("dorway", {});
  EXPECT_NE(scene.find("dorway: no such scene file, and not a shipped scene; did you mean "
                       "'doorway'? (shipped: aisle-grid, corridor, corridor-single-file, "),
            std::string::npos)
      << scene;
  EXPECT_NE(
      load_error_of("zzz", {}).find(
          "zzz: no such scene file, and not a shipped scene (shipped: aisle-grid, corridor, "),
      std::string::npos);
  try {
    load_scene("paper", std::vector<Override>{{"gama", "6"}});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.kind(), SceneError::Kind::key);
    EXPECT_EQ(e.path(), "parameters.gama");
  }
}

}  // namespace
}  // namespace ptnsb
