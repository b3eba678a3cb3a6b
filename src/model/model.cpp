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
  return s;
}

}  // namespace ptnsb
