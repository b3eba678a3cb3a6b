#include "ptnsb/sim/stepper.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "base/shared_step_values.hpp"
#include "base/thread_pool.hpp"
#include "ptnsb/model/compile.hpp"

namespace ptnsb {
namespace {

// The message for a formula that gave NaN or infinity at step k.
std::string nonfinite_input(long k, double t, const std::string& what, double value,
                            const Expression& formula) {
  std::ostringstream msg;
  msg << "non-finite " << what << " = "
      << (std::isnan(value) ? "NaN"
          : value > 0       ? "inf"
                            : "-inf")
      << " at step " << k << " (t = " << t << "): formula '" << formula.text() << "'";
  return msg.str();
}

// Stage 2's view under `sensing:` when the neighbours are seen late or noisy: the seen positions
// swapped into the state for the guard's life and back (when stage 2 throws too), so that no
// State is copied per step. (7) then reads its own position as the sensor measured it, or the
// true one (swapped into State::own_position) when the run measures none.
class SeenPositionsSwappedIn {
 public:
  SeenPositionsSwappedIn(State& state, std::vector<Vec2>& seen)
      : state_(state), seen_(seen), own_borrowed_(state.own_position.empty()) {
    std::swap(state_.position, seen_);  // seen_ now holds the true positions
    if (own_borrowed_) std::swap(state_.own_position, seen_);
  }
  ~SeenPositionsSwappedIn() {
    if (own_borrowed_) std::swap(state_.own_position, seen_);
    std::swap(state_.position, seen_);
  }
  SeenPositionsSwappedIn(const SeenPositionsSwappedIn&) = delete;
  SeenPositionsSwappedIn& operator=(const SeenPositionsSwappedIn&) = delete;

