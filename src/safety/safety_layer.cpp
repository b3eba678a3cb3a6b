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
  command.safety_changed = safe.changed || resolving;
  command.safety_infeasible = !safe.feasible;
  command.safety_violation = safe.violation;

  // Deadlock: held still by the layer, away from the target, for longer than the window.
  const double error = formation_error(model, state, i);
  const bool held = safe.changed && error > p.convergence_tolerance_or_default() &&
                    safe.velocity.norm() < p.deadlock_speed;
  command.next_stalled_time = held && !resolving ? state.stalled_time[i] + model.dt : 0.0;
  command.next_resolving_until = state.resolving_until[i];
  if (command.next_stalled_time >= p.deadlock_window) {
    command.deadlock_event = true;
    command.next_resolving_until = state.time + p.deadlock_window;
    command.next_stalled_time = 0;
  }
}

}  // namespace ptnsb
