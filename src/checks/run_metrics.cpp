#include "ptnsb/checks/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/controller/scale.hpp"
#include "ptnsb/controller/wayfinding.hpp"
#include "ptnsb/safety/wheel_limit.hpp"

namespace ptnsb {
namespace {

// The smallest s in (0, span] at which a target that starts at offset `a` from the follower's
// start and moves at the leader's velocity `u` is within reach: |a + s u| <= reach + speed s,
// `reach` being speed (t - t0) + tolerance at the interval's start. Squared (both sides are >= 0
// for s >= 0): q(s) = (|u|^2 - speed^2) s^2 + 2 (a.u - reach speed) s + |a|^2 - reach^2 <= 0,
// with q(0) > 0 (not within reach at the start), so the answer is q's least positive root. A
// root the previous interval missed by a rounding of its end gives q(0) <= 0 here: 0.
std::optional<double> first_within_reach(const Vec2& a, const Vec2& u, double speed, double reach,
                                         double span) {
  const double qa = u.squaredNorm() - speed * speed;
  const double qb = 2 * (a.dot(u) - reach * speed);
  const double qc = a.squaredNorm() - reach * reach;
  if (qc <= 0) return 0.0;
  double root = kInfinity;
  if (qa == 0) {
    if (qb < 0) root = -qc / qb;
  } else {
    const double discriminant = qb * qb - 4 * qa * qc;
    if (discriminant >= 0) {
      // The stable pair of roots: q1 / qa and qc / q1.
      const double q1 = -0.5 * (qb + std::copysign(std::sqrt(discriminant), qb));
      for (const double r : {q1 != 0 ? q1 / qa : kInfinity, q1 != 0 ? qc / q1 : kInfinity}) {
        if (r > 0 && r < root) root = r;
      }
    }
  }
  if (!(root <= span)) return std::nullopt;
  return root;
}

// The step's first non-finite value, named for the run's failure message; every one is counted.
class FiniteCheck {
 public:
  FiniteCheck(const Snapshot& s, RunMetrics& m) : s_(s), m_(m) {}
  void operator()(double value, int i, const char* what) {
    if (std::isfinite(value)) return;
    ++m_.nonfinite_values;
    if (failure_.empty()) {
      std::ostringstream msg;
      msg << "non-finite " << what << " of follower '" << s_.model.followers[i].name << "' at step "
          << s_.state.step << " (t = " << s_.state.time << ")";
      failure_ = msg.str();
    }
  }
  const std::string& failure() const { return failure_; }

