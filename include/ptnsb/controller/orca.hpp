#pragma once
/// Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin and Manocha, "Reciprocal n-body
/// collision avoidance", ISRR 2009 / STAR 70, 2011), written from the paper: each follower's
/// half-planes ORCA^tau_{i|j} (its Sec. 4) and the linear program of its Sec. 5.2 (2-D,
/// incremental, in the speed disk) with the 3-D fallback of Sec. 5.3 for dense crowds.
/// Decentralized and two-phase: every follower reads the same snapshot.
#include <span>

#include "ptnsb/controller/baseline.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {

/// Neighbours each follower takes a half-plane from: the nearest this many that could reach it
/// within tau (RVO2's maxNeighbors of its examples).
inline constexpr int kOrcaMaxNeighbours = 10;

/// One neighbour as follower i sees it.
struct OrcaNeighbour {
  Vec2 relative_position{0, 0};  ///< p_j - p_i
  Vec2 relative_velocity{0, 0};  ///< v_i^opt - v_j^opt (the current velocities)
  double combined_radius = 0;    ///< D = r_i + r_j (+ margin)
};

/// The half-plane ORCA^tau_{i|j} = {v : (v - (v_i^opt + u/2)) . n >= 0} (the paper's (6) with
/// responsibility 1/2): u is the smallest change of the relative velocity that takes it to the
/// boundary of the truncated velocity obstacle VO^tau_{i|j} (the cone to the disk
/// D(p_j - p_i, D), cut by D((p_j - p_i)/tau, D/tau)), n the outward normal there. When the two
/// already overlap (|p_j - p_i| <= D) the cut-off is 1/dt instead of 1/tau: the pair is pushed
/// apart within the step. Returned as normal . v >= offset (n unit).
HalfPlane orca_half_plane(const OrcaNeighbour& neighbour, const Vec2& own_velocity, double tau,
                          double dt, double responsibility = 0.5);

/// A static obstacle whose surface is at distance d from p_i with outward unit normal n, with full
/// responsibility: n . v >= -(d - D)/tau (no contact with its supporting half-plane within tau),
/// or n . v >= (D - d)/dt once d <= D.
HalfPlane orca_obstacle_half_plane(double distance, const Vec2& normal, double contact_distance,
                                   double tau, double dt);

/// What orca_linear_program returns.
struct OrcaSolution {
  Vec2 velocity{0, 0};
  bool feasible = true;  ///< the 2-D program was feasible; else the 3-D fallback's answer
  double violation = 0;  ///< the fallback's largest violation of a neighbour's half-plane
};

/// The paper's Sec. 5.2 and 5.3: the velocity closest to `preferred` inside the disk
/// |v| <= speed_bound and every half-plane, by the incremental 2-D LP (half-planes in the given
/// order); when it is infeasible, the 3-D program min_v max_k (offset_k - normal_k . v) over the
/// disk, with the first `hard` half-planes (the obstacles') kept hard and the rest relaxed alike.
OrcaSolution orca_linear_program(std::span<const HalfPlane> half_planes, std::size_t hard,
                                 const Vec2& preferred, double speed_bound);

/// Every follower's ORCA command from one snapshot: preferred_velocity(), the half-planes of the
/// kOrcaMaxNeighbours nearest followers that could reach it within tau and of every obstacle
/// within tau at the speed bound, and orca_linear_program(). `velocity` holds every follower's
/// velocity over the last step. FollowerCommand: input the LP's velocity, formation the preferred
/// one, avoidance their difference, safety_changed when a half-plane moved it, safety_infeasible
/// and safety_violation from the fallback; the observations as observe_for_baseline().
void orca_commands(const Model& model, const State& state, const Vec2& leader_input,
                   std::span<const Vec2> velocity, ControllerWorkspace& workspace,
                   std::span<FollowerCommand> out);

/// ORCA as a law of the Stepper (make_controller() for `controller: orca`): orca_commands() with
/// u_L = state.leader_input and the optimisation velocities state.velocity, the velocities the
/// plant held over the last step. Its commands are final velocities (its half-planes in the speed
/// disk); it keeps no state of its own.
class OrcaController final : public NominalController {
 public:
  Output output() const override { return Output::final_velocity; }
  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override;
};

}  // namespace ptnsb
