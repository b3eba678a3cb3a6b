#pragma once
/// A touching contact reported by the physics engine: the independent collision check.
#include "ptnsb/model/types.hpp"

namespace ptnsb {

struct ContactEvent {
  bool with_obstacle() const { return obstacle >= 0; }
  long step = 0;     ///< step during which the contact began
  double time = 0;   ///< t0 + step dt: the start of that step, whose positions Box2D found touching
  int a = 0, b = 0;  ///< follower indices, a < b; for an obstacle contact b = -1
  int obstacle = -1;  ///< >= 0: follower a touched Model::obstacles[obstacle]
  Vec2 point{0, 0};   ///< world contact point
};

}  // namespace ptnsb
