// Attach the ptnsb controller to circle bodies in a Box2D world you already own.
#include <box2d/box2d.h>

#include <algorithm>
#include <cstdio>

#include "ptnsb/plant/formation_plugin.hpp"

int main() {
  b2World world(b2Vec2(0.0f, 0.0f));
  ptnsb::FormationDef def;
  for (float x : {-0.6f, 0.0f, 0.6f}) {  // three followers: your bodies, your fixtures
    b2BodyDef body;
    body.type = b2_dynamicBody;
    body.position.Set(x, -1.0f);
    b2Body* b = world.CreateBody(&body);
    b2CircleShape circle;
    circle.m_radius = 0.1f;
    b->CreateFixture(&circle, 1.0f);
    def.bodies.push_back(b);
  }
  def.offsets = {{1, 0}, {-1, 0}, {0, 1}};            // delta_i: a triangle around the leader
  def.edges = {{ptnsb::kLeader, 0}, {0, 1}, {1, 2}};  // leader -> 1 -> 2 -> 3
  def.params.gamma = 2;                               // >= every component of u_L below
  def.dt = 1.0 / 240;
  ptnsb::FormationPlugin plugin(def);

  ptnsb::Vec2 leader(0, 0);
  const ptnsb::Vec2 leader_velocity(1.0, 0.5);
  for (int step = 0; step < 4 * 240; ++step) {  // 4 s; the formation is due at 3 s
    plugin.before_step(leader);                 // sets the bodies' velocities
    world.Step(static_cast<float>(def.dt), 8, 3);
    plugin.after_step();  // reads the bodies back
    leader += def.dt * leader_velocity;
  }
  plugin.before_step(leader);  // the state at 4 s, with the leader
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const ptnsb::State& s = plugin.state();
    worst = std::max(worst, (s.position[i] - s.leader_position - def.offsets[i]).norm());
  }
  std::printf("formation error after 4 s: %.4f m\n", worst);
  return worst < 0.05 ? 0 : 1;
}
