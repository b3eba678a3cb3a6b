// The plug-in API on a user's own world: the README example, and definition checks.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/plant/contact_listener.hpp"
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
  def.params.boundary_layer = 0;  // would make sign() 0/0 in boundary_layer mode
  try {
    FormationPlugin bad(def);
    FAIL() << "a zero boundary layer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FormationDef.params.boundary_layer"), std::string::npos)
        << e.what();
  }
  def.params.boundary_layer = 0.01;
  def.params.gamma = std::nan("");
  EXPECT_THROW(FormationPlugin{def}, std::invalid_argument);
  def.params.gamma = 6;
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

namespace ptnsb {
namespace {

b2Body* circle_body(b2World& world, float x, float y) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(x, y);
  b2Body* body = world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = 0.1f;
  body->CreateFixture(&circle, 1.0f);
  return body;
}

TEST(Plugin, LeavesTheUsersBodyDataAloneAndContactsAreStillAttributed) {
  b2World world(b2Vec2(0, 0));
  b2Body* a = circle_body(world, -0.5f, 0);
  b2Body* b = circle_body(world, 0.5f, 0);
  b2Body* wall = circle_body(world, 5, 5);  // the user's own body, not a follower
  int user_a = 0, user_b = 0;
  a->GetUserData().pointer = reinterpret_cast<uintptr_t>(&user_a);
  b->GetUserData().pointer = reinterpret_cast<uintptr_t>(&user_b);
  FormationDef def;
  def.bodies = {a, b};
  def.offsets = {{0, 0}, {0.05, 0}};  // overlapping targets: with (6) off they must collide
  def.edges = {{kLeader, 0}, {kLeader, 1}};
  def.params.avoidance = false;
  def.dt = 1e-3;
  FormationPlugin plugin(def);
  ContactListener listener(def.bodies);
  world.SetContactListener(&listener);
  for (int k = 0; k < 2000; ++k) {
    plugin.before_step(Vec2(0, 0));
    world.Step(static_cast<float>(def.dt), 8, 3);
    plugin.after_step();
  }
  EXPECT_EQ(a->GetUserData().pointer, reinterpret_cast<uintptr_t>(&user_a));
  EXPECT_EQ(b->GetUserData().pointer, reinterpret_cast<uintptr_t>(&user_b));
  EXPECT_EQ(wall->GetUserData().pointer, 0u);
  ASSERT_FALSE(listener.events().empty());
  for (const ContactEvent& e : listener.events()) {
    EXPECT_EQ(e.a, 0);
    EXPECT_EQ(e.b, 1);
  }
}

// A pillar between a follower and its target, given to the plug-in: created in the user's world
// as a static body, avoided by (6) and the safety layer, and its contacts attributed through
// obstacle_fixtures(). With avoidance and the layer off the follower runs into it.
struct PillarRun {
  int obstacle_contacts = 0;
  double min_clearance = 1e300;  // follower surface to pillar surface
  double final_error = 0;
  int world_bodies = 0;
};
PillarRun pillar_run(bool avoid, bool create_bodies = true) {
  b2World world(b2Vec2(0, 0));
  b2Body* a = circle_body(world, -2, 0.05f);
  FormationDef def;
  def.bodies = {a};
  def.offsets = {{0, 0}};
  def.edges = {{kLeader, 0}};
  def.obstacles = {Obstacle::circle({0, 0}, 0.3)};
  def.create_obstacle_bodies = create_bodies;
  def.params.avoidance = avoid;
  def.params.safety = avoid;
  def.params.wayfinding = avoid;  // off too, or (7) itself steers round the pillar
  def.params.max_speed = 2;
  def.dt = 1e-3;
  def.leader_start = {2, 0};
  FormationPlugin plugin(def);
  ContactListener listener(def.bodies, plugin.obstacle_fixtures());
  world.SetContactListener(&listener);
  PillarRun r;
  for (int k = 0; k < 8000; ++k) {
    plugin.before_step(Vec2(2, 0));
    world.Step(static_cast<float>(def.dt), 8, 3);
    plugin.after_step();
    const b2Vec2 p = a->GetPosition();
    r.min_clearance = std::min(r.min_clearance, std::hypot(p.x, p.y) - 0.3 - 0.1);
  }
  for (const ContactEvent& e : listener.events()) r.obstacle_contacts += e.with_obstacle();
  const b2Vec2 p = a->GetPosition();
  r.final_error = std::hypot(p.x - 2, p.y);
  r.world_bodies = world.GetBodyCount();
  return r;
}

TEST(Plugin, AvoidsItsObstaclesAndCreatesThemInTheWorld) {
  const PillarRun avoided = pillar_run(true);
  EXPECT_EQ(avoided.obstacle_contacts, 0);
  EXPECT_GT(avoided.min_clearance, 0);
  EXPECT_LT(avoided.final_error, 0.05);  // round the pillar to the target
  EXPECT_EQ(avoided.world_bodies, 2);    // the follower and the obstacles' static body
  const PillarRun hit = pillar_run(false);
  EXPECT_GT(hit.obstacle_contacts, 0);
  EXPECT_LT(hit.min_clearance, 1e-2);
  EXPECT_EQ(pillar_run(true, false).world_bodies, 1);  // the world's owner has its own
}

TEST(Plugin, ChecksItsObstaclesLikeAScene) {
  b2World world(b2Vec2(0, 0));
  auto error_of = [&](std::vector<Obstacle> obstacles) -> std::string {
    FormationDef def;
    def.bodies = {circle_body(world, 0, 0)};
    def.offsets = {{0, 0}};
    def.edges = {{kLeader, 0}};
    def.obstacles = std::move(obstacles);
    try {
      FormationPlugin plugin(def);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  // A body inside an obstacle: both named.
  const std::string inside =
      error_of({Obstacle::circle({3, 0}, 0.5), Obstacle::circle({0.2, 0}, 0.5)});
  EXPECT_NE(inside.find("FormationDef.bodies[0].start"), std::string::npos) << inside;
  EXPECT_NE(inside.find("starts inside obstacles[1]"), std::string::npos) << inside;
  // A degenerate obstacle: the field named.
  const std::string degenerate = error_of({Obstacle::circle({3, 0}, 0)});
  EXPECT_EQ(degenerate.rfind("FormationDef.obstacles[0]", 0), 0u) << degenerate;
}

TEST(Controller, ANonFinitePositionLeavesTheOtherCommandsFinite) {
  b2World world(b2Vec2(0, 0));
  FormationDef def;
  def.bodies = {circle_body(world, 0, 0), circle_body(world, 1, 0), circle_body(world, 0, 1)};
  def.offsets = {{0, 0}, {1, 0}, {0, 1}};
  def.edges = {{kLeader, 0}, {0, 1}, {1, 2}};
  FormationPlugin plugin(def);
  State state = plugin.state();
  state.position[1] = Vec2(std::nan(""), 0);
  ControllerWorkspace workspace;
  std::vector<FollowerCommand> commands(3);
  compute_commands(plugin.model(), state, workspace, commands);  // ASan: no out-of-bounds read
  EXPECT_TRUE(commands[0].input.allFinite());
  EXPECT_TRUE(commands[2].input.allFinite());
  EXPECT_EQ(commands[1].nearest, -1);
}

}  // namespace
}  // namespace ptnsb

namespace ptnsb {
namespace {

TEST(Plugin, ItsModelPassesTheCheckAndItsStepsMustBeBracketed) {
  b2World world(b2Vec2(0, 0));
  FormationDef def;
  def.bodies = {circle_body(world, 0, 0), circle_body(world, 1, 0)};
  def.offsets = {{0, 0}, {1, 0}};
  def.edges = {{kLeader, 0}, {0, 1}};
  FormationPlugin plugin(def);
  // A plug-in model went through compile(): formulas are set, so the check can sample them.
  const std::vector<Finding> findings = check_model(plugin.model());
  for (const Finding& f : findings) EXPECT_NE(f.severity, Severity::error) << f.message;
  EXPECT_THROW(plugin.after_step(), std::logic_error);
  plugin.before_step(Vec2(0, 0));
  EXPECT_THROW(plugin.before_step(Vec2(0, 0)), std::logic_error);
  world.Step(static_cast<float>(def.dt), 8, 3);
  plugin.after_step();
  EXPECT_EQ(plugin.state().step, 1);
  const b2Vec2 p = def.bodies[0]->GetPosition();
  EXPECT_EQ(plugin.state().position[0], Vec2(p.x, p.y));  // read back right after the step
}

}  // namespace
}  // namespace ptnsb
