#pragma once
/// The stage the closed-loop stepper runs after the nominal controller when `parameters.safety` is
/// on or `parameters.max_speed` is finite: per follower, the deadlock rule, the sampled-data safety
/// constraints against every neighbour and obstacle that could reach it in one step, and the speed
/// limit (docs/safety.md). Decentralized: follower i reads only the snapshot's positions, its own
/// nominal command and its own stage state, so followers can be processed in any order, on any
/// number of threads.
#include <span>
#include <vector>

#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/command.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/safety/liveness_messages.hpp"
#include "ptnsb/safety/safe_commands.hpp"

namespace ptnsb {

/// The filter settings of `model`: dt, safety_margin, max_speed, k_w and safety_gain. With robots
/// that turn, k_w also carries the arc bound: max_i S_i^2 dt / (2 l_i), how far per unit of dt a
/// controlled point can leave the chord over one step (docs/robots.md). With `actuation.noise`,
/// k_w carries its bound too; with `sensing:` seeing the neighbours late or noisy, the margin is
/// widened by 2 sensing_inflation() and narrowed by 2 worst_case_sensing_error()
/// (docs/imperfect-information.md, "Which guarantees survive sensing and actuation").
SafetyFilterDef safety_filter_def(const Model& model);

/// The largest speed a body moves at: command_speed_bound() + k_w + `actuation.noise`.
double body_speed_bound(const Model& model);

/// E, how far from where it is each end of a measurement the safety layer reads may be seen:
/// the position noise's bound plus the sensing delay times body_speed_bound()
/// (sensing_error_bound()). The layer keeps a pair 2 E and an obstacle E farther. 0 with
/// `sensing.inflate: false` and without late or noisy neighbours; the delay's part alone for an
/// unbounded Gaussian (which has no bound; the check warns).
double sensing_inflation(const Model& model);

/// b of `position_noise: {worst_case: b}`: every distance the layer reads is b too long at each
/// end (a pair 2 b, an obstacle b); 0 otherwise.
double worst_case_sensing_error(const Model& model);

/// True when the parameters alone make the stage change anything: safety on, or a finite
/// max_speed.
bool safety_stage_active(const Parameters& p);
/// The same, or a diff_drive follower with a finite max_wheel_speed (the wheel limit).
bool safety_stage_active(const Model& model);

/// The speed S every command stays within: max_speed if finite; with the safety layer on and no
/// limit, the most Box2D moves a body in one step less the disturbance, 2 m / dt - k_w (a larger
/// command is clipped by Box2D, which would void the guarantee). A diff_drive robot's wheel limit
/// bounds its own commands by its rhombus's farthest corner, max(1, 2 l / b) max_wheel_speed: S
/// is the largest over the followers.
double command_speed_bound(const Model& model);

/// Two followers farther apart than this cannot come within r_i + r_j + margin in one step, even
/// both at speed S against each other with the disturbance at k_w: 2 r_max + margin +
/// 2 dt (S + k_w) / kappa, or, with the liveness rule's shares, 2 r_max + margin +
/// dt (S + k_w) / (kLowerShare kappa). The stage takes a constraint from every neighbour within
/// it.
double safety_reach(const Model& model, double speed_bound);

/// The speed limit without the safety layer, keeping avoidance's priority over formation (as NSB
/// saturation does): if |avoidance| >= S, the avoidance part alone scaled to S; otherwise the
/// formation part (total - avoidance) scaled by the largest factor in [0, 1] that keeps the
/// total within S.
Vec2 saturate_with_priority(const Vec2& avoidance, const Vec2& total, double max_speed);

/// What the stage carries for one follower from one step to the next: the deadlock rule's
/// progress check and the window of its turn (docs/safety.md, "Deadlocks"), and the liveness
/// rule's yield, time held, priority and intent (docs/liveness.md). A new stage variable is a
/// field here; SafetyStage computes it in apply() and commits it in commit().
struct SafetyFollowerState {
  /// The progress check's reference: the formation error, the position and the estimate of the
  /// leader at the reference time, and that time (inf, t0: no reference yet).
  double progress_reference = kInfinity;
  Vec2 progress_position{0, 0};
  Vec2 progress_estimate{0, 0};
  double progress_since = 0;
  /// Until this time the deadlock rule turns the follower's nominal velocity (-inf: not resolving).
  double resolving_until = -kInfinity;
  /// The sense the rule follows an obstacle's boundary in: +1 to the right, -1 to the left (with
  /// the liveness rule, towards the leader's side; chosen at the deadlock event).
  double follow_sense = 1;
  /// The liveness rule: y in [0, 1], how far (6)'s zone has yielded (State::zone_yield).
  double zone_yield = 0;
  /// Seconds it has been held since it was last within the convergence tolerance (its own, or
  /// giving way): a held follower's neighbours take the pair's shares by priority, and those in
  /// its way give way to it.
  double held_time = 0;
  /// Steps since it was last within the convergence tolerance: its own priority's first key.
  long away_steps = 0;
  /// Its priority as its neighbours read it (its own, or one inherited from a held follower whose
  /// way it stands in).
  LivenessPriority priority;
  /// The unit direction it is heading in (towards its target, or aside), or zero: a neighbour in
  /// front of a held follower, within the corridor this direction sweeps, moves aside.
  Vec2 intent{0, 0};
};

/// The safety stage of one run: its bounds (the speed bound S and the reach), its neighbour grid
/// and every follower's stage state, with the same two phases as the controller (RVO2's step):
///
///   prepare(state)           once per step: the neighbour grid on the snapshot's positions;
///   apply(state, i, command) per follower, in any order and on any thread: follower i's final
///                            command from its nominal one, and its next stage state (buffered);
///   commit()                 once all are applied: every next stage state becomes the state.
///
/// apply() reads the snapshot and the committed stage state and writes only `command` and
/// follower i's buffered next state, so the result does not depend on follower order or on
/// how the loop is split across threads.
class SafetyStage {
 public:
  /// The stage for `model` (which must outlive it), every follower's stage state at t0: no
  /// progress reference yet (its position and estimate those of t0), not resolving.
  explicit SafetyStage(const Model& model);
  SafetyStage(const SafetyStage&) = delete;  // its grid refers to the positions it was built on
  SafetyStage& operator=(const SafetyStage&) = delete;

