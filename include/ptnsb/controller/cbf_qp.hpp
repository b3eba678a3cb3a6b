#pragma once
/// The CBF-QP baseline in the Robotarium's style: the safety barrier certificates of Wang, Ames and
/// Egerstedt, "Safety barrier certificates for collisions-free multirobot systems" (IEEE T-RO
/// 33(3), 2017), for single integrators p_i' = u_i as the Robotarium's
/// create_single_integrator_barrier_certificate states them. With D_ij = r_i + r_j + margin,
///
///   h_ij = |p_i - p_j|^2 - D_ij^2,      dh_ij/dt = 2 (p_i - p_j)^T (u_i - u_j),
///   the condition  -2 (p_i - p_j)^T (u_i - u_j) <= gamma h_ij^3   (dh/dt >= -gamma h^3),
///
/// and for a static obstacle at surface distance d_io with outward normal n_io (the obstacle's
/// closest point as a body of radius 0 that does not move, so follower i takes it all),
///
///   h_io = d_io^2 - D_io^2,  D_io = r_i (+ Box2D's skin) + margin,  -2 d_io n_io^T u_i <= gamma
///   h_io^3.
///
/// One central QP over every follower: min sum_i |u_i - u_nom,i|^2 subject to every condition of a
/// pair or obstacle within range and the speed disks |u_i| <= S, solved by solve_qp().
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "ptnsb/controller/baseline.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/controller/sparse_qp.hpp"

namespace ptnsb {

/// The centre distance beyond which gamma h^3 >= 2 d `movers` S: the condition then holds for
/// every u in the speed disks (movers = 2 for a pair, 1 for an obstacle), so it is left out.
/// D is the pair's (or obstacle's) D; the answer grows with D.
double cbf_range(double gamma, double D, double speed_bound, int movers);

/// The QP of one snapshot, with what each row stands for.
struct CbfProgram {
  QpProblem qp;
  std::vector<int> followers;  ///< follower of each variable pair (u_x, u_y), in order
  struct Row {
    int i = -1, j = -1;  ///< a pair (j >= 0) or follower i against obstacle `obstacle`
    int obstacle = -1;
  };
  /// A key per row of qp.A (the barrier rows, then the disk rows): the same pair, obstacle or
  /// follower has the same key at every step.
  std::vector<std::uint64_t> keys;
  std::vector<Row> rows;  ///< one per barrier row of qp.A (the disk rows come after them)
};

/// The program for `nominal` (one per follower): only followers with a pair or obstacle within
/// range take part (the others keep their nominal command, which is already in the disk).
CbfProgram cbf_program(const Model& model, const State& state, const NeighbourGrid& grid,
                       std::span<const Vec2> nominal, double speed_bound);

/// What the CBF-QP carries between steps: its last solution, the solver's warm start (the next
/// answer is the same QP's, to the solver's tolerance, only found in fewer iterations).
struct CbfWarmStart {
  std::vector<Vec2> cbf_input;                              ///< u_i of the last QP, per follower
  std::vector<std::pair<std::uint64_t, double>> cbf_duals;  ///< by row key (cbf_qp.cpp), sorted
  double cbf_rho = 0;                                       ///< the solver's last penalty (0: none)
};

/// Every follower's CBF-QP command from one snapshot: the nominal u_nom,i = preferred_velocity(),
/// then the QP. FollowerCommand: input the QP's u_i, formation the nominal, avoidance their
/// difference, safety_changed when they differ (by more than 1e-9 S), safety_infeasible when the
/// solver did not converge (the last iterate is applied), safety_violation its largest barrier
/// row violation; the observations as observe_for_baseline(). With `warm`, the solver starts from
/// its last solution (rows matched by pair or obstacle) and leaves this one there.
void cbf_commands(const Model& model, const State& state, const Vec2& leader_input,
                  ControllerWorkspace& workspace, std::span<FollowerCommand> out,
                  CbfWarmStart* warm = nullptr);

/// The CBF-QP as a law of the Stepper (make_controller() for `controller: cbf`): cbf_commands()
/// with u_L = state.leader_input, warm-started from its own last step. Its commands are final
/// velocities (the QP's conditions in the speed disks).
class CbfQpController final : public NominalController {
 public:
  Output output() const override { return Output::final_velocity; }
  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override;
  /// The last step's solution and duals (empty before the first step).
  const CbfWarmStart& warm_start() const { return warm_; }

 private:
  CbfWarmStart warm_;
};

}  // namespace ptnsb
