#include "ptnsb/safety/safety_stage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "ptnsb/safety/nearest_obstacle.hpp"
#include "ptnsb/safety/safe_velocity.hpp"
#include "ptnsb/safety/wheel_limit.hpp"
#include "safety/safety_filter.hpp"

namespace ptnsb {
namespace {

using safety_filter::ConstraintList;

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
  const Vec2 to_target = state.estimate[i] + target_offset(model, state, i) - p_i;
  const double distance = to_target.norm();
  if (!(distance > 0)) return false;
  const double reach = std::min(distance, 4 * p.R);
  const Obstacle path = Obstacle::segment(p_i, p_i + to_target * (reach / distance));
  const double r_i = model.followers[i].extent();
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
  const Vec2 target = state.estimate[i] + target_offset(model, state, i);
  const double r_i = model.followers[i].extent();
  bool near = false;
  model.obstacle_index.for_each_surface_near(
      model.obstacles, target, r_i + kPolygonSkin + reach,
      [&](int, ObstacleShape shape, const SurfacePoint& sp) {
        near = near || sp.distance <= obstacle_contact_distance(shape, r_i) + reach;
      });
  return near;
}

// What every step of follower i's stage reads: the snapshot, the follower's body, its committed
// stage state and the stage's speed bound.
struct FollowerView {
  const Model& model;
  const State& state;
  int i;
  const Vec2& position;  // p_i (q_i for a robot that turns)
  double radius;         // r_i (r_i + l_i for a robot that turns)
  const SafetyFollowerState& now;
  double speed_bound;
  double disturbance;  // the bound the constraints guard against: k_w, plus the arc of turning
  // added to an obstacle's contact distance: safety_margin, with `sensing:` plus the inflation
  // E and less the worst-case adversary's b
  double obstacle_margin;
};

// The speed limit alone (the safety layer off).
void limit_speed(double speed_bound, FollowerCommand& command) {
  const Vec2 limited = saturate_with_priority(command.avoidance, command.input, speed_bound);
  command.saturated = limited != command.input;
  command.input = limited;
}

// The obstacle whose boundary the deadlock rule follows, and p_i's surface point on it.
struct FollowedWall {
  const Obstacle* obstacle = nullptr;  // none: the rule turns the nominal velocity instead
  SurfacePoint surface;
};

// Held at an obstacle, the rule follows its boundary instead of turning. "At" an obstacle means
// within 2 R: (6) holds a follower near the edge of its zone, R. The nearest by gap is followed.
FollowedWall followed_wall(const FollowerView& f) {
  FollowedWall wall;
  if (!f.model.has_obstacles()) return wall;
  const NearestObstacle nearest =
      nearest_obstacle_by_gap(f.model, f.position, f.radius, 2 * f.model.params.R);
  if (nearest.index >= 0) {
    wall.obstacle = &f.model.obstacles[nearest.index];
    wall.surface = nearest.surface;
  }
  return wall;
}

// Boundary following: along the surface (the normal turned a quarter to the right), held about
// midway between contact and R, at the formation behaviour's speed (docs/obstacles.md).
Vec2 boundary_following(const FollowerView& f, const FollowedWall& wall,
                        const FollowerCommand& command) {
  const Parameters& p = f.model.params;
  const double contact = obstacle_contact_distance(*wall.obstacle, f.radius) + p.safety_margin;
  const double hold = 0.5 * (contact + p.R);
  const double drift =
      std::clamp((wall.surface.distance - hold) / std::max(p.R - contact, 1e-6), -1.0, 1.0);
  const Vec2 along = rotate_right(wall.surface.normal, f.now.follow_sense * kQuarterTurn) -
                     drift * wall.surface.normal;
  return std::min(f.speed_bound, command.formation.norm()) * along.normalized();
}

// The sense in which a deadlocked follower will follow the boundary it is held at, fixed for the
// episode: to the right (+1), as every follower did before the liveness rule; with it, towards the
// side the leader is on as the follower estimates it (-1: to the left), since the leader has gone
// that way round or through (a doorway below, the end of a wall above).
double boundary_sense(const FollowerView& f) {
  if (!f.model.params.liveness) return 1.0;
  const FollowedWall wall = followed_wall(f);
  if (wall.obstacle == nullptr) return 1.0;
  const Vec2 right = rotate_right(wall.surface.normal, kQuarterTurn);
  return right.dot(f.state.estimate[f.i] - f.position) >= 0 ? 1.0 : -1.0;
}

// The nominal velocity the constraints are solved around. The deadlock rule: while resolving, the
// nominal velocity is turned to the right. Every follower turns the same way, so a symmetric
// encounter (an antipodal swap) becomes a roundabout instead of a standstill, also with no
// disturbance to break the symmetry. At an obstacle, its boundary is followed instead.
Vec2 deadlock_turn(const FollowerView& f, bool resolving, const FollowedWall& wall,
                   const FollowerCommand& command) {
  if (!resolving) return command.input;
  if (wall.obstacle != nullptr) return boundary_following(f, wall, command);
  return rotate_right(command.input, f.model.params.deadlock_turn);
}

// One half-plane per obstacle that could be reached in one step: d < D + dt (S + k_w) / kappa
// (beyond it every |u| <= S meets the constraint). The follower takes the whole allowance.
void add_obstacle_constraints(const FollowerView& f, const FollowerCommand& command,
                              ConstraintList& constraints) {
  const Model& model = f.model;
  const Parameters& p = model.params;
  if (!model.has_obstacles()) return;
  const double reach_o = f.radius + kPolygonSkin + f.obstacle_margin +
                         model.dt * (f.speed_bound + f.disturbance) / p.safety_gain;
  // The nominal command's (6) looked for obstacles within R of the same snapshot position with the
  // same surface_point(): if it found none (nearest_obstacle < 0), none is within reach_o <= R
  // either, and the query would add nothing.
  if (command.nearest_obstacle < 0 && reach_o <= p.R) return;
  model.obstacle_index.for_each_surface_near(
      model.obstacles, f.position, reach_o, [&](int, ObstacleShape shape, const SurfacePoint& sp) {
        if (!(sp.distance <= reach_o)) return;
        constraints.add(
            obstacle_constraint({.distance = sp.distance,
                                 .normal = sp.normal,
                                 .contact_distance = obstacle_contact_distance(shape, f.radius),
                                 .margin = f.obstacle_margin,
                                 .dt = model.dt,
                                 .disturbance = f.disturbance,
                                 .kappa = p.safety_gain}));
      });
}

// The command and the flags of what the layer did. Returns whether a constraint bound: the layer
// proper changed the command when a neighbour's or an obstacle's half-plane binds (or the deadlock
// rule turned it); the speed disk alone binding is the speed limit.
bool record_solution(const SafeVelocity& safe, bool resolving, double speed_bound,
                     FollowerCommand& command) {
  command.input = safe.velocity;
  const bool constrained = safe.changed && safe.active > 0;
  command.safety_changed = constrained || resolving;
  command.saturated =
      safe.changed && !constrained && safe.velocity.norm() >= 0.999999 * speed_bound;
  command.safety_infeasible = !safe.feasible;
  command.safety_violation = safe.violation;
  return constrained;
}

// The deadlock rule's bookkeeping while it resolves: the window restarts when the turn ends. At an
// obstacle the boundary is followed until the target direction is free: the window is extended
// while the direction to the target (as the follower estimates it) points into the obstacle.
SafetyFollowerState resolving_bookkeeping(const FollowerView& f, const FollowedWall& wall) {
  const Model& model = f.model;
  const double t = f.state.time;
  SafetyFollowerState next = f.now;
  if (wall.obstacle == nullptr) return next;
  if (target_near_obstacle(model, f.state, f.i, 0)) {
    next.resolving_until = t;  // nothing to go round to: stop following now
  } else if (t < f.now.progress_since + (kMaxFollowWindows - 1) * model.params.deadlock_window &&
             target_blocked(model, f.state, f.i, *wall.obstacle)) {
    // (progress_since is the event's time plus one window while resolving.)
    // Still resolving at the next step, t + dt (the test there is time < resolving_until).
    next.resolving_until = std::max(f.now.resolving_until, t + 2 * model.dt);
  }
  return next;
}

// The deadlock rule's progress check, when not resolving; sets command.deadlock_event.
//
// Deadlock: a follower away from its target, held now (a half-plane binds or (6) is active), that
// since its reference time, at least one window ago, neither came closer to its target nor moved,
// both by less than deadlock_speed per second. Net change since the reference is what counts, and
// the reference is kept while the follower is away, held or not at each step: sign() chatter can
// keep a pinned follower jumping back and forth at full speed, in and out of R. The motion test
// spares a follower that is busy but losing ground (one chasing a leader faster than max_speed, or
// pushed through a swarm), whom a turn would only set back.
SafetyFollowerState progress_bookkeeping(const FollowerView& f, bool constrained,
                                         FollowerCommand& command) {
  const Model& model = f.model;
  const Parameters& p = model.params;
  const State& state = f.state;
  const SafetyFollowerState& now = f.now;
  const double error = formation_error(model, state, f.i);
  const double t = state.time;
  SafetyFollowerState next = now;
  const bool away = error > p.convergence_tolerance_or_default();
  // A target inside an obstacle, or within R of one, cannot be reached: (6) holds that follower
  // off it, and it is held, not deadlocked (the check reports such targets, docs/obstacles.md).
  // Asked only once a window has passed: the obstacle query is most of the cost of a held
  // follower's step among obstacles, and the answer matters only then.
  const auto held = [&] {
    return (constrained || command.conflict) &&
           !(model.has_obstacles() && target_near_obstacle(model, state, f.i, p.R));
  };
  const double elapsed = t - now.progress_since;
  const Vec2& estimate = state.estimate[f.i];
  if (!away || std::isinf(now.progress_reference)) {  // formed, or no reference yet
    next.progress_reference = error;
    next.progress_position = f.position;
    next.progress_estimate = estimate;
    next.progress_since = t;
  } else if (elapsed >= p.deadlock_window && held()) {
    const double least = p.deadlock_speed * elapsed;
    // The motion test: in the plane, and from the prescribed time t0 + 3T on also in the leader's
    // frame (as the follower estimates it), whichever moved less. A follower held in a moving swarm
    // (two that stand in each other's way, a lane blocked by one that lags) keeps pace with the
    // leader but not with its slot: in the plane it is busy, and it would be spared for ever.
    // Before t0 + 3T the prescribed-time transient keeps such followers busy on purpose (swarm-1k).
    double moved = (f.position - now.progress_position).norm();
    if (t >= p.prescribed_time(3) - 1e-9 * model.dt) {  // sample times carry round-off
      moved = std::min(
          moved,
          ((f.position - estimate) - (now.progress_position - now.progress_estimate)).norm());
    }
    if (now.progress_reference - error < least && moved < least) {
      command.deadlock_event = true;
      next.resolving_until = t + p.deadlock_window;
      next.follow_sense = boundary_sense(f);
    }
    next.progress_reference = error;
    next.progress_position = f.position;
    next.progress_estimate = estimate;
    next.progress_since = command.deadlock_event ? t + p.deadlock_window : t;
  }
  return next;
}

// The liveness rule (docs/liveness.md)
// ====================================
// Three parts, each read from the committed stage state of the neighbours (what they broadcast),
// so that both sides of every pair decide alike and the step stays two-phase:
//
// 1. (6)'s zone yields. While a follower is held (away from its target, a constraint, (6) from
//    t0 + 3T on, or a hand-over holding it, and making less than half the progress its formation
//    velocity asks for), its yield y grows by dt / yield_time per step, and shrinks back as fast
//    once it is free (nothing within R, nothing binding; in between it stays). The law applies the
//    zone R - y (R - r_ij - margin) (zone_radius()): R is comfort, the sampled-data constraints are
//    the guarantee, and every gap wider than the bodies plus the margin becomes passable.
// 2. Shares by priority (LivenessPriority: steps away from the target, then index). Where
//    either follower of a pair has been held, the higher-priority one takes 1 - kLowerShare of
//    the pair's allowance and the other kLowerShare: the shares still sum to one, which is all
//    the one-step proof uses. The highest-priority follower around moves nearly as if the
//    others stood still.
// 3. Hand-over. A follower in front of a held, higher-priority neighbour, inside the corridor the
//    neighbour's intent sweeps, moves out of the way (ahead and aside, on the side it already is)
//    at the speed bound, and inherits the neighbour's priority for the step: a follower that
//    blocks it in turn gives way to it (priority inheritance, as in PIBT).

// The corridor a follower at `from` (radius `radius`) sweeps along its unit `intent`: ahead of
// it, within `reach`, and nearer its line than the bodies plus `width`.
struct Corridor {
  Vec2 from{0, 0};
  double radius = 0;
  Vec2 intent{0, 0};  // zero: no corridor
  double reach = 0;
  double width = 0;
};

// True if a follower at q (radius r_q) stands in `corridor`.
bool in_corridor(const Corridor& corridor, const Vec2& q, double r_q) {
  const Vec2& intent = corridor.intent;
  if (!(intent.squaredNorm() > 0)) return false;
  const Vec2 rel = q - corridor.from;
  const double along = intent.dot(rel);
  const double lateral = intent.x() * rel.y() - intent.y() * rel.x();
  return along > 0 && along <= corridor.reach &&
         std::abs(lateral) < corridor.radius + r_q + corridor.width;
}

// The unit vector from follower i towards its target as it estimates it (zero at the target).
Vec2 goal_direction(const Model& model, const State& state, int i) {
  const Vec2 to_target = state.estimate[i] + target_offset(model, state, i) - state.position[i];
  const double distance = to_target.norm();
  return distance > 0 ? Vec2(to_target / distance) : Vec2(0, 0);
}

// Out of the way of a follower at `from` heading along unit `intent`: half ahead along the intent
// and half aside, on the side `position` is already on (to the intent's right when exactly on the
// line, the same sense for everyone). Ahead as well as aside, so that where walls leave no side
// to step to (a corridor), the program's projection still moves the blocker on, ahead of the one
// it blocks (PIBT's push).
Vec2 aside_direction(const Vec2& from, const Vec2& intent, const Vec2& position) {
  const Vec2 left(-intent.y(), intent.x());
  const Vec2 side = left.dot(position - from) > 0 ? left : Vec2(-left);
  return (side + intent).normalized();
}

}  // namespace