 private:
  State& state_;
  std::vector<Vec2>& seen_;
  bool own_borrowed_;
};

}  // namespace

int Stepper::threads() const {
  return workspace_.pool ? workspace_.pool->threads() : 1;
}

Stepper::Stepper(const Model& model, Plant& plant, int threads,
                 std::shared_ptr<NominalController> controller)
    : model_(model),
      plant_(plant),
      safety_(model),
      network_(model),
      own_position_sensor_(model, PositionSensor::Of::own),
      seen_position_sensor_(model, PositionSensor::Of::seen) {
  set_controller(std::move(controller));
  validate(model_);
  if (threads < 0)
    throw std::invalid_argument("Stepper: expected threads >= 0, got " + std::to_string(threads));
  if (plant_.follower_count() != model_.follower_count()) {
    throw std::invalid_argument("Stepper: expected a plant of the model's " +
                                std::to_string(model_.follower_count()) + " followers, got " +
                                std::to_string(plant_.follower_count()));
  }
  // Never more workers than can do work (hardware threads, followers / 512).
  const int count = ThreadPool::useful_threads(threads, model_.follower_count());
  if (count > 1) workspace_.pool = std::make_shared<ThreadPool>(count);
  state_ = State::initial(model_);
  const auto n = static_cast<std::size_t>(model_.follower_count());
  turning_ = model_.has_turning_robots();
  if (turning_ && !plant_.turns_bodies()) {
    throw std::invalid_argument(
        "Stepper: the model has robots that turn (docs/robots.md); expected a plant whose bodies "
        "turn (Plant::turns_bodies(): Box2DPlant, IntegratorPlant)");
  }
  if (turning_) {
    body_.assign(n, Vec2::Zero());
    body_velocity_.assign(n, Vec2::Zero());
    linear_speed_.assign(n, 0.0);
    angular_velocity_.assign(n, 0.0);
  }
  // The plant is the integrator from the first step on: Box2D stores the starts in float.
  read_plant();
  if (own_position_sensor_.active()) own_position_sensor_.measure(state_, state_.own_position);
  if (seen_position_sensor_.active()) seen_position_sensor_.measure(state_, seen_position_);
  lag_factor_ = lag_factor(model_.actuation, model_.dt);
  max_extent_ = model_.max_radius();
  if (!state_.actuator_velocity.empty()) next_actuator_velocity_ = state_.actuator_velocity;
  commands_.resize(n);
  disturbance_.assign(n, Vec2::Zero());
  velocity_.assign(n, Vec2::Zero());
  per_follower_disturbance_ = model_.disturbance_per_follower();  // O(N): once per run
  leader_formulas_ = {evaluator_of(*model_.leader_input.x), evaluator_of(*model_.leader_input.y)};
  disturbance_formulas_ = {evaluator_of(*model_.disturbance.x),
                           evaluator_of(*model_.disturbance.y)};
  if (per_follower_disturbance_) {
    follower_formulas_.reserve(n);
    for (int i = 0; i < model_.follower_count(); ++i) {
      const VectorExpression& w = model_.disturbance_of(i);
      follower_formulas_.push_back({evaluator_of(*w.x), evaluator_of(*w.y)});
    }
  }
  if (model_.offsets_vary()) {
    state_.offset.resize(n);  // State::initial filled them at t0; stage 1 sets them each step
    state_.offset_rate.resize(n);
    offset_formulas_.resize(n);
    for (int i = 0; i < model_.follower_count(); ++i) {
      const VectorExpression& delta = model_.followers[i].offset_formula;
      if (delta.x) offset_formulas_[i] = {evaluator_of(*delta.x), evaluator_of(*delta.y)};
    }
  }
  formula_index_.clear();  // only needed while the evaluators are made
}

void Stepper::set_controller(std::shared_ptr<NominalController> controller) {
  // The one place the law is chosen by parameters.controller (paper, orca or cbf).
  std::shared_ptr<NominalController> law =
      controller ? std::move(controller) : make_controller(model_);
  // A law of final velocities never meets the safety stage, where a diff_drive robot's wheel
  // limit is kept (docs/robots.md).
  if (law->output() == NominalController::Output::final_velocity) {
    for (const Follower& f : model_.followers) {
      if (!f.robot.wheel_limited()) continue;
      throw std::invalid_argument(
          "Stepper::set_controller: expected a law of nominal velocities with diff_drive robots "
          "(follower '" +
          f.name +
          "'): the wheel limit is kept by the safety stage, which a law of final velocities "
          "skips");
    }
  }
  controller_ = std::move(law);
}

void Stepper::share_step_values(std::shared_ptr<SharedStepValues> inputs,
                                std::shared_ptr<SharedStepValues> gains) {
  shared_inputs_ = std::move(inputs);
  workspace_.shared_gains = std::move(gains);
}

void Stepper::set_leader_input(std::optional<Vec2> input) {
  if (input && !input->allFinite()) {
    throw std::invalid_argument("Stepper::set_leader_input: expected a finite u_L, got (" +
                                std::to_string(input->x()) + ", " + std::to_string(input->y()) +
                                ")");
  }
  leader_input_override_ = input;
}

std::size_t Stepper::evaluator_of(const Expression& formula) {
  const auto [it, added] = formula_index_.try_emplace(&formula, formulas_.size());
  if (added) formulas_.emplace_back(formula);
  return it->second;
}

// Stage 1: u_L(t) and w_i(t); formulas that do not use i are evaluated once. The formulas are
// checked by sampling before a run (check_model), but a sampled check can miss an isolated point:
// each step's values are checked here, before anything uses them, so a formula that gives NaN or
// infinity stops the run naming itself rather than as a non-finite position one step later.
std::string Stepper::evaluate_inputs() {
  const Model& m = model_;
  const long k = state_.step;
  const double t = state_.time;
  std::optional<Vec2> shared_disturbance;  // w(t_k) read with u_L(t_k) from shared_inputs_
  if (leader_input_override_) {
    leader_input_ = *leader_input_override_;  // finite: set_leader_input() checked it
  } else if (m.leader_path) {
    // A recorded path: u_L held over the step is the mean of p_L' over it, so that the leader
    // is on the path at every step (commit() puts it there, without the round-off of a sum).
    leader_input_ = (m.leader_path->position(m.time_at(k + 1)) - m.leader_path->position(t)) / m.dt;
  } else if (shared_inputs_ && !per_follower_disturbance_ && t == m.time_at(k)) {
    // u_L(t_k) and the common w(t_k), as another world of the Model computed them at this step
    // (the same formulas at the same t: the same bits), or computed here for the others.
    const SharedStepValues::Values v = shared_inputs_->get(k, [&] {
      return SharedStepValues::Values{
          formulas_[leader_formulas_.x](t), formulas_[leader_formulas_.y](t),
          formulas_[disturbance_formulas_.x](t), formulas_[disturbance_formulas_.y](t)};
    });
    leader_input_ = Vec2(v[0], v[1]);
    shared_disturbance = Vec2(v[2], v[3]);
  } else {
    leader_input_ = Vec2(formulas_[leader_formulas_.x](t), formulas_[leader_formulas_.y](t));
  }
  for (int c = 0; c < 2; ++c) {
    if (!std::isfinite(leader_input_[c])) {
      return nonfinite_input(k, t, std::string("leader input u_L,") + (c == 0 ? "x" : "y"),
                             leader_input_[c], c == 0 ? *m.leader_input.x : *m.leader_input.y);
    }
  }
  if (shared_disturbance) {
    std::fill(disturbance_.begin(), disturbance_.end(), *shared_disturbance);
  } else if (!per_follower_disturbance_) {
    const Vec2 common(formulas_[disturbance_formulas_.x](t), formulas_[disturbance_formulas_.y](t));
    std::fill(disturbance_.begin(), disturbance_.end(), common);
  } else {
    for (int i = 0; i < m.follower_count(); ++i) {
      const FormulaPair& w = follower_formulas_[static_cast<std::size_t>(i)];
      const double number = static_cast<double>(i + 1);
      disturbance_[i] = Vec2(formulas_[w.x](t, number), formulas_[w.y](t, number));
    }
  }
  if (!state_.offset.empty()) {
    if (std::string reason = evaluate_offsets(); !reason.empty()) return reason;
  }
  for (int i = 0; i < m.follower_count(); ++i) {
    for (int c = 0; c < 2; ++c) {
      if (std::isfinite(disturbance_[i][c])) continue;
      const VectorExpression& e = m.disturbance_of(i);
      return nonfinite_input(k, t,
                             std::string("disturbance w_") + (c == 0 ? "x" : "y") +
                                 " of follower '" + m.followers[i].name + "'",
                             disturbance_[i][c], c == 0 ? *e.x : *e.y);
    }
  }
  return {};
}

// delta_i(t_k) and delta_i'(t_k) into the state, for (7) and the safety stage: the schedule's
// blend and its exact derivative, or this run's Evaluators of the offset formulas and their
// central_derivative() (of the formula, not of sampled values).
std::string Stepper::evaluate_offsets() {
  const Model& m = model_;
  const double t = state_.time;
  for (int i = 0; i < m.follower_count(); ++i) {
    if (!m.offset_schedule.empty()) {
      state_.offset[i] = m.offset_schedule.offset(i, t);
      state_.offset_rate[i] = m.offset_schedule.rate(i, t);
      continue;
    }
    const Follower& f = m.followers[i];
    if (!f.offset_formula.x) {
      state_.offset[i] = f.offset;
      state_.offset_rate[i] = Vec2::Zero();
      continue;
    }
    const double number = static_cast<double>(i + 1);
    const FormulaPair& pair = offset_formulas_[static_cast<std::size_t>(i)];
    for (int c = 0; c < 2; ++c) {
      Expression::Evaluator& delta = formulas_[c == 0 ? pair.x : pair.y];
      const double value = delta(t, number);
      const double rate = central_derivative([&](double s) { return delta(s, number); }, t);
      if (!std::isfinite(value) || !std::isfinite(rate)) {
        return nonfinite_input(
            state_.step, t,
            std::string(std::isfinite(value) ? "rate of offset delta_" : "offset delta_") +
                (c == 0 ? "x" : "y") + " of follower '" + f.name + "'",
            std::isfinite(value) ? rate : value, delta.formula());
      }
      state_.offset[i][c] = value;
      state_.offset_rate[i][c] = rate;
    }
  }
  return {};
}

std::string Stepper::prepare(const Vec2& leader_input, std::span<const Vec2> disturbance) {
  if (!disturbance.empty() && disturbance.size() != disturbance_.size()) {
    throw std::invalid_argument("Stepper::prepare: expected no disturbance or one per follower (" +
                                std::to_string(disturbance_.size()) + "), got " +
                                std::to_string(disturbance.size()));
  }
  if (!leader_input.allFinite()) return "non-finite leader input";
  for (std::size_t i = 0; i < disturbance.size(); ++i) {
    if (!disturbance[i].allFinite()) {
      return "non-finite extra velocity of follower '" + model_.followers[i].name + "'";
    }
  }
  if (!state_.offset.empty()) {
    if (std::string reason = evaluate_offsets(); !reason.empty()) return reason;
  }
  leader_input_ = leader_input;
  if (disturbance.empty()) {
    std::fill(disturbance_.begin(), disturbance_.end(), Vec2::Zero());
  } else {
    std::copy(disturbance.begin(), disturbance.end(), disturbance_.begin());
  }
  compute_stages();
  return {};
}

void Stepper::compute_stages() {
  // Stage 2: the nominal controller (by default the law parameters.controller names, the paper's
  // (5)-(8) unless set), from the one snapshot state_, which carries this step's u_L.
  state_.leader_input = leader_input_;
  // Stage 1b: the network (docs/imperfect-information.md): what each follower's links deliver at
  // this step, into state_.heard, which the observer reads. Nothing without a network.
  network_.exchange(state_, workspace_.pool.get());
  // With `sensing:` seeing the neighbours late or noisy, the law, the safety stage and a
  // controller of one's own read the seen positions (docs/imperfect-information.md).
  const bool sensed = seen_position_sensor_.active();
  {
    std::optional<SeenPositionsSwappedIn> seen_in;
    if (sensed) seen_in.emplace(state_, seen_position_);
    const State& seen = state_;
    controller_->compute(model_, seen, workspace_, commands_);
    // Stage 2b: the safety stage (docs/safety.md), per follower from the same snapshot and the
    // stage's committed state, so the result does not depend on follower order or thread count
    // either. A law that gives final velocities (ORCA, the CBF-QP) keeps its own constraints: of
    // the stage only its deadlock detection runs, which changes no command (docs/baselines.md).
    const bool final_velocity = controller_->output() == NominalController::Output::final_velocity;
    if (safety_.active() || final_velocity) {
      const int n = model_.follower_count();
      if (!final_velocity) safety_.prepare(seen);
      auto block = [&](std::int64_t begin, std::int64_t end) {
        for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
          if (final_velocity) {
            safety_.detect_deadlock(seen, i, commands_[i]);
          } else {
            safety_.apply(seen, i, commands_[i]);
          }
        }
      };
      for_each_follower(workspace_.pool.get(), n, block);
    }
  }
  if (sensed) record_true_distances();
  set_plant_velocities();
  prepared_ = true;
}

