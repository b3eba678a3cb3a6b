// Box2D's step timers are ptnsb's (src/plant/box2d_timer.cpp): in a program that links the plant
// layer, libbox2d.so's own calls to b2Timer run ptnsb's definitions, so that b2World::Step's
// profile reads exactly 0. With Box2D's definitions (gettimeofday) the steps of a world of a
// thousand bodies read microseconds each.
#include <gtest/gtest.h>

#include <vector>

#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb {
namespace {

TEST(Box2DTimers, StepProfileReadsZero) {
  const Model model = load_scene("swarm-1k", {});
  Box2DPlant plant(model);
  const std::vector<Vec2> velocities(static_cast<std::size_t>(model.follower_count()),
                                     Vec2(0.5, 0.25));
  float profile = 0.0f;  // every phase's time, over every step
  for (long step = 0; step < 20; ++step) {
    plant.set_velocities(velocities);
    plant.step(model.dt, step, static_cast<double>(step) * model.dt);
    const b2Profile& p = plant.world().GetProfile();
    profile += p.step + p.collide + p.solve + p.solveInit + p.solveVelocity + p.solvePosition +
               p.broadphase + p.solveTOI;
  }
  EXPECT_EQ(profile, 0.0f) << "libbox2d.so's b2Timer calls did not bind to ptnsb's definitions";
}

}  // namespace
}  // namespace ptnsb