 private:
  const Snapshot& s_;
  RunMetrics& m_;
  std::string failure_;
};

// What one step's followers reduce to.
struct StepMaxima {
  double formation = 0;       // max formation error
  double observer = 0;        // max observer error
  double body_formation = 0;  // max formation error of the bodies (robots that turn)
  long converged = 0;         // followers within the tolerance
};

void check_follower_values(const Snapshot& s, int i, FiniteCheck& check) {
  const State& state = s.state;
  const FollowerCommand& c = s.commands[i];
  check(state.position[i].x(), i, "position x");
  check(state.position[i].y(), i, "position y");
  check(state.estimate[i].x(), i, "estimate phat_x");
  check(state.estimate[i].y(), i, "estimate phat_y");
  check(c.input.x(), i, "input u_x");
  check(c.input.y(), i, "input u_y");
}

// Distances, and the counts of what the controller and the safety layer flagged.
void count_follower_events(const Snapshot& s, int i, std::vector<std::uint8_t>& had_conflict,
                           RunMetrics& m) {
  const Model& model = s.model;
  const FollowerCommand& c = s.commands[i];
  if (c.nearest >= 0) {
    m.min_distance = std::min(m.min_distance, c.nearest_distance);
    const double r_ij = model.followers[i].extent() + model.followers[c.nearest].extent();
    m.min_clearance = std::min(m.min_clearance, c.nearest_distance - r_ij);
  }
  if (c.conflict && !had_conflict[i]) {
    had_conflict[i] = 1;
    ++m.conflict_followers;
  }
  if (c.contact) ++m.controller_contact_samples;
  if (c.nearest_obstacle >= 0) {
    m.min_obstacle_clearance =
        std::min(m.min_obstacle_clearance, c.obstacle_distance - model.followers[i].extent());
    if (c.obstacle_contact) ++m.controller_obstacle_contact_samples;
  }
  if (c.safety_changed) ++m.safety_active_samples;
  if (c.safety_infeasible) ++m.safety_infeasible_samples;
  if (c.saturated) ++m.saturated_samples;
  m.max_safety_violation = std::max(m.max_safety_violation, c.safety_violation);
  if (c.deadlock_event) {
    ++m.deadlock_events;
    ++m.follower_outcomes[i].deadlock_events;
    if (m.deadlocks.size() < kMaxDeadlocksListed) {
      m.deadlocks.push_back({model.followers[i].name, s.state.time});
    }
  }
}

// Follower i's formation and observer errors, and its outcome so far.
void sample_follower_formation(const Snapshot& s, int i, double tolerance, StepMaxima& maxima,
                               RunMetrics& m) {
  const State& state = s.state;
  const double error = formation_error(s.model, state, i);
  maxima.formation = std::max(maxima.formation, error);
  RunMetrics::FollowerOutcome& outcome = m.follower_outcomes[i];
  outcome.final_formation_error = error;
  if (error <= tolerance) {
    ++maxima.converged;
    if (!outcome.time_to_target) outcome.time_to_target = state.time;
  } else {
    outcome.time_to_target.reset();
  }
  maxima.observer = std::max(maxima.observer, (state.estimate[i] - state.leader_position).norm());
}

// A robot that turns: its heading, turn rate and wheel speeds.
void sample_turning_follower(const Snapshot& s, int i, FiniteCheck& check, RunMetrics& m) {
  const State& state = s.state;
  const Robot& robot = s.model.followers[i].robot;
  if (!robot.turns()) return;
  check(state.heading[i], i, "heading");
  if (!std::isfinite(state.heading[i])) ++m.nonfinite_headings;
  // The (v, omega) the stepper will set for this step's u_i (Stepper::set_plant_velocities).
  const Vec2 e = heading_vector(state.heading[i]);
  const Vec2& input = s.commands[i].input;
  const double omega = unicycle_command(e, input, robot.lookahead).angular_velocity;
  m.max_angular_speed = std::max(m.max_angular_speed, std::abs(omega));
  const WheelLimit wheels(robot, e);
  if (wheels.limited()) {
    const double used = wheels.wheel_speed(input);
    m.max_wheel_speed_used = std::max(m.max_wheel_speed_used, used);
    if (used > robot.max_wheel_speed * (1 + 1e-9)) ++m.wheel_limit_exceeded_samples;
  }
}

// The step's maxima into the run's: at the prescribed time t0 + 3T and after, at T and after, and
// the last.
void record_step_maxima(const Snapshot& s, const StepMaxima& maxima, int n, RunMetrics& m) {
  const Model& model = s.model;
  const double time = s.state.time;
  if (has_reached(time, model.params.prescribed_time(3), model.dt)) {
    if (!m.formation_error_at_prescribed_time) {
      m.formation_error_at_prescribed_time = maxima.formation;
      m.converged_fraction_at_prescribed_time =
          n > 0 ? static_cast<double>(maxima.converged) / n : 1.0;
    }
    m.max_formation_error_after_prescribed_time =
        std::max(m.max_formation_error_after_prescribed_time, maxima.formation);
    if (!m.body_formation_error_at_prescribed_time) {
      m.body_formation_error_at_prescribed_time = maxima.body_formation;
    }
    m.max_body_formation_error_after_prescribed_time =
        std::max(m.max_body_formation_error_after_prescribed_time, maxima.body_formation);
  }
  if (has_reached(time, model.params.prescribed_time(1), model.dt)) {
    if (!m.observer_error_at_T) m.observer_error_at_T = maxima.observer;
    m.max_observer_error_after_T = std::max(m.max_observer_error_after_T, maxima.observer);
  }
  m.max_formation_error_final = maxima.formation;
  ++m.follower_samples_seen;
  m.follower_samples += n;
}

}  // namespace

std::optional<double> RunMetrics::efficiency() const {
  if (!time_to_formation || !formation_lower_bound || !(*formation_lower_bound > 0)) {
    return std::nullopt;
  }
  return (*time_to_formation - time_origin) / *formation_lower_bound;
}

// How much longer than `reach` follower i's way from its start to the target at `offset` from its
// start is: <= 0 when the straight segment is clear (the straight bound then holds as it is) or
// the geodesic is within reach; the geodesic in the free space of the obstacles inflated by its
// clearance otherwise (way_planner.hpp). A target within the clearance of an obstacle has no way
// to it and keeps the straight bound; one cut off from the start is measured again once the
// target has moved R.
double geodesic_deficit(const Model& model, int i, const Vec2& offset, double reach) {
  const Vec2& start = model.followers[i].start;
  const Vec2 target = start + offset;
  const WayPlannerDef def = way_planner_def(model, i);
  if (!way_blocked(model.obstacles, model.obstacle_index, def.clearance, start, target,
                   def.piece)) {
    return 0;
  }
  const WaySearch way = plan_way(model.obstacles, model.obstacle_index,
                                 obstacles_bounding_box(model.obstacles), def, start, target);
  switch (way.result) {
    case WaySearch::Result::found:
      return way.length - reach;
    case WaySearch::Result::goal_blocked:
      return 0;
    case WaySearch::Result::unreachable:
    case WaySearch::Result::budget:
      break;
  }
  return model.params.R;
}

// True when no point within `tolerance` of `target` is one that follower i's controlled point
// q_i can be at without its body overlapping an obstacle: the target lies deeper than the
// tolerance inside some obstacle grown by the body's contact distance less its look-ahead (the
// body's centre is within l_i of q_i). One obstacle-index query about the target.
bool target_out_of_tolerance_reach(const Model& model, int i, const Vec2& target,
                                   double tolerance) {
  const Follower& f = model.followers[i];
  const double body = f.radius - f.robot.lookahead;
  const double depth = obstacle_contact_distance(ObstacleShape::polygon, body) - tolerance;
  if (!(depth > 0)) return false;
  bool inside = false;
  model.obstacle_index.for_each_surface_near(
      model.obstacles, target, depth, [&](int, ObstacleShape shape, const SurfacePoint& surface) {
        inside = inside || surface.distance < obstacle_contact_distance(shape, body) - tolerance;
      });
  return inside;
}

// The straight-line bound (RunMetrics::formation_lower_bound), over the interval from the
// previous sample to this one: O(followers still out of reach) per step, no allocation after the
// first.
void MetricsMonitor::update_lower_bound(const Snapshot& s) {
  const Model& model = s.model;
  const State& state = s.state;
  const double speed = model.params.max_speed;
  if (!std::isfinite(speed)) return;
  const double tolerance = model.params.convergence_tolerance_or_default();
  const double t0 = model.params.t0;
  // A formation that changes shape: the target p_L + delta_i(t) of the sample, moving with
  // u_L + delta_i' over the step (the shape's rate held, as u_L is).
  auto target_from_start = [&](const Vec2& leader, const std::vector<Vec2>& offsets, int i) {
    return leader + (offsets.empty() ? model.followers[i].offset : offsets[i]) -
           model.followers[i].start;
  };
  if (!lower_bound_started_) {
    lower_bound_started_ = true;
    out_of_reach_.clear();
    for (int i = 0; i < model.follower_count(); ++i) {
      if (!(target_from_start(state.leader_position, state.offset, i).norm() <= tolerance)) {
        out_of_reach_.push_back(i);
      }
    }
  } else {
    const double span = state.time - previous_time_;
    const double reach = speed * (previous_time_ - t0) + tolerance;
    std::size_t kept = 0;
    for (const int i : out_of_reach_) {
      const Vec2 rate = previous_offset_rates_.empty()
                            ? previous_leader_input_
                            : Vec2(previous_leader_input_ + previous_offset_rates_[i]);
      if (!geodesic_deficit_.empty() && std::isfinite(geodesic_deficit_[i])) {
        // The straight bound was met with the straight way blocked: the way round is longer. It
        // shortens by at most (|target'| + speed) per second, so it is measured again only once
        // that could have closed the deficit of the last measurement.
        geodesic_deficit_[i] -= (rate.norm() + speed) * span;
        if (geodesic_deficit_[i] > 0) {
          out_of_reach_[kept++] = i;
          continue;
        }
        const double deficit =
            geodesic_deficit(model, i, target_from_start(state.leader_position, state.offset, i),
                             speed * (state.time - t0) + tolerance);
        if (deficit <= 0) {
          lower_bound_ = std::max(lower_bound_, state.time - t0);  // to within one step
        } else {
          geodesic_deficit_[i] = deficit;
          out_of_reach_[kept++] = i;
        }
        continue;
      }
      const std::optional<double> s_reached =
          first_within_reach(target_from_start(previous_leader_position_, previous_offsets_, i),
                             rate, speed, reach, span);
      if (!s_reached) {
        out_of_reach_[kept++] = i;
        continue;
      }
      if (model.has_obstacles()) {
        // Within reach in a straight line; among obstacles the way is the shortest one in the
        // free space of the obstacles inflated by the follower's clearance (the geodesic).
        const double t_reached = previous_time_ + *s_reached;
        const Vec2 target =
            target_from_start(previous_leader_position_, previous_offsets_, i) + *s_reached * rate;
        const double deficit =
            geodesic_deficit(model, i, target, speed * (t_reached - t0) + tolerance);
        if (deficit > 0) {
          if (geodesic_deficit_.empty())
            geodesic_deficit_.assign(model.follower_count(), kInfinity);
          geodesic_deficit_[i] = deficit;
          out_of_reach_[kept++] = i;
          continue;
        }
      }
      lower_bound_ = std::max(lower_bound_, previous_time_ + *s_reached - t0);
    }
    out_of_reach_.resize(kept);
  }
  if (model.has_obstacles()) {
    // The time to formation is the first sample from which every follower stays within the
    // tolerance: not before the last sample at which some target is where no body can be within
    // the tolerance of it (a target the leader carries through an obstacle). Every follower, at
    // every sample: one obstacle-index query each.
    for (int i = 0; i < model.follower_count(); ++i) {
      const Vec2 target = state.leader_position + target_offset(model, state, i);
      if (target_out_of_tolerance_reach(model, i, target, tolerance)) {
        lower_bound_ = std::max(lower_bound_, state.time - t0);
      }
    }
  }
  previous_time_ = state.time;
  previous_leader_position_ = state.leader_position;
  previous_leader_input_ = s.leader_input;
  previous_offsets_ = state.offset;  // sizes stay: no allocation after the first
  previous_offset_rates_ = state.offset_rate;
  if (out_of_reach_.empty()) {
    metrics_.formation_lower_bound = lower_bound_;
  } else {
    metrics_.formation_lower_bound.reset();
  }
}

// Contacts are only ever appended: count the new ones.
void MetricsMonitor::count_contacts(std::span<const ContactEvent> contacts) {
  for (; contacts_seen_ < contacts.size(); ++contacts_seen_) {
    if (contacts[contacts_seen_].with_obstacle()) ++metrics_.obstacle_contacts;
  }
  metrics_.contacts = static_cast<long>(contacts.size()) - metrics_.obstacle_contacts;
}

std::string MetricsMonitor::on_step(const Snapshot& s) {
  const Model& model = s.model;
  const int n = model.follower_count();
  RunMetrics& m = metrics_;
  if (had_conflict_.empty()) had_conflict_.assign(n, 0);
  if (m.follower_outcomes.empty()) m.follower_outcomes.assign(n, {});
  m.time_origin = model.params.t0;
  update_lower_bound(s);
  m.final_time = s.state.time;
  count_contacts(s.contacts);

  const double tolerance = model.params.convergence_tolerance_or_default();
  m.convergence_tolerance = tolerance;
  const bool turning = model.has_turning_robots();
  FiniteCheck check(s, m);
  StepMaxima maxima;
  for (int i = 0; i < n; ++i) {
    const FollowerCommand& c = s.commands[i];
    check_follower_values(s, i, check);
    m.max_input_norm = std::max(m.max_input_norm, c.input.norm());
    count_follower_events(s, i, had_conflict_, m);
    sample_follower_formation(s, i, tolerance, maxima, m);
    if (!turning) continue;
    maxima.body_formation =
        std::max(maxima.body_formation, body_formation_error(model, s.state, i));
    sample_turning_follower(s, i, check, m);
  }
  if (!turning) maxima.body_formation = maxima.formation;
  record_step_maxima(s, maxima, n, m);
  // Time to formation: the first sample from which every follower stays within the tolerance.
  if (maxima.formation > tolerance) {
    in_formation_since_.reset();
  } else if (!in_formation_since_) {
    in_formation_since_ = s.state.time;
  }
  m.time_to_formation = in_formation_since_;
  return check.failure();
}

void MetricsMonitor::on_end(const Snapshot& final_snapshot, const RunEnd& /*end*/) {
  count_contacts(final_snapshot.contacts);
  const Model& model = final_snapshot.model;
  const double tolerance = model.params.convergence_tolerance_or_default();
  metrics_.unresolved_deadlock_followers = 0;
  metrics_.followers_away_final = 0;
  const std::size_t n = std::min(static_cast<std::size_t>(model.follower_count()),
                                 final_snapshot.state.position.size());
  if (metrics_.follower_outcomes.size() < n) metrics_.follower_outcomes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double error = formation_error(model, final_snapshot.state, static_cast<int>(i));
    const bool away = !(error <= tolerance);
    RunMetrics::FollowerOutcome& outcome = metrics_.follower_outcomes[i];
    // The state the run ended in, also when the monitors did not see it (an input failed there).
    outcome.final_formation_error = error;
    if (away) {
      ++metrics_.followers_away_final;
      outcome.time_to_target.reset();
      if (outcome.deadlock_events > 0) ++metrics_.unresolved_deadlock_followers;
    }
  }
  // Where the run ended, also when the monitors did not see that state (an input failed there).
  metrics_.final_time = final_snapshot.state.time;
}

std::string formation_verdict(const RunMetrics& m) {
  char text[200];
  if (m.time_to_formation) {
    std::snprintf(text, sizeof text, "formed at t = %.4g s", *m.time_to_formation);
    if (const std::optional<double> efficiency = m.efficiency()) {
      const std::size_t used = std::strlen(text);
      std::snprintf(text + used, sizeof text - used, ", efficiency %.3gx the shortest-path bound",
                    *efficiency);
    }
    const long contacts = m.contacts + m.obstacle_contacts;
    if (contacts == 0) return text;
    return std::string(text) + ", but " + std::to_string(contacts) +
           (contacts == 1 ? " contact" : " contacts");
  }
  auto plural = [](long k, const char* one, const char* many) {
    return std::to_string(k) + " " + (k == 1 ? one : many);
  };
  return "not formed: " + plural(m.followers_away_final, "follower away", "followers away") + ", " +
         plural(m.unresolved_deadlock_followers, "unresolved deadlock", "unresolved deadlocks") +
         ", " + plural(m.contacts + m.obstacle_contacts, "contact", "contacts");
}

}  // namespace ptnsb