// The judge's view of what stage 2 computed from seen positions: the nearest follower, its
// distance and overlap, and the nearest obstacle's, from the true positions, so that
// trajectory.csv, the verdicts and the controller-contact count are the true ones.
void Stepper::record_true_distances() {
  const int n = model_.follower_count();
  if (n > 1) true_grid_.build(state_.position, model_.params.R);
  auto block = [&](std::int64_t begin, std::int64_t end) {
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      FollowerCommand& cmd = commands_[i];
      // From the neighbour stage 2 saw nearest: the true nearest is at most as far as it, so the
      // search scans only the cells within that distance.
      const NeighbourGrid::Nearest nearest =
          n > 1 ? true_grid_.nearest(i, cmd.nearest) : NeighbourGrid::Nearest{};
      cmd.nearest = nearest.index;
      cmd.nearest_distance = nearest.distance;
      // A neighbour farther than r_i plus the largest extent cannot overlap: its own extent,
      // a read of a Follower that is rarely in the cache in a large swarm, is not needed.
      const double own = model_.followers[i].extent();
      cmd.contact = nearest.index >= 0 && nearest.distance <= own + max_extent_ &&
                    nearest.distance <= own + model_.followers[nearest.index].extent();
      if (!model_.has_obstacles()) continue;
      cmd.obstacle_contact = false;
      observe_nearest_obstacle(model_, state_, i, cmd);
    }
  };
  for_each_follower(workspace_.pool.get(), n, block);
}

