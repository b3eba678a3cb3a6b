#pragma once
/// The closed loop of (1)-(8), one step at a time, in one place.
///
/// A Stepper owns the mutable side of a run (State, the controller's workspace, the commands and
/// inputs of the current step) for an immutable Model and a Plant. Step k, as step() runs it:
///
///   1. inputs     u_L(t_k) and w_i(t_k) from the model's formulas (a non-finite value stops the
///                 run, naming the formula);
///   1b. network   with a `network:` section, every link sends and delivers this step's messages
///                 into State::heard (NetworkStage), which the observer reads;
///   2. nominal    the nominal controller (ptnsb/controller/nominal_controller.hpp; the law
///                 parameters.controller names, make_controller(), unless another is given):
///                 every follower's command from the one snapshot State_k, which carries u_L(t_k)
///                 (RVO2's two-phase step: nothing is written to the state yet); then, for a law
///                 whose output is nominal and when on, the safety stage (the deadlock rule, the
///                 safety layer and the speed limit, ptnsb/safety/safety_stage.hpp), per follower
///                 from the same snapshot and its own committed state; for a law of final
///                 velocities (the baselines), the stage's deadlock detection alone;
///   3. monitors   see (State_k, commands_k) and may stop the run *before* the plant applies a
///                 command, as Drake's monitors do: a check that finds a non-finite command stops
///                 it before Box2D integrates it;
///   4. plant      velocities u_i + w_i are set and held for dt; the plant steps;
///   5. contacts   the plant's contact reports for the step are collected;
///   6. commit     positions are read back (the plant is the integrator), the velocities held
///                 become State::velocity, estimates and latches
///                 take the values computed in 2, so does the safety stage's state
///                 (SafetyStage::commit()), the leader moves by dt u_L (zero-order hold), and the
///                 time becomes t_{k+1}; with `sensing:`, each follower's own position as its (7)
///                 will read it is measured (PositionSensor::Of::own, State::own_position), and
///                 with `sensing.delay` or `position_noise` the positions everyone is seen at
///                 (PositionSensor::Of::seen): stage 2 then reads the state with those positions
///                 swapped in, and the commands' distances are the true ones again after it.
///
/// After step k returns, state() is State_{k+1}: there is no deferred half-step. A program that
/// steps its own Box2D world (FormationPlugin) calls the phases itself: prepare() (1-2 with its own
/// inputs), its World::Step, then commit() (6).
#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "ptnsb/controller/controller.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/sim/monitor.hpp"
#include "ptnsb/sim/network_stage.hpp"
#include "ptnsb/sim/plant.hpp"
#include "ptnsb/sim/position_sensor.hpp"

namespace ptnsb {

class Stepper {
 public:
  /// `model` and `plant` must outlive the stepper; `plant` must move model.follower_count()
  /// followers, starting at their p_i(t0). `threads` as in RunOptions. `controller` is the
  /// nominal law of stage 2; null means the one model.params.controller names (make_controller():
  /// the paper's unless the scene asks for a baseline). Throws ModelError if the
  /// model is not valid (validate()), std::invalid_argument for a mismatched plant or threads < 0.
  Stepper(const Model& model, Plant& plant, int threads = 1,
          std::shared_ptr<NominalController> controller = nullptr);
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
  /// The nominal law from the next step on; null means make_controller(model) (a fresh one: a
  /// CBF-QP starts without its warm start). The state carries over (the estimates, the latches,
  /// the velocities, the safety stage's state).
  void set_controller(std::shared_ptr<NominalController> controller);
  /// The law of stage 2 (never null), shared: a caller that swaps it for a while can put it back
  /// with its state (a CBF-QP's warm start).
  const std::shared_ptr<NominalController>& controller() const { return controller_; }
  /// u_L from the next step on, in step()'s stage 1, instead of the model's formula (a caller
  /// steering the leader); std::nullopt returns to the formula. Throws std::invalid_argument for
  /// a non-finite input.
  void set_leader_input(std::optional<Vec2> input);
  /// Tables shared with the other Steppers of the same Model, stepped in the same way (a Batch's
  /// worlds that share one): `inputs` holds u_L(t_k) and w(t_k) of the formulas (when w is the
  /// same for every follower and no leader path or set_leader_input() replaces them), `gains`
  /// the paper's law's prescribed gains of step k. Whichever Stepper reaches a step first computes
  /// it for the others, which read the bits they would have computed (the values are a pure
  /// function of the Model and k). Null: computed by this Stepper alone.
  void share_step_values(std::shared_ptr<SharedStepValues> inputs,
                         std::shared_ptr<SharedStepValues> gains);

