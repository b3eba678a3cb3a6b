#include "ptnsb/safety/safety_layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {
namespace {

// Neighbours within reach that get a constraint on the stack; more spill into a per-thread buffer.
constexpr std::size_t kStackConstraints = 32;
constexpr double kQuarterTurn = 1.5707963267948966;  // pi / 2
// Boundary following lasts at most this many deadlock windows from the event: a follower among
// many obstacles (a pillar field) could otherwise find its path blocked by some obstacle for ever.
constexpr double kMaxFollowWindows = 8;

// True if the straight path from follower i towards its target (as it estimates it), over the
// next min(|error|, 4 R), comes within contact distance plus the margin of the obstacle it
// follows, or of one joined to it (a gap narrower than the follower): the boundary-following rule
// goes on while it does.
bool target_blocked(const Model& model, const State& state, int i, const Obstacle& followed) {
  const Parameters& p = model.params;
  const Vec2& p_i = state.position[i];
  const Vec2 to_target = state.estimate[i] + model.followers[i].offset - p_i;
  const double distance = to_target.norm();
  if (!(distance > 0)) return false;
  const double reach = std::min(distance, 4 * p.R);
  const Obstacle path = Obstacle::segment(p_i, p_i + to_target * (reach / distance));
  const double r_i = model.followers[i].radius;
  const double slack = r_i + kPolygonSkin + p.safety_margin;
  bool blocked = false;
  model.obstacle_index.for_each_near(
      p_i + to_target * (0.5 * reach / distance), 0.5 * reach + slack, [&](int k) {
        const Obstacle& o = model.obstacles[k];
        if (blocked ||
            obstacle_gap(path, o) >= obstacle_contact_distance(o, r_i) + p.safety_margin) {
          return;
        }
        // Only the followed obstacle, or one joined to it by a gap the follower cannot pass:
        // the boundary being followed. Another obstacle further on (a pillar field) is for a
        // later encounter.
        blocked = &o == &followed || obstacle_gap(o, followed) < 2 * slack;
      });
  return blocked;
}

// True if follower i's target (as it estimates it) lies within `reach` of an obstacle's surface
// beyond the follower's contact distance: with reach 0, inside or touching (nowhere to go); with
// reach R, in (6)'s zone, where (6) itself holds the follower off its target (a held follower,
// not a deadlocked one).
bool target_near_obstacle(const Model& model, const State& state, int i, double reach) {
  const Vec2 target = state.estimate[i] + model.followers[i].offset;
  const double r_i = model.followers[i].radius;
  bool near = false;
  model.obstacle_index.for_each_surface_near(
      model.obstacles, target, r_i + kPolygonSkin + reach,
      [&](int, ObstacleShape shape, const SurfacePoint& sp) {
        near = near || sp.distance <= obstacle_contact_distance(shape, r_i) + reach;
      });
  return near;
}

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
  const Vec2& p_i = state.position[i];
  const double r_i = model.followers[i].radius;
  // Held at an obstacle (the nearest within 2 R), the rule follows the
  // obstacle's boundary in a fixed sense instead: along the surface (the normal turned a quarter
  // to the right), held about midway between contact and R, at the formation behaviour's speed
  // (docs/obstacles.md).
  // "At" an obstacle means within 2 R: (6) holds a follower near the edge of its zone, R.
  const Obstacle* obstacle = nullptr;
  SurfacePoint wall;
  if (resolving && model.has_obstacles()) {
    double best = kInfinity;
    int nearest = -1;
    model.obstacle_index.for_each_surface_near(
        model.obstacles, p_i, 2 * p.R, [&](int k, ObstacleShape shape, const SurfacePoint& sp) {
          const double gap = sp.distance - obstacle_contact_distance(shape, r_i);
          if (sp.distance <= 2 * p.R && (gap < best || (gap == best && k < nearest))) {
            best = gap;
            nearest = k;
            wall = sp;
          }
        });
    if (nearest >= 0) obstacle = &model.obstacles[nearest];
  }
  const bool at_obstacle = obstacle != nullptr;
  const Vec2 requested = command.input;
  Vec2 nominal = requested;
  if (resolving && at_obstacle) {
    const double contact = obstacle_contact_distance(*obstacle, r_i) + p.safety_margin;
    const double hold = 0.5 * (contact + p.R);
    const double drift =
        std::clamp((wall.distance - hold) / std::max(p.R - contact, 1e-6), -1.0, 1.0);
    const Vec2 along = rotate_right(wall.normal, kQuarterTurn) - drift * wall.normal;
    nominal = std::min(speed_bound, command.formation.norm()) * along.normalized();
  } else if (resolving) {
    nominal = rotate_right(requested, p.deadlock_turn);
  }

