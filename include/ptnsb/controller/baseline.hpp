#pragma once
/// What the baselines (ORCA, the CBF-QP; docs/baselines.md) share: their speed bound, the
/// preferred (nominal) velocity they steer towards, and the observations every verdict reads
/// (nearest follower, nearest obstacle, the zone flags), computed as for the paper's law so that
/// the run's metrics mean the same thing for every controller.

#include "ptnsb/controller/controller.hpp"

namespace ptnsb {

/// The speed disk |u_i| <= S of the baselines: max_speed when finite, else the most Box2D moves a
/// body in one step less the disturbance bound, 2 m / dt - k_w (what the plant integrates).
double baseline_speed_bound(const Model& model);

/// The formation velocity towards follower i's target p_L + delta_i, capped at `speed_bound`:
///   v_pref = u_L + g (p_L + delta_i - p_i),   scaled to |v_pref| = S when longer,
/// with g = c_if + k_if mu_3 sampled over the step as (7) samples it (<= 1/dt; docs/baselines.md).
/// `gain` is that g (baseline_formation_gain()). The baselines read p_L and u_L directly.
Vec2 preferred_velocity(const Model& model, const State& state, const Vec2& leader_input, int i,
                        double gain, double speed_bound);
/// g of preferred_velocity() at the state's time.
double baseline_formation_gain(const Model& model, const State& state);

/// Fills what the monitors read of a baseline's command for follower i, the same way the paper's
/// law fills it: the observer's next estimate (5), the nearest follower and its distance (the
/// grid's exact nearest()), the nearest obstacle by gap within R, `contact` / `obstacle_contact`
/// (the controller saw an overlap) and `conflict` (a follower or an obstacle within R). `grid`
/// must be built on state.position.
void observe_for_baseline(const Model& model, const State& state, const NeighbourGrid& grid,
                          double observer_unit_decay, int i, FollowerCommand& command);

}  // namespace ptnsb
