#include "ptnsb/safety/nearest_obstacle.hpp"

namespace ptnsb {

NearestObstacle nearest_obstacle_by_gap(const Model& model, const Vec2& p, double r,
                                        double within) {
  NearestObstacle best;
  model.obstacle_index.for_each_surface_near(
      model.obstacles, p, within, [&](int k, ObstacleShape shape, const SurfacePoint& sp) {
        if (!(sp.distance <= within)) return;
        const double contact = obstacle_contact_distance(shape, r);
        const double gap = sp.distance - contact;
        if (gap < best.gap || (gap == best.gap && k < best.index)) {
          best.index = k;
          best.surface = sp;
          best.contact_distance = contact;
          best.gap = gap;
        }
      });
  return best;
}

}  // namespace ptnsb
