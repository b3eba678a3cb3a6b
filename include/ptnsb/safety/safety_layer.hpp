#pragma once
/// The stage the closed-loop stepper runs after the nominal controller when `parameters.safety` is
/// on or `parameters.max_speed` is finite: per follower, the deadlock rule, the sampled-data safety
/// constraints against every neighbour that could reach it in one step, and the speed limit
/// (docs/safety.md). Decentralized: follower i reads only the snapshot's positions and its own
/// nominal command, so followers can be processed in any order, on any number of threads.
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/command.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

/// True when the stage changes anything: safety on, or a finite max_speed.
bool safety_stage_active(const Parameters& p);

/// The speed S every command stays within: max_speed if finite; with the safety layer on and no
/// limit, the most Box2D moves a body in one step less the disturbance, 2 m / dt - k_w (a larger
/// command is clipped by Box2D, which would void the guarantee).
double command_speed_bound(const Model& model);

/// Two followers farther apart than this cannot come within r_i + r_j + margin in one step, even
/// both at speed S against each other with the disturbance at k_w: 2 r_max + margin +
/// 2 dt (S + k_w) / kappa. The stage takes a constraint from every neighbour within it.
double safety_reach(const Model& model, double speed_bound);

/// Follower i's final command from its nominal `command` (changed in place): the deadlock rule's
/// turn while it resolves, the safety constraints (when on) against every neighbour within
/// `reach` in `grid` (built on state.position), the speed limit; and the deadlock bookkeeping
/// (FollowerCommand::next_progress_reference, next_progress_since, next_resolving_until,
/// deadlock_event). `command` is compute_commands()'s for `state`: its nearest_obstacle < 0 (no
/// obstacle within R) spares the obstacle query.
void apply_safety_stage(const Model& model, const State& state, const NeighbourGrid& grid,
                        double speed_bound, double reach, int i, FollowerCommand& command);

/// The speed limit without the safety layer, keeping avoidance's priority over formation (as NSB
/// saturation does): if |avoidance| >= S, the avoidance part alone scaled to S; otherwise the
/// formation part (total - avoidance) scaled by the largest factor in [0, 1] that keeps the
/// total within S.
Vec2 saturate_with_priority(const Vec2& avoidance, const Vec2& total, double max_speed);

}  // namespace ptnsb