  // One half-plane per neighbour that could reach follower i in one step.
  std::array<HalfPlane, kStackConstraints> on_stack;
  thread_local std::vector<HalfPlane> spill;
  spill.clear();
  std::size_t count = 0;
  auto add = [&](const HalfPlane& h) {
    if (count < on_stack.size()) {
      on_stack[count] = h;
    } else {
      if (count == on_stack.size()) spill.assign(on_stack.begin(), on_stack.end());
      spill.push_back(h);
    }
    ++count;
  };
  grid.for_each_within(i, reach, [&](int j, double) {
    const HalfPlane h = pair_constraint(p_i, state.position[j], r_i, model.followers[j].radius,
                                        p.safety_margin, model.dt, p.k_w, i, j, p.safety_gain);
    add(h);
  });
  // One half-plane per obstacle that could be reached in one step: d < D + dt (S + k_w) / kappa
  // (beyond it every |u| <= S meets the constraint). The follower takes the whole allowance.
  const double reach_o =
      r_i + kPolygonSkin + p.safety_margin + model.dt * (speed_bound + p.k_w) / p.safety_gain;
  // The nominal command's (6) looked for obstacles within R of the same snapshot position with the
  // same surface_point(): if it found none (nearest_obstacle < 0), none is within reach_o <= R
  // either, and the query would add nothing.
  const bool none_near = command.nearest_obstacle < 0 && reach_o <= p.R;
  if (model.has_obstacles() && !none_near) {
    model.obstacle_index.for_each_surface_near(
        model.obstacles, p_i, reach_o, [&](int, ObstacleShape shape, const SurfacePoint& sp) {
          if (!(sp.distance <= reach_o)) return;
          add(obstacle_constraint(sp.distance, sp.normal, obstacle_contact_distance(shape, r_i),
                                  p.safety_margin, model.dt, p.k_w, p.safety_gain));
        });
  }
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

  // Deadlock: a follower away from its target, held now (a half-plane binds or (6) is active),
  // that since its reference time, at least one window ago, neither came closer to its target nor
  // moved, both by less than deadlock_speed per second. Net change since the reference is what
  // counts, and the reference is kept while the follower is away, held or not at each step: sign()
  // chatter can keep a pinned follower jumping back and forth at full speed, in and out of R. The
  // motion test spares a follower that is busy but losing ground (one chasing a leader faster than
  // max_speed, or pushed through a swarm), whom a turn would only set back.
  const double error = formation_error(model, state, i);
  const double t = state.time;
  command.next_progress_reference = state.progress_reference[i];
  command.next_progress_position = state.progress_position[i];
  command.next_progress_estimate = state.progress_estimate[i];
  command.next_progress_since = state.progress_since[i];
  command.next_resolving_until = state.resolving_until[i];
  if (resolving) {
    // At an obstacle the boundary is followed until the target direction is free: the window is
    // extended while the direction to the target (as the follower estimates it) points into the
    // obstacle.
    if (at_obstacle && target_near_obstacle(model, state, i, 0)) {
      command.next_resolving_until = t;  // nothing to go round to: stop following now
    } else if (at_obstacle &&
               t < state.progress_since[i] + (kMaxFollowWindows - 1) * p.deadlock_window &&
               target_blocked(model, state, i, *obstacle)) {
      // (progress_since is the event's time plus one window while resolving.)
      // Still resolving at the next step, t + dt (the test there is time < resolving_until).
      command.next_resolving_until = std::max(state.resolving_until[i], t + 2 * model.dt);
    }
    return;  // the window restarts when the turn ends
  }
  const bool away = error > p.convergence_tolerance_or_default();
  // A target inside an obstacle, or within R of one, cannot be reached: (6) holds that follower
  // off it, and it is held, not deadlocked (the check reports such targets, docs/obstacles.md).
  // Asked only once a window has passed: the obstacle query is most of the cost of a held
  // follower's step among obstacles, and the answer matters only then.
  const auto held = [&] {
    return (constrained || command.conflict) &&
           !(model.has_obstacles() && target_near_obstacle(model, state, i, p.R));
  };
  const double elapsed = t - state.progress_since[i];
  const Vec2& estimate = state.estimate[i];
  if (!away || std::isinf(state.progress_reference[i])) {  // formed, or no reference yet
    command.next_progress_reference = error;
    command.next_progress_position = p_i;
    command.next_progress_estimate = estimate;
    command.next_progress_since = t;
  } else if (elapsed >= p.deadlock_window && held()) {
    const double least = p.deadlock_speed * elapsed;
    // The motion test: in the plane, and from the prescribed time t0 + 3T on also in the leader's
    // frame (as the follower estimates it), whichever moved less. A follower held in a moving swarm
    // (two that stand in each other's way, a lane blocked by one that lags) keeps pace with the
    // leader but not with its slot: in the plane it is busy, and it would be spared for ever.
    // Before t0 + 3T the prescribed-time transient keeps such followers busy on purpose (swarm-1k).
    double moved = (p_i - state.progress_position[i]).norm();
    if (t >= p.prescribed_time(3) - 1e-9 * model.dt) {  // sample times carry round-off
      moved = std::min(
          moved,
          ((p_i - estimate) - (state.progress_position[i] - state.progress_estimate[i])).norm());
    }
    if (state.progress_reference[i] - error < least && moved < least) {
      command.deadlock_event = true;
      command.next_resolving_until = t + p.deadlock_window;
    }
    command.next_progress_reference = error;
    command.next_progress_position = p_i;
    command.next_progress_estimate = estimate;
    command.next_progress_since = command.deadlock_event ? t + p.deadlock_window : t;
  }
}

}  // namespace ptnsb
