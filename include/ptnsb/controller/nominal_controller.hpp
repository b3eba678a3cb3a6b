#pragma once
/// The nominal-controller interface: a law that decides every follower's command of step k from
/// the immutable model and the snapshot State_k alone (MuJoCo's mjcb_control, a Drake
/// LeafSystem's output port). The stepper calls it in stage 2 (ptnsb/sim/stepper.hpp); what it
/// returns then goes through exactly the same stages as any other law's: the safety stage (the
/// deadlock rule, the safety layer, the speed limit) when output() is Output::nominal, or its
/// deadlock detection alone when it is Output::final_velocity; then the disturbance, the plant and
/// its contact check.
///
/// Laws shipped here: PaperController, the paper's (5)-(8) (compute_commands), and
/// ExternalCommands, the nominal velocities a caller gives (Python's sim.step(commands=U); a
/// Python controller f is a law of the module's own, PythonController); the baselines
/// OrcaController (ptnsb/controller/orca.hpp) and CbfQpController (cbf_qp.hpp), docs/baselines.md.
/// make_controller() is the one that `parameters.controller` names, every Stepper's default.
/// describe_followers() fills what every law reports besides u_i, so a new law only decides the
/// velocities.
#include <memory>
#include <span>
#include <vector>

#include "ptnsb/controller/controller.hpp"

namespace ptnsb {

class NominalController {
 public:
  virtual ~NominalController() = default;

  /// What the law's FollowerCommand::input is, and so what the stepper does with it.
  enum class Output {
    /// A nominal velocity: the safety stage follows when the model turns it on
    /// (safety_stage_active(model): `safety: true`, a finite `max_speed`, or a diff_drive
    /// robot's wheel limit).
    nominal,
    /// The final velocity: the law keeps its own constraints (ORCA's half-planes in the speed
    /// disk, a central CBF-QP over all pairs), and the safety stage does not change it, whatever
    /// `safety` and `max_speed` say. Of the stage only the deadlock detection runs
    /// (SafetyStage::detect_deadlock(), docs/baselines.md), always: it sets deadlock_event and
    /// nothing else, with "held" meaning the law's safety_changed (it moved its own preferred
    /// velocity) or conflict (a follower or obstacle within R). Box2D and its contact check
    /// still judge it. Refused with diff_drive robots that have a wheel limit (the stage keeps
    /// it).
    final_velocity,
  };
  virtual Output output() const { return Output::nominal; }

  /// Every follower's command of step state.step from (model, state): out[i].input is u_i (see
  /// output()); next_estimate, the neighbour fields and conflict are what the stage after it and
  /// the monitors read (describe_followers() fills them for a law that has no avoidance of its
  /// own). Writes nothing but `out` and `workspace` (scratch: the neighbour grid, the threads), so
  /// the result depends on neither follower order nor thread count (RVO2's two-phase step): a
  /// per-follower law reads only the snapshot, a central one (a QP over all pairs) solves all at
  /// once. `out` has model.follower_count() elements.
  virtual void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
                       std::span<FollowerCommand> out) = 0;
};

/// The paper's law (5)-(8) with the project's extensions (obstacles, `neighbours: all`):
/// compute_commands(), the default of every Stepper.
class PaperController final : public NominalController {
 public:
  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override;
};

/// The law `model.params.controller` names: PaperController (paper), OrcaController (orca) or
/// CbfQpController (cbf), fresh (a CBF-QP without a warm start). What a Stepper runs when it is
/// given no law; `model` is only read here.
std::shared_ptr<NominalController> make_controller(const Model& model);

/// What every follower's command reports besides its velocity, for a law other than the paper's:
/// next_estimate from the observer (5) (the estimates keep running under any law, so a law may
/// use them as limited information), the nearest other follower and its distance, contact
/// (d <= r_i + r_j), the nearest obstacle within R and its distance. input, avoidance and
/// formation are zero and conflict is false (the conflict latch, (7)'s gain switch, is the
/// paper's). Builds workspace.grid with cell R, as compute_commands does. Sizes as
/// compute_commands (std::invalid_argument otherwise).
void describe_followers(const Model& model, const State& state, ControllerWorkspace& workspace,
                        std::span<FollowerCommand> out);

/// Nominal velocities given from outside the loop, one per follower, held until set again:
/// compute() is describe_followers() with input = formation = the given velocity (formation is
/// what the deadlock rule's boundary following takes its speed from) and avoidance = 0 (the speed
/// limit then scales the whole command). Zero velocities until set().
class ExternalCommands final : public NominalController {
 public:
  /// Zero velocities for `follower_count` followers.
  explicit ExternalCommands(int follower_count);
  /// The velocities of the next steps; one per follower, every component finite:
  /// std::invalid_argument otherwise (nothing is changed then).
  void set(std::span<const Vec2> velocities);
  std::span<const Vec2> velocities() const { return velocities_; }

  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override;

 private:
  std::vector<Vec2> velocities_;
};

}  // namespace ptnsb
