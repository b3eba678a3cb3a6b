#pragma once
/// The mutable state of a run, as MuJoCo's mjData: what the plant and the controller change at
/// each step (the safety stage keeps its own, SafetyStage in ptnsb/safety/safety_stage.hpp).
#include <cstdint>
#include <vector>

#include "ptnsb/model/command.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb {

struct State {
  long step = 0;    ///< steps taken since t0
  double time = 0;  ///< t0 + step dt
  /// The point the law controls, from the plant: p_i for a point robot, q_i = p_i + l_i (cos
  /// theta_i, sin theta_i) for one that turns (body_position() gives p_i).
  std::vector<Vec2> position;
  std::vector<Vec2> estimate;                ///< phat_i, the observer (5)
  std::vector<std::uint8_t> conflict_latch;  ///< 1 once follower i has had J_io != 0: psi uses mu_3
  /// u_i + w_i, the velocity the plant held over the previous step (zero at t0): the current
  /// velocity a law such as ORCA reads (NominalController)
  std::vector<Vec2> velocity;
  /// y_i in [0, 1]: how far follower i's zone of (6) has yielded from R towards
  /// r_i + r_j + safety_margin (the liveness rule, docs/liveness.md). The safety stage owns it and
  /// writes it here at each commit, so that the law reads it from the snapshot; 0 (or an empty
  /// vector) is the paper's R.
  std::vector<double> zone_yield;
  /// theta_i (rad), from the plant: the heading of a robot that turns (0 for a point robot).
  std::vector<double> heading;
  /// (v_i, omega_i) the plant held over the previous step (zero at t0): a turning robot's forward
  /// speed (m/s) and turn rate (rad/s), from u_i by (v, l omega) = R(theta)^T u (docs/robots.md),
  /// the disturbance not included; zero for a point robot.
  std::vector<double> linear_speed;
  std::vector<double> angular_velocity;
  Vec2 leader_position{0, 0};  ///< p_L
  /// u_L(t_k), the leader's input over the step from this state: the Stepper sets it in stage 1
  /// (zero in State::initial). The paper's law does not read it (it estimates p_L with (5)); the
  /// baselines steer by it (docs/baselines.md)
  Vec2 leader_input{0, 0};
  /// delta_i(t_k) and delta_i'(t_k) when the model's offsets change with time
  /// (Model::offsets_vary()): the Stepper sets them in stage 1, State::initial at t0. Empty for
  /// constant offsets, which are the model's (target_offset()).
  std::vector<Vec2> offset, offset_rate;
  /// What each follower holds of what it receives when the model has a network
  /// (Model::network.present): per link of NetworkModel::links, the value last delivered (a
  /// follower's estimate phat_j, or the leader's position) and the step it was sent at. At t0
  /// every receiver holds its senders' values of t0. Empty without a network: every follower
  /// then reads its senders' current values (estimate, leader_position).
  std::vector<Vec2> heard;
  std::vector<long> heard_sent_step;
  /// What follower i's formation behaviour (7) reads as its own position when the model's
  /// `sensing:` measures it (measures_own_position()): p_i of d steps ago (its start before
  /// t0 + d dt) plus the noise drawn for (step, i). The Stepper sets it; empty otherwise, and (7)
  /// reads `position`.
  std::vector<Vec2> own_position;
  /// x_i, the velocity each body's actuator held over the previous step when the model's
  /// `actuation:` has a lag (zero at t0): x_k = a x_{k-1} + (1 - a) u_k, the body moving at
  /// x_k + w_k plus the actuation noise. The Stepper sets it; empty without a lag.
  std::vector<Vec2> actuator_velocity;
  /// The way-finding layer's plans (docs/obstacles.md, "Way-finding"): follower i's way to its
  /// target and the point of it steered towards last, or null when its segment to the target was
  /// clear. Written at commit from the commands; empty without obstacles or with the layer off.
  std::vector<std::shared_ptr<const WayPlan>> way_plan;
  std::vector<int> way_next;

  /// The state at t0: starts, initial estimates, no latch set.
  static State initial(const Model& model);
};

/// delta_i at the state's time: State::offset when the offsets change with time, else the
/// model's constant offset.
inline const Vec2& target_offset(const Model& model, const State& state, int i) {
  return state.offset.empty() ? model.followers[i].offset : state.offset[i];
}

/// The own position (7) of follower i reads: State::own_position when measured, else p_i.
inline const Vec2& own_position(const State& state, int i) {
  return state.own_position.empty() ? state.position[i] : state.own_position[i];
}

/// |q_i - p_L - delta_i|: the formation tracking error of Fig. 3, of the point the law controls
/// (p_i for a point robot).
inline double formation_error(const Model& model, const State& state, int i) {
  return (state.position[i] - state.leader_position - target_offset(model, state, i)).norm();
}

/// p_i, the body's axle point: q_i - l_i (cos theta_i, sin theta_i); q_i for a point robot.
inline Vec2 body_position(const Model& model, const State& state, int i) {
  const Robot& robot = model.followers[i].robot;
  if (!robot.turns()) return state.position[i];
  return state.position[i] - robot.lookahead * heading_vector(state.heading[i]);
}

/// |p_i - p_L - delta_i|: the formation error of the body (equal to formation_error() for a
/// point robot, within l_i of it for one that turns).
inline double body_formation_error(const Model& model, const State& state, int i) {
  return (body_position(model, state, i) - state.leader_position - target_offset(model, state, i))
      .norm();
}

}  // namespace ptnsb