// The state's positions from the plant's bodies: p_i, or for a robot that turns q_i = p_i +
// l_i (cos theta_i, sin theta_i) with theta_i the body's angle.
void Stepper::read_plant() {
  if (!turning_) {
    plant_.read_positions(state_.position);
    return;
  }
  plant_.read_positions(body_);
  plant_.read_headings(state_.heading);
  for (int i = 0; i < model_.follower_count(); ++i) {
    const Robot& robot = model_.followers[i].robot;
    state_.position[i] = robot.turns()
                             ? Vec2(body_[i] + robot.lookahead * heading_vector(state_.heading[i]))
                             : body_[i];
  }
}

// What the plant holds over the step: u_i + w_i. Box2D clips a move above b2_maxTranslation
// silently, so such steps are counted here.
//
// A robot that turns cannot move sideways: the law's u_i is for its controlled point q_i, and
//   v_i = (cos theta, sin theta) . u_i,   omega_i = (-sin theta, cos theta) . u_i / l_i
// is the one (v, omega) that gives q_i' = u_i (q_i' = v e + l omega e_perp, e the heading). The
// body's axle point then moves with v_i e + w_i, so q_i' = u_i + w_i as for a point robot. Over a
// step of dt Box2D moves the axle on the chord and turns the body by omega_i dt; q_i then ends
// within l (omega_i dt)^2 / 2 <= |u_i|^2 dt^2 / (2 l) of q_i + dt (u_i + w_i): the bound the
// safety layer adds to the disturbance (docs/robots.md).
void Stepper::set_plant_velocities() {
  bool clipped = false, turn_clipped = false;
  const double limit = plant_.max_translation_per_step();
  const double turn_limit = plant_.max_rotation_per_step();
  const bool lagged = !state_.actuator_velocity.empty();
  const double a = lag_factor_;
  const bool noisy = model_.actuation.noise > 0;
  if (noisy) {
    actuation_noise_.resize(velocity_.size());
    actuation_noises(model_.actuation, state_.step, actuation_noise_);
  }
  for (std::size_t i = 0; i < velocity_.size(); ++i) {
    if (lagged) {
      // `actuation.lag`: x_k = a x_{k-1} + (1 - a) u_k, committed with the step.
      next_actuator_velocity_[i] = a * state_.actuator_velocity[i] + (1 - a) * commands_[i].input;
      velocity_[i] = next_actuator_velocity_[i] + disturbance_[i];
    } else {
      velocity_[i] = commands_[i].input + disturbance_[i];
    }
    if (noisy) velocity_[i] += actuation_noise_[i];
    Vec2 body_velocity = velocity_[i];
    if (turning_) {
      const Robot& robot = model_.followers[i].robot;
      if (robot.turns()) {
        const Vec2 e = heading_vector(state_.heading[i]);
        const UnicycleCommand command = unicycle_command(e, commands_[i].input, robot.lookahead);
        linear_speed_[i] = command.linear_speed;
        angular_velocity_[i] = command.angular_velocity;
        body_velocity = linear_speed_[i] * e + disturbance_[i];
        const double turn = std::abs(angular_velocity_[i]) * model_.dt;
        max_step_turn_ = std::max(max_step_turn_, turn);
        if (turn > turn_limit) turn_clipped = true;
      }
      body_velocity_[i] = body_velocity;
    }
    const double displacement = body_velocity.norm() * model_.dt;
    max_step_displacement_ = std::max(max_step_displacement_, displacement);
    if (displacement > limit) clipped = true;
  }
  if (clipped) ++clipped_steps_;
  if (turn_clipped) ++clipped_turn_steps_;
  if (!turning_) {
    plant_.set_velocities(velocity_);
    return;
  }
  plant_.set_velocities(body_velocity_);
  plant_.set_angular_velocities(angular_velocity_);
}

