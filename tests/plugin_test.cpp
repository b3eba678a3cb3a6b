// The plug-in API on a user's own world: the README example, and definition checks.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ptnsb/plant/formation_plugin.hpp"

namespace ptnsb {
namespace {

TEST(Plugin, ReadmeShowsTheCompiledExampleVerbatim) {
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string example = read(PTNSB_SOURCE_DIR "/docs/examples/own_world.cpp");
  const std::string readme = read(PTNSB_SOURCE_DIR "/README.md");
  ASSERT_FALSE(example.empty());
  EXPECT_NE(readme.find("```cpp\n" + example + "```"), std::string::npos)
      << "README.md must contain docs/examples/own_world.cpp verbatim in a ```cpp block";
}

TEST(Plugin, RejectsADefinitionWithMissingPieces) {
  b2World world(b2Vec2(0, 0));
  b2BodyDef body;
  body.type = b2_dynamicBody;
  b2Body* b = world.CreateBody(&body);
  FormationDef def;
  def.bodies = {b};
  def.offsets = {{0, 0}};
  try {
    FormationPlugin plugin(def);
    FAIL() << "a body without a circle fixture was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b2CircleShape"), std::string::npos) << e.what();
  }
  b2CircleShape circle;
  circle.m_radius = 0.1f;
  b->CreateFixture(&circle, 1.0f);
  def.offsets = {};
  EXPECT_THROW(FormationPlugin{def}, std::invalid_argument);
  def.offsets = {{0, 0}};
  def.edges = {{0, 0}};
  EXPECT_THROW(FormationPlugin{def}, std::invalid_argument);
  def.edges = {{kLeader, 0}};
  FormationPlugin plugin(def);
  EXPECT_EQ(plugin.model().followers[0].radius, 0.1f);
}

TEST(Plugin, SetsTheBodyVelocityToTheCommand) {
  b2World world(b2Vec2(0, 0));
  b2BodyDef body;
  body.type = b2_dynamicBody;
  body.position.Set(2, 0);
  b2Body* b = world.CreateBody(&body);
  b2CircleShape circle;
  circle.m_radius = 0.1f;
  b->CreateFixture(&circle, 1.0f);
  FormationDef def;
  def.bodies = {b};
  def.offsets = {{0, 0}};
  def.edges = {{kLeader, 0}};
  FormationPlugin plugin(def);
  const auto commands = plugin.before_step(Vec2(0, 0), std::vector<Vec2>{Vec2(0.5, 0)});
  EXPECT_LT(commands[0].input.x(), 0);  // towards the target at the origin
  EXPECT_NEAR(b->GetLinearVelocity().x, commands[0].input.x() + 0.5, 1e-5);
}

}  // namespace
}  // namespace ptnsb
