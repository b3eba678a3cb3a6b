#pragma once
/// The safety layer as a function: the sampled-data constraints between every pair of followers
/// that could touch within one step, and the program that moves each nominal command the least to
/// meet them (docs/safety.md). It is the code SafetyStage runs for its neighbours (both call
/// safety/safety_filter.hpp's core), so that a controller of one's own, in ptnsb's loop or in
/// another, can be wrapped in the same filter, with the same result bit for bit.
#include <span>
#include <vector>

#include "ptnsb/model/types.hpp"
#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {

/// What the filter needs besides the followers: the model's parameters of the same names.
struct SafetyFilterDef {
  double dt = 1e-3;      ///< the step the plant holds each command for (s), > 0
  double margin = 0.01;  ///< safety_margin: the centre distance kept is r_i + r_j + margin (m)
  /// S, the speed every command stays within (m/s); infinity means the most Box2D moves a body in
  /// one step less the disturbance, 2 m / dt - k_w, as the stage does without max_speed.
  double max_speed = kInfinity;
  double k_w = 2;    ///< the disturbance bound |w_i| <= k_w on top of every command (m/s), >= 0
  double kappa = 1;  ///< safety_gain in (0, 1]: the share of the gap a pair may close per step
};

/// The speed bound S of `def`: max_speed if finite, else max(0, 2 m / dt - k_w).
double filter_speed_bound(const SafetyFilterDef& def);
/// Two followers farther apart than this cannot come within r_i + r_j + margin in one step:
/// 2 r_max + margin + 2 dt (S + k_w) / kappa (S = `speed_bound`).
double filter_reach(const SafetyFilterDef& def, double max_radius, double speed_bound);

/// Every follower's safe command: for follower i, the velocity closest to nominal[i] within the
/// speed disk |u| <= S that meets pair_constraint() against every other follower within
/// filter_reach() (solve_safe_velocity(); feasible = false marks the least-violating one). One
/// position, radius and nominal per follower, within the pre-run check's bounds (coordinates and
/// command components finite with magnitude <= 1e6, radii in [0, 1e6]), dt > 0, margin >= 0,
/// k_w >= 0, kappa in (0, 1]: std::invalid_argument naming the argument and the follower at fault
/// otherwise ("safe_commands: positions[3] (follower 3) is (1e+308, 0): expected ..."). Static
/// obstacles and the deadlock rule are the stage's (they need the model and the stage's state).
std::vector<SafeVelocity> safe_commands(std::span<const Vec2> positions,
                                        std::span<const double> radii,
                                        std::span<const Vec2> nominal, const SafetyFilterDef& def);

}  // namespace ptnsb