void Stepper::advance() {
  if (!prepared_) throw std::logic_error("Stepper::advance: expected prepare() first");
  // Stages 4-5: the plant holds the velocities for dt and reports the contacts of the step.
  plant_.step(model_.dt, state_.step, model_.time_at(state_.step));
  commit();
}

void Stepper::commit() {
  if (!prepared_) throw std::logic_error("Stepper::commit: expected prepare() first");
  // Stage 6: the plant is the integrator; the controller's own state and the safety stage's take
  // the values computed from the snapshot (the second phase of the two-phase step).
  read_plant();
  state_.velocity = velocity_;  // what the plant held over the step (sizes equal: no allocation)
  if (!state_.actuator_velocity.empty()) state_.actuator_velocity = next_actuator_velocity_;
  if (turning_) {
    state_.linear_speed = linear_speed_;
    state_.angular_velocity = angular_velocity_;
  }
  commit_commands(commands_, state_);
  safety_.commit();
  if (safety_.active()) safety_.publish(state_);        // the liveness rule's zones, for the law
  state_.leader_position += model_.dt * leader_input_;  // (2), zero-order hold on u_L
  ++state_.step;
  state_.time = model_.time_at(state_.step);
  if (model_.leader_path && !leader_input_override_) {
    state_.leader_position = model_.leader_path->position(state_.time);  // on the path
  }
  // of step k + 1
  if (own_position_sensor_.active()) own_position_sensor_.measure(state_, state_.own_position);
  if (seen_position_sensor_.active()) seen_position_sensor_.measure(state_, seen_position_);
  prepared_ = false;
}