bool safety_stage_active(const Parameters& p) {
  return p.safety || std::isfinite(p.max_speed);
}

bool safety_stage_active(const Model& model) {
  if (safety_stage_active(model.params)) return true;
  return std::any_of(model.followers.begin(), model.followers.end(),
                     [](const Follower& f) { return f.robot.wheel_limited(); });
}

namespace {

// The speed bound of follower i's commands (before any arc bound): the filter's S, within the
// wheel limit's rhombus for a diff_drive robot (its farthest corner, max(1, 2 l / b) V_w).
double own_speed_bound(const Follower& f, double filter_bound) {
  const WheelLimit wheels(f.robot);
  return wheels.limited() ? std::min(filter_bound, wheels.farthest_corner()) : filter_bound;
}

}  // namespace

namespace {

// The filter settings of the parameters and robots alone, before the imperfections of
// `sensing:` and `actuation:`.
SafetyFilterDef exact_filter_def(const Model& model) {
  const Parameters& p = model.params;
  SafetyFilterDef def{.dt = model.dt,
                      .margin = p.safety_margin,
                      .max_speed = p.max_speed,
                      .k_w = p.k_w,
                      .kappa = p.safety_gain};
  if (!model.has_turning_robots()) return def;
  // Over one step a turning robot's controlled point leaves the chord by at most
  // (e_perp.u)^2 dt^2 / (2 l) (docs/robots.md, (R2)): per unit of dt, at most across_i^2 dt /
  // (2 l_i), one more disturbance the constraints guard against, the same for every pair (the
  // largest).
  const double filter_bound = filter_speed_bound(def);
  double arc = 0;
  for (const Follower& f : model.followers) {
    const Robot& robot = f.robot;
    if (!robot.turns()) continue;
    // (R2) is in the command across the heading: within S_i, and within the rhombus's corner
    // across it, 2 l V_w / b, for a diff_drive robot.
    double across = own_speed_bound(f, filter_bound);
    if (const WheelLimit wheels(robot); wheels.limited()) {
      across = std::min(across, wheels.across_corner());
    }
    arc = std::max(arc, across * across * model.dt / (2 * robot.lookahead));
  }
  def.k_w += arc;
  return def;
}

}  // namespace