  /// safety_stage_active(model): false means apply() would change nothing.
  bool active() const { return active_; }
  /// command_speed_bound() and safety_reach() of the model.
  double speed_bound() const { return speed_bound_; }
  double reach() const { return reach_; }

  /// Builds the neighbour grid on state.position (which must outlive the step's apply() calls).
  void prepare(const State& state);
  /// Follower i's final command from its nominal `command` (changed in place), for the snapshot
  /// `state` that prepare() saw: while the deadlock rule resolves, its turn (or boundary
  /// following at an obstacle); with the safety layer on, the constraints against every
  /// neighbour within reach() and every obstacle within one step's reach, and the program that
  /// meets them; the speed limit; the flags (FollowerCommand::safety_changed, ...,
  /// deadlock_event); and follower i's next stage state. `command` is compute_commands()'s for
  /// `state`: its nearest_obstacle < 0 (no obstacle within R) spares the obstacle query.
  void apply(const State& state, int i, FollowerCommand& command);
  /// The deadlock rule's progress check alone, for a law whose commands are final velocities
  /// (NominalController::Output::final_velocity: the baselines, docs/baselines.md), whatever
  /// active() says: sets command.deadlock_event and follower i's next stage state, changes
  /// nothing else. Held is the law's command.safety_changed or command.conflict; nothing turns
  /// (a deadlocked follower stays one and is counted again a window later). prepare() is not
  /// needed.
  void detect_deadlock(const State& state, int i, FollowerCommand& command);
  /// The second phase: every follower's next stage state (from apply()) becomes its state.
  void commit();

  /// Every follower's committed stage state.
  std::span<const SafetyFollowerState> followers() const { return current_; }
  /// Writes what the law reads of the committed stage state into the snapshot: the liveness
  /// rule's zone yields (State::zone_yield).
  void publish(State& state) const;

 private:
  const Model& model_;
  bool active_ = false;
  double speed_bound_ = kInfinity, reach_ = 0;
  SafetyFilterDef filter_;
  double obstacle_margin_ = 0;  // safety_margin, with `sensing:` + E - b (safety_filter_def())
  double lag_factor_ = 0;       // a = exp(-dt / lag) of `actuation:`
  std::vector<double> radii_;   // r_i, for the filter's core
  NeighbourGrid grid_;          // cell = reach_, rebuilt by prepare() when the safety layer is on
  std::vector<SafetyFollowerState> current_, next_;
  // The liveness rule's broadcasts over a network (inactive without one): the history, each
  // follower's records of its neighbours (committed and next) and this step's grants.
  LivenessMessages messages_;
  std::vector<std::vector<PeerRecord>> peers_, next_peers_;
  std::vector<std::vector<int>> granted_;
};

}  // namespace ptnsb
