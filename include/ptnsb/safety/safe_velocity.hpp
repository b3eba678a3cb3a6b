#pragma once
/// The sampled-data safety layer's math: per-pair velocity constraints that keep two followers
/// apart over one plant step whatever the bounded disturbance does, and the exact 2-variable
/// program that moves a nominal command the least to satisfy them (docs/safety.md).
#include <span>
#include <utility>

#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// The half-plane normal.dot(u) >= offset of velocities u; `normal` is a unit vector (the solver
/// normalises any other).
struct HalfPlane {
  Vec2 normal;
  double offset;
};

/// The pair of followers whose constraint pair_constraint() gives: follower i, the one the
/// constraint is for, and its neighbour j (the fields in pair_constraint()'s order).
struct PairConstraintDef {
  Vec2 position{0, 0};        ///< p_i
  Vec2 other_position{0, 0};  ///< p_j
  double radius = 0;          ///< r_i
  double other_radius = 0;    ///< r_j
  double margin = 0;          ///< added to r_i + r_j: D = r_i + r_j + margin
  double dt = 0;              ///< the step the velocity is held for; must be > 0
  double disturbance = 0;     ///< w_max >= 0: |w| <= w_max on top of the command
  /// The followers' indices: they only break the tie of coincident centres; index != other_index.
  int index = 0;
  int other_index = 1;
  double kappa = 1.0;  ///< the barrier's gain, clamped to [0, 1]
  /// s_i in [0, 1]: follower i's share of the pair's allowance kappa (d - D)/dt; follower j takes
  /// 1 - s_i. 0.5 is the reciprocal split; the liveness rule gives the higher-priority follower
  /// the larger share (docs/liveness.md).
  double share = 0.5;

  /// Follower j's side of the same pair (i and j swapped, the share complemented; margin, dt,
  /// w_max and kappa kept).
  PairConstraintDef mirrored() const {
    PairConstraintDef out = *this;
    std::swap(out.position, out.other_position);
    std::swap(out.radius, out.other_radius);
    std::swap(out.index, out.other_index);
    out.share = 1.0 - share;
    return out;
  }
};

/// Follower i's share of the constraint that keeps it and follower j at least
/// D = r_i + r_j + margin apart (centre distance) after one step of length dt in which the plant
/// holds the velocity u + w, |w| <= w_max. With d = |p_i - p_j| and n = (p_i - p_j)/d it is
///   n.u_i >= -s_i kappa (d - D)/dt + w_max    (s_i = def.share; 1/2: -kappa (d - D)/(2 dt)),
/// with kappa clamped to [0, 1] and replaced by 1 once d <= D (the push-out is never slowed).
/// Follower j's share, pair_constraint(def.mirrored()), is the exact mirror (normal -n, same
/// offset); when both hold, the next distance is >= D. The indices only break the tie of
/// coincident centres (d = 0): the follower with the lower index takes n = +x, the other n = -x,
/// so the two shares still push apart.
HalfPlane pair_constraint(const PairConstraintDef& def);

/// Follower i and the static convex obstacle whose constraint obstacle_constraint() gives.
struct ObstacleConstraintDef {
  double distance = 0;          ///< d: signed distance of the surface from p_i (surface_point())
  Vec2 normal{1, 0};            ///< n: unit outward normal at the closest point
  double contact_distance = 0;  ///< where follower and obstacle touch
  double margin = 0;            ///< added to it: D = contact_distance + margin
  double dt = 0;                ///< the step the velocity is held for; must be > 0
  double disturbance = 0;       ///< w_max >= 0: |w| <= w_max on top of the command
  double kappa = 1.0;           ///< the barrier's gain, clamped to [0, 1]
};

/// Follower i's constraint against a static convex obstacle:
///   n.u_i >= -kappa (d - D)/dt + w_max,
/// kappa clamped to [0, 1] and 1 once d <= D. The follower takes the whole allowance (the obstacle
/// does not move). When it holds and the plant holds u + w with |w| <= w_max for dt, the next
/// distance to the obstacle is >= D (docs/obstacles.md).
HalfPlane obstacle_constraint(const ObstacleConstraintDef& def);

/// The half-planes that bind at u: on their line to 1e-9 of the size of normal.u - offset's terms
/// (|offset| + |n_x u_x| + |n_y u_y|), or beyond it; zero normals are not counted. What
/// SafeVelocity::active counts for a feasible answer, and the safety stage for one it moved.
int count_binding(std::span<const HalfPlane> constraints, const Vec2& u);

/// What solve_safe_velocity returns.
struct SafeVelocity {
  Vec2 velocity;     ///< the command to apply, |velocity| <= max_speed
  bool changed;      ///< velocity != nominal (bitwise; false whenever the nominal was admissible)
  bool feasible;     ///< every half-plane holds at velocity (to round-off)
  double violation;  ///< max_k (offset_k - normal_k.velocity) when infeasible (> 0), else 0
  int active;        ///< half-planes that bind at velocity (count_binding() when feasible, the
                     ///< max violation to 1e-9 relative when infeasible); the speed limit is not
                     ///< counted
};

/// The velocity closest to `nominal` (min |u - nominal|^2) with normal_k.u >= offset_k for every
/// constraint and |u| <= max_speed; exact up to round-off (for answers below 1e150 times the
/// data's size) and independent of the constraints' order.
/// When no velocity satisfies them all, it returns, within the speed disk, the velocity closest
/// to `nominal` among those with the least largest violation max_k (offset_k - normal_k.u), with
/// feasible = false. max_speed = infinity means no speed limit; max_speed <= 0 (or NaN) means
/// standing still. Normals need not be exactly unit (each is normalised), but a zero normal with
/// a positive offset cannot be met: it counts in `violation` and does not steer the velocity.
/// Non-finite data give velocity 0, feasible = false and violation = infinity. Cost: O(k) to
/// accept an admissible nominal, O(k^2) worst when feasible, O(k^3) worst when not; no heap
/// allocation for k <= 16 constraints (docs/safety.md, "The solver"). The safety layer should
/// always pass a finite max_speed: without one, near-parallel shares can be met only at absurd
/// speeds, and no neighbour radius is enough.
SafeVelocity solve_safe_velocity(std::span<const HalfPlane> constraints, const Vec2& nominal,
                                 double max_speed = kInfinity);

/// Set-based null-space projection: argmin |x - v|^2 subject to n_k.x >= 0 for every normal
/// (the tangent cone of the active constraints); 0 when that cone is {0}. Zero normals are
/// ignored. The same program as solve_safe_velocity, with zero offsets.
Vec2 project_to_cone(std::span<const Vec2> normals, const Vec2& v);

/// v rotated clockwise by `angle` radians (a deadlock-breaking side step).
Vec2 rotate_right(const Vec2& v, double angle);

}  // namespace ptnsb