double body_speed_bound(const Model& model) {
  return command_speed_bound(model) + model.params.k_w + model.actuation.noise;
}

double sensing_inflation(const Model& model) {
  const Sensing& s = model.sensing;
  if (!s.inflate || !senses_neighbours(s, model.dt)) return 0;
  const double bound = sensing_error_bound(s, model.dt, body_speed_bound(model));
  if (std::isfinite(bound)) return bound;
  // An unbounded Gaussian has no bound (the check warns): the delay's part alone.
  Sensing delay_only = s;
  delay_only.position_noise = PositionNoise{};
  return sensing_error_bound(delay_only, model.dt, body_speed_bound(model));
}

double worst_case_sensing_error(const Model& model) {
  const PositionNoise& noise = model.sensing.position_noise;
  return noise.kind == PositionNoise::Kind::worst_case && noise.active() ? noise.bound : 0.0;
}

SafetyFilterDef safety_filter_def(const Model& model) {
  SafetyFilterDef def = exact_filter_def(model);
  // The actuation's velocity error is one more disturbance on top of every command.
  if (model.actuation.noise > 0) def.k_w += model.actuation.noise;
  // Each end of a pair is seen within E of where it is (noise and delay): the pair keeps 2 E more.
  // The worst-case adversary sees every distance b too long at each end, 2 b for a pair; the
  // constraint reads the distance only as d - D, so that is D 2 b shorter.
  if (senses_neighbours(model.sensing, model.dt)) {
    def.margin += 2 * (sensing_inflation(model) - worst_case_sensing_error(model));
  }
  return def;
}

