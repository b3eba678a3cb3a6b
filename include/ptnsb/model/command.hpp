#pragma once
/// The controller's output for one follower, as every monitor (recorders, checks, renderer) sees
/// it.
#include <cstdint>
#include <memory>
#include <vector>

#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// A follower's planned way round the obstacles to its target (the way-finding layer,
/// docs/obstacles.md): immutable once made, shared between the command that made it and the
/// state that keeps it.
struct WayPlan {
  std::vector<Vec2> points;  ///< the corners after the follower's position, ending at `goal`
  Vec2 goal{0, 0};           ///< the target p_hat_i + delta_i the way was planned to
  bool reachable = true;     ///< false: no way was found (points empty); (7) is the paper's
};

/// What the way-finding did to follower i's command at one step.
enum class WayUpdate : std::uint8_t {
  none,     ///< segment to the target clear (or no plan): the state's plan is dropped
  kept,     ///< the state's plan was followed
  planned,  ///< a new plan, FollowerCommand::way_plan, replaces the state's
};

/// What the controller decides for one follower at one step.
struct FollowerCommand {
  Vec2 input{0, 0};      ///< u_i: (8), then the safety layer and the speed limit when they are on
  Vec2 avoidance{0, 0};  ///< v_io, the avoidance part of the nominal (8)
  Vec2 formation{0, 0};  ///< v_if of (7), before (8) projects it
  Vec2 next_estimate{0, 0};             ///< phat_i at t + dt, the observer (5)
  int nearest = -1;                     ///< p*_i: nearest other follower (-1 if N = 1)
  double nearest_distance = kInfinity;  ///< |p_i - p*_i|
  bool conflict = false;  ///< J_io != 0 (d <= R): sets the latch, psi switches to mu_3
  bool contact = false;   ///< the controller saw d <= r_i + r_j (Box2D's listener is the check)
  /// The nearest obstacle within R (-1: none), and the distance from p_i to its surface.
  int nearest_obstacle = -1;
  double obstacle_distance = kInfinity;
  bool obstacle_contact = false;  ///< the controller saw that surface within r_i (+ Box2D's skin)
  /// (6) was taken against the obstacle (it was nearer than the nearest follower), not a follower.
  bool avoiding_obstacle = false;

  // The safety layer and the speed limit (docs/safety.md); all false/zero when they are off.
  bool safety_changed = false;     ///< the layer moved the nominal command
  bool safety_infeasible = false;  ///< no command met every constraint: the least-violating one
  double safety_violation = 0;     ///< its largest violation (m/s), 0 when feasible
  bool saturated = false;          ///< the speed limit scaled the command
  bool deadlock_event = false;     ///< a deadlock was detected at this step

  // The way-finding layer (parameters.wayfinding, docs/obstacles.md).
  WayUpdate way_update = WayUpdate::none;
  std::shared_ptr<const WayPlan> way_plan;  ///< the new plan (way_update == planned)
  int way_next = 0;                         ///< the plan's point (7) steered towards (or -1)
  bool way_steered = false;      ///< (7) steered towards way_plan's point, not the target
  bool way_unreachable = false;  ///< the segment to the target is blocked and no way was found
};

}  // namespace ptnsb