  /// The snapshot of the current step: State_k with the commands prepare() computed from it.
  Snapshot snapshot() const;
  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  /// Where the next step's stage 2 sees each follower (`sensing:`'s delay and position noise;
  /// the state's positions without them): what (6), the safety layer and a controller of one's
  /// own read as p_j.
  const std::vector<Vec2>& seen_positions() const {
    return seen_position_sensor_.active() ? seen_position_ : state_.position;
  }
  std::span<const FollowerCommand> commands() const { return commands_; }
  std::span<const Vec2> disturbance() const { return disturbance_; }
  /// The velocities set on the plant by the last prepare() (u_i + w_i, held over the step); zero
  /// before the first.
  std::span<const Vec2> velocities() const { return velocity_; }
  const Vec2& leader_input() const { return leader_input_; }
  /// (v_i, omega_i) set on the plant by the last prepare() for robots that turn (forward speed in
  /// m/s, turn rate in rad/s); empty when no follower turns.
  std::span<const double> linear_speeds() const { return linear_speed_; }
  std::span<const double> angular_velocities() const { return angular_velocity_; }
  Plant& plant() { return plant_; }
  /// The safety stage: its bounds and every follower's committed stage state.
  const SafetyStage& safety_stage() const { return safety_; }
  /// The network stage: what the links delivered, and their counters (inactive without a
  /// `network:` section).
  const NetworkStage& network_stage() const { return network_; }

  /// Threads the controller's loop runs on.
  int threads() const;
  /// Steps in which some body's move exceeded the plant's max_translation_per_step().
  long clipped_steps() const { return clipped_steps_; }
  /// Steps in which a turn exceeded the plant's max_rotation_per_step() (robots that turn), and
  /// the largest turn asked (rad).
  long clipped_turn_steps() const { return clipped_turn_steps_; }
  double max_step_turn() const { return max_step_turn_; }
  double max_step_displacement() const { return max_step_displacement_; }

 private:
  std::string evaluate_inputs();
  std::string evaluate_offsets();
  // The index in formulas_ of this run's Evaluator of `formula` (one per distinct formula).
  std::size_t evaluator_of(const Expression& formula);
  void compute_stages();
  void set_plant_velocities();
  void read_plant();
  // The commands' judge fields (nearest, distances, overlaps) from the true positions, after a
  // stage 2 that read seen ones.
  void record_true_distances();

  const Model& model_;
  Plant& plant_;
  State state_;
  ControllerWorkspace workspace_;                    // with the shared gains of share_step_values()
  std::shared_ptr<SharedStepValues> shared_inputs_;  // share_step_values()'s u_L and w
  std::shared_ptr<NominalController> controller_;
  std::optional<Vec2> leader_input_override_;
  SafetyStage safety_;
  NetworkStage network_;
  PositionSensor own_position_sensor_;   // `sensing:`: what (7) reads as p_i
  PositionSensor seen_position_sensor_;  // `sensing:`: where (6) and the safety layer see
  std::vector<Vec2> seen_position_;      // each follower, for this step (swapped in for stage 2)
  NeighbourGrid true_grid_;              // on the true positions, for the judge fields
  double max_extent_ = 0;                // the largest r_i + l_i, for the judge's overlap test
  // `actuation:`: a = exp(-dt / lag), and the actuator velocities of this step (committed into
  // State::actuator_velocity).
  double lag_factor_ = 0;
  std::vector<Vec2> next_actuator_velocity_;
  std::vector<Vec2> actuation_noise_;  // `actuation.noise`: this step's velocity error of each body
  std::vector<FollowerCommand> commands_;
  std::vector<Vec2> disturbance_, velocity_;
  // Robots that turn (only when some follower does): the axle points read from the plant, the
  // body velocities set on it, and the (v, omega) of each.
  bool turning_ = false;
  std::vector<Vec2> body_, body_velocity_;
  std::vector<double> linear_speed_, angular_velocity_;
  Vec2 leader_input_{0, 0};
  // This run's own evaluation state of the model's formulas (Expression::Evaluator): runs of one
  // Model in several threads (Python's ptnsb.run releases the GIL) share nothing mutable.
  struct FormulaPair {
    std::size_t x = 0, y = 0;  // indices in formulas_
  };
  std::vector<Expression::Evaluator> formulas_;
  FormulaPair leader_formulas_, disturbance_formulas_;
  std::vector<FormulaPair> follower_formulas_;  // per follower, when per_follower_disturbance_
  std::vector<FormulaPair> offset_formulas_;    // per follower, when the offsets vary
  std::unordered_map<const Expression*, std::size_t> formula_index_;  // while they are made
  bool per_follower_disturbance_ = false;
  bool prepared_ = false;
  long clipped_steps_ = 0, clipped_turn_steps_ = 0;
  double max_step_turn_ = 0;
  double max_step_displacement_ = 0;
};

}  // namespace ptnsb
