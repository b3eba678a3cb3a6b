#pragma once
/// The way-finding layer of the formation behaviour (7) (docs/obstacles.md, "Way-finding"): where
/// the segment from follower i to its target p_hat_i + delta_i is blocked by the obstacles inflated
/// by its clearance, (7) steers towards the next corner of a shortest way instead.
#include "ptnsb/geometry/way_planner.hpp"
#include "ptnsb/model/command.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

/// How close follower i's centre may come to an obstacle's surface on a planned way: its contact
/// distance (r_i, plus Box2D's skin on segments and polygons) plus the safety margin, the distance
/// the safety layer keeps.
Clearance way_clearance(const Model& model, int i);

/// What the planner searches with for follower i: its clearance, grid points half of it apart.
WayPlannerDef way_planner_def(const Model& model, int i);

/// What (7) steers by.
struct WaySteer {
  bool steered = false;  ///< false: (7) is the paper's (segment clear, or no way found)
  /// The error (7) uses in place of f~_if: towards the way's next visible corner, as long as the
  /// rest of the way to the target.
  Vec2 error{0, 0};
};

/// Follower i at `p` (the own position (7) reads) with target `target`: the blocked-segment test
/// and, when blocked, the way to follow, from the plan in state.way_plan (kept while the target
/// stays within R of the goal it was planned to and a corner of it is in sight) or a new one.
/// Records what it did in cmd (way_update, way_plan, way_next, way_steered, way_unreachable).
/// Reads only the model and the snapshot.
WaySteer steer_way(const Model& model, const State& state, int i, const Vec2& p, const Vec2& target,
                   FollowerCommand& cmd);

/// The second phase: the plans and points of the commands into the state.
void commit_ways(std::span<const FollowerCommand> commands, State& state);

}  // namespace ptnsb
