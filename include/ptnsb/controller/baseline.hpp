#pragma once
/// What the baselines (ORCA, the CBF-QP; docs/baselines.md) share: their speed bound, the
/// preferred (nominal) velocity they steer towards, and the observations every verdict reads
/// (nearest follower, nearest obstacle, the zone flags), computed as for the paper's law so that
/// the run's metrics mean the same thing for every controller.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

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

/// What a baseline carries between steps: every follower's velocity over the last step
/// (u_i + w_i as the plant held it; zero at t0), ORCA's optimisation velocity; and the CBF-QP's
/// last solution, its solver's warm start (the next answer is the same QP's, to the solver's
/// tolerance, only found in fewer iterations).
struct BaselineState {
  std::vector<Vec2> velocity;
  std::vector<Vec2> cbf_input;                              ///< u_i of the last QP, per follower
  std::vector<std::pair<std::uint64_t, double>> cbf_duals;  ///< by row key (cbf_qp.cpp), sorted
  double cbf_rho = 0;                                       ///< the solver's last penalty (0: none)
};

/// Every follower's command from one snapshot by the baseline `model.params.controller` names
/// (orca or cbf): orca_commands() or cbf_commands(). `leader_input` is u_L at the state's time.
/// The CBF-QP updates `baseline`'s warm start; the velocities are the caller's to update after
/// the step. std::invalid_argument for controller: paper or spans of the wrong size.
void baseline_commands(const Model& model, const State& state, const Vec2& leader_input,
                       BaselineState& baseline, ControllerWorkspace& workspace,
                       std::span<FollowerCommand> out);

}  // namespace ptnsb
