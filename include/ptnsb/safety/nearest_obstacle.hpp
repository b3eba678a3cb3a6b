#pragma once
/// The obstacle nearest a follower by gap, the one query (6) and the deadlock rule's boundary
/// following both make (docs/obstacles.md).
#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// What nearest_obstacle_by_gap() found.
struct NearestObstacle {
  int index = -1;               ///< the obstacle (model.obstacles[index]); -1: none within reach
  SurfacePoint surface;         ///< p's signed distance to its surface and the normal there
  double contact_distance = 0;  ///< obstacle_contact_distance(obstacle, r)
  double gap = kInfinity;       ///< surface.distance - contact_distance
};

/// Of the model's obstacles whose surface lies within `within` of p, the one a follower of radius
/// r at p is nearest to touching: the least gap d - contact distance (a segment or polygon counts
/// Box2D's skin), ties to the lowest index. The answer does not depend on the index's order.
NearestObstacle nearest_obstacle_by_gap(const Model& model, const Vec2& p, double r, double within);

}  // namespace ptnsb
