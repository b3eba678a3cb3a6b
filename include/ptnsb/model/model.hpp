#pragma once
/// The immutable model of a run, as MuJoCo's mjModel: compiled once from a scene, then read-only.
#include <string>
#include <vector>

#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/model/expression.hpp"
#include "ptnsb/model/graph.hpp"
#include "ptnsb/model/parameters.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// One follower: a circular rigid body of radius r_i with its formation offset delta_i.
struct Follower {
  std::string name;             ///< as written in the scene ("1", "2", ... by default)
  Vec2 start{0, 0};             ///< p_i(t0)
  Vec2 offset{0, 0};            ///< delta_i: desired position relative to the leader
  Vec2 initial_estimate{0, 0};  ///< phat_i(t0), not given by the paper: default 0
  double radius = 0.1;          ///< r_i
  /// w_i(t) of (1); empty pointers mean the scene-wide disturbance.
  VectorExpression disturbance;
};

/// The surface distance at which a follower of radius r touches `obstacle` in the plant: r, plus
/// Box2D's skin for segments and polygons (kPolygonSkin).
inline double obstacle_contact_distance(ObstacleShape shape, double r) {
  return r + (shape == ObstacleShape::circle ? 0.0 : kPolygonSkin);
}
inline double obstacle_contact_distance(const Obstacle& obstacle, double r) {
  return obstacle_contact_distance(obstacle.shape, r);
}

/// Everything that does not change during a run. Controllers, plants and recorders take it by
/// const reference; the mutable part lives in State.
struct Model {
  std::string name;    ///< scene name
  std::string source;  ///< file the scene came from ("<embedded:...>" for built-ins)
  Parameters params;
  std::vector<Follower> followers;
  Graph graph;
  Vec2 leader_start{0, 0};        ///< p_L(t0)
  VectorExpression leader_input;  ///< u_L(t) of (2)
  VectorExpression disturbance;   ///< w_i(t) of (1) for followers without their own
  double dt = 1e-3;               ///< sampling period: controller and Box2D step
  double duration = 6.0;          ///< simulated time after t0
  /// Static convex obstacles (docs/obstacles.md); polygons counter-clockwise.
  std::vector<Obstacle> obstacles;
  /// The grid over `obstacles`, built once by compile() (validate() checks it matches).
  ObstacleIndex obstacle_index;

  int follower_count() const { return static_cast<int>(followers.size()); }
  /// Number of steps of a full run: round(duration / dt).
  long step_count() const;
  /// Time of step k: t0 + k dt (no accumulated round-off).
  double time_at(long step) const { return params.t0 + static_cast<double>(step) * dt; }
  /// Largest r_i.
  double max_radius() const;
  /// The formulas of w_i: follower i's own, else the scene-wide ones.
  const VectorExpression& disturbance_of(int i) const {
    return followers[i].disturbance.x ? followers[i].disturbance : disturbance;
  }
  /// True if w_i differs between followers (own formulas, or scene-wide ones that use i), so it
  /// must be evaluated per follower.
  bool disturbance_per_follower() const;
  bool has_obstacles() const { return !obstacles.empty(); }
};

}  // namespace ptnsb
