#include "ptnsb/model/model.hpp"

#include <algorithm>
#include <cmath>

#include "ptnsb/model/state.hpp"

namespace ptnsb {

long Model::step_count() const {
  return std::lround(duration / dt);
}

double Model::max_radius() const {
  double r = 0;
  for (const Follower& f : followers) r = std::max(r, f.extent());
  return r;
}

bool Model::has_turning_robots() const {
  return std::any_of(followers.begin(), followers.end(),
                     [](const Follower& f) { return f.robot.turns(); });
}

bool Model::disturbance_per_follower() const {
  if (disturbance.x->depends_on_follower() || disturbance.y->depends_on_follower()) return true;
  for (const Follower& f : followers) {
    if (f.disturbance.x) return true;
  }
  return false;
}

bool Model::offsets_vary() const {
  if (!offset_schedule.empty()) return true;
  return std::any_of(followers.begin(), followers.end(),
                     [](const Follower& f) { return static_cast<bool>(f.offset_formula.x); });
}

Vec2 Model::offset_at(int i, double t) const {
  if (!offset_schedule.empty()) return offset_schedule.offset(i, t);
  const Follower& f = followers[i];
  if (!f.offset_formula.x) return f.offset;
  const double number = static_cast<double>(i + 1);
  return {(*f.offset_formula.x)(t, number), (*f.offset_formula.y)(t, number)};
}

Vec2 Model::offset_rate_at(int i, double t) const {
  if (!offset_schedule.empty()) return offset_schedule.rate(i, t);
  const Follower& f = followers[i];
  if (!f.offset_formula.x) return Vec2::Zero();
  const double number = static_cast<double>(i + 1);
  return {central_derivative([&](double s) { return (*f.offset_formula.x)(s, number); }, t),
          central_derivative([&](double s) { return (*f.offset_formula.y)(s, number); }, t)};
}

Vec2 Model::leader_velocity(double t) const {
  if (leader_path) return leader_path->velocity(t);
  return {(*leader_input.x)(t), (*leader_input.y)(t)};
}

State State::initial(const Model& model) {
  State s;
  s.step = 0;
  s.time = model.params.t0;
  const int n = model.follower_count();
  s.position.reserve(n);
  s.estimate.reserve(n);
  for (const Follower& f : model.followers) {
    s.position.push_back(f.controlled_start());
    s.estimate.push_back(f.initial_estimate);
  }
  s.conflict_latch.assign(n, 0);
  s.velocity.assign(n, Vec2::Zero());
  s.zone_yield.assign(n, 0.0);
  s.heading.reserve(n);
  for (const Follower& f : model.followers) s.heading.push_back(f.robot.heading);
  s.linear_speed.assign(n, 0.0);
  s.angular_velocity.assign(n, 0.0);
  s.leader_position = model.leader_start;
  if (model.network.present) {
    s.heard.reserve(model.network.links.size());
    for (const NetworkLink& link : model.network.links) {
      s.heard.push_back(link.sender == kLeader ? s.leader_position : s.estimate[link.sender]);
    }
    s.heard_sent_step.assign(model.network.links.size(), 0);
  }
  if (model.actuation.lag > 0) s.actuator_velocity.assign(n, Vec2::Zero());
  if (model.has_obstacles() && model.params.wayfinding) {
    s.way_plan.assign(n, nullptr);
    s.way_next.assign(n, 0);
  }
  if (model.offsets_vary()) {
    s.offset.reserve(n);
    s.offset_rate.reserve(n);
    for (int i = 0; i < n; ++i) {
      s.offset.push_back(model.offset_at(i, s.time));
      s.offset_rate.push_back(model.offset_rate_at(i, s.time));
    }
  }
  return s;
}

}  // namespace ptnsb