double command_speed_bound(const Model& model) {
  const Parameters& p = model.params;
  if (!safety_stage_active(model)) return kInfinity;
  SafetyFilterDef def = exact_filter_def(model);
  def.k_w = p.k_w;  // S is what Box2D allows less the disturbance proper
  const double filter_bound =
      p.safety || std::isfinite(p.max_speed) ? filter_speed_bound(def) : kInfinity;
  if (!model.has_turning_robots()) return filter_bound;
  double bound = 0;
  for (const Follower& f : model.followers) {
    bound = std::max(bound, own_speed_bound(f, filter_bound));
  }
  return bound;
}

double safety_reach(const Model& model, double speed_bound) {
  const SafetyFilterDef def = safety_filter_def(model);
  if (!model.params.liveness) return filter_reach(def, model.max_radius(), speed_bound);
  // The lower share: its band is 1 / (2 kLowerShare) times the even split's.
  return 2 * model.max_radius() + def.margin +
         def.dt * (speed_bound + def.k_w) / (kLowerShare * def.kappa);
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

SafetyStage::SafetyStage(const Model& model)
    : model_(model),
      active_(safety_stage_active(model)),
      speed_bound_(command_speed_bound(model)),
      reach_(safety_reach(model, speed_bound_)),
      filter_(safety_filter_def(model)),
      obstacle_margin_(model.params.safety_margin),
      lag_factor_(lag_factor(model.actuation, model.dt)),
      messages_(model) {
  if (senses_neighbours(model.sensing, model.dt)) {
    obstacle_margin_ += sensing_inflation(model) - worst_case_sensing_error(model);
  }
  radii_.reserve(model.followers.size());
  for (const Follower& f : model.followers) radii_.push_back(f.extent());
  current_.reserve(model.followers.size());
  for (const Follower& f : model.followers) {
    const int i = static_cast<int>(current_.size());
    SafetyFollowerState& s = current_.emplace_back();
    s.progress_position = f.controlled_start();
    s.progress_estimate = f.initial_estimate;
    s.progress_since = model.params.t0;
    s.priority.origin = s.priority.self = i;
  }
  next_ = current_;
  if (messages_.active()) {
    peers_.resize(model.followers.size());
    next_peers_.resize(model.followers.size());
    granted_.resize(model.followers.size());
  }
}

void SafetyStage::publish(State& state) const {
  state.zone_yield.resize(current_.size());
  for (std::size_t i = 0; i < current_.size(); ++i) state.zone_yield[i] = current_[i].zone_yield;
}

void SafetyStage::prepare(const State& state) {
  if (model_.params.safety) safety_filter::build_grid(grid_, state.position, reach_);
}

namespace {

// `actuation.lag`: the body moves at x' + w + noise with x' = a x + (1 - a) u, so each half-plane
// n.v >= b that the proof needs of the velocity held is one on the command,
// n.u >= (b - a n.x) / (1 - a): still linear in u (docs/imperfect-information.md).
void constrain_lagged_velocity(double a, const Vec2& actuator_velocity,
                               ConstraintList& constraints) {
  for (HalfPlane& h : constraints.edit()) {
    h.offset = (h.offset - a * h.normal.dot(actuator_velocity)) / (1 - a);
  }
}

// The speed limit and a diff_drive robot's wheel limit alone (the safety layer off).
void limit_speed_and_wheels(double speed_bound, const WheelLimit& wheels,
                            FollowerCommand& command) {
  limit_speed(speed_bound, command);
  if (wheels.limited()) {
    const Vec2 limited = wheels.saturate_with_priority(command.avoidance, command.input);
    command.saturated = command.saturated || limited != command.input;
    command.input = limited;
  }
}

// Follower i's view of its neighbours' liveness broadcasts when they travel over a network
// (LivenessMessages): its committed records of them, sorted by neighbour, and the records and
// grants of this step.
struct PeerView {
  const LivenessMessages& messages;
  std::span<const PeerRecord> committed;
  std::vector<PeerRecord>& next;
  std::vector<int>& granted;  // the neighbours granted a lease with this step's broadcast
};

// What follower i gives way to: the neighbour (-1: none) and its broadcast as i holds it.
struct YieldTo {
  int neighbour = -1;
  LivenessBroadcast broadcast;
};

LivenessBroadcast broadcast_of(const SafetyFollowerState& s) {
  return {.priority = s.priority, .held_time = s.held_time, .intent = s.intent};
}

// The records i keeps of neighbours out of reach this step: those whose lease, granted or held,
// has not expired (a granted one binds when the neighbour comes back). Then sorted by neighbour.
void carry_live_leases(std::span<const PeerRecord> committed, long now,
                       std::vector<PeerRecord>& next) {
  std::sort(next.begin(), next.end(),
            [](const PeerRecord& a, const PeerRecord& b) { return a.neighbour < b.neighbour; });
  const std::size_t visited = next.size();
  for (const PeerRecord& r : committed) {
    if (r.granted_until < now && r.lease_until < now) continue;
    const auto end = next.begin() + static_cast<std::ptrdiff_t>(visited);
    const auto at = std::lower_bound(
        next.begin(), end, r.neighbour,
        [](const PeerRecord& a, int neighbour) { return a.neighbour < neighbour; });
    if (at == end || at->neighbour != r.neighbour) next.push_back(r);
  }
  std::inplace_merge(
      next.begin(), next.begin() + static_cast<std::ptrdiff_t>(visited), next.end(),
      [](const PeerRecord& a, const PeerRecord& b) { return a.neighbour < b.neighbour; });
}

// The neighbours' half-planes: the core safe_commands() runs too
// (ptnsb/safety/safe_commands.hpp). With the liveness rule, each pair's share comes from the
// priorities (the committed ones, or over a network the leases of `peers`), and the same pass
// finds the held neighbour whose way i stands in.
YieldTo add_neighbour_half_planes(const FollowerView& f,
                                  const safety_filter::NeighbourQuery& neighbours,
                                  std::span<const SafetyFollowerState> committed, PeerView* peers,
                                  ConstraintList& constraints) {
  if (!f.model.params.liveness) {
    safety_filter::add_neighbour_constraints(neighbours, constraints);
    return {};
  }
  const int i = f.i;
  const long step = f.state.step;
  const SafetyFollowerState& now = f.now;
  const SafetyFilterDef& filter = neighbours.filter;
  const double width = filter_reach(filter, 0, f.speed_bound) - filter.margin;
  YieldTo yield_to;
  const auto share_of = [&](int j) {
    if (peers != nullptr) return LivenessMessages::share(peers->next.back(), step);
    if (!(std::max(now.held_time, committed[j].held_time) > 0)) return 0.5;
    return now.priority.outranks(committed[j].priority) ? 1.0 - kLowerShare : kLowerShare;
  };
  // What i holds of j: its committed state, or over a network what was delivered (after this
  // step's arrivals), with i's lease to it granted or renewed.
  const auto heard_of = [&](int j) -> std::optional<LivenessBroadcast> {
    const auto at = std::lower_bound(
        peers->committed.begin(), peers->committed.end(), j,
        [](const PeerRecord& a, int neighbour) { return a.neighbour < neighbour; });
    PeerRecord& record = peers->next.emplace_back();
    if (at != peers->committed.end() && at->neighbour == j) record = *at;
    record.neighbour = j;
    peers->messages.receive(i, j, step, neighbours.positions[j], f.position, record);
    if (record.heard_step < 0) return std::nullopt;
    const LivenessBroadcast heard = LivenessMessages::heard_now(record, step);
    if (peers->messages.broadcasts(step) && std::max(now.held_time, heard.held_time) > 0 &&
        heard.priority.outranks(now.priority)) {
      peers->messages.grant(record, step, peers->granted);
    }
    return heard;
  };
  const auto visit = [&](int j, double) {
    const std::optional<LivenessBroadcast> other =
        peers != nullptr ? heard_of(j) : std::optional(broadcast_of(committed[j]));
    if (!other) return;  // nothing heard of it: no hand-over to it
    // Never to a priority that is i's own, handed on: a copy a step old outranks its origin once
    // the origin has arrived (its count restarts), and the two would give way to each other.
    if (other->priority.origin == i) return;
    if (!(other->held_time > 0) || !other->priority.outranks(now.priority)) return;
    if (yield_to.neighbour >= 0 && !other->priority.outranks(yield_to.broadcast.priority)) return;
    const Corridor corridor{.from = neighbours.positions[j],
                            .radius = neighbours.radii[j],
                            .intent = other->intent,
                            .reach = neighbours.reach,
                            .width = filter.margin + width};
    if (in_corridor(corridor, f.position, f.radius))
      yield_to = {.neighbour = j, .broadcast = *other};
  };
  safety_filter::add_shared_neighbour_constraints(neighbours, share_of, visit, constraints);
  if (peers != nullptr) carry_live_leases(peers->committed, step, peers->next);
  return yield_to;
}

// The program within a diff_drive robot's wheel limit: the rhombus's four sides join the
// constraints, and a velocity the program could not make feasible is scaled into it (the wheels
// cannot exceed it; the least violation of the rest is what the layer reports).
SafeVelocity solve_within_wheels(const WheelLimit& wheels, ConstraintList& constraints,
                                 const Vec2& nominal, double speed_bound) {
  if (!wheels.limited()) return solve_safe_velocity(constraints.view(), nominal, speed_bound);
  const std::size_t neighbour_and_obstacle_count = constraints.view().size();
  for (const HalfPlane& side : wheels.sides()) constraints.add(side);
  SafeVelocity safe = solve_safe_velocity(constraints.view(), nominal, speed_bound);
  // The wheel limit binding is a speed limit, not a constraint holding the follower: only the
  // neighbours' and obstacles' half-planes count as active, counted as the solver counts.
  const auto held_by = constraints.view().first(neighbour_and_obstacle_count);
  const Vec2 before = safe.velocity;
  safe.velocity = wheels.scale_into(safe.velocity);
  if (!safe.feasible && safe.velocity != before) {
    // Scaled into the rhombus: the violation is the one the applied velocity has.
    double violation = 0;
    for (const HalfPlane& h : held_by) {
      violation = std::max(violation, h.offset - h.normal.dot(safe.velocity));
    }
    safe.violation = violation;
  }
  if (safe.feasible) safe.active = count_binding(held_by, safe.velocity);
  return safe;
}

// What follower i's step did, for the liveness rule's bookkeeping.
struct LivenessStep {
  const FollowerCommand& command;
  const Vec2& velocity;  // the applied velocity
  bool constrained = false;
  const YieldTo& yield_to;  // the neighbour i gives way to, and its priority as i holds it
  Vec2 aside{0, 0};         // the direction it moves out of the way in
};

// The liveness rule's next stage state of follower i: its zone's yield, intent, held time and
// priority (docs/liveness.md).
void liveness_bookkeeping(const FollowerView& f, const LivenessStep& step,
                          SafetyFollowerState& next) {
  const Model& model = f.model;
  const Parameters& p = model.params;
  const State& state = f.state;
  const SafetyFollowerState& now = f.now;
  const int i = f.i;
  const FollowerCommand& command = step.command;
  const bool yielding = step.yield_to.neighbour >= 0;
  const double error = formation_error(model, state, i);
  const bool away = error > p.convergence_tolerance_or_default();
  const Vec2 goal = goal_direction(model, state, i);
  const double wanted = std::min(f.speed_bound, command.formation.norm());
  // Held by (6) alone counts only from the prescribed time t0 + 3T on: before it, (6) steering a
  // follower off its straight path is the paper's transient, which Theorem 1 lets converge by
  // t0 + 3T (the paper scenes stay bit-identical with the layer on).
  const bool by_zone = command.conflict && state.time >= p.prescribed_time(3) - 1e-9 * model.dt;
  const bool held =
      away && (step.constrained || yielding || by_zone) && step.velocity.dot(goal) < 0.5 * wanted;
  // Free: nothing within R that the zone could apply to, no constraint binding, not giving way.
  // Only then does the zone grow back; in between (within R but making progress) it stays, so
  // that a pair chattering at the edge of each other's zone still yields.
  const bool free = !(command.nearest_distance <= p.R) && command.nearest_obstacle < 0 &&
                    !step.constrained && !yielding;
  const double grow = model.dt / p.yield_time;
  next.zone_yield = std::clamp(now.zone_yield + (held ? grow : free ? -grow : 0.0), 0.0, 1.0);
  next.intent = yielding ? step.aside : goal;
  // Both restart only at the target.
  next.held_time = away ? now.held_time + (held ? model.dt : 0.0) : 0.0;
  next.away_steps = away ? now.away_steps + 1 : 0;
  const LivenessPriority own{.away_steps = next.away_steps, .origin = i, .depth = 0, .self = i};
  next.priority = own;
  if (yielding) {
    LivenessPriority inherited = step.yield_to.broadcast.priority;
    ++inherited.depth;
    inherited.self = i;
    if (inherited.outranks(own)) next.priority = inherited;
  }
}

}  // namespace

void SafetyStage::apply(const State& state, int i, FollowerCommand& command) {
  if (!active_) return;
  const WheelLimit wheels(model_.followers[i].robot, model_.followers[i].robot.turns()
                                                         ? heading_vector(state.heading[i])
                                                         : Vec2(1, 0));
  if (!model_.params.safety) {
    limit_speed_and_wheels(speed_bound_, wheels, command);
    return;
  }
  const Parameters& p = model_.params;
  const SafetyFollowerState& now = current_[i];
  const FollowerView f{.model = model_,
                       .state = state,
                       .i = i,
                       .position = state.position[i],
                       .radius = model_.followers[i].extent(),
                       .now = now,
                       .speed_bound = speed_bound_,
                       .disturbance = filter_.k_w,
                       .obstacle_margin = obstacle_margin_};
  const bool resolving = state.time < now.resolving_until;
  const FollowedWall wall = resolving ? followed_wall(f) : FollowedWall{};
  ConstraintList constraints;
  const safety_filter::NeighbourQuery neighbours{.grid = grid_,
                                                 .positions = state.position,
                                                 .radii = radii_,
                                                 .filter = filter_,
                                                 .i = i,
                                                 .reach = reach_};
  std::optional<PeerView> peers;
  if (messages_.active()) {
    next_peers_[i].clear();
    granted_[i].clear();
    peers.emplace(PeerView{.messages = messages_,
                           .committed = peers_[i],
                           .next = next_peers_[i],
                           .granted = granted_[i]});
  }
  const YieldTo yield_to =
      add_neighbour_half_planes(f, neighbours, current_, peers ? &*peers : nullptr, constraints);
  add_obstacle_constraints(f, command, constraints);
  if (!state.actuator_velocity.empty()) {
    constrain_lagged_velocity(lag_factor_, state.actuator_velocity[i], constraints);
  }
  const bool yielding = yield_to.neighbour >= 0;
  Vec2 aside{0, 0};
  Vec2 nominal = deadlock_turn(f, resolving, wall, command);
  if (yielding) {
    aside =
        aside_direction(state.position[yield_to.neighbour], yield_to.broadcast.intent, f.position);
    // At the formation's speed, at least R per yield_time (a follower at its target has almost
    // none), within the speed bound: with a limit of 1 m/s that is the limit; with a vast one
    // (1e300 means none binds) never a speed Box2D would clip.
    const double speed =
        std::min(speed_bound_, std::max(command.formation.norm(), p.R / p.yield_time));
    nominal = speed * aside;
  }
  const SafeVelocity safe = solve_within_wheels(wheels, constraints, nominal, speed_bound_);
  const bool constrained = record_solution(safe, resolving || yielding, speed_bound_, command);
  if (wheels.limited() && safe.changed && !constrained) {
    command.saturated = wheels.usage(safe.velocity) >= 0.999999;
  }
  next_[i] =
      resolving ? resolving_bookkeeping(f, wall) : progress_bookkeeping(f, constrained, command);
  if (p.liveness) {
    liveness_bookkeeping(f,
                         {.command = command,
                          .velocity = safe.velocity,
                          .constrained = constrained,
                          .yield_to = yield_to,
                          .aside = aside},
                         next_[i]);
    if (messages_.active() && messages_.broadcasts(state.step)) {
      messages_.publish(i, state.step, broadcast_of(next_[i]), granted_[i]);
    }
  }
}

void SafetyStage::detect_deadlock(const State& state, int i, FollowerCommand& command) {
  const FollowerView f{.model = model_,
                       .state = state,
                       .i = i,
                       .position = state.position[i],
                       .radius = model_.followers[i].extent(),
                       .now = current_[i],
                       .speed_bound = speed_bound_,
                       .disturbance = filter_.k_w,
                       .obstacle_margin = obstacle_margin_};
  next_[i] = progress_bookkeeping(f, command.safety_changed, command);
}

void SafetyStage::commit() {
  current_ = next_;
  if (messages_.active()) std::swap(peers_, next_peers_);
}

}  // namespace ptnsb
