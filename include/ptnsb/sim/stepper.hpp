#pragma once
/// The closed loop of (1)-(8), one step at a time, in one place.
///
/// A Stepper owns the mutable side of a run (State, the controller's workspace, the commands and
/// inputs of the current step) for an immutable Model and a Plant. Step k, as step() runs it:
///
///   1. inputs     u_L(t_k) and w_i(t_k) from the model's formulas (a non-finite value stops the
///                 run, naming the formula);
///   2. nominal    the controller (5)-(8): every follower's command from the one snapshot State_k
///                 (RVO2's two-phase step: nothing is written to the state yet); then, when on,
///                 the safety stage (the deadlock rule, the safety layer and the speed limit,
///                 ptnsb/safety/safety_stage.hpp), per follower from the same snapshot and its
///                 own committed state;
///   3. monitors   see (State_k, commands_k) and may stop the run *before* the plant applies a
///                 command, as Drake's monitors do: a check that finds a non-finite command stops
///                 it before Box2D integrates it;
///   4. plant      velocities u_i + w_i are set and held for dt; the plant steps;
///   5. contacts   the plant's contact reports for the step are collected;
///   6. commit     positions are read back (the plant is the integrator), estimates and latches
///                 take the values computed in 2, so does the safety stage's state
///                 (SafetyStage::commit()), the leader moves by dt u_L (zero-order hold), and the
///                 time becomes t_{k+1}.
///
/// After step k returns, state() is State_{k+1}: there is no deferred half-step. A program that
/// steps its own Box2D world (FormationPlugin) calls the phases itself: prepare() (1-2 with its own
/// inputs), its World::Step, then commit() (6).
#include <atomic>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "ptnsb/controller/baseline.hpp"
#include "ptnsb/controller/controller.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/sim/monitor.hpp"
#include "ptnsb/sim/plant.hpp"

namespace ptnsb {

class Stepper {
 public:
  /// `model` and `plant` must outlive the stepper; `plant` must move model.follower_count()
  /// followers, starting at their p_i(t0). `threads` as in RunOptions. Throws ModelError if the
  /// model is not valid (validate()), std::invalid_argument for a mismatched plant or threads < 0.
  Stepper(const Model& model, Plant& plant, int threads = 1);
  Stepper(const Stepper&) = delete;  // refers to the model and the plant it was given
  Stepper& operator=(const Stepper&) = delete;

  /// What step() decided.
  struct Outcome {
    bool stop = false;  ///< the run ends here (state() is where it ended)
    RunStatus status = RunStatus::completed;
    std::string reason;  ///< why it stopped as failed
  };
  /// Step k = state().step, stages 1-6 above. After the last step (k = model.step_count()) the
  /// monitors see the final snapshot and the plant does not move: Outcome.stop is set. So it is
  /// when a monitor stops the run, or when `stop_requested` is set once the monitors have seen
  /// step k (RunStatus::interrupted): state() and commands() then stay those of step k.
  Outcome step(std::span<Monitor* const> monitors,
               const std::atomic<bool>* stop_requested = nullptr);

  /// Stages 1 (with the caller's inputs) and 2, and the velocities set on the plant. Returns "" or
  /// the reason an input is not finite (nothing is computed or set then). `disturbance` is empty
  /// (no w_i) or has one entry per follower.
  std::string prepare(const Vec2& leader_input, std::span<const Vec2> disturbance);
  /// Stages 4-6 after prepare(): the plant steps by dt, then commit().
  void advance();
  /// Stage 6 alone, for a plant that someone else has stepped since prepare().
  void commit();
  /// Places the leader (a program that moves it itself, as the plug-in's user does).
  void set_leader_position(const Vec2& position) { state_.leader_position = position; }

  /// The snapshot of the current step: State_k with the commands prepare() computed from it.
  Snapshot snapshot() const;
  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  std::span<const FollowerCommand> commands() const { return commands_; }
  std::span<const Vec2> disturbance() const { return disturbance_; }
  const Vec2& leader_input() const { return leader_input_; }
  Plant& plant() { return plant_; }
  /// The safety stage: its bounds and every follower's committed stage state.
  const SafetyStage& safety_stage() const { return safety_; }

  /// Threads the controller's loop runs on.
  int threads() const;
  /// Steps in which some |u_i + w_i| dt exceeded the plant's max_translation_per_step().
  long clipped_steps() const { return clipped_steps_; }
  double max_step_displacement() const { return max_step_displacement_; }

 private:
  std::string evaluate_inputs();
  // The index in formulas_ of this run's Evaluator of `formula` (one per distinct formula).
  std::size_t evaluator_of(const Expression& formula);
  void compute_stages();
  void set_plant_velocities();

  const Model& model_;
  Plant& plant_;
  State state_;
  ControllerWorkspace workspace_;
  BaselineState baseline_;  // parameters.controller orca or cbf: the velocities of the last step
  SafetyStage safety_;
  std::vector<FollowerCommand> commands_;
  std::vector<Vec2> disturbance_, velocity_;
  Vec2 leader_input_{0, 0};
  // This run's own evaluation state of the model's formulas (Expression::Evaluator): runs of one
  // Model in several threads (Python's ptnsb.run releases the GIL) share nothing mutable.
  struct FormulaPair {
    std::size_t x = 0, y = 0;  // indices in formulas_
  };
  std::vector<Expression::Evaluator> formulas_;
  FormulaPair leader_formulas_, disturbance_formulas_;
  std::vector<FormulaPair> follower_formulas_;  // per follower, when per_follower_disturbance_
  std::unordered_map<const Expression*, std::size_t> formula_index_;  // while they are made
  bool per_follower_disturbance_ = false;
  bool prepared_ = false;
  long clipped_steps_ = 0;
  double max_step_displacement_ = 0;
};

}  // namespace ptnsb
