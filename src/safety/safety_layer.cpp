#include "ptnsb/safety/safety_layer.hpp"

#include <array>
#include <cmath>
#include <vector>

#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {
namespace {

// Neighbours within reach that get a constraint on the stack; more spill into a per-thread buffer.
constexpr std::size_t kStackConstraints = 32;

}  // namespace

bool safety_stage_active(const Parameters& p) {
  return p.safety || std::isfinite(p.max_speed);
}

double command_speed_bound(const Model& model) {
  const Parameters& p = model.params;
  if (std::isfinite(p.max_speed)) return p.max_speed;
  if (!p.safety) return kInfinity;
  return std::max(0.0, kMaxTranslationPerStep / model.dt - p.k_w);
}

double safety_reach(const Model& model, double speed_bound) {
  const Parameters& p = model.params;
  return 2 * model.max_radius() + p.safety_margin +
         2 * model.dt * (speed_bound + p.k_w) / p.safety_gain;
}

Vec2 saturate_with_priority(const Vec2& avoidance, const Vec2& total, double max_speed) {
  if (!(total.norm() > max_speed)) return total;
  const double a = avoidance.norm();
  if (a >= max_speed) return avoidance * (max_speed / a);
  // |avoidance + s f| = S for the largest s in [0, 1]: the positive root of a quadratic in s.
  const Vec2 f = total - avoidance;
  const double ff = f.squaredNorm(), af = avoidance.dot(f);
  const double s = (-af + std::sqrt(af * af + ff * (max_speed * max_speed - a * a))) / ff;
  return avoidance + std::clamp(s, 0.0, 1.0) * f;
}

void apply_safety_stage(const Model& model, const State& state, const NeighbourGrid& grid,
                        double speed_bound, double reach, int i, FollowerCommand& command) {
  const Parameters& p = model.params;
  if (!p.safety) {
    const Vec2 limited = saturate_with_priority(command.avoidance, command.input, speed_bound);
    command.saturated = limited != command.input;
    command.input = limited;
    return;
  }
  // The deadlock rule: while resolving, the nominal velocity is turned to the right. Every
  // follower turns the same way, so a symmetric encounter (an antipodal swap) becomes a
  // roundabout instead of a standstill, also with no disturbance to break the symmetry.
  const bool resolving = state.time < state.resolving_until[i];
  const Vec2 nominal = resolving ? rotate_right(command.input, p.deadlock_turn) : command.input;

  // One half-plane per neighbour that could reach follower i in one step.
  std::array<HalfPlane, kStackConstraints> on_stack;
  thread_local std::vector<HalfPlane> spill;
  spill.clear();
  std::size_t count = 0;
  const Vec2& p_i = state.position[i];
  const double r_i = model.followers[i].radius;
  grid.for_each_within(i, reach, [&](int j, double) {
    const HalfPlane h = pair_constraint(p_i, state.position[j], r_i, model.followers[j].radius,
                                        p.safety_margin, model.dt, p.k_w, i, j, p.safety_gain);
    if (count < on_stack.size()) {
      on_stack[count] = h;
    } else {
      if (count == on_stack.size()) spill.assign(on_stack.begin(), on_stack.end());
      spill.push_back(h);
    }
    ++count;
  });
  const std::span<const HalfPlane> constraints =
      count <= on_stack.size() ? std::span<const HalfPlane>(on_stack.data(), count)
                               : std::span<const HalfPlane>(spill);
  const SafeVelocity safe = solve_safe_velocity(constraints, nominal, speed_bound);
  command.input = safe.velocity;
  // The layer proper changed the command when a neighbour's half-plane binds (or the deadlock
  // rule turned it); the speed disk alone binding is the speed limit.
  const bool constrained = safe.changed && safe.active > 0;
  command.safety_changed = constrained || resolving;
  command.saturated =
      safe.changed && !constrained && safe.velocity.norm() >= 0.999999 * speed_bound;
  command.safety_infeasible = !safe.feasible;
  command.safety_violation = safe.violation;

  // Deadlock: a follower away from its target that, since its reference time (at least one
  // window ago), came closer to it by less than deadlock_speed per second, and is held by a
  // constraint or by (6) now. Net progress since the reference, not the speed of one step, is what
  // counts, and the reference is kept while the follower is away from its target whether or not it
  // is held at every step: sign() chatter can keep a pinned follower jumping back and forth at
  // full speed, in and out of R, which a window restarted at every free step would never catch.
  const double error = formation_error(model, state, i);
  const double t = state.time;
  command.next_progress_reference = state.progress_reference[i];
  command.next_progress_since = state.progress_since[i];
  command.next_resolving_until = state.resolving_until[i];
  if (resolving) return;  // the window restarts when the turn ends
  const bool away = error > p.convergence_tolerance_or_default();
  const bool held = constrained || command.conflict;
  const double elapsed = t - state.progress_since[i];
  if (!away || std::isinf(state.progress_reference[i])) {  // formed, or no reference yet
    command.next_progress_reference = error;
    command.next_progress_since = t;
  } else if (held && elapsed >= p.deadlock_window) {
    if (state.progress_reference[i] - error < p.deadlock_speed * elapsed) {
      command.deadlock_event = true;
      command.next_resolving_until = t + p.deadlock_window;
    }
    command.next_progress_reference = error;
    command.next_progress_since = command.deadlock_event ? t + p.deadlock_window : t;
  }
}

}  // namespace ptnsb