Snapshot Stepper::snapshot() const {
  return {model_, state_, commands_, leader_input_, plant_.contacts(), disturbance_};
}

Stepper::Outcome Stepper::step(std::span<Monitor* const> monitors,
                               const std::atomic<bool>* stop_requested) {
  Outcome out;
  // Stage 1: inputs.
  if (std::string reason = evaluate_inputs(); !reason.empty()) {
    // Nothing was computed from this state: the final snapshot carries no commands.
    std::fill(commands_.begin(), commands_.end(), FollowerCommand{});
    return {true, RunStatus::failed, std::move(reason)};
  }
  // Stage 2: the nominal controller, and the velocities the plant will hold.
  compute_stages();
  // Stage 3: monitors, before the plant applies anything.
  const Snapshot now = snapshot();
  for (Monitor* m : monitors) {
    std::string reason = m->on_step(now);
    if (!reason.empty() && out.status == RunStatus::completed) {
      out.status = RunStatus::failed;
      out.reason = std::move(reason);
    }
  }
  if (out.status != RunStatus::completed || state_.step == model_.step_count()) {
    out.stop = true;
    return out;
  }
  if (stop_requested != nullptr && stop_requested->load()) {
    return {true, RunStatus::interrupted,
            "interrupted by a signal after step " + std::to_string(state_.step)};
  }
  // Stages 4-6: plant, contacts, commit.
  advance();
  return out;
}

}  // namespace ptnsb
