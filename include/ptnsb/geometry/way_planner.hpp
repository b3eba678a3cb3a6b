#pragma once
/// Shortest ways among the static obstacles for a disc: the blocked-segment test and an any-angle
/// search (Theta*) on an implicit grid of the free space of the obstacles inflated by the disc's
/// clearance (docs/obstacles.md, "Way-finding").
#include <cstddef>
#include <span>
#include <vector>

#include "ptnsb/geometry/obstacle.hpp"

namespace ptnsb {

/// The inflation of the obstacles for one disc: how close its centre may come to a circle's
/// surface, and to a segment's or polygon's (Box2D's skin makes the two differ).
struct Clearance {
  double circle = 0;
  double polygon = 0;  ///< segments and polygons
  double of(ObstacleShape shape) const { return shape == ObstacleShape::circle ? circle : polygon; }
  double max() const { return circle > polygon ? circle : polygon; }
};

/// The distance from the segment a-b to the obstacle's surface (0 if they meet or the segment
/// enters it).
double segment_obstacle_distance(const Obstacle& obstacle, const Vec2& a, const Vec2& b);

/// True if the segment a-b comes closer to an obstacle than its clearance, and closer than a
/// itself is (a point already within the clearance may still move away or along the surface).
/// Walks the segment in pieces of `piece` metres through the index: only obstacles near the
/// segment are measured.
/// `work`, if given, is increased by the index queries made plus the obstacles measured.
bool way_blocked(std::span<const Obstacle> obstacles, const ObstacleIndex& index,
                 const Clearance& clearance, const Vec2& a, const Vec2& b, double piece,
                 std::size_t* work = nullptr);

/// What plan_way() found.
struct WaySearch {
  enum class Result {
    found,         ///< `points` is the way
    unreachable,   ///< no way: the goal is cut off from the start within the searched region
    goal_blocked,  ///< the goal itself lies within the clearance of an obstacle
    budget,  ///< the search used its budget of grid points or pieces without reaching the goal
  };
  Result result = Result::unreachable;
  /// The way's corners after the start, ending at the goal (found only).
  std::vector<Vec2> points;
  double length = 0;         ///< the way's length from the start (found only)
  std::size_t expanded = 0;  ///< grid points expanded
  std::size_t visibility_work =
      0;  ///< way_blocked()'s work (its index queries plus obstacles measured)
};

/// What plan_way() searches with.
struct WayPlannerDef {
  Clearance clearance;
  double cell = 0.1;            ///< spacing of the grid points (m), anchored at the origin
  double piece = 1;             ///< way_blocked()'s piece length
  std::size_t budget = 200000;  ///< most grid points expanded
  /// Most work of the search's visibility tests (way_blocked()'s index queries plus obstacles
  /// measured): with a small piece in a large region one test costs up to 1e5 queries, so the grid
  /// points alone do not bound the search's time (about 6 ns a unit among pillars).
  std::size_t visibility_budget = 20'000'000;
};

/// The shortest way from `start` to `goal` among grid points free of the inflated obstacles,
/// any-angle (Theta*: a point's parent is its parent's parent whenever that segment is clear), so
/// that in the open it is the straight segment and round a corner it runs along the inflated
/// boundary's tangents. Searched within the obstacles' bounding box grown by the clearance and
/// two cells, together with the start and goal (beyond it everything is free). Deterministic: ties
/// go to the grid point created first.
WaySearch plan_way(std::span<const Obstacle> obstacles, const ObstacleIndex& index,
                   const Box& obstacles_box, const WayPlannerDef& def, const Vec2& start,
                   const Vec2& goal);

/// The bounding box of all `obstacles` (a zero box at the origin if none).
Box obstacles_bounding_box(std::span<const Obstacle> obstacles);

}  // namespace ptnsb
